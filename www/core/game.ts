/**
 * The main agent's seat (`src/wasm/game.rs`): its operation table. The visitor (or, in watch
 * mode, the built-in planner) plays the main agent, a helper policy the helper; its view
 * carries the goal, the helper's belief and the belief's F1 against the goal, and its
 * recording and episode file may be had at any time. The worker runs this table
 * (`www/worker/worker.ts`), the page calls it through `www/worker/client.ts`.
 *
 * @module
 */
import { RawGame } from "./raw";
import { logOf, playedOps, refreshes, u32, type SeatTable, type Snapshot } from "./played";
import type { BeliefView, HelperKind, HelperOptions, Owner, PlayedStep, Suggestion, TaskType, TrialPlan, View } from "./types";

export const GAME = {
  starts: {
    /**
     * Samples an episode (canonical apartment 0–6, task, seed: the same three give the same
     * episode, and with the same helper the same helper behaviour) and starts it with `helper`
     * and overrides of its settings (`{}` keeps the method's own).
     */
    create: (apartment: number, task: TaskType | string, seed: number, helper: HelperKind | string = "none", options: HelperOptions = {}) =>
      RawGame.withOptions(u32(apartment), task, seed >>> 0, helper, JSON.stringify(options)),
    /**
     * Replays an exported recording: the main agent's actions come from it, the helper decides
     * again, and every state hash must match (`upto`: stop after that many steps). Fails naming
     * the first step that differs, or why the JSON is not a recording.
     */
    fromRecording: (json: string, upto?: number) => RawGame.fromRecording(json, upto === undefined ? undefined : u32(upto)),
    /**
     * A main-role study trial played by `owner`; `steps` (its stored steps) are played on first,
     * every action and hash checked. A helper-role plan fails: it is the helper seat's.
     */
    forTrial: (plan: TrialPlan, owner: Owner, steps?: PlayedStep[]) => RawGame.forTrial(JSON.stringify(plan), owner.study, owner.participant, owner.session, steps && JSON.stringify(steps)),
  },
  ops: {
    ...playedOps<RawGame>((g, on) => g.setAutopilot(on)),
    /** Everything to draw, goal included. */
    view: (g: RawGame) => g.view() as View,
    /** The helper's belief (posterior, particles, chosen move), or `null` for helpers that infer no goal. */
    belief: (g: RawGame) => (g.belief() as BeliefView | null) ?? null,
    /** The belief's F1 against the true goal after each step (a teacher's view; empty without a belief). */
    f1: (g: RawGame) => Array.from(g.f1()),
    /**
     * Watch mode on or off. On: the built-in planner plays the main agent and every tick plays
     * a step until the episode ends. Off: the visitor has control again. A queued action is dropped.
     */
    setAutopilot: refreshes((g: RawGame, on: boolean) => {
      g.setAutopilot(on);
      return null;
    }),
    /** What the built-in planner would do next as the main agent (a simulated participant's next move), or `null`. */
    suggest: (g: RawGame, seed: number) => (g.suggest(seed >>> 0) as Suggestion | null) ?? null,
    /** The episode so far as a replayable recording (episode, helper, seed, options, actions, hashes, belief summaries). */
    recordingJson: (g: RawGame) => g.recordingJson(),
    /** The episode file (scene, initial state, goal) as JSON. */
    episodeJson: (g: RawGame) => g.episodeJson(),
  },
  snapshot: (g: RawGame, logFrom: number): Snapshot<View> => ({
    view: g.view() as View,
    belief: (g.belief() as BeliefView | null) ?? null,
    log: logOf(g, logFrom),
    logFrom,
    f1: Array.from(g.f1()),
  }),
} satisfies SeatTable<RawGame, View>;
