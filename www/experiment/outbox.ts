/**
 * The HTTP POST sink: the outbox in IndexedDB (rows an HTTP sink has not acknowledged),
 * sent oldest first, one row per request with its `row_id` as `Idempotency-Key`, retried
 * with exponential backoff until a 2xx. So a dropped connection or a 500 loses nothing,
 * and a server that keeps one row per key gets each row once.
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
  /** Sends one entry; true for an acknowledgement (a 2xx), false for anything else. */
  send(p: Pending): Promise<boolean>;
  /** Waits `ms` before the next attempt. */
  wait(ms: number): Promise<void>;
}

/** The pause after the `fails`-th failure in a row: 250 ms, 500 ms, 1 s, … at most 8 s. */
export function backoff(fails: number): number {
  return Math.min(8000, 250 * 2 ** (fails - 1));
}

/** One POST of an outbox entry, as the study's server receives it. */
export async function post(p: Pending): Promise<boolean> {
  try {
    const res = await fetch(p.url, {
      method: "POST",
      headers: { "Content-Type": "application/json", "Idempotency-Key": p.row.row_id },
      body: JSON.stringify(p.row),
      credentials: "same-origin",
      cache: "no-store",
    });
    return res.ok;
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

  /** `onPending` hears how many rows are not acknowledged yet, and whether it is still sending. */
  constructor(
    private readonly deps: OutboxDeps,
    private readonly onPending: (n: number, sending: boolean) => void,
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
      this.onPending(this.left, false);
    });
    return this.running;
  }

  private async loop(): Promise<void> {
    for (;;) {
      this.again = false;
      const queue = await this.deps.outbox();
      // Keys are unique (the store's key path), so no two compare equal.
      queue.sort((a, b) => (a.row_id < b.row_id ? -1 : 1));
      this.left = queue.length;
      this.onPending(this.left, true);
      const next = queue[0];
      if (!next) {
        if (this.again) continue;
        return;
      }
      if (await this.deps.send(next)) {
        this.fails = 0;
        await this.deps.delivered(next.row_id);
      } else {
        this.fails += 1;
        await this.deps.wait(backoff(this.fails));
      }
    }
  }
}
