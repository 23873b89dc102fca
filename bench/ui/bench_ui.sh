#!/usr/bin/env bash
# Design-window latency: edit (alpha-slider step, band-marker drag step) -> all visible plots
# repainted, offscreen. Runs `waterbed bench-ui --json` REPEAT times per band count and prints the
# median of each run's p50/p95/max (the machines are shared and noisy: read medians, not one run).
#   bench/ui/bench_ui.sh [WATERBED_BINARY] [REPEAT] [STEPS]
set -euo pipefail
bin=${1:-build/app/waterbed}
repeat=${2:-5}
steps=${3:-200}
export QT_QPA_PLATFORM=offscreen
for bands in 1 5 10; do
  runs=()
  for _ in $(seq "$repeat"); do
    runs+=("$("$bin" bench-ui --bands "$bands" --steps "$steps" --json 2>/dev/null)")
  done
  printf '%s\n' "${runs[@]}" | /usr/bin/python3 -c '
import json, statistics, sys
rs = [json.loads(l) for l in sys.stdin if l.strip()]
def med(path):
    vals = []
    for r in rs:
        v = r
        for k in path: v = v[k]
        vals.append(v)
    return statistics.median(vals)
b = rs[0]["bands"]
print(f"{b:2d} bands  all p50 {med([\"p50Ms\"]):6.2f}  p95 {med([\"p95Ms\"]):6.2f}  max {med([\"maxMs\"]):6.2f} ms"
      f"  | slider p50 {med([\"slider\",\"p50Ms\"]):6.2f} p95 {med([\"slider\",\"p95Ms\"]):6.2f}"
      f"  | drag p50 {med([\"drag\",\"p50Ms\"]):6.2f} p95 {med([\"drag\",\"p95Ms\"]):6.2f}"
      f"  | recompute p50 {med([\"recompute\",\"p50Ms\"]):5.2f}  ({len(rs)} runs)")
'
done
