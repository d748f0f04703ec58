/**
 * A participant beginning (or, after a reload, going on with) the study: this tab's hold on
 * them (a second tab waits), a new session's sequence (balance.ts: the link's number, the
 * assign server's, JATOS's counts or the id's hash) kept with the progress, the HTTP sink
 * started; then the protocol's screens.
 *
 * @module
 */
import { byId } from "../core/dom";
import type { CheckedProtocol } from "../core/study";
import { newSessionId } from "../trial/session-id";
import { place } from "./balance";
import type { Progress, StudyDb } from "./db";
import type { StudyPage } from "./page";
import { fail, show } from "./screens";
import { loadJatos } from "./sinks";
import { balanceDeps, type Study } from "./study";
import { holdTabLock } from "./tab-lock";

/** What opening the study's link gave: the protocol, the link's participant number, the store, the POST sinks' URLs. */
export interface Opened {
  text: string;
  checked: CheckedProtocol;
  number: number | undefined;
  db: StudyDb;
  postUrls: string[];
}

/** Where the session id waits until the progress holds it. */
const sessionKey = (study: string, pid: string) => `nopa-session/${study}/${pid}`;

/**
 * Begins the study for participant `pid`, `progress` their stored progress (a reload) or
 * `undefined` (consent just given): once this tab holds them, the protocol's screens from
 * where the progress stands.
 */
export async function begin(page: StudyPage, o: Opened, pid: string, progress: Progress | undefined): Promise<void> {
  const { state, nw } = page;
  const p = o.checked.protocol;
  await holdTabLock(`nopa-study/${p.study_id}/${pid}`, () => {
    byId("s-loading").textContent = "This study is open in another tab or window of this browser. Close it to go on here.";
    show(state, "s-loading");
    state.stage = "waiting";
  });
  // The other tab may have started or moved on meanwhile.
  const known = (await o.db.getProgress(p.study_id, pid)) ?? progress;
  const inJatos = p.sinks.some((x) => x.kind === "jatos") && (await loadJatos());
  const pr = known ?? (await firstProgress(page, o, pid, inJatos));
  if (!pr) return;
  // The number kept with the progress, never derived again: a reload plays the same sequence.
  const assigned = await nw.assign(o.text, pid, pr.number);
  const s: Study = { text: o.text, checked: o.checked, assigned, db: o.db, postUrls: o.postUrls, post: null, progress: pr, inJatos };
  page.study = s;
  state.assigned = { number: assigned.number, by: pr.assignedBy ?? "" };
  if (o.postUrls.length) page.saving.send(s);
  if (!known) {
    await page.saveProgress(s.progress);
    // From now on the progress holds the session; a later fresh start (after a Clear) is a new one.
    localStorage.removeItem(sessionKey(p.study_id, pid));
  }
  await page.run();
}

/**
 * A new session's progress, at the instructions, with its sequence chosen; `null` when the
 * protocol's rule does not let this session start (said on screen).
 */
async function firstProgress(page: StudyPage, o: Opened, pid: string, inJatos: boolean): Promise<Progress | null> {
  const { state, nw } = page;
  const p = o.checked.protocol;
  byId("s-loading").textContent = "Getting your sequence ready…";
  show(state, "s-loading");
  // Kept before the counts are asked: a reload meanwhile is the same session, not a second one.
  const key = sessionKey(p.study_id, pid);
  const session = localStorage.getItem(key) ?? newSessionId(crypto.getRandomValues(new Uint8Array(12)));
  localStorage.setItem(key, session);
  const who = { study: p.study_id, participant: pid, session };
  const placed = await place(p, o.checked.slots, who, o.number, balanceDeps(nw, o.text, inJatos));
  if (placed.stop) {
    fail(
      state,
      placed.stop === "already_complete"
        ? "You have already completed this study in another browser. Thank you: there is nothing more to do here."
        : "You have started this study in another browser. Please go on there: a second start would not count.",
    );
    return null;
  }
  const n = (await nw.assign(o.text, pid, placed.number)).number;
  return { study: p.study_id, participant: pid, session, number: n, assignedBy: placed.by, assignNotice: placed.notice ?? undefined, assignmentNote: o.checked.assignment_note, stage: "instructions", trial: 0, trialStartedAt: 0, page: 0, trialEndedAt: 0 };
}
