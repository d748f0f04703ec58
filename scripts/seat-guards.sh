#!/usr/bin/env bash
# The helper seat's guards, each removed by hand: every guard that withholds the goal (or what
# derives from it) from the helper seat before the end is replaced by its mutant, the test that
# pins it is run, and the test must fail. A command, not part of `npm test` (each mutant is a
# rebuild of one test binary); docs/testing.md, "The helper seat's guards", has the table and
# the failures of one run. The native guards only; `WASM=1` adds the wasm class's method list
# (a method that gives the episode file added to RawSeat), which rebuilds the wasm tests.
#
#   scripts/seat-guards.sh            # every native guard
#   WASM=1 scripts/seat-guards.sh     # and the wasm class's methods
set -euo pipefail
cd "$(dirname "$0")/.."

# file @@ the guard's code @@ its mutant @@ module of tests/it @@ test name (empty: all of the module)
GUARDS=(
  "src/session/view.rs@@self.finished().then(|| describe(self.scene(), self.goal()))@@Some(describe(self.scene(), self.goal()))@@helper_seat@@the_seat_gives_nothing_of_the_goal_before_the_end_and_all_of_it_after"
  "src/session/seat.rs@@if !self.finished() {@@if false {@@helper_seat@@the_seat_gives_nothing_of_the_goal_before_the_end_and_all_of_it_after"
  "src/session/guess.rs@@self.finished().then(|| self.goal())@@Some(self.goal())@@seat_guess@@"
  "src/session/shadow.rs@@if kind.info().reads_goal {@@if false {@@helper_seat@@a_suggested_helper_answers_from_the_episode_so_far_not_from_the_questions_asked"
  "src/study/trial.rs@@if !s.finished() {@@if false {@@study@@a_trial_row_waits_for_the_end_and_scores_the_seats_guesses"
  "src/study/trial.rs@@let recording = if seat && !over@@let recording = if false@@study@@the_plugins_data_of_a_stopped_seat_trial_hold_nothing_of_the_goal"
  "src/session/seat.rs@@if !s.external_helper() {@@if false {@@helper_seat@@a_seat_is_refused_for_a_policys_episode_and_a_main_nobody_plays"
)

fail=0
for g in "${GUARDS[@]}"; do
  file=${g%%@@*}; rest=${g#*@@}
  code=${rest%%@@*}; rest=${rest#*@@}
  mutant=${rest%%@@*}; rest=${rest#*@@}
  target=${rest%%@@*}; name=${rest#*@@}
  if ! grep -qF -- "$code" "$file"; then
    echo "seat-guards: $file no longer has '$code': update this script" >&2
    exit 2
  fi
  cp "$file" "$file.guard-orig"
  trap 'mv "$file.guard-orig" "$file"' EXIT
  python3 - "$file" "$code" "$mutant" <<'PY'
import sys
p, code, mutant = sys.argv[1:]
s = open(p).read()
open(p, "w").write(s.replace(code, mutant, 1))
PY
  echo "== $file: '$code' -> '$mutant' ($target ${name:-every test})"
  if cargo test -q --test it -- "${target}::${name}" >"target/seat-guard.log" 2>&1 || ! grep -q "panicked at" target/seat-guard.log; then
    echo "   SURVIVED: the guard is not pinned (or the test did not run: target/seat-guard.log)"
    fail=1
  else
    grep -m1 -E "panicked at" -A1 target/seat-guard.log | cut -c1-200 | sed 's/^/   /'
    echo "   caught"
  fi
  mv "$file.guard-orig" "$file"
  trap - EXIT
done

if [ -n "${WASM:-}" ]; then
  file=src/wasm/seat.rs
  cp "$file" "$file.guard-orig"
  trap 'mv "$file.guard-orig" "$file"' EXIT
  python3 - "$file" <<'PY'
import sys
p = sys.argv[1]
s = open(p).read()
s = s.replace('''    /// What the helper seat is shown''', '''    /// A method that would give the seat the episode file, goal included.
    #[wasm_bindgen(js_name = episodeJson)]
    pub fn episode_json(&self) -> String {
        serde_json::to_string(self.inner.session().episode()).unwrap_or_default()
    }

    /// What the helper seat is shown''', 1)
open(p, "w").write(s)
PY
  echo "== $file: an episodeJson method added to RawSeat (wasm)"
  if WASM_BINDGEN_TEST_WEBDRIVER_JSON="$PWD/webdriver.json" CHROMEDRIVER="${CHROMEDRIVER:-/usr/bin/chromedriver}" \
    cargo test --target wasm32-unknown-unknown --test wasm -- the_seat_class_has_only_the_seat_safe_methods >"target/seat-guard.log" 2>&1 || ! grep -q "not judged seat-safe" target/seat-guard.log; then
    echo "   SURVIVED (or the test did not run: target/seat-guard.log)"
    fail=1
  else
    grep -m1 -E "not judged seat-safe" target/seat-guard.log | cut -c1-200 | sed 's/^/   /'
    echo "   caught"
  fi
  mv "$file.guard-orig" "$file"
  trap - EXIT
fi
exit $fail
