// The F1-over-time chart of the belief panel: after each step, how well the helper's live
// hypotheses match the true goal (the mean F1 of their goal predicates against the true
// goal's, computed in Rust: `Game.f1()`), drawn as an SVG line, x = step, y = 0..1. The
// helper seat's end card draws a person's guesses on it too: each guess's F1 (from Rust's
// `scoreGuesses`) holds from the step it was given until the next one, a stepped line.
import { svgEl as el } from "../core/dom";

const W = 300;
const H = 120;
const L = 28;
const R = 8;
const T = 8;
const B = 22;

/** A person's guess on the chart: the step it was given at and its F1. */
export interface GuessPoint {
  step: number;
  f1: number;
}

export class F1Chart {
  private readonly svg: SVGSVGElement;
  private readonly caption: HTMLElement;
  private sig = "";

  constructor(svg: SVGSVGElement, caption: HTMLElement) {
    this.svg = svg;
    this.caption = caption;
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  }

  /** Forgets what was drawn. */
  reset(): void {
    this.sig = "";
    this.render([], 0);
  }

  /**
   * Draws `f1` (one value per step played, from step 1; `null` where the helper had no
   * belief yet, left out of the line) with the x axis up to `step` (at least 10 steps wide),
   * and, if given, a person's guesses, each held until the next one or `step`.
   */
  render(f1: readonly (number | null)[], step: number, guesses: readonly GuessPoint[] = []): void {
    const n = Math.max(10, step, f1.length, ...guesses.map((g) => g.step));
    const sig = `${n}|${f1.join(",")}|${guesses.map((g) => `${g.step}:${g.f1}`).join(",")}`;
    if (sig === this.sig) return;
    this.sig = sig;
    const x = (s: number) => L + (s / n) * (W - L - R);
    const y = (v: number) => T + (1 - Math.max(0, Math.min(1, v))) * (H - T - B);
    const svg = this.svg;
    svg.replaceChildren();
    const axes = el("g", { class: "f1-axes" }, svg);
    for (const v of [0, 0.5, 1]) {
      el("line", { x1: L, x2: W - R, y1: y(v), y2: y(v), class: v === 0 ? "f1-axis" : "f1-grid" }, axes);
      const t = el("text", { x: L - 4, y: y(v), class: "f1-tick", "text-anchor": "end" }, axes);
      t.textContent = String(v);
    }
    el("line", { x1: L, x2: L, y1: T, y2: H - B, class: "f1-axis" }, axes);
    const t0 = el("text", { x: L, y: H - B + 13, class: "f1-tick", "text-anchor": "start" }, axes);
    t0.textContent = "step 0";
    const tn = el("text", { x: W - R, y: H - B + 13, class: "f1-tick", "text-anchor": "end" }, axes);
    tn.textContent = `step ${n}`;
    const pts = f1.flatMap((v, i) => (v === null ? [] : [`${x(i + 1).toFixed(1)},${y(v).toFixed(1)}`]));
    if (pts.length) el("polyline", { points: pts.join(" "), class: "f1-line" }, svg);
    const known = f1.filter((v): v is number => v !== null);
    const last = f1[f1.length - 1];
    if (last !== undefined && last !== null) el("circle", { cx: x(f1.length), cy: y(last), r: 3, class: "f1-dot" }, svg);
    svg.dataset.points = String(known.length);
    svg.dataset.last = last === undefined || last === null ? "" : String(last);
    const words =
      last === undefined || last === null
        ? "no steps yet"
        : `F1 ${last.toFixed(2)} after step ${f1.length}` +
          (known.length > 1 ? `, highest ${Math.max(...known).toFixed(2)}` : "");
    let label = `F1 of the helper's hypotheses against the true goal over the episode: ${words}`;
    if (guesses.length) {
      const held = guesses.flatMap((g, k) => {
        const to = guesses[k + 1]?.step ?? Math.max(step, g.step);
        return [`${x(g.step).toFixed(1)},${y(g.f1).toFixed(1)}`, `${x(to).toFixed(1)},${y(g.f1).toFixed(1)}`];
      });
      el("polyline", { points: held.join(" "), class: "f1-you" }, svg);
      for (const g of guesses) el("circle", { cx: x(g.step), cy: y(g.f1), r: 3, class: "f1-you-dot" }, svg);
      label += `; your guesses: ${guesses.map((g) => `F1 ${g.f1.toFixed(2)} from step ${g.step}`).join(", ")}`;
    }
    svg.dataset.guesses = String(guesses.length);
    svg.setAttribute("aria-label", label);
    this.caption.dataset.last = svg.dataset.last;
    const now = this.caption.querySelector<HTMLElement>(".f1-now");
    if (now) now.textContent = last === undefined || last === null ? "" : ` Now: F1 ${last.toFixed(2)} of 1.`;
  }
}
