/**
 * The study calls of the facade: a protocol checked, a participant's sequence assigned,
 * a jsPsych trial's parameters read, rows as CSV. The same Rust code as `owah protocol`
 * and `owah analyze` (src/study/).
 *
 * @module
 */
import * as raw from "../../pkg/nopa.js";
import { call } from "./call";
import type { Protocol, Row, SlotEntry, TrialPlan, Verdict } from "./nopa";

/** A validated study protocol with its texts rendered to safe HTML (raw HTML in the file is shown as text). */
export interface CheckedProtocol {
  protocol: Protocol;
  consent_html: string;
  /** `[title, body as HTML]` per instructions page. */
  instructions_html: [string, string][];
  debrief_html: string;
  /** The rows balanced assignment fills (the Latin square's period), or `null` for the seeded scheme. */
  slots: number | null;
  /** How participants get their row, in words (the note of `owah protocol check`). */
  assignment_note: string;
}

/** A participant's sequence: the id as accepted, the number its assignment is indexed by, and the trials (practice first). */
export interface Assigned {
  participant: string;
  number: number;
  trials: TrialPlan[];
}

/**
 * Reads and validates a study protocol (the same Rust code as `owah protocol check`).
 *
 * @throws Error "protocol: FIELD: why"
 */
export function checkProtocol(json: string): CheckedProtocol {
  return call(() => raw.rawProtocol(json) as CheckedProtocol);
}

/**
 * A participant's sequence of trials (pure: the same id always gets the same one).
 *
 * @param number the participant number to index the Latin square by; default: derived from the id
 * @throws Error if the protocol is invalid or the id is refused (it says why)
 */
export function assignParticipant(protocolJson: string, id: string, number?: number): Assigned {
  return call(() => raw.rawAssign(protocolJson, id, number) as Assigned);
}

/** Each collector of the protocol the page at `pageOrigin` cannot reach under its CSP `policy` ("FIELD: ORIGIN is not in the page's connect-src (…)"). */
export function blockedCollectors(protocolJson: string, policy: string, pageOrigin: string): string[] {
  return call(() => raw.rawBlockedCollectors(protocolJson, policy, pageOrigin));
}

/** The slot for a new participant from counts kept elsewhere (JATOS's batch session), by the protocol's cut-off. */
export function nextSlot(protocolJson: string, entries: SlotEntry[], nowMs: number): number {
  return call(() => raw.rawNextSlot(protocolJson, JSON.stringify(entries), nowMs));
}

/** What a new session may do when the participant has sessions elsewhere (their `complete` flags), by the protocol's `repeats`. */
export function secondSession(protocolJson: string, others: boolean[]): Verdict {
  return call(() => raw.rawSecondSession(protocolJson, JSON.stringify(others)) as Verdict);
}

/**
 * The debrief's completion link, its `{NAME}` fields filled from the study link's query
 * (`location.search`); `null` when the protocol has none.
 *
 * @throws Error naming a field the link does not carry
 */
export function completionLink(protocolJson: string, query: string): string | null {
  const pairs = [...new URLSearchParams(query)];
  return call(() => raw.rawCompletionLink(protocolJson, JSON.stringify(pairs)) ?? null);
}

/**
 * A jsPsych trial's parameters read into the trial the worker starts (Rust checks them:
 * episode, helper and its options, step limit); throws "jsPsychOwah: parameter 'NAME': why".
 */
export function trialPlan(params: Record<string, unknown>, trialIndex: number): TrialPlan {
  return call(() => raw.rawTrialPlan(JSON.stringify(params), trialIndex >>> 0) as TrialPlan);
}

/** Rows as CSV with jsPsych-style column names (`trial_type`, `trial_index`, `time_elapsed`, `rt`, …). */
export function rowsCsv(rows: Row[]): string {
  return call(() => raw.rawRowsCsv(JSON.stringify(rows)));
}

