#!/usr/bin/env python3
"""What a BANet-2D training step costs on this machine, per setting (issue 16).

Times tools/train.py's step (forward, the training loss, backward, gradient clipping, AdamW)
on random inputs for each combination of the settings asked for, and prints seconds per
step and the cost per training pixel (a smaller crop or batch is not the same training, so
the pixels per second are the figure to compare across crops):

    .venv/bin/python tools/step_speed.py [--threads 1 2] [--crop 128x320 ...] [--batch 4]
        [--format channels_last contiguous] [--bf16 off on] [--steps 5] [--warmup 2]
        [--json out.json]

bf16 "on" is torch.autocast('cpu', torch.bfloat16) around the forward pass and the loss;
it only pays on CPUs with AVX512-BF16 or AMX (it is emulated elsewhere, and the script says
which the CPU has). Nothing here changes a model; random weights, as the timing does not
depend on them.
"""
from __future__ import annotations

import argparse
import itertools
import json
import os
import statistics
import sys
import time

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import banet_ref  # noqa: E402
from train import stereo_loss  # noqa: E402


def cpu_flags() -> set:
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('flags'):
                    return set(line.split(':', 1)[1].split())
    except OSError:
        pass
    return set()


def parse_crop(text: str):
    h, w = (int(v) for v in text.lower().split('x'))
    if h % 32 or w % 32:
        raise argparse.ArgumentTypeError(f'crop {text}: both sides must be multiples of 32')
    return h, w


def time_steps(threads: int, crop, batch: int, memory_format, bf16: bool, steps: int,
               warmup: int) -> list:
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    model = banet_ref.BANet2D().to(memory_format=memory_format)
    model.train()
    optimizer = torch.optim.AdamW(model.parameters(), lr=1e-4)
    h, w = crop
    # As train.py's random_batch gives them: [B,3,h,w] in 0..255 and a [B,1,h,w] GT.
    left = (torch.rand(batch, 3, h, w) * 255).contiguous(memory_format=memory_format)
    right = (torch.rand(batch, 3, h, w) * 255).contiguous(memory_format=memory_format)
    gt = torch.rand(batch, 1, h, w) * 64 + 1
    times = []
    for i in range(warmup + steps):
        start = time.perf_counter()
        optimizer.zero_grad(set_to_none=True)
        with torch.autocast('cpu', dtype=torch.bfloat16, enabled=bf16):
            disp, inter = model(left, right, return_intermediates=True)
            loss = stereo_loss(disp.float(), inter['d0'].float(), gt)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        optimizer.step()
        if i >= warmup:
            times.append(time.perf_counter() - start)
    return times


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--threads', type=int, nargs='+', default=[torch.get_num_threads()])
    ap.add_argument('--crop', type=parse_crop, nargs='+', default=[(128, 320)])
    ap.add_argument('--batch', type=int, nargs='+', default=[4])
    ap.add_argument('--format', nargs='+', default=['channels_last', 'contiguous'],
                    choices=['channels_last', 'contiguous'])
    ap.add_argument('--bf16', nargs='+', default=['off'], choices=['off', 'on'])
    ap.add_argument('--steps', type=int, default=5, help='timed steps per setting')
    ap.add_argument('--warmup', type=int, default=2, help='untimed steps first')
    ap.add_argument('--json', help='also write the rows here')
    args = ap.parse_args()

    flags = cpu_flags()
    native_bf16 = sorted(f for f in flags if f in ('avx512_bf16', 'amx_bf16'))
    print(f'torch {torch.__version__}, {os.cpu_count()} CPUs, native bf16: '
          f'{", ".join(native_bf16) or "none (autocast bf16 is emulated here)"}')
    print(f'{"threads":>7} {"crop":>9} {"batch":>5} {"format":>13} {"bf16":>4} '
          f'{"s/step":>7} {"min":>7} {"µs/px":>7}')
    rows = []
    for threads, crop, batch, fmt, bf16 in itertools.product(
            args.threads, args.crop, args.batch, args.format, args.bf16):
        memory_format = torch.channels_last if fmt == 'channels_last' else torch.contiguous_format
        times = time_steps(threads, crop, batch, memory_format, bf16 == 'on', args.steps,
                           args.warmup)
        median = statistics.median(times)
        per_px = median / (batch * crop[0] * crop[1]) * 1e6
        rows.append({'threads': threads, 'crop': f'{crop[0]}x{crop[1]}', 'batch': batch,
                     'format': fmt, 'bf16': bf16, 'median_s': median, 'min_s': min(times),
                     'us_per_pixel': per_px})
        print(f'{threads:>7} {crop[0]:>4}x{crop[1]:<4} {batch:>5} {fmt:>13} {bf16:>4} '
              f'{median:7.3f} {min(times):7.3f} {per_px:7.3f}', flush=True)
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'torch': torch.__version__, 'native_bf16': native_bf16, 'rows': rows}, f,
                      indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
