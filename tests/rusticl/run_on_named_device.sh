#!/bin/sh
# Runs COMMAND with BANET_DEVICE set to the first OpenCL device whose banet_devices line
# ("[P:D] NAME (TYPE)") holds SUBSTRING. Device indices depend on which ICDs a machine has
# installed, so the rusticl tests find theirs by name (BANET_DEVICE has no name spec yet).
# Usage: run_on_named_device.sh BANET_DEVICES SUBSTRING COMMAND [ARGS...]
set -eu
devices=$1
name=$2
shift 2
listing=$("$devices")
id=$(printf '%s\n' "$listing" | grep -F -- "$name" | sed -n 's/^\[\([0-9]*:[0-9]*\)\] .*/\1/p' | head -n 1)
if [ -z "$id" ]; then
  echo "run_on_named_device: no OpenCL device named '*$name*'; banet_devices lists:" >&2
  printf '%s\n' "$listing" | grep '^\[' >&2 || true
  exit 1
fi
echo "run_on_named_device: BANET_DEVICE=$id ($name)"
BANET_DEVICE=$id exec "$@"
