/**
 * The seam between the page and the worker without a browser: the worker's one dispatcher
 * (worker/dispatch.ts) over tables of stand-ins, and the page's client (worker/client.ts)
 * talking to it through a stand-in Worker. What a table declares is all either side needs.
 */
import { describe, expect, test } from "vitest";
import { refreshes } from "../core/played";
import { Dispatcher } from "../worker/dispatch";
import { NopaWorker } from "../worker/client";
import type { Request, Response } from "../worker/messages";

/** A stand-in wasm game: a step counter with a log of one entry per step. */
class Counter {
  step: number;
  log: { step: number; text: string }[] = [];
  freed = false;
  constructor(step: number) {
    this.step = step;
  }
  free(): void {
    this.freed = true;
  }
}

const shared = {
  /** Plays a step: its reply carries the new log entry. */
  tick: refreshes((g: Counter) => {
    g.step += 1;
    g.log.push({ step: g.step, text: `step ${g.step}` });
    return { step: g.step };
  }),
  /** Undoes a step: its reply carries the whole log. */
  back: refreshes((g: Counter) => {
    g.step -= 1;
    g.log.pop();
    return null;
  }, "whole"),
  peek: (g: Counter) => g.step,
  echo: (_g: Counter, ...args: unknown[]) => args,
};
const table = (ops: Record<string, unknown>) => ({
  starts: { create: (step: number) => new Counter(step) },
  ops,
  snapshot: (g: Counter, logFrom: number) => ({ view: { step: g.step, busy: false }, belief: null, log: g.log.slice(logFrom), logFrom, f1: [] }),
});
const SEATS = { main: table({ ...shared, goal: () => "3 plates on the table" }), helper: table(shared) };
const STATIC = { twice: (n: number) => 2 * n };

const ok = (r: Response) => {
  if (!r.ok) throw new Error(r.error);
  return r;
};

describe("the dispatcher", () => {
  test("a constructor replaces the game and frees the old one; the old one's number is refused", () => {
    const d = new Dispatcher(SEATS, STATIC);
    const a = ok(d.answer({ id: 1, op: "create", args: [5], start: "main" }));
    expect(a.created).toEqual({ game: 1, seat: "main" });
    expect(a.snapshot?.view).toEqual({ step: 5, busy: false });
    const b = ok(d.answer({ id: 2, op: "create", args: [0], start: "helper" }));
    expect(b.created).toEqual({ game: 2, seat: "helper" });
    expect(d.answer({ id: 3, op: "peek", args: [], game: 1 })).toEqual({ id: 3, ok: false, error: "this game was freed or replaced by a newer one" });
    expect(d.answer({ id: 4, op: "free", args: [], game: 1 })).toEqual({ id: 4, ok: true, result: null });
    expect(ok(d.answer({ id: 5, op: "peek", args: [], game: 2 })).result).toBe(0);
  });

  test("the old game is freed when a new one starts", () => {
    const made: Counter[] = [];
    const seats = { main: { ...SEATS.main, starts: { create: (n: number) => (made.push(new Counter(n)), made[made.length - 1]!) } } };
    const d = new Dispatcher(seats, {});
    d.answer({ id: 1, op: "create", args: [1], start: "main" });
    d.answer({ id: 2, op: "create", args: [2], start: "main" });
    expect(made.map((g) => g.freed)).toEqual([true, false]);
    d.answer({ id: 3, op: "free", args: [], game: 2 });
    expect(made[1]!.freed).toBe(true);
  });

  test("an operation the seat's table lacks fails naming the seat: the helper seat has no way to the goal", () => {
    const d = new Dispatcher(SEATS, STATIC);
    d.answer({ id: 1, op: "create", args: [0], start: "main" });
    expect(ok(d.answer({ id: 2, op: "goal", args: [], game: 1 })).result).toBe("3 plates on the table");
    d.answer({ id: 3, op: "create", args: [0], start: "helper" });
    expect(d.answer({ id: 4, op: "goal", args: [], game: 2 })).toEqual({
      id: 4,
      ok: false,
      error: "goal: the helper seat has no such operation (it is not told the goal, nor NOPA's belief)",
    });
    // Nor through a name every object has.
    expect(d.answer({ id: 5, op: "toString", args: [], game: 2 }).ok).toBe(false);
    expect(d.answer({ id: 6, op: "constructor", args: [], start: "helper" }).ok).toBe(false);
  });

  test("a refreshing operation's reply carries the log entries not sent yet, a whole one all of them", () => {
    const d = new Dispatcher(SEATS, STATIC);
    d.answer({ id: 1, op: "create", args: [0], start: "main" });
    const t1 = ok(d.answer({ id: 2, op: "tick", args: [], game: 1 }));
    expect([t1.result, t1.snapshot?.logFrom, t1.snapshot?.log.length]).toEqual([{ step: 1 }, 0, 1]);
    const t2 = ok(d.answer({ id: 3, op: "tick", args: [], game: 1 }));
    expect([t2.snapshot?.logFrom, t2.snapshot?.log.map((e) => e.text)]).toEqual([1, ["step 2"]]);
    expect(ok(d.answer({ id: 4, op: "peek", args: [], game: 1 })).snapshot).toBeUndefined();
    const b = ok(d.answer({ id: 5, op: "back", args: [], game: 1 }));
    expect([b.snapshot?.logFrom, b.snapshot?.log.map((e) => e.text)]).toEqual([0, ["step 1"]]);
    const t3 = ok(d.answer({ id: 6, op: "tick", args: [], game: 1 }));
    expect([t3.snapshot?.logFrom, t3.snapshot?.log.map((e) => e.text)]).toEqual([1, ["step 2"]]);
  });

  test("the operations on no game, and names no table has", () => {
    const d = new Dispatcher(SEATS, STATIC);
    expect(ok(d.answer({ id: 1, op: "twice", args: [21] })).result).toBe(42);
    expect(d.answer({ id: 2, op: "nothing", args: [] })).toEqual({ id: 2, ok: false, error: "unknown op 'nothing'" });
    expect(d.answer({ id: 3, op: "create", args: [], start: "teacher" as never }).ok).toBe(false);
  });
});

/** A stand-in Worker that hands each message to a dispatcher over the stand-in tables. */
function fakeWorker(): { worker: Worker; sent: Request[] } {
  const target = new EventTarget();
  const d = new Dispatcher(SEATS, STATIC);
  const sent: Request[] = [];
  const reply = (data: unknown) => queueMicrotask(() => target.dispatchEvent(Object.assign(new Event("message"), { data })));
  const worker = {
    addEventListener: target.addEventListener.bind(target),
    postMessage: (req: Request) => {
      sent.push(req);
      let res: Response;
      try {
        res = d.answer(structuredClone(req));
      } catch (e) {
        res = { id: req.id, ok: false, error: String(e) };
      }
      reply(structuredClone(res));
    },
    terminate: () => undefined,
  } as unknown as Worker;
  reply({ ready: true, inWorker: false });
  return { worker, sent };
}

describe("the client", () => {
  // The client is typed from the real tables; these stand-ins have other operations.
  type Loose = { [op: string]: (...a: unknown[]) => Promise<unknown> } & { lastView: { step: number }; lastLog: readonly { text: string }[]; id: number };

  test("a constructor resolves with a game whose operations carry its number, and whose snapshot it keeps", async () => {
    const { worker, sent } = fakeWorker();
    const nw = NopaWorker.from(worker);
    expect(await nw.ready).toEqual({ inWorker: false });
    const g = (await (nw.main as unknown as Loose).create!(3)) as Loose;
    expect([g.id, g.lastView.step]).toEqual([1, 3]);
    const r = (await g.tick!()) as { step: number; view: { step: number }; log: unknown[] };
    expect([r.step, r.view.step, r.log.length, g.lastView.step]).toEqual([4, 4, 1, 4]);
    await g.tick!();
    expect(g.lastLog.map((e) => e.text)).toEqual(["step 4", "step 5"]);
    await g.back!();
    expect([g.lastView.step, g.lastLog.map((e) => e.text)]).toEqual([4, ["step 4"]]);
    expect(await g.peek!()).toBe(4);
    expect(sent.filter((s) => s.op === "peek").map((s) => [s.game, s.start])).toEqual([[1, undefined]]);
  });

  test("arguments left out are not sent, so the table's defaults apply; a game is never taken for a promise", async () => {
    const { worker, sent } = fakeWorker();
    const nw = NopaWorker.from(worker);
    const g = (await (nw.main as unknown as Loose).create!(0)) as Loose;
    expect(await g.echo!(1, undefined, undefined)).toEqual([1]);
    expect(sent[sent.length - 1]!.args).toEqual([1]);
    expect((g as unknown as { then?: unknown }).then).toBeUndefined();
    expect(await Promise.resolve(g)).toBe(g);
    expect(await (nw as unknown as Loose).twice!(4)).toBe(8);
  });

  test("a game replaced by a newer one is refused, and the worker's error comes back as an Error", async () => {
    const { worker } = fakeWorker();
    const nw = NopaWorker.from(worker);
    const a = (await (nw.main as unknown as Loose).create!(0)) as Loose;
    const b = (await (nw.seat as unknown as Loose).create!(0)) as Loose;
    await expect(a.peek!()).rejects.toThrow("this game was freed or replaced by a newer one");
    await expect(b.goal!()).rejects.toThrow(/^goal: the helper seat has no such operation/);
    expect(await b.peek!()).toBe(0);
  });
});
