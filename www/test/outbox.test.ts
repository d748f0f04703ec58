/**
 * The HTTP sink's outbox (experiment/outbox.ts): every row sent until acknowledged, oldest
 * first, one at a time, with backoff after each failure; an acknowledged row is sent no
 * more. The store, the network and the clock are stand-ins kept in memory.
 */
import { afterEach, describe, expect, test, vi } from "vitest";
import type { Row } from "../core/types";
import type { Pending } from "../experiment/db";
import { PostSink, backoff, post, type OutboxDeps } from "../experiment/outbox";

const row = (id: string) => ({ row_id: id }) as unknown as Row;
const entry = (id: string): Pending => ({ row_id: `http://127.0.0.1/rows ${id}`, url: "http://127.0.0.1/rows", row: row(id) });

/** An outbox in memory and a server that answers each POST as `answers` says (true: 2xx, a number: a refusal for good), then acknowledges. */
function world(ids: string[], answers: (boolean | number)[]) {
  const box = new Map(ids.map((id) => [entry(id).row_id, entry(id)]));
  const sent: string[] = [];
  const waits: number[] = [];
  const deps: OutboxDeps = {
    outbox: async () => [...box.values()],
    delivered: async (k) => void box.delete(k),
    refused: async (k, status) => void box.set(k, { ...box.get(k)!, refused: status }),
    send: async (p) => {
      sent.push(p.row.row_id);
      return answers.shift() ?? true;
    },
    wait: async (ms) => void waits.push(ms),
  };
  return { box, sent, waits, deps };
}

describe("PostSink", () => {
  test("sends the outbox oldest first, one row per request, and empties it", async () => {
    const w = world(["s/p/0/2", "s/p/0/10", "s/p/0/1"], []);
    const pending: [number, boolean][] = [];
    const sink = new PostSink(w.deps, (n, sending) => pending.push([n, sending]));
    const run = sink.kick();
    expect(sink.settled).toBe(false);
    await run;
    // Row ids sort as text: "…/1" < "…/10" < "…/2".
    expect(w.sent).toEqual(["s/p/0/1", "s/p/0/10", "s/p/0/2"]);
    expect(w.box.size).toBe(0);
    // The last report says it stopped.
    expect(pending).toEqual([[3, true], [2, true], [1, true], [0, true], [0, false]]);
    expect(sink.pending).toBe(0);
    expect(sink.settled).toBe(true);
    expect(w.waits).toEqual([]);
  });

  test("a failed POST is not delivered: the row stays and is sent again after a backoff", async () => {
    const w = world(["a", "b"], [false, false, true, false, true]);
    const pending: number[] = [];
    await new PostSink(w.deps, (n, sending) => sending && pending.push(n)).kick();
    expect(w.sent).toEqual(["a", "a", "a", "b", "b"]);
    // Two failures in a row, then success resets the count: 250, 500, then 250 again.
    expect(w.waits).toEqual([250, 500, 250]);
    expect(pending).toEqual([2, 2, 2, 1, 1, 0]);
    expect(w.box.size).toBe(0);
  });

  test("kick while running starts no second loop (each row is sent once)", async () => {
    const w = world(["a", "b"], []);
    const sink = new PostSink(w.deps, () => undefined);
    const first = sink.kick();
    await sink.kick();
    await first;
    expect(w.sent).toEqual(["a", "b"]);
    // Once it is done, a kick runs again (a row stored later is sent).
    w.box.set(entry("c").row_id, entry("c"));
    await sink.kick();
    expect(w.sent).toEqual(["a", "b", "c"]);
  });

  test("a row refused for good is kept, marked, and does not hold up the rows after it", async () => {
    const w = world(["a", "b", "c"], [true, 413, true]);
    const seen: [number, boolean, number][] = [];
    const sink = new PostSink(w.deps, (n, sending, refused) => seen.push([n, sending, refused]));
    await sink.kick();
    expect(w.sent).toEqual(["a", "b", "c"]);
    expect([...w.box.values()]).toEqual([{ ...entry("b"), refused: 413 }]);
    expect(seen.at(-1)).toEqual([0, false, 1]);
    // Never sent again, and never counted as settled-and-stored by the page (it reads `refused`).
    await sink.kick();
    expect(w.sent).toEqual(["a", "b", "c"]);
  });

  test("an empty outbox sends nothing and says 0 pending", async () => {
    const w = world([], []);
    const pending: number[] = [];
    await new PostSink(w.deps, (n) => pending.push(n)).kick();
    expect(w.sent).toEqual([]);
    expect(pending).toEqual([0, 0]);
  });

  test("a row stored while the last read of the outbox was under way is still sent", async () => {
    // The read that ends the loop began before the row was stored (IndexedDB reads see
    // what was committed when they began): it finds the outbox empty.
    const w = world(["a"], []);
    let reads = 0;
    let storeDuringRead: (() => void) | null = null;
    const sink = new PostSink(
      {
        ...w.deps,
        outbox: async () => {
          const seen = [...w.box.values()];
          reads += 1;
          if (reads === 2) storeDuringRead?.();
          return seen;
        },
      },
      () => undefined,
    );
    storeDuringRead = () => {
      w.box.set(entry("b").row_id, entry("b"));
      void sink.kick(); // what the page does once the row is durable
    };
    await sink.kick();
    expect(w.sent).toEqual(["a", "b"]);
    expect(w.box.size).toBe(0);
    expect(sink.settled).toBe(true);
  });
});

describe("post", () => {
  afterEach(() => vi.unstubAllGlobals());

  test("one POST of the row as JSON, its row id as the idempotency key, same-origin, not cached", async () => {
    const calls: [string, RequestInit][] = [];
    vi.stubGlobal("fetch", async (url: string, init: RequestInit) => {
      calls.push([url, init]);
      return { ok: true } as Response;
    });
    const p = entry("s/p/1/4");
    expect(await post(p)).toBe(true);
    expect(calls).toEqual([
      [
        "http://127.0.0.1/rows",
        {
          method: "POST",
          headers: { "Content-Type": "application/json", "Idempotency-Key": "s/p/1/4" },
          body: JSON.stringify(p.row),
          credentials: "same-origin",
          cache: "no-store",
        },
      ],
    ]);
  });

  test("a non-2xx answer or a failed connection is no acknowledgement; a 4xx but 408/425/429 is a refusal for good", async () => {
    vi.stubGlobal("fetch", async () => ({ ok: false, status: 500 }) as Response);
    expect(await post(entry("a"))).toBe(false);
    for (const [status, want] of [[400, 400], [404, 404], [413, 413], [408, false], [425, false], [429, false], [503, false]] as const) {
      vi.stubGlobal("fetch", async () => ({ ok: false, status }) as Response);
      expect(await post(entry("a"))).toBe(want);
    }
    vi.stubGlobal("fetch", async () => {
      throw new TypeError("Failed to fetch");
    });
    expect(await post(entry("a"))).toBe(false);
  });
});

test("backoff doubles from 250 ms and stops at 8 s", () => {
  expect([1, 2, 3, 4, 5, 6, 7, 12].map(backoff)).toEqual([250, 500, 1000, 2000, 4000, 8000, 8000, 8000]);
});
