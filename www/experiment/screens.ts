/**
 * The study page's screens (one shown at a time), its saving indicator, and the state it
 * shows to tests and tools as `window.nopaStudy` (never read by the study itself).
 *
 * @module
 */
import { byId } from "../core/dom";
import type { NopaWorker } from "../worker/client";

/** What the page exposes for tests and tools. */
export interface StudyState {
  stage: string;
  trial: number;
  step: number;
  hash: string;
  /** Whether the page takes the participant's next input. */
  accepting: boolean;
  /** Rows written to IndexedDB by this page. */
  stored: number;
  /** Rows the HTTP sink has not had acknowledged. */
  pending: number;
  /** Set when resuming replayed the stored steps (how many). */
  resumed: number | null;
  /** Every step this page played and stored: trial index, step, state hash. */
  played: { trial: number; step: number; hash: string }[];
}

declare global {
  interface Window {
    nopaClient?: NopaWorker;
    nopaReplies?: number;
    nopaStudy?: StudyState;
  }
}

/** The page's state, as `window.nopaStudy`. */
export function pageState(): StudyState {
  const state: StudyState = { stage: "loading", trial: 0, step: 0, hash: "", accepting: false, stored: 0, pending: 0, resumed: null, played: [] };
  window.nopaStudy = state;
  return state;
}

const SCREENS = ["s-loading", "s-error", "s-consent", "s-declined", "s-instructions", "s-trial-intro", "s-trial", "s-questions", "s-debrief"] as const;
export type Screen = (typeof SCREENS)[number];

/** Shows screen `id` alone; the stage is its name. */
export function show(state: StudyState, id: Screen): void {
  for (const s of SCREENS) byId(s).hidden = s !== id;
  state.stage = id.slice(2);
}

/** The error screen with `text`. */
export function fail(state: StudyState, text: string): void {
  byId("error-text").textContent = text;
  byId("progress").textContent = "";
  show(state, "s-error");
}

/** The saving indicator (`writing` rows on their way to IndexedDB, the sink's pending ones), and at the debrief whether all is saved. */
export function showSaving(state: StudyState, writing: number, box: HTMLElement): void {
  const n = state.pending + writing;
  box.hidden = n === 0;
  box.textContent = state.pending > 0 ? `Saving… (${state.pending} to send)` : "Saving…";
  if (state.stage === "debrief") {
    byId("saved-note").textContent = n === 0 ? "All your data are saved. You can close this page." : "Saving your data… please keep this page open.";
  }
}
