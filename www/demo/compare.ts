// "Compare with": a second game on the same apartment, task and seed with another helper,
// in a second worker, played by the built-in planner (watch mode) in lock-step with the
// page's game: after each step of the page's game it plays one step, and it steps back
// when the page's game does. Once the page's game is over it plays on (at the page's
// speed) until it is finished too, so both step counts can be read. A small copy of the
// floor plan (the same renderer, inert) shows its state.
import type { HelperKind, TaskType, View } from "../core/types";
import { Plan } from "../plan/plan";
import { NopaWorker, type MainGame } from "../worker/client";
import { byId } from "../core/dom";
import { capital, message } from "../core/text";

export interface CompareEpisode {
  apartment: number;
  task: TaskType;
  seed: number;
}

export class Compare {
  private readonly card = byId<HTMLElement>("compare");
  private readonly title = byId<HTMLElement>("compare-title");
  private readonly stepEl = byId<HTMLElement>("compare-step");
  private readonly result = byId<HTMLElement>("compare-result");
  private readonly last = byId<HTMLElement>("compare-last");
  private readonly mainSteps = byId<HTMLElement>("compare-main");
  private readonly plan: Plan;
  private nw: NopaWorker | null = null;
  private game: MainGame | null = null;
  private helper: HelperKind | null = null;
  private titles = new Map<string, string>();
  private token = 0;
  private inFlight = false;
  private timer: ReturnType<typeof setTimeout> | null = null;
  /** The page's game: its step, and whether it is over. */
  private target = 0;
  private mainOver = false;
  private mainView: View | null = null;
  private readonly speed: () => number;

  constructor(speed: () => number, private readonly workerUrl: URL) {
    this.speed = speed;
    this.plan = new Plan(document.getElementById("compare-plan") as unknown as SVGSVGElement);
    this.plan.stepMs = 0;
  }

  /** Helper titles, for the card's heading. */
  setTitles(t: { id: string; title: string }[]): void {
    this.titles = new Map(t.map((h) => [h.id, h.title]));
  }

  /** The helper compared with, or `null`. */
  get with(): HelperKind | null {
    return this.helper;
  }

  /**
   * Starts (or stops, with `helper === null`) the second game for `ep`; it then follows
   * the page's game from step 0.
   */
  async reset(ep: CompareEpisode, helper: HelperKind | null): Promise<void> {
    const token = ++this.token;
    this.stopTimer();
    this.helper = helper;
    this.game = null;
    this.inFlight = false;
    this.card.hidden = helper === null;
    this.card.dataset.state = "starting";
    if (helper === null) {
      this.nw?.terminate();
      this.nw = null;
      return;
    }
    this.title.textContent = `Compare with ${this.titles.get(helper) ?? helper}`;
    this.stepEl.textContent = "Step 0";
    this.result.textContent = "Starting…";
    this.last.textContent = "—";
    if (!this.nw) this.nw = NopaWorker.start(this.workerUrl);
    const nw = this.nw;
    let g: MainGame;
    let v: View;
    try {
      await nw.ready;
      g = await nw.main.create(ep.apartment, ep.task, ep.seed, helper);
      v = (await g.setAutopilot(true)).view;
    } catch (e) {
      if (token === this.token) this.fail(e);
      return;
    }
    if (token !== this.token) return;
    this.game = g;
    const box = this.card.querySelector<HTMLElement>(".compare-plan-box");
    this.plan.draw(v, { width: Math.max(240, box?.clientWidth ?? 320), height: 260 });
    this.render(v);
    this.pump();
  }

  /** The page's game moved: the second game follows to the same step (or plays on to its end if `over`). */
  follow(v: View): void {
    this.mainView = v;
    this.target = v.step;
    this.mainOver = v.finished;
    this.renderMain();
    this.pump();
  }

  private stopTimer(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }

  private pump(): void {
    const g = this.game;
    if (!g || this.inFlight || this.timer !== null) return;
    const v = g.lastView;
    if (v.step > this.target && !this.mainOver) {
      void this.rewind(g, this.target);
      return;
    }
    if (v.finished) return;
    if (v.step < this.target) {
      void this.stepOnce(g);
    } else if (this.mainOver) {
      // Playing on by itself: at the page's speed.
      this.timer = setTimeout(() => {
        this.timer = null;
        const g2 = this.game;
        if (g2 === g && !this.inFlight) void this.stepOnce(g);
      }, 1000 / Math.max(1, this.speed()));
    }
  }

  private async stepOnce(g: MainGame): Promise<void> {
    this.inFlight = true;
    let v: View;
    try {
      v = (await g.exchange([], true)).view;
    } catch (e) {
      if (g === this.game) this.fail(e);
      return;
    } finally {
      if (g === this.game) this.inFlight = false;
    }
    if (g !== this.game) return;
    this.plan.update(v);
    this.render(v);
    this.pump();
  }

  /** Goes back to step `n` (replaying its recording, in one go). */
  private async rewind(g: MainGame, n: number): Promise<void> {
    const token = this.token;
    this.inFlight = true;
    let g2: MainGame;
    let v: View;
    try {
      const json = await g.recordingJson();
      // A reset came meanwhile: its game must not be replaced by this replay.
      if (token !== this.token || g !== this.game) return;
      g2 = await this.nw!.main.fromRecording(json, n);
      v = (await g2.setAutopilot(true)).view;
    } catch (e) {
      if (token === this.token) {
        this.inFlight = false;
        this.fail(e);
      }
      return;
    }
    if (token !== this.token) return;
    this.inFlight = false;
    this.game = g2;
    this.plan.update(v);
    this.render(v);
    this.pump();
  }

  private fail(e: unknown): void {
    this.card.dataset.state = "error";
    this.result.textContent = `Could not run the second game: ${message(e)}`;
  }

  private render(v: View): void {
    this.stepEl.textContent = `Step ${v.step}`;
    this.card.dataset.step = String(v.step);
    this.card.dataset.state = v.success ? "success" : v.finished ? "failed" : "running";
    this.result.textContent = v.success
      ? `Task complete in ${v.step} step${v.step === 1 ? "" : "s"}.`
      : v.finished
        ? `Out of steps: not done after ${v.step} steps.`
        : this.mainOver
          ? "Still playing…"
          : "Playing in step with the main game.";
    const h = v.agents[1]?.last;
    this.last.textContent = h ? (h.ok ? capital(h.text) : `${capital(h.text)} — failed: ${h.why ?? "?"}`) : "—";
    this.renderMain();
  }

  private renderMain(): void {
    const v = this.mainView;
    if (!v) return;
    const who = this.titles.get(v.helper) ?? v.helper;
    this.mainSteps.dataset.step = String(v.step);
    this.mainSteps.textContent = v.success
      ? `Main game (${who}): task complete in ${v.step} step${v.step === 1 ? "" : "s"}.`
      : v.finished
        ? `Main game (${who}): out of steps after ${v.step}.`
        : `Main game (${who}): step ${v.step}.`;
  }
}
