/**
 * Drives one {@link MainGame}: the visitor's input queue and the loop that talks to the
 * worker. At most one request is in flight; what the visitor does meanwhile (choices,
 * Stop, mode switches, Step presses) waits in the queue and goes with the next tick, in
 * order, so nothing is lost and the page redraws from the view that comes back. When the
 * world should play on by itself (a walk in Play mode, Play pressed in Watch mode) it
 * ticks at the page's speed. The worker decides everything: the driver only sends inputs
 * and hands the replies to its {@link DriverHooks}. It touches no DOM.
 *
 * ```ts
 * const driver = new GameDriver(game, { mode: () => mode, speed: () => speed, onView, onBelief, onRecord, onStatus, onControls });
 * driver.choose(choice);       // Play mode: queue a choice and play its first step
 * driver.play();               // Watch mode: the planner plays on
 * driver.dispose();            // a new episode replaces this one: later replies are dropped
 * ```
 *
 * @module
 */
import type { Choice, StepRecord, View } from "../core/types";
import type { AnyView, Input, MainGame, TickResult } from "../worker/client";
import type { Mode } from "./url-state";
import type { PlayedGame } from "../worker/client";
import { message } from "../core/text";

/** What the driver asks of the page, and tells it. */
export interface DriverHooks<V extends AnyView = View, G extends PlayedGame<V> = MainGame & PlayedGame<V>> {
  /** The page's mode now. */
  mode(): Mode;
  /** Steps per second when the world plays on. */
  speed(): number;
  /** A reply brought a fresh view: after a tick, or after a step back (`back`). */
  onView(v: V, back: boolean): void;
  /** The helper's belief, log and F1 of that reply are in the game's `last*` getters. */
  onBelief(g: G): void;
  /** A step was played (and no choice sent with it was refused). */
  onRecord(rec: StepRecord, v: V): void;
  /** A line for the status bar. */
  onStatus(text: string): void;
  /** What can be pressed may have changed ({@link GameDriver.running}, the step count, the game over). */
  onControls(): void;
  /**
   * Whether a Step back may still be sent from view `v` (default: always). Asked when it is
   * sent, not when it is pressed: the step in flight at the press may be the one that ends
   * the episode (the helper seat's end card reveals the goal, and must not be stepped back into).
   */
  mayStepBack?(v: V): boolean;
}

/** An input waiting for the next tick. */
interface Queued {
  input: Input;
  /** The menu label of a choice, for "Can't …" messages. */
  label?: string;
}

/**
 * The input queue and tick loop of one game (see the module comment): the main agent's
 * seat (`V` = {@link View}) or the helper seat (a `HelperView`, where Play mode's
 * choices are the helper's and the world plays on while the warm-up or a walk goes on).
 */
export class GameDriver<V extends AnyView = View, G extends PlayedGame<V> = MainGame & PlayedGame<V>> {
  /** The game driven. */
  readonly game: G;
  private readonly hooks: DriverHooks<V, G>;
  private v: V;
  private queue: Queued[] = [];
  /** Steps asked for (a choice in Play mode, a Step press, the timer) and not yet sent. */
  private stepsWanted = 0;
  /** Step back presses not yet sent (each goes alone, before any queued input). */
  private backsWanted = 0;
  private sending = false;
  private sentAt = 0;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private on = false;
  private disposed = false;

  /** Drives `game` from its last view; sends nothing until asked. */
  constructor(game: G, hooks: DriverHooks<V, G>) {
    this.game = game;
    this.hooks = hooks;
    this.v = game.lastView;
  }

  /** The view of the last reply. */
  get view(): V {
    return this.v;
  }

  /** Watch mode: the planner plays on by itself (Play pressed, not paused). */
  get running(): boolean {
    return this.on;
  }

  /** Whether a request is on its way to the worker. */
  get inFlight(): boolean {
    return this.sending;
  }

  /** Whether a choice waits in the queue and no Stop came after it. */
  choicePending(): boolean {
    for (let i = this.queue.length - 1; i >= 0; i--) {
      const k = this.queue[i]!.input.kind;
      if (k === "choose") return true;
      if (k === "cancel") return false;
    }
    return false;
  }

  /**
   * Play mode: queues `c` and asks for a step; `false` (with a status line) in Watch mode.
   * A refused choice comes back as "Can't …" in the status line.
   */
  choose(c: Choice): boolean {
    if (this.hooks.mode() === "watch") {
      this.hooks.onStatus("Watch mode is on: switch to Play to choose what you do.");
      return false;
    }
    this.hooks.onStatus(this.sending ? `${c.label} (queued)…` : `${c.label}…`);
    this.submit({ input: { kind: "choose", action: c.action }, label: c.label }, true);
    return true;
  }

  /** Play mode: cancels the walk in progress (or the choice still on its way to the worker). */
  stop(): void {
    if (this.hooks.mode() === "watch") return;
    this.submit({ input: { kind: "cancel" } }, false);
  }

  /** Tells the worker the mode changed (watch: the planner plays the main agent); stops playing on. */
  setAutopilot(on: boolean): void {
    this.on = false;
    this.stepsWanted = 0;
    this.submit({ input: { kind: "autopilot", on } }, false);
  }

  /** Watch mode: the planner plays on, one step per tick at the page's speed. */
  play(): void {
    if (this.hooks.mode() !== "watch" || this.v.finished) return;
    this.on = true;
    this.hooks.onControls();
    this.hooks.onStatus("The planner is playing…");
    this.submit(null, true);
  }

  /** Watch mode: stops playing on. */
  pause(): void {
    if (!this.on) return;
    this.on = false;
    this.stopTimer();
    this.hooks.onControls();
    if (!this.v.finished) this.hooks.onStatus("Paused. Play goes on, Step plays one step.");
  }

  /** Watch mode: plays one step (and stops playing on). */
  stepOnce(): void {
    if (this.hooks.mode() !== "watch" || this.v.finished) return;
    this.on = false;
    this.hooks.onControls();
    this.submit(null, true);
  }

  /** Undoes the visitor's last choice (a whole walk, or one action; one step in Watch mode) exactly; stops playing on. */
  stepBack(): void {
    if (this.v.step === 0) return;
    this.on = false;
    this.stopTimer();
    // Steps still waiting are dropped; choices already queued go with the next tick.
    this.stepsWanted = 0;
    this.backsWanted += 1;
    this.hooks.onControls();
    this.pump();
  }

  /** Stops the timer of a step to come (input still queued goes with the next {@link pump}). */
  stopTimer(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }

  /** Sends what is queued, or (if the world should play on) schedules the next step. */
  pump(): void {
    if (this.disposed || this.sending) return;
    if (this.backsWanted > 0) {
      void this.back();
      return;
    }
    if (this.queue.length || this.stepsWanted > 0) {
      void this.exchange();
      return;
    }
    if (this.playsOn()) this.schedule();
  }

  /** Drops the queue and the timer; replies still on their way are ignored. */
  dispose(): void {
    this.disposed = true;
    this.queue = [];
    this.stepsWanted = 0;
    this.backsWanted = 0;
    this.on = false;
    this.stopTimer();
  }

  private submit(q: Queued | null, step: boolean): void {
    if (q) this.queue.push(q);
    if (step) this.stepsWanted += 1;
    this.stopTimer();
    this.pump();
  }

  /** Whether steps should follow each other by themselves: a walk in Play mode, or Play pressed in Watch mode. */
  private playsOn(): boolean {
    const v = this.v;
    if (v.finished || !v.busy) return false;
    // The helper seat's view has no watch mode: its world plays on whenever it is busy.
    return this.hooks.mode() === "play" ? !("autopilot" in v && v.autopilot) : this.on;
  }

  private schedule(): void {
    if (this.timer !== null) return;
    const delay = Math.max(0, 1000 / this.hooks.speed() - (performance.now() - this.sentAt));
    this.timer = setTimeout(() => {
      this.timer = null;
      if (this.playsOn() && this.stepsWanted === 0) this.stepsWanted = 1;
      this.pump();
    }, delay);
  }

  private async exchange(): Promise<void> {
    const sent = this.queue.splice(0);
    const step = this.stepsWanted > 0;
    if (step) this.stepsWanted -= 1;
    this.sending = true;
    this.sentAt = performance.now();
    let r: TickResult<V>;
    try {
      r = await this.game.exchange(
        sent.map((q) => q.input),
        step,
      );
    } catch (e) {
      if (!this.disposed) {
        this.hooks.onStatus(`Error: ${message(e)}`);
        console.error(e);
      }
      return;
    } finally {
      this.sending = false;
    }
    if (this.disposed) return;
    let refused: string | null = null;
    r.applied.forEach((res, i) => {
      const q = sent[i];
      if (!res.ok && q?.input.kind === "choose") refused = `Can't ${(q.label ?? "do that").toLowerCase()}: ${res.error}.`;
    });
    this.v = r.view;
    this.hooks.onView(r.view, false);
    this.hooks.onBelief(this.game);
    if (refused) this.hooks.onStatus(refused);
    else if (r.record) this.hooks.onRecord(r.record, r.view);
    else if (sent.some((q) => q.input.kind === "cancel") && this.hooks.mode() === "play") this.hooks.onStatus("Stopped. What next?");
    if (r.view.finished) {
      this.on = false;
      this.stepsWanted = 0;
    }
    this.hooks.onControls();
    this.pump();
  }

  private async back(): Promise<void> {
    this.backsWanted -= 1;
    if (this.hooks.mayStepBack && !this.hooks.mayStepBack(this.v)) {
      this.backsWanted = 0;
      this.hooks.onControls();
      this.pump();
      return;
    }
    this.sending = true;
    let step: number;
    try {
      step = (await this.game.stepBack()).step;
    } catch (e) {
      this.sending = false;
      if (!this.disposed) this.hooks.onStatus(`Could not step back: ${message(e)}`);
      this.pump();
      return;
    }
    this.sending = false;
    if (this.disposed) return;
    this.v = this.game.lastView;
    this.hooks.onView(this.v, true);
    this.hooks.onBelief(this.game);
    this.hooks.onStatus(`Stepped back to step ${step}.`);
    this.hooks.onControls();
    this.pump();
  }
}
