#!/usr/bin/env bash
# Checks the installed package as a user gets it: installs the build tree BUILD (default build/,
# configured by scripts/test.sh) into a temporary prefix, checks that no installed file names
# the source or build tree, builds and runs the outside project examples/consumer (CMake
# find_package) and the same program through pkg-config, compiles every installed header on
# its own, builds the same program in a parent project that add_subdirectory()s this one, then
# MOVES the prefix and runs from there the installed balance-region,
# hrp4-controller (a 1 s force-regulation run with plots) and the Python module (a region and
# the plotting example), and re-configures the outside project against the moved prefix.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
build=$(cd "${1:-build}" && pwd)
python=/usr/bin/python3  # the python3 the module is built for (a pyenv one may come first)
jobs=$(nproc)
unset HRP4_BALANCE_DATA_DIR

work=$(mktemp -d /tmp/hrp4-package.XXXXXX)
trap 'rm -rf "$work"' EXIT
step() { echo "-- $*"; }
fail() { echo "test-package.sh: FAILED: $*" >&2; exit 1; }

step "install $build into $work/prefix"
cmake --build "$build" -j "$jobs" --target hrp4_balance_installable >/dev/null
cmake --install "$build" --prefix "$work/prefix" >/dev/null
prefix=$work/prefix
for f in bin/balance-region bin/hrp4-controller bin/hrp4-joint-emulator \
         lib/cmake/hrp4_balance/hrp4_balanceConfig.cmake \
         lib/cmake/hrp4_balance/hrp4_balanceConfigVersion.cmake lib/pkgconfig/hrp4_balance.pc \
         include/balance/balance_region.hpp share/hrp4_balance/models/hrp4/hrp4.urdf \
         share/hrp4_balance/scripts/plot-log.py; do
  [[ -e $prefix/$f ]] || fail "$f not installed"
done
pydir=$(cd "$prefix" && ls -d lib/python3*/dist-packages/hrp4_balance) || fail "no Python package"

step "no installed file names the source or the build tree"
if hits=$(grep -rlF -e "$src" -e "$build" "$prefix"); then
  fail "installed files name the source or build tree: $hits"
fi

step "outside CMake project (find_package, hrp4_balance::balance)"
cmake -S examples/consumer -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/two_feet_region"
"$work/consumer/robot_model" "$prefix/share/hrp4_balance/models/hrp4/hrp4.urdf"

step "the same program through pkg-config"
# shellcheck disable=SC2046
g++ -std=c++20 -O1 examples/consumer/two_feet_region.cpp -o "$work/two_feet_region_pc" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs hrp4_balance)
"$work/two_feet_region_pc" >/dev/null

step "every installed header compiles on its own"
(cd "$prefix/include" && find balance hal wbc sim -name '*.hpp') |
  xargs -P "$jobs" -I{} sh -c 'echo "#include \"{}\"" | g++ -std=c++20 -fsyntax-only \
    -I"$1/include" -I/usr/include/eigen3 -x c++ - || { echo "header {}" >&2; exit 255; }' \
    _ "$prefix" || fail "an installed header does not compile alone"

step "parent project with add_subdirectory() (no install; only balance is built)"
cmake -S examples/subproject -B "$work/subproject" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DHRP4_BALANCE_SOURCE_DIR="$src" >/dev/null
cmake --build "$work/subproject" -j "$jobs" --target two_feet_region >/dev/null
"$work/subproject/two_feet_region" >/dev/null

step "move the prefix to $work/moved"
mv "$prefix" "$work/moved"
prefix=$work/moved

step "installed balance-region from the moved prefix"
"$prefix/bin/balance-region" tests/data/hrp4_box_pushing.json --output "$work/region.json"
"$python" -c 'import json, sys; r = json.load(open(sys.argv[1]));
assert r["status"] == "ok" and r["dimension"] == 3 and len(r["vertices"]) > 4, r' \
  "$work/region.json"

step "installed hrp4-controller from the moved prefix (force regulation, 1 s, plots)"
"$prefix/bin/hrp4-controller" --help >/dev/null
"$prefix/bin/hrp4-joint-emulator" --help >/dev/null 2>&1
"$prefix/bin/hrp4-controller" --scenario force-regulation --duration-s 1 --log "$work/run" \
  --summary "$work/run/summary.json" --plots >"$work/run.txt" || { cat "$work/run.txt"; fail "run"; }
grep -q "outcome *completed" "$work/run.txt" || { cat "$work/run.txt"; fail "run not completed"; }
ls "$work/run/"*.png >/dev/null || fail "no plots from the installed plot script"

step "Python module from the moved prefix"
PYTHONPATH="$prefix/${pydir%/hrp4_balance}" "$python" - "$work/region.json" <<'PY'
import json, sys
import numpy as np
import hrp4_balance
cli = json.load(open(sys.argv[1]))
r = hrp4_balance.compute_region("tests/data/hrp4_box_pushing.json")
assert r.status == "ok", r
assert np.array_equal(r.vertices, np.array(cli["vertices"])), "vertices differ from the CLI's"
centre, radius = r.chebyshev_center()
assert radius > 0 and abs(r.margin(centre) - radius) < 1e-9
print("hrp4_balance", hrp4_balance.__version__, r)
PY
PYTHONPATH="$prefix/${pydir%/hrp4_balance}" "$python" examples/python/plot_region.py \
  tests/data/hrp4_two_feet.json --static --out "$work/region.png" >/dev/null
[[ -s $work/region.png ]] || fail "plot_region.py wrote no picture"

step "outside CMake project against the moved prefix"
cmake -S examples/consumer -B "$work/consumer-moved" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/consumer-moved" >/dev/null
"$work/consumer-moved/two_feet_region" >/dev/null
"$work/consumer-moved/robot_model" "$prefix/share/hrp4_balance/models/hrp4/hrp4.urdf" >/dev/null
echo "test-package.sh: all package checks passed"
