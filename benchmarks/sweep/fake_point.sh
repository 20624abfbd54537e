#!/bin/sh
# A stand-in for `filtersynth synth` that solves nothing: it writes a minimal result JSON at once,
# so a sweep run with FILTERSYNTH_SWEEP_CHILD=fake_point.sh measures the scheduler alone (process
# start, row, journal, MPI messages), not the solver.
out=
while [ $# -gt 0 ]; do
  [ "$1" = --json ] && out=$2
  shift
done
printf '{"status": "solved", "message": "fake", "usable": true, "gamma": 1, "objective": 1, "seconds": 0}\n' >"$out"
