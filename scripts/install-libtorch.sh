#!/usr/bin/env bash
# Installs the pinned CPU libtorch that tch 0.27 links against (PyTorch 2.15.0) into a
# project-local folder, from the Python package registry (no Python import, no CUDA stack).
#
#   scripts/install-libtorch.sh [DEST]
#
# DEST defaults to $DEXGRASP_LIBTORCH_HOME or ~/.cache/dexgrasp/libtorch-2.15.0; the repo's
# `.libtorch` link then points at it (the build reads LIBTORCH=.libtorch/torch from
# .cargo/config.toml). Idempotent: a complete install (marker file) is kept.
#
# What it fetches: the torch 2.15.0 cp311 manylinux wheel (~540 MB) and the two small CUDA
# runtime wheels libtorch_cpu.so names as NEEDED (cudart, cupti; ~14 MB); it unpacks only
# torch/include, the four CPU libraries and those two runtime libraries (~500 MB on disk).
set -euo pipefail
TORCH_VERSION=2.15.0
CUDA_RT_VERSION="13.2.86.*"
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="${1:-${DEXGRASP_LIBTORCH_HOME:-$HOME/.cache/dexgrasp/libtorch-$TORCH_VERSION}}"
marker="$dest/.complete-$TORCH_VERSION"

if [ ! -f "$marker" ]; then
  echo "installing libtorch $TORCH_VERSION (CPU) into $dest" >&2
  tmp="$(mktemp -d "${TMPDIR:-/tmp}/dexgrasp-libtorch.XXXXXX")"
  trap 'rm -rf "$tmp"' EXIT
  plat=(--platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64
        --platform manylinux_2_25_x86_64 --platform manylinux_2_17_x86_64)
  python3 -m pip download --quiet --no-deps --only-binary=:all: --python-version 3.11 \
    "${plat[@]}" -d "$tmp/wheels" "torch==$TORCH_VERSION"
  python3 -m pip download --quiet --no-deps --only-binary=:all: --python-version 3.11 \
    "${plat[@]}" -d "$tmp/wheels" "nvidia-cuda-runtime==$CUDA_RT_VERSION" \
    "nvidia-cuda-cupti==$CUDA_RT_VERSION"
  python3 - "$tmp/wheels" "$tmp/out" <<'PY'
import sys, zipfile, glob, os
wheels, out = sys.argv[1], sys.argv[2]
keep_lib = {"libtorch_cpu.so", "libc10.so", "libgomp.so.1", "libtorch.so",
            "libcudart.so.13", "libcupti.so.13"}
for w in sorted(glob.glob(os.path.join(wheels, "*.whl"))):
    with zipfile.ZipFile(w) as z:
        for info in z.infolist():
            n = info.filename
            base = n.rsplit("/", 1)[-1]
            take = (n.startswith("torch/include/")
                    or (n.startswith("torch/lib/") and base in keep_lib)
                    or (n.startswith("nvidia/") and "/lib/" in n and base in keep_lib))
            if take and not n.endswith("/"):
                z.extract(info, out)
                if "/lib/" in n:
                    os.chmod(os.path.join(out, n), 0o755)
PY
  test -f "$tmp/out/torch/lib/libtorch_cpu.so" || { echo "libtorch_cpu.so missing from the wheel" >&2; exit 1; }
  rm -rf "$dest"
  mkdir -p "$(dirname "$dest")"
  mv "$tmp/out" "$dest"
  touch "$marker"
fi
ln -sfn "$dest" "$root/.libtorch"
echo "$dest"
