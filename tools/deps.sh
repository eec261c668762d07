#!/usr/bin/env bash
# Installs what ceilsim needs from Debian 12 packages, and only what is missing (idempotent).
#   bash tools/deps.sh          build + run dependencies
#   bash tools/deps.sh --test   also what the tests need (xvfb, chromium, node for e2e, pytest,
#                               Slurm for the sweep's one-node cluster test)
#   bash tools/deps.sh --examples   also what examples/python needs (Open3D)
#   bash tools/deps.sh --bench      also the benchmark-only peers (Embree 3 for bench_sensor_embree;
#                                   ceilsim never depends on it)
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev          # linear algebra for poses, ICP
  libstb-dev             # stb_image / stb_image_write: PNG, BMP, PGM worlds and previews
  libyaml-cpp-dev        # world and scenario files
  libcli11-dev           # the command line
  nlohmann-json3-dev     # JSON: serve's commands and input, metrics files
  libnanoflann-dev       # KD-tree for ICP correspondences
  libgtest-dev libgmock-dev libbenchmark-dev
  libimgui-dev libglfw3-dev libosmesa6-dev libglm-dev   # the UI: desktop and off-screen
  libcpp-httplib-dev libturbojpeg0-dev                  # ceilsim serve: HTTP + MJPEG
  python3-dev python3-pybind11 python3-numpy            # the Python module (docs/python.md)
  nlohmann-json3-dev     # ceilsim sweep: reading the runs' metrics.json
)
for arg in "$@"; do
  case "$arg" in
    --test) packages+=(xvfb xauth chromium nodejs npm python3-pytest slurm-wlm munge) ;;
    --examples) packages+=(python3-open3d) ;;
    --bench) packages+=(libembree-dev) ;;
    *) echo "tools/deps.sh: unknown option '$arg' (--test, --examples, --bench)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# nodejs/npm may come from elsewhere than Debian (e.g. a preinstalled node): accept a working one.
if command -v node >/dev/null && command -v npm >/dev/null; then
  filtered=()
  for p in "${missing[@]}"; do [[ "$p" == nodejs || "$p" == npm ]] || filtered+=("$p"); done
  missing=("${filtered[@]}")
fi
if ((${#missing[@]})); then
  echo "tools/deps.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
