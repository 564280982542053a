#!/usr/bin/env python3
"""Generate the golden-test fixtures for the C++ BANet-2D under tests/data/.

    make_fixtures.py [--out tests/data] [--check]

Writes (all safetensors: 8-byte little-endian header length, JSON header, raw
little-endian C-contiguous tensor bytes):

  banet2d_fixture_weights.safetensors   seeded random BANet-2D weights, full authors' key set
        (1079 tensors, num_batches_tracked dropped), F16. Every value was rounded to float16
        before the reference ran in float32, so the file is lossless. It is produced by
        tools/convert_checkpoint.py --half from a `module.`-prefixed checkpoint nested under
        `state_dict`, i.e. through the real conversion path.
  banet2d_fixture_64x96.safetensors     a 64x96 pair (no padding needed)
  banet2d_fixture_70x100.safetensors    a 70x100 pair (padded to 96x128: top 13, bottom 13,
                                        left 14, right 14)
        F32 tensors, batch 1, NCHW:
          left, right            [1,3,H,W]   RGB in [0,255] (integers stored as float), as given
          left_padded, right_padded [1,3,Hp,Wp] after edge-replication padding
          f4_left, f4_right, f8_left, f16_left, s2_left, corr, cv, attn, agg0, agg1, cost, d0,
          up_weights             intermediates at the padded resolution (see banet_ref.INTERMEDIATES)
          disp_padded            [1,1,Hp,Wp] disparity before the crop
          disp                   [1,1,H,W]   final disparity (full-resolution pixels), float32 run
          disp_f64               [1,1,H,W]   the same network run in float64, stored as F32
        header metadata: height, width, padded_height, padded_width, pad_top, pad_bottom,
        pad_left, pad_right, max_disp, weights, seed, generator.
  SHA256SUMS                            checksums of these files and make_fixtures_3d.py's
                                        (`sha256sum -c SHA256SUMS`); each generator rewrites
                                        its own lines

The weights are random but shaped so that the golden test means something: BatchNorm
running mean/var are data-derived (calibrated on the fixture inputs, then perturbed), gamma and
beta are random, and the layers without a BatchNorm after them (desc, im_att.1, attn,
conv_final, spx.0) are scaled so activations neither vanish nor saturate; A spreads over (0,1),
the 48 cost logits and the 9 upsampling logits are neither flat nor one-hot, and the output
disparity varies across the image (std > 1 px, asserted).

Deterministic: fixed seeds, one CPU thread, deterministic algorithms; rerunning on the same
machine gives byte-identical files (--check verifies against SHA256SUMS without writing).
"""

from __future__ import annotations

import argparse
import collections
import hashlib
import math
import os
import sys
import tempfile
from typing import Dict, List, Tuple

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import torch  # noqa: E402
import torch.nn as nn  # noqa: E402
import torch.nn.functional as F  # noqa: E402

import banet_ref  # noqa: E402
import convert_checkpoint  # noqa: E402

SEED = 20250601
WEIGHTS_FILE = 'banet2d_fixture_weights.safetensors'
FIXTURES = (  # name, height, width, seed of the images
    ('64x96', 64, 96, 1),      # multiple of 32; W/4 = 24 < D: planes 24..47 are all zero
    ('70x100', 70, 100, 2),    # padded to 96x128 (13/13/14/14); planes 32..47 all zero
    ('75x209', 75, 209, 3),    # padded to 96x224 (10/11/7/8, asymmetric); W/4 = 56 >= D,
)                              # the regime the authors' code itself can run
DISP_STD_MIN = 1.0
DISP_PRIOR_SLOPE = 0.1  # conv_final bias falls by this per disparity plane (prior for small d)
COST_LOGIT_STD = 1.5    # spread of the 48 cost logits at a pixel (before the prior)
FP64_TOLERANCE = 5e-4    # the float32 reference must agree with float64 to this (px)


# ----------------------------------------------------------------------------------------
# Inputs: a textured left image and a right image that is a shifted copy of it
# ----------------------------------------------------------------------------------------

def _smooth_noise(g: torch.Generator, c: int, h: int, w: int, cell: int) -> torch.Tensor:
    """Value noise: random values on a coarse grid, bilinearly upsampled."""
    gh, gw = h // cell + 2, w // cell + 2
    grid = torch.rand(1, c, gh, gw, generator=g, dtype=torch.float64)
    up = F.interpolate(grid, size=(gh * cell, gw * cell), mode='bilinear', align_corners=False)
    return up[0, :, :h, :w]


def _texture(g: torch.Generator, h: int, w: int) -> torch.Tensor:
    """[3, h, w] float64 texture in [0, 255]: multi-scale noise, stripes, blobs and edges."""
    t = (0.45 * _smooth_noise(g, 3, h, w, 16) + 0.3 * _smooth_noise(g, 3, h, w, 5)
         + 0.15 * _smooth_noise(g, 3, h, w, 2) + 0.1 * torch.rand(3, h, w, generator=g,
                                                                   dtype=torch.float64))
    yy, xx = torch.meshgrid(torch.arange(h, dtype=torch.float64),
                            torch.arange(w, dtype=torch.float64), indexing='ij')
    phase = torch.rand(3, generator=g, dtype=torch.float64) * 6.28
    t = t + 0.25 * torch.sin(xx * 0.37 + yy * 0.11 + phase.view(3, 1, 1))
    # a few flat rectangles with hard edges (high-frequency content for the attention)
    for _ in range(6):
        y0 = int(torch.randint(0, h - 8, (1,), generator=g))
        x0 = int(torch.randint(0, w - 8, (1,), generator=g))
        hh = int(torch.randint(4, 20, (1,), generator=g))
        ww = int(torch.randint(4, 30, (1,), generator=g))
        col = torch.rand(3, 1, 1, generator=g, dtype=torch.float64) * 1.2
        t[:, y0:y0 + hh, x0:x0 + ww] = col
    t = (t - t.min()) / (t.max() - t.min())
    return t * 255.0


def make_pair(h: int, w: int, seed: int) -> Tuple[torch.Tensor, torch.Tensor]:
    """left, right [1,3,h,w] float32 with integer values in [0,255].

    Background disparity 6 px, a foreground patch with disparity 15 px:
    right(y, x) = left(y, x + d) (objects move left in the right view)."""
    g = torch.Generator().manual_seed(seed)
    d_bg, d_fg = 6, 15
    margin = 24
    bg = _texture(g, h, w + margin)
    left = bg[:, :, :w].clone()
    right = bg[:, :, d_bg:d_bg + w].clone()
    ph, pw = h // 2, w // 3
    patch = _texture(g, ph, pw)
    y0, x0 = h // 4, w // 2 - pw // 4
    left[:, y0:y0 + ph, x0:x0 + pw] = patch
    right[:, y0:y0 + ph, x0 - d_fg:x0 - d_fg + pw] = patch
    left = left.round().clamp(0, 255).to(torch.float32).unsqueeze(0)
    right = right.round().clamp(0, 255).to(torch.float32).unsqueeze(0)
    return left.contiguous(), right.contiguous()


# ----------------------------------------------------------------------------------------
# Weights
# ----------------------------------------------------------------------------------------

def _bn_followed_by_activation(name: str, model: nn.Module) -> bool:
    """True for BatchNorms followed by ReLU6 (False: linear BNs before a residual add etc.)."""
    parts = name.split('.')
    last = parts[-1]
    if name.endswith('pwliner.1') or last == 'bn3':
        return False
    if last == 'bn2' and '.block0.' in name:  # timm DepthwiseSeparableConv: bn2 has no act
        return False
    if name.endswith('conv5.1') or name.endswith('conv6.1'):  # followed by add, then ReLU
        return False
    return True


CONVS = (nn.Conv2d, nn.ConvTranspose2d, nn.Conv3d, nn.ConvTranspose3d)
BATCH_NORMS = (nn.BatchNorm2d, nn.BatchNorm3d)


def init_weights(model: nn.Module, g: torch.Generator) -> None:
    """Random conv weights (He-normal), random BN affine params, random biases (2-D and 3-D
    layers alike: make_fixtures_3d.py uses it too)."""
    for name, m in model.named_modules():
        if isinstance(m, CONVS):
            if name.endswith('reduce_mean'):
                continue
            w = m.weight
            k = math.prod(w.shape[2:])
            if isinstance(m, (nn.ConvTranspose2d, nn.ConvTranspose3d)):
                fan_in = w.shape[0] * k / math.prod(m.stride)
            else:
                fan_in = w.shape[1] * k
            with torch.no_grad():
                w.copy_(torch.randn(w.shape, generator=g) * math.sqrt(2.0 / fan_in))
                if m.bias is not None:
                    m.bias.copy_(torch.randn(m.bias.shape, generator=g) * 0.1)
        elif isinstance(m, BATCH_NORMS):
            n = m.num_features
            with torch.no_grad():
                if _bn_followed_by_activation(name, model):
                    m.weight.copy_(0.5 + 0.8 * torch.rand(n, generator=g))      # [0.5, 1.3]
                    m.bias.copy_(-0.5 + 2.0 * torch.rand(n, generator=g))       # [-0.5, 1.5]
                else:
                    m.weight.copy_(0.3 + 0.7 * torch.rand(n, generator=g))      # [0.3, 1.0]
                    m.bias.copy_(0.2 * torch.randn(n, generator=g))


def _calibration_inputs(pairs):
    return [(banet_ref.pad_to_multiple(l)[0], banet_ref.pad_to_multiple(r)[0]) for l, r in pairs]


def calibrate_bn(model: nn.Module, inputs) -> None:
    """Running mean/var := statistics of the actual BN inputs (cumulative over all inputs)."""
    bns = [m for m in model.modules() if isinstance(m, BATCH_NORMS)]
    saved = [m.momentum for m in bns]
    for m in bns:
        m.reset_running_stats()
        m.momentum = None  # cumulative moving average
    model.train()
    with torch.no_grad():
        for lp, rp in inputs:
            model(lp, rp)
    for m, mom in zip(bns, saved):
        m.momentum = mom
    model.eval()


def perturb_bn_stats(model: nn.Module, g: torch.Generator) -> None:
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, BATCH_NORMS):
                n = m.num_features
                std = (m.running_var + m.eps).sqrt()
                m.running_mean.add_(0.1 * std * torch.randn(n, generator=g))
                m.running_var.mul_(torch.exp(0.15 * torch.randn(n, generator=g)))
                m.num_batches_tracked.fill_(200000)


def _capture(model, inputs, names):
    """Outputs of the named modules (concatenated over inputs along a flattened axis)."""
    mods = dict(model.named_modules())
    outs = collections.defaultdict(list)
    hooks = [mods[n].register_forward_hook(lambda m, i, o, n=n: outs[n].append(o.detach()))
             for n in names]
    with torch.no_grad():
        for lp, rp in inputs:
            model(lp, rp)
    for h in hooks:
        h.remove()
    return outs


def scale_unnormalised_layers(model: banet_ref.BANet2D, inputs, g: torch.Generator) -> None:
    """Set the scale of the convs that have no BatchNorm after them, from their outputs."""
    names = ['build_cv.desc', 'spa_att.lastconv.1', 'spa_att.attn', 'spx.0']
    for br in ('cost_agg0', 'cost_agg1'):
        names += [f'{br}.att0.im_att.1', f'{br}.att2.im_att.1', f'{br}.att4.im_att.1',
                  f'{br}.conv_final']
    outs = _capture(model, inputs, names)
    mods = dict(model.named_modules())
    with torch.no_grad():
        for n in names:
            m = mods[n]
            ys = outs[n]
            if n == 'build_cv.desc':  # left and right both pass: per-channel std ~1, mean ~0.5
                target_std, target_mean = 1.0, None
            elif n == 'spa_att.lastconv.1':
                target_std, target_mean = 1.0, 0.0
            elif n == 'spa_att.attn':
                target_std, target_mean = 1.6, None  # pre-sigmoid
            elif n == 'spx.0':
                target_std, target_mean = 1.2, None
            elif n.endswith('conv_final'):
                target_std, target_mean = COST_LOGIT_STD, 'ramp'  # spread over the 48 logits
            else:  # im_att.1: multiplicative guide, mean ~1, moderate spread, no sigmoid
                target_std, target_mean = 0.35, 'one'
            # per-channel statistics over all pixels of all inputs
            flat = torch.cat([y.transpose(0, 1).reshape(y.shape[1], -1) for y in ys], 1)
            if n.endswith('conv_final') or n == 'spx.0':
                # spread across channels at each pixel: that is what softmax sees
                per_pix = torch.cat([y.std(dim=1).flatten() for y in ys]).mean()
                s = target_std / max(per_pix.item(), 1e-6)
            else:
                s = target_std / max(flat.std(dim=1).mean().item(), 1e-6)
            m.weight.mul_(s)
            if m.bias is not None:
                mean_wo_bias = (flat.mean(dim=1) - m.bias) * s
                if target_mean == 'one':
                    tgt = 0.75 + 0.5 * torch.rand(mean_wo_bias.shape, generator=g)
                elif target_mean == 'ramp':
                    # a prior for small disparities, centred so the logits stay small: keeps
                    # d0 (and the fp32 rounding error of the output, which grows with it) low
                    d = torch.arange(mean_wo_bias.numel(), dtype=mean_wo_bias.dtype)
                    tgt = -DISP_PRIOR_SLOPE * (d - d.mean()) \
                        + 0.2 * torch.randn(mean_wo_bias.shape, generator=g)
                elif target_mean is None:
                    tgt = mean_wo_bias + 0.1 * torch.randn(mean_wo_bias.shape, generator=g)
                else:
                    tgt = torch.full_like(mean_wo_bias, float(target_mean))
                m.bias.copy_(tgt - mean_wo_bias)
            elif n == 'spa_att.attn':
                pass  # no bias; lastconv.1 is centred so the pre-sigmoid mean stays moderate


def round_to_fp16(model: nn.Module) -> None:
    with torch.no_grad():
        for t in list(model.parameters()) + list(model.buffers()):
            if t.is_floating_point():
                t.copy_(t.to(torch.float16).to(t.dtype))


def build_fixture_model(pairs) -> banet_ref.BANet2D:
    torch.manual_seed(SEED)
    g = torch.Generator().manual_seed(SEED)
    model = banet_ref.BANet2D()
    init_weights(model, g)
    inputs = _calibration_inputs(pairs)
    for _ in range(3):
        calibrate_bn(model, inputs)
        scale_unnormalised_layers(model, inputs, g)
    calibrate_bn(model, inputs)
    perturb_bn_stats(model, g)
    round_to_fp16(model)
    model.eval()
    return model


# ----------------------------------------------------------------------------------------
# Sanity checks on the activations
# ----------------------------------------------------------------------------------------

def activation_report(model, lp, rp, basic_conv=banet_ref.BasicConv) -> List[str]:
    """Check every activation output (the network's BasicConv, timm BatchNormAct2d, MV2
    parts): not dead, not saturated at ReLU6's 6. Returns problem strings."""
    problems = []
    stats = []
    hooks = []
    for name, m in model.named_modules():
        # BasicConv outputs, and every ReLU6 (MV2 blocks; timm's BatchNormAct2d holds one)
        if isinstance(m, (basic_conv, nn.ReLU6)):
            hooks.append(m.register_forward_hook(
                lambda mod, i, o, name=name: stats.append((name, o.detach()))))
    with torch.no_grad():
        model(lp, rp)
    for h in hooks:
        h.remove()
    worst_zero, worst_sat = 0.0, 0.0
    for name, o in stats:
        zero = (o <= 0).float().mean().item()
        sat = (o >= 6).float().mean().item()
        worst_zero, worst_sat = max(worst_zero, zero), max(worst_sat, sat)
        if zero > 0.9 or sat > 0.5 or o.std().item() < 1e-2:
            problems.append(f'{name}: zero {zero:.2f} saturated {sat:.2f} std {o.std().item():.3g}')
    return problems, len(stats), worst_zero, worst_sat


# ----------------------------------------------------------------------------------------
# Main
# ----------------------------------------------------------------------------------------

def _sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, 'rb') as f:
        for chunk in iter(lambda: f.read(1 << 20), b''):
            h.update(chunk)
    return h.hexdigest()


def _save(tensors: Dict[str, torch.Tensor], path: str, meta: Dict[str, str]) -> None:
    convert_checkpoint.write_safetensors(path, tensors, meta)
    from safetensors.torch import load_file  # the official reader must agree
    back = load_file(path)
    assert list(back) and all(torch.equal(back[k], v) for k, v in tensors.items()), path


def generate(out_dir: str) -> Dict[str, str]:
    """Write all fixture files into out_dir; returns {file: description line}."""
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    os.makedirs(out_dir, exist_ok=True)
    pairs = [make_pair(h, w, s) for _, h, w, s in FIXTURES]
    model = build_fixture_model(pairs)
    summary = collections.OrderedDict()

    # weights: through the real converter, from a DataParallel-style nested checkpoint
    with tempfile.TemporaryDirectory() as tmp:
        pth = os.path.join(tmp, 'fixture_checkpoint.pth')
        torch.save({'epoch': 0, 'state_dict': {'module.' + k: v.clone()
                                               for k, v in model.state_dict().items()}}, pth)
        wpath = os.path.join(out_dir, WEIGHTS_FILE)
        rc = convert_checkpoint.convert_file(pth, wpath, half=True, log=lambda s: None)
        if rc != 0:
            raise SystemExit(f'convert_checkpoint failed with {rc}')
    # the F16 file must reproduce the model exactly
    from safetensors.torch import load_file
    loaded = load_file(wpath)
    sd = model.state_dict()
    for k, v in loaded.items():
        assert torch.equal(v.float(), sd[k].float()), f'F16 weights not lossless at {k}'
    summary[WEIGHTS_FILE] = (f'{len(loaded)} tensors, '
                             f'{sum(v.numel() for v in loaded.values())} values, F16')

    model64 = None
    for (name, h, w, seed), (left, right) in zip(FIXTURES, pairs):
        disp, inter, pads = banet_ref.run_padded(model, left, right, return_intermediates=True)
        lp, _ = banet_ref.pad_to_multiple(left)
        rp, _ = banet_ref.pad_to_multiple(right)
        problems, n_act, worst_zero, worst_sat = activation_report(model, lp, rp)
        if problems:
            raise SystemExit(f'fixture {name}: activations vanish or saturate:\n  '
                             + '\n  '.join(problems))
        if model64 is None:
            import copy
            model64 = copy.deepcopy(model).double()
        disp64 = banet_ref.run_padded(model64, left.double(), right.double())
        f64_err = (disp.double() - disp64).abs().max().item()
        std = disp.std().item()
        attn = inter['attn']
        w_max = inter['up_weights'].max(dim=1).values.mean().item()
        p_max = F.softmax(inter['cost'], 1).max(dim=1).values.mean().item()
        assert std > DISP_STD_MIN, f'fixture {name}: disparity std {std:.3f} px <= {DISP_STD_MIN}'
        assert torch.isfinite(disp).all()
        assert 0.02 < attn.std().item() and attn.min().item() < 0.5 < attn.max().item(), \
            f'fixture {name}: attention map too flat ({attn.min().item()}..{attn.max().item()})'
        assert p_max < 0.95 and w_max < 0.95, f'fixture {name}: softmax nearly one-hot'
        assert f64_err < FP64_TOLERANCE, f'fixture {name}: fp32 vs fp64 differ by {f64_err} px'

        tensors = collections.OrderedDict()
        tensors['left'], tensors['right'] = left, right
        tensors['left_padded'], tensors['right_padded'] = lp, rp
        for k, v in inter.items():
            tensors['disp_padded' if k == 'disp' else k] = v
        tensors['disp'] = disp
        tensors['disp_f64'] = disp64.to(torch.float32)
        top, bottom, pl, pr = pads
        meta = {'height': str(h), 'width': str(w), 'padded_height': str(lp.shape[-2]),
                'padded_width': str(lp.shape[-1]), 'pad_top': str(top), 'pad_bottom': str(bottom),
                'pad_left': str(pl), 'pad_right': str(pr), 'max_disp': str(banet_ref.MAX_DISP),
                'weights': WEIGHTS_FILE, 'seed': f'{SEED}/{seed}',
                'generator': 'tools/make_fixtures.py'}
        fname = f'banet2d_fixture_{name}.safetensors'
        _save(tensors, os.path.join(out_dir, fname), meta)
        summary[fname] = (
            f'{h}x{w} (padded {lp.shape[-2]}x{lp.shape[-1]}): disp mean {disp.mean().item():.3f} '
            f'std {std:.3f} min {disp.min().item():.3f} max {disp.max().item():.3f} px; '
            f'|fp32-fp64| max {f64_err:.2e} px; A in [{attn.min().item():.3f}, '
            f'{attn.max().item():.3f}] std {attn.std().item():.3f}; mean max softmax prob '
            f'{p_max:.3f}, mean max up-weight {w_max:.3f}; {n_act} activations checked '
            f'(worst zero fraction {worst_zero:.2f}, worst saturated {worst_sat:.2f})')
    return summary


def _read_sums(path: str) -> "collections.OrderedDict[str, str]":
    sums = collections.OrderedDict()
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                digest, fname = line.split()
                sums[fname] = digest
    return sums


def run_cli(generate_fn, doc: str, argv=None) -> int:
    """The command line of a fixture generator (this one and make_fixtures_3d.py): writes the
    files ``generate_fn(folder)`` makes and their lines of SHA256SUMS (keeping the other
    generator's lines), or with --check regenerates them elsewhere and compares."""
    ap = argparse.ArgumentParser(description=doc.split('\n\n')[0],
                                 epilog=doc.split('\n\n', 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument('--out', default=os.path.join(here, '..', 'tests', 'data'),
                    help='output folder (default: tests/data of this checkout)')
    ap.add_argument('--check', action='store_true',
                    help='regenerate into a temporary folder and compare with OUT/SHA256SUMS')
    args = ap.parse_args(argv)
    out = os.path.normpath(args.out)
    sums_path = os.path.join(out, 'SHA256SUMS')
    if args.check:
        with tempfile.TemporaryDirectory() as tmp:
            summary = generate_fn(tmp)
            want = _read_sums(sums_path)
            bad = [f for f in summary if want.get(f) != _sha256(os.path.join(tmp, f))]
            for f, line in summary.items():
                print(f'{f}: {line}')
            if bad:
                print('DIFFERENT from ' + sums_path + ': ' + ', '.join(bad))
                return 1
            print('all files identical to ' + sums_path)
            return 0
    summary = generate_fn(out)
    sums = _read_sums(sums_path)
    for fname in summary:
        sums[fname] = _sha256(os.path.join(out, fname))
    with open(sums_path, 'w') as f:
        for fname, digest in sums.items():
            f.write(f'{digest}  {fname}\n')
    for fname, line in summary.items():
        size = os.path.getsize(os.path.join(out, fname))
        print(f'{fname} ({size} bytes): {line}')
    return 0


def main(argv=None) -> int:
    return run_cli(generate, __doc__, argv)


if __name__ == '__main__':
    sys.exit(main())
