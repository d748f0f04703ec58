/**
 * The study as the page holds it once a participant has begun: the protocol and its text,
 * the participant's sequence, the store and the sinks; and what balanced assignment needs of
 * the page (at the start, and at the debrief to mark the session complete).
 *
 * @module
 */
import type { Assigned, CheckedProtocol } from "../core/study";
import type { NopaWorker } from "../worker/client";
import type { BalanceDeps } from "./balance";
import type { Progress, StudyDb } from "./db";
import type { PostSink } from "./outbox";
import { jatos, postJson } from "./sinks";

/** The study as loaded: protocol, its text (for the worker), the participant's sequence, the sinks. */
export interface Study {
  text: string;
  checked: CheckedProtocol;
  assigned: Assigned;
  db: StudyDb;
  postUrls: string[];
  post: PostSink | null;
  /** Where the participant is; replaced (never changed in place) once the new one is stored. */
  progress: Progress;
  /** The page runs inside JATOS (jatos.js loaded). */
  inJatos: boolean;
}

/** What balanced assignment needs of the page: the network, JATOS, and the Rust rule in the worker. */
export function balanceDeps(nw: NopaWorker, text: string, inJatos: boolean): BalanceDeps {
  return {
    post: (url, body) => postJson(new URL(url, location.href).href, body),
    jatos: inJatos ? (jatos()?.batchSession ?? null) : null,
    nextSlot: (entries, now) => nw.nextSlot(text, entries, now),
    secondSession: (others) => nw.secondSession(text, others),
    now: () => Date.now(),
    wait: (ms) => new Promise((r) => setTimeout(r, ms)),
  };
}
