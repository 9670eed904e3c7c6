#!/usr/bin/env bash
# Every writer against a planted symbolic link, every reader against a FIFO and
# /dev/zero (issue 19). A writer must leave the link's target untouched (it refuses
# the link, or replaces it, never writes through it); a reader must refuse a FIFO or a
# device at once, exit 3, and never hang or exhaust memory (each run under a 20 s
# timeout and a 2 GB memory cap: ulimit -v, or under ASan its allocation limit).
# Usage: test_links_and_fifos.sh ANTSERVO SOURCE_DIR
set -uo pipefail
A="$1"
src="$2"
work="$(mktemp -d /tmp/antservo-links.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
# Under AddressSanitizer (the --sanitize suite) the program reserves terabytes of
# address space for its shadow memory, so ulimit -v cannot cap it: the cap is then
# ASan's own, max_allocation_size_mb (a larger request is an ASan report, a failure).
if [ -n "${ASAN_OPTIONS:-}" ] || ldd "$A" 2>/dev/null | grep -q libasan; then
  run() { (export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}max_allocation_size_mb=2000"; timeout 20 "$A" "$@") > run.log 2>&1; }
else
  run() { (ulimit -v 2000000; timeout 20 "$A" "$@") > run.log 2>&1; }
fi

cat > s.yaml <<YAML
name: s
model: dsn70m-elevation
units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}
command: {kind: step, time: 0.01, value: 0.002}
duration: 0.05
output_interval: 0.01
YAML
printf 'scenario: s.yaml\ngrid:\n  damping: [0.01, 0.02]\n' > st.yaml
printf 'time_s,value\n0,0\n1,1\n' > in.csv
"$A" study st.yaml --jobs 1 --out base > /dev/null 2>&1 || { echo "FAIL: the base study did not run"; exit 1; }
"$A" study st.yaml --jobs 1 --out sh1 --shard 1/2 > /dev/null 2>&1
"$A" study st.yaml --jobs 1 --out sh2 --shard 2/2 > /dev/null 2>&1

# writers: DIR FILE COMMAND... (the command writes DIR/FILE)
writer() {
  local dir="$1" file="$2"
  shift 2
  rm -rf "$dir"
  mkdir -p "$dir"
  [ -d base ] && case "$dir" in rep*) cp base/results.csv base/study.json "$dir"/ ;; esac
  echo precious > victim.txt
  rm -f "$dir/$file"
  ln -s "$work/victim.txt" "$dir/$file"
  run "$@"
  local rc=$?
  [ "$(cat victim.txt)" = precious ] || fail "$* wrote through a link at $dir/$file (exit $rc)"
  [ $rc -ge 124 ] && fail "$* exit $rc (timeout or signal)"
  ls "$dir"/.*.tmp-* > /dev/null 2>&1 && fail "$* left a temporary file in $dir"
}
writer o timeseries.csv simulate s.yaml --out o --no-plot
writer o summary.json simulate s.yaml --out o --no-plot
writer o rates.svg simulate s.yaml --out o
writer o results.csv study st.yaml --jobs 1 --out o
writer o study.json study st.yaml --jobs 1 --out o
writer o study.svg study st.yaml --jobs 1 --out o
writer rep report.html report rep
writer m results.csv study merge sh1 sh2 --out m
writer m study.json study merge sh1 sh2 --out m
writer p bode.svg freqresp dsn70m-elevation --loop closed --plot p/bode.svg
writer p pz.svg linear dsn70m-elevation --plot p/pz.svg
writer p step.svg step dsn70m-elevation --plot p/step.svg
writer p nyquist.svg loop dsn70m-elevation --plot p/nyquist.svg
writer sw sweep-study.yaml sweep s.yaml --vary damping=0.01:0.02:2 --out sw --jobs 1

# readers: a FIFO and /dev/zero in place of each input
reader() {
  local what="$1"
  shift
  run "$@"
  local rc=$?
  [ $rc = 3 ] || fail "$what: expected exit 3, got $rc: $(head -c 300 run.log)"
}
for kind in fifo zero; do
  plant() {  # plant PATH: a FIFO or a link to /dev/zero at PATH
    rm -rf "$1"
    if [ $kind = fifo ]; then mkfifo "$1"; else ln -s /dev/zero "$1"; fi
  }
  plant x.yaml
  reader "$kind model" linear x.yaml
  reader "$kind scenario" simulate x.yaml --no-plot --out never
  reader "$kind study" study x.yaml --out never
  plant x.csv
  reader "$kind lsim input" lsim dsn70m-elevation --input-file x.csv
  reader "$kind validation data" validate --data x.yaml
  printf 'name: t\nmodel: dsn70m-elevation\nunits: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\ncommand: {kind: table, file: x.csv}\nduration: 0.05\n' > t.yaml
  reader "$kind scenario table" simulate t.yaml --no-plot --out never
  for f in results.csv study.json; do
    rm -rf r && cp -r base r && plant "r/$f"
    reader "$kind $f of --resume" study st.yaml --jobs 1 --out r --resume
    reader "$kind $f of report" report r
    rm -rf r1 && cp -r sh1 r1 && plant "r1/$f"
    reader "$kind $f of merge" study merge r1 sh2 --out never
  done
done
[ $fails = 0 ] || exit 1
echo "ok: every writer refused or replaced a planted link without writing through it; every reader refused a FIFO and /dev/zero"
