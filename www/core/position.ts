/**
 * A position of an episode in a URL fragment: the main agent's actions so far and the
 * state hash they lead to, so a link reopens the demo at that step (the page replays the
 * actions in the worker, where the helper decides again, and compares the hash). Walks
 * repeat one action for many steps, so runs are written once with a count:
 *
 * ```text
 * #at=7.c2ddc48c373b18ec.wo8*5.g8.bp8f18
 *      │ │                │     │  └ putback object 8 on furniture 18
 *      │ │                │     └ grab object 8
 *      │ │                └ walk towards object 8, five steps
 *      │ └ the state hash after the last step
 *      └ the number of steps
 * ```
 *
 * Tokens: `n` noop; `w` + `r|f|o` + id a walk towards a room, furniture or object,
 * `wah` / `wam` towards the helper / the main agent; `g` grab, `v` give (object id); `o` open, `c` close (furniture id); `bp` putback
 * and `bi` putin (object id, `f`, furniture id); any of them with `*count` for a run.
 * A fragment that does not read is an error naming the piece that is wrong.
 *
 * @module
 */
import type { Action } from "./types";

/** The fragment key (`#at=…`). */
export const POSITION_KEY = "at";

/** A position: the main agent's action at each step, and the state hash after the last one. */
export interface Position {
  actions: Action[];
  hash: string;
}

/** One action as a token (no run count). */
function token(a: Action): string {
  switch (a.type) {
    case "noop":
      return "n";
    case "walktowards": {
      const t = a.target;
      if ("room" in t) return `wr${t.room}`;
      if ("furniture" in t) return `wf${t.furniture}`;
      if ("object" in t) return `wo${t.object}`;
      return t.agent === "main" ? "wam" : "wah";
    }
    case "grab":
      return `g${a.obj}`;
    case "give":
      return `v${a.obj}`;
    case "open":
      return `o${a.furniture}`;
    case "close":
      return `c${a.furniture}`;
    case "putback":
      return `bp${a.obj}f${a.furniture}`;
    case "putin":
      return `bi${a.obj}f${a.furniture}`;
  }
}

/** The action a token (without its count) names, or `null`. */
function action(t: string): Action | null {
  let m: RegExpMatchArray | null;
  if (t === "n") return { type: "noop" };
  if (t === "wam" || t === "wah") return { type: "walktowards", target: { agent: t === "wam" ? "main" : "helper" } };
  if ((m = t.match(/^w([rfo])(\d{1,6})$/))) {
    const id = Number(m[2]);
    return { type: "walktowards", target: m[1] === "r" ? { room: id } : m[1] === "f" ? { furniture: id } : { object: id } };
  }
  if ((m = t.match(/^([gvoc])(\d{1,6})$/))) {
    const id = Number(m[2]);
    if (m[1] === "g") return { type: "grab", obj: id };
    if (m[1] === "v") return { type: "give", obj: id };
    return { type: m[1] === "o" ? "open" : "close", furniture: id };
  }
  if ((m = t.match(/^b([pi])(\d{1,6})f(\d{1,6})$/))) return { type: m[1] === "p" ? "putback" : "putin", obj: Number(m[2]), furniture: Number(m[3]) };
  return null;
}

/** The position as the fragment value: `steps.hash.token*count.…`. */
export function encodePosition(p: Position): string {
  const runs: string[] = [];
  let last = "";
  let count = 0;
  const flush = () => {
    if (count) runs.push(count > 1 ? `${last}*${count}` : last);
  };
  for (const a of p.actions) {
    const t = token(a);
    if (t === last) count++;
    else {
      flush();
      last = t;
      count = 1;
    }
  }
  flush();
  return [String(p.actions.length), p.hash, ...runs].join(".");
}

/** Reads a fragment value written by {@link encodePosition}; throws naming what is wrong. */
export function decodePosition(s: string): Position {
  const [n, hash, ...runs] = s.trim().split(".");
  if (!n || !/^\d{1,5}$/.test(n)) throw new Error(`position "${cut(s)}" does not start with a number of steps`);
  if (hash === undefined || !/^[0-9a-f]{16}$/.test(hash)) throw new Error(`position: "${cut(hash ?? "")}" is not a state hash (16 hex digits)`);
  const actions: Action[] = [];
  for (const [i, run] of runs.entries()) {
    const m = run.match(/^([^*]+)(?:\*(\d{1,5}))?$/);
    const a = m ? action(m[1]!) : null;
    const times = m?.[2] === undefined ? 1 : Number(m[2]);
    if (!a || times < 1) throw new Error(`position: piece ${i + 1}, "${cut(run)}", is not an action`);
    for (let k = 0; k < times; k++) actions.push(a);
  }
  if (actions.length !== Number(n)) throw new Error(`position: it says ${n} steps but its actions make ${actions.length}`);
  return { actions, hash };
}

/** `#at=…` for a position. */
export function positionFragment(p: Position): string {
  return `#${POSITION_KEY}=${encodePosition(p)}`;
}

/**
 * The position in a URL fragment (`location.hash`), `null` if it has none; throws naming
 * what is wrong if it has one that does not read.
 */
export function readPositionFragment(fragment: string): Position | null {
  const raw = new URLSearchParams(fragment.replace(/^#/, "")).get(POSITION_KEY);
  return raw === null ? null : decodePosition(raw);
}

function cut(s: string): string {
  return s.length > 30 ? `${s.slice(0, 30)}…` : s;
}
