#!/usr/bin/env bash
# Design-window latency: edit (alpha-slider step, band-marker drag step) -> all visible plots
# repainted, offscreen. Runs `waterbed bench-ui --json` REPEAT times per band count and prints the
# median of each run's p50/p95/max (the machines are shared and noisy: read medians, not one run).
# With python3-matplotlib installed it also runs the matplotlib peer (bench_matplotlib.py: the
# same view redrawn per edit, as sisotool or pyfda do) and prints the ratios.
#   bench/ui/bench_ui.sh [WATERBED_BINARY] [REPEAT] [STEPS]
set -euo pipefail
bin=${1:-build/app/waterbed}
repeat=${2:-5}
steps=${3:-200}
export QT_QPA_PLATFORM=offscreen
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for bands in 1 5 10; do
  files=()
  for i in $(seq "$repeat"); do
    "$bin" bench-ui --bands "$bands" --steps "$steps" --json >"$tmp/$bands-$i.json" 2>/dev/null
    files+=("$tmp/$bands-$i.json")
  done
  peer=()
  if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
    /usr/bin/python3 "$(dirname "$0")/bench_matplotlib.py" "$bin" --bands "$bands" --steps 40 \
      >"$tmp/peer-$bands.json"
    peer=(--peer "$tmp/peer-$bands.json")
  fi
  /usr/bin/python3 "$(dirname "$0")/summarize.py" "${files[@]}" "${peer[@]}"
done
