#!/usr/bin/env python3
"""PyTorch reference implementation of BANet-2D (inference).

Written from docs in ../shared/docs/banet-architecture.md. The module tree is laid out so
that ``state_dict()`` has exactly the keys and shapes of the authors' checkpoints (after the
``module.`` prefix that nn.DataParallel adds is stripped):

    fnet.conv_stem.weight, fnet.bn1.*, fnet.block0.0.conv_dw.weight, ...,
    fnet.block3.1.2.conv_pwl.weight, fnet.deconv32_16.deconv.conv.weight, ...,
    stem_2.0.conv.weight, build_cv.reduce_mean.weight, cost_agg0.conv0.0.pwconv.0.weight, ...

Semantics follow the authors' code: input RGB as plain floats in [0, 255] (no normalisation),
H and W multiples of 32 (use ``pad_to_multiple`` / ``crop`` or ``run_padded`` for any size),
max_disp = 192 so D = 48 planes at 1/4 resolution.

The one deliberate difference: ``forward`` returns the disparity as [B, 1, H, W] (the authors'
eval path returns [B, H, W]; the values are the same).

CLI:
    banet_ref.py --self-test          build, count parameters/keys, run a 64x96 pair
    banet_ref.py --print-spec         print the checkpoint key -> shape table
    banet_ref.py --macs H W           multiply-accumulates at H x W (conv-transpose counted
                                      at input resolution, as in the architecture note)
"""

from __future__ import annotations

import argparse
import collections
import sys
from typing import Dict, List, Optional, Tuple

import torch
import torch.nn as nn
import torch.nn.functional as F

MAX_DISP = 192
NUM_DISP = MAX_DISP // 4  # D = 48 planes at 1/4 resolution
PAD_MULTIPLE = 32
BN_EPS = 1e-5

# Names of the intermediates that ``forward(..., return_intermediates=True)`` returns,
# in forward order. Shapes for a padded H x W input (B = batch):
INTERMEDIATES = collections.OrderedDict([
    ("f4_left", "[B, 64, H/4, W/4]   F4 = cat(fnet.conv4 out (32), stem_4 out (32)), left"),
    ("f4_right", "[B, 64, H/4, W/4]   same for the right image"),
    ("f8_left", "[B, 64, H/8, W/8]   fnet.deconv16_8 output (F8), left"),
    ("f16_left", "[B, 192, H/16, W/16] fnet.deconv32_16 output (F16), left"),
    ("s2_left", "[B, 16, H/2, W/2]   stem_2 output, left (used by spx_2)"),
    ("corr", "[B, 48, H/4, W/4]   correlation volume (build_cv output, before cost_stem)"),
    ("cv", "[B, 32, H/4, W/4]   cost_stem output"),
    ("attn", "[B, 1, H/4, W/4]    A = sigmoid(spa_att.attn(...))"),
    ("agg0", "[B, 48, H/4, W/4]   cost_agg0 output (after its conv_final), input A*cv"),
    ("agg1", "[B, 48, H/4, W/4]   cost_agg1 output (after its conv_final), input (1-A)*cv"),
    ("cost", "[B, 48, H/4, W/4]   fused C = A*agg0 + (1-A)*agg1 (before softmax)"),
    ("d0", "[B, 1, H/4, W/4]    soft-argmin disparity in 1/4-resolution pixels (not x4)"),
    ("up_weights", "[B, 9, H, W]        softmax over 9 of spx.0 output"),
    ("disp", "[B, 1, H, W]        final disparity in full-resolution pixels"),
])


# ----------------------------------------------------------------------------------------
# Building blocks (key layout = the authors')
# ----------------------------------------------------------------------------------------

class BasicConv(nn.Module):
    """Conv2d (or the 2D deconv: ConvTranspose2d k3 s2 p1 op1), no bias -> BN -> ReLU6.

    Keys: ``conv.weight``, ``bn.{weight,bias,running_mean,running_var,num_batches_tracked}``.
    """

    def __init__(self, cin: int, cout: int, kernel_size: int = 3, stride: int = 1,
                 deconv: bool = False):
        super().__init__()
        if deconv:
            self.conv = nn.ConvTranspose2d(cin, cout, 3, stride=2, padding=1, output_padding=1,
                                           bias=False)
        else:
            self.conv = nn.Conv2d(cin, cout, kernel_size, stride=stride,
                                  padding=kernel_size // 2, bias=False)
        self.bn = nn.BatchNorm2d(cout, eps=BN_EPS)

    def forward(self, x):
        return F.relu6(self.bn(self.conv(x)))


class DeconvLayer(nn.Module):
    """BasicDeconv(cin, cout) (x2 upsampling), cat(up, skip), BasicConv(2cout, 2cout, 3)."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        self.deconv = BasicConv(cin, cout, deconv=True)
        self.concat = BasicConv(cout * 2, cout * 2, 3)

    def forward(self, x, skip):
        x = self.deconv(x)
        return self.concat(torch.cat([x, skip], 1))


class MobileNetV2Backbone(nn.Module):
    """MobileNetV2-1.0 (timm ``mobilenetv2_100``) held the way the authors' FeatureNet holds
    it (both networks): ``block0 = blocks[0]``, ``block1 = blocks[1]``, ``block2 =
    blocks[2]``, ``block3 = blocks[3:5]`` (a Sequential of two stages, hence ``block3.0.*`` /
    ``block3.1.*``), ``block4 = blocks[5]``; the 320-channel stage blocks[6] is not used and
    not stored. Its blocks keep timm's ReLU6 in BANet-3D too."""

    CHANNELS = [16, 24, 32, 96, 160]  # x2, x4, x8, x16, x32

    def __init__(self):
        super().__init__()
        import timm  # imported here so that --help works without timm

        model = timm.create_model('mobilenetv2_100', pretrained=False, features_only=True)
        self.conv_stem = model.conv_stem
        # Recent timm: bn1 is BatchNormAct2d (BN + ReLU6); older timm had a separate act1.
        self.bn1 = model.bn1
        self.act1 = getattr(model, 'act1', nn.Identity())
        self.block0 = model.blocks[0]
        self.block1 = model.blocks[1]
        self.block2 = model.blocks[2]
        self.block3 = model.blocks[3:5]
        self.block4 = model.blocks[5]

    def backbone(self, x) -> Tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """x4, x8, x16, x32 (24, 32, 96, 160 channels)."""
        x2 = self.block0(self.act1(self.bn1(self.conv_stem(x))))
        x4 = self.block1(x2)
        x8 = self.block2(x4)
        x16 = self.block3(x8)
        return x4, x8, x16, self.block4(x16)


class FeatureNet(MobileNetV2Backbone):
    """The backbone plus the upsampling path. Returns [F4' (32 ch), F8 (64), F16 (192)]."""

    def __init__(self):
        super().__init__()
        chans = self.CHANNELS
        self.deconv32_16 = DeconvLayer(chans[4], chans[3])
        self.deconv16_8 = DeconvLayer(chans[3] * 2, chans[2])
        self.deconv8_4 = DeconvLayer(chans[2] * 2, chans[1])
        self.conv4 = BasicConv(chans[1] * 2, 32, 3)

    def forward(self, x) -> List[torch.Tensor]:
        x4, x8, x16, x32 = self.backbone(x)
        f16 = self.deconv32_16(x32, x16)
        f8 = self.deconv16_8(f16, x8)
        y4 = self.deconv8_4(f8, x4)
        f4 = self.conv4(y4)
        return [f4, f8, f16]


class CostVolume(nn.Module):
    """corr[d](y,x) = sum_c m_c L[c](y,x) R[c](y,x-d) for x >= d, else 0."""

    def __init__(self):
        super().__init__()
        self.conv = BasicConv(64, 32, 3)
        self.desc = nn.Conv2d(32, 32, 1)
        self.reduce_mean = nn.Conv2d(32, 1, 1, bias=False)
        self.reduce_mean.weight.data.fill_(1.0 / 32.0)
        self.reduce_mean.weight.requires_grad = False

    def forward(self, left, right, num_disp: int):
        left = self.desc(self.conv(left))
        right = self.desc(self.conv(right))
        width = left.shape[-1]
        cv = []
        for i in range(num_disp):
            if i >= width:
                # No x >= d: the plane is all zeros. (The authors' loop raises here, so their
                # code needs a padded width of at least 4 * D = 192; ours accepts any.)
                cv.append(left.new_zeros(left.shape[0], 1, left.shape[2], width))
            elif i > 0:
                cost = self.reduce_mean(left[:, :, :, i:] * right[:, :, :, :-i])
                cv.append(F.pad(cost, (i, 0, 0, 0)))
            else:
                cv.append(self.reduce_mean(left * right))
        return torch.cat(cv, dim=1)


class SpatialAttention(nn.Module):
    """Scale-aware spatial attention -> A (1 channel, 1/4 resolution) in (0, 1).
    ``in_chs`` are the F4, F8, F16 channels, ``width`` the branches' (BANet-2D 32; BANet-3D
    64 with its LeakyReLU ``conv``)."""

    def __init__(self, in_chs=(64, 64, 192), width: int = 32, conv=None):
        super().__init__()
        conv = conv or BasicConv
        self.conv0 = conv(in_chs[0], width, 3)
        self.conv1 = conv(in_chs[1], width, 3)
        self.conv2 = conv(in_chs[2], width, 3)
        self.lastconv = nn.Sequential(conv(3 * width, width, 3), nn.Conv2d(width, width, 1))
        self.attn = nn.Conv2d(width, 1, 5, padding=2, bias=False)

    def forward(self, feats):
        x4 = self.conv0(feats[0])
        x8 = self.conv1(feats[1])
        x16 = self.conv2(feats[2])
        x8_4 = F.interpolate(x8, x4.shape[2:], mode='bilinear', align_corners=False)
        x16_4 = F.interpolate(x16, x4.shape[2:], mode='bilinear', align_corners=False)
        x = self.lastconv(torch.cat([x4, x8_4, x16_4], dim=1))
        return torch.sigmoid(self.attn(x))


class MobileV2Residual(nn.Module):
    """Inverted residual of the aggregation: pwconv (1x1, BN, ReLU6), dwconv (3x3 dw, BN,
    ReLU6), pwliner (1x1, BN); adds the input iff stride 1 and cin == cout."""

    def __init__(self, cin: int, cout: int, stride: int = 1, expansion: int = 4):
        super().__init__()
        hidden = cin * expansion
        self.use_res = stride == 1 and cin == cout
        self.pwconv = nn.Sequential(nn.Conv2d(cin, hidden, 1, bias=False),
                                    nn.BatchNorm2d(hidden, eps=BN_EPS), nn.ReLU6())
        self.dwconv = nn.Sequential(nn.Conv2d(hidden, hidden, 3, stride, 1, groups=hidden,
                                              bias=False),
                                    nn.BatchNorm2d(hidden, eps=BN_EPS), nn.ReLU6())
        self.pwliner = nn.Sequential(nn.Conv2d(hidden, cout, 1, bias=False),
                                     nn.BatchNorm2d(cout, eps=BN_EPS))

    def forward(self, x):
        y = self.pwliner(self.dwconv(self.pwconv(x)))
        return x + y if self.use_res else y


class ImageGuide(nn.Module):
    """x * G(F): ``im_att.0`` BasicConv 1x1 cf->cf, ``im_att.1`` Conv2d 1x1 cf->c with bias.
    No sigmoid in BANet-2D."""

    def __init__(self, cost_ch: int, feat_ch: int):
        super().__init__()
        self.im_att = nn.Sequential(BasicConv(feat_ch, feat_ch, 1), nn.Conv2d(feat_ch, cost_ch, 1))

    def forward(self, cost, feat):
        return cost * self.im_att(feat)


class Aggregation(nn.Module):
    """One branch of the bilateral aggregation (c = 32, expansion 4)."""

    def __init__(self, c: int = 32, blocks=(4, 6, 8), feat_ch=(64, 64, 192),
                 num_disp: int = NUM_DISP, expansion: int = 4):
        super().__init__()
        e = expansion
        self.conv0 = nn.Sequential(*[MobileV2Residual(c, c, 1, e) for _ in range(blocks[0])])
        self.att0 = ImageGuide(c, feat_ch[0])
        self.conv1 = MobileV2Residual(c, 2 * c, 2, e)
        self.conv2 = nn.Sequential(*[MobileV2Residual(2 * c, 2 * c, 1, e)
                                     for _ in range(blocks[1])])
        self.att2 = ImageGuide(2 * c, feat_ch[1])
        self.conv3 = MobileV2Residual(2 * c, 4 * c, 2, e)
        self.conv4 = nn.Sequential(*[MobileV2Residual(4 * c, 4 * c, 1, e)
                                     for _ in range(blocks[2])])
        self.att4 = ImageGuide(4 * c, feat_ch[2])
        self.conv5 = nn.Sequential(
            nn.ConvTranspose2d(4 * c, 2 * c, 3, stride=2, padding=1, output_padding=1, bias=False),
            nn.BatchNorm2d(2 * c, eps=BN_EPS))
        self.conv6 = nn.Sequential(
            nn.ConvTranspose2d(2 * c, c, 3, stride=2, padding=1, output_padding=1, bias=False),
            nn.BatchNorm2d(c, eps=BN_EPS))
        self.redir1 = MobileV2Residual(c, c, 1, e)
        self.redir2 = MobileV2Residual(2 * c, 2 * c, 1, e)
        self.conv_final = nn.Conv2d(c, num_disp, 1)

    def forward(self, x, feats):
        x = self.att0(self.conv0(x), feats[0])
        a = self.att2(self.conv2(self.conv1(x)), feats[1])
        b = self.att4(self.conv4(self.conv3(a)), feats[2])
        u = F.relu(self.conv5(b) + self.redir2(a))
        v = F.relu(self.conv6(u) + self.redir1(x))
        return self.conv_final(v)


def disparity_regression(prob: torch.Tensor, num_disp: int) -> torch.Tensor:
    values = torch.arange(0, num_disp, dtype=prob.dtype, device=prob.device)
    return torch.sum(prob * values.view(1, num_disp, 1, 1), 1, keepdim=True)


def context_upsample(disp_low: torch.Tensor, up_weights: torch.Tensor) -> torch.Tensor:
    """disp(y,x) = sum_k w_k(y,x) * d0(y//4 + k//3 - 1, x//4 + k%3 - 1), zeros outside.
    disp_low [B,1,h,w], up_weights [B,9,4h,4w] -> [B,1,4h,4w] (not yet multiplied by 4)."""
    b, c, h, w = disp_low.shape
    unfold = F.unfold(disp_low, 3, 1, 1).reshape(b, -1, h, w)
    unfold = F.interpolate(unfold, (h * 4, w * 4), mode='nearest').reshape(b, 9, h * 4, w * 4)
    return (unfold * up_weights).sum(1, keepdim=True)


def image_features(model: nn.Module, left: torch.Tensor, right: torch.Tensor):
    """The front both networks share: the feature net on each image, the stems, F4 =
    cat(the feature net's 1/4 output, stem_4). Returns (feats_left, feats_right, s2_left)."""
    h, w = left.shape[-2:]
    if h % PAD_MULTIPLE or w % PAD_MULTIPLE:
        raise ValueError(f'input {h}x{w} is not a multiple of {PAD_MULTIPLE}; '
                         'use pad_to_multiple() or run_padded()')
    feats_l = model.fnet(left)
    feats_r = model.fnet(right)
    s2_l = model.stem_2(left)
    feats_l[0] = torch.cat((feats_l[0], model.stem_4(s2_l)), 1)
    feats_r[0] = torch.cat((feats_r[0], model.stem_4(model.stem_2(right))), 1)
    return feats_l, feats_r, s2_l


def regress_and_upsample(model: nn.Module, cost: torch.Tensor, f4_left: torch.Tensor,
                         s2_left: torch.Tensor):
    """The end both networks share: softmax over D and soft-argmin -> d0, the 9 upsampling
    weights from spx_4 / spx_2 / spx, the context upsampling x4. Returns (d0, up_w, disp)."""
    d0 = disparity_regression(F.softmax(cost, dim=1), model.num_disp)
    up_w = F.softmax(model.spx(model.spx_2(model.spx_4(f4_left), s2_left)), 1)
    return d0, up_w, context_upsample(d0, up_w) * 4.0


class BANet2D(nn.Module):
    def __init__(self, max_disp: int = MAX_DISP, agg_blocks=(4, 6, 8)):
        super().__init__()
        if max_disp % 4 != 0:
            raise ValueError('max_disp must be a multiple of 4')
        self.max_disp = max_disp
        self.num_disp = max_disp // 4
        d = self.num_disp
        self.fnet = FeatureNet()
        self.cost_stem = BasicConv(d, 32, 3)
        self.cost_agg0 = Aggregation(32, agg_blocks, (64, 64, 192), d)
        self.cost_agg1 = Aggregation(32, agg_blocks, (64, 64, 192), d)
        self.spa_att = SpatialAttention()
        self.stem_2 = nn.Sequential(BasicConv(3, 16, 3, 2), BasicConv(16, 16, 3, 1))
        self.stem_4 = nn.Sequential(BasicConv(16, 32, 3, 2), BasicConv(32, 32, 3, 1))
        self.spx = nn.Sequential(nn.ConvTranspose2d(2 * 16, 9, kernel_size=4, stride=2, padding=1))
        self.spx_2 = DeconvLayer(32, 16)
        self.spx_4 = nn.Sequential(BasicConv(64, 32, 3), BasicConv(32, 32, 3))
        self.build_cv = CostVolume()

    def forward(self, left: torch.Tensor, right: torch.Tensor,
                return_intermediates: bool = False):
        """left, right: [B, 3, H, W] RGB floats in [0, 255], H and W multiples of 32.
        Returns disp [B, 1, H, W] (and a dict of intermediates, see INTERMEDIATES)."""
        feats_l, feats_r, s2_l = image_features(self, left, right)

        corr = self.build_cv(feats_l[0], feats_r[0], self.num_disp)
        cv = self.cost_stem(corr)

        att = self.spa_att(feats_l)
        agg0 = self.cost_agg0(att * cv, feats_l)
        agg1 = self.cost_agg1((1.0 - att) * cv, feats_l)
        cost = att * agg0 + (1.0 - att) * agg1

        d0, up_w, disp = regress_and_upsample(self, cost, feats_l[0], s2_l)

        if not return_intermediates:
            return disp
        inter = collections.OrderedDict([
            ('f4_left', feats_l[0]), ('f4_right', feats_r[0]),
            ('f8_left', feats_l[1]), ('f16_left', feats_l[2]), ('s2_left', s2_l),
            ('corr', corr), ('cv', cv), ('attn', att), ('agg0', agg0), ('agg1', agg1),
            ('cost', cost), ('d0', d0), ('up_weights', up_w), ('disp', disp),
        ])
        return disp, inter


# ----------------------------------------------------------------------------------------
# Padding exactly as the authors' evaluation (edge replication, centred, multiple of 32)
# ----------------------------------------------------------------------------------------

def padding_for(h: int, w: int, multiple: int = PAD_MULTIPLE) -> Tuple[int, int, int, int]:
    """(top, bottom, left, right) for an h x w image."""
    ph = (multiple - h % multiple) % multiple
    pw = (multiple - w % multiple) % multiple
    return ph // 2, ph - ph // 2, pw // 2, pw - pw // 2


def pad_to_multiple(img: torch.Tensor, multiple: int = PAD_MULTIPLE):
    """Edge-replication pad of a [B, C, H, W] tensor; returns (padded, (top, bottom, left, right))."""
    top, bottom, left, right = padding_for(img.shape[-2], img.shape[-1], multiple)
    if top == bottom == left == right == 0:
        return img, (0, 0, 0, 0)
    return F.pad(img, (left, right, top, bottom), mode='replicate'), (top, bottom, left, right)


def crop(x: torch.Tensor, pads: Tuple[int, int, int, int]) -> torch.Tensor:
    top, bottom, left, right = pads
    h, w = x.shape[-2:]
    return x[..., top:h - bottom, left:w - right]


@torch.no_grad()
def run_padded(model: BANet2D, left: torch.Tensor, right: torch.Tensor,
               return_intermediates: bool = False):
    """Pad both images, run, crop the disparity back to the input size.
    Intermediates (if asked) stay at the padded resolution."""
    lp, pads = pad_to_multiple(left)
    rp, _ = pad_to_multiple(right)
    out = model(lp, rp, return_intermediates=return_intermediates)
    if return_intermediates:
        disp, inter = out
        return crop(disp, pads), inter, pads
    return crop(out, pads)


# ----------------------------------------------------------------------------------------
# The checkpoint spec
# ----------------------------------------------------------------------------------------

def is_num_batches_tracked(key: str) -> bool:
    return key.endswith('num_batches_tracked')


def checkpoint_spec(include_num_batches_tracked: bool = False,
                    max_disp: int = MAX_DISP) -> "collections.OrderedDict[str, Tuple[int, ...]]":
    """Key -> shape of the authors' BANet-2D state_dict (without the ``module.`` prefix)."""
    with torch.device('meta'):
        model = BANet2D(max_disp)
    spec = collections.OrderedDict()
    for k, v in model.state_dict().items():
        if not include_num_batches_tracked and is_num_batches_tracked(k):
            continue
        spec[k] = tuple(v.shape)
    return spec


def load_safetensors(path: str) -> BANet2D:
    """A BANet2D (eval mode, float32) with the weights of a safetensors model such as
    models/banet2d.safetensors (F16 or F32). Raises ValueError naming missing or unexpected
    keys (the BN counters and the fixed reduce_mean weight are not stored and not needed)."""
    from safetensors.torch import load_file
    tensors = {k: v.float() for k, v in load_file(path).items()}
    model = BANet2D()
    missing, unexpected = model.load_state_dict(tensors, strict=False)
    missing = [k for k in missing if not is_num_batches_tracked(k)
               and k != 'build_cv.reduce_mean.weight']
    if missing or unexpected:
        raise ValueError(f'{path}: not a BANet-2D model: missing {missing[:5]}, '
                         f'unexpected {unexpected[:5]}')
    return model.eval()


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())


CONVS = (nn.Conv2d, nn.Conv3d, nn.ConvTranspose2d, nn.ConvTranspose3d)
TRANSPOSED = (nn.ConvTranspose2d, nn.ConvTranspose3d)


def conv_macs(model: nn.Module, h: int, w: int, transposed_at: str = 'input', skip=()):
    """MACs of every conv (2-D or 3-D) per top-level part, from one forward pass on an
    H x W zero pair: cin/groups * cout * kernel volume * sites, where the sites are the
    output's, or a transposed conv's input's (transposed_at='input', as the architecture
    note and the bench count; 'output' counts them as the paper does). Convs whose names end
    in one of ``skip`` are left out. Returns (macs, intermediates)."""
    macs: Dict[str, int] = collections.defaultdict(int)
    hooks = []
    for name, mod in model.named_modules():
        if isinstance(mod, CONVS) and not name.endswith(tuple(skip)):
            def hook(m, inp, out, name=name):
                k = 1
                for s in m.kernel_size:
                    k *= s
                at_input = isinstance(m, TRANSPOSED) and transposed_at == 'input'
                sites = (inp[0] if at_input else out)[:, 0].numel()
                macs[name.split('.')[0]] += m.in_channels // m.groups * m.out_channels * k * sites
            hooks.append(mod.register_forward_hook(hook))
    model.eval()
    try:
        with torch.no_grad():
            x = torch.zeros(1, 3, h, w)
            _, inter = model(x, x, return_intermediates=True)
    finally:
        for hk in hooks:
            hk.remove()
    return macs, inter


def count_macs(model: BANet2D, h: int, w: int) -> Dict[str, int]:
    """MACs per top-level part, conv-transpose counted at input resolution
    (cin*cout/groups*k^2*H_in*W_in); the correlation counts 32 MACs per output element."""
    macs, inter = conv_macs(model, h, w, skip=('reduce_mean',))
    macs['build_cv'] += 32 * inter['corr'].numel()
    return dict(macs)


# ----------------------------------------------------------------------------------------
# CLI
# ----------------------------------------------------------------------------------------

def _self_test() -> int:
    torch.manual_seed(0)
    model = BANet2D().eval()
    sd = model.state_dict()
    spec = checkpoint_spec()
    n_params = count_parameters(model)
    n_buffers = sum(v.numel() for k, v in sd.items()
                    if not is_num_batches_tracked(k)) - n_params
    print(f'BANet-2D reference: max_disp {model.max_disp}, D {model.num_disp}')
    print(f'parameters: {n_params} ({n_params / 1e6:.3f} M), plus {n_buffers} BN running-stat values')
    print(f'state_dict keys: {len(sd)} ({len(spec)} without num_batches_tracked)')
    for prefix in ('fnet.conv_stem', 'fnet.block0.0', 'fnet.block3.3.0', 'fnet.block3.4.2',
                   'fnet.block4.2', 'fnet.deconv32_16'):
        assert any(k.startswith(prefix + '.') for k in spec), prefix
    assert 'fnet.blocks.6.0.conv_pw.weight' not in spec
    g = torch.Generator().manual_seed(0)
    left = torch.rand(1, 3, 64, 96, generator=g) * 255
    right = torch.roll(left, shifts=-3, dims=3)
    with torch.no_grad():
        disp, inter = model(left, right, return_intermediates=True)
    print('input  left/right', tuple(left.shape))
    for name, t in inter.items():
        print(f'  {name:12s} {str(tuple(t.shape)):22s} min {t.min().item():10.4g} '
              f'max {t.max().item():10.4g}')
    assert disp.shape == (1, 1, 64, 96)
    assert torch.isfinite(disp).all()
    assert torch.allclose(inter['up_weights'].sum(1), torch.ones(1, 64, 96), atol=1e-5)
    # padding helper: 70 x 100 -> 96 x 128, centred, then cropped back
    x = torch.rand(1, 3, 70, 100, generator=g) * 255
    xp, pads = pad_to_multiple(x)
    assert xp.shape[-2:] == (96, 128) and pads == (13, 13, 14, 14), (xp.shape, pads)
    assert torch.equal(crop(xp, pads), x)
    d2 = run_padded(model, x, x)
    assert d2.shape == (1, 1, 70, 100)
    print('padding 70x100 ->', tuple(xp.shape[-2:]), 'pads (top, bottom, left, right) =', pads,
          '-> disp', tuple(d2.shape))
    print('self-test OK')
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split('CLI:')[1])
    ap.add_argument('--self-test', action='store_true',
                    help='build the model, print parameter and key counts, run a 64x96 pair')
    ap.add_argument('--print-spec', action='store_true',
                    help='print "key shape" for every checkpoint tensor (num_batches_tracked '
                         'excluded unless --with-num-batches-tracked)')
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
        h, w = args.macs
        macs = count_macs(BANet2D(), h, w)
        for k in sorted(macs):
            print(f'{k:12s} {macs[k] / 1e9:8.3f} G')
        print(f'{"total":12s} {sum(macs.values()) / 1e9:8.3f} G')
    if args.self_test:
        return _self_test()
    return 0


if __name__ == '__main__':
    sys.exit(main())
