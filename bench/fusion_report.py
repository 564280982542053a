#!/usr/bin/env python3
"""Compares banet_bench runs with different --fusion settings (docs/fusion.md).

Usage: bench/fusion_report.py BASE.json FUSED.json [FUSED2.json ...]

BASE is a run with --fusion none. For every expand_depthwise launch of a FUSED run, the
table puts its median time next to the two launches it replaces in BASE (the expansion,
which the unfused layer list runs right before the depthwise conv of the same name), and
per run the whole-network median, the sum of kernel medians and the tensor memory. Take
the runs one after the other on an otherwise idle machine: the ratios are what counts.
"""
import json
import sys


def load(path):
    with open(path) as f:
        run = json.load(f)
    if len(run["sizes"]) != 1:
        sys.exit(f"{path}: one --size per run, please (has {run['sizes']})")
    return run


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    base = load(argv[1])
    size = base["sizes"][0]
    if base.get("fusion") != "none":
        sys.exit(f"{argv[1]}: the base run must be --fusion none (is {base.get('fusion')})")
    base_launches = base["kernels"][size]
    base_index = {k["layer"]: i for i, k in enumerate(base_launches)}

    print(f"device: {base['device']}, config {base['config']}, size {size}")
    print()
    print("| run | network median | kernel sum | tensors | peak estimate |")
    print("|---|---|---|---|---|")
    for path in argv[1:]:
        run = load(path)
        net, mem = run["network"][size], run["memory"][size]
        print(f"| --fusion {run['fusion']} | {net['median_ms']:.0f} ms | "
              f"{net['kernel_sum_ms']:.0f} ms | {mem['tensor_bytes'] / 1e6:.0f} MB | "
              f"{mem['peak_bytes_estimate'] / 1e6:.0f} MB |")

    for path in argv[2:]:
        run = load(path)
        fused = [k for k in run["kernels"][size] if k["kernel"] == "expand_depthwise"]
        print()
        print(f"--fusion {run['fusion']}: {len(fused)} fused launches")
        print()
        print("| layer | stride | expansion ms | depthwise ms | unfused | fused | fused / unfused |")
        print("|---|---|---|---|---|---|---|")
        total_unfused = total_fused = 0.0
        for k in fused:
            i = base_index.get(k["layer"])
            if i is None or i == 0:
                sys.exit(f"{k['layer']}: not in the base run")
            dw, expand = base_launches[i], base_launches[i - 1]
            if dw["kernel"] != "depthwise_conv3x3" or expand["kernel"] != "pointwise_conv":
                sys.exit(f"{k['layer']}: the base run has {expand['kernel']} then {dw['kernel']}")
            unfused = expand["median_ms"] + dw["median_ms"]
            total_unfused += unfused
            total_fused += k["median_ms"]
            stride = "2" if "STRIDE=2" in k["variant"] else "1"
            print(f"| {k['layer']} | {stride} | {expand['median_ms']:.2f} | "
                  f"{dw['median_ms']:.2f} | {unfused:.2f} | {k['median_ms']:.2f} | "
                  f"{k['median_ms'] / unfused:.2f} |")
        if fused:
            print(f"| **all** | | | | {total_unfused:.1f} | {total_fused:.1f} | "
                  f"{total_fused / total_unfused:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
