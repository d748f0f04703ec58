/**
 * The helper seat (`src/wasm/seat.rs`): its operation table. A person plays the helper beside
 * a main agent that plays by itself towards a goal the seat is never told. The wasm class has
 * only the seat-safe methods (Rust decides, `src/session/seat.rs`): the `HelperView`, the
 * helper's menus, Wait (a chosen `noop`), guesses and their choices, and, once the episode is
 * over, the goal in words, the guesses' F1, NOPA's belief beside the person and the recording.
 * Its replies carry no belief and no F1.
 *
 * @module
 */
import { RawSeat } from "./raw";
import { logOf, playedOps, u32, type SeatTable, type Snapshot } from "./played";
import type { BeliefPoint, Goal, Guess, GuessAt, GuessOptions, HelperKind, HelperSuggestion, HelperView, MainKind, Owner, PlayedStep, TaskType, TrialPlan } from "./types";

export const SEAT = {
  starts: {
    /** Samples the episode (the same apartment, task and seed as the main seat's) and seats the visitor as the helper beside `main`. */
    create: (apartment: number, task: TaskType | string, seed: number, main: MainKind = "planner") => RawSeat.create(u32(apartment), task, seed >>> 0, main),
    /** Replays a recording of the helper seat, every hash checked; fails for a recording whose helper was a policy. */
    fromRecording: (json: string, upto?: number) => RawSeat.fromRecording(json, upto === undefined ? undefined : u32(upto)),
    /**
     * A helper-role study trial played by `owner`; `steps` (its stored steps) are played on first,
     * every action and hash checked, the main agent deciding again. A main-role plan fails.
     */
    forTrial: (plan: TrialPlan, owner: Owner, steps?: PlayedStep[]) => RawSeat.forTrial(JSON.stringify(plan), owner.study, owner.participant, owner.session, steps && JSON.stringify(steps)),
  },
  ops: {
    ...playedOps<RawSeat>(),
    /** What the seat sees now: the scene and the main agent's actions; no goal. */
    view: (g: RawSeat) => g.view() as HelperView,
    /** The goal in words once the episode is over (the end card's reveal); `null` while it goes on. */
    revealedGoal: (g: RawSeat) => g.revealedGoal() ?? null,
    /** The episode as a replayable recording, once it is over (fails before: it holds the goal). */
    recordingJson: (g: RawSeat) => g.recordingJson(),
    /**
     * A simulated participant's next choice: what helper policy `kind` (not HP_GT) would do now,
     * seeded as in a rollout with seed `seed`, having watched every step; with `epsilon`, a wait
     * that often (drawn in Rust from the seed and the step). `null` once the episode is over.
     */
    simulatedHelper: (g: RawSeat, kind: HelperKind, seed: number, epsilon = 0) => (g.simulatedHelper(kind, seed >>> 0, epsilon) as HelperSuggestion | undefined) ?? null,
    /** What a guess of the goal may be made of here: the scene's goal classes and containers (never the goal). */
    guessOptions: (g: RawSeat) => g.guessOptions() as GuessOptions,
    /** Checks a guess without scoring it; fails naming the predicate that could not be one of this scene's goals. */
    checkGuess: (g: RawSeat, goal: Goal) => {
      g.checkGuess(JSON.stringify(goal));
      return null;
    },
    /** The guesses given during the episode, each with its F1 against the true goal; fails while the episode goes on. */
    scoreGuesses: (g: RawSeat, guesses: GuessAt[]) => g.scoreGuesses(JSON.stringify(guesses)) as Guess[],
    /** After the end, what NOPA believed and would have done at each step where the visitor chose; fails before. */
    beliefReplay: (g: RawSeat) => g.beliefReplay() as BeliefPoint[],
  },
  snapshot: (g: RawSeat, logFrom: number): Snapshot<HelperView> => ({ view: g.view() as HelperView, belief: null, log: logOf(g, logFrom), logFrom, f1: [] }),
} satisfies SeatTable<RawSeat, HelperView>;
