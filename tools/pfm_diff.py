#!/usr/bin/env python3
"""Largest and mean absolute difference of two PFM disparity maps of one size.

    tools/pfm_diff.py A.pfm B.pfm [--max-abs LIMIT]

Standard library only (no venv needed). Prints "N pixels, max |A-B| X px, mean Y px";
with --max-abs, exits 1 when X exceeds LIMIT. Exit 2: unreadable or mismatched files.
"""
import argparse
import array
import math
import sys


def read_pfm(path):
    with open(path, 'rb') as f:
        kind = f.readline().strip()
        if kind != b'Pf':
            raise ValueError(f'{path}: not a one-channel PFM (header {kind!r})')
        width, height = (int(v) for v in f.readline().split())
        scale = float(f.readline())
        values = array.array('f')
        values.frombytes(f.read(width * height * 4))
    if len(values) != width * height:
        raise ValueError(f'{path}: truncated ({len(values)} of {width * height} values)')
    if (scale > 0) != (sys.byteorder == 'big'):  # negative scale: little-endian
        values.byteswap()
    return width, height, values


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('a')
    parser.add_argument('b')
    parser.add_argument('--max-abs', type=float, help='fail (exit 1) above this many px')
    args = parser.parse_args()
    try:
        wa, ha, a = read_pfm(args.a)
        wb, hb, b = read_pfm(args.b)
    except (OSError, ValueError) as e:
        print(f'pfm_diff: {e}', file=sys.stderr)
        return 2
    if (wa, ha) != (wb, hb):
        print(f'pfm_diff: sizes differ: {wa}x{ha} and {wb}x{hb}', file=sys.stderr)
        return 2
    diffs = [abs(x - y) for x, y in zip(a, b)]
    worst = max(diffs)
    if any(math.isnan(d) for d in diffs):
        worst = math.inf  # a NaN on one side only is a difference, never a match
    print(f'{len(diffs)} pixels, max |A-B| {worst:.3g} px, mean {sum(diffs) / len(diffs):.3g} px')
    if args.max_abs is not None and not worst <= args.max_abs:
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
