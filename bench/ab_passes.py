#!/usr/bin/env python3
"""Two or more banet_bench set-ups timed pass by pass in turn, on a machine whose speed drifts.

Usage: bench/ab_passes.py [--size 512x512] [--runs 12] [--gap-ms 50] [--model PATH]
                          SETUP [SETUP ...]

Each SETUP is one string: optional ENV=VALUE words, an optional banet_bench path (default
build/bin/banet_bench), then banet_bench options, e.g.
    bench/ab_passes.py "" "--fusion none" "--config cb=8" "build-exp/bin/banet_bench"
Put `--` before the set-ups when one is a lone option such as "--no-project-fusion":
without a space in it, argparse takes it for an option of this script.
Each set-up runs as its own `banet_bench --pass-per-line` process, loaded and warmed up once;
then every round times one pass of each set-up in turn (A B C A B C ...). Printed per
set-up: the median and minimum pass, and the median over rounds of its pass over the first
set-up's pass of the same round (adjacent passes share the machine's state, so a drift
cancels). Naming the first set-up twice gives the noise floor (an A/A ratio). For A/B
decisions on kernels and defaults; docs/performance.md's peer ratios come from
bench/peers/run_peers.py, which takes its passes the same way.
"""
from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / 'peers'))
from run_peers import ROOT, BanetPasses, interleaved, paired_quartiles, run_tool  # noqa: E402


def parse_setup(text: str):
    """(environment, banet_bench path, options) of one SETUP string."""
    words = shlex.split(text)
    env = {}
    while words and '=' in words[0] and not words[0].startswith('-'):
        key, value = words.pop(0).split('=', 1)
        env[key] = value
    bench = words.pop(0) if words and not words[0].startswith('-') else str(
        ROOT / 'build/bin/banet_bench')
    return env, bench, words


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split('\n\n', 1)[1])
    ap.add_argument('--size', default='512x512')
    ap.add_argument('--runs', type=int, default=12, help='rounds (passes per set-up)')
    ap.add_argument('--gap-ms', type=float, default=50.0, help='idle time before each pass')
    ap.add_argument('--model', default=str(ROOT / 'tests/data/banet2d_fixture_weights.safetensors'))
    ap.add_argument('setups', nargs='+', metavar='SETUP')
    args = ap.parse_args()

    runners = []
    try:
        for text in args.setups:
            env, bench, options = parse_setup(text)
            print(f'starting {text!r}...', file=sys.stderr)
            runners.append(BanetPasses(bench, args.model, args.size, 1, options,
                                       dict(os.environ, **env)))
        timings = interleaved({i: r.one_pass for i, r in enumerate(runners)}, args.runs,
                              args.gap_ms / 1e3)
    finally:
        for runner in runners:
            runner.close()
    print(f'{args.size}, {args.runs} rounds, passes in turn')
    first = timings[0]['passes_ms']
    for i, text in enumerate(args.setups):
        t = timings[i]
        ratio = paired_quartiles(t['passes_ms'], first)[1]
        print(f'{text or "(defaults)":50s} median {t["median_ms"]:7.1f} ms  '
              f'min {t["min_ms"]:7.1f} ms  vs first {ratio:5.3f}')
    return 0


if __name__ == '__main__':
    run_tool(main)
