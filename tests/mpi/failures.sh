#!/usr/bin/env bash
# What a shared run does when it cannot go on: a command that runs in one process says
# so; a rank that fails ends the whole job with its error and exit status, and no run
# directory is written.
#
#   failures.sh SKEIN MPIEXEC WORK_DIR SOURCE_DIR
set -uo pipefail
skein=$1 mpiexec=$2 work=$3 source=$4
rm -rf "$work" && mkdir -p "$work"
mpirun=("$mpiexec" --allow-run-as-root --oversubscribe -np 2)
fail() { echo "$*" >&2; exit 1; }

"${mpirun[@]}" "$skein" compare "$source/scenarios/table7-5.yaml" --solvers de --out "$work/compare" \
  > "$work/compare.txt" 2>&1
status=$?
[[ $status -eq 2 ]] || fail "compare under mpirun: status $status, not 2"
grep -q "'skein compare' runs in one process, but mpirun started 2 ranks" "$work/compare.txt" ||
  fail "compare under mpirun does not say why: $(cat "$work/compare.txt")"
[[ ! -e "$work/compare" ]] || fail "compare under mpirun wrote $work/compare"

# Only rank 0 checks where the run directory goes: here a file stands in the way, so
# rank 0 fails while rank 1 has started the run, and the job must end with rank 0.
touch "$work/taken"
timeout 120 "${mpirun[@]}" "$skein" run "$source/scenarios/table7-5.yaml" --out "$work/taken" \
  > "$work/taken.txt" 2>&1
status=$?
[[ $status -eq 2 ]] || fail "a rank failing: status $status, not 2 (124 means the job hung)"
grep -q "skein (rank 0 of 2): error: .*taken" "$work/taken.txt" ||
  fail "a rank failing does not say why: $(cat "$work/taken.txt")"
[[ -f "$work/taken" && ! -s "$work/taken" ]] || fail "the file in the way was changed"

# Bad input fails on every rank alike, with the usual message and status.
"${mpirun[@]}" "$skein" run "$source/scenarios/table7-5.yaml" --set horizon.steps=0 \
  --out "$work/bad" > "$work/bad.txt" 2>&1
status=$?
[[ $status -eq 2 ]] || fail "bad input under mpirun: status $status, not 2"
grep -q "error: .*horizon" "$work/bad.txt" || fail "bad input does not say why: $(cat "$work/bad.txt")"
[[ ! -e "$work/bad" ]] || fail "bad input under mpirun wrote $work/bad"
echo "failures end the job with the rank's error and status, writing nothing"
