"""Medians over repeated `waterbed bench-ui --json` runs (one JSON file per argument)."""
import json
import statistics
import sys

runs = [json.load(open(path)) for path in sys.argv[1:]]


def med(*path):
    values = []
    for r in runs:
        v = r
        for key in path:
            v = v[key]
        values.append(v)
    return statistics.median(values)


print(f"{runs[0]['bands']:2d} bands  all p50 {med('p50Ms'):6.2f} p95 {med('p95Ms'):6.2f} "
      f"max {med('maxMs'):6.2f} ms | slider p50 {med('slider', 'p50Ms'):6.2f} "
      f"p95 {med('slider', 'p95Ms'):6.2f} | drag p50 {med('drag', 'p50Ms'):6.2f} "
      f"p95 {med('drag', 'p95Ms'):6.2f} | recompute p50 {med('recompute', 'p50Ms'):5.2f} "
      f"({len(runs)} runs)")
