/**
 * A study's calls that need no game (`src/wasm/study.rs`): a protocol checked, a participant's
 * sequence assigned, a jsPsych trial's parameters read, rows as CSV. The same Rust code as
 * `owah protocol` and `owah analyze` (src/study/). A trial's own rows are its game's
 * (`stepRow`, `trialRow`, `trialData` in `played.ts`).
 *
 * @module
 */
import * as raw from "./raw";
import type { Protocol, Row, SlotEntry, TrialPlan, Verdict } from "./types";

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

export const STUDY_OPS = {
  /** Reads and validates a study protocol (the Rust code of `owah protocol check`); fails with "protocol: FIELD: why". */
  checkProtocol: (json: string) => raw.rawProtocol(json) as CheckedProtocol,
  /**
   * A participant's sequence of trials (the same id always gets the same one); `number` indexes
   * the Latin square (default: derived from the id). Fails if the protocol is invalid or the id is refused.
   */
  assign: (protocolJson: string, id: string, number?: number) => raw.rawAssign(protocolJson, id, number) as Assigned,
  /** Each collector of the protocol the page at `pageOrigin` cannot reach under its CSP `policy` ("FIELD: ORIGIN is not in the page's connect-src (…)"). */
  blockedCollectors: (protocolJson: string, policy: string, pageOrigin: string) => raw.rawBlockedCollectors(protocolJson, policy, pageOrigin),
  /** The slot for a new participant from counts kept elsewhere (JATOS's batch session), by the protocol's cut-off. */
  nextSlot: (protocolJson: string, entries: SlotEntry[], nowMs: number) => raw.rawNextSlot(protocolJson, JSON.stringify(entries), nowMs),
  /** What a new session may do when the participant has sessions elsewhere (their `complete` flags), by the protocol's `repeats`. */
  secondSession: (protocolJson: string, others: boolean[]) => raw.rawSecondSession(protocolJson, JSON.stringify(others)) as Verdict,
  /**
   * The debrief's completion link, its `{NAME}` fields filled from the study link's query
   * (`location.search`); `null` when the protocol has none. Fails naming a field the link lacks.
   */
  completionLink: (protocolJson: string, query: string) => raw.rawCompletionLink(protocolJson, JSON.stringify([...new URLSearchParams(query)])) ?? null,
  /** A jsPsych trial's parameters read into the trial the worker starts (Rust checks them); fails with "jsPsychOwah: parameter 'NAME': why". */
  trialPlan: (params: Record<string, unknown>, trialIndex: number) => raw.rawTrialPlan(JSON.stringify(params), trialIndex >>> 0) as TrialPlan,
  /** Rows as CSV with jsPsych-style column names (`trial_type`, `trial_index`, `time_elapsed`, `rt`, …). */
  rowsCsv: (rows: Row[]) => raw.rawRowsCsv(JSON.stringify(rows)),
};
