/**
 * The episode in the page's URL (apartment, task, seed, helper, mode, compare, role), so a link
 * reproduces it. Pure functions over `URLSearchParams` and the lists of valid ids the
 * worker sent ({@link Catalog}, from `meta`): no DOM, no history. A value that is not
 * valid is replaced by the default and named in a notice, so the page can say so.
 *
 * ```ts
 * const { params, mode, compare, notices } = readUrlState(new URLSearchParams(location.search), catalog);
 * writeUrlState(url.searchParams, { params, mode, compare });
 * ```
 *
 * @module
 */
import type { HelperKind, TaskType, TaskInfo } from "../core/types";

/** "play": the visitor chooses the main agent's actions; "watch": the built-in planner does. */
export type Mode = "play" | "watch";

/** The visitor's seat: the main agent (with the goal), or the helper (without it: `role=helper`). */
export type Role = "main" | "helper";

/** The episode, as the selectors show it. */
export interface Params {
  apartment: number;
  task: TaskType;
  seed: number;
  helper: HelperKind;
}

/** What a page without (valid) parameters starts with. */
export const DEFAULTS: Readonly<Params> = { apartment: 0, task: "setup_table", seed: 1, helper: "nopa" };

/** The largest seed (seeds are u32). */
export const MAX_SEED = 0xffffffff;

/** The valid values, from the worker's `meta`. */
export interface Catalog {
  /** Apartments are numbered 0 … `apartmentCount - 1`. */
  apartmentCount: number;
  tasks: readonly TaskInfo[];
  helpers: readonly HelperKind[];
}

/** Everything the URL keeps, except the Teach settings (`teach.ts` reads and writes those). */
export interface UrlState {
  params: Params;
  mode: Mode;
  /** The helper of the side-by-side game ("Compare with"), or `null`. */
  compare: HelperKind | null;
  /** Which seat the visitor plays. */
  role: Role;
}

/** {@link readUrlState}'s answer: the state, and one notice per value that was not used. */
export interface ReadUrl extends UrlState {
  /** E.g. "apartment=99 is not an apartment (0–6); apartment 0 is used". */
  notices: string[];
}

/** A whole number from 0 to `hi` (digits alone: no sign, point or exponent), or `null`. */
function int(raw: string, hi: number): number | null {
  if (!/^\d+$/.test(raw.trim())) return null;
  const n = Number(raw);
  return n <= hi ? n : null;
}

/**
 * The task id `raw` names: its id or one of its other names (`aliases`, e.g. the paper's
 * "get_snacks" for watch_tv), in any case and with spaces or hyphens for underscores, as
 * the Rust `TaskType::parse` reads them; `null` if none.
 */
export function taskOf(raw: string, tasks: readonly TaskInfo[]): TaskType | null {
  const k = raw.trim().toLowerCase().replace(/[ -]/g, "_");
  return tasks.find((t) => t.id === k || t.aliases.includes(k))?.id ?? null;
}

/** `raw` if it is the id of a helper in `helpers`, else `null`. */
export function helperOf(raw: string, helpers: readonly HelperKind[]): HelperKind | null {
  return (helpers as readonly string[]).includes(raw) ? (raw as HelperKind) : null;
}

/** The seed typed in a form field: truncated, capped at {@link MAX_SEED}; the default if empty or not a number ≥ 0. */
export function seedOfField(raw: string): number {
  if (raw.trim() === "") return DEFAULTS.seed;
  const seed = Math.trunc(Number(raw));
  return Number.isFinite(seed) && seed >= 0 ? Math.min(seed, MAX_SEED) : DEFAULTS.seed;
}

/** A value as a notice quotes it (long ones cut). */
function quoted(raw: string): string {
  return raw.length > 40 ? `${raw.slice(0, 40)}…` : raw;
}

/** A list of ids for a notice: all of them when few, else the first four and where to find the rest. */
function few(ids: readonly string[], menu: string): string {
  return ids.length <= 6 ? ids.join(", ") : `${ids.slice(0, 4).join(", ")}, … ${ids.length} in all, listed in the ${menu} menu`;
}

/**
 * Reads the episode, mode and comparison from a URL query. Missing or empty values take
 * the defaults silently; invalid ones take them with a notice. `parsedTask` is what Rust's
 * `TaskType::parse` made of the `task` value (the page asks the worker); without it the
 * catalog's names and aliases (which come from Rust too) are used.
 */
export function readUrlState(q: URLSearchParams, c: Catalog, parsedTask?: TaskType | null): ReadUrl {
  const notices: string[] = [];
  /** The value of `key` read by `parse`, or `dflt` (with `why` noted if the value was given but unusable). */
  const read = <T>(key: string, parse: (raw: string) => T | null, dflt: T, why: string): T => {
    const raw = q.get(key);
    if (raw === null || raw.trim() === "") return dflt;
    const v = parse(raw);
    if (v !== null) return v;
    notices.push(`${key}=${quoted(raw)} ${why}`);
    return dflt;
  };
  const taskIds = few(c.tasks.map((t) => t.id), "Task");
  const helperIds = few(c.helpers, "Helper");
  const last = c.apartmentCount - 1;
  const params: Params = {
    apartment: read("apartment", (s) => int(s, last), DEFAULTS.apartment, `is not an apartment (0–${last}); apartment ${DEFAULTS.apartment} is used`),
    task: read("task", (s) => (parsedTask !== undefined ? parsedTask : taskOf(s, c.tasks)), DEFAULTS.task, `is not a task (${taskIds}); task ${DEFAULTS.task} is used`),
    seed: read("seed", (s) => int(s, MAX_SEED), DEFAULTS.seed, `is not a seed (a whole number from 0 to ${MAX_SEED}); seed ${DEFAULTS.seed} is used`),
    helper: read("helper", (s) => helperOf(s, c.helpers), DEFAULTS.helper, `is not a helper (${helperIds}); helper ${DEFAULTS.helper} is used`),
  };
  const mode = read<Mode>("mode", (s) => (s === "play" || s === "watch" ? s : null), "play", "is not a mode (play or watch); play mode is used");
  const compare = read<HelperKind | null>("compare", (s) => helperOf(s, c.helpers), null, `is not a helper (${helperIds}); no comparison is shown`);
  const role = read<Role>("role", (s) => (s === "main" || s === "helper" ? s : null), "main", "is not a seat (main or helper); you play the main agent");
  return { params, mode, compare, role, notices };
}

/** Writes the episode, mode and comparison into `q` (other keys are kept). */
export function writeUrlState(q: URLSearchParams, s: UrlState): void {
  const p = s.params;
  q.set("apartment", String(p.apartment));
  q.set("task", p.task);
  q.set("seed", String(p.seed));
  q.set("helper", p.helper);
  q.set("mode", s.mode);
  if (s.compare) q.set("compare", s.compare);
  else q.delete("compare");
  if (s.role === "helper") q.set("role", "helper");
  else q.delete("role");
}
