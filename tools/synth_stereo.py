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

Outputs, per split: <out>/<split>/<seed>_left.png, <seed>_right.png, <seed>_disp.pfm (left
disparity in pixels, float32 PFM) and pairs.txt ("left right gt" per line, the list format
banet_eval reads). Deterministic by seed; the test split uses seeds from a disjoint range.

    tools/synth_stereo.py --out data/synth --train 2000 --test 100
    tools/synth_stereo.py --out /tmp/s --train 4 --test 0 --height 256 --width 512 --max-disp 180
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from multiprocessing import Pool
from typing import List, Optional, Tuple

import numpy as np

try:
    import cv2
except ImportError:  # pragma: no cover - reported in main()
    cv2 = None

TEST_SEED_BASE = 1_000_000  # test seeds never overlap train seeds (train < 1e6)
NATURAL_IMAGE_DIR = '/usr/share/doc/opencv-doc/examples/data'
# Test pairs and pictures that are themselves stereo/motion pairs are never used as textures.
EXCLUDED_TEXTURES = ('aloe', 'left', 'right', 'basketball', 'tsukuba', 'graf', 'Megamind')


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


class NaturalImages:
    """Random crops of natural pictures (loaded lazily, once per worker)."""

    def __init__(self, folder: str):
        self.images: List[np.ndarray] = []
        if not os.path.isdir(folder):
            return
        for name in sorted(os.listdir(folder)):
            if not name.lower().endswith(('.jpg', '.png')):
                continue
            if any(name.lower().startswith(x.lower()) for x in EXCLUDED_TEXTURES):
                continue
            img = cv2.imread(os.path.join(folder, name), cv2.IMREAD_COLOR)
            if img is None or min(img.shape[:2]) < 128:
                continue
            self.images.append(img[..., ::-1].astype(np.float32) / 255.0)

    def patch(self, rng: np.random.Generator, h: int, w: int) -> Optional[np.ndarray]:
        if not self.images:
            return None
        img = self.images[rng.integers(len(self.images))]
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
            textureless_rate: float) -> Tuple[np.ndarray, bool]:
    """A texture and whether it is textureless (flat)."""
    if rng.random() < textureless_rate:
        return flat(rng, h, w), True
    kind = rng.choice(['noise', 'stripes', 'checkers', 'natural', 'natural'])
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
               radius: float) -> np.ndarray:
    mask = np.zeros((h, w), np.uint8)
    kind = rng.choice(['polygon', 'ellipse', 'blob'])
    shift = 4  # sub-pixel vertex precision for cv2 drawing
    if kind == 'ellipse':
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
               natural: NaturalImages) -> Tuple[List[Layer], int]:
    """Layers back to front and the left-frame canvas width they are defined over."""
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
    tex, _ = texture(rng, h, canvas_w, natural, textureless_rate=0.1)
    layers.append(Layer(bg, None, tex, None))

    n_objects = int(rng.integers(5, 21))
    depths = np.sort(rng.uniform(bg.c, scene_max, n_objects))  # back to front
    for c in depths:
        radius = rng.uniform(0.05, 0.35) * min(h, w)
        cx = rng.uniform(-0.1, 1.1) * w  # left-frame centre; may lie partly outside
        cy = rng.uniform(-0.1, 1.1) * h
        mask = shape_mask(rng, h, canvas_w, cx, cy, radius)
        if mask.max() == 0:
            continue
        max_slope = 0.25
        a, b = rng.uniform(-max_slope, max_slope) * 0.5, rng.uniform(-max_slope, max_slope) * 0.5
        surf = Surface(a, b, 0.0)
        surf.c = c - (a * cx + b * cy)  # d(cx, cy) = c
        # Clamp the plane's range to [0, max_disp] over the object's extent by flattening it.
        ys, xs = np.nonzero(mask > 0)
        d = surf.disparity(xs.astype(np.float32), ys.astype(np.float32))
        if d.min() < 0 or d.max() > max_disp:
            surf = Surface(0.0, 0.0, float(np.clip(c, 0, max_disp)))
        tex, is_flat = texture(rng, h, canvas_w, natural, textureless_rate=0.15)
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


def photometric(rng: np.random.Generator, image: np.ndarray) -> np.ndarray:
    """Per-view camera differences: gain, colour balance, gamma, blur, noise."""
    out = np.clip(image, 0, 1)
    out = out * rng.uniform(0.75, 1.25) * rng.uniform(0.92, 1.08, 3).astype(np.float32)
    out = np.clip(out, 0, 1) ** rng.uniform(0.8, 1.25)
    if rng.random() < 0.5:
        sigma = rng.uniform(0.3, 1.2)
        out = cv2.GaussianBlur(out, (0, 0), sigma)
    out = out + rng.normal(0, rng.uniform(0.002, 0.02), out.shape).astype(np.float32)
    return np.clip(out, 0, 1)


def generate_pair(seed: int, h: int, w: int, max_disp: float,
                  natural: NaturalImages) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(left uint8 RGB, right uint8 RGB, left disparity float32)."""
    rng = np.random.default_rng(seed)
    layers, _ = make_scene(rng, h, w, max_disp, natural)
    left, disp = render_view(layers, h, w, right=False)
    right, _ = render_view(layers, h, w, right=True)
    left = photometric(rng, left)
    right = photometric(rng, right)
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


_NATURAL: Optional[NaturalImages] = None  # per worker process, loaded once


def _worker_init(folder: str) -> None:
    global _NATURAL
    cv2.setNumThreads(1)
    _NATURAL = NaturalImages(folder)


def _write_one(job: Tuple[str, int, int, int, float]) -> str:
    folder, seed, h, w, max_disp = job
    assert _NATURAL is not None
    left, right, disp = generate_pair(seed, h, w, max_disp, _NATURAL)
    stem = os.path.join(folder, f'{seed:07d}')
    cv2.imwrite(stem + '_left.png', left[..., ::-1])
    cv2.imwrite(stem + '_right.png', right[..., ::-1])
    write_pfm(stem + '_disp.pfm', disp)
    return f'{seed:07d}_left.png {seed:07d}_right.png {seed:07d}_disp.pfm'


def write_split(out: str, split: str, seeds: List[int], args: argparse.Namespace) -> None:
    folder = os.path.join(out, split)
    os.makedirs(folder, exist_ok=True)
    jobs = [(folder, s, args.height, args.width, args.max_disp) for s in seeds]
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
        _worker_init(args.textures)
        report(map(_write_one, jobs))
    else:
        with Pool(args.jobs, initializer=_worker_init, initargs=(args.textures,)) as pool:
            report(pool.imap(_write_one, jobs, chunksize=4))
    with open(os.path.join(folder, 'pairs.txt'), 'w') as f:
        f.write(f'# synth_stereo.py {split} split: {len(seeds)} pairs, {args.height}x{args.width}, '
                f'max disparity {args.max_disp:g}; left right gt\n')
        f.write('\n'.join(lines) + '\n')


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog='Example: tools/synth_stereo.py --out data/synth '
                                        '--train 2000 --test 100')
    ap.add_argument('--out', required=True, help='output folder (train/ and test/ inside)')
    ap.add_argument('--train', type=int, default=2000, help='training pairs (seeds 0..N-1)')
    ap.add_argument('--test', type=int, default=100,
                    help=f'held-out pairs (seeds {TEST_SEED_BASE}..)')
    ap.add_argument('--seed-offset', type=int, default=0, help='first training seed')
    ap.add_argument('--height', type=int, default=256)
    ap.add_argument('--width', type=int, default=512)
    ap.add_argument('--max-disp', type=float, default=180.0, help='largest disparity, pixels')
    ap.add_argument('--textures', default=NATURAL_IMAGE_DIR,
                    help='folder of natural pictures for textures (default: opencv-doc samples)')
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
    if not os.path.isdir(args.textures) and not args.quiet:
        print(f'note: {args.textures} not found; no natural-image textures '
              '(Debian: apt-get install opencv-doc)', file=sys.stderr)
    if args.train:
        write_split(args.out, 'train', list(range(args.seed_offset,
                                                  args.seed_offset + args.train)), args)
    if args.test:
        write_split(args.out, 'test', list(range(TEST_SEED_BASE, TEST_SEED_BASE + args.test)),
                    args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
