"""Ratios of a benchmarks/bench_side.sh run: every tree against the first, best round each."""
import json, sys, collections
rows = [json.loads(l) for l in open(sys.argv[1])]
trees = list(dict.fromkeys(r["tree"] for r in rows)); ref = trees[0]
keys = ["trajectory_per_s", "trajectory_objective_per_s", "batch_objective_per_s_1thread", "batch_trajectory_per_s_1thread"]
best = collections.defaultdict(float)
for r in rows:
    for k in keys: best[(r["tree"], r["gait"], k)] = max(best[(r["tree"], r["gait"], k)], r["r"][k])
gaits = list(dict.fromkeys(r["gait"] for r in rows))
print("ratios vs", ref, "(best of rounds, core 1)")
for t in trees[1:]:
    print(t)
    for g in gaits:
        print(f"  {g:16s}", "  ".join(f"{k.split('_per')[0][:22]:>22s} {best[(t,g,k)]/best[(ref,g,k)]:.3f}" for k in keys))
