// The nopa page's wiring: pick an episode (kept in the URL so a link reproduces it:
// url-state.ts), click things on the floor plan (plan/plan.ts) to choose what "You" do in the
// action menu (plan/menu.ts), or switch to Watch mode and let the built-in planner play.
// The game lives in a Web Worker (worker/client.ts), driven by a GameDriver (driver.ts):
// the main thread only draws the View of every reply (plan/panel.ts, plan/belief.ts, plan/f1chart.ts)
// and never plans. The Teach card (teach.ts) restarts the episode with other NOPA
// settings; "Compare with" (compare.ts) runs a second game in a second worker.
import { mountBelief } from "../plan/belief";
import { Compare } from "./compare";
import { ActionMenu, menuHeading } from "../plan/menu";
import { byId } from "../core/dom";
import { GameDriver, type DriverHooks } from "./driver";
import { EpisodeForm, helperTitle } from "./episode-form";
import { F1Chart } from "../plan/f1chart";
import { chooseLayout, planSize } from "../plan/layout";
import { ModeControls } from "./mode-controls";
import type { Choice, Entity, HelperKind, View } from "../core/types";
import { SidePanel, stepMessage } from "../plan/panel";
import { SuccessDialog } from "./success";
import { findEntity, focusedKey, restoreFocus, wireEntityButtons, wirePlan } from "../plan/input";
import { entityKey } from "../plan/entity";
import { goalKeys } from "../plan/goal-keys";
import { wireHowto } from "./howto";
import { Plan } from "../plan/plan";
import { copyLink, externalHelper, recordingOptions, recordingParams, wireFiles } from "./share";
import { TeachPanel } from "./teach";
import { InversePlanningCard } from "./ip-card";
import { message, steps } from "../core/text";
import { DEFAULTS, readUrlState, writeUrlState, type Catalog, type Mode, type Params, type Role } from "./url-state";
import { Seat } from "./seat";
import { HELPER_NAMES, SEAT_NAMES } from "../plan/words";
import type { HelperView } from "../core/types";
import { NopaWorker, type MainGame } from "../worker/client";
import { registerOffline } from "../offline/register";
import { readPositionFragment, type Position } from "../core/position";
import { currentFragment, replayPosition } from "./resume";

declare global {
  interface Window {
    /** True once the first episode is drawn (for tests). */
    nopaReady?: boolean;
    /** True once the worker answered from inside a WorkerGlobalScope (for tests). */
    nopaWorker?: boolean;
    /** The worker connection (for tests and `npm run bench:wasm`). */
    nopaClient?: NopaWorker;
    /** How many replies of the worker the game's driver has drawn, steps and step backs alike (for tests and tools). */
    nopaReplies?: number;
  }
}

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
  wait: byId<HTMLButtonElement>("wait"),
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
  nowLast: byId<HTMLElement>("now-last"),
  notice: byId<HTMLElement>("notice"),
  howto: byId<HTMLElement>("howto"),
  roleMain: byId<HTMLButtonElement>("role-main"),
  roleHelper: byId<HTMLButtonElement>("role-helper"),
  seatHolds: byId<HTMLElement>("seat-holds"),
};

const svg = document.getElementById("plan") as unknown as SVGSVGElement;
const plan = new Plan(svg);
const menu = new ActionMenu(byId<HTMLElement>("menu"), (c) => (role === "helper" ? seat.choose(c) : choose(c)));
const panel = new SidePanel(ui);
const form = new EpisodeForm(ui);
const controls = new ModeControls(ui);
const success = new SuccessDialog(ui);
const beliefPanel = mountBelief(byId<HTMLElement>("belief"));
const f1Chart = new F1Chart(document.getElementById("f1-chart") as unknown as SVGSVGElement, byId<HTMLElement>("f1-caption"));
const teach = new TeachPanel(() => void start(params, { run: driver?.running ?? false }));
/** The worker script, next to this page's bundle. */
const WORKER_URL = new URL("./worker.js", import.meta.url);
const compare = new Compare(() => speed, WORKER_URL);
const seat = new Seat(
  {
    card: byId<HTMLElement>("seat-card"),
    partnerNow: byId<HTMLElement>("partner-now"),
    partnerLog: byId<HTMLOListElement>("partner-log"),
    end: byId<HTMLElement>("seat-end"),
    score: byId<HTMLElement>("seat-score"),
    goal: byId<HTMLElement>("seat-goal"),
    guess: byId<HTMLElement>("seat-guess"),
    chart: document.getElementById("seat-f1-chart") as unknown as SVGSVGElement,
    chartCaption: byId<HTMLElement>("seat-f1-caption"),
    guesses: byId<HTMLOListElement>("seat-guesses"),
    replay: {
      box: byId<HTMLElement>("seat-replay"),
      prev: byId<HTMLButtonElement>("replay-prev"),
      next: byId<HTMLButtonElement>("replay-next"),
      where: byId<HTMLElement>("replay-where"),
      you: byId<HTMLElement>("replay-you"),
      nopa: byId<HTMLElement>("replay-nopa"),
      hyps: byId<HTMLOListElement>("replay-hyps"),
      f1: byId<HTMLElement>("replay-f1"),
    },
  },
  { draw: (v, fresh) => drawSeat(v, fresh), status: (t) => setStatus(t), controls: () => renderTransport(), speed: () => speed },
  WORKER_URL,
);
/** The helper seat's last view (role=helper), or null. */
let seatView: HelperView | null = null;
// The Teach card's inverse-planning note: measures the episode shown (NOPA's if its helper has no inverse planning).
new InversePlanningCard(
  WORKER_URL,
  () => ({ ...params, helper: teach.takesOption("inverse_planning") ? params.helper : "nopa" }),
  () => (teach.takesOption("inverse_planning") ? teach.options() : {}),
  (ep) => {
    teach.clear();
    return start({ ...params, ...ep });
  },
);
/** The helper of the side-by-side game ("Compare with"), or null. */
let compareWith: HelperKind | null = null;

let nw: NopaWorker | null = null;
/** The current game's driver; null while an episode starts. */
let driver: GameDriver | null = null;
let view: View | null = null;
let params: Params = { ...DEFAULTS };
let mode: Mode = "play";
/** The visitor's seat: the main agent (the usual game) or the helper ({@link Seat}). */
let role: Role = "main";
let speed = 4;
let drawnWidth = 0;
let catalog: Catalog = { apartmentCount: 7, tasks: [], helpers: ["nopa"] };
/** Bumped by every start(), so replies for an older episode are dropped. */
let startToken = 0;
/** Bumped by every click that opens a menu, so a slow options reply cannot open a stale menu. */
let menuToken = 0;
let episodeJson: Promise<string> | null = null;
/** The position the link opened with (`#at=…`), replayed by the first start only. */
let linkPosition: Position | null = null;

const hooks: DriverHooks = {
  mode: () => mode,
  speed: () => speed,
  onView: (v, back) => {
    window.nopaReplies = (window.nopaReplies ?? 0) + 1;
    if (back && !v.success) success.reset();
    refresh(v);
  },
  onBelief: (g) => {
    renderBelief(g);
    compare.follow(g.lastView);
  },
  onRecord: (rec, v) => {
    const text = stepMessage(rec, v);
    if (text !== null) setStatus(text);
  },
  onStatus: setStatus,
  onControls: renderTransport,
};

/** The belief panel and the F1 chart, from the game's last reply. */
function renderBelief(g: MainGame): void {
  beliefPanel.render(g.lastBelief, g.lastLog);
  f1Chart.render(g.lastF1, g.lastView.step);
}

/**
 * The notice under the header: each bad link or form value on its own short line, under
 * what it was about, with a button to dismiss it (on a phone it must not fill the screen).
 * No groups: no notice.
 */
function showNotice(groups: [string, string[]][]): void {
  const shown = groups.filter(([, items]) => items.length > 0);
  const close = document.createElement("button");
  close.type = "button";
  close.className = "notice-close";
  close.setAttribute("aria-label", "Dismiss this notice");
  close.textContent = "×";
  close.onclick = () => (ui.notice.hidden = true);
  ui.notice.replaceChildren(
    close,
    ...shown.flatMap(([head, items]) => {
      const h = document.createElement("p");
      h.textContent = `${head}:`;
      const ul = document.createElement("ul");
      ul.append(...items.map((t) => Object.assign(document.createElement("li"), { textContent: t })));
      return [h, ul];
    }),
  );
  ui.notice.hidden = shown.length === 0;
}


/** Draws the plan again at the size its box has now (the layout around it changed). */
/** The view the plan draws now: the seat's in the helper seat (never the main seat's, which has the goal). */
function planView(): View | HelperView | null {
  return role === "helper" ? seatView : view;
}

function redrawPlan(): void {
  const v = planView();
  if (!v) return;
  chooseLayout(v, ui.planBox);
  const size = planSize(ui.planBox);
  const key = focusedKey();
  drawnWidth = size.width;
  plan.draw(v, size);
  keepFocus(key);
}

function setStatus(text: string): void {
  if (ui.status.textContent !== text) ui.status.textContent = text;
}

// ---- URL ---------------------------------------------------------------------------

function writeUrl(): void {
  const u = new URL(location.href);
  // The position (#at=…) is the link's until the episode starts; Copy link writes the one of now.
  u.hash = "";
  writeUrlState(u.searchParams, { params, mode, compare: compareWith, role });
  teach.writeUrl(u.searchParams);
  history.replaceState(null, "", u);
}

// ---- episode -----------------------------------------------------------------------

/**
 * Starts an episode in the worker (replacing the current one) and draws it. In Watch mode
 * it starts paused, unless `run`. `notices` (about the link) and `formNotices` (about the
 * form's values) go into the status line and the notice under the header.
 */
async function start(p: Params, { run = false, notices = [] as string[], formNotices = [] as string[] } = {}): Promise<void> {
  const token = ++startToken;
  menu.close(false);
  success.reset();
  params = p;
  form.show(p);
  teach.setHelper(p.helper);
  writeUrl();
  // Anything queued was meant for the old episode; its driver drops the replies.
  forget();
  if (!nw) return;
  if (role === "helper") {
    await startSeat(nw, p, token, notices, formNotices);
    return;
  }
  let g: MainGame;
  let v: View;
  try {
    g = await nw.main.create(p.apartment, p.task, p.seed, p.helper, teach.options());
    const pos = linkPosition;
    linkPosition = null;
    if (pos) {
      setStatus(`Replaying the link's ${steps(pos.actions.length)}…`);
      const why = await replayPosition(g, pos);
      document.body.dataset.position = why ? "failed" : "replayed";
      if (why) {
        notices = [...notices, positionNotice(why)];
        g = await nw.main.create(p.apartment, p.task, p.seed, p.helper, teach.options());
      }
    }
    v = mode === "watch" ? (await g.setAutopilot(true)).view : g.lastView;
  } catch (e) {
    if (token === startToken) setStatus(`Could not start this episode: ${message(e)}`);
    return;
  }
  if (token !== startToken) return;
  // The second game starts again first, so it follows the new game from step 0.
  void compare.reset(p, compareWith);
  const d = show(g, v);
  if (mode === "watch") {
    setStatus("Watch mode: press Play to let the planner play, or Step for one step.");
    if (run) d.play();
  } else {
    setStatus("Your turn: click a room, a piece of furniture or an object.");
  }
  startNotices(notices, formNotices);
}

/** The notice for a link's position that did not replay (either seat). */
function positionNotice(why: string): string {
  return `The position in the link did not replay (${why}); the episode starts from step 0`;
}

/** The link's and the form's values that were not used, in the notice (the status line says where). */
function startNotices(notices: string[], formNotices: string[]): void {
  const unused = [...notices, ...teach.rejected];
  // The status line stays one line: the values are listed in the notice above.
  if (unused.length) setStatus(`${unused.length === 1 ? "A value" : `${unused.length} values`} of the link could not be used: see the notice at the top.`);
  if (formNotices.length) setStatus(`${formNotices.length === 1 ? "A value" : `${formNotices.length} values`} of the form could not be used: see the notice at the top.`);
  showNotice([
    ["Not used from the link", unused],
    ["Not used from the form", formNotices],
  ]);
  form.noticesShown();
  // Said once: a restart later uses the values shown.
  teach.rejected = [];
}

/**
 * Starts the helper seat's game (see seat.ts). Nothing of the main seat's game stays in
 * the page: the task card, the belief panel and the F1 chart are emptied, not just hidden,
 * since this seat is not told the goal.
 */
async function startSeat(n: NopaWorker, p: Params, token: number, notices: string[], formNotices: string[]): Promise<void> {
  ui.taskTitle.textContent = "Task";
  ui.goalText.textContent = "";
  ui.goal.replaceChildren();
  panel.reset();
  beliefPanel.reset();
  f1Chart.reset();
  seatView = null;
  view = null;
  // No second game beside the seat: Compare's would play the main seat's episode (its plan reserves the goal's slots).
  void compare.reset(p, null);
  document.body.dataset.episode = "";
  // The seat's position is the helper's actions (Copy link in the seat writes them).
  const pos = linkPosition;
  linkPosition = null;
  let why: string | null;
  try {
    why = await seat.start(n, p, pos);
  } catch (e) {
    if (token === startToken) setStatus(`Could not start this episode: ${message(e)}`);
    return;
  }
  if (token !== startToken) return;
  if (pos) {
    document.body.dataset.position = why ? "failed" : "replayed";
    if (why) notices = [...notices, positionNotice(why)];
  }
  startNotices(notices, formNotices);
}

/** Draws the helper seat's view: the plan as the helper sees it, and what each agent holds. */
function drawSeat(v: HelperView, fresh: boolean): void {
  window.nopaReplies = (window.nopaReplies ?? 0) + 1;
  const key = focusedKey();
  if (fresh) {
    chooseLayout(v, ui.planBox);
    const size = planSize(ui.planBox);
    drawnWidth = size.width;
    plan.draw(v, size);
  } else plan.update(v);
  keepFocus(key);
  seatView = v;
  const held = (i: number) => v.agents[i]?.hands.filter((h): h is number => h !== null).map((h) => v.objects[h]?.label ?? "?") ?? [];
  const words = (xs: string[]) => (xs.length ? xs.map((x) => `the ${x}`).join(" and ") : "nothing");
  ui.seatHolds.textContent = `You hold ${words(held(1))}; your partner holds ${words(held(0))}.`;
  const last = (i: number) => {
    const l = v.agents[i]?.last;
    return l ? `${l.text}${l.ok ? "" : " (failed)"}` : "—";
  };
  ui.nowLast.textContent = `Step ${v.step} · You: ${last(1)} · Your partner: ${last(0)}`;
  ui.failure.hidden = !(v.finished && !v.success);
  ui.step.textContent = `Step ${v.step}`;
  ui.stepMax.textContent = `of ${v.max_steps}`;
  ui.hash.textContent = v.hash;
  ui.stop.disabled = !v.busy || v.step < 2;
  svg.dataset.busy = String(v.busy);
  if (fresh) {
    const b = document.body.dataset;
    b.episode = `${params.apartment}/${params.seed}/seat`;
    b.episodes = String(Number(b.episodes ?? 0) + 1);
    b.link = location.search;
  }
  renderTransport();
}

/** Drops the current game on the page's side (its driver, the belief panel). */
function forget(): void {
  driver?.dispose();
  driver = null;
  seat.dispose();
  episodeJson = null;
  beliefPanel.reset();
  f1Chart.reset();
  renderTransport();
}

/** Makes `g` (with its view `v`) the page's game and draws it. */
function show(g: MainGame, v: View): GameDriver {
  const d = new GameDriver(g, hooks);
  driver = d;
  view = v;
  episodeJson = g.episodeJson();
  episodeJson.catch(() => undefined);
  chooseLayout(v, ui.planBox);
  const size = planSize(ui.planBox);
  drawnWidth = size.width;
  plan.draw(v, size);
  renderSide(v);
  renderBelief(g);
  compare.follow(v);
  renderTransport();
  // The page's signal that this episode is drawn: tests wait for it, never for the URL
  // (written before the worker has made the episode).
  const b = document.body.dataset;
  b.episode = `${params.apartment}/${params.task}/${params.seed}/${params.helper}`;
  b.episodes = String(Number(b.episodes ?? 0) + 1);
  // The link this episode was started with (settings included).
  b.link = location.search;
  return d;
}

/**
 * Replays an exported recording in the worker (every state hash is checked there) and
 * makes it the current episode; shows the worker's message in the page if it fails.
 */
async function importRecording(json: string, name: string): Promise<void> {
  if (!nw) return;
  if (externalHelper(json)) {
    ui.importError.textContent = `Could not import ${name}: it is a recording of the helper seat (a person played the helper), which the demo does not replay yet.`;
    ui.importError.hidden = false;
    return;
  }
  const token = ++startToken;
  driver?.stopTimer();
  menu.close(false);
  success.close();
  ui.importError.hidden = true;
  setStatus(`Replaying ${name}…`);
  let g: MainGame;
  let v: View;
  try {
    g = await nw.main.fromRecording(json);
    v = mode === "watch" ? (await g.setAutopilot(true)).view : g.lastView;
  } catch (e) {
    if (token !== startToken) return;
    ui.importError.textContent = `Could not import ${name}: ${message(e)}`;
    ui.importError.hidden = false;
    setStatus(`Could not import ${name}.`);
    // The current episode goes on as before.
    driver?.pump();
    return;
  }
  if (token !== startToken) return;
  // A recording is shown from the main agent's seat, goal and belief included.
  if (role === "helper") {
    role = "main";
    renderRole();
  }
  forget();
  // The episode's apartment, task and seed go into the selectors and the URL.
  const p = recordingParams(json, v, catalog);
  if (p) {
    params = p;
    form.show(p);
    teach.adopt(p.helper, recordingOptions(json));
    writeUrl();
  }
  success.reset(v.success);
  if (p) void compare.reset(p, compareWith);
  show(g, v);
  setStatus(`Imported ${name}: ${steps(v.step)} replayed, every state hash matches.`);
}

function refresh(v: View): void {
  view = v;
  const focusKey = focusedKey();
  plan.update(v);
  renderSide(v);
  keepFocus(focusKey);
}

/** The side panel, the Stop button, the plan's state attributes and (once) the success dialog. */
function renderSide(v: View): void {
  panel.render(v);
  // A choice still waiting in the queue (sent with the next tick) can be stopped too: an
  // older reply that comes back meanwhile must not disable Stop under it.
  ui.stop.disabled = v.autopilot || !(v.busy || (driver?.choicePending() ?? false));
  svg.dataset.helper = v.helper;
  svg.dataset.autopilot = String(v.autopilot);
  svg.dataset.busy = String(v.busy);
  if (success.show(v)) menu.close(false);
}

function choose(c: Choice): void {
  // A walk can be stopped before its first step has come back (the Stop goes with the next tick).
  if (driver?.choose(c)) ui.stop.disabled = false;
}

function stop(): void {
  driver?.stop();
}

// ---- modes ---------------------------------------------------------------------------

/** Switches between Play (the visitor) and Watch (the planner plays the main agent); the episode goes on. */
function setMode(m: Mode): void {
  if (m === mode) return;
  mode = m;
  writeUrl();
  menu.close(false);
  driver?.setAutopilot(m === "watch");
  renderMode();
  if (!driver || view?.finished) return;
  setStatus(
    m === "watch"
      ? "Watch mode: press Play to let the planner play, or Step for one step."
      : "Your turn: click a room, a piece of furniture or an object.",
  );
}

function renderMode(): void {
  // The helper seat has no watch mode: the planner always plays the partner.
  const watch = mode === "watch" && role === "main";
  controls.showMode(watch ? "watch" : "play");
  document.body.classList.toggle("watching", watch);
  ui.youWho.textContent = watch ? "the main agent: the planner plays it (watch mode)" : "the main agent: you choose its actions";
  ui.playAgain.textContent = watch ? "Watch again" : "Play again";
  renderTransport();
}

function renderTransport(): void {
  if (role === "helper") {
    const d = seat.driver;
    const v = seatView;
    // Once over, the end card has told the goal: the seat's episode cannot be stepped back into.
    controls.showTransport({ game: !!d, over: !!v?.finished, running: false, step: v?.finished ? 0 : (v?.step ?? 0), busy: !v || v.busy || (d?.choicePending() ?? false) });
    // A recording holds the episode file, goal included: not the seat's to hand out.
    ui.exportRec.disabled = true;
    return;
  }
  controls.showTransport({ game: !!driver, over: !!view?.finished, running: driver?.running ?? false, step: view?.step ?? 0, busy: !!view?.busy || (driver?.choicePending() ?? false) });
  ui.exportRec.disabled = !driver;
}

// ---- focus -------------------------------------------------------------------------

const side = byId<HTMLElement>("side");
const find = (key: string) => findEntity(plan, key, side);

/** After a redraw, puts focus back on the same entity if it was lost (not while a menu or dialog has it). */
function keepFocus(key: string | null): void {
  if (!menu.isOpen && !success.open) restoreFocus(key, find);
}

// ---- menu --------------------------------------------------------------------------

async function openMenu(entity: Entity, anchor: DOMRect): Promise<void> {
  if (role === "helper") return openSeatMenu(entity, anchor);
  const d = driver;
  if (!d || !view) return;
  const token = ++menuToken;
  const v = view;
  const key = entityKey(entity);
  const h = menuHeading(v, entity, plan.names);
  if (!h) return;
  let empty = h.empty;
  let choices: Choice[] = [];
  let extra: { label: string; run: () => void }[] = [];
  if (mode === "watch") {
    empty = "Watch mode is on: the planner plays You. Switch to Play mode to take over.";
    extra = [{ label: "Switch to Play mode", run: () => setMode("play") }];
  } else if (v.finished) {
    empty = v.success ? "The task is done." : "The episode is over (out of steps).";
  } else {
    try {
      choices = await d.game.options(entity);
    } catch (e) {
      if (d === driver) setStatus(`Error: ${message(e)}`);
      return;
    }
    // Another click, a new episode or a mode switch came first: this menu is stale.
    if (token !== menuToken || d !== driver || mode !== "play") return;
    if (view?.finished) {
      choices = [];
      empty = view.success ? "The task is done." : "The episode is over (out of steps).";
    }
    if (!ui.stop.disabled) extra = [{ label: "Stop walking", run: () => stop() }];
  }
  menu.open({
    title: h.title,
    detail: h.detail,
    choices,
    empty,
    extra,
    anchor,
    restoreFocus: () => find(key)?.focus({ preventScroll: true }),
  });
}

/** The helper seat's menu: the helper's actions at `entity` (the worker answers for the seat). */
async function openSeatMenu(entity: Entity, anchor: DOMRect): Promise<void> {
  const d = seat.driver;
  const v = seatView;
  if (!d || !v) return;
  const token = ++menuToken;
  const key = entityKey(entity);
  const h = menuHeading(v, entity, plan.names);
  if (!h) return;
  let empty = h.empty;
  let choices: Choice[] = [];
  if (v.finished) empty = v.success ? "The task is done." : "The episode is over (out of steps).";
  else if (v.step < 2) empty = "Your partner starts: the helper waits for the first 2 steps.";
  else {
    try {
      choices = await d.game.options(entity);
    } catch (e) {
      if (d === seat.driver) setStatus(`Error: ${message(e)}`);
      return;
    }
    if (token !== menuToken || d !== seat.driver) return;
  }
  const extra = v.busy && v.step >= 2 ? [{ label: "Stop walking", run: () => d.stop() }] : [];
  menu.open({ title: h.title, detail: h.detail, choices, empty, extra, anchor, restoreFocus: () => find(key)?.focus({ preventScroll: true }) });
}

/** Switches the visitor's seat; the same episode starts again in it. */
function setRole(r: Role): void {
  if (r === role) return;
  role = r;
  renderRole();
  void start(params);
}

function renderRole(): void {
  const helper = role === "helper";
  ui.roleMain.setAttribute("aria-pressed", String(!helper));
  ui.roleHelper.setAttribute("aria-pressed", String(helper));
  document.body.classList.toggle("seat", helper);
  document.body.dataset.role = role;
  byId<HTMLElement>("seat-card").hidden = !helper;
  plan.names = helper ? SEAT_NAMES : HELPER_NAMES;
  panel.names = plan.names;
  renderMode();
}

// ---- wiring ------------------------------------------------------------------------

function wire(): void {
  const open = (entity: Entity, anchor: DOMRect) => void openMenu(entity, anchor);
  // G goes through what the goal needs: the main agent's seat only.
  wirePlan(svg, plan, open, () => (view && role === "main" ? goalKeys(view) : []));
  wireEntityButtons(ui.youHolds, open);
  form.listen(() => {
    const { params: p, notices } = form.readChecked();
    void start(p, { formNotices: notices });
  });
  controls.listen({
    setMode,
    play: () => driver?.play(),
    pause: () => driver?.pause(),
    stepOnce: () => driver?.stepOnce(),
    stop: () => (role === "helper" ? seat.driver?.stop() : stop()),
    // The world waits while you decide; Wait lets one step pass (the other agent acts, you do not).
    wait: () => (role === "helper" ? seat.choose({ label: "Wait", action: { type: "noop" } }) : choose({ label: "Wait", action: { type: "noop" } })),
    stepBack: () => (role === "helper" ? !seatView?.finished && seat.driver?.stepBack() : driver?.stepBack()),
    setSpeed: (s) => {
      speed = s;
      plan.stepMs = Math.min(400, 1000 / s);
    },
  });
  ui.roleMain.addEventListener("click", () => setRole("main"));
  ui.roleHelper.addEventListener("click", () => setRole("helper"));
  ui.playAgain.addEventListener("click", () => void start(params, { run: mode === "watch" }));
  ui.nextSeed.addEventListener("click", () => void start({ ...params, seed: (params.seed + 1) >>> 0 }, { run: mode === "watch" }));
  document
    .querySelectorAll<HTMLButtonElement>("[data-action=restart]")
    .forEach((b) => b.addEventListener("click", () => void start(params)));
  ui.compareWith.addEventListener("change", () => {
    compareWith = form.compareWith;
    writeUrl();
    if (!driver) return;
    void compare.reset(params, compareWith);
    if (view) compare.follow(view);
  });
  ui.copyLink.addEventListener("click", async () => {
    writeUrl();
    // The seat's link holds the helper's actions so far, the main seat's the main agent's.
    const sg = seat.driver?.game;
    const mg = driver?.game;
    let at = "";
    try {
      if (role === "helper" && sg) at = await currentFragment(sg, "helper");
      else if (role === "main" && mg) at = await currentFragment(mg);
    } catch (e) {
      setStatus(`The link has no position: ${message(e)}`);
    }
    void copyLink(location.href + at, ui.linkField, ui.linkNote);
  });
  const name = (p: Params) => `nopa-apartment${p.apartment}-${p.task}-seed${p.seed}`;
  wireFiles(ui, {
    recording: () => {
      const g = driver?.game;
      if (!g) return null;
      return g.recordingJson().then((json) => {
        const step = g.lastView.step;
        return { json, name: `${name(params)}-${params.helper}-step${step}.json`, step };
      });
    },
    episode: () => (episodeJson ? { json: episodeJson, name: `${name(params)}.json` } : null),
    replay: importRecording,
    status: setStatus,
  });
  // A position pasted into the address bar of an open demo changes only the fragment: no reload.
  window.addEventListener("hashchange", () => {
    const notices: string[] = [];
    try {
      linkPosition = readPositionFragment(location.hash);
    } catch (e) {
      notices.push(`${message(e)}; the episode starts from step 0`);
    }
    if (linkPosition || notices.length) void start(params, { notices });
  });
  let resizeTimer: ReturnType<typeof setTimeout> | null = null;
  window.addEventListener("resize", () => {
    if (resizeTimer) clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      const v = planView();
      if (!v) return;
      chooseLayout(v, ui.planBox);
      const size = planSize(ui.planBox);
      if (Math.abs(size.width - drawnWidth) < 24) return;
      const key = focusedKey();
      drawnWidth = size.width;
      plan.draw(v, size);
      keepFocus(key);
    }, 200);
  });
}

async function main(): Promise<void> {
  setStatus("Loading…");
  wireHowto(ui.howto, () => redrawPlan());
  nw = NopaWorker.start(WORKER_URL);
  window.nopaClient = nw;
  const info = await nw.ready;
  window.nopaWorker = info.inWorker;
  document.body.dataset.engine = info.inWorker ? "worker" : "other";
  ui.engine.textContent = info.inWorker ? "the game runs in a Web Worker" : "the game runs off the page";
  const meta = await nw.meta();
  catalog = form.fill(meta);
  compare.setTitles(meta.helpers.map((h) => ({ id: h.kind, title: helperTitle(h) })));
  teach.setRegistry(meta.helpers, meta.options);
  wire();
  const q = new URLSearchParams(location.search);
  // The task name is read by Rust, as the CLI reads it (paper names included).
  const rawTask = q.get("task");
  const parsedTask = rawTask !== null && rawTask.trim() !== "" ? await nw.parseTask(rawTask) : undefined;
  const link = readUrlState(q, catalog, parsedTask);
  teach.readUrl(q);
  const notices = [...link.notices];
  try {
    linkPosition = readPositionFragment(location.hash);
  } catch (e) {
    notices.push(`${message(e)}; the episode starts from step 0`);
  }
  mode = link.mode;
  compareWith = link.compare;
  role = link.role;
  renderRole();
  form.compareWith = compareWith;
  await start(link.params, { notices });
  window.nopaReady = true;
  // For `scripts`/benchmarks: when the first plan was drawn (never asserted in tests).
  performance.mark("nopa-first-plan");
  document.body.classList.add("ready");
}

registerOffline(new URL("./sw.js", import.meta.url));
main().catch((e: unknown) => {
  setStatus(`Could not load nopa: ${message(e)}`);
  console.error(e);
});
