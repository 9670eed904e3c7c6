#!/bin/bash
# freqresp as a whole process (not a timed test): antservo freqresp at 1e5
# frequencies of the 70-m elevation closed loop, CSV to /dev/null, best of 10, beside
# Octave control's freqresp on the same model and grid (its computation alone, best of
# 3) when Octave is installed (the goal is antservo >= 50x faster), else beside the
# computation alone (bench_frequency_response).
# Usage: bench/freqresp_process.sh [BUILD_DIR]   (default build)
set -euo pipefail
build=${1:-build}
exe=$build/src/antservo
best() {  # best wall time of 10 runs of "$@" (spawn to exit, stdout to /dev/null), s
  python3 - "$@" <<'PY'
import subprocess, sys, time
best = 1e9
for _ in range(10):
    t0 = time.perf_counter()
    subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, check=True)
    best = min(best, time.perf_counter() - t0)
print(best)
PY
}
whole=$(best "$exe" freqresp dsn70m-elevation --loop closed --omega 0.01:1000:100000)
printf 'antservo freqresp, 1e5 frequencies, whole process (CSV to /dev/null): %.4f s\n' "$whole"
if command -v octave > /dev/null; then
  tmp=$(mktemp -d)
  "$exe" linear dsn70m-elevation --format octave > "$tmp/model.m"
  cat > "$tmp/run.m" <<'M'
pkg load control
model
w = logspace(-2, 3, 100000);
t = Inf;
for k = 1:3, tic; H = freqresp(closed_loop.sys, w); t = min(t, toc); end
printf('%.4f\n', t);
M
  oct=$(cd "$tmp" && octave --quiet --no-gui run.m 2>/dev/null | grep -E "^[0-9.]+$" | tail -1)
  printf 'Octave control freqresp, same model and grid, best of 3: %.4f s (antservo %.0fx faster)\n' "$oct" "$(python3 -c "print($oct / $whole)")"
  rm -rf "$tmp"
else
  echo "Octave not installed: the computation alone, for comparison:"
  "$build/bench/bench_frequency_response" --benchmark_filter=BM_Hessenberg 2>/dev/null | grep -E "BM_Hessenberg" || true
fi
