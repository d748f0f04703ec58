// The nopa page's wiring: pick an episode (kept in the URL so a link reproduces it:
// url-state.ts), click things on the floor plan (render.ts) to choose what "You" do in the
// action menu (controls.ts), or switch to Watch mode and let the built-in planner play.
// The game lives in a Web Worker (worker-client.ts), driven by a GameDriver (driver.ts):
// the main thread only draws the View of every reply (panel.ts, belief.ts, f1chart.ts)
// and never plans. The Teach card (teach.ts) restarts the episode with other NOPA
// settings; "Compare with" (compare.ts) runs a second game in a second worker.
import { BeliefPanel } from "./belief";
import { Compare } from "./compare";
import { ActionMenu, menuHeading } from "./controls";
import { byId } from "./dom";
import { GameDriver, type DriverHooks } from "./driver";
import { F1Chart } from "./f1chart";
import { chooseLayout, planSize } from "./layout";
import type { Choice, Entity, HelperId, HelperInfo, TaskId, View } from "./nopa";
import { SidePanel, stepMessage } from "./panel";
import type { Meta } from "./protocol";
import { Plan, entityKey, entityOf } from "./render";
import { copyLink, recordingOptions, recordingParams, saveFile } from "./share";
import { TeachPanel } from "./teach";
import { message, steps } from "./text";
import { DEFAULTS, helperOf, readUrlState, seedOfField, writeUrlState, type Catalog, type Mode, type Params } from "./url-state";
import { NopaWorker, WorkerGame } from "./worker-client";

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
const panel = new SidePanel(ui);
const beliefPanel = new BeliefPanel();
const f1Chart = new F1Chart(document.getElementById("f1-chart") as unknown as SVGSVGElement, byId<HTMLElement>("f1-caption"));
const teach = new TeachPanel(() => void start(params, { run: driver?.running ?? false }));
const compare = new Compare(() => speed);
/** The helper of the side-by-side game ("Compare with"), or null. */
let compareWith: HelperId | null = null;

let nw: NopaWorker | null = null;
/** The current game's driver; null while an episode starts. */
let driver: GameDriver | null = null;
let view: View | null = null;
let params: Params = { ...DEFAULTS };
let mode: Mode = "play";
let speed = 4;
let successShown = false;
let drawnWidth = 0;
let catalog: Catalog = { apartmentCount: 7, tasks: [], helpers: ["nopa"] };
/** Bumped by every start(), so replies for an older episode are dropped. */
let startToken = 0;
/** Bumped by every click that opens a menu, so a slow options reply cannot open a stale menu. */
let menuToken = 0;
let episodeJson: Promise<string> | null = null;

const hooks: DriverHooks = {
  mode: () => mode,
  speed: () => speed,
  onView: (v, back) => {
    if (back && !v.success) {
      successShown = false;
      if (ui.success.open) ui.success.close();
    }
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
  onStatus: (text) => setStatus(text),
  onControls: () => renderTransport(),
};

/** The belief panel and the F1 chart, from the game's last reply. */
function renderBelief(g: WorkerGame): void {
  beliefPanel.render(g.lastBelief, g.lastLog);
  f1Chart.render(g.lastF1, g.lastView.step);
}

function setStatus(text: string): void {
  if (ui.status.textContent !== text) ui.status.textContent = text;
}

// ---- URL ---------------------------------------------------------------------------

function writeUrl(): void {
  const u = new URL(location.href);
  writeUrlState(u.searchParams, { params, mode, compare: compareWith });
  teach.writeUrl(u.searchParams);
  history.replaceState(null, "", u);
}

function paramsFromForm(): Params {
  return {
    apartment: Number(ui.apartment.value),
    task: ui.task.value as TaskId,
    seed: seedOfField(ui.seed.value),
    helper: helperOf(ui.helper.value, catalog.helpers) ?? DEFAULTS.helper,
  };
}

function showParams(p: Params): void {
  ui.apartment.value = String(p.apartment);
  ui.task.value = p.task;
  ui.seed.value = String(p.seed);
  ui.helper.value = p.helper;
}

// ---- episode -----------------------------------------------------------------------

/**
 * Starts an episode in the worker (replacing the current one) and draws it. In Watch mode
 * it starts paused, unless `run`. `notices` (about the link) go into the status line.
 */
async function start(p: Params, { run = false, notices = [] as string[] } = {}): Promise<void> {
  const token = ++startToken;
  menu.close(false);
  if (ui.success.open) ui.success.close();
  successShown = false;
  params = p;
  showParams(p);
  teach.setHelper(p.helper);
  writeUrl();
  // Anything queued was meant for the old episode; its driver drops the replies.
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
  const d = show(g, v);
  if (mode === "watch") {
    setStatus("Watch mode: press Play to let the planner play, or Step for one step.");
    if (run) d.play();
  } else {
    setStatus("Your turn: click a room, a piece of furniture or an object.");
  }
  const unused = [...notices, ...teach.rejected];
  if (unused.length) setStatus(`Not used from the link: ${unused.join("; ")}.`);
}

/** Drops the current game on the page's side (its driver, the belief panel). */
function forget(): void {
  driver?.dispose();
  driver = null;
  episodeJson = null;
  beliefPanel.reset();
  f1Chart.reset();
  renderTransport();
}

/** Makes `g` (with its view `v`) the page's game and draws it. */
function show(g: WorkerGame, v: View): GameDriver {
  const d = new GameDriver(g, hooks);
  driver = d;
  view = v;
  episodeJson = g.episodeJson();
  episodeJson.catch(() => undefined);
  chooseLayout(v);
  const size = planSize(ui.planBox);
  drawnWidth = size.width;
  plan.draw(v, size);
  renderSide(v);
  renderBelief(g);
  compare.follow(v);
  renderTransport();
  return d;
}

/**
 * Replays an exported recording in the worker (every state hash is checked there) and
 * makes it the current episode; shows the worker's message in the page if it fails.
 */
async function importRecording(json: string, name: string): Promise<void> {
  if (!nw) return;
  const token = ++startToken;
  driver?.stopTimer();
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
    driver?.pump();
    return;
  }
  if (token !== startToken) return;
  forget();
  // The episode's apartment, task and seed go into the selectors and the URL.
  const p = recordingParams(json, v, catalog);
  if (p) {
    params = p;
    showParams(p);
    teach.adopt(p.helper, recordingOptions(json));
    writeUrl();
  }
  successShown = v.success;
  if (p) void compare.reset(p, compareWith);
  show(g, v);
  setStatus(`Imported ${name}: ${steps(v.step)} replayed, every state hash matches.`);
}

function refresh(v: View): void {
  view = v;
  const focusKey = focusedKey();
  plan.update(v);
  renderSide(v);
  restoreFocus(focusKey);
}

/** The side panel, the Stop button, the plan's state attributes and the success dialog. */
function renderSide(v: View): void {
  panel.render(v);
  // A choice still waiting in the queue (sent with the next tick) can be stopped too: an
  // older reply that comes back meanwhile must not disable Stop under it.
  ui.stop.disabled = v.autopilot || !(v.busy || (driver?.choicePending() ?? false));
  svg.dataset.helper = v.helper;
  svg.dataset.autopilot = String(v.autopilot);
  svg.dataset.busy = String(v.busy);
  if (v.success && !successShown) {
    successShown = true;
    ui.successSteps.textContent = steps(v.step);
    menu.close(false);
    ui.success.showModal();
  }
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
  const running = driver?.running ?? false;
  const over = !driver || !!view?.finished;
  ui.watchPlay.disabled = over || running;
  ui.watchPause.disabled = !running;
  ui.watchStep.disabled = over;
  ui.transport.dataset.running = String(running);
  ui.stepBack.disabled = !driver || !view || view.step === 0;
  ui.exportRec.disabled = !driver;
}

// ---- focus -------------------------------------------------------------------------

function focusedKey(): string | null {
  const hit = entityOf(document.activeElement);
  return hit ? entityKey(hit.entity) : null;
}

function findEntity(key: string): HTMLElement | SVGElement | null {
  const [kind, id] = key.split(":");
  return plan.find(key) ?? document.querySelector<HTMLElement>(`.side [data-kind="${kind}"][data-id="${id}"]`);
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
  const d = driver;
  if (!d || !view) return;
  const token = ++menuToken;
  const v = view;
  const key = entityKey(entity);
  const h = menuHeading(v, entity);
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
    restoreFocus: () => findEntity(key)?.focus({ preventScroll: true }),
  });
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
  for (const s of [ui.apartment, ui.task, ui.seed, ui.helper]) s.addEventListener("change", restart);
  const setSpeed = () => {
    speed = Math.max(1, Math.min(20, Number(ui.speed.value) || 4));
    ui.speedOut.textContent = `${steps(speed)}/s`;
    plan.stepMs = Math.min(400, 1000 / speed);
  };
  ui.speed.addEventListener("input", setSpeed);
  setSpeed();
  ui.stop.addEventListener("click", () => stop());
  ui.modePlay.addEventListener("click", () => setMode("play"));
  ui.modeWatch.addEventListener("click", () => setMode("watch"));
  ui.watchPlay.addEventListener("click", () => driver?.play());
  ui.watchPause.addEventListener("click", () => driver?.pause());
  ui.watchStep.addEventListener("click", () => driver?.stepOnce());
  ui.playAgain.addEventListener("click", () => void start(params, { run: mode === "watch" }));
  ui.nextSeed.addEventListener("click", () => void start({ ...params, seed: (params.seed + 1) >>> 0 }, { run: mode === "watch" }));
  ui.successClose.addEventListener("click", () => ui.success.close());
  document
    .querySelectorAll<HTMLButtonElement>("[data-action=restart]")
    .forEach((b) => b.addEventListener("click", () => void start(params)));
  ui.stepBack.addEventListener("click", () => driver?.stepBack());
  ui.compareWith.addEventListener("change", () => {
    compareWith = helperOf(ui.compareWith.value, catalog.helpers);
    writeUrl();
    if (!driver) return;
    void compare.reset(params, compareWith);
    if (view) compare.follow(view);
  });
  ui.copyLink.addEventListener("click", () => {
    writeUrl();
    void copyLink(location.href, ui.linkField, ui.linkNote);
  });
  ui.exportRec.addEventListener("click", async () => {
    const g = driver?.game;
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
    setStatus(`Exported the episode (${steps(step)}).`);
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
      const size = planSize(ui.planBox);
      if (Math.abs(size.width - drawnWidth) < 24) return;
      const key = focusedKey();
      drawnWidth = size.width;
      plan.draw(view, size);
      restoreFocus(key);
    }, 200);
  });
}

function fillSelectors(meta: Meta): void {
  const apts = meta.apartments;
  const hs: HelperInfo[] = meta.helpers;
  catalog = { apartmentCount: apts.length, tasks: meta.tasks, helpers: hs.map((h) => h.kind) };
  ui.apartment.replaceChildren(
    ...apts.map((a) => new Option(`${a.id} (${a.split === "test" ? "test" : "train"})`, String(a.id))),
  );
  ui.task.replaceChildren(...meta.tasks.map((t) => new Option(t.title, t.id)));
  const title = (h: HelperInfo): string => `${h.label}: ${h.description}`;
  ui.helper.replaceChildren(...hs.map((h) => new Option(title(h), h.kind)));
  ui.compareWith.replaceChildren(new Option("— (no comparison)", ""), ...hs.map((h) => new Option(title(h), h.kind)));
  compare.setTitles(hs.map((h) => ({ id: h.kind, title: title(h) })));
  teach.setRegistry(hs, meta.options);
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
  const q = new URLSearchParams(location.search);
  const link = readUrlState(q, catalog);
  teach.readUrl(q);
  mode = link.mode;
  compareWith = link.compare;
  renderMode();
  ui.compareWith.value = compareWith ?? "";
  await start(link.params, { notices: link.notices });
  window.nopaReady = true;
  document.body.classList.add("ready");
}

main().catch((e: unknown) => {
  setStatus(`Could not load nopa: ${message(e)}`);
  console.error(e);
});
