/**
 * The trial screen of a study, one markup for both surfaces that run one: the experiment
 * page (`/experiment/`) and the jsPsych plugin (`nopa-owah/jspsych`). Floor plan with its
 * legend, the task card with the goal checklist (the main agent's seat) or the partner card
 * with what the partner did and Wait (the helper seat, which is never shown the goal), the
 * step line and status, and what each agent holds and did last. The partner is named as the
 * study names it (never by method, unless the researcher asks for it).
 *
 * @module
 */
import { SidePanel } from "../plan/panel";
import { Plan } from "../plan/plan";
import type { LogEntry } from "../core/types";
import { partnerNames } from "../plan/words";

const HTML = `
<section class="plan-wrap" aria-label="Floor plan">
  <div id="plan-box">
    <svg id="plan" role="group" aria-label="Floor plan of the apartment" xmlns="http://www.w3.org/2000/svg"></svg>
  </div>
  <p class="legend" aria-hidden="true">
    <span class="lg lg-you">Y</span> You
    <span data-part="legend-partner-item"><span class="lg lg-helper" data-part="legend-letter">P</span> <span data-part="legend-partner">Your partner</span> (by a dot: what it holds)</span>
    <span class="lg lg-on"></span> on
    <span class="lg lg-in"></span> inside
    <span class="lg lg-closed"></span> closed
    <span class="lg lg-open"></span> open
  </p>
</section>
<aside id="side" class="side" aria-label="Task and progress">
  <section class="card task-card" data-part="task-card">
    <h2 data-part="task-title">Task</h2>
    <p class="goal-text" data-part="goal-text">…</p>
    <ul class="goal" aria-label="Progress" data-part="goal"></ul>
  </section>
  <section class="card partner-card" data-part="partner-card" aria-label="What your partner did" hidden>
    <h2><span data-part="partner-title">Your partner</span> knows the task; you help</h2>
    <p class="partner-now" data-part="partner-now" aria-live="polite"></p>
    <p><button type="button" data-part="wait" aria-keyshortcuts="w" disabled>Wait (W)</button></p>
    <ol class="partner-log" reversed data-part="partner-log" aria-label="Everything it did, newest first"></ol>
  </section>
  <section class="card guess-card" data-part="guess-card" aria-label="Your guess of your partner's goal" hidden></section>
  <section class="card">
    <p class="step-line"><span id="step" data-part="step">Step 0</span> <span class="muted" data-part="step-max"></span></p>
    <div class="failure" data-part="failure" hidden><p>The steps for this episode are used up.</p></div>
    <p id="status" class="status" role="status" aria-live="polite" data-part="status"></p>
    <p data-part="hash" hidden></p>
  </section>
  <section class="card agents">
    <h2>Agents</h2>
    <dl>
      <dt class="whole"><span class="dot dot-you" aria-hidden="true"></span>You</dt>
      <dt class="sub">Holds</dt>
      <dd id="you-holds" data-part="you-holds">nothing</dd>
      <dt class="sub">Last action</dt>
      <dd class="last" data-part="you-last">—</dd>
      <dt class="whole" data-partner><span class="dot dot-helper" aria-hidden="true"></span><span data-part="partner-name">Your partner</span></dt>
      <dt class="sub" data-partner>Holds</dt>
      <dd data-part="helper-holds" data-partner>nothing</dd>
      <dt class="sub" data-partner>Last action</dt>
      <dd class="last" data-part="helper-last" data-partner>—</dd>
    </dl>
  </section>
</aside>`;

/** A mounted trial screen: the plan, the side panel and the elements the runner writes to. */
export interface TrialView {
  svg: SVGSVGElement;
  plan: Plan;
  panel: SidePanel;
  planBox: HTMLElement;
  side: HTMLElement;
  status: HTMLElement;
  youHolds: HTMLElement;
  /** The helper seat's Wait button (W). */
  wait: HTMLButtonElement;
  /** Where a helper-role trial with guesses mounts its guess box (`trial/guess.ts`); hidden otherwise. */
  guessCard: HTMLElement;
  /**
   * Names the partner everywhere it is shown (dot letter, legend, agents card, texts), and
   * seats the participant: `helper` shows the partner card instead of the task card, which
   * is emptied.
   */
  namePartner(name: string, helper?: boolean): void;
  /** The partner card: what the partner did last, and everything it did, newest first. */
  renderPartner(log: readonly LogEntry[]): void;
  /** Hides the partner (dot, legend, agents card) for a trial the participant plays alone. */
  setAlone(alone: boolean): void;
}

/** Fills `root` (a `.layout` container) with the trial screen. */
export function mountTrial(root: HTMLElement): TrialView {
  root.innerHTML = HTML;
  const part = <T extends HTMLElement>(name: string): T => {
    const e = root.querySelector<T>(`[data-part="${name}"]`);
    if (!e) throw new Error(`trial-view: part ${name} missing`);
    return e;
  };
  const svg = root.querySelector("svg")!;
  const panel = new SidePanel({
    step: part("step"),
    stepMax: part("step-max"),
    taskTitle: part("task-title"),
    goalText: part("goal-text"),
    goal: part<HTMLUListElement>("goal"),
    youHolds: part("you-holds"),
    youLast: part("you-last"),
    helperHolds: part("helper-holds"),
    helperLast: part("helper-last"),
    hash: part("hash"),
    failure: part("failure"),
  });
  const plan = new Plan(svg);
  return {
    svg,
    plan,
    panel,
    planBox: root.querySelector<HTMLElement>("#plan-box")!,
    side: root.querySelector<HTMLElement>("#side")!,
    status: part("status"),
    youHolds: part("you-holds"),
    wait: part<HTMLButtonElement>("wait"),
    guessCard: part("guess-card"),
    namePartner(name: string, helper = false) {
      const names = partnerNames(name, helper ? "helper" : "main");
      plan.names = names;
      panel.names = names;
      part("legend-letter").textContent = names.letter;
      part("partner-name").textContent = names.partner;
      part("legend-partner").textContent = names.partner;
      part("partner-title").textContent = names.partner;
      part("task-card").hidden = helper;
      part("partner-card").hidden = !helper;
      part("guess-card").hidden = true;
      part("guess-card").replaceChildren();
      if (helper) {
        // Nothing of a main seat's trial stays on a helper seat's screen.
        for (const k of ["task-title", "goal-text", "goal"]) part(k).replaceChildren();
        panel.reset();
        part("partner-log").replaceChildren();
        part("partner-now").textContent = "";
      }
    },
    renderPartner(log: readonly LogEntry[]) {
      const last = log.at(-1);
      part("partner-now").textContent = last ? `Step ${last.step}: ${last.text}` : `${plan.names.partner} has not done anything yet.`;
      const list = part("partner-log");
      if (list.childElementCount === log.length) return;
      list.replaceChildren(
        ...log
          .slice()
          .reverse()
          .map((e) => Object.assign(document.createElement("li"), { textContent: `${e.step}: ${e.text}` })),
      );
    },
    setAlone(alone: boolean) {
      plan.showPartner = !alone;
      part("legend-partner-item").hidden = alone;
      for (const e of root.querySelectorAll<HTMLElement>("[data-partner]")) e.hidden = alone;
    },
  };
}
