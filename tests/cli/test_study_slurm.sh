#!/usr/bin/env bash
# The study on a real one-node Slurm cluster (tests/cli/slurm_cluster.sh): the
# merged table of `antservo study --slurm --shards 3 --wait` equals the `--jobs 2`
# run's (wall-clock column aside), and a study with a failing case makes --wait exit
# non-zero. Starts the daemons in a temporary folder and stops them by their pids.
# Usage: test_study_slurm.sh ANTSERVO SOURCE_DIR
set -uo pipefail
exe="$1"
src="$2"
# Skipped (ctest SKIP_RETURN_CODE 77, with the reason) where the cluster cannot be
# had: not root, or Slurm and munge not installed. CI runs as root with both, so
# there a cluster that does not start is a failure.
# ANTSERVO_REQUIRE_ALL_TESTS=1 (.ci/run) turns a skip into a failure.
skip() {
  echo "SKIP: $*"
  [ "${ANTSERVO_REQUIRE_ALL_TESTS:-0}" = 1 ] && { echo "FAIL: ANTSERVO_REQUIRE_ALL_TESTS is set" >&2; exit 1; }
  exit 77
}
if [ "$(id -u)" -ne 0 ]; then
  skip "the one-node Slurm cluster runs its daemons as root; this is uid $(id -u)"
fi
for b in munged slurmctld slurmd sbatch sinfo; do
  command -v "$b" >/dev/null || skip "$b not found (scripts/install-deps.sh installs slurm-wlm and munge)"
done
work="$(mktemp -d /tmp/antservo-slurm-test.XXXXXX)"
cluster="$work/cluster"
cleanup() { "$src/tests/cli/slurm_cluster.sh" stop "$cluster"; }
trap cleanup EXIT
if ! out="$("$src/tests/cli/slurm_cluster.sh" start "$cluster" 2>&1)"; then
  echo "FAIL: the one-node Slurm cluster did not start: $out" >&2
  exit 1
fi
export "${out##*$'\n'}"  # SLURM_CONF=...
fail() { echo "FAIL: $*" >&2; exit 1; }
# a small study: a 3 s wind ramp over 3 x 2 cases
cat > "$work/scenario.yaml" <<YAML
name: ramp
model: dsn70m-azimuth
units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}
machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000, position_loop: {kp: 1.0}}
command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}
wind: {kind: ramp, time: 0.5, rate: 1.0e6, max: 3.0e6}
duration: 3
output_interval: 0.05
YAML
cat > "$work/study.yaml" <<YAML
scenario: scenario.yaml
grid:
  machine.countertorque_pressure: [250, 500, 1000]
  machine.clearance_motor_rad: [0.01, 0.02]
YAML
"$exe" study "$work/study.yaml" --jobs 2 --out "$work/local" > "$work/local.log" 2>&1 || fail "the --jobs run: $(cat "$work/local.log")"
"$exe" study "$work/study.yaml" --slurm --shards 3 --wait --out "$work/slurm" > "$work/slurm.log" 2>&1 ||
  fail "the --slurm run: $(cat "$work/slurm.log"; cat "$work/slurm/slurm/"*.log 2>/dev/null)"
# the tables without their last column (wall_time_s)
strip() { sed 's/,[^,]*$//' "$1"; }
diff <(strip "$work/local/results.csv") <(strip "$work/slurm/results.csv") > "$work/diff" ||
  fail "the merged Slurm table differs from the --jobs table: $(head -5 "$work/diff")"
cmp -s "$work/local/study.json" "$work/slurm/study.json" || fail "study.json differs"
rows=$(($(wc -l < "$work/slurm/results.csv") - 1))
[ "$rows" = 6 ] || fail "expected 6 rows, got $rows"
# one failing case (3000 psi exceeds the supply over return): --wait exits non-zero
cat > "$work/bad.yaml" <<YAML
scenario: scenario.yaml
cases: [{machine.countertorque_pressure: 500}, {machine.countertorque_pressure: 3000}]
YAML
if "$exe" study "$work/bad.yaml" --slurm --shards 2 --wait --out "$work/bad" > "$work/bad.log" 2>&1; then
  fail "a study with a failing case: --slurm --wait exited 0"
fi
grep -q "countertorque_pressure" "$work/bad/results.csv" || fail "the failing case's reason is not in the merged table"
# Hostile values (issue 19): a space and a '%' in --out (Slurm expands '%' in
# --output), a study file whose name holds a newline and a shell line, and a
# partition that tries to add sbatch options. Nothing runs that the study did not
# ask for; the odd folder works like any other.
odd="$work/out dir %a 50%"
"$exe" study "$work/study.yaml" --slurm --shards 2 --wait --out "$odd" > "$work/odd.log" 2>&1 ||
  fail "--out with a space and '%': $(cat "$work/odd.log"; ls "$odd/slurm" 2>&1)"
diff <(strip "$work/local/results.csv") <(strip "$odd/results.csv") > /dev/null || fail "the odd folder's table differs"
ls "$odd/slurm/task-1.log" > /dev/null 2>&1 || fail "the task log is not at its literal name (the '%' was expanded): $(ls "$odd/slurm")"
nl_name="st"$'\n'"touch PWNED"$'\n'"#.yaml"  # the job's folder is the submitting one: $work
cp "$work/study.yaml" "$work/$nl_name"
(cd "$work" && "$exe" study "$nl_name" --slurm --shards 2 --wait --out "$work/nl" > "$work/nl.log" 2>&1) ||
  fail "a study name with a newline: $(cat "$work/nl.log"; cat "$work/nl/slurm/"*.log 2>/dev/null)"
[ -e "$work/PWNED" ] && fail "a newline in the study file's name ran a shell line on the node"
if "$exe" study "$work/study.yaml" --slurm --shards 2 --out "$work/part" --partition "debug --export=ALL,BASH_ENV=$work/x" > "$work/part.log" 2>&1; then
  fail "--partition with sbatch options was accepted"
fi
grep -q -- "--partition expects a Slurm partition name" "$work/part.log" || fail "--partition: $(cat "$work/part.log")"
echo "ok: 6 cases through 3 Slurm shards equal the --jobs run; a failing task makes --wait exit non-zero; odd --out, a newline in the study name and a partition with options are safe"
rm -rf "$work/local" "$work/slurm" "$work/bad" "$odd" "$work/nl"
