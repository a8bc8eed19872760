#!/usr/bin/env bash
# The README's main command from a fresh clone, in a fresh venv with an empty compile cache,
# each part timed (wall seconds) into benchmarks/results/main_job.json of the tree it runs from
# (benchmarks/docs_blocks.py puts the times into the README).
#   bash benchmarks/main_job.sh WORKDIR        # WORKDIR must not exist; the clone and venv go there
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:?usage: main_job.sh WORKDIR}"
[ -e "$work" ] && { echo "main_job.sh: error: $work exists" >&2; exit 2; }
git clone --quiet --branch "$(git -C "$src" rev-parse --abbrev-ref HEAD)" "$src" "$work/flapgym"
cd "$work/flapgym"
export NUMBA_CACHE_DIR="$work/numba-cache"   # empty: nothing compiled before
declare -a names times
part() {  # part NAME COMMAND...: run, record its wall seconds
  local t0; t0=$(date +%s.%N)
  "${@:2}" > "$work/$1.log" 2>&1
  names+=("$1"); times+=("$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b - a}')")
}
part venv python3 -m venv .venv
. .venv/bin/activate
part pip-upgrade pip install --upgrade pip
part torch pip install torch==2.13.0
part install pip install ".[rl,plot]"
part simulate flapgym simulate --gait monarch-hover
part reproduce flapgym reproduce --quick --out out/report
part train python agents/train.py --env flapgym/MonarchHover-v0 --budget-min 3 --out out/quick-ars
last=$(tail -n 1 "$work/train.log")
python - "$src/benchmarks/results/main_job.json" "$last" "$(du -sh .venv | cut -f1)" "$(git rev-parse --short HEAD)" \
  "${names[@]}" -- "${times[@]}" <<'EOF'
import json, os, sys, time
out, last, size, commit, *rest = sys.argv[1:]
i = rest.index("--")
parts = dict(zip(rest[:i], (float(t) for t in rest[i + 1:])))
json.dump({"command": "bash benchmarks/main_job.sh WORKDIR", "commit": commit, "date": time.strftime("%Y-%m-%d %H:%M"),
           "wall_s": parts, "venv_size": size, "train_last_line": last, "loadavg": os.getloadavg()[0],
           "cpus": os.cpu_count()}, open(out, "w"), indent=2)
print(json.dumps(parts))
EOF
