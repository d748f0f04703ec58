/**
 * The module Web Worker that owns the wasm game: the page's main thread never plans. It
 * loads the wasm module, posts a {@link Hello} (`{ready: true, inWorker}`), then answers
 * each {@link Request} with one {@link Response}, one message at a time, in order (see
 * `messages.ts`). Started by `client.ts` with
 * `new Worker(new URL("./worker.js", import.meta.url), { type: "module" })`.
 *
 * @module
 */
import {
  Game,
  HelperSeat,
  playEpisode,
  apartments,
  helperOptions,
  helpers,
  initNopa,
  parseTask,
  tasks,
  type HelperKind,
  type Row,
  type HelperView,
  type View,
} from "../core/nopa";
import { benchGpn, benchNopa, benchPlanner } from "../core/bench";
import { assignParticipant, blockedCollectors, checkProtocol, completionLink, nextSlot, rowsCsv, secondSession, trialPlan } from "../core/study";
import { message } from "../core/text";
import type { AnyView, Created, Hello, InputResult, Op, Ops, Request, Response, Snapshot, TickArgs, TickResult } from "./messages";

const scope = self as unknown as DedicatedWorkerGlobalScope;

/** The one game this worker holds (the main seat's, or a helper seat), and its number (0: none yet). */
let game: Game | HelperSeat | null = null;
let gameNo = 0;
/** How many entries of the game's event log the page has had. */
let logSent = 0;

function current(req: Request): Game | HelperSeat {
  if (!game || req.game !== gameNo) throw new Error("this game was freed or replaced by a newer one");
  return game;
}

/** The current game if it is the main agent's seat: what would tell the goal is refused to a helper seat. */
function mainSeat(req: Request): Game {
  const g = current(req);
  if (g instanceof HelperSeat) throw new Error(`${req.op}: not in the helper seat (it is not told the goal, nor NOPA's belief; a recording holds the episode file)`);
  return g;
}

/** The view, with a walk left over at the end of an episode dropped (nothing more will play). */
function freshView(g: Game): View;
function freshView(g: Game | HelperSeat): AnyView;
function freshView(g: Game | HelperSeat): AnyView {
  const v = g.view();
  if (v.finished && v.busy) {
    g.cancel();
    return g.view();
  }
  return v;
}

/**
 * View, belief and the log entries not sent yet (all of them if `whole`: a new game, or a
 * step back, which truncates the log).
 */
function snapshot(g: Game | HelperSeat, whole = false): Snapshot<AnyView> {
  const view = freshView(g);
  const from = whole ? 0 : logSent;
  const log = g.log(from);
  logSent = from + log.length;
  if (g instanceof HelperSeat) return { view, belief: null, log, logFrom: from, f1: [] };
  return { view, belief: g.belief(), log, logFrom: from, f1: Array.from(g.f1()) };
}

/** Makes `g` the worker's game (freeing the previous one). */
function adopt(g: Game): Created;
function adopt(g: HelperSeat): Created<HelperView>;
function adopt(g: Game | HelperSeat): Created<AnyView> {
  game?.free();
  game = g;
  gameNo += 1;
  logSent = 0;
  return { game: gameNo, ...snapshot(g, true) };
}

function tick(g: Game | HelperSeat, { inputs, step }: TickArgs): TickResult<AnyView> {
  const applied: InputResult[] = inputs.map((inp) => {
    try {
      if (inp.kind === "choose") g.choose(inp.action);
      else if (inp.kind === "cancel") g.cancel();
      else if (g instanceof HelperSeat) throw new Error("the helper seat has no watch mode");
      else g.setAutopilot(inp.on);
      return { ok: true };
    } catch (e) {
      return { ok: false, error: message(e) };
    }
  });
  const record = step && g.busy ? g.tick() : null;
  if (g instanceof HelperSeat) return { applied, record, helperMs: null, top3: [], ...snapshot(g) };
  return { applied, record, helperMs: record ? g.helperMs() : null, top3: record ? g.beliefTop3() : [], ...snapshot(g) };
}

type Handlers = { [K in Op]: (req: Request<K>) => Ops[K]["result"] };

const handlers: Handlers = {
  meta: () => ({ apartments: apartments(), tasks: tasks(), helpers: helpers(), options: helperOptions() }),
  parseTask: (req) => parseTask(req.args[0]),
  create: (req) => {
    const [apartment, task, seed, helper, options] = req.args;
    return adopt(Game.withOptions(apartment, task, seed, helper as HelperKind, options ?? {}));
  },
  fromRecording: (req) => adopt(Game.fromRecording(req.args[0], req.args[1])),
  createSeat: (req) => {
    const [apartment, task, seed, main] = req.args;
    return adopt(HelperSeat.create(apartment, task, seed, main));
  },
  seatFromRecording: (req) => adopt(HelperSeat.fromRecording(req.args[0], req.args[1])),
  revealedGoal: (req) => {
    const g = current(req);
    if (!(g instanceof HelperSeat)) throw new Error("revealedGoal: only a helper seat's game reveals its goal at the end");
    return g.revealedGoal();
  },
  suggestHelper: (req) => {
    const g = current(req);
    if (!(g instanceof HelperSeat)) throw new Error("suggestHelper: only a helper seat's game suggests the helper's next choice");
    return g.suggest(...req.args);
  },
  guessOptions: (req) => current(req).guessOptions(),
  checkGuess: (req) => {
    current(req).checkGuess(req.args[0]);
    return null;
  },
  scoreGuesses: (req) => current(req).scoreGuesses(req.args[0]),
  beliefReplay: (req) => {
    const g = current(req);
    if (!(g instanceof HelperSeat)) throw new Error("beliefReplay: only a helper seat's game replays NOPA beside the visitor's choices");
    return g.beliefReplay();
  },
  playEpisode: (req) => playEpisode(...req.args),
  view: (req) => freshView(current(req)),
  options: (req) => current(req).options(req.args[0]),
  choose: (req) => {
    const g = current(req);
    g.choose(req.args[0]);
    return freshView(g);
  },
  cancel: (req) => {
    const g = current(req);
    g.cancel();
    return freshView(g);
  },
  setAutopilot: (req) => {
    const g = mainSeat(req);
    g.setAutopilot(req.args[0]);
    return freshView(g);
  },
  exchange: (req) => tick(current(req), req.args[0]),
  episodeJson: (req) => mainSeat(req).episodeJson(),
  // A seat's recording holds the goal: HelperSeat gives it only once the episode is over.
  recordingJson: (req) => current(req).recordingJson(),
  history: (req) => current(req).history(),
  stepBack: (req) => {
    const g = current(req);
    const step = g.stepBack();
    return { step, ...snapshot(g, true) };
  },
  belief: (req) => mainSeat(req).belief(),
  log: (req) => current(req).log(req.args[0]),
  f1: (req) => Array.from(mainSeat(req).f1()),
  benchNopa: (req) => benchNopa(req.args[0]),
  free: (req) => {
    if (game && req.game === gameNo) {
      game.free();
      game = null;
    }
    return null;
  },
  benchPlanner: (req) => benchPlanner(req.args[0]),
  benchGpn: (req) => benchGpn(req.args[0], req.args[1]),
  forTrial: (req) => {
    const [plan, steps] = req.args;
    return plan.role === "helper" ? adopt(HelperSeat.forTrial(plan, steps)) : adopt(Game.forTrial(plan, steps));
  },
  checkProtocol: (req) => checkProtocol(req.args[0]),
  completionLink: (req) => completionLink(req.args[0], req.args[1]),
  blockedCollectors: (req) => blockedCollectors(req.args[0], req.args[1], req.args[2]),
  nextSlot: (req) => nextSlot(req.args[0], req.args[1], req.args[2]),
  secondSession: (req) => secondSession(req.args[0], req.args[1]),
  assign: (req) => assignParticipant(req.args[0], req.args[1], req.args[2]),
  trialPlan: (req) => trialPlan(req.args[0], req.args[1]),
  suggest: (req) => (game && !(game instanceof HelperSeat) ? game.suggest(req.args[0]) : null),
  rowsCsv: (req) => rowsCsv(JSON.parse(req.args[0]) as Row[]),
  diag: () => ({
    inWorker: inWorker(),
    resources: performance
      .getEntriesByType("resource")
      .map((e) => ({ name: e.name, initiatorType: (e as PerformanceResourceTiming).initiatorType })),
  }),
};

function inWorker(): boolean {
  return typeof WorkerGlobalScope !== "undefined" && self instanceof WorkerGlobalScope;
}

function handle(req: Request): Response {
  const h = handlers[req.op] as ((r: Request) => unknown) | undefined;
  if (!h) return { id: req.id, ok: false, error: `unknown op '${String(req.op)}'` };
  try {
    return { id: req.id, ok: true, result: h(req) } as Response;
  } catch (e) {
    return { id: req.id, ok: false, error: message(e) };
  }
}

// Requests that arrive while the wasm module loads wait here, in order.
const early: Request[] = [];
let loaded = false;

scope.addEventListener("message", (e: MessageEvent<Request>) => {
  if (!loaded) early.push(e.data);
  else scope.postMessage(handle(e.data));
});

// Next to this script (the page's worker.js, or npm/pkg/worker.js beside the glue).
initNopa(new URL("./nopa_bg.wasm", import.meta.url)).then(
  () => {
    loaded = true;
    const hello: Hello = { ready: true, inWorker: inWorker() };
    scope.postMessage(hello);
    for (const r of early.splice(0)) scope.postMessage(handle(r));
  },
  (e: unknown) => {
    const hello: Hello = { ready: false, error: message(e) };
    scope.postMessage(hello);
    // Nothing can be answered properly: fail whatever is waiting and whatever comes.
    loaded = true;
    for (const r of early.splice(0)) scope.postMessage({ id: r.id, ok: false, error: `nopa did not load: ${hello.error}` });
    handlersFailed(hello.error);
  },
);

function handlersFailed(why: string): void {
  for (const k of Object.keys(handlers) as Op[]) {
    (handlers as Record<Op, () => never>)[k] = () => {
      throw new Error(`nopa did not load: ${why}`);
    };
  }
}
