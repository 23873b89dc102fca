"""Medians over repeated `waterbed bench-ui --json` runs (one JSON file per argument).

With `--peer FILE` (the JSON of bench_matplotlib.py), also the peer's figures and the ratios.
"""
import json
import statistics
import sys

args = sys.argv[1:]
peer = None
if "--peer" in args:
    i = args.index("--peer")
    peer = json.load(open(args[i + 1]))
    del args[i:i + 2]
runs = [json.load(open(path)) for path in args]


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
if peer:
    print(f"          matplotlib peer p50 {peer['p50Ms']:6.1f} p95 {peer['p95Ms']:6.1f} ms "
          f"({peer['samples']} frames): {peer['p50Ms'] / med('p50Ms'):.0f}x the p50, "
          f"{peer['p95Ms'] / med('p95Ms'):.0f}x the p95")
