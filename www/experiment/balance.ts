/**
 * Which Latin-square row (participant number) a new session plays: the link's `n=`; else
 * the least-filled row by the protocol's assign server (`owah collect`) or, inside JATOS,
 * by the counts in the batch session (versioned writes, retried on conflict); else a
 * hash of the id (balanced only in expectation). The rule itself is Rust's
 * (`src/study/balance.rs`), reached through the worker; a server that cannot be reached
 * falls back to the hash with a notice, never silently.
 *
 * @module
 */
import type { Protocol, SlotEntry, Verdict } from "../core/types";

/** How the row was chosen (kept with the participant's progress). */
export type AssignedBy = "link" | "server" | "jatos" | "hash";

/** The session asking. */
export interface Who {
  study: string;
  participant: string;
  session: string;
}

/** The part of jatos.js this needs: the batch session, shared by every participant of a batch. */
export interface JatosBatch {
  get(name: string): unknown;
  /** Rejects when the batch session changed meanwhile (versioning) or the write failed. */
  set(name: string, value: unknown): Promise<unknown>;
}

export interface BalanceDeps {
  post(url: string, body: unknown): Promise<unknown>;
  jatos: JatosBatch | null;
  nextSlot(entries: SlotEntry[], nowMs: number): Promise<number>;
  secondSession(others: boolean[]): Promise<Verdict>;
  now(): number;
  wait(ms: number): Promise<void>;
}

/** The outcome: a number to play (undefined: the hash), how, a notice to show, or a reason not to start. */
export interface Placed {
  number: number | undefined;
  by: AssignedBy;
  notice: string | null;
  stop: Exclude<Verdict, "go"> | null;
}

/**
 * The batch-session key of a study's counts. jatos.js reads keys as JSON Pointer paths, so
 * no `/` (study ids are letters, digits, `_`, `-`, `.`).
 */
export const jatosKey = (study: string) => `nopa-slots-${study}`;

const JATOS_TRIES = 8;

/** The row of a new session (see the module comment). `slots`: the protocol's, `null` for the seeded scheme. */
export async function place(p: Protocol, slots: number | null, who: Who, linkNumber: number | undefined, d: BalanceDeps): Promise<Placed> {
  if (linkNumber !== undefined) return { number: linkNumber, by: "link", notice: null, stop: null };
  if (slots === null) return { number: undefined, by: "hash", notice: null, stop: null };
  if (p.assign) {
    try {
      // With the repeats rule the server gives a session it would not count no slot (`null`), so a refused start holds no row.
      const r = (await d.post(p.assign.url, { ...who, slots, cutoff_minutes: p.assign.cutoff_minutes, repeats: p.repeats })) as { slot?: unknown; others?: unknown };
      const slot = r.slot;
      if (!Array.isArray(r.others) || (slot !== null && (typeof slot !== "number" || !Number.isInteger(slot) || slot < 0 || slot >= slots))) {
        throw new Error(`it answered ${JSON.stringify(r).slice(0, 120)}, not {slot, others}`);
      }
      const verdict = await d.secondSession(r.others.map((o) => (o as { complete?: unknown }).complete === true));
      if (slot === null && verdict === "go") throw new Error("it gave no slot to a session the protocol's rule lets start");
      return { number: slot ?? undefined, by: "server", notice: null, stop: verdict === "go" ? null : verdict };
    } catch (e) {
      return { number: undefined, by: "hash", notice: `The study's assignment server could not be reached (${e instanceof Error ? e.message : String(e)}): your sequence comes from your id instead.`, stop: null };
    }
  }
  if (d.jatos) return placeInJatos(d.jatos, who, d);
  return { number: undefined, by: "hash", notice: null, stop: null };
}

function entriesOf(j: JatosBatch, study: string): SlotEntry[] {
  const v = j.get(jatosKey(study));
  return Array.isArray(v) ? (v as SlotEntry[]) : [];
}

async function placeInJatos(j: JatosBatch, who: Who, d: BalanceDeps): Promise<Placed> {
  let why = "";
  for (let i = 0; i < JATOS_TRIES; i++) {
    const entries = entriesOf(j, who.study);
    const mine = entries.find((e) => e.participant === who.participant && e.session === who.session);
    if (mine) return { number: mine.slot, by: "jatos", notice: null, stop: null };
    const others = entries.filter((e) => e.participant === who.participant).map((e) => e.complete);
    const verdict = await d.secondSession(others);
    if (verdict !== "go") return { number: undefined, by: "jatos", notice: null, stop: verdict };
    const now = d.now();
    const slot = await d.nextSlot(entries, now);
    try {
      await j.set(jatosKey(who.study), [...entries, { ...who, slot, started_at: now, complete: false }]);
      return { number: slot, by: "jatos", notice: null, stop: null };
    } catch (e) {
      // Another participant wrote first: read their counts and choose again.
      why = e instanceof Error ? e.message : String(e);
      await d.wait(100 * (i + 1));
    }
  }
  return { number: undefined, by: "hash", notice: `JATOS's batch session could not be updated (${why || "conflicts"}): your sequence comes from your id instead.`, stop: null };
}

/** Marks the session complete where its row was counted, so its row stays held after the cut-off (retried: a lost mark would let the row be given again). */
export async function markComplete(p: Protocol, by: AssignedBy, who: Who, d: BalanceDeps): Promise<void> {
  if (by === "server" && p.assign) {
    const url = p.assign.url.replace(/\/+$/, "") + "/done";
    for (let i = 0; ; i++) {
      try {
        await d.post(url, who);
        return;
      } catch (e) {
        if (i >= JATOS_TRIES - 1) throw e;
        await d.wait(250 * 2 ** Math.min(i, 5));
      }
    }
  } else if (by === "jatos" && d.jatos) {
    const j = d.jatos;
    for (let i = 0; i < JATOS_TRIES; i++) {
      const entries = entriesOf(j, who.study);
      if (!entries.some((e) => e.participant === who.participant && e.session === who.session && !e.complete)) return;
      try {
        await j.set(
          jatosKey(who.study),
          entries.map((e) => (e.participant === who.participant && e.session === who.session ? { ...e, complete: true } : e)),
        );
        return;
      } catch {
        await d.wait(100 * (i + 1));
      }
    }
  }
}
