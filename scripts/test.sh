#!/usr/bin/env bash
# Builds antservo and runs the whole test suite with ctest.
# Usage: ./scripts/test.sh              Release build in build/ (installs missing Debian packages first)
#        ./scripts/test.sh --sanitize   the same suite built with ASan + UBSan (float-cast-overflow
#                                       included, every report fatal) in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
if [ "${1:-}" = "--sanitize" ]; then
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release -DANTSERVO_SANITIZE=address,undefined -DANTSERVO_BUILD_BENCH=OFF
  cmake --build build-sanitize -j"$(nproc)"
  # Leak checking stays on; halt_on_error makes the first report fail its test.
  ASAN_OPTIONS=halt_on_error=1:detect_stack_use_after_return=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)"
else
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$(nproc)"
  ctest --test-dir build --output-on-failure -j"$(nproc)"
fi
