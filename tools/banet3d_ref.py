#!/usr/bin/env python3
"""PyTorch reference implementation of BANet-3D (inference).

Written from docs/banet3d.md (the network specification in this repository), as
tools/banet_ref.py is for BANet-2D, whose backbone, padding, regression and context
upsampling it shares. The module tree is laid out so that ``state_dict()`` has the keys of
the authors' BANet-3D checkpoints (after the ``module.`` prefix is stripped):

    fnet.conv_stem.weight, ..., fnet.deconv32_16.deconv.conv.weight, stem_2.0.conv.weight,
    conv.conv.weight, desc.weight, corr_stem.conv.weight, spa_att.conv0.conv.weight,
    cost_agg0.gce_4.im_att.0.conv.weight, cost_agg0.downconv1.conv.weight,
    cost_agg0.agg1.0.conv.weight, cost_agg0.upconv3.weight, spx.0.weight, ...

What differs from BANet-2D: LeakyReLU(0.01) after every BasicConv (the backbone's blocks keep
ReLU6), k4 transposed convs in the feature net, wider stems, a normalised-correlation 4-D
volume [B, 1, D, H/4, W/4] with a 3-D stem, attention broadcast over D, and two 3-D hourglass
aggregations with guided excitation (sigmoid of image features) from 1/4 to 1/32.
D = max_disp / 4 is not baked into the weights, but must be a multiple of 8 (three stride-2
levels in the hourglass).

CLI:
    banet3d_ref.py --self-test        build, count parameters/keys, run a 64x96 pair
    banet3d_ref.py --print-spec       print the checkpoint key -> shape table
    banet3d_ref.py --macs H W         multiply-accumulates at H x W (conv-transpose counted
                                      at input resolution, as banet_ref.py; the paper's
                                      count, at output resolution, beside it)
"""

from __future__ import annotations

import argparse
import collections
import sys
from typing import Dict, List, Optional

import torch
import torch.nn as nn
import torch.nn.functional as F

from banet_ref import (BN_EPS, MAX_DISP, MobileNetV2Backbone, SpatialAttention, conv_macs,
                       count_parameters, crop, image_features, is_num_batches_tracked,
                       pad_to_multiple, regress_and_upsample, run_padded)

LEAKY_SLOPE = 0.01  # nn.LeakyReLU's default, as the authors' 3-D BasicConv
NORM_EPS = 1e-5     # added to each feature vector's L2 norm in the correlation

INTERMEDIATES = collections.OrderedDict([
    ("f4_left", "[B, 96, H/4, W/4]      F4 = cat(fnet.conv4 out (48), stem_4 out (48)), left"),
    ("f4_right", "[B, 96, H/4, W/4]      same for the right image"),
    ("f8_left", "[B, 64, H/8, W/8]      fnet.deconv16_8 output (F8), left"),
    ("f16_left", "[B, 192, H/16, W/16]   fnet.deconv32_16 output (F16), left"),
    ("f32_left", "[B, 160, H/32, W/32]   fnet.block4 output (F32), left"),
    ("s2_left", "[B, 32, H/2, W/2]      stem_2 output, left (used by spx_2)"),
    ("corr", "[B, 1, D, H/4, W/4]    normalised correlation volume"),
    ("cv", "[B, 8, D, H/4, W/4]    corr_stem output"),
    ("attn", "[B, 1, H/4, W/4]       A = sigmoid(spa_att.attn(...))"),
    ("agg0", "[B, 1, D, H/4, W/4]    cost_agg0 output (its upconv3), input A*cv"),
    ("agg1", "[B, 1, D, H/4, W/4]    cost_agg1 output, input (1-A)*cv"),
    ("cost", "[B, D, H/4, W/4]       fused C = A*agg0 + (1-A)*agg1, squeezed (before softmax)"),
    ("d0", "[B, 1, H/4, W/4]       soft-argmin disparity in 1/4-resolution pixels (not x4)"),
    ("up_weights", "[B, 9, H, W]           softmax over 9 of spx.0 output"),
    ("disp", "[B, 1, H, W]           final disparity in full-resolution pixels"),
])


class BasicConv(nn.Module):
    """Conv (2-D or 3-D; a k4 s2 p1 transposed conv with ``deconv``), no bias -> BN ->
    LeakyReLU(0.01). Keys: ``conv.weight``, ``bn.*``."""

    def __init__(self, cin: int, cout: int, kernel_size: int = 3, stride: int = 1,
                 is_3d: bool = False, deconv: bool = False):
        super().__init__()
        if deconv:
            cls = nn.ConvTranspose3d if is_3d else nn.ConvTranspose2d
            self.conv = cls(cin, cout, 4, stride=2, padding=1, bias=False)
        else:
            cls = nn.Conv3d if is_3d else nn.Conv2d
            self.conv = cls(cin, cout, kernel_size, stride=stride, padding=kernel_size // 2,
                            bias=False)
        self.bn = (nn.BatchNorm3d if is_3d else nn.BatchNorm2d)(cout, eps=BN_EPS)

    def forward(self, x):
        return F.leaky_relu(self.bn(self.conv(x)), LEAKY_SLOPE)


def conv3d(cin: int, cout: int, kernel_size: int = 3, stride: int = 1) -> BasicConv:
    return BasicConv(cin, cout, kernel_size, stride, is_3d=True)


class DeconvLayer(nn.Module):
    """k4 s2 p1 BasicConv deconv cin -> cout (x2), cat(up, skip), BasicConv 3x3 2cout -> 2cout."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        self.deconv = BasicConv(cin, cout, deconv=True)
        self.concat = BasicConv(cout * 2, cout * 2, 3)

    def forward(self, x, skip):
        return self.concat(torch.cat([self.deconv(x), skip], 1))


class FeatureNet3D(MobileNetV2Backbone):
    """Returns [F4' (48 ch), F8 (64), F16 (192), F32 (160)]."""

    def __init__(self):
        super().__init__()
        chans = self.CHANNELS
        self.deconv32_16 = DeconvLayer(chans[4], chans[3])
        self.deconv16_8 = DeconvLayer(chans[3] * 2, chans[2])
        self.deconv8_4 = DeconvLayer(chans[2] * 2, chans[1])
        self.conv4 = BasicConv(chans[1] * 2, chans[1] * 2, 3)

    def forward(self, x) -> List[torch.Tensor]:
        x4, x8, x16, x32 = self.backbone(x)
        f16 = self.deconv32_16(x32, x16)
        f8 = self.deconv16_8(f16, x8)
        f4 = self.conv4(self.deconv8_4(f8, x4))
        return [f4, f8, f16, x32]


def norm_correlation_volume(left: torch.Tensor, right: torch.Tensor,
                            num_disp: int) -> torch.Tensor:
    """corr[d](y,x) = mean_c l[c](y,x) r[c](y,x-d) for x >= d, else 0, where l and r are the
    features divided by (their L2 norm over channels + 1e-5). -> [B, 1, D, H, W]."""
    left = left / (torch.norm(left, 2, 1, True) + NORM_EPS)
    right = right / (torch.norm(right, 2, 1, True) + NORM_EPS)
    b, _, h, w = left.shape
    volume = left.new_zeros(b, 1, num_disp, h, w)
    for d in range(min(num_disp, w)):
        if d == 0:
            volume[:, 0, 0] = (left * right).mean(1)
        else:
            volume[:, 0, d, :, d:] = (left[:, :, :, d:] * right[:, :, :, :-d]).mean(1)
    return volume


class GuidedExcitation(nn.Module):
    """cv * sigmoid(G(F)) broadcast over D: ``im_att.0`` BasicConv 1x1 cf -> cf, ``im_att.1``
    Conv2d 1x1 cf -> c with bias."""

    def __init__(self, cost_ch: int, feat_ch: int):
        super().__init__()
        self.im_att = nn.Sequential(BasicConv(feat_ch, feat_ch, 1), nn.Conv2d(feat_ch, cost_ch, 1))

    def forward(self, cv, feat):
        return cv * torch.sigmoid(self.im_att(feat)).unsqueeze(2)


class Hourglass(nn.Module):
    """One branch of the bilateral aggregation (c = 8): down to 1/32 and D/8 with excitation
    at each level, back up with skips at 1/16 and 1/8, to one channel at 1/4."""

    def __init__(self, c: int = 8, feat_ch=(96, 64, 192, 160)):
        super().__init__()
        self.gce_4 = GuidedExcitation(c, feat_ch[0])
        self.conv0 = conv3d(c, c)
        self.downconv1 = conv3d(c, 2 * c, stride=2)
        self.gce_8 = GuidedExcitation(2 * c, feat_ch[1])
        self.conv1 = conv3d(2 * c, 2 * c)
        self.downconv2 = conv3d(2 * c, 4 * c, stride=2)
        self.gce_16 = GuidedExcitation(4 * c, feat_ch[2])
        self.conv2 = conv3d(4 * c, 4 * c)
        self.downconv3 = conv3d(4 * c, 6 * c, stride=2)
        self.gce_32 = GuidedExcitation(6 * c, feat_ch[3])
        self.conv3 = conv3d(6 * c, 6 * c)
        self.upconv1 = BasicConv(6 * c, 4 * c, is_3d=True, deconv=True)
        self.concat1 = conv3d(8 * c, 4 * c, kernel_size=1)
        self.gce_16_up = GuidedExcitation(4 * c, feat_ch[2])
        self.agg1 = nn.Sequential(conv3d(4 * c, 4 * c), conv3d(4 * c, 4 * c))
        self.upconv2 = BasicConv(4 * c, 2 * c, is_3d=True, deconv=True)
        self.concat2 = conv3d(4 * c, 2 * c, kernel_size=1)
        self.gce_8_up = GuidedExcitation(2 * c, feat_ch[1])
        self.agg2 = nn.Sequential(conv3d(2 * c, 2 * c), conv3d(2 * c, 2 * c))
        self.upconv3 = nn.ConvTranspose3d(2 * c, 1, 4, stride=2, padding=1, bias=False)

    def forward(self, cv, feats):
        x4 = self.conv0(self.gce_4(cv, feats[0]))
        x8 = self.conv1(self.gce_8(self.downconv1(x4), feats[1]))
        x16 = self.conv2(self.gce_16(self.downconv2(x8), feats[2]))
        x32 = self.conv3(self.gce_32(self.downconv3(x16), feats[3]))
        u16 = self.concat1(torch.cat([self.upconv1(x32), x16], 1))
        u16 = self.agg1(self.gce_16_up(u16, feats[2]))
        u8 = self.concat2(torch.cat([self.upconv2(u16), x8], 1))
        u8 = self.agg2(self.gce_8_up(u8, feats[1]))
        return self.upconv3(u8)


class BANet3D(nn.Module):
    def __init__(self, max_disp: int = MAX_DISP):
        super().__init__()
        if max_disp % 32 != 0:
            raise ValueError('max_disp must be a multiple of 32 (D = max_disp / 4, '
                             'halved three times in the hourglass)')
        self.max_disp = max_disp
        self.num_disp = max_disp // 4
        self.fnet = FeatureNet3D()
        self.stem_2 = nn.Sequential(BasicConv(3, 32, 3, 2), BasicConv(32, 32, 3, 1))
        self.stem_4 = nn.Sequential(BasicConv(32, 48, 3, 2), BasicConv(48, 48, 3, 1))
        self.conv = BasicConv(96, 48, 3)
        self.desc = nn.Conv2d(48, 48, 1)
        self.corr_stem = conv3d(1, 8)
        self.spa_att = SpatialAttention((96, 64, 192), 64, BasicConv)  # 64 wide, LeakyReLU
        self.cost_agg0 = Hourglass(8)
        self.cost_agg1 = Hourglass(8)
        self.spx = nn.Sequential(nn.ConvTranspose2d(2 * 32, 9, kernel_size=4, stride=2,
                                                    padding=1))
        self.spx_2 = DeconvLayer(32, 32)
        self.spx_4 = nn.Sequential(BasicConv(96, 32, 3), BasicConv(32, 32, 3))

    def forward(self, left: torch.Tensor, right: torch.Tensor,
                return_intermediates: bool = False):
        """left, right: [B, 3, H, W] RGB floats in [0, 255], H and W multiples of 32.
        Returns disp [B, 1, H, W] (and a dict of intermediates, see INTERMEDIATES)."""
        feats_l, feats_r, s2_l = image_features(self, left, right)

        match_l = self.desc(self.conv(feats_l[0]))
        match_r = self.desc(self.conv(feats_r[0]))
        corr = norm_correlation_volume(match_l, match_r, self.num_disp)
        cv = self.corr_stem(corr)

        att = self.spa_att(feats_l)
        att3 = att.unsqueeze(2)  # broadcast over D
        agg0 = self.cost_agg0(att3 * cv, feats_l)
        agg1 = self.cost_agg1((1.0 - att3) * cv, feats_l)
        cost = (att3 * agg0 + (1.0 - att3) * agg1).squeeze(1)

        d0, up_w, disp = regress_and_upsample(self, cost, feats_l[0], s2_l)

        if not return_intermediates:
            return disp
        inter = collections.OrderedDict([
            ('f4_left', feats_l[0]), ('f4_right', feats_r[0]), ('f8_left', feats_l[1]),
            ('f16_left', feats_l[2]), ('f32_left', feats_l[3]), ('s2_left', s2_l),
            ('corr', corr), ('cv', cv), ('attn', att), ('agg0', agg0), ('agg1', agg1),
            ('cost', cost), ('d0', d0), ('up_weights', up_w), ('disp', disp),
        ])
        return disp, inter


def checkpoint_spec(include_num_batches_tracked: bool = False,
                    max_disp: int = MAX_DISP) -> "collections.OrderedDict[str, tuple]":
    """Key -> shape of the authors' BANet-3D state_dict (without the ``module.`` prefix)."""
    with torch.device('meta'):
        model = BANet3D(max_disp)
    return collections.OrderedDict(
        (k, tuple(v.shape)) for k, v in model.state_dict().items()
        if include_num_batches_tracked or not is_num_batches_tracked(k))


def count_macs(model: BANet3D, h: int, w: int, transposed_at: str = 'input') -> Dict[str, int]:
    """MACs per top-level part, a transposed conv counted at its input resolution (as
    banet_ref.py and the bench) or, with transposed_at='output', at its output resolution
    (as the paper); the correlation counts 48 MACs (the channels) per volume element, its
    normalisation not counted."""
    macs, inter = conv_macs(model, h, w, transposed_at)
    macs['corr'] += 48 * inter['corr'].numel()
    return dict(macs)


def _self_test() -> int:
    torch.manual_seed(0)
    model = BANet3D().eval()
    # Running statistics off their identity defaults, so BN matters in the numbers below.
    for m in model.modules():
        if isinstance(m, (nn.BatchNorm2d, nn.BatchNorm3d)):
            m.running_mean.uniform_(-0.1, 0.1)
            m.running_var.uniform_(0.5, 1.5)
    spec = checkpoint_spec()
    n_params = count_parameters(model)
    print(f'BANet-3D reference: max_disp {model.max_disp}, D {model.num_disp}')
    print(f'parameters: {n_params} ({n_params / 1e6:.3f} M); checkpoint keys: {len(spec)} '
          'without num_batches_tracked')
    # The shapes the architecture note gives (and the converter's first BANet-2D complaint).
    for key, shape in [('spx_4.0.conv.weight', (32, 96, 3, 3)),
                       ('fnet.conv4.conv.weight', (48, 48, 3, 3)),
                       ('fnet.deconv32_16.deconv.conv.weight', (160, 96, 4, 4)),
                       ('conv.conv.weight', (48, 96, 3, 3)), ('desc.weight', (48, 48, 1, 1)),
                       ('corr_stem.conv.weight', (8, 1, 3, 3, 3)),
                       ('spa_att.lastconv.0.conv.weight', (64, 192, 3, 3)),
                       ('spa_att.attn.weight', (1, 64, 5, 5)),
                       ('cost_agg0.gce_32.im_att.1.weight', (48, 160, 1, 1)),
                       ('cost_agg0.upconv1.conv.weight', (48, 32, 4, 4, 4)),
                       ('cost_agg1.concat1.conv.weight', (32, 64, 1, 1, 1)),
                       ('cost_agg1.upconv3.weight', (16, 1, 4, 4, 4)),
                       ('spx.0.weight', (64, 9, 4, 4)), ('spx_2.concat.conv.weight',
                                                         (64, 64, 3, 3))]:
        assert spec.get(key) == shape, (key, spec.get(key), shape)
    g = torch.Generator().manual_seed(0)
    left = torch.rand(1, 3, 64, 96, generator=g) * 255
    right = torch.roll(left, shifts=-3, dims=3)
    with torch.no_grad():
        disp, inter = model(left, right, return_intermediates=True)
    for name, t in inter.items():
        print(f'  {name:12s} {str(tuple(t.shape)):24s} min {t.min().item():10.4g} '
              f'max {t.max().item():10.4g}')
    assert disp.shape == (1, 1, 64, 96) and torch.isfinite(disp).all()
    assert inter['corr'].shape == (1, 1, 48, 16, 24)
    # The mean over 48 channels of two unit vectors' products: at most 1/48 (Cauchy-Schwarz).
    assert inter['corr'].abs().max() <= 1.0 / 48 + 1e-6
    assert torch.allclose(inter['up_weights'].sum(1), torch.ones(1, 64, 96), atol=1e-5)
    x = torch.rand(1, 3, 70, 100, generator=g) * 255
    xp, pads = pad_to_multiple(x)
    assert torch.equal(crop(xp, pads), x)
    assert run_padded(model, x, x).shape == (1, 1, 70, 100)
    print('self-test OK')
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split('CLI:')[1])
    ap.add_argument('--self-test', action='store_true',
                    help='build the model, check key shapes, run a 64x96 pair')
    ap.add_argument('--print-spec', action='store_true',
                    help='print "key shape" for every checkpoint tensor')
    ap.add_argument('--with-num-batches-tracked', action='store_true')
    ap.add_argument('--macs', nargs=2, type=int, metavar=('H', 'W'),
                    help='print multiply-accumulates per part at H x W')
    args = ap.parse_args(argv)
    if not (args.self_test or args.print_spec or args.macs):
        ap.print_help()
        return 2
    if args.print_spec:
        for k, shape in checkpoint_spec(args.with_num_batches_tracked).items():
            print(k, 'x'.join(map(str, shape)) if shape else '[]')
    if args.macs:
        model = BANet3D()
        macs = count_macs(model, *args.macs)
        paper = count_macs(model, *args.macs, transposed_at='output')
        print(f'{"part":12s} {"MACs":>10s} {"as the paper":>14s}')
        for k in sorted(macs):
            print(f'{k:12s} {macs[k] / 1e9:8.3f} G {paper[k] / 1e9:12.3f} G')
        print(f'{"total":12s} {sum(macs.values()) / 1e9:8.3f} G '
              f'{sum(paper.values()) / 1e9:12.3f} G')
    if args.self_test:
        return _self_test()
    return 0


if __name__ == '__main__':
    sys.exit(main())
