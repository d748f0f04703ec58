// The nopa page: pick an episode (apartment, task, seed — kept in the URL so a link
// reproduces it), click things on the floor plan to choose what "You" do, and watch the
// steps play. The page talks to the Rust core only through the facade in ./nopa.
import { ActionMenu } from "./controls";
import { Game, apartments, initNopa, tasks, type Choice, type Entity, type StepRecord, type TaskId, type View } from "./nopa";
import { Plan, entityKey, entityOf, openWord, placeWords, roomOfFurniture } from "./render";

declare global {
  interface Window {
    /** True once the first episode is drawn (for tests). */
    nopaReady?: boolean;
  }
}

interface Params {
  apartment: number;
  task: TaskId;
  seed: number;
}

const DEFAULTS: Params = { apartment: 0, task: "setup_table", seed: 1 };

function byId<T extends HTMLElement>(id: string): T {
  const e = document.getElementById(id);
  if (!e) throw new Error(`page is missing #${id}`);
  return e as T;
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
  speed: byId<HTMLInputElement>("speed"),
  speedOut: byId<HTMLOutputElement>("speed-out"),
  stop: byId<HTMLButtonElement>("stop"),
  status: byId<HTMLElement>("status"),
  hash: byId<HTMLElement>("hash"),
  download: byId<HTMLButtonElement>("download"),
  success: byId<HTMLDialogElement>("success"),
  successSteps: byId<HTMLElement>("success-steps"),
  playAgain: byId<HTMLButtonElement>("play-again"),
  nextSeed: byId<HTMLButtonElement>("next-seed"),
  successClose: byId<HTMLButtonElement>("success-close"),
};

const svg = document.getElementById("plan") as unknown as SVGSVGElement;
const plan = new Plan(svg);
const menu = new ActionMenu(byId<HTMLElement>("menu"), (c) => choose(c));

let game: Game | null = null;
let view: View | null = null;
let params: Params = { ...DEFAULTS };
let timer: ReturnType<typeof setTimeout> | null = null;
let speed = 4;
let successShown = false;
let drawnWidth = 0;
let taskIds: TaskId[] = [];
let apartmentCount = 7;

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
  return {
    apartment: int(q.get("apartment"), 0, apartmentCount - 1, DEFAULTS.apartment),
    task: t && (taskIds as string[]).includes(t) ? (t as TaskId) : DEFAULTS.task,
    seed: int(q.get("seed"), 0, 0xffffffff, DEFAULTS.seed),
  };
}

function writeParams(p: Params): void {
  const u = new URL(location.href);
  u.searchParams.set("apartment", String(p.apartment));
  u.searchParams.set("task", p.task);
  u.searchParams.set("seed", String(p.seed));
  history.replaceState(null, "", u);
}

function paramsFromForm(): Params {
  const seed = Math.trunc(Number(ui.seed.value));
  return {
    apartment: Number(ui.apartment.value),
    task: ui.task.value as TaskId,
    seed: Number.isFinite(seed) && seed >= 0 ? Math.min(seed, 0xffffffff) : DEFAULTS.seed,
  };
}

function showParams(p: Params): void {
  ui.apartment.value = String(p.apartment);
  ui.task.value = p.task;
  ui.seed.value = String(p.seed);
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

function start(p: Params): void {
  stopTimer();
  menu.close(false);
  if (ui.success.open) ui.success.close();
  successShown = false;
  params = p;
  showParams(p);
  writeParams(p);
  let g: Game;
  try {
    g = Game.create(p.apartment, p.task, p.seed);
  } catch (e) {
    setStatus(`Could not start this episode: ${message(e)}`);
    return;
  }
  game?.free();
  game = g;
  view = g.view();
  chooseLayout(view);
  const size = planSize();
  drawnWidth = size.width;
  plan.draw(view, size);
  renderPanel(view);
  setStatus("Your turn: click a room, a piece of furniture or an object.");
}

function stopTimer(): void {
  if (timer !== null) clearTimeout(timer);
  timer = null;
}

function schedule(): void {
  if (timer === null && game?.busy) timer = setTimeout(tickOnce, 1000 / speed);
}

/** Plays one step (if anything is queued) and redraws. */
function tickOnce(): void {
  timer = null;
  if (!game) return;
  const focusKey = focusedKey();
  let rec: StepRecord | null;
  try {
    rec = game.tick();
  } catch (e) {
    setStatus(`Error: ${message(e)}`);
    console.error(e);
    return;
  }
  refresh(focusKey);
  if (rec && view) describeStep(rec, view);
  if (game.busy && !view?.finished) schedule();
}

function refresh(focusKey: string | null): void {
  if (!game) return;
  view = game.view();
  if (view.finished && view.busy) {
    // Out of steps (or done) in the middle of a walk: nothing more will play.
    game.cancel();
    view = game.view();
  }
  plan.update(view);
  renderPanel(view);
  restoreFocus(focusKey);
}

function describeStep(rec: StepRecord, v: View): void {
  const out = rec.outcomes[0];
  const last = v.agents[0]?.last;
  if (v.success) {
    setStatus(`Task complete in ${v.step} steps.`);
  } else if (v.finished) {
    setStatus(`Out of steps: ${v.max_steps} steps are up.`);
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
  try {
    game.choose(c.action);
  } catch (e) {
    setStatus(`Can't ${c.label.toLowerCase()}: ${message(e)}.`);
    return;
  }
  setStatus(`${c.label}…`);
  stopTimer();
  tickOnce();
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

function openMenu(entity: Entity, anchor: DOMRect): void {
  if (!game || !view) return;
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
  if (v.finished) {
    empty = v.success ? "The task is done." : "The episode is over (out of steps).";
  } else {
    try {
      choices = game.options(entity);
    } catch (e) {
      setStatus(`Error: ${message(e)}`);
      return;
    }
  }
  const extra = game.busy ? [{ label: "Stop walking", run: () => stop() }] : [];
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

function stop(): void {
  if (!game?.busy) return;
  game.cancel();
  stopTimer();
  refresh(focusedKey());
  setStatus("Stopped. What next?");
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
  ui.stop.disabled = !v.busy;
  ui.hash.textContent = v.hash;
  if (v.finished && !v.success) {
    ui.failure.hidden = false;
  } else {
    ui.failure.hidden = true;
  }
  if (v.success && !successShown) {
    successShown = true;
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
    openMenu(hit.entity, anchor);
  });
  svg.addEventListener("keydown", (e) => {
    if (e.key !== "Enter" && e.key !== " ") return;
    const hit = entityOf(e.target as Element);
    if (!hit) return;
    e.preventDefault();
    openMenu(hit.entity, hit.el.getBoundingClientRect());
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
    if (hit) openMenu(hit.entity, hit.el.getBoundingClientRect());
  });
  ui.form.addEventListener("submit", (e) => {
    e.preventDefault();
    start(paramsFromForm());
  });
  ui.apartment.addEventListener("change", () => start(paramsFromForm()));
  ui.task.addEventListener("change", () => start(paramsFromForm()));
  ui.seed.addEventListener("change", () => start(paramsFromForm()));
  const setSpeed = () => {
    speed = Math.max(1, Math.min(20, Number(ui.speed.value) || 4));
    ui.speedOut.textContent = `${speed} step${speed === 1 ? "" : "s"}/s`;
    plan.stepMs = Math.min(400, 1000 / speed);
  };
  ui.speed.addEventListener("input", setSpeed);
  setSpeed();
  ui.stop.addEventListener("click", () => stop());
  ui.playAgain.addEventListener("click", () => start(params));
  ui.nextSeed.addEventListener("click", () => start({ ...params, seed: (params.seed + 1) >>> 0 }));
  ui.successClose.addEventListener("click", () => ui.success.close());
  document.querySelectorAll<HTMLButtonElement>("[data-action=restart]").forEach((b) => b.addEventListener("click", () => start(params)));
  ui.download.addEventListener("click", () => {
    if (!game) return;
    const blob = new Blob([game.episodeJson()], { type: "application/json" });
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = `nopa-apartment${params.apartment}-${params.task}-seed${params.seed}.json`;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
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

function fillSelectors(): void {
  const apts = apartments();
  apartmentCount = apts.length;
  ui.apartment.replaceChildren(
    ...apts.map((a) => new Option(`${a.id} (${a.split === "test" ? "test" : "train"})`, String(a.id))),
  );
  const ts = tasks();
  taskIds = ts.map((t) => t.id);
  ui.task.replaceChildren(...ts.map((t) => new Option(t.title, t.id)));
}

async function main(): Promise<void> {
  setStatus("Loading…");
  await initNopa();
  fillSelectors();
  wire();
  start(readParams());
  window.nopaReady = true;
  document.body.classList.add("ready");
}

main().catch((e: unknown) => {
  setStatus(`Could not load nopa: ${message(e)}`);
  console.error(e);
});
