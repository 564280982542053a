#!/usr/bin/env python3
"""Synthetic rectified stereo pairs with exact disparity, in the spirit of FlyingThings3D.

Each scene is a slanted or curved background plus 5-20 objects (polygons, ellipses, blobs),
each with its own disparity surface d(x, y) = a*x + b*y + c (+ a curvature term for the
background), rendered back to front with exact occlusions into both views:

* every surface and its texture live in left-image coordinates;
* the left view sees surface k at pixel (x, y) if its mask covers (x, y);
* the right view sees, at pixel (x_r, y), the left-frame point x_l with x_l - d(x_l, y) = x_r
  (solved by fixed-point iteration, exact for planes after a few steps because |dd/dx| < 1);
* where several surfaces cover a pixel the nearest one (largest disparity) wins.

Textures: multi-octave value noise, stripes, checkers, natural-image patches (OpenCV's sample
pictures from Debian's opencv-doc when installed; the Aloe stereo pair is excluded because it
is a test pair), and textureless or specular-like patches (a highlight that moves between the
views, so it is not a matchable surface detail). The views then get different gain, gamma,
noise and blur.

Two recipes (--recipe). v1 is the generator the shipped model was first trained with; its
held-out split is the one docs/accuracy.md has tracked since, so v1 stays bit-for-bit
reproducible. v2 (the default) is meant to look more like real pictures: photographs from
several Debian packages as textures (TEXTURE_SOURCES), disparity ranges drawn log-uniformly
(most scenes well below the maximum, as in Middlebury or KITTI), more and steeper slanted
objects, thin occluders (sticks, stems, wires), and view-specific vignetting and colour casts.

Outputs, per split: <out>/<split>/<seed>_left.png, <seed>_right.png, <seed>_disp.pfm (left
disparity in pixels, float32 PFM) and pairs.txt ("left right gt" per line, the list format
banet_eval reads). Deterministic by seed; the test split uses seeds from a disjoint range.

    tools/synth_stereo.py --out data/synth --train 2000 --test 100
    tools/synth_stereo.py --out /tmp/s --train 4 --test 0 --height 256 --width 512 --max-disp 180
    tools/synth_stereo.py --out data/synth --recipe v1 --train 0 --test 100   # docs' held-out split
    tools/synth_stereo.py --list-textures                                     # pictures v2 uses
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from multiprocessing import Pool
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np

try:
    import cv2
except ImportError:  # pragma: no cover - reported in main()
    cv2 = None

TEST_SEED_BASE = 1_000_000  # test seeds never overlap train seeds (train < 1e6)
NATURAL_IMAGE_DIR = '/usr/share/doc/opencv-doc/examples/data'
# Test pairs and pictures that are themselves stereo/motion pairs are never used as textures.
EXCLUDED_TEXTURES = ('aloe', 'left', 'right', 'basketball', 'tsukuba', 'graf', 'Megamind')
# Recipe v2's texture pictures: (folder, names to take or None for every picture there).
# The photographs of Debian packages (apt-get install opencv-doc lomiri-wallpapers-16.04
# lomiri-wallpapers-20.04 mate-backgrounds ukui-wallpapers python3-skimage); a missing
# folder is skipped. scikit-image's motorcycle_* and the opencv-doc pairs are stereo pairs.
SKIMAGE_DATA = '/usr/lib/python3/dist-packages/skimage/data'
TEXTURE_SOURCES: Tuple[Tuple[str, Optional[Tuple[str, ...]]], ...] = (
    (NATURAL_IMAGE_DIR, None),
    ('/usr/share/backgrounds', None),  # lomiri (Ubuntu contest photos) and ukui wallpapers
    ('/usr/share/backgrounds/mate/nature', None),
    (SKIMAGE_DATA, ('astronaut.png', 'brick.png', 'camera.png', 'chelsea.png', 'coffee.png',
                    'coins.png', 'grass.png', 'gravel.png', 'hubble_deep_field.jpg',
                    'ihc.png', 'moon.png', 'rocket.jpg', 'color.png', 'retina.jpg')),
)
# Large wallpapers are scaled so their longer side is at most this (memory per worker; the
# patch zoom of 0.5-2 still spans fine and coarse detail). The opencv-doc pictures are smaller.
MAX_TEXTURE_SIDE = 1600


@dataclass(frozen=True)
class Recipe:
    """What a scene may contain. v1 must not change: its test split is docs' held-out split."""
    objects: Tuple[int, int]  # object count range [lo, hi)
    scene_max_log_uniform: bool  # scene's largest disparity: log-uniform (v2) or uniform (v1)
    object_slope: float  # largest |dd/dx|, |dd/dy| of an object's plane
    thin_rate: float  # share of objects that are thin occluders
    natural_weight: int  # natural-picture share of the textured kinds, out of 3 + this
    vignetting: bool  # view-specific vignetting and colour cast


RECIPES = {
    'v1': Recipe(objects=(5, 21), scene_max_log_uniform=False, object_slope=0.125,
                 thin_rate=0.0, natural_weight=2, vignetting=False),
    'v2': Recipe(objects=(8, 31), scene_max_log_uniform=True, object_slope=0.3,
                 thin_rate=0.25, natural_weight=4, vignetting=True),
}


# ----------------------------------------------------------------------------------------
# Textures (float32 RGB in [0, 1], shape [H, Wc, 3])
# ----------------------------------------------------------------------------------------

def value_noise(rng: np.random.Generator, h: int, w: int, octaves: int = 5) -> np.ndarray:
    out = np.zeros((h, w, 3), np.float32)
    amp, total = 1.0, 0.0
    cell = rng.uniform(2.0, 40.0)
    for _ in range(octaves):
        gh, gw = max(2, int(h / cell) + 2), max(2, int(w / cell) + 2)
        grid = rng.random((gh, gw, 3), dtype=np.float32)
        out += amp * cv2.resize(grid, (w, h), interpolation=cv2.INTER_CUBIC)
        total += amp
        amp *= rng.uniform(0.4, 0.7)
        cell = max(1.0, cell / 2.0)
    out /= total
    out = (out - out.min()) / max(1e-6, float(out.max() - out.min()))
    return out


def random_colour(rng: np.random.Generator) -> np.ndarray:
    return rng.random(3, dtype=np.float32)


def stripes(rng: np.random.Generator, h: int, w: int) -> np.ndarray:
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    theta = rng.uniform(0, np.pi)
    period = rng.uniform(3.0, 30.0)
    phase = (xx * np.cos(theta) + yy * np.sin(theta)) * (2 * np.pi / period)
    wave = 0.5 + 0.5 * np.sin(phase + rng.uniform(0, 2 * np.pi))
    if rng.random() < 0.5:
        wave = (wave > 0.5).astype(np.float32)
    c0, c1 = random_colour(rng), random_colour(rng)
    tex = c0 + (c1 - c0) * wave[..., None]
    return tex + 0.15 * (value_noise(rng, h, w, 3) - 0.5)


def checkers(rng: np.random.Generator, h: int, w: int) -> np.ndarray:
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    size = rng.uniform(4.0, 40.0)
    theta = rng.uniform(0, np.pi / 2)
    u = xx * np.cos(theta) + yy * np.sin(theta)
    v = -xx * np.sin(theta) + yy * np.cos(theta)
    board = ((np.floor(u / size) + np.floor(v / size)) % 2).astype(np.float32)
    c0, c1 = random_colour(rng), random_colour(rng)
    return c0 + (c1 - c0) * board[..., None] + 0.1 * (value_noise(rng, h, w, 3) - 0.5)


def flat(rng: np.random.Generator, h: int, w: int) -> np.ndarray:
    """Textureless: one colour, a faint gradient, sensor-level grain added later."""
    c = random_colour(rng)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    grad = 0.05 * rng.standard_normal(2).astype(np.float32)
    return c + (grad[0] * xx / w + grad[1] * yy / h)[..., None]


def texture_files(sources: Sequence[Tuple[str, Optional[Tuple[str, ...]]]]) -> List[str]:
    """The picture files of (folder, names or None) sources, stereo and test pairs left out."""
    files: List[str] = []
    for folder, names in sources:
        if not os.path.isdir(folder):
            continue
        for name in sorted(os.listdir(folder)):
            path = os.path.join(folder, name)
            if not os.path.isfile(path) or not name.lower().endswith(('.jpg', '.jpeg', '.png')):
                continue
            if names is not None and name not in names:
                continue
            if any(name.lower().startswith(x.lower()) for x in EXCLUDED_TEXTURES):
                continue
            files.append(path)
    return files


def read_texture_picture(path: str) -> Optional[np.ndarray]:
    """The picture (BGR uint8) scaled to at most MAX_TEXTURE_SIDE; None if unreadable or
    under 128 px on a side (too small to crop a texture from)."""
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None or min(img.shape[:2]) < 128:
        return None
    scale = MAX_TEXTURE_SIDE / max(img.shape[:2])
    if scale < 1:
        img = cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    return img


class NaturalImages:
    """Random crops of natural pictures (loaded lazily, once per worker), kept as uint8."""

    def __init__(self, source: 'str | Sequence[str]'):
        """source: one folder (every picture in it), or a list of picture files."""
        files = texture_files([(source, None)]) if isinstance(source, str) else list(source)
        self.images: List[np.ndarray] = []
        for path in files:
            img = read_texture_picture(path)
            if img is not None:
                self.images.append(np.ascontiguousarray(img[..., ::-1]))

    def patch(self, rng: np.random.Generator, h: int, w: int) -> Optional[np.ndarray]:
        if not self.images:
            return None
        img = self.images[rng.integers(len(self.images))].astype(np.float32) / 255.0
        zoom = rng.uniform(0.5, 2.0)
        src = cv2.resize(img, None, fx=zoom, fy=zoom, interpolation=cv2.INTER_LINEAR)
        if src.shape[0] < h or src.shape[1] < w:
            src = cv2.resize(src, (max(w, src.shape[1]), max(h, src.shape[0])))
        y0 = rng.integers(0, src.shape[0] - h + 1)
        x0 = rng.integers(0, src.shape[1] - w + 1)
        out = src[y0:y0 + h, x0:x0 + w].copy()
        if rng.random() < 0.5:
            out = out[:, ::-1]
        return np.ascontiguousarray(out)


def texture(rng: np.random.Generator, h: int, w: int, natural: NaturalImages,
            textureless_rate: float, natural_weight: int = 2) -> Tuple[np.ndarray, bool]:
    """A texture and whether it is textureless (flat)."""
    if rng.random() < textureless_rate:
        return flat(rng, h, w), True
    kind = rng.choice(['noise', 'stripes', 'checkers'] + ['natural'] * natural_weight)
    if kind == 'natural':
        tex = natural.patch(rng, h, w)
        if tex is not None:
            return tex, False
        kind = 'noise'
    if kind == 'noise':
        tex = value_noise(rng, h, w)
        tex = tex * rng.uniform(0.3, 1.0) + random_colour(rng) * rng.uniform(0, 0.5)
        return tex, False
    if kind == 'stripes':
        return stripes(rng, h, w), False
    return checkers(rng, h, w), False


# ----------------------------------------------------------------------------------------
# Shapes (masks in left-frame coordinates, float32 in [0, 1], anti-aliased)
# ----------------------------------------------------------------------------------------

def shape_mask(rng: np.random.Generator, h: int, w: int, cx: float, cy: float,
               radius: float, thin: bool = False) -> np.ndarray:
    mask = np.zeros((h, w), np.uint8)
    kind = 'thin' if thin else rng.choice(['polygon', 'ellipse', 'blob'])
    shift = 4  # sub-pixel vertex precision for cv2 drawing
    if kind == 'thin':
        # A stick, stem or wire: a bent polyline 1.5-10 px thick across the object's extent.
        n = int(rng.integers(2, 5))
        theta = rng.uniform(0, np.pi)
        t = np.linspace(-1.0, 1.0, n) * radius * rng.uniform(1.0, 2.5)
        bend = rng.normal(0, 0.15 * radius, n)
        pts = np.stack([cx + t * np.cos(theta) - bend * np.sin(theta),
                        cy + t * np.sin(theta) + bend * np.cos(theta)], 1)
        thickness = max(1, int(round(rng.uniform(1.5, 10.0))))
        cv2.polylines(mask, [np.round(pts * 16).astype(np.int32)], False, 255, thickness,
                      cv2.LINE_AA, shift)
    elif kind == 'ellipse':
        axes = (int(radius * rng.uniform(0.4, 1.0) * 16), int(radius * rng.uniform(0.4, 1.0) * 16))
        cv2.ellipse(mask, (int(cx * 16), int(cy * 16)), axes, rng.uniform(0, 180), 0, 360, 255,
                    -1, cv2.LINE_AA, shift)
    else:
        n = rng.integers(3, 9) if kind == 'polygon' else rng.integers(8, 16)
        angles = np.sort(rng.uniform(0, 2 * np.pi, n))
        spread = 0.3 if kind == 'polygon' else 0.6
        radii = radius * rng.uniform(1.0 - spread, 1.0, n)
        pts = np.stack([cx + radii * np.cos(angles), cy + radii * np.sin(angles)], 1)
        pts = np.round(pts * 16).astype(np.int32)
        if kind == 'blob':
            pts_f = pts.astype(np.float32)
            # Smooth the outline (a closed moving average) so it reads as a blob.
            pts_f = (np.roll(pts_f, 1, 0) + 2 * pts_f + np.roll(pts_f, -1, 0)) / 4
            pts = np.round(pts_f).astype(np.int32)
        cv2.fillPoly(mask, [pts], 255, cv2.LINE_AA, shift)
    return mask.astype(np.float32) / 255.0


# ----------------------------------------------------------------------------------------
# Scene and rendering
# ----------------------------------------------------------------------------------------

class Surface:
    """Disparity d(x, y) = a*x + b*y + c + q*((x - x0)^2 + (y - y0)^2) in left pixels."""

    def __init__(self, a: float, b: float, c: float, q: float = 0.0, x0: float = 0.0,
                 y0: float = 0.0):
        self.a, self.b, self.c, self.q, self.x0, self.y0 = a, b, c, q, x0, y0

    def disparity(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        d = self.a * x + self.b * y + self.c
        if self.q:
            d = d + self.q * ((x - self.x0) ** 2 + (y - self.y0) ** 2)
        return np.asarray(d, np.float32)  # cv2.remap wants float32 maps


def left_coordinate_for_right(surface: Surface, xr: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x_l with x_l - d(x_l, y) = x_r, by fixed-point iteration (|dd/dx| < 1 by construction)."""
    xl = xr + surface.disparity(xr, y)
    for _ in range(8):
        xl = xr + surface.disparity(xl, y)
    return xl


class Layer:
    def __init__(self, surface: Surface, mask: Optional[np.ndarray], tex: np.ndarray,
                 highlight: Optional[Tuple[float, float, float, float]]):
        self.surface = surface
        self.mask = mask  # None: covers everything (the background)
        self.tex = tex
        self.highlight = highlight  # (cx, cy, radius, view shift) of a specular-like spot


def make_scene(rng: np.random.Generator, h: int, w: int, max_disp: float,
               natural: NaturalImages, recipe: Recipe = RECIPES['v1']) -> Tuple[List[Layer], int]:
    """Layers back to front and the left-frame canvas width they are defined over."""
    if recipe.scene_max_log_uniform:
        # Most real scenes use a fraction of the range: Middlebury Aloe at half size spans
        # 22-105 px of 641 columns. Log-uniform from max/8 gives a median near 0.35 * max.
        scene_max = float(np.exp(rng.uniform(np.log(max_disp / 8), np.log(max_disp))))
    else:
        scene_max = rng.uniform(0.25, 1.0) * max_disp
    canvas_w = w + int(np.ceil(max_disp)) + 2  # the right view looks up to max_disp further right
    layers: List[Layer] = []

    # Background: slanted plane, sometimes curved; the farthest part of the scene.
    bg_c = rng.uniform(0.0, 0.35) * scene_max
    slope = 0.3 * scene_max / w
    a, b = rng.uniform(-slope, slope), rng.uniform(-slope, slope) * w / h
    q = 0.0
    if rng.random() < 0.4:
        q = rng.uniform(-1.0, 1.0) * 0.15 * scene_max / (w * w / 4.0)
    bg = Surface(a, b, bg_c, q, w / 2, h / 2)
    # Keep the background at d >= 0 everywhere: every pixel of the canvas, borders included.
    probe_y, probe_x = np.mgrid[0:h, 0:canvas_w].astype(np.float32)
    offset = -float(bg.disparity(probe_x, probe_y).min())
    bg.c += max(0.0, offset)
    tex, _ = texture(rng, h, canvas_w, natural, textureless_rate=0.1,
                     natural_weight=recipe.natural_weight)
    layers.append(Layer(bg, None, tex, None))

    n_objects = int(rng.integers(*recipe.objects))
    nearest = scene_max
    if recipe.scene_max_log_uniform:
        # A small scene range under a curved background: keep some depth for the objects.
        nearest = min(max_disp, max(scene_max, bg.c + 8.0))
    depths = np.sort(rng.uniform(bg.c, max(nearest, bg.c), n_objects))  # back to front
    for c in depths:
        radius = rng.uniform(0.05, 0.35) * min(h, w)
        cx = rng.uniform(-0.1, 1.1) * w  # left-frame centre; may lie partly outside
        cy = rng.uniform(-0.1, 1.1) * h
        thin = recipe.thin_rate > 0 and rng.random() < recipe.thin_rate
        mask = shape_mask(rng, h, canvas_w, cx, cy, radius, thin)
        if mask.max() == 0:
            continue
        max_slope = recipe.object_slope
        a, b = rng.uniform(-max_slope, max_slope), rng.uniform(-max_slope, max_slope)
        surf = Surface(a, b, 0.0)
        surf.c = c - (a * cx + b * cy)  # d(cx, cy) = c
        # Clamp the plane's range to [0, max_disp] over the object's extent by flattening it.
        ys, xs = np.nonzero(mask > 0)
        d = surf.disparity(xs.astype(np.float32), ys.astype(np.float32))
        if d.min() < 0 or d.max() > max_disp:
            surf = Surface(0.0, 0.0, float(np.clip(c, 0, max_disp)))
        tex, is_flat = texture(rng, h, canvas_w, natural, textureless_rate=0.15,
                               natural_weight=recipe.natural_weight)
        highlight = None
        if is_flat or rng.random() < 0.15:
            highlight = (cx, cy, radius * rng.uniform(0.2, 0.6), rng.uniform(-6, 6))
        layers.append(Layer(surf, mask, tex, highlight))
    return layers, canvas_w


def render_view(layers: List[Layer], h: int, w: int, right: bool) -> Tuple[np.ndarray, np.ndarray]:
    """The view's image [h, w, 3] and its disparity (of the visible surface, left pixels)."""
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
    image = np.zeros((h, w, 3), np.float32)
    disp = np.full((h, w), -np.inf, np.float32)
    for layer in layers:  # back to front; nearer layers have larger disparity
        xl = left_coordinate_for_right(layer.surface, xs, ys) if right else xs
        d = layer.surface.disparity(xl, ys).astype(np.float32)
        tex = cv2.remap(layer.tex.astype(np.float32), xl, ys, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
        if layer.highlight is not None:
            hx, hy, hr, shift = layer.highlight
            # The highlight moves with the viewpoint, not with the surface.
            spot_x = hx + (shift if right else 0.0)
            spot = np.exp(-((xl - spot_x) ** 2 + (ys - hy) ** 2) / (2 * hr * hr))
            tex = tex + 0.8 * spot[..., None].astype(np.float32)
        if layer.mask is None:
            cover = np.ones((h, w), np.float32)
        else:
            cover = cv2.remap(layer.mask, xl, ys, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                              borderValue=0)
        # Anti-aliased edges blend colour; disparity takes the surface where it covers > 50 %.
        in_front = d >= disp
        alpha = np.where(in_front, cover, 0.0)[..., None]
        image = image * (1 - alpha) + tex * alpha
        take = in_front & (cover > 0.5)
        disp = np.where(take, d, disp)
    return image, disp


def photometric(rng: np.random.Generator, image: np.ndarray, vignetting: bool = False) -> np.ndarray:
    """Per-view camera differences: gain, colour balance, gamma, blur, noise (and, in v2,
    vignetting centred off-axis and a colour cast that grows across the frame)."""
    out = np.clip(image, 0, 1)
    if vignetting:
        h, w = out.shape[:2]
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        cx, cy = rng.uniform(0.3, 0.7) * w, rng.uniform(0.3, 0.7) * h
        r2 = ((xx - cx) ** 2 + (yy - cy) ** 2) / float(w * w / 4 + h * h / 4)
        out = out * (1 - rng.uniform(0.0, 0.4) * r2)[..., None]
        cast = rng.uniform(-0.06, 0.06, 3).astype(np.float32)
        out = out * (1 + cast * (xx / w - 0.5)[..., None])
    out = out * rng.uniform(0.75, 1.25) * rng.uniform(0.92, 1.08, 3).astype(np.float32)
    out = np.clip(out, 0, 1) ** rng.uniform(0.8, 1.25)
    if rng.random() < 0.5:
        sigma = rng.uniform(0.3, 1.2)
        out = cv2.GaussianBlur(out, (0, 0), sigma)
    out = out + rng.normal(0, rng.uniform(0.002, 0.02), out.shape).astype(np.float32)
    return np.clip(out, 0, 1)


def generate_pair(seed: int, h: int, w: int, max_disp: float, natural: NaturalImages,
                  recipe: Recipe = RECIPES['v1']) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(left uint8 RGB, right uint8 RGB, left disparity float32)."""
    rng = np.random.default_rng(seed)
    layers, _ = make_scene(rng, h, w, max_disp, natural, recipe)
    left, disp = render_view(layers, h, w, right=False)
    right, _ = render_view(layers, h, w, right=True)
    left = photometric(rng, left, recipe.vignetting)
    right = photometric(rng, right, recipe.vignetting)
    to8 = lambda im: np.round(im * 255).astype(np.uint8)  # noqa: E731
    return to8(left), to8(right), disp.astype(np.float32)


# ----------------------------------------------------------------------------------------
# Files
# ----------------------------------------------------------------------------------------

def write_pfm(path: str, plane: np.ndarray) -> None:
    """One-channel PFM, little-endian (negative scale), rows bottom to top."""
    plane = np.asarray(plane, np.float32)
    with open(path, 'wb') as f:
        f.write(f'Pf\n{plane.shape[1]} {plane.shape[0]}\n-1\n'.encode('ascii'))
        f.write(np.ascontiguousarray(plane[::-1]).astype('<f4').tobytes())


def read_pfm(path: str) -> np.ndarray:
    with open(path, 'rb') as f:
        kind = f.readline().strip()
        if kind not in (b'Pf', b'PF'):
            raise ValueError(f'{path}: not a PFM file')
        w, h = (int(v) for v in f.readline().split())
        scale = float(f.readline())
        channels = 3 if kind == b'PF' else 1
        data = np.frombuffer(f.read(), dtype='<f4' if scale < 0 else '>f4')
    if data.size != w * h * channels:
        raise ValueError(f'{path}: truncated PFM ({data.size} of {w * h * channels} values)')
    data = data.reshape(h, w, channels) if channels == 3 else data.reshape(h, w)
    return np.ascontiguousarray(data[::-1]).astype(np.float32)


def copy_textures(files: List[str], folder: str) -> int:
    """The pictures, scaled to MAX_TEXTURE_SIDE, as <source folder>_<name>.jpg in `folder`."""
    os.makedirs(folder, exist_ok=True)
    total = 0
    for path in files:
        img = read_texture_picture(path)
        if img is None:
            continue
        source = os.path.basename(os.path.dirname(path))
        name = f'{source}_{os.path.splitext(os.path.basename(path))[0]}.jpg'
        out = os.path.join(folder, name)
        if not cv2.imwrite(out, img, [cv2.IMWRITE_JPEG_QUALITY, 95]):
            print(f'error: cannot write {out}', file=sys.stderr)
            return 3
        total += os.path.getsize(out)
    print(f'{len(os.listdir(folder))} pictures, {total / 2**20:.1f} MiB in {folder}')
    return 0


_NATURAL: Optional[NaturalImages] = None  # per worker process, loaded once


def _worker_init(files: List[str]) -> None:
    global _NATURAL
    cv2.setNumThreads(1)
    _NATURAL = NaturalImages(files)


def _write_one(job: Tuple[str, int, int, int, float, str]) -> str:
    folder, seed, h, w, max_disp, recipe = job
    assert _NATURAL is not None
    left, right, disp = generate_pair(seed, h, w, max_disp, _NATURAL, RECIPES[recipe])
    stem = os.path.join(folder, f'{seed:07d}')
    cv2.imwrite(stem + '_left.png', left[..., ::-1])
    cv2.imwrite(stem + '_right.png', right[..., ::-1])
    write_pfm(stem + '_disp.pfm', disp)
    return f'{seed:07d}_left.png {seed:07d}_right.png {seed:07d}_disp.pfm'


def write_split(out: str, split: str, seeds: List[int], args: argparse.Namespace) -> None:
    folder = os.path.join(out, split)
    os.makedirs(folder, exist_ok=True)
    jobs = [(folder, s, args.height, args.width, args.max_disp, args.recipe) for s in seeds]
    lines: List[str] = []
    start = time.time()

    def report(results):
        for i, line in enumerate(results):
            lines.append(line)
            if not args.quiet and ((i + 1) % 50 == 0 or i + 1 == len(jobs)):
                rate = (i + 1) / max(1e-6, time.time() - start)
                print(f'{split}: {i + 1}/{len(jobs)} pairs ({rate:.1f}/s, '
                      f'ETA {(len(jobs) - i - 1) / rate:.0f} s)', file=sys.stderr, flush=True)

    if args.jobs == 1:
        # In-process: no fork (forking a process whose OpenMP threads have run can hang).
        _worker_init(args.texture_files)
        report(map(_write_one, jobs))
    else:
        with Pool(args.jobs, initializer=_worker_init, initargs=(args.texture_files,)) as pool:
            report(pool.imap(_write_one, jobs, chunksize=4))
    with open(os.path.join(folder, 'pairs.txt'), 'w') as f:
        f.write(f'# synth_stereo.py {split} split: recipe {args.recipe}, {len(seeds)} pairs, '
                f'{args.height}x{args.width}, max disparity {args.max_disp:g}, '
                f'{len(args.texture_files)} texture pictures; left right gt\n')
        f.write('\n'.join(lines) + '\n')


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog='Example: tools/synth_stereo.py --out data/synth '
                                        '--train 2000 --test 100')
    ap.add_argument('--out', help='output folder (train/ and test/ inside); required unless '
                    '--list-textures')
    ap.add_argument('--train', type=int, default=2000, help='training pairs (seeds 0..N-1)')
    ap.add_argument('--test', type=int, default=100,
                    help=f'held-out pairs (seeds {TEST_SEED_BASE}..)')
    ap.add_argument('--seed-offset', type=int, default=0, help='first training seed')
    ap.add_argument('--height', type=int, default=256)
    ap.add_argument('--width', type=int, default=512)
    ap.add_argument('--max-disp', type=float, default=180.0, help='largest disparity, pixels')
    ap.add_argument('--recipe', choices=sorted(RECIPES), default='v2',
                    help='scene recipe (v1: the docs\' held-out split; v2: default)')
    ap.add_argument('--textures', action='append', metavar='FOLDER',
                    help='folder of pictures for textures, repeatable (default: v1 opencv-doc\'s '
                         'samples; v2 TEXTURE_SOURCES, the photographs of Debian packages)')
    ap.add_argument('--list-textures', action='store_true',
                    help='print the pictures the recipe would use and exit')
    ap.add_argument('--copy-textures', metavar='DIR',
                    help='write the pictures the recipe would use into DIR, scaled as the '
                         'generator scales them (JPEG, quality 95), and exit: a small folder '
                         'to carry to a machine without the Debian packages')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    ap.add_argument('--quiet', action='store_true')
    args = ap.parse_args(argv)
    if cv2 is None:
        print('synth_stereo.py needs OpenCV for Python: pip install opencv-python-headless',
              file=sys.stderr)
        return 2
    if args.height < 32 or args.width < 32 or args.max_disp <= 0 or args.train < 0 \
            or args.test < 0 or args.seed_offset + args.train > TEST_SEED_BASE:
        ap.error('need height, width >= 32, max-disp > 0, and training seeds below '
                 f'{TEST_SEED_BASE}')
    if args.max_disp >= args.width:
        ap.error('--max-disp must be smaller than --width')
    if args.textures:
        args.texture_files = texture_files([(t, None) for t in args.textures])
    elif args.recipe == 'v1':
        args.texture_files = texture_files([(NATURAL_IMAGE_DIR, None)])
    else:
        args.texture_files = texture_files(TEXTURE_SOURCES)
    if args.list_textures:
        print('\n'.join(args.texture_files))
        return 0
    if args.copy_textures:
        return copy_textures(args.texture_files, args.copy_textures)
    if not args.out:
        ap.error('--out is required')
    if not args.texture_files and not args.quiet:
        print('note: no texture pictures found; procedural textures only (Debian: apt-get '
              'install opencv-doc, and for v2 the packages named in TEXTURE_SOURCES)',
              file=sys.stderr)
    if args.train:
        write_split(args.out, 'train', list(range(args.seed_offset,
                                                  args.seed_offset + args.train)), args)
    if args.test:
        write_split(args.out, 'test', list(range(TEST_SEED_BASE, TEST_SEED_BASE + args.test)),
                    args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
