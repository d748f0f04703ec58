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
  /** Whether the HTTP sink is still sending (its count may not include the newest rows yet). */
  sending: boolean;
  /** Rows the HTTP sink's server refused for good (kept in this browser). */
  refused: number;
  /** Whether the JATOS sink still has the result to submit (the debrief's). */
  jatosPending: boolean;
  /** The completion link, once the debrief shows it (every row stored at every sink). */
  completion: string | null;
  /** The participant number the sequence is indexed by, and how it was chosen. */
  assigned: { number: number; by: string } | null;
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
  const state: StudyState = { stage: "loading", trial: 0, step: 0, hash: "", accepting: false, stored: 0, pending: 0, sending: false, refused: 0, jatosPending: false, completion: null, assigned: null, resumed: null, played: [] };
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

/**
 * The saving indicator (`writing` rows on their way to IndexedDB, the sinks' pending
 * ones) and, at the debrief, what is still being saved where; the completion link
 * (`completion`) appears only once every row is stored at every sink.
 */
export function showSaving(state: StudyState, writing: number, box: HTMLElement, completion: string | null): void {
  const n = state.pending + writing;
  box.hidden = n === 0;
  box.textContent = state.pending > 0 ? `Saving… (${state.pending} to send)` : "Saving…";
  if (state.stage !== "debrief") return;
  const waiting = [
    writing > 0 ? "in this browser" : "",
    state.pending > 0 ? `to the study's server (${state.pending} ${state.pending === 1 ? "row" : "rows"} left)` : state.sending ? "to the study's server" : "",
    state.jatosPending ? "to the study's server (JATOS)" : "",
  ].filter(Boolean);
  const link = byId<HTMLAnchorElement>("complete");
  if (state.refused > 0) {
    // Never "all saved": those rows are only here. The download is what the researcher needs.
    byId("saved-note").textContent = `The study's server refused ${state.refused} ${state.refused === 1 ? "row" : "rows"} of your data. They are kept in this browser: please download your data below and send the file to the researcher.`;
    link.hidden = true;
    return;
  }
  const done = waiting.length === 0;
  byId("saved-note").textContent = done
    ? completion
      ? "All your data are saved. Press the button below to finish."
      : "All your data are saved. You can close this page."
    : `Saving your data ${waiting.join(" and ")}… please keep this page open.`;
  link.hidden = !(done && completion);
  if (done && completion) {
    link.href = completion;
    state.completion = completion;
  }
}
