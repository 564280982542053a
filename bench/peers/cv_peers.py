#!/usr/bin/env python3
"""OpenCV peers for run_peers.py, run in the Python that has cv2 (Debian python3-opencv):
StereoSGBM on the grey pair, and OpenCV DNN on the ONNX export (CPU and the OpenCL target;
a model it cannot import is reported as such). Prints one line of JSON:
{"results": {peer: {median_ms, min_ms, max_ms}}, "notes": {peer: why not}}."""
from __future__ import annotations

import argparse
import json
import statistics
import time


def timed(fn, warmup, runs):
    for _ in range(warmup):
        fn()
    ms = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        ms.append((time.perf_counter() - t0) * 1e3)
    return {'median_ms': statistics.median(ms), 'min_ms': min(ms), 'max_ms': max(ms)}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument('--size', required=True)
    ap.add_argument('--onnx')
    ap.add_argument('--warmup', type=int, default=1)
    ap.add_argument('--runs', type=int, default=3)
    a = ap.parse_args()
    results, notes = {}, {}
    try:  # numpy too: Debian's python3-opencv brings python3-numpy, a bare python3 has neither
        import cv2
        import numpy as np
    except ImportError:
        print(json.dumps({'results': {}, 'notes': {
            'opencv': 'no cv2 in /usr/bin/python3 (apt-get install python3-opencv)'}}))
        return
    w, h = (int(v) for v in a.size.lower().split('x'))
    rng = np.random.default_rng(1)
    left = rng.integers(0, 256, size=(h, w, 3), dtype=np.uint8)
    idx = np.minimum(np.arange(w) + min(8, w - 1), w - 1)
    right = left[:, idx, :].copy()
    gl, gr = cv2.cvtColor(left, cv2.COLOR_RGB2GRAY), cv2.cvtColor(right, cv2.COLOR_RGB2GRAY)
    sgbm = cv2.StereoSGBM_create(minDisparity=0, numDisparities=192, blockSize=5,
                                 P1=8 * 25, P2=32 * 25, mode=cv2.STEREO_SGBM_MODE_SGBM_3WAY)
    results[f'opencv_sgbm_{cv2.__version__}'] = timed(lambda: sgbm.compute(gl, gr), a.warmup,
                                                       a.runs)
    if a.onnx:
        lb = left.transpose(2, 0, 1)[None].astype(np.float32)
        rb = right.transpose(2, 0, 1)[None].astype(np.float32)
        for name, target in (('cpu', cv2.dnn.DNN_TARGET_CPU), ('opencl', cv2.dnn.DNN_TARGET_OPENCL)):
            peer = f'opencv_dnn_{name}'
            try:
                net = cv2.dnn.readNetFromONNX(a.onnx)
                net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
                net.setPreferableTarget(target)

                def run():
                    net.setInput(lb, 'left')
                    net.setInput(rb, 'right')
                    return net.forward()
                results[peer] = timed(run, a.warmup, a.runs)
            except cv2.error as e:
                msg = ' '.join(str(e).split())
                notes[peer] = 'cannot import/run the model: ' + msg[msg.find('error:'):][:300]
    print(json.dumps({'results': results, 'notes': notes}))


if __name__ == '__main__':
    main()
