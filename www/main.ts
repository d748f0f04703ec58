// The nopa page: pick an episode (apartment, task, seed, helper — kept in the URL so a
// link reproduces it), click things on the floor plan to choose what "You" do, or switch
// to Watch mode and let the built-in planner play, and watch the steps play. The game
// lives in a Web Worker (worker.ts, through worker-client.ts): the main thread only draws
// the View that comes back with every reply, and never plans. The belief panel (belief.ts)
// shows what the helper infers, from the belief and log that come with the same replies,
// and the F1 chart (f1chart.ts) how close that is to the true goal. The Teach card
// (teach.ts) restarts the episode with other NOPA settings (kept in the URL); "Compare
// with" (compare.ts) runs a second game with another helper in a second worker.
import { BeliefPanel } from "./belief";
import { Compare } from "./compare";
import { ActionMenu } from "./controls";
import { F1Chart } from "./f1chart";
import type { Choice, Entity, HelperId, HelperInfo, StepRecord, TaskId, View } from "./nopa";
import type { Input, Meta, TickResult } from "./protocol";
import { Plan, entityKey, entityOf, openWord, placeWords, roomOfFurniture } from "./render";
import { TeachPanel } from "./teach";
import { NopaWorker, WorkerGame } from "./worker-client";
import { byId } from "./dom";

declare global {
  interface Window {
    /** True once the first episode is drawn (for tests). */
    nopaReady?: boolean;
    /** True once the worker answered from inside a WorkerGlobalScope (for tests). */
    nopaWorker?: boolean;
    /** The worker connection (for tests and `npm run bench:wasm`). */
    nopaClient?: NopaWorker;
  }
}

/** "play": the visitor chooses the main agent's actions; "watch": the built-in planner does. */
type Mode = "play" | "watch";

interface Params {
  apartment: number;
  task: TaskId;
  seed: number;
  helper: HelperId;
}

const DEFAULTS: Params = { apartment: 0, task: "setup_table", seed: 1, helper: "nopa" };

const ui = {
  form: byId<HTMLFormElement>("episode"),
  apartment: byId<HTMLSelectElement>("apartment"),
  task: byId<HTMLSelectElement>("task"),
  seed: byId<HTMLInputElement>("seed"),
  helper: byId<HTMLSelectElement>("helper"),
  planBox: byId<HTMLDivElement>("plan-box"),
  taskTitle: byId<HTMLElement>("task-title"),
  goalText: byId<HTMLElement>("goal-text"),
  goal: byId<HTMLUListElement>("goal"),
  step: byId<HTMLElement>("step"),
  stepMax: byId<HTMLElement>("step-max"),
  failure: byId<HTMLElement>("failure"),
  youHolds: byId<HTMLElement>("you-holds"),
  youLast: byId<HTMLElement>("you-last"),
  helperHolds: byId<HTMLElement>("helper-holds"),
  helperLast: byId<HTMLElement>("helper-last"),
  modePlay: byId<HTMLButtonElement>("mode-play"),
  modeWatch: byId<HTMLButtonElement>("mode-watch"),
  transport: byId<HTMLElement>("transport"),
  watchPlay: byId<HTMLButtonElement>("watch-play"),
  watchPause: byId<HTMLButtonElement>("watch-pause"),
  watchStep: byId<HTMLButtonElement>("watch-step"),
  youWho: byId<HTMLElement>("you-who"),
  engine: byId<HTMLElement>("engine"),
  speed: byId<HTMLInputElement>("speed"),
  speedOut: byId<HTMLOutputElement>("speed-out"),
  stop: byId<HTMLButtonElement>("stop"),
  status: byId<HTMLElement>("status"),
  hash: byId<HTMLElement>("hash"),
  download: byId<HTMLButtonElement>("download"),
  stepBack: byId<HTMLButtonElement>("step-back"),
  exportRec: byId<HTMLButtonElement>("export"),
  importRec: byId<HTMLInputElement>("import"),
  importError: byId<HTMLElement>("import-error"),
  success: byId<HTMLDialogElement>("success"),
  successSteps: byId<HTMLElement>("success-steps"),
  playAgain: byId<HTMLButtonElement>("play-again"),
  nextSeed: byId<HTMLButtonElement>("next-seed"),
  successClose: byId<HTMLButtonElement>("success-close"),
  compareWith: byId<HTMLSelectElement>("compare-with"),
  copyLink: byId<HTMLButtonElement>("copy-link"),
  linkField: byId<HTMLInputElement>("link-field"),
  linkNote: byId<HTMLElement>("link-note"),
};

const svg = document.getElementById("plan") as unknown as SVGSVGElement;
const plan = new Plan(svg);
const menu = new ActionMenu(byId<HTMLElement>("menu"), (c) => choose(c));
const beliefPanel = new BeliefPanel();
const f1Chart = new F1Chart(document.getElementById("f1-chart") as unknown as SVGSVGElement, byId<HTMLElement>("f1-caption"));
const teach = new TeachPanel(() => void start(params, { run: running }));
const compare = new Compare(() => speed);
/** The helper of the side-by-side game ("Compare with"), or null. */
let compareWith: HelperId | null = null;

let nw: NopaWorker | null = null;
let game: WorkerGame | null = null;
let view: View | null = null;
let params: Params = { ...DEFAULTS };
let mode: Mode = "play";
/** Watch mode: the planner plays on by itself (Play pressed, not paused). */
let running = false;
let timer: ReturnType<typeof setTimeout> | null = null;
let speed = 4;
let successShown = false;
let drawnWidth = 0;
let taskIds: TaskId[] = [];
let helperIds: HelperId[] = ["nopa"];
let apartmentCount = 7;
/** Bumped by every start(), so replies for an older episode are dropped. */
let startToken = 0;
/** Bumped by every click that opens a menu, so a slow options reply cannot open a stale menu. */
let menuToken = 0;
let episodeJson: Promise<string> | null = null;

// ---- input queue ---------------------------------------------------------------------
// At most one tick is in flight to the worker. What the visitor does meanwhile (choices,
// Stop, mode switches, Step presses) waits here and goes with the next tick, in order:
// nothing is lost, and the page redraws from the view that comes back.

interface Queued {
  input: Input;
  /** The menu label of a choice, for "Can't …" messages. */
  label?: string;
}

let queue: Queued[] = [];
/** Steps asked for (a choice in Play mode, a Step press, the timer) and not yet sent. */
let stepsWanted = 0;
/** Step back presses not yet sent (each goes alone, before any queued input). */
let backsWanted = 0;
let inFlight = false;
let sentAt = 0;

/** Whether a choice waits in the queue and no Stop came after it. */
function choicePending(): boolean {
  for (let i = queue.length - 1; i >= 0; i--) {
    const k = queue[i].input.kind;
    if (k === "choose") return true;
    if (k === "cancel") return false;
  }
  return false;
}

function submit(q: Queued | null, step: boolean): void {
  if (q) queue.push(q);
  if (step) stepsWanted += 1;
  stopTimer();
  pump();
}

/** Sends what is queued, or (if the world should play on) schedules the next step. */
function pump(): void {
  if (!game || inFlight) return;
  if (backsWanted > 0) {
    void back(game);
    return;
  }
  if (queue.length || stepsWanted > 0) {
    void exchange(game);
    return;
  }
  if (playsOn()) schedule();
}

/** Whether steps should follow each other by themselves: a walk in Play mode, or Play pressed in Watch mode. */
function playsOn(): boolean {
  if (!view || view.finished || !view.busy) return false;
  return mode === "play" ? !view.autopilot : running;
}

function schedule(): void {
  if (timer !== null) return;
  const delay = Math.max(0, 1000 / speed - (performance.now() - sentAt));
  timer = setTimeout(() => {
    timer = null;
    if (playsOn() && stepsWanted === 0) stepsWanted = 1;
    pump();
  }, delay);
}

function stopTimer(): void {
  if (timer !== null) clearTimeout(timer);
  timer = null;
}

async function exchange(g: WorkerGame): Promise<void> {
  const sent = queue.splice(0);
  const step = stepsWanted > 0;
  if (step) stepsWanted -= 1;
  inFlight = true;
  sentAt = performance.now();
  let r: TickResult;
  try {
    r = await g.exchange(
      sent.map((q) => q.input),
      step,
    );
  } catch (e) {
    if (g === game) {
      setStatus(`Error: ${message(e)}`);
      console.error(e);
    }
    return;
  } finally {
    inFlight = false;
  }
  if (g !== game) return pump();
  let refused: string | null = null;
  r.applied.forEach((res, i) => {
    const q = sent[i];
    if (!res.ok && q?.input.kind === "choose") refused = `Can't ${(q.label ?? "do that").toLowerCase()}: ${res.error}.`;
  });
  refresh(r.view);
  renderBelief(g);
  compare.follow(r.view);
  if (refused) setStatus(refused);
  else if (r.record) describeStep(r.record, r.view);
  else if (sent.some((q) => q.input.kind === "cancel") && mode === "play") setStatus("Stopped. What next?");
  if (r.view.finished) {
    running = false;
    stepsWanted = 0;
  }
  renderTransport();
  pump();
}

/** Goes back one step in the worker (it replays the episode from its seed). */
async function back(g: WorkerGame): Promise<void> {
  backsWanted -= 1;
  inFlight = true;
  let step: number;
  try {
    step = (await g.stepBack()).step;
  } catch (e) {
    inFlight = false;
    if (g === game) setStatus(`Could not step back: ${message(e)}`);
    pump();
    return;
  }
  inFlight = false;
  if (g !== game) return pump();
  const v = g.lastView;
  if (!v.success) {
    successShown = false;
    if (ui.success.open) ui.success.close();
  }
  refresh(v);
  renderBelief(g);
  compare.follow(v);
  setStatus(`Stepped back to step ${step}.`);
  renderTransport();
  pump();
}

/** Step back: pauses watch mode and undoes the last step. */
function stepBack(): void {
  if (!game || !view || view.step === 0) return;
  running = false;
  stopTimer();
  // Steps still waiting are dropped; choices already queued go with the next tick.
  stepsWanted = 0;
  backsWanted += 1;
  renderTransport();
  pump();
}

// ---- helpers -------------------------------------------------------------------------

/** The belief panel and the F1 chart, from the game's last reply. */
function renderBelief(g: WorkerGame): void {
  beliefPanel.render(g.lastBelief, g.lastLog);
  f1Chart.render(g.lastF1, g.lastView.step);
}

function setStatus(text: string): void {
  if (ui.status.textContent !== text) ui.status.textContent = text;
}

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

function capital(s: string): string {
  return s ? s[0]!.toUpperCase() + s.slice(1) : s;
}

// ---- URL ---------------------------------------------------------------------------

function readParams(): Params {
  const q = new URLSearchParams(location.search);
  const int = (s: string | null, lo: number, hi: number, dflt: number): number => {
    if (s === null || !/^\d+$/.test(s.trim())) return dflt;
    const n = Number(s);
    return Number.isSafeInteger(n) && n >= lo && n <= hi ? n : dflt;
  };
  const t = q.get("task");
  const h = q.get("helper");
  teach.readUrl(q);
  const c = q.get("compare");
  compareWith = c && (helperIds as string[]).includes(c) ? (c as HelperId) : null;
  return {
    apartment: int(q.get("apartment"), 0, apartmentCount - 1, DEFAULTS.apartment),
    task: t && (taskIds as string[]).includes(t) ? (t as TaskId) : DEFAULTS.task,
    seed: int(q.get("seed"), 0, 0xffffffff, DEFAULTS.seed),
    helper: h && (helperIds as string[]).includes(h) ? (h as HelperId) : DEFAULTS.helper,
  };
}

function readMode(): Mode {
  return new URLSearchParams(location.search).get("mode") === "watch" ? "watch" : "play";
}

function writeUrl(): void {
  const p = params;
  const u = new URL(location.href);
  u.searchParams.set("apartment", String(p.apartment));
  u.searchParams.set("task", p.task);
  u.searchParams.set("seed", String(p.seed));
  u.searchParams.set("helper", p.helper);
  u.searchParams.set("mode", mode);
  teach.writeUrl(u.searchParams);
  if (compareWith) u.searchParams.set("compare", compareWith);
  else u.searchParams.delete("compare");
  history.replaceState(null, "", u);
}

function paramsFromForm(): Params {
  const seed = Math.trunc(Number(ui.seed.value));
  return {
    apartment: Number(ui.apartment.value),
    task: ui.task.value as TaskId,
    seed: Number.isFinite(seed) && seed >= 0 ? Math.min(seed, 0xffffffff) : DEFAULTS.seed,
    helper: (helperIds as string[]).includes(ui.helper.value) ? (ui.helper.value as HelperId) : DEFAULTS.helper,
  };
}

function showParams(p: Params): void {
  ui.apartment.value = String(p.apartment);
  ui.task.value = p.task;
  ui.seed.value = String(p.seed);
  ui.helper.value = p.helper;
}

// ---- episode -----------------------------------------------------------------------

function planSize(): { width: number; height: number } {
  const top = ui.planBox.getBoundingClientRect().top + window.scrollY;
  return {
    width: Math.max(320, ui.planBox.clientWidth),
    height: Math.max(420, window.innerHeight - Math.min(top, 200) - 40),
  };
}

/**
 * Side panel on the right, or (for long, flat apartments) underneath: whichever draws the
 * plan bigger, keeping the task card on screen in the second case.
 */
function chooseLayout(v: View): void {
  const [x0, y0, x1, y1] = v.apartment.bounds;
  const aw = Math.max(1, x1 - x0);
  const ah = Math.max(1, y1 - y0);
  const full = document.documentElement.clientWidth - 40;
  // The panel column is 22rem wide (style.css).
  const side = 22 * (parseFloat(getComputedStyle(document.documentElement).fontSize) || 16);
  const h = window.innerHeight - 110;
  const sSide = Math.min((full - side - 16) / aw, h / ah);
  const sWide = Math.min(full / aw, (h - 230) / ah);
  document.body.classList.toggle("wide", full >= 700 && sWide > sSide * 1.15);
}

/**
 * Starts an episode in the worker (replacing the current one) and draws it. In Watch mode
 * it starts paused, unless `run`.
 */
async function start(p: Params, { run = false } = {}): Promise<void> {
  const token = ++startToken;
  stopTimer();
  menu.close(false);
  if (ui.success.open) ui.success.close();
  successShown = false;
  params = p;
  showParams(p);
  teach.setHelper(p.helper);
  writeUrl();
  // Anything queued was meant for the old episode; replies for it are dropped (game !== g).
  forget();
  if (!nw) return;
  let g: WorkerGame;
  let v: View;
  try {
    g = await WorkerGame.create(nw, p.apartment, p.task, p.seed, p.helper, teach.options());
    v = mode === "watch" ? await g.setAutopilot(true) : g.lastView;
  } catch (e) {
    if (token === startToken) setStatus(`Could not start this episode: ${message(e)}`);
    return;
  }
  if (token !== startToken) return;
  // The second game starts again first, so it follows the new game from step 0.
  void compare.reset(p, compareWith);
  show(g, v);
  if (mode === "watch") {
    setStatus("Watch mode: press Play to let the planner play, or Step for one step.");
    if (run) play();
  } else {
    setStatus("Your turn: click a room, a piece of furniture or an object.");
  }
}

/** Drops the current game on the page's side (queued input, timers, the belief panel). */
function forget(): void {
  queue = [];
  stepsWanted = 0;
  backsWanted = 0;
  running = false;
  game = null;
  episodeJson = null;
  beliefPanel.reset();
  f1Chart.reset();
  renderTransport();
}

/** Makes `g` (with its view `v`) the page's game and draws it. */
function show(g: WorkerGame, v: View): void {
  game = g;
  view = v;
  episodeJson = g.episodeJson();
  episodeJson.catch(() => undefined);
  chooseLayout(v);
  const size = planSize();
  drawnWidth = size.width;
  plan.draw(v, size);
  renderPanel(v);
  renderBelief(g);
  compare.follow(v);
  renderTransport();
}

/**
 * Replays an exported recording in the worker (every state hash is checked there) and
 * makes it the current episode; shows the worker's message in the page if it fails.
 */
async function importRecording(json: string, name: string): Promise<void> {
  if (!nw) return;
  const token = ++startToken;
  stopTimer();
  menu.close(false);
  if (ui.success.open) ui.success.close();
  ui.importError.hidden = true;
  setStatus(`Replaying ${name}…`);
  let g: WorkerGame;
  let v: View;
  try {
    g = await WorkerGame.fromRecording(nw, json);
    v = mode === "watch" ? await g.setAutopilot(true) : g.lastView;
  } catch (e) {
    if (token !== startToken) return;
    ui.importError.textContent = `Could not import ${name}: ${message(e)}`;
    ui.importError.hidden = false;
    setStatus(`Could not import ${name}.`);
    // The current episode goes on as before.
    pump();
    return;
  }
  if (token !== startToken) return;
  forget();
  // The episode's apartment, task and seed go into the selectors and the URL (read from
  // the file as data; the worker has checked it replays).
  const p = recordingParams(json, v);
  if (p) {
    params = p;
    showParams(p);
    teach.adopt(p.helper, recordingOptions(json));
    writeUrl();
  }
  successShown = v.success;
  if (p) void compare.reset(p, compareWith);
  show(g, v);
  setStatus(`Imported ${name}: ${v.step} step${v.step === 1 ? "" : "s"} replayed, every state hash matches.`);
}

/** The helper options a recording ran with (read as data: the worker has checked it replays). */
function recordingOptions(json: string): Record<string, unknown> {
  try {
    const o = (JSON.parse(json) as { options?: unknown }).options;
    return o && typeof o === "object" ? (o as Record<string, unknown>) : {};
  } catch {
    return {};
  }
}

/** The selector values of a recording, if it names a canonical apartment. */
function recordingParams(json: string, v: View): Params | null {
  try {
    const r = JSON.parse(json) as { apartment?: unknown; seed?: unknown };
    const a = r.apartment;
    const seed = r.seed;
    if (typeof a !== "number" || typeof seed !== "number" || !Number.isSafeInteger(seed) || seed < 0 || seed > 0xffffffff) return null;
    if (!(taskIds as string[]).includes(v.task) || !(helperIds as string[]).includes(v.helper)) return null;
    return { apartment: a, task: v.task, seed, helper: v.helper };
  } catch {
    return null;
  }
}

function refresh(v: View): void {
  view = v;
  const focusKey = focusedKey();
  plan.update(v);
  renderPanel(v);
  restoreFocus(focusKey);
}

function describeStep(rec: StepRecord, v: View): void {
  const out = rec.outcomes[0];
  const last = v.agents[0]?.last;
  if (v.success) {
    setStatus(`Task complete in ${v.step} steps.`);
  } else if (v.finished) {
    setStatus(`Out of steps: ${v.max_steps} steps are up.`);
  } else if (v.autopilot) {
    const what = capital(last?.text ?? "wait");
    setStatus("Err" in out ? `Planner: ${what} — failed: ${last?.why ?? out.Err.reason}.` : `Planner: ${what}.`);
  } else if ("Err" in out) {
    setStatus(`Could not ${last?.text ?? "do that"}: ${last?.why ?? out.Err.reason}.`);
  } else if (out.Ok === "arrived") {
    setStatus(`${capital(last?.text ?? "walk")}: arrived. What next?`);
  } else if (out.Ok !== "walking") {
    setStatus(`${capital(last?.text ?? "done")}: done. What next?`);
  }
}

function choose(c: Choice): void {
  if (!game) return;
  if (mode === "watch") {
    setStatus("Watch mode is on: switch to Play to choose what you do.");
    return;
  }
  setStatus(inFlight ? `${c.label} (queued)…` : `${c.label}…`);
  submit({ input: { kind: "choose", action: c.action }, label: c.label }, true);
  // A walk can be stopped before its first step has come back (the Stop goes with the next tick).
  ui.stop.disabled = false;
}

/** Play mode: cancels the walk in progress (or the choice still on its way to the worker). */
function stop(): void {
  if (!game || mode === "watch") return;
  submit({ input: { kind: "cancel" } }, false);
}

// ---- modes ---------------------------------------------------------------------------

/** Switches between Play (the visitor) and Watch (the planner plays the main agent); the episode goes on. */
function setMode(m: Mode): void {
  if (m === mode) return;
  mode = m;
  running = false;
  stepsWanted = 0;
  stopTimer();
  writeUrl();
  menu.close(false);
  renderMode();
  if (!game) return;
  submit({ input: { kind: "autopilot", on: m === "watch" } }, false);
  if (view?.finished) return;
  setStatus(
    m === "watch"
      ? "Watch mode: press Play to let the planner play, or Step for one step."
      : "Your turn: click a room, a piece of furniture or an object.",
  );
}

/** Watch mode: the planner plays on, one step per tick at the chosen speed. */
function play(): void {
  if (mode !== "watch" || !game || view?.finished) return;
  running = true;
  renderTransport();
  setStatus("The planner is playing…");
  submit(null, true);
}

function pause(): void {
  if (!running) return;
  running = false;
  stopTimer();
  renderTransport();
  if (!view?.finished) setStatus("Paused. Play goes on, Step plays one step.");
}

function stepOnce(): void {
  if (mode !== "watch" || !game || view?.finished) return;
  running = false;
  renderTransport();
  submit(null, true);
}

function renderMode(): void {
  const watch = mode === "watch";
  ui.modePlay.setAttribute("aria-pressed", String(!watch));
  ui.modeWatch.setAttribute("aria-pressed", String(watch));
  ui.transport.hidden = !watch;
  ui.stop.hidden = watch;
  document.body.classList.toggle("watching", watch);
  ui.youWho.textContent = watch ? "the main agent: the planner plays it (watch mode)" : "the main agent: you choose its actions";
  ui.playAgain.textContent = watch ? "Watch again" : "Play again";
  renderTransport();
}

function renderTransport(): void {
  const over = !game || !!view?.finished;
  ui.watchPlay.disabled = over || running;
  ui.watchPause.disabled = !running;
  ui.watchStep.disabled = over;
  ui.transport.dataset.running = String(running);
  ui.stepBack.disabled = !game || !view || view.step === 0;
  ui.exportRec.disabled = !game;
}

// ---- focus -------------------------------------------------------------------------

function focusedKey(): string | null {
  const hit = entityOf(document.activeElement);
  return hit ? entityKey(hit.entity) : null;
}

function findEntity(key: string): HTMLElement | SVGElement | null {
  const [kind, id] = key.split(":");
  return (
    plan.find(key) ??
    document.querySelector<HTMLElement>(`.side [data-kind="${kind}"][data-id="${id}"]`)
  );
}

/** After a redraw, puts focus back on the same entity if it was lost. */
function restoreFocus(key: string | null): void {
  if (!key || menu.isOpen || ui.success.open) return;
  const a = document.activeElement;
  if (a && a !== document.body && a.isConnected) return;
  findEntity(key)?.focus({ preventScroll: true });
}

// ---- menu --------------------------------------------------------------------------

async function openMenu(entity: Entity, anchor: DOMRect): Promise<void> {
  const g = game;
  if (!g || !view) return;
  const token = ++menuToken;
  const v = view;
  const key = entityKey(entity);
  let title = "";
  let detail = "";
  let empty = "Nothing you can do with it right now.";
  const me = v.agents[0];
  if (entity.kind === "room") {
    const r = v.apartment.rooms[entity.id];
    title = capital(r?.label ?? "room");
    detail = me?.room === entity.id ? "You are in this room." : "";
  } else if (entity.kind === "furniture") {
    const f = v.apartment.furniture[entity.id];
    if (!f) return;
    const st = openWord(f);
    title = capital(f.label) + (st ? ` (${st})` : "");
    const room = roomOfFurniture(v, f);
    detail = me?.near === f.id ? "You are standing at it." : room ? `In the ${room.label}.` : "";
  } else {
    const o = v.objects[entity.id];
    if (!o) return;
    title = capital(o.label);
    detail = capital(placeWords(v, o)) + ".";
    if ("in" in o.place) {
      const f = v.apartment.furniture[o.place.in];
      if (f?.openable && !f.open) empty = `It is inside the closed ${f.label}: walk there and open it first.`;
    } else if ("held" in o.place && o.place.held[0] === "main") {
      empty = "Walk to a piece of furniture to put it there.";
    } else if ("held" in o.place) {
      empty = "The helper is holding it.";
    }
  }
  let choices: Choice[] = [];
  let extra: { label: string; run: () => void }[] = [];
  if (mode === "watch") {
    empty = "Watch mode is on: the planner plays You. Switch to Play mode to take over.";
    extra = [{ label: "Switch to Play mode", run: () => setMode("play") }];
  } else if (v.finished) {
    empty = v.success ? "The task is done." : "The episode is over (out of steps).";
  } else {
    try {
      choices = await g.options(entity);
    } catch (e) {
      if (g === game) setStatus(`Error: ${message(e)}`);
      return;
    }
    // Another click, a new episode or a mode switch came first: this menu is stale.
    if (token !== menuToken || g !== game || mode !== "play") return;
    if (view?.finished) {
      choices = [];
      empty = view.success ? "The task is done." : "The episode is over (out of steps).";
    }
    if (!ui.stop.disabled) extra = [{ label: "Stop walking", run: () => stop() }];
  }
  menu.open({
    title,
    detail,
    choices,
    empty,
    extra,
    anchor,
    restoreFocus: () => findEntity(key)?.focus({ preventScroll: true }),
  });
}

// ---- side panel --------------------------------------------------------------------

let goalSig = "";

function renderPanel(v: View): void {
  ui.step.textContent = `Step ${v.step}`;
  ui.stepMax.textContent = `of ${v.max_steps}`;
  ui.taskTitle.textContent = v.task_title;
  if (ui.goalText.textContent !== v.goal_text) ui.goalText.textContent = v.goal_text;
  const sig = JSON.stringify(v.goal);
  if (sig !== goalSig) {
    goalSig = sig;
    ui.goal.replaceChildren(
      ...v.goal.map((g) => {
        const li = document.createElement("li");
        const done = g.have >= g.need;
        li.className = done ? "done" : "";
        li.dataset.have = String(g.have);
        li.dataset.need = String(g.need);
        li.dataset.text = g.text;
        const mark = document.createElement("span");
        mark.className = "mark";
        mark.setAttribute("aria-hidden", "true");
        mark.textContent = done ? "✓" : "";
        const count = document.createElement("span");
        count.className = "count";
        count.textContent = `${g.have}/${g.need}`;
        const text = document.createElement("span");
        text.className = "what";
        text.textContent = g.text;
        li.append(mark, count, " ", text);
        li.setAttribute("aria-label", `${g.text}: ${g.have} of ${g.need}${done ? ", done" : ""}`);
        return li;
      }),
    );
  }
  const [me, helper] = v.agents;
  renderHands(ui.youHolds, v, me?.hands ?? [null, null], true);
  renderHands(ui.helperHolds, v, helper?.hands ?? [null, null], false);
  renderLast(ui.youLast, me?.last ?? null);
  renderLast(ui.helperLast, helper?.last ?? null);
  // A choice still waiting in the queue (sent with the next tick) can be stopped too: an
  // older reply that comes back meanwhile must not disable Stop under it.
  ui.stop.disabled = v.autopilot || !(v.busy || choicePending());
  ui.hash.textContent = v.hash;
  svg.dataset.helper = v.helper;
  svg.dataset.autopilot = String(v.autopilot);
  svg.dataset.busy = String(v.busy);
  ui.failure.hidden = !(v.finished && !v.success);
  if (v.success && !successShown) {
    successShown = true;
    running = false;
    ui.successSteps.textContent = `${v.step} step${v.step === 1 ? "" : "s"}`;
    menu.close(false);
    ui.success.showModal();
  }
}

function renderHands(box: HTMLElement, v: View, hands: (number | null)[], mine: boolean): void {
  const held = hands.filter((h): h is number => h !== null);
  const sig = held.join(",");
  if (box.dataset.sig === sig && box.childNodes.length) return;
  box.dataset.sig = sig;
  if (!held.length) {
    box.replaceChildren("nothing");
    return;
  }
  box.replaceChildren(
    ...held.map((id) => {
      const label = v.objects[id]?.label ?? `object ${id}`;
      if (!mine) {
        const s = document.createElement("span");
        s.className = "held";
        s.textContent = label;
        return s;
      }
      const b = document.createElement("button");
      b.type = "button";
      b.className = "held";
      b.dataset.kind = "object";
      b.dataset.id = String(id);
      b.dataset.label = label;
      b.textContent = label;
      b.setAttribute("aria-label", `${label}, held by you`);
      return b;
    }),
  );
}

function renderLast(box: HTMLElement, last: View["agents"][number]["last"]): void {
  if (!last) {
    box.textContent = "—";
    box.className = "last";
    return;
  }
  box.className = last.ok ? "last ok" : "last fail";
  box.textContent = last.ok ? capital(last.text) : `${capital(last.text)} — failed: ${last.why ?? "?"}`;
}

// ---- wiring ------------------------------------------------------------------------

function wire(): void {
  svg.addEventListener("click", (e) => {
    const hit = entityOf(e.target as Element);
    if (!hit) return;
    const isEnt = hit.el.classList.contains("ent");
    const anchor = isEnt ? hit.el.getBoundingClientRect() : new DOMRect(e.clientX, e.clientY, 0, 0);
    void openMenu(hit.entity, anchor);
  });
  svg.addEventListener("keydown", (e) => {
    if (e.key !== "Enter" && e.key !== " ") return;
    const hit = entityOf(e.target as Element);
    if (!hit) return;
    e.preventDefault();
    void openMenu(hit.entity, hit.el.getBoundingClientRect());
  });
  // Hovering or focusing a label (or chip) highlights its piece of furniture on the plan.
  const highlight = (e: Event) => {
    const hit = entityOf(e.target as Element);
    let fid: number | null = null;
    if (hit?.entity.kind === "furniture") fid = hit.entity.id;
    else if (hit?.entity.kind === "object") {
      const f = (hit.el as HTMLElement | SVGElement).dataset.furniture;
      fid = f === undefined ? null : Number(f);
    }
    plan.highlight(fid);
  };
  svg.addEventListener("pointerover", highlight);
  svg.addEventListener("focusin", highlight);
  svg.addEventListener("pointerleave", () => plan.highlight(null));
  svg.addEventListener("focusout", () => plan.highlight(null));
  ui.youHolds.addEventListener("click", (e) => {
    const hit = entityOf(e.target as Element);
    if (hit) void openMenu(hit.entity, hit.el.getBoundingClientRect());
  });
  const restart = () => void start(paramsFromForm());
  ui.form.addEventListener("submit", (e) => {
    e.preventDefault();
    restart();
  });
  ui.apartment.addEventListener("change", restart);
  ui.task.addEventListener("change", restart);
  ui.seed.addEventListener("change", restart);
  ui.helper.addEventListener("change", restart);
  const setSpeed = () => {
    speed = Math.max(1, Math.min(20, Number(ui.speed.value) || 4));
    ui.speedOut.textContent = `${speed} step${speed === 1 ? "" : "s"}/s`;
    plan.stepMs = Math.min(400, 1000 / speed);
  };
  ui.speed.addEventListener("input", setSpeed);
  setSpeed();
  ui.stop.addEventListener("click", () => stop());
  ui.modePlay.addEventListener("click", () => setMode("play"));
  ui.modeWatch.addEventListener("click", () => setMode("watch"));
  ui.watchPlay.addEventListener("click", () => play());
  ui.watchPause.addEventListener("click", () => pause());
  ui.watchStep.addEventListener("click", () => stepOnce());
  ui.playAgain.addEventListener("click", () => void start(params, { run: mode === "watch" }));
  ui.nextSeed.addEventListener("click", () => void start({ ...params, seed: (params.seed + 1) >>> 0 }, { run: mode === "watch" }));
  ui.successClose.addEventListener("click", () => ui.success.close());
  document
    .querySelectorAll<HTMLButtonElement>("[data-action=restart]")
    .forEach((b) => b.addEventListener("click", () => void start(params)));
  ui.stepBack.addEventListener("click", () => stepBack());
  ui.compareWith.addEventListener("change", () => {
    const c = ui.compareWith.value;
    compareWith = (helperIds as string[]).includes(c) ? (c as HelperId) : null;
    writeUrl();
    if (!game) return;
    void compare.reset(params, compareWith);
    if (view) compare.follow(view);
  });
  ui.copyLink.addEventListener("click", () => void copyLink());
  ui.exportRec.addEventListener("click", async () => {
    const g = game;
    if (!g) return;
    let json: string;
    try {
      json = await g.recordingJson();
    } catch (e) {
      setStatus(`Could not export the episode: ${message(e)}`);
      return;
    }
    const step = g.lastView.step;
    saveFile(json, `nopa-apartment${params.apartment}-${params.task}-seed${params.seed}-${params.helper}-step${step}.json`);
    setStatus(`Exported the episode (${step} step${step === 1 ? "" : "s"}).`);
  });
  ui.importRec.addEventListener("change", async () => {
    const f = ui.importRec.files?.[0];
    if (!f) return;
    let text: string;
    try {
      text = await f.text();
    } catch (e) {
      ui.importError.textContent = `Could not read ${f.name}: ${message(e)}`;
      ui.importError.hidden = false;
      return;
    } finally {
      ui.importRec.value = "";
    }
    await importRecording(text, f.name);
  });
  ui.download.addEventListener("click", async () => {
    if (!episodeJson) return;
    let json: string;
    try {
      json = await episodeJson;
    } catch (e) {
      setStatus(`Could not download the episode: ${message(e)}`);
      return;
    }
    saveFile(json, `nopa-apartment${params.apartment}-${params.task}-seed${params.seed}.json`);
  });
  let resizeTimer: ReturnType<typeof setTimeout> | null = null;
  window.addEventListener("resize", () => {
    if (resizeTimer) clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      if (!view) return;
      chooseLayout(view);
      const size = planSize();
      if (Math.abs(size.width - drawnWidth) < 24) return;
      const key = focusedKey();
      drawnWidth = size.width;
      plan.draw(view, size);
      restoreFocus(key);
    }, 200);
  });
}

/** Copies the page's URL (the episode and its settings); without clipboard access, shows it selected. */
async function copyLink(): Promise<void> {
  writeUrl();
  const href = location.href;
  ui.linkField.value = href;
  try {
    if (!navigator.clipboard) throw new Error("no clipboard");
    await navigator.clipboard.writeText(href);
    ui.linkField.hidden = true;
    ui.linkNote.textContent = "Link copied.";
  } catch {
    ui.linkField.hidden = false;
    ui.linkField.focus();
    ui.linkField.select();
    let copied = false;
    try {
      copied = document.execCommand("copy");
    } catch {
      copied = false;
    }
    ui.linkNote.textContent = copied ? "Link copied." : "Press Ctrl+C (⌘C) to copy the selected link.";
  }
}

/** Offers `json` as a download named `name`. */
function saveFile(json: string, name: string): void {
  const blob = new Blob([json], { type: "application/json" });
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

function fillSelectors(meta: Meta): void {
  const apts = meta.apartments;
  apartmentCount = apts.length;
  ui.apartment.replaceChildren(
    ...apts.map((a) => new Option(`${a.id} (${a.split === "test" ? "test" : "train"})`, String(a.id))),
  );
  taskIds = meta.tasks.map((t) => t.id);
  ui.task.replaceChildren(...meta.tasks.map((t) => new Option(t.title, t.id)));
  const hs: HelperInfo[] = meta.helpers;
  helperIds = hs.map((h) => h.id);
  ui.helper.replaceChildren(...hs.map((h) => new Option(h.title, h.id)));
  ui.compareWith.replaceChildren(new Option("— (no comparison)", ""), ...hs.map((h) => new Option(h.title, h.id)));
  compare.setTitles(hs);
}

async function main(): Promise<void> {
  setStatus("Loading…");
  nw = NopaWorker.start();
  window.nopaClient = nw;
  const info = await nw.ready;
  window.nopaWorker = info.inWorker;
  document.body.dataset.engine = info.inWorker ? "worker" : "other";
  ui.engine.textContent = info.inWorker ? "the game runs in a Web Worker" : "the game runs off the page";
  fillSelectors(await nw.meta());
  wire();
  mode = readMode();
  renderMode();
  const first = readParams();
  ui.compareWith.value = compareWith ?? "";
  await start(first);
  window.nopaReady = true;
  document.body.classList.add("ready");
}

main().catch((e: unknown) => {
  setStatus(`Could not load nopa: ${message(e)}`);
  console.error(e);
});
