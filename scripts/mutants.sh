#!/usr/bin/env bash
# Mutation testing of one source file (scores in docs/testing.md). A command, not
# part of `npm test`: every mutant is a rebuild. The file is built and tested against the
# unit tests, the golden trajectories and the test files of its module only (--cargo-arg
# reaches the build, so only those targets link: about 8-10 s a mutant here instead of
# 20-30 s). A mutant caught by that subset is caught by the whole suite; check a survivor
# against the whole suite with `ALL=1`.
#
#   scripts/mutants.sh src/nopa/help.rs                                   # every mutant
#   scripts/mutants.sh src/nopa/help.rs --shard 1/5 --sharding round-robin  # a sample
#   ALL=1 scripts/mutants.sh src/nopa/help.rs -F 'replace < with <='      # one, whole suite
#
# Extra arguments go to cargo mutants (add --in-place in a scratch worktree to skip the copy).
set -euo pipefail
cd "$(dirname "$0")/.."
f=${1:?usage: scripts/mutants.sh FILE [cargo-mutants args]}
shift
case "$f" in
  src/task/*) tests="tasks rules goalinf help actions recording properties lessons" ;;
  src/world/*) tests="actions rules properties planner recording" ;;
  src/nopa/*) tests="goalinf help no_peeking lessons registry" ;;
  src/rollout.rs) tests="rollout rules metrics determinism recording helper_seat" ;;
  src/session/*) tests="recording helper_seat seat_guess lessons" ;;
  src/agents/*) tests="registry no_peeking planner help goalinf lessons" ;;
  src/eval/*) tests="metrics eval_protocol gpn figures rules study rollout" ;;
  src/study/*) tests="study collect seat_guess" ;;
  *) tests="" ;;
esac
args=()
if [ -z "${ALL:-}" ] && [ -n "$tests" ]; then
  args+=(--cargo-arg=--lib --cargo-arg=--test=conformance)
  for t in $tests; do args+=("--cargo-arg=--test=$t"); done
fi
out=${OUT:-mutants.out.d/$(echo "$f" | tr / _)}
mkdir -p "$out"
exec cargo mutants --timeout 90 -f "$f" -o "$out" "${args[@]}" "$@"
