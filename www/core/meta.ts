/**
 * What the selectors list (`src/wasm/meta.rs`): the canonical apartments, the task types,
 * the helper registry and every helper option.
 *
 * @module
 */
import * as raw from "./raw";
import type { ApartmentInfo, HelperEntry, OptionSpec, TaskInfo, TaskType } from "./types";

/** Static lists for the selectors. */
export interface Meta {
  /** The canonical apartments (ids 0–6), with their train/test split. */
  apartments: ApartmentInfo[];
  /** The five task types, in the order of the original benchmark. */
  tasks: TaskInfo[];
  /** The helper registry, in menu order (NOPA, the page's default, first). */
  helpers: HelperEntry[];
  /** Every helper option with its label, description and accepted range (the Rust `OPTIONS`). */
  options: OptionSpec[];
}

export const META_OPS = {
  /** The apartments, tasks, helpers and helper options, for the selectors. */
  meta: (): Meta => ({
    apartments: raw.rawApartments() as ApartmentInfo[],
    tasks: raw.rawTasks() as TaskInfo[],
    helpers: raw.rawHelpers() as HelperEntry[],
    options: raw.rawOptions() as OptionSpec[],
  }),
  /**
   * The task id `name` stands for, read by Rust's `TaskType::parse` (as the CLI reads it: the
   * code names and the paper's, any case, spaces or hyphens for underscores), or `null`.
   */
  parseTask: (name: string) => (raw.rawParseTask(name) ?? null) as TaskType | null,
};
