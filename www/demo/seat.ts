/**
 * The demo's helper seat (`role=helper`): the visitor helps the built-in planner, which plays
 * the main agent towards a goal the visitor is never told. The worker's game is a seat game
 * ({@link WorkerGame} of a `HelperView`): every reply carries the scene and what the partner
 * did, in words, and nothing of the goal, so this module cannot show it by mistake. When the
 * episode is over, the goal is revealed and the visitor's steps are set against the main agent
 * alone and against NOPA on the same episode and seed, each played whole in a second worker
 * (the `Rollout` of `owah run`).
 *
 * @module
 */
import type { Choice, HelperView, LogEntry, StepRecord } from "../core/nopa";
import { message, steps } from "../core/text";
import { NopaWorker, WorkerGame } from "../worker/client";
import type { Position } from "../core/position";
import { GameDriver } from "./driver";
import { replayPosition } from "./resume";
import type { Params } from "./url-state";

/** The seat's cards (the page's ids in brackets). */
export interface SeatElements {
  /** The partner card (#seat-card): shown only in the helper seat. */
  card: HTMLElement;
  /** What the partner did last (#partner-now). */
  partnerNow: HTMLElement;
  /** Everything it did, newest first (#partner-log). */
  partnerLog: HTMLOListElement;
  /** The end card (#seat-end). */
  end: HTMLElement;
  /** Its lines: your steps against alone and NOPA (#seat-score), the goal (#seat-goal). */
  score: HTMLElement;
  goal: HTMLElement;
}

/** What the seat asks of the page. */
export interface SeatHooks {
  /** Draws the plan and the side panel's agents from `v` (`fresh`: a new episode). */
  draw(v: HelperView, fresh: boolean): void;
  status(text: string): void;
  /** What can be pressed may have changed. */
  controls(): void;
  /** Steps per second while a walk goes on. */
  speed(): number;
}

/** How the visitor's help compares, on the same episode and seed. */
export interface SeatScore {
  /** Steps with the visitor helping (the step limit if the task was not done). */
  you: number;
  alone: number;
  nopa: number;
  success: boolean;
}

/** The helper seat of the demo: one game at a time. */
export class Seat {
  /** The driver of the seat's game, or `null` before one starts. */
  driver: GameDriver<HelperView> | null = null;
  private scorer: NopaWorker | null = null;
  private token = 0;
  private ended = false;

  constructor(
    private readonly el: SeatElements,
    private readonly hooks: SeatHooks,
    private readonly workerUrl: URL,
  ) {}

  /**
   * Starts the seat's game for `p` in `nw` (replacing the worker's game) and draws it; with
   * a link's `position` (the helper's actions) it first replays it there. Resolves with why
   * that position did not replay (the game then starts from step 0), else `null`.
   */
  async start(nw: NopaWorker, p: Params, position: Position | null = null): Promise<string | null> {
    this.dispose();
    const t = this.token;
    this.el.end.hidden = true;
    // The last episode's counts go with it (tests and tools read them from the card).
    for (const k of ["you", "alone", "nopa"]) delete this.el.end.dataset[k];
    this.ended = false;
    const create = () => WorkerGame.createSeat(nw, p.apartment, p.task, p.seed, "planner");
    let g = await create();
    if (t !== this.token) return null;
    let why: string | null = null;
    if (position) {
      this.hooks.status(`Replaying the link's ${steps(position.actions.length)}…`);
      why = await replayPosition(g, position, "helper");
      if (why) g = await create();
      if (t !== this.token) return null;
    }
    const d = new GameDriver<HelperView>(g, {
      mode: () => "play",
      speed: () => this.hooks.speed(),
      onView: (v) => this.show(v, false, p, t),
      onBelief: () => undefined,
      onRecord: (rec, v) => this.hooks.status(this.news(rec, v)),
      onStatus: (text) => this.hooks.status(text),
      onControls: () => this.hooks.controls(),
    });
    this.driver = d;
    this.show(g.lastView, true, p, t);
    this.hooks.status(
      position && !why
        ? `You are the helper, at step ${g.lastView.step} of the link. Your turn: click to help, or Wait (W).`
        : "You are the helper. Your partner starts; watch what it does, then click to help.",
    );
    // The 2-step warm-up plays by itself (the helper waits in it, as every helper does).
    d.pump();
    return why;
  }

  /** Queues a choice of the visitor's (the helper's action). */
  choose(c: Choice): void {
    this.driver?.choose(c);
  }

  /** Stops the seat's game: later replies are dropped. */
  dispose(): void {
    // A start still waiting for the worker is dropped too.
    this.token += 1;
    this.driver?.dispose();
    this.driver = null;
  }

  /** The plan, the partner card and, once over, the end card. */
  private show(v: HelperView, fresh: boolean, p: Params, t: number): void {
    this.hooks.draw(v, fresh);
    this.renderPartner(v.partner);
    if (v.finished && !this.ended) {
      this.ended = true;
      void this.end(v, p, t);
    }
  }

  private renderPartner(log: readonly LogEntry[]): void {
    const last = log.at(-1);
    this.el.partnerNow.textContent = last ? `Step ${last.step}: ${last.text}` : "Your partner has not done anything yet.";
    if (this.el.partnerLog.childElementCount === log.length) return;
    this.el.partnerLog.replaceChildren(
      ...log
        .slice()
        .reverse()
        .map((e) => Object.assign(document.createElement("li"), { textContent: `${e.step}: ${e.text}` })),
    );
  }

  /** The status line after a step: what the partner did, or whose turn it is. */
  private news(rec: StepRecord, v: HelperView): string {
    const last = v.partner.at(-1);
    const said = last && last.step === rec.step ? `${last.text} ` : "";
    if (v.finished) return v.success ? "The task is done." : "Out of steps.";
    return v.busy ? `${said}…` : `${said}Your turn: click to help, or Wait (W).`;
  }

  /** The end card: the goal revealed, and your steps against alone and NOPA on this episode and seed. */
  private async end(v: HelperView, p: Params, t: number): Promise<void> {
    const d = this.driver;
    if (!d) return;
    const you = v.success ? v.step : v.max_steps;
    this.el.end.hidden = false;
    this.el.score.textContent = `You helped: ${steps(you)}. Playing the same episode alone and with NOPA…`;
    this.el.goal.textContent = "";
    try {
      const goal = await d.game.revealedGoal();
      if (t !== this.token) return;
      this.el.goal.textContent = `Your partner's goal was: ${goal ?? "?"}`;
      this.scorer ??= NopaWorker.start(this.workerUrl);
      await this.scorer.ready;
      const [alone, nopa] = await Promise.all([
        this.scorer.playEpisode(p.apartment, p.task, p.seed, "none"),
        this.scorer.playEpisode(p.apartment, p.task, p.seed, "nopa"),
      ]);
      if (t !== this.token) return;
      const s: SeatScore = { you, alone: alone.length, nopa: nopa.length, success: v.success };
      this.el.score.textContent = `You helped: ${steps(s.you)}${s.success ? "" : " (the task was not done)"} (alone ${s.alone}, with NOPA ${s.nopa}).`;
      Object.assign(this.el.end.dataset, { you: String(s.you), alone: String(s.alone), nopa: String(s.nopa) });
    } catch (e) {
      if (t === this.token) this.el.score.textContent = `You helped: ${steps(you)}. The comparison could not be played: ${message(e)}`;
    }
  }
}
