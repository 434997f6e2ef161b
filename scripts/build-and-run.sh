#!/usr/bin/env bash
# Builds (Release, embedded defaults) and runs the main job: scenario 1 of the paper (right-hand
# force regulation on a table) in the ODE simulation through the 5 ms control loop, with its
# log and plots; then the balance region of the bundled box-pushing stance (two feet, right hand
# on a table, left hand on a box; 8 CoM accelerations) as JSON and SVG.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target balance-region hrp4-controller
mkdir -p out
./build/firmware/hrp4-controller --scenario 1 --log out/scenario1.csv
# Plots need matplotlib (Debian python3-matplotlib): the first python3 that has it.
for py in python3 /usr/bin/python3; do
  if "$py" -c 'import matplotlib' 2>/dev/null; then
    "$py" scripts/plot-log.py out/scenario1.csv --out out/ && break
  fi
done
./build/balance/tools/balance-region tests/data/hrp4_box_pushing.json \
  --output out/hrp4_box_pushing_region.json --svg out/hrp4_box_pushing_region.svg
./build/balance/tools/balance-region tests/data/hrp4_box_pushing.json --static \
  --svg out/hrp4_box_pushing_static.svg > out/hrp4_box_pushing_static.json
python3 - <<'PY'
import json
r = json.load(open("out/hrp4_box_pushing_region.json"))
s = json.load(open("out/hrp4_box_pushing_static.json"))
st = r["stats"]
print(f"robust 3D region ({st['method']}): {len(r['vertices'])} vertices, {len(r['halfspaces'])} faces, "
      f"{st['lp_solves']} LPs, {st['pivots']} pivots, {st['time_us']:.0f} us")
print(f"static polygon: {len(s['vertices'])} vertices, {s['stats']['time_us']:.0f} us")
print("wrote out/hrp4_box_pushing_region.{json,svg} and out/hrp4_box_pushing_static.svg")
PY
