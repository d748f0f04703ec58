// The belief panel: what the helper thinks the main agent wants (the posterior's top goal
// predicates as bars, the particles and what rejected them), the move it chose with the
// terms of its value, and its event log (newest first) with an ARIA live region that
// announces the newest event. It only displays what Rust returns (BeliefView, LogEntry):
// no world rule is computed here.
import type { BeliefView, CandidateView, LogEntry } from "../core/types";
import { capital } from "../core/text";

function pct(p: number): string {
  return `${Math.round(Math.max(0, Math.min(1, p)) * 100)}%`;
}

function num(x: number): string {
  return Number.isFinite(x) ? (Math.abs(x) >= 100 ? x.toFixed(0) : x.toFixed(2)) : String(x);
}

/** A count of steps (L_M, L_H, and V, which weighs them): "1 step", "2.50 steps". */
function stepsOf(x: number): string {
  return `${num(x)} ${x === 1 ? "step" : "steps"}`;
}

function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls?: string, text?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

/**
 * What the helper is up to, in one sentence from its belief: waiting for hypotheses,
 * exploring (its move serves less than half of them) or helping with what most agree on.
 */
export function nowWords(b: BeliefView): string {
  const c = b.chosen;
  // Putting back needs no hypothesis: it is what the helper does when none wants the object.
  if (c?.back) return `Tidying up: ${c.text} (no hypothesis needs it where it is).`;
  if (b.rounds === 0) return "Waiting: no hypotheses yet, the helper needs to see what your actions change.";
  if (b.particles.length === 0) return `Waiting: its last proposal round (round ${b.rounds}) gave no hypothesis.`;
  if (b.alive === 0) return "Waiting: what you did rejected every hypothesis.";
  if (!c) return "Waiting: no move is worth its cost for the current hypotheses.";
  const share = pct(c.p);
  if (c.offer) return `Handing over: ${share} of its hypotheses need this object but disagree on where, so it brings it to you: ${c.text}.`;
  if (c.p < 0.5) return `Exploring: no confident hypothesis yet; it is fetching what ${share} of its hypotheses need: ${c.text}.`;
  return `Helping: ${share} of its hypotheses agree on this: ${c.text}.`;
}

/** At most this many log entries are drawn (the newest). */
const LOG_SHOWN = 60;

/** The panel's markup (one copy: the demo page and the jsPsych plugin's `show_belief`). */
const BELIEF_HTML = `
<h2 id="belief-heading">Helper's belief</h2>
<details id="belief-about" class="about-helper" open>
  <summary>What is the helper doing?</summary>
  <p>It never sees your goal. From what your actions change it proposes possible goals (<em>hypotheses</em>), drops those your actions contradict, and helps with what most of the rest agree on: it puts an object where they say, or hands it to you if they disagree on the place.</p>
</details>
<p id="helper-live" class="live" role="status" aria-live="polite"></p>
<p id="belief-none" class="muted" hidden>No belief: this helper does not infer goals.</p>
<div id="belief-body">
  <p id="belief-summary" class="muted"></p>
  <h3 id="posterior-heading">Most likely goal parts</h3>
  <p class="key muted" id="posterior-key">Each percentage is the <strong>share of the helper's live hypotheses that include this part</strong>. A hypothesis is a whole goal with several parts, so the shares add up to more than 100 %.</p>
  <ol id="posterior" class="posterior" aria-labelledby="posterior-heading"></ol>
  <h3>Chosen move</h3>
  <p id="belief-now" class="belief-now"></p>
  <div id="chosen" class="chosen"></div>
  <dl class="terms-key" id="terms-key">
    <dt>p(e)</dt><dd>share of hypotheses for which this move is part of the goal</dd>
    <dt>L_M</dt><dd>steps it saves you (the main agent)</dd>
    <dt>L_H</dt><dd>steps it costs the helper</dd>
    <dt>V</dt><dd>value of the move, in steps (weighted): high when likely, saving you much and cheap for the helper</dd>
  </dl>
  <figure class="f1">
    <svg id="f1-chart" class="f1-chart" role="img" aria-label="F1 of the helper's hypotheses against the true goal over the episode" xmlns="http://www.w3.org/2000/svg"></svg>
    <figcaption id="f1-caption">F1 over the episode: how well the helper's hypotheses match the true goal, which the helper never sees (1 = exactly the goal).<span class="f1-now"></span></figcaption>
  </figure>
  <details class="particles-box">
    <summary>Hypotheses (<span id="particles-count">0</span>)</summary>
    <ul id="particles" class="particles"></ul>
  </details>
</div>
<h3 id="events-heading">Helper's log <span class="muted">(newest first)</span></h3>
<ol id="events" class="events" aria-labelledby="events-heading"></ol>`;

/** Fills `root` (a `section.card.belief`) with the belief panel and returns it. */
export function mountBelief(root: HTMLElement): BeliefPanel {
  root.innerHTML = BELIEF_HTML;
  return new BeliefPanel(root);
}

export class BeliefPanel {
  private readonly root: HTMLElement;
  private readonly none: HTMLElement;
  private readonly body: HTMLElement;
  private readonly summary: HTMLElement;
  private readonly posterior: HTMLOListElement;
  private readonly chosen: HTMLElement;
  private readonly particlesCount: HTMLElement;
  private readonly particles: HTMLUListElement;
  private readonly events: HTMLOListElement;
  private readonly live: HTMLElement;
  private readonly now: HTMLElement;
  private nowText = "";
  private beliefSig = "";
  private logShown = -1;
  private logFirst = "";

  /** Reads the panel's parts inside `root` (see {@link mountBelief}). */
  constructor(root: HTMLElement) {
    const q = <T extends HTMLElement>(id: string): T => {
      const e = root.querySelector<T>(`#${id}`);
      if (!e) throw new Error(`belief panel: #${id} missing`);
      return e;
    };
    this.root = root;
    this.none = q("belief-none");
    this.body = q("belief-body");
    this.summary = q("belief-summary");
    this.posterior = q<HTMLOListElement>("posterior");
    this.chosen = q("chosen");
    this.particlesCount = q("particles-count");
    this.particles = q<HTMLUListElement>("particles");
    this.events = q<HTMLOListElement>("events");
    this.live = q("helper-live");
    this.now = q("belief-now");
  }

  /** Forgets what was drawn (a new episode): the next render redraws everything. */
  reset(): void {
    this.beliefSig = "";
    this.logShown = -1;
    this.logFirst = "";
    this.live.textContent = "";
    this.nowText = "";
    this.now.textContent = "";
  }

  /** Draws the belief (or the "no belief" note) and the log; cheap when nothing changed. */
  render(belief: BeliefView | null, log: readonly LogEntry[]): void {
    this.renderBelief(belief);
    this.nowText = belief ? nowWords(belief) : "";
    if (this.now.textContent !== this.nowText) this.now.textContent = this.nowText;
    this.renderLog(log);
  }

  private renderBelief(b: BeliefView | null): void {
    const sig = b === null ? "null" : JSON.stringify(b);
    if (sig === this.beliefSig) return;
    this.beliefSig = sig;
    this.root.dataset.belief = String(b !== null);
    this.none.hidden = b !== null;
    this.body.hidden = b === null;
    if (!b) {
      this.posterior.replaceChildren();
      this.particles.replaceChildren();
      this.chosen.replaceChildren();
      this.summary.textContent = "";
      return;
    }
    const total = b.particles.length;
    this.summary.textContent =
      total === 0
        ? b.rounds === 0
          ? "No hypotheses yet (the helper waits for the first proposals)."
          : `No hypotheses: proposal round ${b.rounds} gave none.`
        : `${b.alive} of ${total} hypotheses alive · ${b.rounds} proposal round${b.rounds === 1 ? "" : "s"}`;

    this.posterior.replaceChildren(
      ...b.posterior.map((r) => {
        const li = el("li", "post-row");
        li.dataset.text = r.text;
        li.dataset.p = String(r.p);
        li.dataset.pred = String(r.pred);
        const label = el("span", "post-text", r.text);
        const bar = el("span", "bar");
        bar.setAttribute("aria-hidden", "true");
        const fill = el("span", "fill");
        fill.style.width = pct(r.p);
        bar.append(fill);
        const share = el("span", "post-p", pct(r.p));
        li.append(label, bar, share);
        li.setAttribute("aria-label", `${r.text}: ${pct(r.p)} of the belief`);
        share.title = "share of the helper's belief (its hypotheses by weight) that includes this";
        return li;
      }),
    );
    if (!b.posterior.length)
      this.posterior.replaceChildren(el("li", "muted", b.rounds === 0 ? "No hypotheses yet: they come from what your first actions change." : "No live hypothesis, so no goal part."));

    this.chosen.replaceChildren(...this.candidate(b.chosen));

    this.particlesCount.textContent = String(total);
    this.particles.replaceChildren(
      ...b.particles.map((p) => {
        const li = el("li", p.alive ? "particle alive" : "particle rejected");
        li.dataset.alive = String(p.alive);
        li.dataset.weight = String(p.weight);
        // A live hypothesis shows its weight: under the soft filter none is rejected, it
        // loses weight when the main agent does what its plan does not contain.
        const state = el("span", "p-state", p.alive ? `alive · ${pct(p.weight)}` : "rejected");
        const goal = el("span", "p-goal", p.goal);
        li.append(state, " ", goal);
        if (!p.alive && p.rejected_by) li.append(el("span", "p-why", ` — rejected when the main agent did: ${p.rejected_by}`));
        return li;
      }),
    );
  }

  private candidate(c: CandidateView | null): Node[] {
    if (!c) return [el("span", "muted", "No move worth making: the helper waits.")];
    const what = el("p", "chosen-text", capital(c.text));
    const dl = el("dl", "terms");
    const term = (name: string, title: string, v: string) => {
      const dt = el("dt", undefined, name);
      dt.title = title;
      dl.append(dt, el("dd", undefined, v));
    };
    term("p(e)", "probability that the move is part of the goal", pct(c.p));
    // L_max is a placeholder for "no predicted plan gets there", not steps saved.
    term("L_M", "the main agent's cost saved", c.l_m_beyond_plans ? `beyond its predicted plans (counted as L_max = ${stepsOf(c.l_m)})` : stepsOf(c.l_m));
    term("L_H", "the helper's cost", stepsOf(c.l_h));
    // V = w_r·(L_M − L_H)·p − …: the weights have no unit, so V counts steps too.
    term("V", "value of the move, in steps saved (weighted)", stepsOf(c.value));
    return [what, dl];
  }

  private renderLog(log: readonly LogEntry[]): void {
    const first = log[0]?.text ?? "";
    if (log.length === this.logShown && first === this.logFirst && (log.length > 0 || this.events.dataset.now === this.nowText)) return;
    this.events.dataset.now = this.nowText;
    const grew = this.logShown >= 0 && log.length > this.logShown && first === this.logFirst;
    this.logShown = log.length;
    this.logFirst = first;
    const shown = log.slice(-LOG_SHOWN).reverse();
    if (!shown.length) {
      // Walks are logged when the helper arrives: say what it is up to meanwhile.
      const none = el("li", "muted", "No finished helper action yet.");
      if (this.nowText) none.append(" ", el("span", "ev-now", `Now: ${this.nowText}`));
      this.events.replaceChildren(none);
    } else {
      this.events.replaceChildren(
        ...shown.map((e) => {
          const li = el("li", "event");
          li.dataset.step = String(e.step);
          li.append(el("span", "ev-step", `Step ${e.step}`), " ", el("span", "ev-text", e.text));
          return li;
        }),
      );
    }
    // Announce only news (not the whole log of an episode that was just loaded or replayed).
    const newest = log[log.length - 1];
    if (grew && newest) this.live.textContent = `Step ${newest.step}: ${newest.text}`;
    else if (!newest) this.live.textContent = "";
  }
}
