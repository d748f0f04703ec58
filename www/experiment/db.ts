/**
 * The study's store in this browser (IndexedDB through `idb`): every row (the Rust `Row`
 * schema, `www/gen/Row.ts`) keyed by its `row_id`, each participant's progress, and the
 * outbox of rows an HTTP sink has not acknowledged yet. A row and its outbox entry are
 * written in one transaction, and {@link StudyDb.putRow} resolves only once it is
 * durable (`tx.done`): the page accepts the next input after that.
 *
 * @module
 */
import type { KeptGuess } from "../trial/guesses";
import { openDB, type DBSchema, type IDBPDatabase } from "idb";
import type { Row } from "../core/types";
import type { AssignedBy } from "./balance";

/** Where a participant is in the protocol. */
export type Stage = "instructions" | "trial" | "questions" | "debrief";

/** A participant's progress (one per study and participant). */
export interface Progress {
  study: string;
  participant: string;
  /**
   * Random per start of the study in this browser: in every row and `row_id`, so the
   * same participant in a second browser never writes the same keys. Absent for a
   * participant who started before sessions (their rows keep the keys they had).
   */
  session?: string;
  /** The number the assignment is indexed by. */
  number: number;
  /** How the number was chosen (absent for a participant who started before balanced assignment). */
  assignedBy?: AssignedBy;
  /** Why the chosen way was not the protocol's (an assignment server that could not be reached). */
  assignNotice?: string;
  /** How the protocol assigns rows, in words (`owah protocol check`'s note), for the researcher's page. */
  assignmentNote?: string;
  stage: Stage;
  /** Index into the participant's sequence (practice first) of the current trial. */
  trial: number;
  /** `Date.now()` when the current trial started (its `time_elapsed` counts from here). */
  trialStartedAt: number;
  /** `Date.now()` when the current trial ended (0 while it runs). */
  trialEndedAt: number;
  /** Ms the page was away (closed, crashed) during the current trial: kept out of its times. */
  awayMs?: number;
  /**
   * The current trial's goal guesses so far (a helper-role trial with `guess`), each stored
   * before the next input was taken; scored into the trial row once the trial is over.
   */
  guesses?: KeptGuess[];
  /** Instructions page shown (stage "instructions"). */
  page: number;
}

/** A row an HTTP sink still has to deliver. */
export interface Pending {
  row_id: string;
  url: string;
  row: Row;
  /** The HTTP status the server refused it with for good: kept, never sent again. */
  refused?: number;
}

interface Schema extends DBSchema {
  rows: { key: string; value: Row & { study: string; participant: string }; indexes: { session: [string, string] } };
  progress: { key: [string, string]; value: Progress };
  outbox: { key: string; value: Pending };
  ids: { key: string; value: { study: string; participant: string } };
}

export const DB_NAME = "nopa-study";

/** The open store. */
export class StudyDb {
  private constructor(private readonly db: IDBPDatabase<Schema>) {}

  static async open(): Promise<StudyDb> {
    const db = await openDB<Schema>(DB_NAME, 1, {
      upgrade(db) {
        db.createObjectStore("rows", { keyPath: "row_id" }).createIndex("session", ["study", "participant"]);
        db.createObjectStore("progress", { keyPath: ["study", "participant"] });
        db.createObjectStore("outbox", { keyPath: "row_id" });
        db.createObjectStore("ids", { keyPath: "study" });
      },
    });
    return new StudyDb(db);
  }

  /**
   * Stores a row (and queues it for each of `urls`) and, if given, the progress, in one
   * transaction; resolves once it is durable. A row already stored (same `row_id`) is
   * left as it was.
   */
  async putRow(row: Row, urls: string[], progress?: Progress): Promise<void> {
    const tx = this.db.transaction(["rows", "outbox", "progress"], "readwrite", { durability: "strict" });
    const rows = tx.objectStore("rows");
    if (!(await rows.getKey(row.row_id))) {
      void rows.add(row);
      for (const url of urls) void tx.objectStore("outbox").put({ row_id: `${url} ${row.row_id}`, url, row });
    }
    if (progress) void tx.objectStore("progress").put(progress);
    await tx.done;
  }

  async putProgress(p: Progress): Promise<void> {
    await this.db.put("progress", p);
  }

  getProgress(study: string, participant: string): Promise<Progress | undefined> {
    return this.db.get("progress", [study, participant]);
  }

  /** The id generated for this browser in `study`, if any. */
  async generatedId(study: string): Promise<string | undefined> {
    return (await this.db.get("ids", study))?.participant;
  }

  async keepGeneratedId(study: string, participant: string): Promise<void> {
    await this.db.put("ids", { study, participant });
  }

  /** A participant's rows, in the order they were played (trial, then step; a trial's row after its steps). */
  async rowsOf(study: string, participant: string): Promise<Row[]> {
    return sortRows(await this.db.getAllFromIndex("rows", "session", [study, participant]));
  }

  async allRows(): Promise<Row[]> {
    return sortRows(await this.db.getAll("rows"));
  }

  /** Every (study, participant) with rows or progress here. */
  async sessions(): Promise<Progress[]> {
    return this.db.getAll("progress");
  }

  outbox(): Promise<Pending[]> {
    return this.db.getAll("outbox");
  }

  async delivered(key: string): Promise<void> {
    await this.db.delete("outbox", key);
  }

  /** Marks an outbox entry refused for good (it stays, for the researcher to see and export). */
  async refused(key: string, status: number): Promise<void> {
    const tx = this.db.transaction("outbox", "readwrite");
    const p = await tx.store.get(key);
    if (p) await tx.store.put({ ...p, refused: status });
    await tx.done;
  }

  /** Deletes everything of this store (the researcher page's "Clear"). */
  async clear(): Promise<void> {
    const tx = this.db.transaction(["rows", "progress", "outbox", "ids"], "readwrite");
    await Promise.all([tx.objectStore("rows").clear(), tx.objectStore("progress").clear(), tx.objectStore("outbox").clear(), tx.objectStore("ids").clear(), tx.done]);
  }
}

function order(r: Row): [string, string, number, number] {
  return [r.study, r.participant, r.trial_index, r.trial_type === "nopa-step" ? r.step : Number.MAX_SAFE_INTEGER];
}

/** Rows by study, participant, trial, step (a trial's row last). */
export function sortRows<T extends Row>(rows: T[]): T[] {
  return rows.sort((a, b) => {
    const [x, y] = [order(a), order(b)];
    for (let i = 0; i < 4; i++) {
      if (x[i]! < y[i]!) return -1;
      if (x[i]! > y[i]!) return 1;
    }
    return 0;
  });
}
