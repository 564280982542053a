#!/usr/bin/env python3
"""Train BANet-2D (tools/banet_ref.py) on synthetic stereo pairs (tools/synth_stereo.py).

The paper's recipe scaled to the budget: AdamW, one-cycle learning rate (max 8e-4), loss
0.3 * SmoothL1(4 * bilinear(d0)) + 1.0 * SmoothL1(disp) over pixels with 0 < gt < 192, random
crops. Runs on a CUDA GPU when one is present and on the CPU otherwise (same script).

A run lives in one folder (--run): checkpoint.pt (model, optimiser, schedule, step, RNG
state; written atomically every --checkpoint-every steps, at the end, and on Ctrl-C /
SIGTERM), log.csv (every step), eval.csv (held-out EPE / bad-3 and the attention map's
shares near 0 and 1, every --eval-every steps)
and curve.png. Starting again with the same --run resumes from checkpoint.pt, so a long run
can be split into pieces (--stop-after-minutes ends a piece cleanly). --export writes the
model as safetensors through tools/convert_checkpoint.py.

    tools/train.py --data data/synth --run runs/banet2d --steps 2000
    tools/train.py --data data/synth --run runs/banet2d --steps 2000 --stop-after-minutes 60
    tools/train.py --run runs/banet2d --export models/banet2d.safetensors --export-only
    tools/train.py --data my_pairs --run runs/finetune --steps 1000 --lr 2e-4 \
        --init models/banet2d.safetensors
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import random
import signal
import sys
import time
from typing import Dict, List, Optional, Tuple

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import banet_ref  # noqa: E402
import convert_checkpoint  # noqa: E402
from synth_stereo import read_pfm  # noqa: E402

MAX_DISP = banet_ref.MAX_DISP  # loss and metrics over 0 < gt < MAX_DISP
LOSS_WEIGHT_D0 = 0.3  # the paper's lambda_0 (1/4-resolution disparity, upsampled)
LOSS_WEIGHT_DISP = 1.0  # the paper's lambda_1 (full-resolution disparity)


# ----------------------------------------------------------------------------------------
# Data
# ----------------------------------------------------------------------------------------

def read_pair_list(path: str) -> List[Tuple[str, str, str]]:
    folder = os.path.dirname(os.path.abspath(path))
    pairs = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.split('#', 1)[0].strip()
            if not line:
                continue
            fields = line.split()
            if len(fields) != 3:
                raise ValueError(f'{path}:{n}: expected "left right gt", got {len(fields)} fields')
            pairs.append(tuple(os.path.join(folder, p) for p in fields))
    if not pairs:
        raise ValueError(f'{path}: no pairs')
    return pairs


def load_rgb(path: str) -> np.ndarray:
    import cv2
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise OSError(f'cannot read image {path}')
    return np.ascontiguousarray(img[..., ::-1])


class PairCache:
    """Pairs decoded once and kept in memory (uint8 images, float32 GT)."""

    def __init__(self, pairs: List[Tuple[str, str, str]]):
        self.pairs = pairs
        self.cache: Dict[int, Tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def __len__(self) -> int:
        return len(self.pairs)

    def __getitem__(self, i: int):
        if i not in self.cache:
            left, right, gt = self.pairs[i]
            self.cache[i] = (load_rgb(left), load_rgb(right), read_pfm(gt))
        return self.cache[i]


def random_batch(data: PairCache, rng: random.Random, batch: int, crop_h: int, crop_w: int):
    """[B,3,h,w] left/right floats in [0, 255] and [B,1,h,w] GT; random crops, random
    vertical flips (both views together, which keeps the rows rectified)."""
    lefts, rights, gts = [], [], []
    for _ in range(batch):
        left, right, gt = data[rng.randrange(len(data))]
        h, w = gt.shape
        if h < crop_h or w < crop_w:
            raise ValueError(f'pair of {h}x{w} is smaller than the crop {crop_h}x{crop_w}')
        y0, x0 = rng.randint(0, h - crop_h), rng.randint(0, w - crop_w)
        sl = (slice(y0, y0 + crop_h), slice(x0, x0 + crop_w))
        l, r, g = left[sl], right[sl], gt[sl]
        if rng.random() < 0.5:
            l, r, g = l[::-1], r[::-1], g[::-1]
        lefts.append(np.ascontiguousarray(l))
        rights.append(np.ascontiguousarray(r))
        gts.append(np.ascontiguousarray(g))
    to_t = lambda xs: torch.from_numpy(np.stack(xs)).permute(0, 3, 1, 2).float()  # noqa: E731
    return to_t(lefts), to_t(rights), torch.from_numpy(np.stack(gts))[:, None]


# ----------------------------------------------------------------------------------------
# Loss and metrics
# ----------------------------------------------------------------------------------------

def valid_mask(gt: torch.Tensor) -> torch.Tensor:
    return torch.isfinite(gt) & (gt > 0) & (gt < MAX_DISP)


def stereo_loss(disp: torch.Tensor, d0: torch.Tensor, gt: torch.Tensor) -> torch.Tensor:
    mask = valid_mask(gt)
    if not mask.any():
        return disp.sum() * 0.0
    gt_safe = torch.where(mask, gt, torch.zeros_like(gt))
    d0_full = 4.0 * F.interpolate(d0, size=gt.shape[-2:], mode='bilinear', align_corners=False)
    loss0 = F.smooth_l1_loss(d0_full[mask], gt_safe[mask])
    loss1 = F.smooth_l1_loss(disp[mask], gt_safe[mask])
    return LOSS_WEIGHT_D0 * loss0 + LOSS_WEIGHT_DISP * loss1


def error_stats(disp: torch.Tensor, gt: torch.Tensor) -> Tuple[float, float, int]:
    """(sum of |error|, count of error > 3 px, valid pixels) over 0 < gt < 192."""
    mask = valid_mask(gt)
    err = (disp - gt)[mask].abs()
    return float(err.sum()), int((err > 3.0).sum()), int(mask.sum())


@torch.no_grad()
def evaluate(model, pairs: PairCache, device: torch.device, limit: int,
             memory_format) -> Tuple[float, float, Tuple[float, float, float]]:
    """EPE (px) and bad-3 (%) over the first `limit` held-out pairs, full size, padded, and
    the attention map's (mean, % below 0.1, % above 0.9): whether the bilateral split has
    emerged (A all near 0 sends the whole cost volume through the smooth branch)."""
    model.eval()
    total_err, total_bad, total_n = 0.0, 0, 0
    att_sum, att_lo, att_hi, att_n = 0.0, 0, 0, 0
    for i in range(min(limit, len(pairs))):
        left, right, gt = pairs[i]
        to_t = lambda a: torch.from_numpy(a).permute(2, 0, 1)[None].float().to(device)  # noqa
        lt = to_t(left).contiguous(memory_format=memory_format)
        rt = to_t(right).contiguous(memory_format=memory_format)
        disp, inter, _ = banet_ref.run_padded(model, lt, rt, return_intermediates=True)
        e, b, n = error_stats(disp.cpu()[0, 0], torch.from_numpy(gt))
        total_err, total_bad, total_n = total_err + e, total_bad + b, total_n + n
        att = inter['attn'].float().cpu()
        att_sum += float(att.sum())
        att_lo += int((att < 0.1).sum())
        att_hi += int((att > 0.9).sum())
        att_n += att.numel()
    model.train()
    attention = (att_sum / max(1, att_n), 100.0 * att_lo / max(1, att_n),
                 100.0 * att_hi / max(1, att_n))
    return total_err / max(1, total_n), 100.0 * total_bad / max(1, total_n), attention


# ----------------------------------------------------------------------------------------
# Checkpoints
# ----------------------------------------------------------------------------------------

def save_checkpoint(path: str, state: dict) -> None:
    tmp = path + '.tmp'
    torch.save(state, tmp)
    os.replace(tmp, path)  # atomic: a crash mid-write never leaves a broken checkpoint


def plot_curve(run: str) -> Optional[str]:
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        print('note: matplotlib not installed, no curve.png', file=sys.stderr)
        return None
    steps, losses = [], []
    with open(os.path.join(run, 'log.csv')) as f:
        for row in csv.DictReader(f):
            steps.append(int(row['step']))
            losses.append(float(row['loss']))
    ev_steps, ev_epe, ev_bad3 = [], [], []
    eval_path = os.path.join(run, 'eval.csv')
    if os.path.exists(eval_path):
        with open(eval_path) as f:
            for row in csv.DictReader(f):
                ev_steps.append(int(row['step']))
                ev_epe.append(float(row['epe']))
                ev_bad3.append(float(row['bad3']))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    if losses:
        k = max(1, len(losses) // 50)  # moving average over ~2 % of the run
        smooth = np.convolve(losses, np.ones(k) / k, mode='valid')
        ax[0].plot(steps, losses, alpha=0.3, label='loss')
        ax[0].plot(steps[k - 1:], smooth, label=f'loss (mean of {k})')
    ax[0].set_xlabel('step')
    ax[0].set_yscale('log')
    ax[0].set_title('training loss')
    ax[0].legend()
    if ev_steps:
        ax[1].plot(ev_steps, ev_epe, 'o-', label='EPE (px)')
        ax2 = ax[1].twinx()
        ax2.plot(ev_steps, ev_bad3, 's--', color='tab:red', label='bad-3 (%)')
        ax2.set_ylabel('bad-3 (%)')
        ax2.legend(loc='upper right')
        ax[1].legend(loc='upper left')
    ax[1].set_xlabel('step')
    ax[1].set_ylabel('EPE (px)')
    ax[1].set_title('held-out synthetic split')
    fig.tight_layout()
    out = os.path.join(run, 'curve.png')
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def export_model(state_dict: dict, path: str, half: bool) -> None:
    tensors, notes, _ = convert_checkpoint.validate_and_convert({'state_dict': state_dict}, half,
                                                                'banet-2d')
    for n in notes:
        print(n, file=sys.stderr)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    convert_checkpoint.save_safetensors(tensors, path, half)
    print(f'exported {path}: {os.path.getsize(path)} bytes, {"F16" if half else "F32"}',
          file=sys.stderr)


# ----------------------------------------------------------------------------------------
# Training loop
# ----------------------------------------------------------------------------------------

class StopFlag:
    """Set by SIGINT/SIGTERM: the loop saves a checkpoint after the current step and exits."""

    def __init__(self):
        self.stop = False
        signal.signal(signal.SIGINT, self._set)
        signal.signal(signal.SIGTERM, self._set)

    def _set(self, signum, _frame):
        if self.stop:  # second Ctrl-C: give up at once
            raise KeyboardInterrupt
        print(f'\nsignal {signum}: saving a checkpoint after this step', file=sys.stderr)
        self.stop = True


def pick_device(name: str) -> torch.device:
    if name == 'auto':
        return torch.device('cuda' if torch.cuda.is_available() else 'cpu')
    if name == 'cuda' and not torch.cuda.is_available():
        raise SystemExit('error: --device cuda but no CUDA GPU is available')
    return torch.device(name)


def export_checkpoint(ckpt_path: str, model: torch.nn.Module, args: argparse.Namespace) -> int:
    """--export-only: the checkpoint's weights as they are; --steps does not matter here."""
    if not os.path.exists(ckpt_path):
        raise SystemExit(f'error: no checkpoint in {args.run} to export')
    state = torch.load(ckpt_path, map_location='cpu', weights_only=False)
    model.load_state_dict(state['model'])
    if state['step'] < state['steps']:
        print(f'warning: {ckpt_path} stopped at step {state["step"]} of {state["steps"]}; '
              'exporting an unfinished run (its learning rate has not annealed)',
              file=sys.stderr)
    export_model(model.state_dict(), args.export, args.export_f16)
    return 0


@torch.no_grad()
def reseed_attention(model, seed: int, noise: float = 0.01) -> None:
    """Restart a collapsed bilateral split (A near 0 everywhere: the sigmoid saturated, so
    its gradient vanished and training cannot bring A back).

    The attention's last conv gets small random weights (A = sigmoid(~0) = 0.5, varying a
    little over the image), and the detail branch (cost_agg0, which saw A * cv = 0 and so
    never trained) starts as a copy of the smooth branch plus `noise` x each tensor's std, so
    the two are not identical: identical branches with identical inputs would get identical
    gradients and never differ. BatchNorm after each branch's first conv absorbs the halved
    input (0.5 * cv instead of cv).
    """
    gen = torch.Generator().manual_seed(seed)
    attn = model.spa_att.attn.weight
    attn.copy_(torch.randn(attn.shape, generator=gen) * 1e-3)
    smooth = model.cost_agg1.state_dict()
    detail = model.cost_agg0.state_dict()
    for name, value in smooth.items():
        if value.is_floating_point() and 'running' not in name:
            jitter = torch.randn(value.shape, generator=gen) * noise * value.float().std()
            detail[name].copy_(value + jitter.to(value.dtype) if value.numel() > 1 else value)
        else:
            detail[name].copy_(value)
    print('attention re-seeded: A = 0.5, detail branch = smooth branch + '
          f'{100 * noise:g} % noise', file=sys.stderr)


def train(args: argparse.Namespace) -> int:
    device = pick_device(args.device)
    if args.threads:
        torch.set_num_threads(args.threads)
    # channels_last is ~20 % faster for this network on the CPU (oneDNN), and fine on CUDA.
    memory_format = torch.channels_last
    os.makedirs(args.run, exist_ok=True)
    ckpt_path = os.path.join(args.run, 'checkpoint.pt')

    rng = random.Random(args.seed)
    torch.manual_seed(args.seed)  # before the model, so its initial weights follow the seed
    model = banet_ref.BANet2D().to(device).to(memory_format=memory_format)
    optimizer = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    schedule = torch.optim.lr_scheduler.OneCycleLR(
        optimizer, max_lr=args.lr, total_steps=args.steps, pct_start=args.warmup,
        anneal_strategy='cos', cycle_momentum=False)
    step = 0
    if args.export_only:
        return export_checkpoint(ckpt_path, model, args)
    if os.path.exists(ckpt_path):
        state = torch.load(ckpt_path, map_location=device, weights_only=False)
        if state['steps'] != args.steps:
            raise SystemExit(f'error: {ckpt_path} is a run of {state["steps"]} steps, not '
                             f'{args.steps}: the one-cycle schedule depends on the total; '
                             'pass the same --steps or use another --run')
        model.load_state_dict(state['model'])
        optimizer.load_state_dict(state['optimizer'])
        schedule.load_state_dict(state['schedule'])
        step = state['step']
        rng.setstate(state['python_rng'])
        torch.set_rng_state(state['torch_rng'])
        print(f'resumed {ckpt_path} at step {step}/{args.steps}', file=sys.stderr)
    elif args.init:
        init = banet_ref.load_safetensors(args.init)  # e.g. fine-tuning the shipped model
        model.load_state_dict(init.state_dict())
        print(f'initial weights from {args.init}', file=sys.stderr)
        if args.reseed_attention:
            reseed_attention(model, args.seed)

    train_pairs = PairCache(read_pair_list(os.path.join(args.data, 'train', 'pairs.txt')))
    test_list = os.path.join(args.data, 'test', 'pairs.txt')
    test_pairs = PairCache(read_pair_list(test_list)) if os.path.exists(test_list) else None
    print(f'{len(train_pairs)} training pairs, '
          f'{len(test_pairs) if test_pairs else 0} held-out pairs; device {device}, '
          f'{torch.get_num_threads()} threads, batch {args.batch}, crop {args.crop[0]}x'
          f'{args.crop[1]}, autocast {args.amp}', file=sys.stderr)

    log_path = os.path.join(args.run, 'log.csv')
    eval_path = os.path.join(args.run, 'eval.csv')
    new_log = not os.path.exists(log_path)
    log_file = open(log_path, 'a', newline='')
    log = csv.writer(log_file)
    if new_log:
        log.writerow(['step', 'lr', 'loss', 'train_epe', 'seconds'])
    stop = StopFlag()
    started = time.time()
    piece_steps = 0

    def checkpoint():
        save_checkpoint(ckpt_path, {
            'model': model.state_dict(), 'optimizer': optimizer.state_dict(),
            'schedule': schedule.state_dict(), 'step': step, 'steps': args.steps,
            'python_rng': rng.getstate(), 'torch_rng': torch.get_rng_state(),
            'args': vars(args)})
        log_file.flush()

    def run_eval():
        if test_pairs is None:
            return
        t = time.time()
        epe, bad3, (att_mean, att_lo, att_hi) = evaluate(model, test_pairs, device,
                                                         args.eval_pairs, memory_format)
        first = not os.path.exists(eval_path)
        with open(eval_path, 'a', newline='') as f:
            w = csv.writer(f)
            if first:
                w.writerow(['step', 'epe', 'bad3', 'pairs', 'attn_mean', 'attn_below_0.1',
                            'attn_above_0.9'])
            w.writerow([step, f'{epe:.4f}', f'{bad3:.3f}', min(args.eval_pairs, len(test_pairs)),
                        f'{att_mean:.4f}', f'{att_lo:.2f}', f'{att_hi:.2f}'])
        print(f'step {step}: held-out EPE {epe:.3f} px, bad-3 {bad3:.2f} %, attention mean '
              f'{att_mean:.3f} ({att_lo:.1f} % < 0.1, {att_hi:.1f} % > 0.9) '
              f'({time.time() - t:.0f} s)', file=sys.stderr, flush=True)

    model.train()
    while step < args.steps and not stop.stop:
        t = time.time()
        left, right, gt = random_batch(train_pairs, rng, args.batch, *args.crop)
        left = left.to(device).contiguous(memory_format=memory_format)
        right = right.to(device).contiguous(memory_format=memory_format)
        gt = gt.to(device)
        # bf16 autocast (--amp bf16): the convolutions in bfloat16, what autocast keeps in
        # float (softmax, the regression's sums) in float, and the loss on float outputs.
        with torch.autocast(device_type=device.type, dtype=torch.bfloat16,
                            enabled=args.amp == 'bf16'):
            disp, inter = model(left, right, return_intermediates=True)
        disp, d0 = disp.float(), inter['d0'].float()
        loss = stereo_loss(disp, d0, gt)
        if not torch.isfinite(loss):
            raise SystemExit(f'error: loss is {loss.item()} at step {step}; '
                             'the last checkpoint is intact')
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        if args.clip_grad > 0:
            torch.nn.utils.clip_grad_norm_(model.parameters(), args.clip_grad)
        optimizer.step()
        schedule.step()
        step += 1
        piece_steps += 1
        e, _, n = error_stats(disp.detach(), gt)
        seconds = time.time() - t
        log.writerow([step, f'{schedule.get_last_lr()[0]:.3e}', f'{loss.item():.5f}',
                      f'{e / max(1, n):.4f}', f'{seconds:.3f}'])
        if step % args.print_every == 0 or step == args.steps:
            rate = (time.time() - started) / piece_steps
            print(f'step {step}/{args.steps}  loss {loss.item():.3f}  train EPE '
                  f'{e / max(1, n):.2f} px  lr {schedule.get_last_lr()[0]:.2e}  '
                  f'{rate:.2f} s/step  ETA {(args.steps - step) * rate / 60:.0f} min',
                  file=sys.stderr, flush=True)
        if step % args.checkpoint_every == 0:
            checkpoint()
        if step % args.eval_every == 0 or step == args.steps:
            run_eval()
        if args.stop_after_minutes and time.time() - started > 60 * args.stop_after_minutes:
            print(f'--stop-after-minutes {args.stop_after_minutes:g} reached at step {step}; '
                  'run the same command again to resume', file=sys.stderr)
            break
    checkpoint()
    log_file.close()
    curve = plot_curve(args.run)
    if curve:
        print(f'wrote {curve}', file=sys.stderr)
    if step >= args.steps and args.export:
        export_model(model.state_dict(), args.export, args.export_f16)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 epilog=__doc__.split('\n\n', 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--data', default='data/synth',
                    help='folder with train/pairs.txt and test/pairs.txt (synth_stereo.py)')
    ap.add_argument('--run', required=True, help='run folder: checkpoint, logs, curve')
    ap.add_argument('--steps', type=int, default=2000, help='total optimiser steps of the run')
    ap.add_argument('--batch', type=int, default=4)
    ap.add_argument('--crop', type=int, nargs=2, default=(128, 320), metavar=('H', 'W'),
                    help='random crop, multiples of 32 (default 128 320)')
    ap.add_argument('--lr', type=float, default=8e-4, help='one-cycle maximum (paper: 8e-4)')
    ap.add_argument('--warmup', type=float, default=0.05, help='one-cycle rising fraction')
    ap.add_argument('--weight-decay', type=float, default=1e-4)
    ap.add_argument('--clip-grad', type=float, default=1.0, help='max gradient norm (0: off)')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--device', choices=['auto', 'cpu', 'cuda'], default='auto')
    ap.add_argument('--threads', type=int, default=0, help='CPU threads (0: PyTorch default)')
    ap.add_argument('--amp', choices=['off', 'bf16'], default='off',
                    help='bf16 autocast of the forward pass (GPUs with bf16: Ampere and later; '
                         'on a CPU without AVX512-BF16/AMX it is much slower, see '
                         'tools/step_speed.py); evaluation stays in float32')
    ap.add_argument('--print-every', type=int, default=10)
    ap.add_argument('--checkpoint-every', type=int, default=50)
    ap.add_argument('--eval-every', type=int, default=250)
    ap.add_argument('--eval-pairs', type=int, default=20, help='held-out pairs per evaluation')
    ap.add_argument('--stop-after-minutes', type=float, default=0,
                    help='end this piece cleanly after M minutes (resume later)')
    ap.add_argument('--reseed-attention', action='store_true',
                    help='with --init: restart a collapsed attention map (A = 0.5, detail '
                         'branch from the smooth one; see reseed_attention)')
    ap.add_argument('--init', metavar='MODEL',
                    help='start from these weights (a safetensors model, e.g. '
                         'models/banet2d.safetensors) instead of random ones; a resumed run '
                         'ignores it')
    ap.add_argument('--export', help='safetensors file to write when the run is complete')
    ap.add_argument('--export-f16', action='store_true', help='export float16 weights')
    ap.add_argument('--export-only', action='store_true',
                    help='export the checkpoint of --run now and exit')
    args = ap.parse_args(argv)
    if args.crop[0] % 32 or args.crop[1] % 32:
        ap.error('--crop sizes must be multiples of 32')
    if args.steps <= 0 or args.batch <= 0:
        ap.error('--steps and --batch must be positive')
    if args.export_only and not args.export:
        ap.error('--export-only needs --export PATH')
    if args.reseed_attention and not args.init:
        ap.error('--reseed-attention needs --init MODEL (it restarts a trained model\'s split)')
    return train(args)


if __name__ == '__main__':
    sys.exit(main())
