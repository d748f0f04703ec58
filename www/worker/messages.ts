/**
 * The messages between the page (`client.ts`) and the Web Worker that owns
 * the wasm game (`worker.ts`): types, and one guard ({@link isHello}).
 *
 * - Once its wasm module is instantiated the worker posts one {@link Hello}
 *   (`{ready: true, inWorker}`), or `{ready: false, error}` if loading failed.
 * - Then the page sends {@link Request}s `{id, op, game?, args}`; the worker answers each
 *   with exactly one {@link Response} `{id, ok: true, result}` or `{id, ok: false, error}`,
 *   in the order the requests came (the worker handles one message at a time).
 * - The worker holds one game at a time. `create` replaces (and frees) the previous one
 *   and returns a new game number; every game request carries the number of the game it
 *   is meant for (`game`), so requests for a replaced game fail instead of acting on the
 *   new one.
 * - A game is the main agent's seat (`create`, `fromRecording`, `forTrial` of a main-role
 *   plan: its replies carry the {@link View}, goal included) or the helper seat (`createSeat`,
 *   `seatFromRecording`, `forTrial` of a helper-role plan: its replies carry the
 *   {@link HelperView}, which has no goal; requests that would tell the goal, such as
 *   `episodeJson`, fail for it, and `recordingJson` until the episode is over).
 * - Every state-changing request (`create`, `choose`, `cancel`, `setAutopilot`, `exchange`)
 *   answers with the fresh {@link View}, so the page redraws from the reply alone.
 *   `create`, `fromRecording`, `exchange` and `stepBack` also carry the helper's belief, the new
 *   entries of its event log and its F1 series (a {@link Snapshot}), so a step needs one
 *   round trip.
 *
 * @module
 */
import type {
  Action,
  ApartmentInfo,
  BeliefView,
  Choice,
  Entity,
  HelperKind,
  HelperEntry,
  OptionSpec,
  HelperOptions,
  LogEntry,
  StepRecord,
  TaskType,
  TaskInfo,
  View,
  HelperView,
  HelperSuggestion,
  MainKind,
  TrialPlan,
  SlotEntry,
  Verdict,
  PlayedStep,
  Goal,
  Guess,
  GuessAt,
  GuessOptions,
  BeliefPoint,
} from "../core/nopa";
import type { WholeRun } from "../core/nopa";
import type { PlannerSamples } from "../core/bench";
import type { Assigned, CheckedProtocol } from "../core/study";

/** Static lists for the selectors. */
export interface Meta {
  apartments: ApartmentInfo[];
  tasks: TaskInfo[];
  helpers: HelperEntry[];
  /** Every helper option with its range (the Rust `OPTIONS`). */
  options: OptionSpec[];
}

/**
 * What the helper thinks, as of a reply: its belief and the entries of its event log the
 * page has not had yet. `logFrom` is the index of `log[0]` in the whole log: 0 means
 * "this is the whole log" (replace), anything else "append these".
 */
/** A reply's view: the main seat's {@link View} or the helper seat's {@link HelperView}. */
export type AnyView = View | HelperView;

export interface Snapshot<V extends AnyView = View> {
  view: V;
  /** `null` for helpers that infer no goal. */
  belief: BeliefView | null;
  log: LogEntry[];
  logFrom: number;
  /** The belief's F1 against the true goal after each step so far (empty for helpers without a belief). */
  f1: number[];
}

/** The reply to `create` and `fromRecording`: the new game's number, its first view and belief. */
export interface Created<V extends AnyView = View> extends Snapshot<V> {
  game: number;
}

/**
 * One input of the visitor's, applied by `exchange` in order before the step: choose an action
 * for the main agent, cancel the queued one (stop walking), or switch watch mode.
 */
export type Input = { kind: "choose"; action: Action } | { kind: "cancel" } | { kind: "autopilot"; on: boolean };

/** How one {@link Input} went: `choose` fails with the reason when the action cannot be done now. */
export type InputResult = { ok: true } | { ok: false; error: string };

/** Arguments of `exchange`: inputs to apply first, then whether to play a step (if anything is queued). */
export interface TickArgs {
  inputs: Input[];
  /** Play one step after applying the inputs (it is played only if the game is busy). */
  step: boolean;
}

/** The reply to `exchange`: with the view, the belief after the step and the new log entries. */
export interface TickResult<V extends AnyView = View> extends Snapshot<V> {
  /** One per input, in order. */
  applied: InputResult[];
  /** The step played, or `null` if none was (not asked, or nothing queued, or the episode is over). */
  record: StepRecord | null;
  /** The helper's decision time at that step, ms (timed games only). */
  helperMs: number | null;
  /** The helper's three most supported predicates after it (`[text, share]`). */
  top3: [string, number][];
}

/** The reply to `stepBack`: the step count now, and the whole log as it was before the undone step. */
export interface SteppedBack<V extends AnyView = View> extends Snapshot<V> {
  step: number;
}

/** What the worker can tell about where it runs (for tests and the status line). */
export interface Diag {
  /** `self instanceof WorkerGlobalScope`. */
  inWorker: boolean;
  /** URLs the worker fetched (its own `performance` resource timeline): includes `nopa_bg.wasm`. */
  resources: { name: string; initiatorType: string }[];
}

/**
 * Every operation: its arguments (a tuple) and its result. Game operations need the game
 * number from {@link Created}; `meta`, `create`, `fromRecording`, `bench*` and `diag` need none.
 */
export interface Ops {
  meta: { args: []; result: Meta };
  /** A task name read as the CLI reads it (Rust's `TaskType::parse`): its id, or `null`. */
  parseTask: { args: [name: string]; result: TaskType | null };
  create: { args: [apartment: number, task: string, seed: number, helper: HelperKind, options?: HelperOptions]; result: Created };
  /** Replays a recording (replacing the current game); fails with the message naming the step that differs. */
  fromRecording: { args: [json: string, upto?: number]; result: Created };
  /** Seats the visitor as the helper beside `main` (replacing the current game). */
  createSeat: { args: [apartment: number, task: string, seed: number, main: MainKind]; result: Created<HelperView> };
  /** Replays a recording of the helper seat into a new seat game; fails naming the step that differs. */
  seatFromRecording: { args: [json: string, upto?: number]; result: Created<HelperView> };
  /** The helper seat's goal in words once its episode is over, else `null`. */
  revealedGoal: { args: []; result: string | null };
  /** A helper seat: what helper policy `kind` (seeded by rollout seed `seed`) would do now; `null` once over. */
  suggestHelper: { args: [kind: HelperKind, seed: number, epsilon?: number]; result: HelperSuggestion | null };
  /** What a guess of the goal may be made of in the game's scene (either seat: it is not the goal). */
  guessOptions: { args: []; result: GuessOptions };
  /** Checks a guess without scoring it; fails naming the predicate. */
  checkGuess: { args: [goal: Goal]; result: null };
  /** The guesses with their F1; fails while the episode goes on. */
  scoreGuesses: { args: [guesses: GuessAt[]]; result: Guess[] };
  /** A helper seat's replay of NOPA's belief at the visitor's choices; fails before the end. */
  beliefReplay: { args: []; result: BeliefPoint[] };
  /** A whole episode played by the one episode loop (no game is replaced). */
  playEpisode: { args: [apartment: number, task: string, seed: number, helper: HelperKind, main: MainKind]; result: WholeRun };
  view: { args: []; result: AnyView };
  /** The visitor's seat's choices at `entity` (the main agent's, or the helper's in a seat game). */
  options: { args: [entity: Entity]; result: Choice[] };
  choose: { args: [action: Action]; result: AnyView };
  cancel: { args: []; result: AnyView };
  setAutopilot: { args: [on: boolean]; result: View };
  exchange: { args: [tick: TickArgs]; result: TickResult<AnyView> };
  episodeJson: { args: []; result: string };
  recordingJson: { args: []; result: string };
  /** Every step played so far (both agents' actions, the hash after); a helper seat's too, it holds no goal. */
  history: { args: []; result: StepRecord[] };
  stepBack: { args: []; result: SteppedBack<AnyView> };
  belief: { args: []; result: BeliefView | null };
  log: { args: [from: number]; result: LogEntry[] };
  f1: { args: []; result: number[] };
  benchNopa: { args: [episodes: number]; result: number[] };
  free: { args: []; result: null };
  benchPlanner: { args: [episodes: number]; result: PlannerSamples };
  benchGpn: { args: [episodes: number, k: number]; result: number[] };
  diag: { args: []; result: Diag };
  /**
   * Starts a study trial in the plan's seat (replacing the current game): a helper-role plan
   * is a helper seat (its replies carry a {@link HelperView}). `steps` (the trial's stored
   * steps) are played on first, every action and hash checked.
   */
  forTrial: { args: [plan: TrialPlan, steps?: PlayedStep[]]; result: Created<AnyView> };
  /** Validates a protocol; fails with "protocol: FIELD: why". */
  checkProtocol: { args: [json: string]; result: CheckedProtocol };
  /** The debrief's completion link for the study link's query (`location.search`), or `null`; fails naming a missing field. */
  completionLink: { args: [json: string, query: string]; result: string | null };
  /** The protocol's collectors the page cannot reach under its CSP. */
  blockedCollectors: { args: [json: string, policy: string, pageOrigin: string]; result: string[] };
  /** The least-filled slot by the counts `entries` at time `nowMs`. */
  nextSlot: { args: [json: string, entries: SlotEntry[], nowMs: number]; result: number };
  /** What a second session may do by the protocol's `repeats`. */
  secondSession: { args: [json: string, others: boolean[]]; result: Verdict };
  /** A participant's sequence; fails if the id is refused. */
  assign: { args: [json: string, id: string, number?: number]; result: Assigned };
  /** A jsPsych trial's parameters as a checked plan; fails with "jsPsychOwah: parameter 'NAME': why". */
  trialPlan: { args: [params: Record<string, unknown>, trialIndex: number]; result: TrialPlan };
  /** What the built-in planner would do next in the worker's current game (simulated participants, tests). */
  suggest: { args: [seed: number]; result: { entity: Entity; choice: Choice } | null };
  /** Rows (JSON text of a `Row[]`) as CSV. */
  rowsCsv: { args: [rowsJson: string]; result: string };
}

/** An operation name. */
export type Op = keyof Ops;

/** A request from the page. `id` is unique per page and echoed in the response. */
export interface Request<K extends Op = Op> {
  id: number;
  op: K;
  /** The game number, for the operations on a game (all but `meta`, `parseTask`, `create`, `fromRecording`, `forTrial`, `checkProtocol`, `completionLink`, `blockedCollectors`, `nextSlot`, `secondSession`, `assign`, `trialPlan`, `suggest`, `rowsCsv`, `benchPlanner`, `benchGpn`, `benchNopa`, `diag`). */
  game?: number;
  args: Ops[K]["args"];
}

/** The worker's answer to the request with the same `id`. */
export type Response<K extends Op = Op> =
  | { id: number; ok: true; result: Ops[K]["result"] }
  | { id: number; ok: false; error: string };

/** The worker's first message, once the wasm module is loaded (or failed to load). */
export type Hello = { ready: true; inWorker: boolean } | { ready: false; error: string };

/** Anything the worker posts. */
export type WorkerMessage = Hello | Response;

/** True for the worker's {@link Hello} (it has `ready` and no `id`). */
export function isHello(m: WorkerMessage): m is Hello {
  return "ready" in m && !("id" in m);
}
