/**
 * The participant's seat in a study's trial: what differs between playing the main agent
 * (the paper's study) and playing the helper beside a main agent that knows the goal. The
 * runner (`runner.ts`) is one loop for both; this says how each seat's reply is drawn on the
 * side of the trial screen, what the status line says after a step, and what a step row
 * adds. The helper seat's replies are `HelperView`s, which carry nothing of the goal.
 *
 * @module
 */
import type { Action, Choice, HelperView, StepRecord, View } from "../core/types";
import { seatStepMessage, stepMessage } from "../plan/panel";
import type { AnyView } from "../worker/client";
import type { TrialView } from "./view";

/** How one seat's replies are shown. */
export interface TrialSeat<V extends AnyView> {
  readonly role: "main" | "helper";
  /** Draws `v` on the side of the screen (the plan is drawn by the runner). */
  side(view: TrialView, v: V): void;
  /** The status line after step `rec`, or `null` to leave it. */
  said(rec: StepRecord, v: V, partner: string): string | null;
  /** The status line when the participant may act. */
  readonly turn: string;
}

/** The main agent's seat: the task card with the goal's checklist. */
export const MAIN_SEAT: TrialSeat<View> = {
  role: "main",
  side: (view, v) => view.panel.render(v),
  said: (rec, v) => stepMessage(rec, v),
  turn: "Your turn: click a room, a piece of furniture or an object.",
};

/** The helper seat: the partner card (what it did) and Wait; no goal anywhere. */
export const HELPER_SEAT: TrialSeat<HelperView> = {
  role: "helper",
  side: (view, v) => {
    view.panel.renderSeat(v);
    view.renderPartner(v.partner);
  },
  said: (rec, v, partner) => seatStepMessage(rec, v, partner),
  turn: "Your turn: click to help, or Wait (W).",
};

/** The Wait choice of the helper seat (a step passes; the partner acts). */
export const WAIT_CHOICE: Choice = { label: "Wait", action: { type: "noop" } as Action };

/** True when a key press was typed into a field (a guess, an answer), not meant for the plan. */
function typing(e: KeyboardEvent): boolean {
  const t = e.composedPath()[0];
  return t instanceof HTMLElement && (t.isContentEditable || ["INPUT", "TEXTAREA", "SELECT"].includes(t.tagName));
}

/** Wait in the helper seat: its button, and W anywhere on the page while the button can be pressed. */
export function wireWait(view: TrialView, onWait: () => void, signal?: AbortSignal): void {
  const b = view.wait;
  b.addEventListener("click", () => onWait(), { signal });
  document.addEventListener(
    "keydown",
    (e) => {
      if (e.key !== "w" && e.key !== "W") return;
      if (e.ctrlKey || e.metaKey || e.altKey || typing(e)) return;
      if (b.disabled || !b.isConnected || b.closest("[hidden]")) return;
      e.preventDefault();
      onWait();
    },
    { signal },
  );
}
