/**
 * One O-WAH trial inside jsPsych: a worker of its own (the helper thinks there, never on
 * the page's thread), the trial screen of the experiment mode mounted into jsPsych's
 * display element (or nothing, for data-only simulation), the participant's choices, and
 * one {@link StepRow} per step handed to `on_step` and awaited before the next input.
 *
 * @module
 */
import { mountBelief, type BeliefPanel } from "../plan/belief";
import { ActionMenu } from "../plan/menu";
import { planSize } from "../plan/layout";
import type { Choice, Entity, StepRow, TrialPlan, View } from "../core/nopa";
import { wireEntityButtons, wirePlan } from "../plan/input";
import { message } from "../core/text";
import { TrialRunner, type TrialScreen } from "../trial/runner";
import { mountTrial } from "../trial/view";
import { NopaWorker, WorkerGame } from "../worker/client";

/** What the plugin writes to jsPsych's data for one trial (`info.data`). */
export interface OwahData {
  episode: string;
  condition: string;
  helper: string;
  length: number;
  success: boolean;
  max_steps: number;
  hash: string;
  recording: string;
  steps: StepRow[];
  /** Why the trial stopped before its end (the worker failed), else `null`. */
  error: string | null;
}

/** The trial was ended from outside (jsPsych's `finishTrial`, `abortExperiment`): nothing more is played or stored. */
export class TrialEnded extends Error {
  constructor() {
    super("jsPsychOwah: the trial was ended by jsPsych");
  }
}

export interface RunSettings {
  /** Where to draw; `null` plays without a screen (simulation, data-only). */
  display: HTMLElement | null;
  /** The trial's parameters that Rust checks and reads (see `info.ts`). */
  params: Record<string, unknown>;
  trialIndex: number;
  study: string;
  participant: string;
  /** This page load's session (every row's `session`). */
  session: string;
  showBelief: boolean;
  showHelperName: boolean;
  onStep: (row: StepRow) => void | Promise<void>;
  /** Milliseconds between the steps of a walk (each is animated); 0 without a screen. */
  stepMs: number;
  /** Whether a failed `on_step` offers the participant a retry (else the trial fails: simulation). */
  retry: boolean;
}

/** Shows `e` in `display` as the trial's error. */
export function showError(display: HTMLElement, e: unknown): void {
  const err = document.createElement("p");
  err.className = "nopa-owah-error";
  err.setAttribute("role", "alert");
  err.textContent = message(e);
  display.replaceChildren(err);
}

/** The worker's script: next to this bundle's `pkg/` (npm/pkg/worker.js). */
function startWorker(): NopaWorker {
  // Written out in full so bundlers (Vite, webpack 5) see and bundle the worker.
  return NopaWorker.from(new Worker(new URL("./pkg/worker.js", import.meta.url), { type: "module", name: "nopa" }));
}

/** The plugin's stylesheet, linked once per page (a file, so a page with a strict CSP keeps it). */
function linkStyles(): Promise<void> {
  const id = "nopa-owah-css";
  const have = document.getElementById(id) as HTMLLinkElement | null;
  if (have) {
    if (have.dataset.loaded) return Promise.resolve();
    return new Promise((res, rej) => {
      have.addEventListener("load", () => res(), { once: true });
      have.addEventListener("error", () => rej(new Error(`jsPsychOwah: its stylesheet ${have.href} could not be loaded`)), { once: true });
    });
  }
  const link = document.createElement("link");
  link.id = id;
  link.rel = "stylesheet";
  link.href = new URL("./jspsych.css", import.meta.url).href;
  const loaded = new Promise<void>((res, rej) => {
    link.addEventListener("load", () => {
      link.dataset.loaded = "1";
      res();
    });
    link.addEventListener("error", () => {
      // Gone again, so the next trial tries anew instead of waiting on a dead link.
      link.remove();
      rej(new Error(`jsPsychOwah: its stylesheet ${link.href} could not be loaded`));
    });
  });
  document.head.appendChild(link);
  return loaded;
}

const pause = (ms: number) => new Promise<void>((res) => setTimeout(res, ms));

/** A running trial. {@link OwahRun.start} it, await {@link done}; always {@link destroy} it. */
export class OwahRun {
  /** Resolves with the trial's data once the episode is over; rejects if it cannot go on. */
  readonly done: Promise<OwahData>;
  private finish!: (d: OwahData) => void;
  private fail!: (e: Error) => void;
  private readonly abort = new AbortController();
  private screen: { root: HTMLElement; trial: TrialScreen; menuHost: HTMLElement } | null = null;
  private game: WorkerGame | null = null;
  private plan: TrialPlan | null = null;
  private runner: TrialRunner | null = null;
  private readonly steps: StepRow[] = [];
  private menuWaiters: ((menu: HTMLElement | null) => void)[] = [];
  private destroyed = false;
  private observer: MutationObserver | null = null;
  /** What this run last put into the display element (while it is there, the trial is on). */
  private mine: Element | null = null;

  private constructor(
    private readonly s: RunSettings,
    private readonly nw: NopaWorker,
  ) {
    this.done = new Promise((res, rej) => {
      this.finish = res;
      this.fail = rej;
    });
    this.done.catch(() => undefined);
  }

  /**
   * Checks the parameters (in Rust, in the worker), starts the episode and, with a
   * display, draws it. Rejects with "jsPsychOwah: parameter 'NAME': why" on a bad one.
   */
  static async start(s: RunSettings): Promise<OwahRun> {
    const run = new OwahRun(s, startWorker());
    try {
      if (s.display) {
        s.display.replaceChildren();
        const note = document.createElement("p");
        note.className = "nopa-owah-loading";
        note.textContent = "Getting the episode ready…";
        s.display.appendChild(note);
      }
      if (s.display) run.watch(s.display);
      await Promise.all([run.nw.ready, s.display ? linkStyles() : null]);
      run.check();
      const plan = await run.nw.trialPlan(s.params, s.trialIndex);
      run.check();
      run.plan = plan;
      run.game = await WorkerGame.forTrial(run.nw, plan);
      run.check();
      if (s.display) await run.mount(s.display);
      run.check();
      run.runner = new TrialRunner({
        game: run.game,
        owner: { study: s.study, participant: s.participant, session: s.session },
        trial: plan,
        startedAt: Date.now(),
        screen: run.screen?.trial ?? null,
        stepMs: s.stepMs,
        store: (row) => run.keep(row),
        onAccepting: (on) => {
          if (run.screen) run.screen.root.dataset.accepting = String(on);
        },
        onDraw: (v) => {
          if (run.screen) run.screen.root.dataset.step = String(v.step);
        },
        stopped: () => run.destroyed,
      });
      run.runner.draw(run.game.lastView);
      run.runner.accept();
      return run;
    } catch (e) {
      const ended = run.destroyed;
      run.destroy();
      if (ended) throw new TrialEnded();
      if (s.display) showError(s.display, e);
      throw e instanceof Error ? e : new Error(message(e));
    }
  }

  /** Ends this run if jsPsych empties its display element (the trial was ended from outside). */
  private watch(display: HTMLElement): void {
    this.mine = display.firstElementChild;
    this.observer = new MutationObserver(() => {
      if (this.mine && !this.mine.isConnected) this.destroy();
    });
    this.observer.observe(display, { childList: true });
  }

  /** Throws {@link TrialEnded} once the run is destroyed (checked after each await). */
  private check(): void {
    if (this.destroyed) throw new TrialEnded();
  }

  private async mount(display: HTMLElement): Promise<void> {
    const s = this.s;
    const plan = this.plan!;
    const root = document.createElement("div");
    root.className = "nopa-owah study";
    const layout = document.createElement("div");
    layout.className = "layout";
    root.appendChild(layout);
    this.mine = root;
    display.replaceChildren(root);
    const tv = mountTrial(layout);
    let belief: BeliefPanel | null = null;
    if (s.showBelief) {
      const mind = document.createElement("aside");
      mind.className = "mind";
      mind.setAttribute("aria-label", "The helper's mind");
      const sec = document.createElement("section");
      sec.id = "belief";
      sec.className = "card belief";
      mind.appendChild(sec);
      layout.appendChild(mind);
      root.classList.add("with-belief");
      belief = mountBelief(sec);
      // The F1 chart needs the true goal: the demo's, not a participant's.
      sec.querySelector<HTMLElement>("figure.f1")?.setAttribute("hidden", "");
    }
    let name = plan.partner;
    if (s.showHelperName) {
      const meta = await this.nw.meta();
      this.check();
      name = meta.helpers.find((h) => h.kind === plan.helper)?.label ?? plan.helper;
    }
    tv.namePartner(name);
    tv.setAlone(plan.helper === "none");
    // The menu lives at the end of <body> (it is placed in page coordinates), inside a
    // scoping element so the plugin's stylesheet reaches it.
    const menuHost = document.createElement("div");
    menuHost.className = "nopa-owah nopa-owah-menu-host";
    const menuEl = document.createElement("div");
    menuEl.id = "menu";
    menuEl.className = "menu";
    menuEl.setAttribute("role", "menu");
    menuHost.appendChild(menuEl);
    document.body.appendChild(menuHost);
    const signal = this.abort.signal;
    const menu = new ActionMenu(menuEl, (c) => void this.choose(c), signal);
    this.screen = { root, trial: { view: tv, menu, belief }, menuHost };
    tv.plan.stepMs = s.stepMs;
    tv.plan.draw(this.game!.lastView, planSize(tv.planBox));
    const open = (entity: Entity, anchor: DOMRect) => void this.openMenu(entity, anchor);
    wirePlan(tv.svg, tv.plan, open, () => [], signal);
    wireEntityButtons(tv.youHolds, open);
    tv.status.textContent = "Your turn: click a room, a piece of furniture or an object.";
  }

  /** Whether the next input is taken now. */
  get isAccepting(): boolean {
    return this.runner?.accepting ?? false;
  }

  /** The view as of the last reply. */
  get lastView(): View {
    return this.runner?.view ?? this.game!.lastView;
  }

  /** Resolves when the trial takes the next input (at once if it does now). */
  whenAccepting(): Promise<void> {
    return this.runner!.whenAccepting();
  }

  /** The built-in planner's next move as the main agent: the entity to click and the menu choice there. */
  suggest(seed: number): Promise<{ entity: Entity; choice: Choice } | null> {
    return this.nw.suggest(seed);
  }

  /** The plan element of an entity (for simulated clicks). */
  element(entity: Entity): Element | null {
    return this.runner?.element(entity) ?? null;
  }

  /** Resolves with the menu's element after the next click on an entity (`null`: no menu opened). */
  whenMenuOpen(): Promise<HTMLElement | null> {
    return new Promise((res) => this.menuWaiters.push(res));
  }

  /** Ends the trial with an error (a simulated participant that cannot go on). */
  abandon(e: Error): void {
    this.runner?.stop();
    this.fail(e);
  }

  private async openMenu(entity: Entity, anchor: DOMRect): Promise<void> {
    let opened: HTMLElement | null = null;
    try {
      if (this.runner && !this.destroyed) opened = await this.runner.open(entity, anchor);
    } finally {
      // A simulated click waits for this: it learns at once whether a menu opened.
      for (const w of this.menuWaiters.splice(0)) w(opened);
    }
  }

  /** Plays the choice and the rest of its walk, handing each step's row to `on_step` first. */
  async choose(c: Choice): Promise<void> {
    const runner = this.runner;
    if (!runner) return;
    try {
      const walk = await runner.choose(c);
      if (walk?.end === "finished") return this.end(walk.view);
    } catch (e) {
      if (this.destroyed) return;
      const status = this.screen?.trial.view.status;
      if (status) status.textContent = `The trial cannot go on: ${message(e)}`;
      this.fail(e instanceof Error ? e : new Error(message(e)));
    }
  }

  /**
   * The data of a trial that stopped early (its worker failed): the steps played and
   * stored so far, the state they reached, and why; no recording (the worker is gone).
   */
  failedData(e: unknown): OwahData | null {
    const p = this.plan;
    if (!p || !this.game) return null;
    const v = this.lastView;
    return { episode: p.episode.id, condition: p.condition, helper: p.helper, length: v.step, success: false, max_steps: p.max_steps, hash: v.hash, recording: "", steps: this.steps.slice(), error: message(e) };
  }

  /** Hands the row to `on_step` and waits for it; a failure is shown and retried on the participant's click. */
  private async keep(row: StepRow): Promise<void> {
    this.steps.push(row);
    for (;;) {
      if (this.destroyed) return;
      try {
        await this.s.onStep(row);
        return;
      } catch (e) {
        const status = this.screen?.trial.view.status;
        if (!status || !this.s.retry) throw new Error(`jsPsychOwah: on_step failed at step ${row.step}: ${message(e)}`);
        status.replaceChildren(`Could not save step ${row.step}: ${message(e)}. `);
        const retry = document.createElement("button");
        retry.type = "button";
        retry.textContent = "Try again";
        status.appendChild(retry);
        await new Promise<void>((res) => retry.addEventListener("click", () => res(), { once: true }));
        status.textContent = "Saving…";
      }
    }
  }

  private async end(v: View): Promise<void> {
    const p = this.plan!;
    const data: OwahData = {
      episode: p.episode.id,
      condition: p.condition,
      helper: p.helper,
      length: v.step,
      success: v.success,
      max_steps: p.max_steps,
      hash: v.hash,
      recording: await this.game!.recordingJson(),
      steps: this.steps.slice(),
      error: null,
    };
    if (this.destroyed) return;
    if (this.screen) {
      this.screen.trial.view.status.textContent = v.success ? `Task complete in ${v.step} steps.` : `The ${v.max_steps} steps are up.`;
      await pause(800);
    }
    if (!this.destroyed) this.finish(data);
  }

  /** Whether this run was stopped (by its end, or by jsPsych ending the trial). */
  get isDestroyed(): boolean {
    return this.destroyed;
  }

  /**
   * Removes the menu and the document listeners and stops the worker (idempotent). Before
   * the trial's end (jsPsych ended it) `done` rejects with {@link TrialEnded}.
   */
  destroy(): void {
    if (!this.destroyed) this.fail(new TrialEnded());
    this.destroyed = true;
    this.observer?.disconnect();
    for (const w of this.menuWaiters.splice(0)) w(null);
    this.runner?.stop();
    this.abort.abort();
    this.screen?.menuHost.remove();
    this.screen = null;
    this.nw.terminate();
  }
}
