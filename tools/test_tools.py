"""Tests of the Python tools (run by hand, not in CI: CI has no torch).

    .venv/bin/python -m pytest tools/test_tools.py -q
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys

import pytest
import torch
import torch.nn as nn

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import banet_ref  # noqa: E402
import convert_checkpoint  # noqa: E402

DATA = os.path.join(HERE, '..', 'tests', 'data')


@pytest.fixture(scope='module')
def model():
    torch.manual_seed(0)
    return banet_ref.BANet2D().eval()


@pytest.fixture(scope='module')
def spec():
    return banet_ref.checkpoint_spec()


def _save_pth(path, sd, prefix='module.', nest='state_dict'):
    d = {prefix + k: v for k, v in sd.items()}
    torch.save({nest: d, 'epoch': 7} if nest else d, path)


# ---------------------------------------------------------------------------- spec / model

def test_spec_keys_and_shapes(spec):
    assert len(spec) == 1079
    assert not any(k.endswith('num_batches_tracked') for k in spec)
    expect = {
        'fnet.conv_stem.weight': (32, 3, 3, 3),
        'fnet.bn1.running_var': (32,),
        'fnet.block0.0.conv_dw.weight': (32, 1, 3, 3),
        'fnet.block3.3.0.conv_pw.weight': (192, 32, 1, 1),
        'fnet.block3.4.2.conv_pwl.weight': (96, 576, 1, 1),
        'fnet.block4.2.conv_pwl.weight': (160, 960, 1, 1),
        'fnet.deconv32_16.deconv.conv.weight': (160, 96, 3, 3),   # transposed: [cin, cout, k, k]
        'fnet.deconv32_16.concat.conv.weight': (192, 192, 3, 3),
        'fnet.conv4.conv.weight': (32, 48, 3, 3),
        'stem_4.1.conv.weight': (32, 32, 3, 3),
        'build_cv.desc.bias': (32,),
        'build_cv.reduce_mean.weight': (1, 32, 1, 1),
        'cost_stem.conv.weight': (32, 48, 3, 3),
        'spa_att.attn.weight': (1, 32, 5, 5),
        'cost_agg0.conv2.5.pwliner.0.weight': (64, 256, 1, 1),
        'cost_agg1.conv4.7.dwconv.0.weight': (512, 1, 3, 3),
        'cost_agg1.att4.im_att.1.weight': (128, 192, 1, 1),
        'cost_agg0.conv5.0.weight': (128, 64, 3, 3),
        'cost_agg0.conv_final.weight': (48, 32, 1, 1),
        'spx.0.weight': (32, 9, 4, 4),
        'spx.0.bias': (9,),
        'spx_2.deconv.conv.weight': (32, 16, 3, 3),
    }
    for k, shape in expect.items():
        assert spec[k] == shape, k
    assert not any(k.startswith('fnet.block3.0.') or k.startswith('fnet.blocks.') for k in spec)


def test_model_state_dict_equals_spec(model, spec):
    sd = {k: tuple(v.shape) for k, v in model.state_dict().items()
          if not k.endswith('num_batches_tracked')}
    assert sd == dict(spec)
    assert banet_ref.count_parameters(model) == 5456649


def test_forward_shapes(model):
    x = torch.rand(1, 3, 64, 96) * 255
    with torch.no_grad():
        disp, inter = model(x, x.roll(-2, 3), return_intermediates=True)
    assert disp.shape == (1, 1, 64, 96)
    assert list(inter) == list(banet_ref.INTERMEDIATES)
    assert inter['corr'].shape == (1, 48, 16, 24)
    assert inter['agg0'].shape == inter['agg1'].shape == (1, 48, 16, 24)
    assert inter['up_weights'].shape == (1, 9, 64, 96)
    with pytest.raises(ValueError):
        model(torch.zeros(1, 3, 70, 100), torch.zeros(1, 3, 70, 100))


def test_correlation_matches_formula():
    cv = banet_ref.CostVolume()
    cv.conv, cv.desc = nn.Identity(), nn.Identity()
    g = torch.Generator().manual_seed(1)
    left, right = torch.randn(2, 32, 3, 7, generator=g), torch.randn(2, 32, 3, 7, generator=g)
    got = cv(left, right, 10)  # 10 > width 7: planes 7..9 are zero
    want = torch.zeros(2, 10, 3, 7)
    for d in range(10):
        for x in range(d, 7):
            want[:, d, :, x] = (left[:, :, :, x] * right[:, :, :, x - d]).mean(1)
    assert torch.allclose(got, want, atol=1e-6)


def test_context_upsample_matches_formula():
    g = torch.Generator().manual_seed(2)
    d0 = torch.rand(1, 1, 3, 4, generator=g) * 10
    w = torch.softmax(torch.randn(1, 9, 12, 16, generator=g), 1)
    got = banet_ref.context_upsample(d0, w)
    want = torch.zeros(1, 1, 12, 16)
    for y in range(12):
        for x in range(16):
            s = 0.0
            for k in range(9):
                i, j = y // 4 + k // 3 - 1, x // 4 + k % 3 - 1
                if 0 <= i < 3 and 0 <= j < 4:
                    s += w[0, k, y, x].item() * d0[0, 0, i, j].item()
            want[0, 0, y, x] = s
    assert torch.allclose(got, want, atol=1e-5)


def test_padding():
    assert banet_ref.padding_for(70, 100) == (13, 13, 14, 14)
    assert banet_ref.padding_for(75, 209) == (10, 11, 7, 8)
    assert banet_ref.padding_for(64, 96) == (0, 0, 0, 0)
    x = torch.arange(2 * 3 * 5, dtype=torch.float32).reshape(1, 2, 3, 5)
    xp, pads = banet_ref.pad_to_multiple(x, 4)
    assert pads == (0, 1, 1, 2) and xp.shape == (1, 2, 4, 8)
    assert torch.equal(xp[..., 3, 1:6], x[..., 2, :])       # bottom row replicated
    assert torch.equal(xp[..., 1:3, 0], x[..., 1:3, 0])     # left column replicated
    assert torch.equal(xp[..., 0:3, 7], x[..., :, 4])       # right column replicated
    assert torch.equal(banet_ref.crop(xp, pads), x)


# ---------------------------------------------------------------------------- converter

def test_convert_roundtrip_fp32_and_fp16(tmp_path, model, spec):
    from safetensors import safe_open
    from safetensors.torch import load_file
    sd = model.state_dict()
    pth = tmp_path / 'ckpt.pth'
    _save_pth(pth, sd, 'module.', 'model')
    for half in (False, True):
        out = tmp_path / f'out{int(half)}.safetensors'
        assert convert_checkpoint.convert_file(str(pth), str(out), half=half, log=lambda s: None) == 0
        got = load_file(str(out))
        assert list(got) == list(spec)  # the file lists tensors in spec order
        for k in spec:
            want = sd[k].half() if half else sd[k].float()
            assert got[k].dtype == want.dtype and torch.equal(got[k], want), k
        with safe_open(str(out), 'pt') as f:
            meta = f.metadata()
        assert meta['model'] == 'banet-2d' and meta['num_disp'] == '48'
        assert meta['dtype'] == ('F16' if half else 'F32')


def test_convert_bare_dict_without_prefix_or_counters(tmp_path, model):
    sd = {k: v for k, v in model.state_dict().items() if not k.endswith('num_batches_tracked')}
    pth = tmp_path / 'bare.pth'
    _save_pth(pth, sd, '', None)
    assert convert_checkpoint.convert_file(str(pth), None, log=lambda s: None) == 0


def test_convert_block3_alias(tmp_path, model):
    sd = {}
    for k, v in model.state_dict().items():
        k = k.replace('fnet.block3.3.', 'fnet.block3.0.').replace('fnet.block3.4.', 'fnet.block3.1.')
        sd[k] = v
    pth = tmp_path / 'alias.pth'
    _save_pth(pth, sd)
    notes = []
    assert convert_checkpoint.convert_file(str(pth), None, log=notes.append) == 0
    assert any('renamed fnet.block3' in n for n in notes)


def test_convert_rejects_missing_extra_misshaped(tmp_path, model):
    """The issue's acceptance check: one missing, one extra and one mis-shaped key,
    `module.` prefixed; all three are named and the exit code is non-zero."""
    sd = dict(model.state_dict())
    del sd['cost_agg1.conv_final.bias']
    sd['cost_agg1.conv_final2.weight'] = torch.zeros(48, 32, 1, 1)
    sd['spa_att.attn.weight'] = torch.zeros(1, 32, 3, 3)
    pth = tmp_path / 'bad.pth'
    _save_pth(pth, sd)
    out = tmp_path / 'bad.safetensors'
    r = subprocess.run([sys.executable, os.path.join(HERE, 'convert_checkpoint.py'), str(pth),
                        str(out)], capture_output=True, text=True)
    assert r.returncode == 1, r.stdout + r.stderr
    assert 'cost_agg1.conv_final.bias' in r.stderr
    assert 'cost_agg1.conv_final2.weight' in r.stderr
    assert 'spa_att.attn.weight: expected [1, 32, 5, 5], got [1, 32, 3, 3]' in r.stderr
    assert 'missing keys (1)' in r.stderr and 'unexpected keys (1)' in r.stderr
    assert 'mis-shaped keys (1)' in r.stderr
    assert not out.exists()


def test_convert_other_problems(tmp_path, model):
    sd = dict(model.state_dict())
    sd['fnet.conv_stem.weight'] = sd['fnet.conv_stem.weight'].clone()
    sd['fnet.conv_stem.weight'][0, 0, 0, 0] = float('nan')
    sd['stem_2.0.conv.weight'] = torch.zeros(16, 3, 3, 3, dtype=torch.int32)
    sd['not_a_bn.num_batches_tracked'] = torch.tensor(3)
    pth = tmp_path / 'bad2.pth'
    _save_pth(pth, sd)
    errs = []
    assert convert_checkpoint.convert_file(str(pth), None, log=lambda s: None, err=errs.append) == 1
    text = '\n'.join(errs)
    assert 'fnet.conv_stem.weight: 1 non-finite values' in text
    assert 'stem_2.0.conv.weight: dtype torch.int32' in text
    assert 'not_a_bn.num_batches_tracked' in text
    # no state dict at all
    torch.save({'epoch': 1, 'optimizer': [1, 2]}, tmp_path / 'empty.pth')
    errs = []
    assert convert_checkpoint.convert_file(str(tmp_path / 'empty.pth'), None,
                                           log=lambda s: None, err=errs.append) == 1
    assert 'no state dict found' in errs[0]
    # unreadable file
    (tmp_path / 'junk.pth').write_bytes(b'not a checkpoint')
    assert convert_checkpoint.convert_file(str(tmp_path / 'junk.pth'), None,
                                           log=lambda s: None, err=lambda s: None) == 2


def test_write_safetensors_is_deterministic(tmp_path):
    from safetensors.torch import load_file
    t = {'b': torch.arange(6, dtype=torch.float32).reshape(2, 3), 'a': torch.ones(3).half()}
    meta = {'z': '1', 'a': '2'}
    p1, p2 = tmp_path / '1.safetensors', tmp_path / '2.safetensors'
    convert_checkpoint.write_safetensors(str(p1), t, meta)
    convert_checkpoint.write_safetensors(str(p2), dict(t), dict(meta))
    assert p1.read_bytes() == p2.read_bytes()
    assert (8 + int.from_bytes(p1.read_bytes()[:8], 'little')) % 8 == 0
    back = load_file(str(p1))
    assert torch.equal(back['b'], t['b']) and torch.equal(back['a'], t['a'])


# ---------------------------------------------------------------------------- fixtures

def _fixture_files():
    sums = os.path.join(DATA, 'SHA256SUMS')
    if not os.path.exists(sums):
        pytest.skip('no tests/data/SHA256SUMS')
    with open(sums) as f:
        return [line.split() for line in f if line.strip()]


def test_fixture_checksums():
    for digest, name in _fixture_files():
        with open(os.path.join(DATA, name), 'rb') as f:
            assert hashlib.sha256(f.read()).hexdigest() == digest, name


def test_fixtures_reproduce_with_reference():
    from safetensors.torch import load_file
    _fixture_files()
    m = banet_ref.BANet2D().eval()
    w = load_file(os.path.join(DATA, 'banet2d_fixture_weights.safetensors'))
    assert all(v.dtype == torch.float16 for v in w.values())
    res = m.load_state_dict({k: v.float() for k, v in w.items()}, strict=False)
    assert not res.unexpected_keys
    assert all(k.endswith('num_batches_tracked') for k in res.missing_keys)
    for name in ('64x96', '70x100', '75x209'):
        fx = load_file(os.path.join(DATA, f'banet2d_fixture_{name}.safetensors'))
        disp, inter, pads = banet_ref.run_padded(m, fx['left'], fx['right'], True)
        assert torch.equal(banet_ref.pad_to_multiple(fx['left'])[0], fx['left_padded'])
        assert disp.shape == fx['disp'].shape
        assert (disp - fx['disp']).abs().max().item() < 1e-3
        assert (fx['disp'] - fx['disp_f64']).abs().max().item() < 1e-3
        assert fx['disp'].std().item() > 1.0
        for k in banet_ref.INTERMEDIATES:
            ref = fx['disp_padded' if k == 'disp' else k]
            assert torch.allclose(inter[k], ref, rtol=1e-3, atol=1e-3), (name, k)
