#!/usr/bin/env python3
"""Golden data for a shipped model: the PyTorch reference's disparity on one synthetic pair.

The library's test of the shipped model (tests/model/test_shipped_model.cpp) loads
models/banet2d.safetensors, runs this pair and compares with what tools/banet_ref.py computes
from the same file (float32 and float64), and checks against the pair's ground truth that
the model is a trained one. Writes one safetensors file:

    left, right     [1, 3, H, W] float32, integers 0..255 (the 8-bit images)
    gt              [1, 1, H, W] float32 ground-truth disparity (synth_stereo.py)
    disp            [1, 1, H, W] the reference's float32 disparity
    disp_f64        [1, 1, H, W] the same weights run in float64 (rounded to float32)

    tools/make_model_golden.py models/banet2d.safetensors tests/data/banet2d_shipped_golden.safetensors
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
from typing import List, Optional

import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import banet_ref  # noqa: E402
import convert_checkpoint  # noqa: E402
import synth_stereo  # noqa: E402

# A held-out seed (test range), procedural textures only so that the pair does not depend
# on which opencv-doc pictures are installed.
GOLDEN_SEED = synth_stereo.TEST_SEED_BASE + 500_000
GOLDEN_H, GOLDEN_W, GOLDEN_MAX_DISP = 96, 160, 40.0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 epilog=__doc__.split('\n\n', 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('model', help='BANet-2D safetensors (e.g. models/banet2d.safetensors)')
    ap.add_argument('output', help='golden safetensors file to write')
    args = ap.parse_args(argv)

    left, right, gt = synth_stereo.generate_pair(GOLDEN_SEED, GOLDEN_H, GOLDEN_W,
                                                 GOLDEN_MAX_DISP,
                                                 synth_stereo.NaturalImages('/nonexistent'))
    to_t = lambda a: torch.from_numpy(a.astype(np.float32)).permute(2, 0, 1)[None]  # noqa
    lt, rt = to_t(left), to_t(right)
    try:
        model = banet_ref.load_safetensors(args.model)
    except (OSError, ValueError) as e:
        raise SystemExit(f'error: {e}')
    with torch.no_grad():
        disp = banet_ref.run_padded(model, lt, rt)
        model64 = copy.deepcopy(model).double()
        disp64 = banet_ref.run_padded(model64, lt.double(), rt.double()).float()
    err = (disp[0, 0] - torch.from_numpy(gt)).abs()
    print(f'{args.model}: EPE {err.mean():.3f} px on the golden pair ({GOLDEN_H}x{GOLDEN_W}, '
          f'seed {GOLDEN_SEED}); float32 vs float64 max {(disp - disp64).abs().max():.2e} px',
          file=sys.stderr)
    tensors = {'left': lt.contiguous(), 'right': rt.contiguous(),
               'gt': torch.from_numpy(gt)[None, None].contiguous(),
               'disp': disp.contiguous(), 'disp_f64': disp64.contiguous()}
    meta = {'format': 'banet2d-model-golden', 'model_file': os.path.basename(args.model),
            'seed': str(GOLDEN_SEED), 'generator': 'tools/make_model_golden.py'}
    convert_checkpoint.write_safetensors(args.output, tensors, meta)
    print(f'wrote {args.output} ({os.path.getsize(args.output)} bytes)', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
