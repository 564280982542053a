#!/usr/bin/env python3
"""Generate the golden-test fixtures for BANet-3D under tests/data/.

    make_fixtures_3d.py [--out tests/data] [--check]

Writes (safetensors, as make_fixtures.py's BANet-2D files):

  banet3d_fixture_weights.safetensors   seeded random BANet-3D weights, the authors' full key
        set (588 tensors, num_batches_tracked dropped), F16 and lossless (every value rounded
        to float16 before the reference ran in float32), written by
        tools/convert_checkpoint.py --half from a `module.`-prefixed checkpoint nested under
        `state_dict` (the network detected from its keys: metadata model=banet-3d).
  banet3d_fixture_64x96.safetensors     a 64x96 pair (no padding), with every intermediate
  banet3d_fixture_70x100.safetensors    a 70x100 pair (padded to 96x128), disparity only
  banet3d_fixture_75x209.safetensors    a 75x209 pair (padded to 96x224, asymmetric: W/4 =
                                        56 >= D), disparity only
        F32 tensors, batch 1: left, right [1,3,H,W] (RGB integers in [0,255]), left_padded,
        right_padded, disp [1,1,H,W] (float32 run), disp_f64 (the float64 run, stored as
        F32); the 64x96 file also holds banet3d_ref.INTERMEDIATES at the padded resolution
        (f4_left ... up_weights; the volumes corr [1,1,D,H/4,W/4], cv [1,8,D,H/4,W/4], agg0,
        agg1 [1,1,D,H/4,W/4]) and disp_padded. The larger pairs keep only what their golden
        checks (the disparity; padding and cropping), so tests/data stays under 40 MB.
        header metadata: network, height, width, padded_height, padded_width, pad_top,
        pad_bottom, pad_left, pad_right, max_disp, weights, seed, generator.

The images are make_fixtures.py's pairs (6 px background, 15 px foreground). The weights
are shaped as make_fixtures.py shapes BANet-2D's: BatchNorm statistics calibrated on the
three pairs and perturbed, and the layers without a BatchNorm after them scaled from their
outputs (the attention's last convs, each excitation's pre-sigmoid guide, each hourglass's
last transposed conv: the cost logits over D, spx.0), so that A spreads over (0, 1), the
guides are neither 0 nor 1, the 48 cost logits at a pixel are neither flat nor one-hot and
the disparity varies across the image (checked before anything is written).

Deterministic: fixed seeds, one CPU thread, deterministic algorithms (--check verifies the
files against SHA256SUMS without writing).
"""

from __future__ import annotations

import collections
import copy
import os
import sys
import tempfile
from typing import Dict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402

import banet3d_ref  # noqa: E402
import banet_ref  # noqa: E402
import convert_checkpoint  # noqa: E402
import make_fixtures as fx  # noqa: E402

SEED = 20250602
WEIGHTS_FILE = 'banet3d_fixture_weights.safetensors'
WITH_INTERMEDIATES = '64x96'
# Spread of the 48 cost logits at a pixel: 1.0 keeps the float32 reference within ~2e-4 px
# of float64 (1.5: 4e-4, 3.0: 5e-4, of the golden's 1e-3) while the softmax over D peaks at
# about 3x the uniform 1/48.
COST_LOGIT_STD = 1.0
GUIDE_STD = 1.0        # spread of an excitation's pre-sigmoid guide
FP64_TOLERANCE = 5e-4  # the float32 reference must agree with float64 to this (px)


def _unnormalised_layers(model: banet3d_ref.BANet3D):
    """name -> (kind) of the layers no BatchNorm follows whose scale decides the numbers."""
    layers = collections.OrderedDict([('spa_att.lastconv.1', 'centred'),
                                      ('spa_att.attn', 'attention'), ('spx.0', 'logits')])
    for branch in ('cost_agg0', 'cost_agg1'):
        for name, _ in getattr(model, branch).named_children():
            if name.startswith('gce_'):
                layers[f'{branch}.{name}.im_att.1'] = 'guide'
        layers[f'{branch}.upconv3'] = 'cost'
    return layers


def scale_unnormalised_layers(model: banet3d_ref.BANet3D, inputs, g: torch.Generator) -> None:
    layers = _unnormalised_layers(model)
    outs = fx._capture(model, inputs, list(layers))
    mods = dict(model.named_modules())
    with torch.no_grad():
        for name, kind in layers.items():
            m, ys = mods[name], outs[name]
            flat = torch.cat([y.transpose(0, 1).reshape(y.shape[1], -1) for y in ys], 1)
            if kind == 'cost':  # one channel [1, 1, D, h, w]: softmax sees the spread over D
                spread = torch.cat([y.std(dim=2).flatten() for y in ys]).mean()
                s = COST_LOGIT_STD / max(spread.item(), 1e-6)
            elif kind == 'logits':  # spx.0: spread over the 9 channels at each pixel
                spread = torch.cat([y.std(dim=1).flatten() for y in ys]).mean()
                s = 1.2 / max(spread.item(), 1e-6)
            else:
                target = {'centred': 1.0, 'attention': 1.6, 'guide': GUIDE_STD}[kind]
                s = target / max(flat.std(dim=1).mean().item(), 1e-6)
            m.weight.mul_(s)
            if m.bias is None:
                continue
            mean_wo_bias = (flat.mean(dim=1) - m.bias) * s
            if kind == 'centred':
                target_mean = torch.zeros_like(mean_wo_bias)
            elif kind == 'guide':  # sigmoid around 0.5..0.8: excites without closing the gate
                target_mean = 0.5 * torch.rand(mean_wo_bias.shape, generator=g)
            else:
                target_mean = mean_wo_bias + 0.1 * torch.randn(mean_wo_bias.shape, generator=g)
            m.bias.copy_(target_mean - mean_wo_bias)


def build_fixture_model(pairs) -> banet3d_ref.BANet3D:
    torch.manual_seed(SEED)
    g = torch.Generator().manual_seed(SEED)
    model = banet3d_ref.BANet3D()
    fx.init_weights(model, g)
    inputs = fx._calibration_inputs(pairs)
    for _ in range(3):
        fx.calibrate_bn(model, inputs)
        scale_unnormalised_layers(model, inputs, g)
    fx.calibrate_bn(model, inputs)
    fx.perturb_bn_stats(model, g)
    fx.round_to_fp16(model)
    model.eval()
    return model


def _check_numbers(name: str, disp, inter, f64_err: float) -> str:
    """Assert the fixture exercises what its golden test checks; returns a summary."""
    std = disp.std().item()
    attn = inter['attn']
    p_max = F.softmax(inter['cost'], 1).max(dim=1).values.mean().item()
    w_max = inter['up_weights'].max(dim=1).values.mean().item()
    assert std > fx.DISP_STD_MIN, f'fixture {name}: disparity std {std:.3f} px'
    assert torch.isfinite(disp).all()
    assert 0.02 < attn.std().item() and attn.min().item() < 0.5 < attn.max().item(), \
        f'fixture {name}: attention map too flat ({attn.min().item()}..{attn.max().item()})'
    assert p_max < 0.95 and w_max < 0.95, f'fixture {name}: softmax nearly one-hot'
    assert p_max > 2.0 / inter['cost'].shape[1], f'fixture {name}: softmax over D nearly flat'
    assert f64_err < FP64_TOLERANCE, f'fixture {name}: fp32 vs fp64 differ by {f64_err} px'
    return (f'disp mean {disp.mean().item():.3f} std {std:.3f} min {disp.min().item():.3f} '
            f'max {disp.max().item():.3f} px; |fp32-fp64| max {f64_err:.2e} px; A in '
            f'[{attn.min().item():.3f}, {attn.max().item():.3f}] std {attn.std().item():.3f}; '
            f'mean max softmax prob over D {p_max:.3f}, mean max up-weight {w_max:.3f}')


def generate(out_dir: str) -> Dict[str, str]:
    """Write the BANet-3D fixture files into out_dir; returns {file: description line}."""
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    os.makedirs(out_dir, exist_ok=True)
    pairs = [fx.make_pair(h, w, s) for _, h, w, s in fx.FIXTURES]
    model = build_fixture_model(pairs)
    summary = collections.OrderedDict()

    with tempfile.TemporaryDirectory() as tmp:
        pth = os.path.join(tmp, 'fixture_checkpoint.pth')
        torch.save({'epoch': 0, 'state_dict': {'module.' + k: v.clone()
                                               for k, v in model.state_dict().items()}}, pth)
        wpath = os.path.join(out_dir, WEIGHTS_FILE)
        rc = convert_checkpoint.convert_file(pth, wpath, half=True, log=lambda s: None)
        if rc != 0:
            raise SystemExit(f'convert_checkpoint failed with {rc}')
    from safetensors import safe_open
    from safetensors.torch import load_file
    loaded = load_file(wpath)
    with safe_open(wpath, 'pt') as f:
        network = f.metadata().get('model')
    assert network == 'banet-3d', f'the converter took the fixture checkpoint for {network}'
    sd = model.state_dict()
    for k, v in loaded.items():
        assert torch.equal(v.float(), sd[k].float()), f'F16 weights not lossless at {k}'
    summary[WEIGHTS_FILE] = (f'{len(loaded)} tensors, '
                             f'{sum(v.numel() for v in loaded.values())} values, F16')

    model64 = copy.deepcopy(model).double()
    for (name, h, w, seed), (left, right) in zip(fx.FIXTURES, pairs):
        disp, inter, pads = banet_ref.run_padded(model, left, right, return_intermediates=True)
        lp, _ = banet_ref.pad_to_multiple(left)
        rp, _ = banet_ref.pad_to_multiple(right)
        problems, n_act, worst_zero, _ = fx.activation_report(model, lp, rp,
                                                              banet3d_ref.BasicConv)
        if problems:
            raise SystemExit(f'fixture {name}: activations vanish or saturate:\n  '
                             + '\n  '.join(problems))
        disp64 = banet_ref.run_padded(model64, left.double(), right.double())
        f64_err = (disp.double() - disp64).abs().max().item()
        line = _check_numbers(name, disp, inter, f64_err)

        tensors = collections.OrderedDict()
        tensors['left'], tensors['right'] = left, right
        tensors['left_padded'], tensors['right_padded'] = lp, rp
        if name == WITH_INTERMEDIATES:
            for k, v in inter.items():
                tensors['disp_padded' if k == 'disp' else k] = v.contiguous()
        tensors['disp'] = disp
        tensors['disp_f64'] = disp64.to(torch.float32)
        top, bottom, pl, pr = pads
        meta = {'network': 'banet-3d', 'height': str(h), 'width': str(w),
                'padded_height': str(lp.shape[-2]), 'padded_width': str(lp.shape[-1]),
                'pad_top': str(top), 'pad_bottom': str(bottom), 'pad_left': str(pl),
                'pad_right': str(pr), 'max_disp': str(model.max_disp), 'weights': WEIGHTS_FILE,
                'seed': f'{SEED}/{seed}', 'generator': 'tools/make_fixtures_3d.py'}
        fname = f'banet3d_fixture_{name}.safetensors'
        fx._save(tensors, os.path.join(out_dir, fname), meta)
        summary[fname] = (f'{h}x{w} (padded {lp.shape[-2]}x{lp.shape[-1]}): {line}; '
                          f'{n_act} activations checked (worst zero fraction {worst_zero:.2f})')
    return summary


def main(argv=None) -> int:
    return fx.run_cli(generate, __doc__, argv)


if __name__ == '__main__':
    sys.exit(main())
