/**
 * The side panel of a game: the step counter, the task and its goal checklist, what each
 * agent holds and did last, the state hash and the out-of-steps note; and
 * {@link stepMessage}, what the status line says about a step. Everything shown comes from
 * the {@link View} (and {@link StepRecord}) the worker sent: no world rule is computed here.
 *
 * @module
 */
import type { HelperView, SceneView, StepRecord, View } from "../core/types";
import { capital } from "../core/text";
import { HELPER_NAMES, type AgentNames } from "./words";

/** The elements {@link SidePanel} draws into (the page's ids in brackets). */
export interface PanelElements {
  /** "Step n" (#step). */
  step: HTMLElement;
  /** "of max" (#step-max). */
  stepMax: HTMLElement;
  /** The task's title (#task-title). */
  taskTitle: HTMLElement;
  /** The goal in words (#goal-text). */
  goalText: HTMLElement;
  /** The goal checklist (#goal). */
  goal: HTMLUListElement;
  /** The main agent's hands, as buttons that open the object's menu (#you-holds). */
  youHolds: HTMLElement;
  /** The main agent's last action (#you-last). */
  youLast: HTMLElement;
  /** The helper's hands (#helper-holds). */
  helperHolds: HTMLElement;
  /** The helper's last action (#helper-last). */
  helperLast: HTMLElement;
  /** The world state's hash (#hash). */
  hash: HTMLElement;
  /** Both agents' last actions in one line, kept in view on phones (#now-last). */
  nowLast?: HTMLElement;
  /** Shown once the episode ended without success (#failure). */
  failure: HTMLElement;
}

type Last = View["agents"][number]["last"];

/** Draws a game's {@link View} into the side panel; unchanged parts are left alone (focus stays). */
export class SidePanel {
  private readonly el: PanelElements;
  private goalSig = "";
  /** What the other agent is called in the one-line summary. */
  names: AgentNames = HELPER_NAMES;

  constructor(el: PanelElements) {
    this.el = el;
  }

  /** Forgets what it drew of the goal, so the next {@link SidePanel.render} draws it again (the helper seat emptied it). */
  reset(): void {
    this.goalSig = "";
  }

  /** Shows `v`. */
  render(v: View): void {
    const el = this.el;
    el.step.textContent = `Step ${v.step}`;
    el.stepMax.textContent = `of ${v.max_steps}`;
    el.taskTitle.textContent = v.task_title;
    if (el.goalText.textContent !== v.goal_text) el.goalText.textContent = v.goal_text;
    this.renderGoal(v);
    const [me, helper] = v.agents;
    renderHands(el.youHolds, v, me?.hands ?? [null, null], true);
    renderHands(el.helperHolds, v, helper?.hands ?? [null, null], false);
    renderLast(el.youLast, me?.last ?? null);
    renderLast(el.helperLast, helper?.last ?? null);
    if (el.nowLast) {
      const words = (l: Last) => (l ? `${capital(l.text)}${l.ok ? "" : " (failed)"}` : "—");
      el.nowLast.textContent = `Step ${v.step} · You: ${words(me?.last ?? null)} · ${this.names.partner}: ${words(helper?.last ?? null)}`;
    }
    el.hash.textContent = v.hash;
    el.failure.hidden = !(v.finished && !v.success);
  }

  /**
   * Shows the helper seat's `v`: the step, what each agent holds and did last (you are the
   * helper, agent 1); the task card is not touched (it has nothing to show in this seat).
   */
  renderSeat(v: HelperView): void {
    const el = this.el;
    el.step.textContent = `Step ${v.step}`;
    el.stepMax.textContent = `of ${v.max_steps}`;
    const [partner, me] = v.agents;
    renderHands(el.youHolds, v, me?.hands ?? [null, null], true);
    renderHands(el.helperHolds, v, partner?.hands ?? [null, null], false);
    renderLast(el.youLast, me?.last ?? null);
    renderLast(el.helperLast, partner?.last ?? null);
    if (el.nowLast) {
      const words = (l: Last) => (l ? `${capital(l.text)}${l.ok ? "" : " (failed)"}` : "—");
      el.nowLast.textContent = `Step ${v.step} · You: ${words(me?.last ?? null)} · ${this.names.partner}: ${words(partner?.last ?? null)}`;
    }
    el.hash.textContent = v.hash;
    el.failure.hidden = !(v.finished && !v.success);
  }

  private renderGoal(v: View): void {
    const sig = JSON.stringify(v.goal);
    if (sig === this.goalSig) return;
    this.goalSig = sig;
    this.el.goal.replaceChildren(
      ...v.goal.map((g) => {
        const li = document.createElement("li");
        const done = g.have >= g.need;
        li.className = done ? "done" : "";
        li.dataset.have = String(g.have);
        li.dataset.need = String(g.need);
        li.dataset.text = g.text;
        li.dataset.class = g.class;
        li.dataset.furniture = String(g.furniture);
        li.dataset.rel = g.rel;
        const mark = document.createElement("span");
        mark.className = "mark";
        mark.setAttribute("aria-hidden", "true");
        mark.textContent = done ? "✓" : "";
        const count = document.createElement("span");
        count.className = "count";
        count.textContent = `${g.have}/${g.need}`;
        const text = document.createElement("span");
        text.className = "what";
        text.textContent = g.text;
        li.append(mark, count, " ", text);
        li.setAttribute("aria-label", `${g.text}: ${g.have} of ${g.need}${done ? ", done" : ""}`);
        return li;
      }),
    );
  }
}

/** What an agent holds; the main agent's objects (`mine`) are buttons with the entity's data attributes. */
function renderHands(box: HTMLElement, v: SceneView, hands: (number | null)[], mine: boolean): void {
  const held = hands.filter((h): h is number => h !== null);
  const sig = held.join(",");
  if (box.dataset.sig === sig && box.childNodes.length) return;
  box.dataset.sig = sig;
  if (!held.length) {
    box.replaceChildren("nothing");
    return;
  }
  box.replaceChildren(
    ...held.map((id) => {
      const label = v.objects[id]?.label ?? `object ${id}`;
      if (!mine) {
        const s = document.createElement("span");
        s.className = "held";
        s.textContent = label;
        return s;
      }
      const b = document.createElement("button");
      b.type = "button";
      b.className = "held";
      b.dataset.kind = "object";
      b.dataset.id = String(id);
      b.dataset.label = label;
      b.textContent = label;
      b.setAttribute("aria-label", `${label}, held by you`);
      return b;
    }),
  );
}

function renderLast(box: HTMLElement, last: Last): void {
  if (!last) {
    box.textContent = "—";
    box.className = "last";
    return;
  }
  box.className = last.ok ? "last ok" : "last fail";
  box.textContent = last.ok ? capital(last.text) : `${capital(last.text)} — failed: ${last.why ?? "?"}`;
}

/**
 * What the status line says after step `rec` (with the view `v` after it), or `null` to
 * leave it as it is (a walk going on).
 */
export function stepMessage(rec: StepRecord, v: View): string | null {
  const out = rec.outcomes[0];
  const last = v.agents[0]?.last;
  if (v.success) return `Task complete in ${v.step} steps.`;
  if (v.finished) return `Out of steps: ${v.max_steps} steps are up.`;
  if (v.autopilot) {
    const what = capital(last?.text ?? "wait");
    return "Err" in out ? `Planner: ${what} — failed: ${last?.why ?? out.Err.reason}.` : `Planner: ${what}.`;
  }
  if ("Err" in out) return `Could not ${last?.text ?? "do that"}: ${last?.why ?? out.Err.reason}.`;
  if (out.Ok === "arrived") return `${capital(last?.text ?? "walk")}: arrived. What next?`;
  if (out.Ok !== "walking") return `${capital(last?.text ?? "done")}: done. What next?`;
  return null;
}

/**
 * What the helper seat's status line says after step `rec` (with the view `v` after it):
 * what the partner did at that step, and whose turn it is.
 */
export function seatStepMessage(rec: StepRecord, v: HelperView, partner: string): string {
  const last = v.partner.at(-1);
  const said = last && last.step === rec.step ? `${last.text} ` : "";
  if (v.finished) return v.success ? `${said}The task is done.`.trim() : `Out of steps: ${v.max_steps} steps are up.`;
  if (v.step < 2) return `${said}${partner} starts; you wait for its first 2 steps.`;
  return v.busy ? `${said}…` : `${said}Your turn: click to help, or Wait (W).`;
}
