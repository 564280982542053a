#!/usr/bin/env python3
"""How much more training a metric's learning curve asks for, by a power law (an estimate).

Fits metric = a * steps^-b to STEPS:VALUE points in log-log space, twice: through the last
two points (the local slope, where the curve is flattest so far) and by least squares over
all of them, and prints the steps at which each fit reaches --target. Power laws of
training curves flatten further, so the least-squares figure is the optimistic one.
Standard library only.

    tools/power_law.py --target 1.739 2400:5.396 5700:3.714 8200:3.429
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import List, Tuple


def fit(points: List[Tuple[float, float]]) -> Tuple[float, float]:
    """(a, b) of value = a * steps^-b, least squares in log-log (exact for two points)."""
    xs = [math.log(s) for s, _ in points]
    ys = [math.log(v) for _, v in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return math.exp(my - slope * mx), -slope


def steps_for(a: float, b: float, target: float) -> float:
    return math.inf if b <= 0 else (a / target) ** (1.0 / b)


def main(argv: List[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--target', type=float, required=True, help='the value to reach')
    ap.add_argument('points', nargs='+', metavar='STEPS:VALUE')
    args = ap.parse_args(argv)
    try:
        points = sorted((float(s), float(v)) for s, v in (p.split(':') for p in args.points))
    except ValueError:
        ap.error('points are STEPS:VALUE, e.g. 2400:5.396')
    if len(points) < 2 or any(s <= 0 or v <= 0 for s, v in points):
        ap.error('need at least two points with positive steps and values')
    last = points[-1][0]
    for name, subset in (('last two points', points[-2:]), ('least squares, all', points)):
        a, b = fit(subset)
        need = steps_for(a, b, args.target)
        print(f'{name}: value = {a:.4g} * steps^-{b:.3f}; reaches {args.target:g} at '
              f'{need:,.0f} steps ({need / last:.1f}x the last point)')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
