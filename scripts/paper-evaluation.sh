#!/usr/bin/env bash
# The paper's evaluation on our own logged contact sets (tests/bench/data/
# push_box_contact_sets.bin: every distinct set our scenario 2 run submitted to the region
# computation): Table I (paper_table1: table1.md, table1.csv, table1_sets.csv) and the
# linearization figure (paper_linearization + scripts/plot-paper-evaluation.py:
# linearization.png and its CSVs), all into OUT_DIR (default out/paper).
#   bash scripts/paper-evaluation.sh [OUT_DIR] [--quick]
# --quick: 2 sets per point count, one run each (a minute); the default computes every set 3
# times (a few CPU minutes). Timings are thread CPU time; the load average is written next to
# them (load.txt). BUILD_DIR (default build) is configured if needed; PYTHON is the python3
# with matplotlib (default: the first of python3, /usr/bin/python3 that has it).
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/paper
quick=0
for a in "$@"; do
  case "$a" in
    --quick) quick=1 ;;
    -*) echo "usage: $0 [OUT_DIR] [--quick]" >&2; exit 2 ;;
    *) out="$a" ;;
  esac
done
build="${BUILD_DIR:-build}"
sets=tests/bench/data/push_box_contact_sets.bin
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target paper_table1 paper_linearization
mkdir -p "$out"
if [ "$quick" = 1 ]; then table_args=(--per-count 2 --repeat 1); fig_args=(--per-count 1)
else table_args=(--repeat 3); fig_args=(--per-count 3); fi
{ echo "start: $(date -u +%FT%TZ) load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs"; } > "$out/load.txt"
"$build/tests/bench/paper_table1" "$sets" --out "$out" "${table_args[@]}"
"$build/tests/bench/paper_linearization" "$sets" --out "$out" "${fig_args[@]}"
echo "end: $(date -u +%FT%TZ) load average $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/load.txt"
py="${PYTHON:-}"
if [ -z "$py" ]; then
  for c in python3 /usr/bin/python3; do
    if "$c" -c "import matplotlib" 2>/dev/null; then py="$c"; break; fi
  done
fi
if [ -z "$py" ]; then echo "no python3 with matplotlib (Debian: python3-matplotlib)" >&2; exit 3; fi
"$py" scripts/plot-paper-evaluation.py "$out"
cat "$out/load.txt"
