#!/usr/bin/env bash
# Create (or bring up to date) the Python environment for tools/: a venv with the pinned
# packages of tools/requirements.txt from PyPI. Idempotent: a venv that already matches the
# requirements is left alone.
set -euo pipefail

usage() {
  cat <<'USAGE'
Usage: tools/setup-venv.sh [--venv DIR] [--python PYTHON] [--force] [--help]

Creates a Python virtual environment (default: .venv at the repository root) and installs
tools/requirements.txt into it (torch, torchvision, timm, safetensors, numpy, pytest,
opencv-python-headless, matplotlib; ~6 GB
with the CUDA runtime wheels that PyPI's torch depends on). Nothing in the C++ build or its
tests needs this environment.

  --venv DIR       where the venv lives (default: <repo>/.venv)
  --python PYTHON  interpreter used to create it (default: $PYTHON or python3; >= 3.10)
  --force          reinstall the requirements even if the venv looks up to date
  --help           this text

Then, for example:
  .venv/bin/python tools/banet_ref.py --self-test
  .venv/bin/python tools/convert_checkpoint.py model.pth model.safetensors
  .venv/bin/python tools/make_fixtures.py --check
  .venv/bin/python -m pytest tools/test_tools.py -q
  .venv/bin/python tools/synth_stereo.py --out data/synth --train 1200 --test 100
  .venv/bin/python tools/train.py --data data/synth --run runs/banet2d --steps 2400
USAGE
}

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$root/.venv"
python=${PYTHON:-python3}
force=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --venv) venv=${2:?--venv needs a directory}; shift 2 ;;
    --python) python=${2:?--python needs an interpreter}; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "setup-venv.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

req="$root/tools/requirements.txt"
stamp="$venv/.banet-tools-requirements.sha256"
want=$(sha256sum "$req" | cut -d' ' -f1)
check='import torch, timm, safetensors, numpy, pytest'

if [[ $force -eq 0 && -x "$venv/bin/python" && -f "$stamp" && "$(cat "$stamp")" == "$want" ]] \
   && "$venv/bin/python" -c "$check" 2>/dev/null; then
  echo "setup-venv.sh: $venv is up to date with tools/requirements.txt"
  exit 0
fi

if [[ ! -x "$venv/bin/python" ]]; then
  "$python" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 10) else 1)' || {
    echo "setup-venv.sh: $python is older than Python 3.10" >&2; exit 1; }
  echo "setup-venv.sh: creating $venv with $("$python" --version 2>&1)"
  "$python" -m venv "$venv"
fi

echo "setup-venv.sh: installing tools/requirements.txt into $venv"
"$venv/bin/python" -m pip install --disable-pip-version-check -r "$req"
"$venv/bin/python" -c "$check; print('torch', torch.__version__, '| timm', timm.__version__, '| safetensors', safetensors.__version__, '| numpy', numpy.__version__)"
echo "$want" > "$stamp"
echo "setup-venv.sh: done"
