"""Tests of the synthetic data generator and the training script (by hand, not in CI: CI has
no torch).

    .venv/bin/python -m pytest tools/test_synth_train.py -q
"""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import banet_ref  # noqa: E402
import synth_stereo  # noqa: E402
import train  # noqa: E402

NO_TEXTURES = synth_stereo.NaturalImages('/nonexistent')  # procedural textures only


def test_pair_is_deterministic_by_seed():
    a = synth_stereo.generate_pair(3, 64, 128, 40.0, NO_TEXTURES)
    b = synth_stereo.generate_pair(3, 64, 128, 40.0, NO_TEXTURES)
    c = synth_stereo.generate_pair(4, 64, 128, 40.0, NO_TEXTURES)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    assert not np.array_equal(a[2], c[2])


def test_disparity_range_and_finiteness():
    for seed in range(6):
        _, _, disp = synth_stereo.generate_pair(seed, 64, 160, 120.0, NO_TEXTURES)
        assert np.isfinite(disp).all()
        assert disp.min() >= 0.0
        # Objects flatten to a constant plane when their slope would leave [0, max]; the
        # background's curvature term may add a little, hence the 5 % margin.
        assert disp.max() <= 120.0 * 1.05


def test_right_view_is_left_view_seen_through_the_disparity():
    """Where a left pixel is visible in the right view (the right view's surface at x - d has
    the same disparity), the colours agree: the geometry of the two renders is consistent."""
    rng = np.random.default_rng(11)
    h, w = 96, 192
    layers, _ = synth_stereo.make_scene(rng, h, w, 48.0, NO_TEXTURES)
    for layer in layers:
        layer.highlight = None  # highlights move between the views on purpose
    left, disp_l = synth_stereo.render_view(layers, h, w, right=False)
    right, disp_r = synth_stereo.render_view(layers, h, w, right=True)
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
    xr = xs - disp_l
    inside = xr >= 1
    xr_i = np.clip(np.round(xr).astype(int), 0, w - 1)
    visible = inside & (np.abs(disp_r[ys.astype(int), xr_i] - disp_l) < 0.25)
    import cv2
    warped = cv2.remap(right.astype(np.float32), xr.astype(np.float32), ys, cv2.INTER_LINEAR)
    err = np.abs(warped - left).max(axis=2)[visible]
    assert visible.mean() > 0.5
    # Bilinear resampling of a texture twice (once per view) differs by a fraction of the
    # local contrast; occlusion edges blend a pixel or two. The median stays tiny, and a
    # sign or offset error in the right view's mapping would make it ~0.2 or more.
    assert np.median(err) < 0.02
    assert np.mean(err < 0.1) > 0.9


def test_pfm_roundtrip(tmp_path):
    plane = np.arange(12, dtype=np.float32).reshape(3, 4) * 0.5
    plane[1, 2] = np.inf
    path = str(tmp_path / 'd.pfm')
    synth_stereo.write_pfm(path, plane)
    back = synth_stereo.read_pfm(path)
    assert np.array_equal(back, plane)


def test_loss_ignores_unknown_and_out_of_range_gt():
    gt = torch.tensor([[[[10.0, 0.0, float('inf'), 250.0]]]])
    disp = torch.tensor([[[[12.0, 99.0, 99.0, 99.0]]]])
    d0 = torch.full((1, 1, 1, 1), 3.0)  # bilinear x4 of a constant 3 is 12 everywhere
    # Only the first pixel counts: SmoothL1(2) = 1.5 for both terms.
    assert train.stereo_loss(disp, d0, gt).item() == pytest.approx(0.3 * 1.5 + 1.0 * 1.5)
    e, bad, n = train.error_stats(disp, gt)
    assert (e, bad, n) == (2.0, 0, 1)


def _tiny_dataset(root):
    args = synth_stereo.main(['--out', str(root), '--train', '3', '--test', '1', '--height', '64',
                              '--width', '128', '--max-disp', '30', '--jobs', '1', '--quiet',
                              '--textures', '/nonexistent'])
    assert args == 0


def _weights(run):
    state = torch.load(os.path.join(run, 'checkpoint.pt'), weights_only=False)
    return state['step'], state['model']


def test_resume_continues_exactly(tmp_path):
    """Two steps in one go and one step, stop, one more step give the same weights."""
    _tiny_dataset(tmp_path / 'data')
    common = ['--data', str(tmp_path / 'data'), '--steps', '2', '--batch', '1', '--crop', '64',
              '96', '--threads', '1', '--eval-every', '1000', '--print-every', '1000']
    torch.use_deterministic_algorithms(True)
    try:
        assert train.main(common + ['--run', str(tmp_path / 'a')]) == 0
        # --stop-after-minutes tiny: the piece ends after its first step.
        assert train.main(common + ['--run', str(tmp_path / 'b'), '--stop-after-minutes',
                                    '1e-6']) == 0
        assert _weights(tmp_path / 'b')[0] == 1
        assert train.main(common + ['--run', str(tmp_path / 'b')]) == 0
    finally:
        torch.use_deterministic_algorithms(False)
    step_a, wa = _weights(tmp_path / 'a')
    step_b, wb = _weights(tmp_path / 'b')
    assert step_a == step_b == 2
    for k in wa:
        assert torch.equal(wa[k], wb[k]), k
    assert os.path.exists(tmp_path / 'b' / 'curve.png')


def test_resume_refuses_another_schedule(tmp_path):
    _tiny_dataset(tmp_path / 'data')
    common = ['--data', str(tmp_path / 'data'), '--run', str(tmp_path / 'r'), '--batch', '1',
              '--crop', '64', '96', '--threads', '1', '--eval-every', '1000']
    assert train.main(common + ['--steps', '1']) == 0
    with pytest.raises(SystemExit, match='schedule'):
        train.main(common + ['--steps', '5'])


def test_init_starts_from_a_model(tmp_path):
    """--init loads a safetensors model: after one step at a negligible learning rate the
    parameters are still that model's, not a random initialisation."""
    _tiny_dataset(tmp_path / 'data')
    common = ['--data', str(tmp_path / 'data'), '--steps', '1', '--batch', '1', '--crop', '64',
              '96', '--threads', '1', '--eval-every', '1000']
    model_path = str(tmp_path / 'a.safetensors')
    assert train.main(common + ['--run', str(tmp_path / 'a'), '--export', model_path]) == 0
    source = banet_ref.load_safetensors(model_path).state_dict()
    assert train.main(common + ['--run', str(tmp_path / 'b'), '--seed', '7', '--lr', '1e-12',
                                '--init', model_path]) == 0
    _, tuned = _weights(tmp_path / 'b')
    names = [n for n, _ in banet_ref.BANet2D().named_parameters()]
    # A step of 1e-12 moves no weight measurably (float32 spacing near 0.1 is ~7e-9); BN
    # running statistics do move (momentum 0.1) and are buffers, not parameters.
    for n in names:
        assert torch.allclose(tuned[n].float(), source[n].float(), atol=1e-6), n
    # Without --init the same seed starts elsewhere: the check above is not vacuous.
    assert train.main(common + ['--run', str(tmp_path / 'c'), '--seed', '7', '--lr',
                                '1e-12']) == 0
    _, random_start = _weights(tmp_path / 'c')
    assert not torch.allclose(random_start['fnet.conv_stem.weight'].float(),
                              source['fnet.conv_stem.weight'].float(), atol=1e-6)


def test_export_only_ignores_steps_and_warns_on_an_unfinished_run(tmp_path, capsys):
    """--export-only writes the checkpoint's weights whatever --steps says (the schedule is
    not used), and says so when the run had not finished."""
    _tiny_dataset(tmp_path / 'data')
    run = str(tmp_path / 'r')
    assert train.main(['--data', str(tmp_path / 'data'), '--run', run, '--steps', '3', '--batch',
                       '1', '--crop', '64', '96', '--threads', '1', '--eval-every', '1000',
                       '--stop-after-minutes', '1e-6']) == 0
    assert _weights(run)[0] == 1
    capsys.readouterr()
    model_path = str(tmp_path / 'm.safetensors')
    assert train.main(['--run', run, '--export', model_path, '--export-only']) == 0
    assert 'step 1 of 3' in capsys.readouterr().err
    exported = banet_ref.load_safetensors(model_path).state_dict()
    _, saved = _weights(run)
    assert torch.equal(exported['fnet.conv_stem.weight'], saved['fnet.conv_stem.weight'])
    with pytest.raises(SystemExit, match='no checkpoint'):
        train.main(['--run', str(tmp_path / 'none'), '--export', model_path, '--export-only'])


def _digest(arrays) -> str:
    import hashlib
    return hashlib.sha256(b''.join(np.ascontiguousarray(a).tobytes() for a in arrays)).hexdigest()[:16]


def test_recipe_v1_is_bit_for_bit_the_first_generator():
    """v1's held-out split is the one docs/accuracy.md tracks: its pairs must never change.
    The digests were taken with the generator before recipes existed (commit 359aa22)."""
    v1 = synth_stereo.RECIPES['v1']
    assert _digest(synth_stereo.generate_pair(3, 64, 128, 40.0, NO_TEXTURES, v1)) == 'b772afa811bbcd3f'
    assert _digest(synth_stereo.generate_pair(1_000_000, 64, 128, 40.0, NO_TEXTURES, v1)) == \
        '2534e316c3ab6394'


def test_recipe_v2_disparities_in_range_and_differs_from_v1():
    v1, v2 = synth_stereo.RECIPES['v1'], synth_stereo.RECIPES['v2']
    for seed in range(8):
        _, _, disp = synth_stereo.generate_pair(seed, 64, 160, 120.0, NO_TEXTURES, v2)
        assert np.isfinite(disp).all() and disp.min() >= 0.0
        assert disp.max() <= 120.0 * 1.05  # the background's curvature margin, as above
    a = synth_stereo.generate_pair(5, 64, 160, 120.0, NO_TEXTURES, v1)
    b = synth_stereo.generate_pair(5, 64, 160, 120.0, NO_TEXTURES, v2)
    assert not np.array_equal(a[2], b[2])


def test_thin_occluder_is_thin():
    rng = np.random.default_rng(0)
    mask = synth_stereo.shape_mask(rng, 128, 256, 128.0, 64.0, 40.0, thin=True)
    covered = int((mask > 0.5).sum())
    assert 0 < covered < 0.1 * mask.size  # a stroke at most 10 px thick, not a filled shape


def test_reseed_attention_restarts_a_collapsed_split():
    torch.manual_seed(0)
    model = banet_ref.BANet2D().eval()
    with torch.no_grad():
        model.spa_att.attn.weight.fill_(-1.0)  # a collapsed A: sigmoid(very negative) = 0
    train.reseed_attention(model, seed=0)
    left = torch.rand(1, 3, 64, 128) * 255
    _, inter = model(left, left.roll(4, -1), return_intermediates=True)
    att = inter['attn']
    assert abs(float(att.mean()) - 0.5) < 0.01
    differ = 0
    for (name, a), b in zip(model.cost_agg0.state_dict().items(),
                            model.cost_agg1.state_dict().values()):
        if a.is_floating_point() and a.numel() > 1 and 'running' not in name:
            differ += not torch.equal(a, b)
            assert torch.allclose(a, b, atol=0.1 * float(b.float().std()) + 1e-6), name
    # Not identical (a constant tensor, e.g. a fresh BatchNorm's weight, gets no noise; the
    # convs' do), so the branches can diverge.
    assert differ > 10
