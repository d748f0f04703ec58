/**
 * The demo's helper seat (`role=helper`): the visitor helps the built-in planner, which plays
 * the main agent towards a goal the visitor is never told. The worker's game is a seat game
 * ({@link MainGame} of a `HelperView`): every reply carries the scene and what the partner
 * did, in words, and nothing of the goal, so this module cannot show it by mistake. The
 * visitor may save guesses of the goal at any step (`trial/guess.ts`), kept here with their
 * step and scored only at the end. When the episode is over, the goal is revealed, the
 * visitor's steps are set against the main agent alone and against NOPA on the same episode
 * and seed, each played whole in a second worker (the `Rollout` of `owah run`), each guess's
 * F1 is drawn next to NOPA's F1 curve of that run (paper Fig. 4c), and the visitor can step
 * through what NOPA believed at each step where they acted (`seat-replay.ts`).
 *
 * @module
 */
import type { Choice, Guess, HelperView, LogEntry, StepRecord } from "../core/types";
import { message, steps } from "../core/text";
import { F1Chart } from "../plan/f1chart";
import { GuessBox, type SavedGuess } from "../trial/guess";
import { NopaWorker, type SeatGame } from "../worker/client";
import type { Position } from "../core/position";
import { GameDriver } from "./driver";
import { replayPosition } from "./resume";
import { BeliefReplay, type ReplayElements } from "./seat-replay";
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
  /** The guess box during play (#seat-guess). */
  guess: HTMLElement;
  /** The end card's F1 chart (#seat-f1-chart) and its caption (#seat-f1-caption). */
  chart: SVGSVGElement;
  chartCaption: HTMLElement;
  /** Each guess with its F1 (#seat-guesses). */
  guesses: HTMLOListElement;
  /** NOPA's belief where you acted (#seat-replay and its parts). */
  replay: ReplayElements;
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
  driver: GameDriver<HelperView, SeatGame> | null = null;
  private scorer: NopaWorker | null = null;
  private token = 0;
  private ended = false;
  private box: GuessBox | null = null;
  private readonly chart: F1Chart;
  private readonly replay: BeliefReplay;

  constructor(
    private readonly el: SeatElements,
    private readonly hooks: SeatHooks,
    private readonly workerUrl: URL,
  ) {
    this.chart = new F1Chart(el.chart, el.chartCaption);
    this.replay = new BeliefReplay(el.replay);
  }

  /** The guesses saved in this episode so far, oldest first. */
  get guesses(): readonly SavedGuess[] {
    return this.box?.saved ?? [];
  }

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
    this.el.guesses.replaceChildren();
    this.chart.reset();
    this.replay.reset();
    this.ended = false;
    this.box = null;
    this.el.guess.replaceChildren();
    const create = () => nw.seat.create(p.apartment, p.task, p.seed, "planner");
    let g = await create();
    if (t !== this.token) return null;
    let why: string | null = null;
    if (position) {
      this.hooks.status(`Replaying the link's ${steps(position.actions.length)}…`);
      why = await replayPosition(g, position, "helper");
      if (why) g = await create();
      if (t !== this.token) return null;
    }
    // The guess box asks the seat's game: its choices are the scene's, its check Rust's.
    const seat = g;
    const box = new GuessBox(this.el.guess, seat, { step: () => seat.lastView.step });
    await box.load();
    if (t !== this.token) return null;
    this.box = box;
    const d = new GameDriver<HelperView, SeatGame>(g, {
      mode: () => "play",
      speed: () => this.hooks.speed(),
      onView: (v) => this.show(v, false, p, t),
      onBelief: () => undefined,
      onRecord: (rec, v) => this.hooks.status(this.news(rec, v)),
      onStatus: (text) => this.hooks.status(text),
      onControls: () => this.hooks.controls(),
      // The end card holds the goal: an episode that has ended stays ended.
      mayStepBack: (v) => !v.finished,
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
    // A step back leaves the guesses given after it to a branch that is gone.
    this.box?.dropAfter(v.step);
    this.box?.setEnabled(!v.finished);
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

  /**
   * The end card: the goal revealed; your steps against alone and NOPA on this episode and
   * seed; each guess's F1 beside NOPA's F1 curve of that run; NOPA's belief where you acted.
   */
  private async end(v: HelperView, p: Params, t: number): Promise<void> {
    const d = this.driver;
    if (!d) return;
    const you = v.success ? v.step : v.max_steps;
    this.el.end.hidden = false;
    this.el.score.textContent = `You helped: ${steps(you)}. Playing the same episode alone and with NOPA…`;
    this.el.goal.textContent = "";
    // A guess whose check was under way when the last step came is scored with the rest.
    await this.box?.settled();
    if (t !== this.token) return;
    const saved = [...this.guesses];
    let scored: Guess[] = [];
    try {
      const goal = await d.game.revealedGoal();
      if (t !== this.token) return;
      this.el.goal.textContent = `Your partner's goal was: ${goal ?? "?"}`;
      scored = await d.game.scoreGuesses(saved.map((g) => ({ step: g.step, goal: g.goal })));
      if (t !== this.token) return;
      this.renderGuesses(saved, scored);
      void this.replayBelief(d, t);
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
      this.chart.render(nopa.f1, Math.max(v.step, nopa.f1.length), scored.map((g) => ({ step: g.step, f1: g.f1 })));
      this.el.chart.dataset.drawn = "true";
    } catch (e) {
      if (t === this.token) this.el.score.textContent = `You helped: ${steps(you)}. The comparison could not be played: ${message(e)}`;
    }
  }

  /** Each guess with its F1, in the order given. */
  private renderGuesses(saved: readonly SavedGuess[], scored: readonly Guess[]): void {
    if (!scored.length) {
      this.el.guesses.replaceChildren(Object.assign(document.createElement("li"), { textContent: "You saved no guess of the goal." }));
      return;
    }
    this.el.guesses.replaceChildren(
      ...scored.map((g, i) => {
        const li = document.createElement("li");
        li.dataset.step = String(g.step);
        li.dataset.f1 = String(g.f1);
        li.textContent = `Step ${g.step}: ${saved[i]?.text ?? "?"}: F1 ${g.f1.toFixed(2)}`;
        return li;
      }),
    );
  }

  /** NOPA's belief at each step where you acted, from the seat's game (Rust replays it). */
  private async replayBelief(d: GameDriver<HelperView, SeatGame>, t: number): Promise<void> {
    try {
      const points = await d.game.beliefReplay();
      if (t === this.token) this.replay.show(points);
    } catch (e) {
      if (t === this.token) this.replay.fail(`NOPA's belief could not be replayed: ${message(e)}`);
    }
  }
}
