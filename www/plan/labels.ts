/**
 * The plan's label layout: where each room name, furniture header and tray of object icons
 * goes, chosen once per episode and size by scoring candidate places (overlaps with
 * furniture, doors, other labels and other rooms cost; staying near the furniture pays).
 *
 * @module
 */
import type { FurnitureView, GoalView, RoomView, SceneView } from "../core/types";
import { placeIn, roomOfFurniture, type Rect } from "./words";

/** Header padding and the indent of a tray of icons under it, px. */
export const CHIP_PAD = 6;
export const INDENT = 4;
/** An object icon, px, and the distance between icon slots. */
export const ICON = 16;
export const PITCH = 19;
/** Door opening, metres. */
export const DOOR_W = 0.9;

export interface Box {
  x: number;
  y: number;
  w: number;
  h: number;
}

export function overlap(a: Box, b: Box): number {
  const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
}

/** Area of `a` outside `b`. */
export function outside(a: Box, b: Box): number {
  return a.w * a.h - overlap(a, b);
}

export function grow(b: Box, d: number): Box {
  return { x: b.x - d, y: b.y - d, w: b.w + 2 * d, h: b.h + 2 * d };
}

/** The plan's scale and measures, as {@link layoutLabels} needs them. */
export interface Metrics {
  /** Pixels a metre. */
  scale: number;
  /** The drawing's area, px. */
  canvas: Box;
  x(m: number): number;
  y(m: number): number;
  box(r: Rect): Box;
  textWidth(s: string, size: number, weight?: number): number;
  font: number;
  roomFont: number;
  chipH: number;
}

export interface BlockLayout {
  f: FurnitureView;
  headerW: number;
  /** The whole block: the header and, unless `onFurniture`, the tray of slots beside it. */
  at: Box;
  /** The header, absolute: it always overlaps or touches its furniture's rectangle. */
  head: Box;
  /** Icons drawn on the furniture's own rectangle rather than in a tray by the header. */
  onFurniture: boolean;
  cols: number;
  rows: number;
  /** The first icon slot, absolute. */
  slot0: { x: number; y: number };
  /** The header sits inside the furniture's rectangle. */
  inside: boolean;
}

export interface Layout {
  rooms: Map<number, Box>;
  blocks: BlockLayout[];
}

/** What the plan draws: the scene, and the goal's parts where the seat may know them (a `View`). */
export type PlanView = SceneView & { goal?: readonly Pick<GoalView, "furniture" | "need">[] };

/**
 * Where every label goes, computed once per draw (apartment and size) and kept for the
 * whole episode: room names, furniture headers, and a tray of icon slots per piece of
 * furniture (inside the furniture when its objects fit there, else under its header).
 * Only the icons in the slots change when objects move; a header's width is reserved
 * for its longest text, so opening or closing changes its look, not its place.
 */
export function layoutLabels(v: PlanView, m: Metrics): Layout {
  const S = m.scale;
  const canvas = m.canvas;
  const furnBoxes = v.apartment.furniture.map((f) => m.box(f.rect));
  const doorBoxes = v.apartment.doors.map(([dx, dy]) => grow({ x: m.x(dx), y: m.y(dy), w: 0, h: 0 }, (DOOR_W / 2) * S));
  const placed: Box[] = [];

  const rooms = new Map<number, Box>();
  const placeRoomLabel = (r: RoomView, obstacles: Box[]): Box => {
    const rb = m.box(r.rect);
    const text = r.label.toUpperCase();
    const w = m.textWidth(text, m.roomFont, 700) + 12;
    const h = m.roomFont + 9;
    const pad = 6;
    const cands: Box[] = [
      { x: rb.x + pad, y: rb.y + pad, w, h },
      { x: rb.x + rb.w - pad - w, y: rb.y + pad, w, h },
      { x: rb.x + pad, y: rb.y + rb.h - pad - h, w, h },
      { x: rb.x + rb.w - pad - w, y: rb.y + rb.h - pad - h, w, h },
      { x: rb.x + (rb.w - w) / 2, y: rb.y + pad, w, h },
      { x: rb.x + (rb.w - w) / 2, y: rb.y + rb.h - pad - h, w, h },
    ];
    const nPreferred = cands.length;
    for (let y = rb.y + pad; y + h <= rb.y + rb.h - pad; y += 12) {
      for (let x = rb.x + pad; x + w <= rb.x + rb.w - pad; x += 16) cands.push({ x, y, w, h });
    }
    let best = cands[0]!;
    let bestCost = Infinity;
    cands.forEach((c, i) => {
      let cost = i < nPreferred ? i * 5 : 60;
      // Chairs stand around tables: keep a margin so a room name never lies on furniture.
      for (const fb of furnBoxes) cost += overlap(grow(c, 10), fb) * 6;
      for (const d of doorBoxes) cost += overlap(c, d) * 2;
      for (const o of obstacles) cost += overlap(grow(c, 3), o) * 14;
      if (cost < bestCost) {
        bestCost = cost;
        best = c;
      }
    });
    return best;
  };
  for (const r of v.apartment.rooms) {
    const best = placeRoomLabel(r, []);
    rooms.set(r.id, best);
    placed.push(grow(best, 2));
  }

  // Slots per piece of furniture: what is there now plus what the goal will bring (the
  // main agent's seat; the helper seat's view has no goal, and no slot gives it away).
  const count = new Map<number, number>();
  for (const o of v.objects) {
    const p = placeIn(o.place);
    if (p) count.set(p.furniture, (count.get(p.furniture) ?? 0) + 1);
  }
  for (const g of v.goal ?? []) count.set(g.furniture, (count.get(g.furniture) ?? 0) + g.need);

  const blocks: BlockLayout[] = v.apartment.furniture.map((f) => {
    const headers = f.openable ? [`${f.label} (closed)`, `${f.label} (open)`] : [f.label];
    const headerW = Math.max(...headers.map((t) => m.textWidth(t, m.font, 600))) + 2 * CHIP_PAD;
    const cap = Math.max(1, count.get(f.id) ?? 0);
    const fb = furnBoxes[f.id]!;
    const fcols = Math.floor((fb.w - 2) / PITCH);
    const frows = Math.floor((fb.h - 2) / PITCH);
    const head = { x: 0, y: 0, w: headerW, h: m.chipH };
    // On or in the furniture itself when every slot fits there.
    if (fcols * frows >= cap) {
      const cols = Math.min(fcols, cap);
      const rows = Math.ceil(cap / cols);
      const x0 = fb.x + (fb.w - cols * PITCH) / 2 + (PITCH - ICON) / 2;
      const y0 = fb.y + (fb.h - rows * PITCH) / 2 + (PITCH - ICON) / 2;
      return { f, headerW, at: { ...head }, head, onFurniture: true, cols, rows, slot0: { x: x0, y: y0 }, inside: false };
    }
    const cols = Math.min(cap, Math.max(3, Math.floor((headerW - INDENT) / PITCH)));
    const rows = Math.ceil(cap / cols);
    const w = Math.max(headerW, INDENT + cols * PITCH);
    return { f, headerW, at: { x: 0, y: 0, w, h: m.chipH + 2 + rows * PITCH }, head, onFurniture: false, cols, rows, slot0: { x: 0, y: 0 }, inside: false };
  });
  // Icons drawn on a piece of furniture are obstacles for every header.
  const iconAreas = blocks.filter((bl) => bl.onFurniture).map((bl) => ({ x: bl.slot0.x - 2, y: bl.slot0.y - 2, w: bl.cols * PITCH + 1, h: bl.rows * PITCH + 1 }));

  const taken = new Map<number, Box>();
  const bestFor = (bl: BlockLayout): Placement => {
    const fb = furnBoxes[bl.f.id]!;
    const room = roomOfFurniture(v, bl.f);
    const rb = room ? grow(m.box(room.rect), -3) : canvas;
    const otherRooms = v.apartment.rooms.filter((r) => r.id !== room?.id).map((r) => grow(m.box(r.rect), 3));
    const others: Box[] = [];
    for (const [id, bx] of taken) if (id !== bl.f.id) others.push(bx);
    let best: Placement | null = null;
    let bestCost = Infinity;
    for (const c of candidates(bl, fb, m.chipH)) {
      const cb = c.at;
      let cost = c.cost + outside(cb, canvas) * 60;
      const out = outside(cb, rb);
      if (out > 0) {
        let inOther = 0;
        for (const ob of otherRooms) inOther += overlap(cb, ob);
        // A label in the next room reads as that room's: far worse than crowding its own.
        cost += inOther * 30 + Math.max(0, out - inOther) * 1.5;
      }
      if (cost >= bestCost) continue;
      for (const p of placed) cost += overlap(cb, p) * 40;
      for (const p of others) cost += overlap(cb, p) * 20;
      for (const a of iconAreas) cost += overlap(cb, a) * 20;
      if (cost >= bestCost) continue;
      for (let i = 0; i < furnBoxes.length; i++) {
        if (i === bl.f.id && c.inside) continue;
        const fg = grow(furnBoxes[i]!, 2);
        const all = overlap(cb, fg);
        // A header lying on its own furniture's edge still says which it is (its icons
        // there hide the picture); on another's, it does not.
        if (i === bl.f.id) {
          const head = overlap(c.head, fg);
          cost += head + (all - head) * 5;
        } else cost += all * 5;
      }
      for (const d of doorBoxes) cost += overlap(cb, d) * 2;
      if (cost < bestCost) {
        bestCost = cost;
        best = c;
      }
    }
    return best!;
  };
  const order = [...blocks].sort((a, b) => b.at.w * b.at.h - a.at.w * a.at.h || a.f.id - b.f.id);
  for (let pass = 0; pass < 3; pass++) {
    let moved = false;
    for (const bl of order) {
      const chosen = bestFor(bl);
      if (chosen.at.x !== bl.at.x || chosen.at.y !== bl.at.y) moved = true;
      bl.at = chosen.at;
      bl.head = chosen.head;
      bl.inside = chosen.inside;
      if (!bl.onFurniture) bl.slot0 = chosen.slot0;
      taken.set(bl.f.id, grow(chosen.at, 2));
    }
    if (!moved) break;
  }
  return { rooms, blocks };
}


/** One place a block may go, with its cost before obstacles. */
interface Placement {
  at: Box;
  head: Box;
  slot0: { x: number; y: number };
  inside: boolean;
  cost: number;
}

/**
 * Where a block may go: inside its furniture when it fits, else with its header touching
 * (1 px off) or lying across one of the furniture's edges, slid along that edge but never
 * past it, and its tray of slots on the far side of the header. No candidate leaves the
 * header apart from its furniture, so whatever the crowding, a label stays attached.
 */
function candidates(bl: BlockLayout, fb: Box, chipH: number): Placement[] {
  const out: Placement[] = [];
  const hw = bl.headerW;
  const { w, h } = bl.at;
  const tray = bl.onFurniture ? 0 : h - chipH;
  const cx = fb.x + fb.w / 2;
  const cy = fb.y + fb.h / 2;
  // The header at (hx, hy); the tray under it (`up`: above it), left-aligned with it
  // (`right`: its right end under the header's right end).
  const put = (hx: number, hy: number, up: boolean, right: boolean, cost: number, inside = false): void => {
    const head = { x: hx, y: hy, w: hw, h: chipH };
    const at = { x: right ? hx + hw - w : hx, y: up ? hy - tray : hy, w, h };
    const slot0 = { x: at.x + INDENT, y: up ? at.y + 1 : hy + chipH + 2 };
    out.push({ at, head, slot0, inside, cost });
  };
  if (!bl.onFurniture && w <= fb.w - 4 && h <= fb.h - 4) put(cx - w / 2, cy - h / 2, false, false, -80, true);
  // Outside the edge, or half across it.
  for (const [depth, dc] of [[0, 0], [chipH / 2, 25]] as const) {
    // Along a horizontal edge: slid in 6 px steps while at least 8 px of it stays over the furniture.
    const lo = Math.min(cx - hw / 2, fb.x - hw + 8);
    const hi = Math.max(cx - hw / 2, fb.x + fb.w - 8);
    for (let hx = lo; hx <= hi + 0.01; hx += 6) {
      const slide = Math.abs(hx - (cx - hw / 2)) * 0.8 + dc;
      put(hx, fb.y + fb.h + 1 - depth, false, false, slide);
      put(hx, fb.y - chipH - 1 + depth, true, false, slide + 4);
    }
    // Along a vertical edge: the header's height over the furniture's, 4 px at least.
    const vlo = Math.min(cy - chipH / 2, fb.y - chipH + 4);
    const vhi = Math.max(cy - chipH / 2, fb.y + fb.h - 4);
    const dx = Math.min(depth, hw / 3);
    for (let hy = vlo; hy <= vhi + 0.01; hy += 4) {
      const slide = Math.abs(hy - (cy - chipH / 2)) * 0.8 + dc + 8;
      for (const up of [false, true]) {
        put(fb.x + fb.w + 1 - dx, hy, up, false, slide + (up ? 4 : 0));
        put(fb.x - hw - 1 + dx, hy, up, true, slide + (up ? 4 : 0));
      }
    }
  }
  return out;
}
