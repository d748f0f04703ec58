/**
 * The plan's label layout: where each room name, furniture header and tray of object icons
 * goes, chosen once per episode and size by scoring candidate places (overlaps with
 * furniture, doors, other labels and other rooms cost; staying near the furniture pays).
 *
 * @module
 */
import type { FurnitureView, RoomView, View } from "../core/nopa";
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
  /** The header (and, unless `onFurniture`, the tray of slots under it). */
  at: Box;
  /** Icons drawn on the furniture's own rectangle (at `slot0`, absolute) rather than under the header. */
  onFurniture: boolean;
  cols: number;
  /** The first icon slot: absolute if `onFurniture`, else relative to `at`. */
  slot0: { x: number; y: number };
  /** The header sits inside the furniture's rectangle. */
  inside: boolean;
}

export interface Layout {
  rooms: Map<number, Box>;
  blocks: BlockLayout[];
}

/**
 * Where every label goes, computed once per draw (apartment and size) and kept for the
 * whole episode: room names, furniture headers, and a tray of icon slots per piece of
 * furniture (inside the furniture when its objects fit there, else under its header).
 * Only the icons in the slots change when objects move; a header's width is reserved
 * for its longest text, so opening or closing changes its look, not its place.
 */
export function layoutLabels(v: View, m: Metrics): Layout {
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

  // Slots per piece of furniture: what is there now plus what the goal will bring.
  const count = new Map<number, number>();
  for (const o of v.objects) {
    const p = placeIn(o.place);
    if (p) count.set(p.furniture, (count.get(p.furniture) ?? 0) + 1);
  }
  for (const g of v.goal) count.set(g.furniture, (count.get(g.furniture) ?? 0) + g.need);

  const blocks: BlockLayout[] = v.apartment.furniture.map((f) => {
    const headers = f.openable ? [`${f.label} (closed)`, `${f.label} (open)`] : [f.label];
    const headerW = Math.max(...headers.map((t) => m.textWidth(t, m.font, 600))) + 2 * CHIP_PAD;
    const cap = Math.max(1, count.get(f.id) ?? 0);
    const fb = furnBoxes[f.id]!;
    const fcols = Math.floor((fb.w - 2) / PITCH);
    const frows = Math.floor((fb.h - 2) / PITCH);
    // On or in the furniture itself when every slot fits there.
    if (fcols * frows >= cap) {
      const cols = Math.min(fcols, cap);
      const rows = Math.ceil(cap / cols);
      const x0 = fb.x + (fb.w - cols * PITCH) / 2 + (PITCH - ICON) / 2;
      const y0 = fb.y + (fb.h - rows * PITCH) / 2 + (PITCH - ICON) / 2;
      return { f, headerW, at: { x: 0, y: 0, w: headerW, h: m.chipH }, onFurniture: true, cols, slot0: { x: x0, y: y0 }, inside: false };
    }
    const cols = Math.min(cap, Math.max(3, Math.floor((headerW - INDENT) / PITCH)));
    const rows = Math.ceil(cap / cols);
    const w = Math.max(headerW, INDENT + cols * PITCH);
    return { f, headerW, at: { x: 0, y: 0, w, h: m.chipH + 2 + rows * PITCH }, onFurniture: false, cols, slot0: { x: INDENT, y: m.chipH + 2 }, inside: false };
  });

  const taken = new Map<number, Box>();
  const bestFor = (bl: BlockLayout): { b: Box; inside: boolean } => {
    const fb = furnBoxes[bl.f.id]!;
    const room = roomOfFurniture(v, bl.f);
    const rb = room ? grow(m.box(room.rect), -3) : canvas;
    const otherRooms = v.apartment.rooms.filter((r) => r.id !== room?.id).map((r) => grow(m.box(r.rect), 3));
    const { w, h } = bl.at;
    const cx = fb.x + fb.w / 2;
    const cy = fb.y + fb.h / 2;
    const others: Box[] = [];
    for (const [id, bx] of taken) if (id !== bl.f.id) others.push(bx);
    // Icons drawn on a piece of furniture are obstacles too.
    const cands: { b: Box; cost: number; inside: boolean }[] = [];
    if (!bl.onFurniture && w <= fb.w - 4 && h <= fb.h - 4) cands.push({ b: { x: cx - w / 2, y: cy - h / 2, w, h }, cost: -80, inside: true });
    for (const gap of [3, 10, 20, 34, 52, 76]) {
      const gc = (gap - 3) * 10;
      for (let k = -8; k <= 8; k++) {
        const slide = Math.abs(k) * 10;
        cands.push({ b: { x: fb.x + fb.w + gap, y: cy - h / 2 + k * 10, w, h }, cost: gc + slide, inside: false });
        cands.push({ b: { x: fb.x - gap - w, y: cy - h / 2 + k * 10, w, h }, cost: gc + slide, inside: false });
        cands.push({ b: { x: cx - w / 2 + k * 14, y: fb.y + fb.h + gap, w, h }, cost: gc + slide, inside: false });
        cands.push({ b: { x: cx - w / 2 + k * 14, y: fb.y - gap - h, w, h }, cost: gc + slide, inside: false });
      }
    }
    let best = cands[0]!;
    let bestCost = Infinity;
    for (const c of cands) {
      const cb = c.b;
      let cost = c.cost + outside(cb, canvas) * 60;
      const out = outside(cb, rb);
      if (out > 0) {
        let inOther = 0;
        for (const ob of otherRooms) inOther += overlap(cb, ob);
        cost += inOther * 10 + Math.max(0, out - inOther) * 1.5;
      }
      if (cost >= bestCost) continue;
      for (const p of placed) cost += overlap(cb, p) * 40;
      for (const p of others) cost += overlap(cb, p) * 20;
      if (cost >= bestCost) continue;
      for (let i = 0; i < furnBoxes.length; i++) {
        if (i === bl.f.id && c.inside) continue;
        cost += overlap(cb, grow(furnBoxes[i]!, 2)) * (i === bl.f.id ? 3 : 5);
      }
      for (const d of doorBoxes) cost += overlap(cb, d) * 2;
      if (cost < bestCost) {
        bestCost = cost;
        best = c;
      }
    }
    return best;
  };
  const order = [...blocks].sort((a, b) => b.at.w * b.at.h - a.at.w * a.at.h || a.f.id - b.f.id);
  for (let pass = 0; pass < 3; pass++) {
    let moved = false;
    for (const bl of order) {
      const chosen = bestFor(bl);
      if (chosen.b.x !== bl.at.x || chosen.b.y !== bl.at.y) moved = true;
      bl.at = chosen.b;
      bl.inside = chosen.inside;
      taken.set(bl.f.id, grow(chosen.b, 2));
    }
    if (!moved) break;
  }
  return { rooms, blocks };
}

