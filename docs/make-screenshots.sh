#!/usr/bin/env bash
# Regenerates the README's and the AppStream metainfo's screenshots (docs/screenshots/design.png,
# docs/screenshots/simulation.png) from the built-in wafer-stage project, headless.
#   docs/make-screenshots.sh [WATERBED]   WATERBED: the waterbed binary (default build/app/waterbed)
# Build it first, e.g. `cmake --build build --target waterbed`.
set -euo pipefail
cd "$(dirname "$0")/.."
wb=${1:-build/app/waterbed}
if [ ! -x "$wb" ]; then
  echo "make-screenshots: '$wb' is not an executable; build it or pass its path" >&2
  exit 2
fi
out=docs/screenshots
mkdir -p "$out"
export QT_QPA_PLATFORM=offscreen
"$wb" render --preset wafer-stage --out "$out/design.png" --size 1400x900
# The simulation tab runs the preset's starting scenario before it is drawn.
"$wb" render --preset wafer-stage --tab simulation --out "$out/simulation.png" --size 1400x900
ls -l "$out/design.png" "$out/simulation.png"
