#!/usr/bin/env bash
# antservo report in a real browser: a small countertorque study's report.html
# opened in headless Chromium (Debian's chromium): no console message or uncaught
# error, every chart present with a non-empty box and a drawn curve (the page's own
# check, read from the DOM after load), a screenshot saved; the study.svg rendered by
# rsvg-convert to a PNG of a plausible size.
# Usage: test_report_chromium.sh ANTSERVO
set -uo pipefail
exe="$1"
work="$(mktemp -d /tmp/antservo-report-test.XXXXXX)"
fail() { echo "FAIL: $*" >&2; exit 1; }
# Skipped (ctest SKIP_RETURN_CODE 77, with the reason) where the browser or the SVG
# renderer is missing; CI installs both (scripts/install-deps.sh) and runs it.
# ANTSERVO_REQUIRE_ALL_TESTS=1 (.ci/run) turns a skip into a failure.
skip() {
  echo "SKIP: $*"
  [ "${ANTSERVO_REQUIRE_ALL_TESTS:-0}" = 1 ] && fail "ANTSERVO_REQUIRE_ALL_TESTS is set"
  exit 77
}
command -v chromium >/dev/null || skip "chromium not found (scripts/install-deps.sh installs it)"
command -v rsvg-convert >/dev/null || skip "rsvg-convert not found (scripts/install-deps.sh installs librsvg2-bin)"
cat > "$work/scenario.yaml" <<YAML
name: ramp
model: dsn70m-azimuth
units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}
machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000, position_loop: {kp: 1.0}}
command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}
wind: {kind: ramp, time: 0.5, rate: 3.0e6, max: 6.5e6}
duration: 3
output_interval: 0.05
YAML
cat > "$work/study.yaml" <<YAML
scenario: scenario.yaml
kind: countertorque
grid:
  machine.clearance_motor_rad: [0.01, 0.02]
  machine.countertorque_pressure: [250, 1000, 2000]
YAML
"$exe" study "$work/study.yaml" --jobs 2 --out "$work/out" > "$work/study.log" 2>&1 || fail "the study: $(cat "$work/study.log")"
"$exe" report "$work/out" > "$work/report.log" 2>&1 || fail "antservo report: $(cat "$work/report.log")"
page="$work/out/report.html"
grep -q "http://\|https://" <(grep -v 'xmlns="http://www.w3.org/2000/svg"' "$page") && fail "report.html names an external resource"
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$work/profile" --enable-logging=stderr --v=0)
timeout 120 chromium "${flags[@]}" --virtual-time-budget=5000 --dump-dom "file://$page" > "$work/dom.html" 2> "$work/console.log" ||
  fail "chromium --dump-dom: $(tail -5 "$work/console.log")"
grep -E "CONSOLE\(|Uncaught" "$work/console.log" && fail "console messages on the page (above)"
grep -q 'id="plot-check">plots-ok 7<' "$work/dom.html" || fail "the page's plot check: $(grep -o 'id="plot-check">[^<]*' "$work/dom.html" || echo none)"
timeout 120 chromium "${flags[@]}" --window-size=1400,1800 --screenshot="$work/report.png" "file://$page" 2>> "$work/console.log" ||
  fail "chromium --screenshot"
size=$(stat -c %s "$work/report.png" 2>/dev/null || echo 0)
[ "$size" -gt 20000 ] || fail "the screenshot is $size bytes"
rsvg-convert -o "$work/study.png" "$work/out/study.svg" 2> "$work/rsvg.log" || fail "rsvg-convert: $(cat "$work/rsvg.log")"
[ -s "$work/rsvg.log" ] && fail "rsvg-convert warned: $(cat "$work/rsvg.log")"
psize=$(stat -c %s "$work/study.png")
[ "$psize" -gt 20000 ] || fail "study.png is $psize bytes"
echo "ok: report.html with 7 charts in headless Chromium, no console message; screenshot $size bytes; study.svg -> $psize bytes of PNG"
cp "$work/report.png" "${ANTSERVO_SCREENSHOT:-$work/report.png}" 2>/dev/null || true
rm -rf "$work/profile"
