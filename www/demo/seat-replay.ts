/**
 * The helper seat's end card, part two: "step through what NOPA believed at each point where
 * you acted". The points come from Rust once the episode is over (`beliefReplay`: a fresh
 * NOPA watching the main agent of this very episode, as played); this module only pages
 * through them with Previous and Next.
 *
 * @module
 */
import type { BeliefPoint } from "../core/types";

/** The replay's elements (the page's ids in brackets). */
export interface ReplayElements {
  /** The whole part (#seat-replay): `data-index`, `data-count` and `data-step` say where it is. */
  box: HTMLElement;
  prev: HTMLButtonElement;
  next: HTMLButtonElement;
  /** "Step 12 (3 of 9)" (#replay-where). */
  where: HTMLElement;
  /** What you did there, and what NOPA would have done (#replay-you, #replay-nopa). */
  you: HTMLElement;
  nopa: HTMLElement;
  /** NOPA's top hypotheses with their weights (#replay-hyps), and its F1 then (#replay-f1). */
  hyps: HTMLOListElement;
  f1: HTMLElement;
}

export class BeliefReplay {
  private points: BeliefPoint[] = [];
  private at = 0;

  constructor(private readonly el: ReplayElements) {
    el.prev.addEventListener("click", () => this.go(this.at - 1));
    el.next.addEventListener("click", () => this.go(this.at + 1));
  }

  /** Hides the part and forgets the points (a new episode). */
  reset(): void {
    this.points = [];
    this.el.box.hidden = true;
    for (const k of ["index", "count", "step"]) delete this.el.box.dataset[k];
  }

  /** Shows `points` from the first one. */
  show(points: BeliefPoint[]): void {
    this.points = points;
    this.el.box.hidden = false;
    this.el.box.dataset.count = String(points.length);
    this.go(0);
  }

  /** Says why there is nothing to step through. */
  fail(why: string): void {
    this.points = [];
    this.el.box.hidden = false;
    this.el.box.dataset.count = "0";
    this.el.where.textContent = why;
    this.clear();
  }

  private clear(): void {
    this.el.you.textContent = "";
    this.el.nopa.textContent = "";
    this.el.f1.textContent = "";
    this.el.hyps.replaceChildren();
    this.el.prev.disabled = true;
    this.el.next.disabled = true;
  }

  private go(i: number): void {
    const n = this.points.length;
    const p = this.points[i];
    if (!p) {
      if (!n) {
        this.el.where.textContent = "You did not choose an action in this episode.";
        this.clear();
      }
      return;
    }
    this.at = i;
    Object.assign(this.el.box.dataset, { index: String(i), step: String(p.step) });
    this.el.where.textContent = `Step ${p.step} (${i + 1} of ${n})`;
    this.el.you.textContent = `You: ${p.you}.`;
    this.el.nopa.textContent = `NOPA would have: ${p.nopa}${p.nopa === p.you ? " (the same)" : ""}.`;
    this.el.hyps.replaceChildren(
      ...p.hypotheses.map((h) => Object.assign(document.createElement("li"), { textContent: `${h.goal} (${Math.round(h.weight * 100)} %)` })),
    );
    this.el.f1.textContent = `NOPA's F1 then: ${p.f1.toFixed(2)} (${p.alive} of ${p.particles} hypotheses alive).`;
    this.el.f1.dataset.f1 = String(p.f1);
    this.el.prev.disabled = i === 0;
    this.el.next.disabled = i === n - 1;
  }
}
