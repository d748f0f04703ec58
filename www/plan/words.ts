/**
 * The plan's words: what the other agent is called and where things are, in English.
 * Pure functions of a {@link SceneView} and an {@link AgentNames}, so each surface (the demo,
 * a study's trial, each jsPsych trial) names its partner without touching the others'.
 *
 * @module
 */
import type { AgentId, FurnitureView, ObjectView, Placement, RoomView, SceneView } from "../core/types";
import { capital } from "../core/text";

/**
 * What a page calls the other agent: "Helper" on the demo; a study names it as its
 * protocol says ("Your partner", never by its method). `letter` is drawn in its dot.
 */
export interface AgentNames {
  /** The agent the person plays ("You"): the main agent, or the helper in the helper seat. */
  readonly me: AgentId;
  /** As a label: "Helper", "Your partner". */
  readonly partner: string;
  /** In a sentence: "the helper", "your partner". */
  readonly thePartner: string;
  readonly letter: string;
}

/** The demo's names: the helper is a helper. */
export const HELPER_NAMES: AgentNames = Object.freeze({ me: "main", partner: "Helper", thePartner: "the helper", letter: "H" });

/** The helper seat's names: you are the helper, the main agent is your partner. */
export const SEAT_NAMES: AgentNames = Object.freeze({ me: "helper", partner: "Your partner", thePartner: "your partner", letter: "P" });

/**
 * The names of a study's partner, from the protocol's wording ("your partner",
 * "partner B"): its dot letter is the last word's first letter ("P", "B"), never H. `me`
 * is the participant's seat (in the helper seat, the partner is the main agent).
 */
export function partnerNames(name: string, me: AgentId = "main"): AgentNames {
  const letter = (name.trim().split(/\s+/).pop() ?? "").charAt(0).toUpperCase() || "P";
  return Object.freeze({ me, partner: capital(name), thePartner: name, letter });
}

export type Rect = [number, number, number, number];

export function placeIn(p: Placement): { rel: "on" | "in"; furniture: number } | null {
  if ("on" in p) return { rel: "on", furniture: p.on };
  if ("in" in p) return { rel: "in", furniture: p.in };
  return null;
}

export function inRect(x: number, y: number, r: Rect): boolean {
  return x >= r[0] - 1e-6 && x <= r[2] + 1e-6 && y >= r[1] - 1e-6 && y <= r[3] + 1e-6;
}

/** The room a piece of furniture stands in (by its centre). */
export function roomOfFurniture(v: SceneView, f: FurnitureView): RoomView | undefined {
  const cx = (f.rect[0] + f.rect[2]) / 2;
  const cy = (f.rect[1] + f.rect[3]) / 2;
  return v.apartment.rooms.find((r) => inRect(cx, cy, r.rect));
}

/** "open"/"closed" for openables, "" otherwise. */
export function openWord(f: FurnitureView): string {
  return f.openable ? (f.open ? "open" : "closed") : "";
}

/** Where an object is, in words: "on the kitchen table", "inside the fridge (closed)", "held by you". */
export function placeWords(v: SceneView, o: ObjectView, names: AgentNames): string {
  const p = o.place;
  if ("held" in p) return p.held[0] === names.me ? "held by you" : `held by ${names.thePartner}`;
  const where = placeIn(p);
  if (!where) return "";
  const f = v.apartment.furniture[where.furniture];
  if (!f) return "";
  if (where.rel === "on") return `on the ${f.label}`;
  return `inside the ${f.label}${f.openable ? ` (${openWord(f)})` : ""}`;
}
