#!/usr/bin/env python3
"""BANet-CL next to its peers, measured in one run at the same sizes.

Peers: PyTorch eager CPU (tools/banet_ref.py, or tools/banet3d_ref.py for a BANet-3D file,
with the same weights), ONNX Runtime CPU
(threads = cores) on an ONNX export of that model, OpenVINO's CPU plugin on the same file
(fp32, and bf16 where the CPU has it; latency hint), OpenCV DNN (CPU and its OpenCL target)
on the same ONNX file, and OpenCV StereoSGBM. BANet-CL is build/bin/banet_bench run by this
script in the same session; every peer is printed as a ratio of its median to BANet-CL's,
and the networks' outputs by their largest difference from PyTorch's (BANet-CL's is held
to 1e-3 px by its golden tests).

    bench/peers/run_peers.py [--install] [--bench build/bin/banet_bench]
        [--model tests/data/banet2d_fixture_weights.safetensors] [--size WxH ...]
        [--warmup 1] [--runs 3] [--rounds 1] [--gap-ms 100] [--json out.json]

BANet-CL, ONNX Runtime and OpenVINO are timed pass by pass in turn (BANet-CL through
`banet_bench --pass-per-line`, a process that stays loaded and warm): a shared machine's speed
drifts over seconds, and passes taken in turn see the same drift where blocks of passes, one
peer after the other, do not. Each pass follows --gap-ms of idle time, so the thread pool of
the peer before has gone to sleep. Beside the ratio of the medians it prints the paired
ratio: the median over passes of a peer's pass over the BANet-CL pass just before it, in
which a drift cancels. With --rounds N that is repeated N times per size, and
each round's ratio is printed beside the medians over the rounds. PyTorch and OpenCV are
timed once, in blocks.

Run it with the tools/ venv (.venv/bin/python: torch, timm, safetensors). --install adds
onnx, onnxruntime and openvino to that interpreter from PyPI and python3-opencv from Debian (OpenCV
4.6; it lives in the system Python, so the OpenCV peers run in /usr/bin/python3 through
cv_peers.py). A peer that cannot run says why. Never needed by CI.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / 'tools'))
DEFAULT_SIZES = ['512x512', '960x544', '1248x384']


def parse_size(text: str):
    w, h = text.lower().split('x')
    return int(w), int(h)


def stereo_pair(w: int, h: int):
    """Random texture and its copy shifted by 8 px, uint8 HxWx3 (like banet_bench)."""
    import numpy as np
    rng = np.random.default_rng(1)
    left = rng.integers(0, 256, size=(h, w, 3), dtype=np.uint8)
    idx = np.minimum(np.arange(w) + min(8, w - 1), w - 1)
    return left, left[:, idx, :].copy()


def timed(fn, warmup: int, runs: int):
    for _ in range(warmup):
        fn()
    ms = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        ms.append((time.perf_counter() - t0) * 1e3)
    return {'median_ms': statistics.median(ms), 'min_ms': min(ms), 'max_ms': max(ms)}


def install() -> None:
    subprocess.run([sys.executable, '-m', 'pip', 'install', 'onnx', 'onnxruntime', 'openvino'],
                   check=False)
    subprocess.run(['apt-get', 'install', '-y', 'python3-opencv'], check=False)


class BanetPasses:
    """banet_bench --pass-per-line at one size: a process that has loaded the model and warmed
    up, and times one pass (its own wall clock around compute(), as banet_bench --runs) each
    time it is asked, so its passes can be taken in turn with the other peers'."""

    def __init__(self, bench: str, model: str, size: str, warmup: int, options=(), env=None):
        self.size = size
        if not os.access(bench, os.X_OK):
            raise RuntimeError(f'no banet_bench at {bench} (build it: scripts/build.sh)')
        self.proc = subprocess.Popen(
            [bench, '--model', model, '--size', size, '--warmup', str(warmup), '--no-startup',
             '--pass-per-line', *options], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            text=True, env=env)
        line = self.proc.stdout.readline().strip()
        if line != 'ready':
            self.close()
            raise RuntimeError(f'banet_bench --pass-per-line did not start (said {line!r}; its '
                               'error is above)')

    def one_pass(self) -> float:
        self.proc.stdin.write(self.size + '\n')
        self.proc.stdin.flush()
        answer = self.proc.stdout.readline().split()
        if len(answer) != 2 or answer[0] != self.size:
            raise RuntimeError(f'banet_bench --pass-per-line answered {answer!r}')
        return float(answer[1])

    def close(self) -> None:
        if self.proc.stdin:
            self.proc.stdin.close()
        self.proc.wait()


def timed_pass(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) * 1e3


def interleaved(passes, runs: int, gap_s: float):
    """`runs` timed passes of every peer, taken in turn (A B C A B C ...), each after `gap_s`
    of idle time so that the thread pool of the peer before has gone to sleep (ONNX
    Runtime's spins ~40 ms after a run; OpenVINO's and PoCL's sleep at once). name -> the
    timings of its passes."""
    ms = {name: [] for name in passes}
    for _ in range(runs):
        for name, one_pass in passes.items():
            time.sleep(gap_s)
            ms[name].append(one_pass())
    return {name: {'median_ms': statistics.median(v), 'min_ms': min(v), 'max_ms': max(v),
                   'passes_ms': v} for name, v in ms.items()}


def network_of(model_path: str) -> str:
    """banet-2d or banet-3d: the file's metadata (convert_checkpoint.py writes it), else its keys
    (as the library decides)."""
    from safetensors import safe_open
    with safe_open(model_path, 'pt') as f:
        named = (f.metadata() or {}).get('model')
        if named:
            return named
        return 'banet-3d' if 'corr_stem.conv.weight' in f.keys() else 'banet-2d'


def load_torch_model(model_path: str):
    import torch
    from safetensors.torch import load_file
    if network_of(model_path) == 'banet-3d':
        import banet3d_ref
        net = banet3d_ref.BANet3D()
    else:
        import banet_ref
        net = banet_ref.BANet2D()
    state = {k: v.float() for k, v in load_file(model_path).items()}
    net.load_state_dict(state, strict=True)
    net.eval()
    torch.set_num_threads(os.cpu_count() or 1)
    return net


def torch_inputs(left, right):
    import torch
    to = lambda a: torch.from_numpy(a).permute(2, 0, 1)[None].float().contiguous()
    return to(left), to(right)


def first_output(y):
    """The disparity of a model output (a tensor, or a tuple/list whose first is it)."""
    y = y[0] if isinstance(y, (tuple, list)) else y
    return y.detach().numpy() if hasattr(y, 'detach') else y


def max_abs(a, reference) -> float:
    import numpy as np
    a = np.asarray(a, dtype=np.float64).reshape(-1)
    b = np.asarray(reference, dtype=np.float64).reshape(-1)
    return float(np.max(np.abs(a - b))) if a.size == b.size else float('nan')


def openvino_requests(onnx_path: str, notes, size):
    """OpenVINO's CPU plugin on the ONNX export: an infer request per precision, fp32 and
    bf16 where the CPU computes it.

    Latency hint, threads = cores, the precision forced by INFERENCE_PRECISION_HINT (the
    plugin would otherwise pick bf16 on AMX/AVX512-BF16 CPUs on its own)."""
    try:
        import openvino as ov
    except ImportError:
        notes['openvino_cpu'] = 'openvino not installed (run with --install)'
        return {}
    core = ov.Core()
    capabilities = core.get_property('CPU', 'OPTIMIZATION_CAPABILITIES')
    precisions = ['f32'] + (['bf16'] if 'BF16' in capabilities else [])
    if 'BF16' not in capabilities:
        notes[f'openvino_cpu_bf16_{size}'] = 'this CPU has no bf16 (OPTIMIZATION_CAPABILITIES ' \
                                             f'{list(capabilities)})'
    out = {}
    for precision in precisions:
        try:
            compiled = core.compile_model(onnx_path, 'CPU', {
                'PERFORMANCE_HINT': 'LATENCY', 'INFERENCE_PRECISION_HINT': precision,
                'INFERENCE_NUM_THREADS': os.cpu_count() or 1})
            out[precision] = (compiled.create_infer_request(), compiled.output(0))
        except Exception as e:  # noqa: BLE001 - report any plugin failure
            notes[f'openvino_cpu_{precision}_{size}'] = str(e).splitlines()[0]
    return out


def export_onnx(net, l, r, path: str) -> None:
    import torch
    kwargs = {'opset_version': 17, 'input_names': ['left', 'right'], 'output_names': ['disp']}
    try:
        torch.onnx.export(net, (l, r), path, dynamo=False, **kwargs)
    except TypeError:  # older torch without the dynamo switch
        torch.onnx.export(net, (l, r), path, **kwargs)


def paired_quartiles(theirs, ours):
    """Quartiles of the pass-by-pass ratios theirs[i] / ours[i]: each pair was taken seconds
    apart, so a drift of the machine's speed cancels in it."""
    ratios = sorted(t / b for t, b in zip(theirs, ours))
    if len(ratios) < 2:
        return ratios * 3
    q = statistics.quantiles(ratios, n=4, method='inclusive')
    return q[0], statistics.median(ratios), q[2]


def merge_rounds(samples):
    """One peer's timings over the rounds: the median of its round medians, the lowest
    time, and each round's median."""
    return {'median_ms': statistics.median(t['median_ms'] for t in samples),
            'min_ms': min(t['min_ms'] for t in samples),
            'max_ms': max(t['max_ms'] for t in samples),
            'round_medians_ms': [t['median_ms'] for t in samples],
            'passes_ms': [ms for t in samples for ms in t['passes_ms']]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--install', action='store_true')
    ap.add_argument('--bench', default=str(ROOT / 'build/bin/banet_bench'))
    ap.add_argument('--model', default=str(ROOT / 'tests/data/banet2d_fixture_weights.safetensors'))
    ap.add_argument('--size', action='append')
    ap.add_argument('--warmup', type=int, default=1)
    ap.add_argument('--runs', type=int, default=3)
    ap.add_argument('--rounds', type=int, default=1,
                    help='repeat the interleaved passes of BANet-CL, ONNX Runtime and OpenVINO '
                         "this many times per size; prints each round's ratios (PyTorch and "
                         'OpenCV: once)')
    ap.add_argument('--gap-ms', type=float, default=100.0,
                    help='idle time before each interleaved pass, so the thread pool of the '
                         'peer before has gone to sleep (default 100: ONNX Runtime spins ~40 ms)')
    ap.add_argument('--json')
    ap.add_argument('--onnx-dir', help='keep the ONNX exports here (default: a temporary dir)')
    args = ap.parse_args()
    sizes = args.size or DEFAULT_SIZES
    for s in sizes:
        try:
            w, h = parse_size(s)
        except ValueError:
            ap.error(f'--size {s}: needs WxH')
        if w <= 0 or h <= 0 or w % 32 or h % 32:
            # tools/banet_ref.py (and so the ONNX export) takes multiples of 32 only; BANet-CL
            # pads any size, but the peers must see the same input.
            ap.error(f'--size {s}: the PyTorch and ONNX peers need multiples of 32')
    rounds = max(1, args.rounds)
    if args.install:
        install()

    results = {s: {} for s in sizes}
    notes = {}
    import torch
    net = load_torch_model(args.model)
    with tempfile.TemporaryDirectory() as tmp:
        d = args.onnx_dir or tmp
        os.makedirs(d, exist_ok=True)
        for s in sizes:
            w, h = parse_size(s)
            left, right = stereo_pair(w, h)
            l, r = torch_inputs(left, right)
            print(f'{s}: PyTorch eager...', file=sys.stderr)
            with torch.no_grad():
                results[s]['pytorch_eager'] = timed(lambda: net(l, r), args.warmup, args.runs)
                reference = first_output(net(l, r))
            onnx_path = os.path.join(d, f'banet_{s}.onnx')
            try:
                with torch.no_grad():
                    export_onnx(net, l, r, onnx_path)
            except Exception as e:  # noqa: BLE001 - report any exporter failure
                notes[f'onnx_export_{s}'] = f'export failed: {e}'
                onnx_path = None
            # The peers whose passes are taken in turn: name -> one timed pass (ms).
            print(f'{s}: BANet-CL (banet_bench --pass-per-line) warming up...', file=sys.stderr)
            banet = BanetPasses(args.bench, args.model, s, args.warmup)
            passes = {'banet_cl': banet.one_pass}
            labels = {'banet_cl': 'BANet-CL'}
            diffs = {}
            if onnx_path:
                try:
                    import onnxruntime as ort
                    so = ort.SessionOptions()
                    so.intra_op_num_threads = os.cpu_count() or 1
                    sess = ort.InferenceSession(onnx_path, so, providers=['CPUExecutionProvider'])
                    feed = {'left': l.numpy(), 'right': r.numpy()}
                    diffs['onnxruntime_cpu'] = max_abs(sess.run(None, feed)[0], reference)
                    passes['onnxruntime_cpu'] = lambda: timed_pass(lambda: sess.run(None, feed))
                    labels['onnxruntime_cpu'] = 'ONNX Runtime'
                except ImportError:
                    notes['onnxruntime_cpu'] = 'onnxruntime not installed (run with --install)'
                except Exception as e:  # noqa: BLE001
                    notes[f'onnxruntime_cpu_{s}'] = str(e).splitlines()[0]
                ov_feed = {'left': l.numpy(), 'right': r.numpy()}
                for precision, (request, output) in openvino_requests(onnx_path, notes, s).items():
                    name = f'openvino_cpu_{precision}'
                    diffs[name] = max_abs(request.infer(ov_feed)[output], reference)
                    passes[name] = lambda request=request: timed_pass(
                        lambda: request.infer(ov_feed))
                    labels[name] = f'OpenVINO {precision}'
            # Warm-up: BANet-CL's process has warmed up, the others ran once above.
            for name, one_pass in passes.items():
                if name != 'banet_cl':
                    for _ in range(args.warmup - 1):
                        one_pass()
            samples = {name: [] for name in passes}
            for k in range(rounds):
                print(f'{s}: ' + ', '.join(labels.values()) + f': {args.runs} passes each in turn'
                      + (f', round {k + 1} of {rounds}' if rounds > 1 else '') + '...',
                      file=sys.stderr)
                for name, timing in interleaved(passes, args.runs, args.gap_ms / 1e3).items():
                    samples[name].append(timing)
            banet.close()
            for name, timings in samples.items():
                results[s][name] = merge_rounds(timings)
                if name in diffs:
                    results[s][name]['max_abs_vs_pytorch_px'] = diffs[name]
            # The OpenCV peers run in the system Python (Debian's python3-opencv).
            cmd = ['/usr/bin/python3', str(Path(__file__).with_name('cv_peers.py')), '--size', s,
                   '--warmup', str(args.warmup), '--runs', str(args.runs)]
            if onnx_path:
                cmd += ['--onnx', onnx_path]
            print(f'{s}: OpenCV...', file=sys.stderr)
            p = subprocess.run(cmd, capture_output=True, text=True)
            try:
                cv = json.loads(p.stdout.strip().splitlines()[-1])
            except (ValueError, IndexError):
                cv = {'notes': {'opencv': f'cv_peers.py failed: {p.stderr.strip()[-300:]}'}}
            results[s].update(cv.get('results', {}))
            for k, v in cv.get('notes', {}).items():
                notes[f'{k}_{s}'] = v

    print(f'{"size":10s} {"peer":22s} {"median ms":>10s} {"min ms":>10s} {"vs BANet-CL":>12s} '
          f'{"max |d - PyTorch| px":>22s}')
    for s in sizes:
        base = results[s]['banet_cl']['median_ms']
        for peer in ['banet_cl'] + [p for p in results[s] if p != 'banet_cl']:
            r = results[s][peer]
            diff = r.get('max_abs_vs_pytorch_px')
            diff_text = f'{diff:22.2e}' if diff is not None else f'{"":22s}'
            print(f'{s:10s} {peer:22s} {r["median_ms"]:10.1f} {r["min_ms"]:10.1f} '
                  f'{r["median_ms"] / base:11.2f}x {diff_text}')
    print('paired, pass by pass: peer pass / the BANet-CL pass taken just before it (median, and '
          'the middle half of the passes):')
    for s in sizes:
        ours = results[s]['banet_cl']['passes_ms']
        for peer, r in results[s].items():
            if peer != 'banet_cl' and 'passes_ms' in r:
                q = paired_quartiles(r['passes_ms'], ours)
                r['paired_ratio'] = {'median': q[1], 'q1': q[0], 'q3': q[2]}
                print(f'{s:10s} {peer:22s} {q[1]:5.2f}x   ({q[0]:.2f}-{q[2]:.2f}, '
                      f'{len(ours)} pairs)')
    if rounds > 1:
        print(f'per round, peer median / BANet-CL median ({rounds} rounds, in turn):')
        for s in sizes:
            ours = results[s]['banet_cl']['round_medians_ms']
            for peer, r in results[s].items():
                if peer != 'banet_cl' and 'round_medians_ms' in r:
                    ratios = [t / b for t, b in zip(r['round_medians_ms'], ours)]
                    print(f'{s:10s} {peer:22s} ' + ' '.join(f'{x:5.2f}' for x in ratios) +
                          f'   median {statistics.median(ratios):.2f}')
    for k, v in notes.items():
        print(f'note: {k}: {v}')
    if args.json:
        json.dump({'sizes': sizes, 'rounds': rounds, 'results': results, 'notes': notes},
                  open(args.json, 'w'), indent=2)
    return 0


def run_tool(main) -> None:
    """Exits with main()'s code; a RuntimeError (a peer or banet_bench that cannot run) is one
    line naming the tool, not a traceback. Shared with bench/ab_passes.py."""
    try:
        sys.exit(main())
    except RuntimeError as e:
        print(f'{Path(sys.argv[0]).name}: {e}', file=sys.stderr)
        sys.exit(1)


if __name__ == '__main__':
    run_tool(main)
