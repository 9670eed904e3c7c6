#!/bin/bash
# The C++ package, for real: install the build into a temporary prefix, then build
# and run a consumer three ways: find_package(antservo) on the installed package,
# pkg-config antservo, and add_subdirectory of the source tree (the linear library
# only, to keep it short). Each prints the closed-loop poles of the 70-m elevation
# axis, which must equal the ones antservo itself prints.
# Usage: test_package.sh BUILD_DIR SOURCE_DIR [SANITIZE_LIST]
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) san=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
flags=()
cxxflags=""
if [ -n "$san" ]; then
  # the installed static libraries are instrumented: the consumer links the runtime
  cxxflags="-fsanitize=$san"
  flags=(-DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_EXE_LINKER_FLAGS="$cxxflags")
fi
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; exit 1; }
for f in include/antservo/linear/rate_loop_model.hpp lib/cmake/antservo/antservoConfig.cmake \
         lib/cmake/antservo/antservoConfigVersion.cmake lib/pkgconfig/antservo.pc bin/antservo bin/antservo-machine \
         share/antservo/models/dsn70m-elevation.yaml share/doc/antservo/LICENSE; do
  [ -e "$tmp/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
# the installed antservo hands a nonlinear command to the installed antservo-machine,
# which finds its CVODE library through its RPATH (a scenario of the installed config)
"$tmp/prefix/bin/antservo" simulate "$tmp/prefix/share/antservo/config/scenarios/linear-rate-step-70m-elevation.yaml" \
  --no-plot --out "$tmp/sim" > "$tmp/sim.log" 2>&1 || { echo "installed simulate failed:"; cat "$tmp/sim.log"; exit 1; }
[ -s "$tmp/sim/summary.json" ] || { echo "installed simulate wrote no summary.json"; ls "$tmp/sim"; exit 1; }
# the reference: the installed program's own poles of the closed loop
"$tmp/prefix/bin/antservo" linear dsn70m-elevation --loop closed --format json > "$tmp/ref.json"
python3 - "$tmp/ref.json" > "$tmp/ref.txt" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for p in d["loops"]["closed"]["poles"]:
    print("%.10e %.10e" % (p[0], p[1]))
PY
check() {  # the consumer's poles against the reference, to 1e-9 relative
  python3 - "$tmp/ref.txt" "$1" <<'PY'
import sys
ref = sorted(tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip())
got = sorted(tuple(map(float, l.split())) for l in open(sys.argv[2]) if l.strip())
assert len(ref) == len(got) and len(ref) > 10, (len(ref), len(got))
for a, b in zip(ref, got):
    s = max(1.0, abs(complex(*a)))
    assert abs(complex(*a) - complex(*b)) < 1e-9 * s, (a, b)
print("poles agree:", len(got))
PY
}
echo "== find_package(antservo)"
cmake -S "$src/tests/package/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release "${flags[@]}" > "$tmp/c.log" \
  || { cat "$tmp/c.log"; exit 1; }
cmake --build "$tmp/consumer" -j2 > "$tmp/cb.log" 2>&1 || { cat "$tmp/cb.log"; exit 1; }
"$tmp/consumer/consumer" > "$tmp/out1.txt"
check "$tmp/out1.txt"
echo "== pkg-config antservo"
export PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig"
# shellcheck disable=SC2046
g++ -std=c++17 $cxxflags "$src/tests/package/consumer/main.cpp" -o "$tmp/pc-consumer" $(pkg-config --cflags --libs antservo) \
  -Wl,-rpath,"$tmp/prefix/lib"
"$tmp/pc-consumer" > "$tmp/out2.txt"
check "$tmp/out2.txt"
echo "== add_subdirectory"
cmake -S "$src/tests/package/subdirectory" -B "$tmp/sub" -DANTSERVO_SOURCE="$src" -DCMAKE_BUILD_TYPE=Release > "$tmp/s.log" \
  || { cat "$tmp/s.log"; exit 1; }
cmake --build "$tmp/sub" --target consumer -j2 > "$tmp/sb.log" 2>&1 || { tail -30 "$tmp/sb.log"; exit 1; }
"$tmp/sub/consumer" > "$tmp/out3.txt"
check "$tmp/out3.txt"
echo "package: ok"
