/**
 * One trial being played, the same loop for the experiment page and the jsPsych plugin and
 * for either seat (`seat.ts`: the main agent's, or the helper's beside a main agent that
 * knows the goal): draw the worker's reply, take the participant's next input, open the menu
 * of what they clicked, play the choice and the rest of its walk (each step's
 * {@link StepRow}, made in Rust by the trial's game, stored and awaited before the next input). Where rows
 * go and what happens at the end are the
 * caller's: IndexedDB and the questions on the page, `on_step` and jsPsych's data in the
 * plugin.
 *
 * @module
 */
import type { Choice, Entity, StepRow, View } from "../core/types";
import type { AnyView } from "../worker/client";
import type { TrialSeat } from "./seat";
import { entityKey } from "../plan/entity";
import type { BeliefPanel } from "../plan/belief";
import { findEntity, focusedKey, restoreFocus } from "../plan/input";
import { menuHeading, type ActionMenu } from "../plan/menu";
import type { PlayedGame } from "../worker/client";
import type { TrialView } from "./view";
import { playChoice, playOn, type WalkEnd, type WalkHooks } from "./walk";

/** A resumed trial's first row: how long the page was away (ms). */
export interface Resumed {
  awayMs: number;
}

/** Milliseconds between the steps of a walk in a study's trial (the plan animates each). */
export const STEP_MS = 180;

/** Where a trial is drawn: its screen, its menu and (the plugin's `show_belief`) the helper's belief. */
export interface TrialScreen {
  view: TrialView;
  menu: ActionMenu;
  belief: BeliefPanel | null;
}

export interface RunnerSettings<V extends AnyView = View> {
  game: PlayedGame<V>;
  /** The participant's seat (`MAIN_SEAT`, `HELPER_SEAT`): how its replies are drawn. */
  seat: TrialSeat<V>;
  /** When the trial started (ms since the epoch): each row's `time_elapsed` counts from it. */
  startedAt: number;
  /** Ms the page was away during this trial so far (left out of `time_elapsed`). */
  awayMs?: number;
  /** Set when this page resumes the trial: its first row says so, with the time away. */
  resumed?: Resumed | null;
  /** `null` plays without a screen (the plugin's data-only simulation). */
  screen: TrialScreen | null;
  /** The pause between the steps of a walk (ms), so that it is seen. */
  stepMs: number;
  /** Stores one step's row; the next input waits for it. */
  store(row: StepRow, v: V): Promise<void>;
  /** Hears whether the next input is taken (for tools and tests). */
  onAccepting?(on: boolean): void;
  /** Hears each view drawn. */
  onDraw?(v: V): void;
  /** True once the trial is gone: nothing more is drawn, stored or asked of the worker. */
  stopped?(): boolean;
}

export class TrialRunner<V extends AnyView = View> {
  private v: V;
  private taking = false;
  private readyAt = 0;
  /** When the input a {@link hold} put off became due (its think time counts from then). */
  private readyLater = 0;
  private waiters: (() => void)[] = [];
  private resumed: Resumed | null;
  /** Work that keeps input refused (a guess being stored), and whether input waits for it. */
  private held = 0;
  private acceptLater = false;
  /** Hears whether input is taken, besides the settings' `onAccepting` (a guess box is enabled with it). */
  onTaking: ((on: boolean) => void) | null = null;

  constructor(private readonly s: RunnerSettings<V>) {
    this.v = s.game.lastView;
    this.resumed = s.resumed ?? null;
  }

  /** The view as of the last reply. */
  get view(): V {
    return this.v;
  }

  /** Whether the next input is taken now. */
  get accepting(): boolean {
    return this.taking;
  }

  /** Resolves when the trial takes the next input (at once if it does now). */
  whenAccepting(): Promise<void> {
    return this.taking ? Promise.resolve() : new Promise((res) => this.waiters.push(res));
  }

  /** Draws `v` (plan, the seat's side of the screen, belief), keeping the keyboard focus where it was. */
  draw(v: V): void {
    this.v = v;
    const sc = this.s.screen;
    if (sc) {
      const key = focusedKey();
      sc.view.plan.update(v);
      this.s.seat.side(sc.view, v);
      sc.view.wait.disabled = !this.taking || v.finished;
      sc.belief?.render(this.s.game.lastBelief, this.s.game.lastLog);
      restoreFocus(key, (k) => findEntity(sc.view.plan, k, sc.view.side));
    }
    this.s.onDraw?.(v);
  }

  /** Takes the participant's next input (their think time counts from now); after any {@link hold}. */
  accept(): void {
    if (this.held > 0) {
      this.acceptLater = true;
      this.readyLater = performance.now();
      return;
    }
    this.take(performance.now());
  }

  /** Takes input with the think time counted from `readyAt`. */
  private take(readyAt: number): void {
    this.readyAt = readyAt;
    this.setTaking(true);
    for (const w of this.waiters.splice(0)) w();
  }

  /**
   * Refuses input while `work` runs (a guess checked and stored: it is kept before the next
   * input is taken), then takes it again if it was taken before or became due meanwhile.
   */
  async hold<T>(work: () => Promise<T>): Promise<T> {
    if (this.taking) {
      // The think time goes on through a guess: the next step's rt counts from when input
      // was first taken, the time spent on the guess included.
      this.acceptLater = true;
      this.readyLater = this.readyAt;
      this.setTaking(false);
    }
    this.held += 1;
    try {
      return await work();
    } finally {
      this.held -= 1;
      if (this.held === 0 && this.acceptLater && !this.v.finished && !this.s.stopped?.()) {
        this.acceptLater = false;
        this.take(this.readyLater);
      }
    }
  }

  /** Takes no more input (the trial ended or failed). */
  stop(): void {
    this.acceptLater = false;
    this.setTaking(false);
    this.s.screen?.menu.close(false);
  }

  private setTaking(on: boolean): void {
    this.taking = on;
    const sc = this.s.screen;
    if (sc) sc.view.wait.disabled = !on || this.v.finished;
    this.s.onAccepting?.(on);
    this.onTaking?.(on);
  }

  /** The plan element of an entity (for simulated clicks). */
  element(entity: Entity): Element | null {
    const sc = this.s.screen;
    return sc ? findEntity(sc.view.plan, entityKey(entity), sc.view.side) : null;
  }

  /** Opens the menu of what the participant clicked; resolves with the menu, or `null` if none opened. */
  async open(entity: Entity, anchor: DOMRect): Promise<HTMLElement | null> {
    const sc = this.s.screen;
    if (!this.taking || !sc) return null;
    const head = menuHeading(this.v, entity, sc.view.plan.names);
    if (!head) return null;
    const choices = await this.s.game.options(entity);
    if (!this.taking || this.s.stopped?.()) return null;
    const back = () => restoreFocus(entityKey(entity), (k) => findEntity(sc.view.plan, k, sc.view.side));
    sc.menu.open({ ...head, choices, anchor, restoreFocus: back });
    return sc.menu.root;
  }

  /**
   * Plays the choice and the rest of its walk, storing each step's row before the next.
   * Takes input again unless the episode is over (`finished`) or the trial gone
   * (`stopped`); a worker or storage failure rejects, with input still refused.
   */
  async choose(c: Choice): Promise<WalkEnd<V> | null> {
    if (!this.taking) return null;
    this.setTaking(false);
    return this.after(await playChoice(this.s.game, c, performance.now() - this.readyAt, this.hooks()));
  }

  /**
   * Starts taking input: first plays the steps that need none (the helper seat's warm-up, a
   * walk it chose before a reload), each row stored. Resolves with how that ended (`idle`:
   * input is taken now).
   */
  async start(): Promise<WalkEnd<V>> {
    if (this.s.seat.role === "helper" && this.v.busy && !this.v.finished) {
      this.setTaking(false);
      return this.after(await playOn(this.s.game, this.hooks()));
    }
    if (this.v.finished) {
      this.stop();
      return { end: "finished", view: this.v };
    }
    this.accept();
    return { end: "idle", view: this.v };
  }

  private after(walk: WalkEnd<V>): WalkEnd<V> {
    if (walk.end === "finished") this.stop();
    else if (walk.end !== "stopped") this.accept();
    return walk;
  }

  private hooks(): WalkHooks<V> {
    const s = this.s;
    const status = s.screen?.view.status;
    return {
      draw: (v) => this.draw(v),
      store: async (rec, think, v) => {
        // Rust makes the row (src/study/trial.rs); the page gives its clock's times.
        const away = this.resumed;
        const row = await s.game.stepRow(rec.step, { time_elapsed: Date.now() - s.startedAt - (s.awayMs ?? 0), rt: think, ...(away ? { away_ms: away.awayMs } : {}) });
        await s.store(row, v);
        this.resumed = null;
      },
      status: (text) => {
        if (status) status.textContent = text;
      },
      said: (rec, v) => s.seat.said(rec, v, s.screen?.view.plan.names.partner ?? "Your partner"),
      stepMs: s.stepMs,
      stopped: s.stopped,
    };
  }
}
