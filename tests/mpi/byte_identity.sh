#!/usr/bin/env bash
# Runs a scenario in one process, then shared between MPI ranks (2 ranks x 1 thread and
# 3 ranks x 2 threads), and checks that the run directories hold byte-identical
# trajectories, controls, events and metrics.
#
#   byte_identity.sh SKEIN MPIEXEC WORK_DIR SCENARIO [skein run arguments...]
#
# SHAPES="2x1 3x1 4x1" picks other shapes; MOVES=1 also requires that agents moved
# between ranks in every shared run (the summary's count of agent moves).
#
# As root Open MPI needs --allow-run-as-root; with 2 cores, 3 ranks need --oversubscribe.
set -euo pipefail
skein=$1 mpiexec=$2 work=$3 scenario=$4
shift 4
rm -rf "$work" && mkdir -p "$work"
mpirun=("$mpiexec" --allow-run-as-root --oversubscribe)

"$skein" run "$scenario" "$@" --threads 2 --out "$work/alone" --quiet > "$work/alone.txt"
for shape in ${SHAPES:-2x1 3x2}; do
  ranks=${shape%x*} threads=${shape#*x}
  "${mpirun[@]}" -np "$ranks" "$skein" run "$scenario" "$@" --threads "$threads" \
    --out "$work/shared-$shape" --quiet > "$work/shared-$shape.txt"
  grep -q "processes   mpi, $ranks ranks" "$work/shared-$shape.txt" || {
    echo "the $shape run does not say it ran on $ranks ranks:" >&2
    cat "$work/shared-$shape.txt" >&2
    exit 1
  }
  grep -q "^a process   .* agents at the end; sends " "$work/shared-$shape.txt" || {
    echo "the $shape run's summary has no line of each process's share" >&2
    exit 1
  }
  if [[ ${MOVES:-0} == 1 ]] && grep -q "; 0 agent moves between processes" "$work/shared-$shape.txt"; then
    echo "no agent moved between the $ranks ranks of the $shape run" >&2
    exit 1
  fi
  for file in trajectories.csv controls.csv events.csv metrics.csv; do
    [[ -f "$work/alone/$file" ]] || continue
    cmp "$work/alone/$file" "$work/shared-$shape/$file" || {
      echo "$file differs between one process and $ranks ranks x $threads threads" >&2
      exit 1
    }
  done
  echo "$shape: byte-identical ($(grep processes "$work/shared-$shape.txt"))"
done
