#!/usr/bin/env python3
"""Convert an authors' BANet-2D or BANet-3D PyTorch checkpoint (.pth) to safetensors.

    convert_checkpoint.py INPUT.pth OUTPUT.safetensors [--half] [--network NAME]
    convert_checkpoint.py INPUT.pth --check-only

What it accepts
  * a bare state dict, or one nested under a key such as `state_dict`, `model`,
    `model_state_dict`, `net`, `network`, `params`, `weights` (searched recursively);
  * keys with or without the `module.` prefix that nn.DataParallel adds;
  * float32 / float16 / bfloat16 / float64 tensors (written as float32, or float16 with --half).

Which network (--network auto, the default)
  * the keys that only one network has decide: BANet-2D's (build_cv.*, cost_stem.*, the
    aggregation's MV2 blocks, ...) or BANet-3D's (corr_stem.*, the hourglasses' gce_*, ...).
    A checkpoint with keys of both, or of neither, is refused with counts and examples;
    --network banet-2d / banet-3d skips the detection.

What it checks (every problem is listed, then it exits 1 and writes nothing)
  * the complete key set against the spec, i.e. the state_dict of tools/banet_ref.py's
    BANet2D or tools/banet3d_ref.py's BANet3D (max_disp 192, D 48): missing keys,
    unexpected keys;
  * every tensor's shape (mis-shaped keys, expected vs got);
  * floating dtype and finite values (and, with --half, no overflow of the float16 range).

What it writes
  * every spec tensor (1079 for BANet-2D), named as in the spec, C-contiguous, in the layout
    PyTorch uses (conv [cout, cin/groups, kh, kw], transposed conv [cin, cout, kh, kw], and
    the same with a depth axis for BANet-3D's 3-D convs);
  * BatchNorm `num_batches_tracked` counters are DROPPED: they are int64 step counters that
    inference never reads (and some checkpoints lack them). They are accepted on input and
    not reported as unexpected when they belong to a spec BatchNorm;
  * header metadata: format=pt, model=banet-2d or banet-3d, max_disp=192, num_disp=48, dtype.

Exit codes: 0 converted (or checked) fine, 1 checkpoint problems, 2 usage / I/O error.
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
import tempfile
from typing import Dict, List, Mapping, Optional, Tuple

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

NESTED_KEYS = ('state_dict', 'model', 'model_state_dict', 'net', 'network', 'params',
               'weights', 'module')
PREFIX = 'module.'
FP16_MAX = 65504.0

# A checkpoint whose fnet.block3 stages are numbered 0/1 (as if the two timm stages had been
# re-packed into a fresh Sequential) is renamed to the authors' numbering 3/4, which is what
# `self.block3 = model.blocks[3:5]` produces (Sequential slicing keeps the original indices).
BLOCK3_ALIASES = (('fnet.block3.0.', 'fnet.block3.3.'), ('fnet.block3.1.', 'fnet.block3.4.'))


NETWORKS = ('banet-2d', 'banet-3d')


def reference(network: str):
    """The reference module of a network: its checkpoint_spec, MAX_DISP, NUM_DISP."""
    if network == 'banet-3d':
        import banet3d_ref
        return banet3d_ref
    import banet_ref
    return banet_ref


class ConversionError(Exception):
    """Checkpoint content problems; ``problems`` lists every one of them."""

    def __init__(self, problems: List[str]):
        super().__init__('\n'.join(problems))
        self.problems = problems


def _is_tensor(x) -> bool:
    import torch
    return isinstance(x, torch.Tensor)


def extract_state_dict(obj, path: str = '') -> Tuple[Mapping, str]:
    """Find the state dict inside a loaded checkpoint; returns (dict, where)."""
    if not isinstance(obj, Mapping):
        raise ConversionError([f'checkpoint{path or ""} is a {type(obj).__name__}, not a dict '
                               '(a whole pickled nn.Module is not supported: save its '
                               'state_dict())'])
    n_tensors = sum(1 for v in obj.values() if _is_tensor(v))
    if n_tensors and n_tensors * 2 >= len(obj):
        return obj, path or '<top level>'
    for key in NESTED_KEYS:
        if key in obj and isinstance(obj[key], Mapping):
            return extract_state_dict(obj[key], f'{path}[{key!r}]')
    nested = [k for k, v in obj.items() if isinstance(v, Mapping)
              and any(_is_tensor(x) for x in v.values())]
    if len(nested) == 1:
        return extract_state_dict(obj[nested[0]], f'{path}[{nested[0]!r}]')
    shown = ', '.join(repr(k) for k in list(obj.keys())[:20])
    raise ConversionError([f'no state dict found in checkpoint{path}: its keys are {shown}'
                           + (' ...' if len(obj) > 20 else '')])


def normalise_keys(sd: Mapping) -> Tuple["collections.OrderedDict", List[str]]:
    """Strip `module.` prefixes; apply the block3 alias; returns (dict, notes)."""
    notes: List[str] = []
    out = collections.OrderedDict()
    stripped = 0
    dupes = []
    for k, v in sd.items():
        k2 = str(k)
        while k2.startswith(PREFIX):
            k2 = k2[len(PREFIX):]
        if k2 != k:
            stripped += 1
        if k2 in out:
            dupes.append(k2)
        out[k2] = v
    if dupes:
        raise ConversionError([f'key appears both with and without "{PREFIX}": {k}'
                               for k in dupes])
    if stripped:
        notes.append(f'stripped "{PREFIX}" from {stripped} of {len(out)} keys')
    if not any(k.startswith('fnet.block3.3.') or k.startswith('fnet.block3.4.') for k in out) \
            and any(k.startswith('fnet.block3.0.') for k in out):
        renamed = collections.OrderedDict()
        for k, v in out.items():
            for old, new in BLOCK3_ALIASES:
                if k.startswith(old):
                    k = new + k[len(old):]
                    break
            renamed[k] = v
        out = renamed
        notes.append('renamed fnet.block3.0.* / fnet.block3.1.* to the authors\' '
                     'fnet.block3.3.* / fnet.block3.4.*')
    return out, notes


def _fmt(shape) -> str:
    return '[' + ', '.join(str(s) for s in shape) + ']'


def detect_network(keys) -> str:
    """Which network a key set is, from the keys only one of the two specs has."""
    specs = {n: set(reference(n).checkpoint_spec(include_num_batches_tracked=True))
             for n in NETWORKS}
    own = {n: sorted(k for k in keys if k in specs[n] and
                     not any(k in specs[m] for m in NETWORKS if m != n)) for n in NETWORKS}
    found = [n for n in NETWORKS if own[n]]
    if len(found) == 1:
        return found[0]
    if found:
        raise ConversionError(['a mixed key set: ' + '; '.join(
            f'{len(own[n])} keys only {n} has (e.g. {", ".join(own[n][:3])})' for n in NETWORKS)
            + ' (give --network to check against one of them)'])
    shown = ', '.join(sorted(keys)[:5]) or 'none'
    raise ConversionError(['neither BANet-2D nor BANet-3D: none of the keys that only one of '
                           f'them has (e.g. build_cv.conv.conv.weight, corr_stem.conv.weight); '
                           f'its first keys: {shown}'])


def validate_and_convert(obj, half: bool = False, network: str = 'auto'):
    """Check a loaded checkpoint against its network's spec and return
    (tensors, notes, network).

    ``tensors`` is an OrderedDict in spec order, float32 (float16 if ``half``), contiguous.
    ``network`` 'auto' detects the network from the keys. Raises ConversionError listing
    every problem.
    """
    import torch

    sd, where = extract_state_dict(obj)
    sd, notes = normalise_keys(sd)
    notes.insert(0, f'state dict found at {where} ({len(sd)} entries)')
    if network == 'auto':
        network = detect_network(sd.keys())
        notes.insert(1, f'network: {network} (from its keys)')
    ref = reference(network)
    full_spec = ref.checkpoint_spec(include_num_batches_tracked=True)
    spec = collections.OrderedDict((k, s) for k, s in full_spec.items()
                                   if not ref.is_num_batches_tracked(k))
    spec_nbt = set(full_spec) - set(spec)

    missing = [k for k in spec if k not in sd]
    unexpected = [k for k in sd if k not in spec and k not in spec_nbt]
    dropped = [k for k in sd if k in spec_nbt]
    misshaped, bad_type, non_tensor, non_finite, overflow = [], [], [], [], []
    for k, shape in spec.items():
        if k not in sd:
            continue
        v = sd[k]
        if not _is_tensor(v):
            non_tensor.append(f'  {k}: a {type(v).__name__}, not a tensor')
            continue
        if tuple(v.shape) != tuple(shape):
            misshaped.append(f'  {k}: expected {_fmt(shape)}, got {_fmt(v.shape)}')
            continue
        if not v.is_floating_point():
            bad_type.append(f'  {k}: dtype {v.dtype}, expected a floating type')
            continue
        vf = v.detach().to(torch.float32)
        if not torch.isfinite(vf).all():
            non_finite.append(f'  {k}: {int((~torch.isfinite(vf)).sum())} non-finite values')
        elif half and vf.abs().max().item() > FP16_MAX:
            overflow.append(f'  {k}: max |x| {vf.abs().max().item():.6g} exceeds the float16 range')

    problems: List[str] = []

    def section(title, items):
        if items:
            problems.append(f'{title} ({len(items)}):')
            problems.extend(items)

    section('missing keys', [f'  {k}  {_fmt(spec[k])}' for k in missing])
    section('unexpected keys', [f'  {k}  {_fmt(sd[k].shape) if _is_tensor(sd[k]) else type(sd[k]).__name__}'
                                for k in unexpected])
    section('mis-shaped keys', misshaped)
    section('non-tensor values', non_tensor)
    section('non-floating tensors', bad_type)
    section('non-finite tensors', non_finite)
    section('float16 overflow (drop --half)', overflow)
    if problems:
        problems.insert(0, f'checkpoint does not match {network} (max_disp {ref.MAX_DISP}, '
                           f'{len(spec)} tensors expected):')
        raise ConversionError(problems)

    out_dtype = torch.float16 if half else torch.float32
    tensors = collections.OrderedDict()
    for k in spec:
        tensors[k] = sd[k].detach().to('cpu').to(out_dtype).contiguous().clone()
    if dropped:
        notes.append(f'dropped {len(dropped)} BatchNorm num_batches_tracked counters')
    if network == 'banet-2d':
        rm = tensors['build_cv.reduce_mean.weight'].float()
        if not torch.allclose(rm, torch.full_like(rm, 1.0 / 32.0)):
            notes.append('WARNING: build_cv.reduce_mean.weight is not all 1/32 '
                         f'(min {rm.min().item():.6g}, max {rm.max().item():.6g}); '
                         'it is written as is')
    return tensors, notes, network


def metadata(half: bool, network: str = 'banet-2d') -> Dict[str, str]:
    ref = reference(network)
    return {'format': 'pt', 'model': network, 'max_disp': str(ref.MAX_DISP),
            'num_disp': str(ref.MAX_DISP // 4), 'dtype': 'F16' if half else 'F32',
            'converter': 'tools/convert_checkpoint.py'}


def load_checkpoint(path: str, unsafe: bool = False):
    import torch
    try:
        return torch.load(path, map_location='cpu', weights_only=not unsafe)
    except Exception as e:  # noqa: BLE001 - report any loader failure plainly
        hint = '' if unsafe else (' (if the file pickles objects other than tensors and plain '
                                  'containers and you trust it, retry with --unsafe-load)')
        raise OSError(f'cannot load {path}: {e}{hint}') from e


_ST_DTYPES = {'float32': 'F32', 'float16': 'F16', 'bfloat16': 'BF16', 'float64': 'F64',
              'int64': 'I64', 'int32': 'I32', 'uint8': 'U8'}


def write_safetensors(path: str, tensors: Mapping, meta: Optional[Dict[str, str]] = None) -> None:
    """Write a safetensors file byte-for-byte deterministically.

    Layout (the safetensors format): u64 little-endian header length N, N bytes of JSON
    (``__metadata__`` first, then the tensors in the given order, each
    ``{"dtype", "shape", "data_offsets": [begin, end]}`` relative to the data start; padded
    with spaces so that 8 + N is a multiple of 8), then the raw little-endian C-order data.
    The official writer orders the metadata from a hash map, so its bytes vary run to run.
    """
    import json
    import struct
    import torch

    header: Dict[str, object] = {}
    if meta:
        header['__metadata__'] = {str(k): str(v) for k, v in meta.items()}
    blobs = []
    offset = 0
    for name, t in tensors.items():
        t = t.detach().to('cpu').contiguous()
        dt = _ST_DTYPES[str(t.dtype).replace('torch.', '')]
        # reshape(-1): a [N, C, 1, 1] tensor from a channels_last model counts as contiguous
        # but keeps a non-unit last stride, which view(uint8) refuses.
        raw = t.reshape(-1).view(torch.uint8).numpy().tobytes() if t.numel() else b''
        if sys.byteorder != 'little' and t.element_size() > 1:
            raise OSError('big-endian hosts are not supported')
        header[name] = {'dtype': dt, 'shape': list(t.shape),
                        'data_offsets': [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    hj = json.dumps(header, separators=(',', ':')).encode('utf-8')
    hj += b' ' * ((8 - (8 + len(hj)) % 8) % 8)
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix='.st-', suffix='.safetensors', dir=d)
    try:
        with os.fdopen(fd, 'wb') as f:
            f.write(struct.pack('<Q', len(hj)))
            f.write(hj)
            for b in blobs:
                f.write(b)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_safetensors(tensors, path: str, half: bool, network: str = 'banet-2d') -> None:
    write_safetensors(path, tensors, metadata(half, network))


def _stderr(line: str) -> None:
    print(line, file=sys.stderr)


def convert_file(src: str, dst: Optional[str], half: bool = False, unsafe: bool = False,
                 log=print, err=_stderr, network: str = 'auto') -> int:
    """The CLI's work; returns the exit code. Notes go to ``log``, problems to ``err``."""
    try:
        obj = load_checkpoint(src, unsafe)
    except OSError as e:
        err(f'error: {e}')
        return 2
    try:
        tensors, notes, network = validate_and_convert(obj, half, network)
    except ConversionError as e:
        for line in e.problems:
            err(line)
        return 1
    for n in notes:
        log(n)
    n_values = sum(t.numel() for t in tensors.values())
    if dst is None:
        log(f'OK: {len(tensors)} tensors, {n_values} values match the {network} spec '
            '(nothing written)')
        return 0
    try:
        save_safetensors(tensors, dst, half, network)
    except OSError as e:
        err(f'error: cannot write {dst}: {e}')
        return 2
    log(f'wrote {dst}: {network}, {len(tensors)} tensors, {n_values} values, '
        f'{"F16" if half else "F32"}, {os.path.getsize(dst)} bytes')
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog='convert_checkpoint.py',
        description=__doc__.split('\n\n')[0],
        epilog=__doc__.split('\n\n', 2)[2],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('input', help='authors\' checkpoint (.pth / .tar / .pt)')
    ap.add_argument('output', nargs='?', help='safetensors file to write')
    ap.add_argument('--half', action='store_true', help='write float16 instead of float32')
    ap.add_argument('--check-only', action='store_true', help='validate, write nothing')
    ap.add_argument('--network', choices=('auto',) + NETWORKS, default='auto',
                    help='which network to check against (default auto: from the keys)')
    ap.add_argument('--unsafe-load', action='store_true',
                    help='torch.load with weights_only=False (runs pickle code: trusted files only)')
    args = ap.parse_args(argv)
    if args.output is None and not args.check_only:
        ap.error('OUTPUT is required unless --check-only is given')
    if args.output is not None and args.check_only:
        ap.error('give either OUTPUT or --check-only')
    return convert_file(args.input, args.output, args.half, args.unsafe_load,
                        network=args.network)


if __name__ == '__main__':
    sys.exit(main())
