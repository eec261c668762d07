#!/usr/bin/env bash
# Installs what ceilsim needs from Debian 12 packages, and only what is missing (idempotent).
#   bash tools/deps.sh          build + run dependencies
#   bash tools/deps.sh --test   also what the tests need (xvfb, chromium, node for e2e)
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
)
if [[ "${1:-}" == "--test" ]]; then
  packages+=(xvfb xauth chromium nodejs npm)
fi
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
