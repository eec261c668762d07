#!/usr/bin/env bash
# Regenerates docs/img/*.png with `ceilsim snapshot` (off-screen, deterministic).
# Usage: bash tools/screenshots.sh [path/to/ceilsim]   (default: build/bin/ceilsim)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-${CEILSIM:-$root/build/bin/ceilsim}}"
out="$root/docs/img"
[[ -x "$bin" ]] || { echo "screenshots.sh: no ceilsim binary at $bin (build first or pass its path)" >&2; exit 2; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

steps=60   # tour steps before each picture

# The whole window, after part of the tour, the map cells shown.
cat > "$tmp/ui.txt" <<'SCRIPT'
click "Map cells"
wait 2
SCRIPT
"$bin" snapshot --size 1280x800 --steps "$steps" --script "$tmp/ui.txt" --out "$out/ui.png"

# The environment panel alone: true and estimated trails, FOV wedge, map cells.
"$bin" snapshot --size 800x600 --steps "$steps" --script "$tmp/ui.txt" --panel environment --out "$out/environment.png"

# The range image in gray and in colour.
"$bin" snapshot --size 640x400 --steps "$steps" --panel range --out "$out/range.png"
cat > "$tmp/colour.txt" <<'SCRIPT'
click Colour
wait 2
SCRIPT
"$bin" snapshot --size 640x400 --steps "$steps" --panel range --script "$tmp/colour.txt" --out "$out/range_colour.png"

# The 3D map coloured by height and by normal.
"$bin" snapshot --size 800x600 --steps "$steps" --panel map3d --out "$out/map3d.png"
cat > "$tmp/normal.txt" <<'SCRIPT'
color3d normal
wait 2
SCRIPT
"$bin" snapshot --size 800x600 --steps "$steps" --panel map3d --script "$tmp/normal.txt" --out "$out/map3d_normal.png"

# The same view of both maps (docs/mapping.md): the east wall (x = 10 m, its face at 9.975 m)
# edge-on from 6 m along it, after 300 steps of the tour; the report's threshold averaging
# against the fused surfels (map.method), with the same poses (the ICP target does not depend
# on the map method). The wall's thickness is the spread left and right of its face.
cat > "$tmp/edge.txt" <<'SCRIPT'
click Frame
wait 1
click Paths
wait 1
view3d 90 0 6 9.975 3 1.25
wait 2
SCRIPT
printf 'map:\n  method: report\n' > "$tmp/report.yaml"
"$bin" snapshot --size 800x600 --scenario "$tmp/report.yaml" --steps 300 --panel map3d --script "$tmp/edge.txt" --out "$out/map_report_edge.png"
"$bin" snapshot --size 800x600 --steps 300 --panel map3d --script "$tmp/edge.txt" --out "$out/map_fused_edge.png"

for f in "$out"/*.png; do
  size=$(stat -c %s "$f")
  printf '%-40s %7d bytes\n' "${f#$root/}" "$size"
  if (( size > 300000 )); then echo "screenshots.sh: $f is larger than 300 KB" >&2; exit 1; fi
done
