#!/usr/bin/env bash
# Mutation testing of one source file (scores in docs/testing.md). A command, not
# part of `npm test`: every mutant is a rebuild. The file is built and tested against the
# unit tests, the golden trajectories and the test modules of its module only (the library
# and tests/it, filtered by module: about 8-10 s a mutant here instead of 20-30 s). A mutant
# caught by that subset is caught by the whole suite; check a survivor against the whole
# suite with `ALL=1`.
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
# The modules of tests/it/ (and of the library's own unit tests) each source module is tried
# against: test-name filters, so the one integration binary runs those modules' tests only.
case "$f" in
  src/task/*) tests="task:: tasks:: rules:: goalinf:: help:: actions:: recording:: properties:: lessons::" ;;
  src/world/*) tests="world:: actions:: rules:: properties:: planner:: recording::" ;;
  src/nopa/*) tests="nopa:: goalinf:: help:: no_peeking:: lessons:: registry::" ;;
  src/rollout.rs) tests="rollout:: rules:: metrics:: determinism:: recording:: helper_seat::" ;;
  src/session/*) tests="session:: recording:: helper_seat:: seat_guess:: lessons::" ;;
  src/agents/*) tests="agents:: registry:: no_peeking:: planner:: help:: goalinf:: lessons::" ;;
  src/eval/*) tests="eval:: metrics:: eval_protocol:: gpn:: figures:: rules:: study:: rollout::" ;;
  src/study/*) tests="study:: collect:: seat_guess::" ;;
  *) tests="" ;;
esac
args=()
if [ -z "${ALL:-}" ] && [ -n "$tests" ]; then
  args+=(--cargo-arg=--lib --cargo-arg=--test=it --cargo-test-arg=-- --cargo-test-arg=conformance::)
  for t in $tests; do args+=("--cargo-test-arg=$t"); done
fi
out=${OUT:-mutants.out.d/$(echo "$f" | tr / _)}
mkdir -p "$out"
exec cargo mutants --timeout 90 -f "$f" -o "$out" "${args[@]}" "$@"
