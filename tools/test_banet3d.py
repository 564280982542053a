"""Tests of the BANet-3D reference (tools/banet3d_ref.py) and of the converter on BANet-3D
checkpoints (run by hand, not in CI: CI has no torch).

    .venv/bin/python -m pytest tools/test_banet3d.py -q
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
import torch
import torch.nn as nn

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import banet3d_ref  # noqa: E402
import banet_ref  # noqa: E402
import convert_checkpoint  # noqa: E402


@pytest.fixture(scope='module')
def model():
    torch.manual_seed(0)
    return banet3d_ref.BANet3D().eval()


@pytest.fixture(scope='module')
def spec():
    return banet3d_ref.checkpoint_spec()


def _save_pth(path, sd, prefix='module.'):
    torch.save({'state_dict': {prefix + k: v for k, v in sd.items()}}, path)


def test_spec_shapes_of_docs_banet3d(spec):
    """The shapes docs/banet3d.md states, one or more per part."""
    expect = {
        'fnet.deconv32_16.deconv.conv.weight': (160, 96, 4, 4),  # k4 transposed [cin, cout]
        'fnet.deconv16_8.concat.conv.weight': (64, 64, 3, 3),
        'fnet.conv4.conv.weight': (48, 48, 3, 3),
        'stem_2.0.conv.weight': (32, 3, 3, 3),
        'stem_4.1.conv.weight': (48, 48, 3, 3),
        'conv.conv.weight': (48, 96, 3, 3),
        'desc.bias': (48,),
        'corr_stem.conv.weight': (8, 1, 3, 3, 3),
        'corr_stem.bn.running_var': (8,),
        'spa_att.conv0.conv.weight': (64, 96, 3, 3),
        'spa_att.lastconv.1.bias': (64,),
        'spa_att.attn.weight': (1, 64, 5, 5),
        'cost_agg0.gce_4.im_att.0.conv.weight': (96, 96, 1, 1),
        'cost_agg0.gce_4.im_att.1.weight': (8, 96, 1, 1),
        'cost_agg0.downconv3.conv.weight': (48, 32, 3, 3, 3),
        'cost_agg0.conv3.conv.weight': (48, 48, 3, 3, 3),
        'cost_agg1.upconv2.conv.weight': (32, 16, 4, 4, 4),
        'cost_agg1.concat2.conv.weight': (16, 32, 1, 1, 1),
        'cost_agg1.agg2.1.conv.weight': (16, 16, 3, 3, 3),
        'cost_agg1.gce_8_up.im_att.1.bias': (16,),
        'cost_agg1.upconv3.weight': (16, 1, 4, 4, 4),
        'spx_4.0.conv.weight': (32, 96, 3, 3),
        'spx_2.deconv.conv.weight': (32, 32, 4, 4),
        'spx.0.weight': (64, 9, 4, 4),
        'spx.0.bias': (9,),
    }
    for k, shape in expect.items():
        assert spec[k] == shape, k
    assert 'cost_agg0.upconv3.bias' not in spec and 'cost_agg0.upconv3.bn.weight' not in spec
    assert not any(k.startswith(('build_cv.', 'cost_stem.')) for k in spec)


def test_backbone_keys_are_banet2d_s(spec):
    spec2d = banet_ref.checkpoint_spec()
    backbone = [k for k in spec2d if k.startswith('fnet.') and '.deconv' not in k
                and not k.startswith('fnet.conv4')]
    assert backbone and all(spec[k] == spec2d[k] for k in backbone)


def test_forward_shapes(model):
    x = torch.rand(1, 3, 64, 96) * 255
    with torch.no_grad():
        disp, inter = model(x, x.roll(-2, 3), return_intermediates=True)
    assert list(inter) == list(banet3d_ref.INTERMEDIATES)
    assert disp.shape == (1, 1, 64, 96)
    assert inter['corr'].shape == (1, 1, 48, 16, 24)
    assert inter['cv'].shape == (1, 8, 48, 16, 24)
    assert inter['agg0'].shape == inter['agg1'].shape == (1, 1, 48, 16, 24)
    assert inter['cost'].shape == (1, 48, 16, 24)
    assert inter['f32_left'].shape == (1, 160, 2, 3)
    with pytest.raises(ValueError):
        banet3d_ref.BANet3D(max_disp=80)  # D = 20 does not halve three times


def test_norm_correlation_matches_formula():
    g = torch.Generator().manual_seed(1)
    left, right = torch.randn(2, 6, 3, 7, generator=g), torch.randn(2, 6, 3, 7, generator=g)
    got = banet3d_ref.norm_correlation_volume(left, right, 10)  # planes 7..9: no x >= d
    want = torch.zeros(2, 1, 10, 3, 7)
    for b in range(2):
        for d in range(10):
            for y in range(3):
                for x in range(d, 7):
                    l, r = left[b, :, y, x], right[b, :, y, x - d]
                    want[b, 0, d, y, x] = ((l / (l.norm() + 1e-5)) * (r / (r.norm() + 1e-5))).mean()
    assert torch.allclose(got, want, atol=1e-6)


def test_excitation_uses_sigmoid_and_broadcasts_over_d():
    gce = banet3d_ref.GuidedExcitation(2, 3)
    gce.im_att = nn.Identity()  # G(F) = F: the excitation is then cv * sigmoid(F)
    cv = torch.randn(1, 3, 4, 2, 5)
    feat = torch.randn(1, 3, 2, 5)
    assert torch.allclose(gce(cv, feat), cv * torch.sigmoid(feat)[:, :, None])


def test_leaky_relu_not_relu6():
    conv = banet3d_ref.BasicConv(1, 1, 1).eval()
    nn.init.ones_(conv.conv.weight)
    x = torch.tensor([[[[-100.0, 100.0]]]])
    y = conv(x)  # BN at its defaults: y = x / sqrt(1 + eps)
    assert y[0, 0, 0, 0].item() == pytest.approx(-1.0, rel=1e-4)  # 0.01 * -100
    assert y[0, 0, 0, 1].item() == pytest.approx(100.0, rel=1e-4)  # not clipped at 6


def test_convert_banet3d_and_detect_it(tmp_path, model, spec):
    from safetensors import safe_open
    pth = tmp_path / 'banet3d.pth'
    _save_pth(pth, model.state_dict())
    out = tmp_path / 'banet3d.safetensors'
    notes = []
    assert convert_checkpoint.convert_file(str(pth), str(out), log=notes.append) == 0
    assert any('network: banet-3d (from its keys)' in n for n in notes)
    with safe_open(str(out), 'pt') as f:
        assert set(f.keys()) == set(spec)
        meta = f.metadata()
    assert meta['model'] == 'banet-3d' and meta['num_disp'] == '48'


def test_convert_rejects_mixed_and_unknown_key_sets(tmp_path, model):
    sd = dict(model.state_dict())
    sd['cost_stem.conv.weight'] = torch.zeros(32, 48, 3, 3)  # a BANet-2D-only key
    _save_pth(tmp_path / 'mixed.pth', sd)
    errs = []
    assert convert_checkpoint.convert_file(str(tmp_path / 'mixed.pth'), None, log=lambda s: None,
                                           err=errs.append) == 1
    assert 'a mixed key set' in errs[0] and 'cost_stem.conv.weight' in errs[0], errs
    _save_pth(tmp_path / 'other.pth', {'encoder.weight': torch.zeros(3)})
    errs = []
    assert convert_checkpoint.convert_file(str(tmp_path / 'other.pth'), None, log=lambda s: None,
                                           err=errs.append) == 1
    assert 'neither BANet-2D nor BANet-3D' in errs[0] and 'encoder.weight' in errs[0]


def test_banet3d_checked_as_banet2d_names_the_first_difference(tmp_path, model):
    """The issue's example: with --network banet-2d, the spx_4 shape is among the complaints."""
    pth = tmp_path / 'banet3d.pth'
    _save_pth(pth, model.state_dict())
    r = subprocess.run([sys.executable, os.path.join(HERE, 'convert_checkpoint.py'), str(pth),
                        '--check-only', '--network', 'banet-2d'], capture_output=True, text=True)
    assert r.returncode == 1, r.stdout + r.stderr
    assert 'does not match banet-2d' in r.stderr
    assert 'spx_4.0.conv.weight: expected [32, 64, 3, 3], got [32, 96, 3, 3]' in r.stderr


def test_truncated_banet3d_is_refused(tmp_path, model):
    sd = {k: v for i, (k, v) in enumerate(model.state_dict().items()) if i % 7}
    _save_pth(tmp_path / 'trunc.pth', sd)
    errs = []
    assert convert_checkpoint.convert_file(str(tmp_path / 'trunc.pth'), None, log=lambda s: None,
                                           err=errs.append) == 1
    assert 'does not match banet-3d' in errs[0] and any('missing keys' in e for e in errs)


def test_macs_match_the_papers_count():
    """The paper gives 85 G MACs at 960x540, counting transposed convs at output resolution.
    The hourglass is where they go, so this pins its structure (how many convs per level)."""
    macs = banet3d_ref.count_macs(banet3d_ref.BANet3D(), 544, 960, transposed_at='output')
    total = sum(macs.values()) / 1e9
    print({k: round(v / 1e9, 2) for k, v in macs.items()}, total)
    assert total == pytest.approx(85, rel=0.05)  # the paper's figure is rounded, at 540 rows


DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'data')


def test_fixtures_reproduce_with_reference():
    """tests/data/banet3d_fixture_*: the weights load into the reference with every key, and
    running the pairs gives the stored disparity (1e-3 px: float32 across torch builds) and,
    at 64x96, every stored intermediate."""
    from safetensors import safe_open
    from safetensors.torch import load_file
    wpath = os.path.join(DATA, 'banet3d_fixture_weights.safetensors')
    if not os.path.exists(wpath):
        pytest.skip('no tests/data/banet3d_fixture_weights.safetensors')
    with safe_open(wpath, 'pt') as f:
        assert f.metadata()['model'] == 'banet-3d'
    w = load_file(wpath)
    assert all(v.dtype == torch.float16 for v in w.values())
    m = banet3d_ref.BANet3D().eval()
    res = m.load_state_dict({k: v.float() for k, v in w.items()}, strict=False)
    assert not res.unexpected_keys
    assert all(k.endswith('num_batches_tracked') for k in res.missing_keys)
    for name in ('64x96', '70x100', '75x209'):
        fx = load_file(os.path.join(DATA, f'banet3d_fixture_{name}.safetensors'))
        with torch.no_grad():
            disp, inter, _ = banet_ref.run_padded(m, fx['left'], fx['right'], True)
        assert torch.equal(banet_ref.pad_to_multiple(fx['left'])[0], fx['left_padded'])
        assert (disp - fx['disp']).abs().max().item() < 1e-3
        assert (fx['disp'] - fx['disp_f64']).abs().max().item() < 1e-3
        assert fx['disp'].std().item() > 1.0
        if name == '64x96':
            for k in banet3d_ref.INTERMEDIATES:
                ref = fx['disp_padded' if k == 'disp' else k]
                assert torch.allclose(inter[k], ref, rtol=1e-3, atol=1e-3), (name, k)
        else:
            assert 'cv' not in fx
