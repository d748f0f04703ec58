/**
 * The HTTP POST sink: the outbox in IndexedDB (rows an HTTP sink has not acknowledged),
 * sent in `row_id` order, one row per request with its `row_id` as `Idempotency-Key`,
 * retried with exponential backoff until a 2xx. So a dropped connection or a 500 loses
 * nothing, and a server that keeps one row per key gets each row once. A row the server
 * refuses for good (a 4xx other than 408, 425, 429) is marked refused and kept, so it
 * neither blocks the rows after it nor vanishes: the page says so and offers the download.
 *
 * @module
 */
import type { Pending } from "./db";

/** What the sink needs of the study's store, and of the network and the clock. */
export interface OutboxDeps {
  /** The rows not acknowledged yet. */
  outbox(): Promise<Pending[]>;
  /** Drops an acknowledged entry (by its key). */
  delivered(key: string): Promise<void>;
  /** Keeps an entry the server refused for good, marked with the HTTP status (never sent again). */
  refused(key: string, status: number): Promise<void>;
  /** Sends one entry: true for an acknowledgement (a 2xx), a status for a refusal for good, false for anything to retry. */
  send(p: Pending): Promise<boolean | number>;
  /** Waits `ms` before the next attempt. */
  wait(ms: number): Promise<void>;
}

/** The pause after the `fails`-th failure in a row: 250 ms, 500 ms, 1 s, … at most 8 s. */
export function backoff(fails: number): number {
  return Math.min(8000, 250 * 2 ** (fails - 1));
}

/** Whether an HTTP status refuses a row for good (asking again would get the same answer). */
export function refusesForGood(status: number): boolean {
  return status >= 400 && status < 500 && ![408, 425, 429].includes(status);
}

/** One POST of an outbox entry, as the study's server receives it. */
export async function post(p: Pending): Promise<boolean | number> {
  try {
    const res = await fetch(p.url, {
      method: "POST",
      headers: { "Content-Type": "application/json", "Idempotency-Key": p.row.row_id },
      body: JSON.stringify(p.row),
      credentials: "same-origin",
      cache: "no-store",
    });
    return res.ok || (refusesForGood(res.status) ? res.status : false);
  } catch {
    return false;
  }
}

/**
 * Sends the outbox, oldest first, one request at a time; retries with backoff. A kick
 * while it runs makes it read the outbox once more before it stops: a row stored while
 * the last read was under way (which could not see it) is sent too.
 */
export class PostSink {
  private running: Promise<void> | null = null;
  private again = false;
  private fails = 0;
  private left = 0;
  private refusedRows = 0;

  /** `onPending` hears how many rows are not acknowledged yet, whether it is still sending, and how many the server refused for good. */
  constructor(
    private readonly deps: OutboxDeps,
    private readonly onPending: (n: number, sending: boolean, refused: number) => void,
  ) {}

  /** Rows waiting for an acknowledgement, as of the last read of the outbox. */
  get pending(): number {
    return this.left;
  }

  /** True when it is not sending and the last read found the outbox empty: every row stored so far is acknowledged. */
  get settled(): boolean {
    return this.running === null && this.left === 0;
  }

  /** Starts sending (while it runs: one more read of the outbox); resolves when the outbox is empty. */
  kick(): Promise<void> {
    this.again = true;
    if (this.running) return this.running;
    this.running = this.loop().finally(() => {
      this.running = null;
      this.onPending(this.left, false, this.refusedRows);
    });
    return this.running;
  }

  private async loop(): Promise<void> {
    for (;;) {
      this.again = false;
      const all = await this.deps.outbox();
      const queue = all.filter((p) => p.refused === undefined);
      this.refusedRows = all.length - queue.length;
      // Keys are unique (the store's key path), so no two compare equal.
      queue.sort((a, b) => (a.row_id < b.row_id ? -1 : 1));
      this.left = queue.length;
      this.onPending(this.left, true, this.refusedRows);
      const next = queue[0];
      if (!next) {
        if (this.again) continue;
        return;
      }
      const sent = await this.deps.send(next);
      if (sent === true) {
        this.fails = 0;
        await this.deps.delivered(next.row_id);
      } else if (typeof sent === "number") {
        this.fails = 0;
        await this.deps.refused(next.row_id, sent);
      } else {
        this.fails += 1;
        await this.deps.wait(backoff(this.fails));
      }
    }
  }
}
