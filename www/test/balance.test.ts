/**
 * Choosing a new session's row (experiment/balance.ts): the link's n= first, then the
 * assign server, then JATOS's batch session (a write that loses a race is retried on the
 * new counts), else the hash; an unreachable server falls back with a notice. The rule
 * (least-filled, the second-session verdict) is Rust's: here stand-ins that record what
 * they were asked.
 */
import { describe, expect, test } from "vitest";
import type { Protocol, SlotEntry, Verdict } from "../core/types";
import { jatosKey, markComplete, place, type BalanceDeps, type JatosBatch } from "../experiment/balance";

const who = { study: "s", participant: "p1", session: "abcdefgh12345678" };
const base = { study_id: "s", sinks: [] } as unknown as Protocol;
const withServer = { ...base, repeats: "first_complete", assign: { url: "/assign", cutoff_minutes: 30 } } as Protocol;

function deps(over: Partial<BalanceDeps> = {}): BalanceDeps & { posts: [string, unknown][]; asked: SlotEntry[][] } {
  const posts: [string, unknown][] = [];
  const asked: SlotEntry[][] = [];
  return {
    posts,
    asked,
    post: async (url, body) => {
      posts.push([url, body]);
      return { slot: 2, others: [] };
    },
    jatos: null,
    nextSlot: async (entries) => {
      asked.push(entries);
      return entries.length % 4;
    },
    secondSession: async (others): Promise<Verdict> => (others.some((c) => c) ? "already_complete" : "go"),
    now: () => 1000,
    wait: async () => undefined,
    ...over,
  };
}

describe("place", () => {
  test("the link's n= wins; the seeded scheme and no server leave it to the hash", async () => {
    const d = deps();
    expect(await place(withServer, 4, who, 7, d)).toEqual({ number: 7, by: "link", notice: null, stop: null });
    expect(await place(withServer, null, who, undefined, d)).toEqual({ number: undefined, by: "hash", notice: null, stop: null });
    expect(await place(base, 4, who, undefined, d)).toEqual({ number: undefined, by: "hash", notice: null, stop: null });
    expect(d.posts).toEqual([]);
  });

  test("the server is asked with the session, the rows and the cut-off, and its slot is taken", async () => {
    const d = deps();
    expect(await place(withServer, 4, who, undefined, d)).toEqual({ number: 2, by: "server", notice: null, stop: null });
    expect(d.posts).toEqual([["/assign", { ...who, slots: 4, cutoff_minutes: 30, repeats: "first_complete" }]]);
  });

  test("another complete session elsewhere stops this one; the server gave it no slot", async () => {
    const d = deps({ post: async () => ({ slot: null, others: [{ session: "x", complete: true }] }) });
    expect(await place(withServer, 4, who, undefined, d)).toEqual({ number: undefined, by: "server", notice: null, stop: "already_complete" });
    // No slot for a session the rule lets in is a broken server: the hash, said so.
    const odd = await place(withServer, 4, who, undefined, deps({ post: async () => ({ slot: null, others: [] }) }));
    expect([odd.by, odd.notice]).toEqual(["hash", expect.stringMatching(/no slot to a session/)]);
  });

  test("a server that is down or answers nonsense falls back to the hash, and says so", async () => {
    const down = await place(withServer, 4, who, undefined, deps({ post: async () => Promise.reject(new Error("http://127.0.0.1:1 answered HTTP 503")) }));
    expect(down.by).toBe("hash");
    expect(down.number).toBeUndefined();
    expect(down.notice).toMatch(/could not be reached \(http:\/\/127\.0\.0\.1:1 answered HTTP 503\)/);
    for (const bad of [{ slot: 4, others: [] }, { slot: -1, others: [] }, { slot: 1.5, others: [] }, { slot: 1 }, "ok"]) {
      const r = await place(withServer, 4, who, undefined, deps({ post: async () => bad }));
      expect([r.by, r.notice !== null]).toEqual(["hash", true]);
    }
  });
});

/** A batch session shared by several pages: a write based on an old read is refused, as JATOS's versioning does. */
function batch() {
  const data: Record<string, unknown> = {};
  let version = 0;
  const sets: number[] = [];
  const page = (): JatosBatch & { seen: number } => {
    const me = {
      seen: 0,
      get(name: string) {
        me.seen = version;
        return structuredClone(data[name]);
      },
      async set(name: string, value: unknown) {
        if (me.seen !== version) throw new Error("batch session version conflict");
        data[name] = structuredClone(value);
        version += 1;
        sets.push(version);
      },
    };
    return me;
  };
  return { data, page, sets };
}

describe("inside JATOS", () => {
  test("the counts are read, the slot chosen on them, and the session appended", async () => {
    const b = batch();
    const r = await place(base, 4, who, undefined, deps({ jatos: b.page() }));
    expect(r).toEqual({ number: 0, by: "jatos", notice: null, stop: null });
    expect(b.data[jatosKey("s")]).toEqual([{ ...who, slot: 0, started_at: 1000, complete: false }]);
  });

  test("a write that lost the race is retried on the winner's counts", async () => {
    const b = batch();
    const mine = b.page();
    const other = b.page();
    let first = true;
    const d = deps({
      jatos: mine,
      // Between our read and our write, another participant takes a slot.
      nextSlot: async (entries) => {
        if (first) {
          first = false;
          other.get(jatosKey("s"));
          await other.set(jatosKey("s"), [{ participant: "p0", session: "zzzzzzzz", slot: 0, started_at: 900, complete: false }]);
        }
        return entries.length;
      },
    });
    const r = await place(base, 4, who, undefined, d);
    // The second try saw p0's entry: one entry before ours, so slot 1.
    expect(r.number).toBe(1);
    expect((b.data[jatosKey("s")] as SlotEntry[]).map((e) => [e.participant, e.slot])).toEqual([
      ["p0", 0],
      ["p1", 1],
    ]);
  });

  test("a reload before the progress was saved gets its own entry back, not a second one", async () => {
    const b = batch();
    b.data[jatosKey("s")] = [{ ...who, slot: 3, started_at: 5, complete: false }];
    const r = await place(base, 4, who, undefined, deps({ jatos: b.page() }));
    expect(r.number).toBe(3);
    expect(b.sets).toEqual([]);
  });

  test("a batch session that never takes the write falls back to the hash, with a notice", async () => {
    const never: JatosBatch = { get: () => [], set: async () => Promise.reject(new Error("conflict")) };
    const r = await place(base, 4, who, undefined, deps({ jatos: never }));
    expect([r.by, r.number]).toEqual(["hash", undefined]);
    expect(r.notice).toMatch(/batch session could not be updated \(conflict\)/);
  });

  test("completion is marked on the session's own entry only", async () => {
    const b = batch();
    b.data[jatosKey("s")] = [
      { participant: "p0", session: "zzzzzzzz", slot: 0, started_at: 1, complete: false },
      { ...who, slot: 1, started_at: 2, complete: false },
    ];
    await markComplete(base, "jatos", who, deps({ jatos: b.page() }));
    expect((b.data[jatosKey("s")] as SlotEntry[]).map((e) => e.complete)).toEqual([false, true]);
  });
});

test("the server's completion is a POST to its /done", async () => {
  const d = deps();
  await markComplete({ ...withServer, assign: { url: "https://lab.example/assign/", cutoff_minutes: 30 } } as Protocol, "server", who, d);
  expect(d.posts).toEqual([["https://lab.example/assign/done", who]]);
  await markComplete(withServer, "hash", who, d);
  expect(d.posts.length).toBe(1);
});

test("a lost completion mark is sent again until the server takes it", async () => {
  let fails = 2;
  const waits: number[] = [];
  const d = deps({
    post: async (url, body) => {
      d.posts.push([url, body]);
      if (fails-- > 0) throw new Error("HTTP 503");
      return {};
    },
    wait: async (ms) => void waits.push(ms),
  });
  await markComplete(withServer, "server", who, d);
  expect(d.posts.length).toBe(3);
  expect(waits).toEqual([250, 500]);
  const never = deps({ post: async () => Promise.reject(new Error("down")) });
  await expect(markComplete(withServer, "server", who, never)).rejects.toThrow("down");
});
