/**
 * Links from a lesson to the demo: the recording's episode and settings in the query (as
 * the demo's Teach card reads them, www/demo/teach.ts) and, for "Open this step in the
 * demo", the position in the fragment (www/core/position.ts): the main agent's actions,
 * or in the helper seat (`role=helper`) the helper's.
 *
 * @module
 */
import type { Action, OptionSpec } from "../core/types";
import { positionFragment } from "../core/position";

/** The parts of a recording file the links need. */
export interface RecordingInfo {
  helper: string;
  apartment: number;
  task: string;
  seed: number;
  options: Record<string, number | boolean>;
  steps: { main: Action; helper: Action; hash: string }[];
}

/** Reads them from a recording's JSON, naming what is missing. */
export function recordingInfo(json: string): RecordingInfo {
  const r = JSON.parse(json) as Partial<RecordingInfo>;
  if (typeof r.apartment !== "number" || typeof r.seed !== "number" || typeof r.task !== "string" || typeof r.helper !== "string")
    throw new Error("the recording names no apartment, task, seed or helper, so the demo cannot open it");
  return { helper: r.helper, apartment: r.apartment, task: r.task, seed: r.seed, options: r.options ?? {}, steps: r.steps ?? [] };
}

/** A setting of the recording that is not the demo's: its paper name, its value and the demo's. */
export interface Setting {
  key: string;
  label: string;
  value: number | boolean;
  demo: number | boolean | undefined;
}

/** The recording's settings that differ from the helper's defaults (the Rust registry's), in the specs' order. */
export function differingSettings(options: Record<string, number | boolean>, specs: readonly OptionSpec[], defaults: Record<string, unknown>): Setting[] {
  return specs
    .filter((s) => s.key in options && options[s.key] !== defaults[s.key])
    .map((s) => ({ key: s.key, label: s.label, value: options[s.key]!, demo: defaults[s.key] as number | boolean | undefined }));
}

/** A setting's value as words: on/off for toggles. */
export function valueWords(v: number | boolean | undefined): string {
  return v === undefined ? "—" : typeof v === "boolean" ? (v ? "on" : "off") : String(v);
}

/** The position after `step` steps of the recording: the actions of the seat `role` and the hash there. */
export function recordedPosition(r: RecordingInfo, step: number, role: "main" | "helper", hash: string): { actions: Action[]; hash: string } {
  return { actions: r.steps.slice(0, step).map((s) => (role === "main" ? s.main : s.helper)), hash };
}

/**
 * The demo's URL for the recording's episode with `settings` (and `over` on top, e.g. an
 * exercise's), in `mode`, at `position` (the actions of the seat `role` and the hash they
 * reach). In the helper seat (`role: "helper"`) the planner plays the main agent, so the
 * mode is Play and the settings, a helper policy's, are left out.
 */
export function demoHref(
  demo: URL,
  r: RecordingInfo,
  settings: readonly Setting[],
  {
    mode = "play",
    over = {},
    position,
    role = "main",
  }: { mode?: "play" | "watch"; over?: Record<string, number | boolean>; position?: { actions: Action[]; hash: string }; role?: "main" | "helper" } = {},
): string {
  const u = new URL(demo);
  const q = u.searchParams;
  q.set("apartment", String(r.apartment));
  q.set("task", r.task);
  q.set("seed", String(r.seed));
  q.set("helper", r.helper);
  q.set("mode", role === "helper" ? "play" : mode);
  if (role === "helper") q.set("role", "helper");
  const all: Record<string, number | boolean> = {};
  if (role === "main") for (const s of settings) all[s.key] = s.value;
  Object.assign(all, over);
  for (const [k, v] of Object.entries(all)) q.set(k, typeof v === "boolean" ? (v ? "1" : "0") : String(v));
  return u.href + (position ? positionFragment(position) : "");
}
