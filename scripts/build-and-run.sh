#!/usr/bin/env bash
# Builds (Release, embedded defaults) and runs the main job: scenario 2 of the paper (box
# pushing: right palm regulated on a table, left palm on a 12.5 kg box, the box pushed 15 cm,
# both contacts removed) in the ODE simulation through the 5 ms control loop and the HAL, with
# its log, plots and JSON summary in out/; then the balance region of the bundled box-pushing
# stance (two feet, right hand on a table, left hand on a box; 8 CoM accelerations) as JSON and
# SVG.
set -euo pipefail
cd "$(dirname "$0")/.."
# Its own build tree without the tests: the main job needs only the product's dependencies
# (scripts/install-deps.sh --product).
cmake -S . -B build-main -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
cmake --build build-main --target balance-region hrp4-controller
mkdir -p out
# Plots: hrp4-controller runs scripts/plot-log.py with the first python3 that has matplotlib.
./build-main/firmware/hrp4-controller --scenario push-box --log out --plots --summary out/summary.json
./build-main/balance/tools/balance-region tests/data/hrp4_box_pushing.json \
  --output out/hrp4_box_pushing_region.json --svg out/hrp4_box_pushing_region.svg
./build-main/balance/tools/balance-region tests/data/hrp4_box_pushing.json --static \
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
