#!/usr/bin/env python3
"""Markdown tables of banet_eval JSON reports, for docs/accuracy.md (scripts/accuracy.sh).

Each report gives: the methods' totals (the network, the chosen StereoSGBM), every SGBM
configuration --sgbm auto tried, and the attention map's histogram when --attention ran.
Standard library only (the tables must not need the tools' venv).

    tools/accuracy_tables.py "Held-out synthetic split (v1)" out/accuracy/synth_test.json \\
        "Aloe, half size" out/accuracy/aloe_half.json > out/accuracy/tables.md
"""

from __future__ import annotations

import json
import os
import sys
from typing import List, Optional


def grouped(n: int) -> str:
    """12 345 678: the docs' digit grouping."""
    return f'{n:,}'.replace(',', ' ')


def cell(value: Optional[float], digits: int, bold: bool = False) -> str:
    if value is None:
        return 'n/a'
    text = f'{value:.{digits}f}'
    return f'**{text}**' if bold else text


def metric_row(label: str, metrics: dict, ms: float, best: dict) -> str:
    cells = [cell(metrics[k], 3 if k == 'epe' else 2, metrics[k] == best.get(k))
             for k in ('epe', 'bad1', 'bad2', 'bad3', 'd1')]
    return f'| {label} | ' + ' | '.join(cells) + f' | {ms:.1f} |'


def methods_table(report: dict) -> List[str]:
    totals = report['totals']
    rows = [('BANet-2D, `' + os.path.basename(report['model']['path']) + '`', totals['banet'])]
    if totals.get('sgbm'):
        params = report['sgbm_parameters']
        label = (f'StereoSGBM, `--sgbm {report["options"]["sgbm_choice"]}`'
                 f' ({totals["sgbm"]["mean_density"]:.1f} % dense, filled)')
        if totals['pairs'] == 1:
            label += (f': block {params["blockSize"]}, {params["mode"]}, '
                      f'{params["numDisparities"]} disparities')
        rows.append((label, totals['sgbm']))
    keys = ('epe', 'bad1', 'bad2', 'bad3', 'd1')
    best = {} if len(rows) == 1 else {
        k: min(t['pixel_weighted'][k] for _, t in rows if t['pixel_weighted'][k] is not None)
        for k in keys}
    out = ['| method | EPE (px) | bad-1 (%) | bad-2 (%) | bad-3 (%) | D1 (%) | ms / pair |',
           '|---|---|---|---|---|---|---|']
    for label, t in rows:
        out.append(metric_row(label, t['pixel_weighted'], t['mean_ms'], best))
    known = totals['banet']['pixel_weighted']['valid_pixels']
    out.append('')
    out.append(f'{totals["pairs"]} pair(s), {grouped(known)} known pixels; pixel-weighted '
               'totals' + ('; the lowest value of each column in bold.' if len(rows) > 1 else '.'))
    return out


def sgbm_table(report: dict) -> List[str]:
    configurations = report['totals'].get('sgbm_configurations')
    if not configurations:
        return []
    out = ['| SGBM configuration | EPE (px) | bad-1 (%) | bad-2 (%) | dense (%) | chosen on |',
           '|---|---|---|---|---|---|']
    for c in configurations:
        m = c['pixel_weighted']
        note = f'{c["pairs_chosen"]} pair(s)'
        if c['lowest_epe_overall']:
            note += ', lowest EPE overall'
        out.append(f'| {c["configuration"]} | {cell(m["epe"], 3, c["lowest_epe_overall"])} | '
                   f'{cell(m["bad1"], 2)} | {cell(m["bad2"], 2)} | {c["mean_density"]:.1f} | '
                   f'{note} |')
    return out


def attention_table(report: dict) -> List[str]:
    att = report['totals'].get('attention')
    if not att:
        return []
    bins = att['percent_per_bin']
    head = ' | '.join(f'{b / 10:.1f}–{(b + 1) / 10:.1f}' for b in range(len(bins)))
    out = [f'| A | {head} |', '|---|' + '---|' * len(bins),
           '| % of pixels | ' + ' | '.join(f'{v:.1f}' for v in bins) + ' |', '',
           f'Mean {att["mean"]:.4g}; {att["percent_below_0.1"]:.1f} % of the pixels below 0.1, '
           f'{att["percent_above_0.9"]:.1f} % above 0.9 ({grouped(att["pixels"])} pixels' +
           (f', {att["nan_pixels"]} NaN' if att['nan_pixels'] else '') + ').']
    return out


def main(argv: List[str]) -> int:
    if len(argv) < 2 or len(argv) % 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for title, path in zip(argv[0::2], argv[1::2]):
        with open(path) as f:
            report = json.load(f)
        print(f'### {title}\n')
        print(f'(`{path}`: {report["device"]}, {report["config"]})\n')
        for table in (methods_table(report), sgbm_table(report), attention_table(report)):
            if table:
                print('\n'.join(table) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
