#!/usr/bin/env python3
"""Pooled comparisons for docs/reproduction.md: steps to threshold of each panel of a sweep (a
ring or a limit: the settings that differ only in their penalty), its non-zero penalties pooled
(CartPole: 5 penalties x 10 seeds = 50 runs), against the no-boundary baseline; the same
statistics as `spotter report` (median, unreached = inf, 95% percentile bootstrap over runs,
10,000 resamples), with Python's own generator (seed 1).

    python3 docs/reproduction/pooled.py sweeps/cartpole 475
    python3 docs/reproduction/pooled.py sweeps/inverted-double-pendulum 9100
"""
import csv, glob, json, math, random, sys

root, threshold = sys.argv[1], float(sys.argv[2])
runs, panels = {}, {}
for d in glob.glob(f"{root}/*/*/"):
    try:
        s = json.load(open(d + "settings.json"))
        open(d + "DONE").close()
    except OSError:
        continue
    steps = math.inf
    for row in csv.DictReader(open(d + "eval.csv")):
        if float(row["mean_return"]) >= threshold:
            steps = float(row["step"])
            break
    runs.setdefault(s["setting"], []).append(steps)
    if not s["baseline"] and not s["setting"].endswith(" penalty=0"):
        panels.setdefault(s["panel"], (s["setting_index"], []))[1].append(steps)

def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2

def ratio(a, b):
    # As spotter report: no ratio (None) when the baseline's median is not reached.
    if math.isinf(b): return None
    return math.inf if math.isinf(a) else a / b

rng = random.Random(1)
def boot_ratio(a, b, n=10000):
    # Undefined resamples sort below every ratio, as in spotter report.
    stats = sorted((ratio(median(rng.choices(a, k=len(a))), median(rng.choices(b, k=len(b))))
                    for _ in range(n)), key=lambda r: (r is not None, r or 0))
    return ratio(median(a), median(b)), stats[int(0.025 * n)], stats[math.ceil(0.975 * n) - 1]

def show(r):
    return "undefined" if r is None else f"{r:.2f}"

base = runs["no boundary"]
print(f"no boundary: median {median(base):.0f} over {len(base)} runs")
for panel, (_, pooled) in sorted(panels.items(), key=lambda kv: kv[1][0]):
    r, lo, hi = boot_ratio(pooled, base)
    reached = sum(1 for x in pooled if not math.isinf(x))
    print(f"{panel}, non-zero penalties pooled: {reached}/{len(pooled)} reached, "
          f"median {median(pooled):.0f}, ratio {show(r)} [{show(lo)}, {show(hi)}]")
