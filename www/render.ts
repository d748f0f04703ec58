// The floor plan: an SVG drawn from a View, in screen pixels (1 viewBox unit = 1 CSS px,
// so text keeps its size whatever the apartment). Static layers (rooms, walls, doors,
// furniture) are drawn once per episode and layout; the labels layer (room names,
// furniture headers and object chips, all focusable) is rebuilt only when objects move or
// something opens/closes; the agents layer moves every step.
import type { AgentView, Entity, FurnitureView, ObjectView, Placement, RoomView, View } from "./nopa";
import { svgEl as el } from "./dom";


/** Margin around the apartment, px. */
const MARGIN = 14;
const FONT = 13;
const ROOM_FONT = 15;
const ROW = 20;
const CHIP_H = 18;
const CHIP_PAD = 6;
const INDENT = 8;
/** Chips per column before a block wraps into a second column. */
const MAX_ROWS = 6;
/** Door opening, metres. */
const DOOR_W = 0.9;

type Rect = [number, number, number, number];

interface Box {
  x: number;
  y: number;
  w: number;
  h: number;
}

/** Key of an entity, "furniture:3", used to find it again after a redraw. */
export function entityKey(e: Entity): string {
  return `${e.kind}:${e.id}`;
}

/** The entity an element (or one of its ancestors) stands for, if any. */
export function entityOf(el: Element | null): { entity: Entity; el: Element } | null {
  const hit = el?.closest("[data-kind][data-id], [data-ref]");
  if (!hit) return null;
  const ref = hit.getAttribute("data-ref");
  const [kind, id] = ref ? ref.split(":") : [hit.getAttribute("data-kind"), hit.getAttribute("data-id")];
  if ((kind !== "room" && kind !== "furniture" && kind !== "object") || id == null) return null;
  return { entity: { kind, id: Number(id) }, el: hit };
}


function overlap(a: Box, b: Box): number {
  const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
}

/** Area of `a` outside `b`. */
function outside(a: Box, b: Box): number {
  return a.w * a.h - overlap(a, b);
}

function grow(b: Box, d: number): Box {
  return { x: b.x - d, y: b.y - d, w: b.w + 2 * d, h: b.h + 2 * d };
}

function placeIn(p: Placement): { rel: "on" | "in"; furniture: number } | null {
  if ("on" in p) return { rel: "on", furniture: p.on };
  if ("in" in p) return { rel: "in", furniture: p.in };
  return null;
}

function roomKind(label: string): string {
  return label.replace(/\s+/g, "");
}

function inRect(x: number, y: number, r: Rect): boolean {
  return x >= r[0] - 1e-6 && x <= r[2] + 1e-6 && y >= r[1] - 1e-6 && y <= r[3] + 1e-6;
}

/** The room a piece of furniture stands in (by its centre). */
export function roomOfFurniture(v: View, f: FurnitureView): RoomView | undefined {
  const cx = (f.rect[0] + f.rect[2]) / 2;
  const cy = (f.rect[1] + f.rect[3]) / 2;
  return v.apartment.rooms.find((r) => inRect(cx, cy, r.rect));
}

/** "open"/"closed" for openables, "" otherwise. */
export function openWord(f: FurnitureView): string {
  return f.openable ? (f.open ? "open" : "closed") : "";
}

/** Where an object is, in words: "on the kitchen table", "inside the fridge (closed)", "held by you". */
export function placeWords(v: View, o: ObjectView): string {
  const p = o.place;
  if ("held" in p) return p.held[0] === "main" ? "held by you" : `held by ${agentNames.thePartner}`;
  const where = placeIn(p);
  if (!where) return "";
  const f = v.apartment.furniture[where.furniture];
  if (!f) return "";
  if (where.rel === "on") return `on the ${f.label}`;
  return `inside the ${f.label}${f.openable ? ` (${openWord(f)})` : ""}`;
}

/**
 * What the page calls the other agent: "Helper" on the demo; a study names it as its
 * protocol says ("Your partner", never by its method).
 */
export const agentNames = { partner: "Helper", thePartner: "the helper" };

export interface PlanOptions {
  /** Width the plan may use, px. */
  width: number;
  /** Height the plan should fit in, px (soft: a small scale is clamped). */
  height: number;
}

/** The SVG floor plan of one episode. */
export class Plan {
  readonly svg: SVGSVGElement;
  private view: View | null = null;
  private scale = 50;
  private b: Rect = [0, 0, 1, 1];
  private layers: Record<"rooms" | "furniture" | "doors" | "labels" | "agents", SVGGElement> | null = null;
  private labelSig = "";
  /** Where each furniture block / room label was last drawn, so redraws move as little as possible. */
  private prevBlock = new Map<number, Box>();
  private prevRoom = new Map<number, Box>();
  private agentEls: SVGGElement[] = [];
  private measureCtx: CanvasRenderingContext2D | null = null;
  private family = "sans-serif";
  private widthCache = new Map<string, number>();
  /** Step duration, ms, for the walk animation. */
  stepMs = 250;

  constructor(svg: SVGSVGElement) {
    this.svg = svg;
  }

  /** Draws a new episode (or the same one at a new size) from scratch. */
  draw(v: View, opt: PlanOptions): void {
    this.view = v;
    const b = v.apartment.bounds;
    this.b = b;
    const aw = b[2] - b[0];
    const ah = b[3] - b[1];
    const byW = (opt.width - 2 * MARGIN) / aw;
    const byH = (opt.height - 2 * MARGIN) / ah;
    this.scale = Math.max(34, Math.min(90, byW, Math.max(byH, 48)));
    const W = Math.ceil(aw * this.scale + 2 * MARGIN);
    const H = Math.ceil(ah * this.scale + 2 * MARGIN);
    const svg = this.svg;
    svg.replaceChildren();
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    svg.setAttribute("width", String(W));
    svg.setAttribute("height", String(H));
    this.family = getComputedStyle(svg).fontFamily || "sans-serif";
    this.widthCache.clear();
    el("rect", { x: 0, y: 0, width: W, height: H, class: "backdrop" }, svg);
    const layers = {
      rooms: el("g", { class: "rooms" }, svg),
      doors: el("g", { class: "doors", "aria-hidden": "true" }, svg),
      furniture: el("g", { class: "furniture" }, svg),
      labels: el("g", { class: "labels" }, svg),
      agents: el("g", { class: "agents", "aria-hidden": "true" }, svg),
    };
    this.layers = layers;
    this.drawRooms(v, layers.rooms);
    this.drawDoors(v, layers.doors);
    this.drawFurniture(v, layers.furniture);
    this.labelSig = "";
    this.prevBlock.clear();
    this.prevRoom.clear();
    this.agentEls = [];
    this.update(v);
  }

  /** Brings the dynamic layers up to date with `v` (same episode as the last draw). */
  update(v: View): void {
    this.view = v;
    if (!this.layers) return;
    const sig = JSON.stringify([v.objects.map((o) => o.place), v.apartment.furniture.map((f) => f.open)]);
    if (sig !== this.labelSig) {
      this.labelSig = sig;
      const focused = entityOf(document.activeElement);
      const focusKey = focused && this.svg.contains(focused.el) ? entityKey(focused.entity) : null;
      this.drawFurnitureState(v);
      this.drawLabels(v, this.layers.labels);
      if (focusKey) this.find(focusKey)?.focus({ preventScroll: true });
    }
    this.drawAgents(v, this.layers.agents);
    this.svg.dataset.step = String(v.step);
    this.svg.dataset.busy = String(v.busy);
    for (const f of this.layers.furniture.querySelectorAll<SVGRectElement>("rect.furn")) {
      const id = Number(f.dataset.fid);
      f.classList.toggle("near-main", v.agents[0]?.near === id);
    }
  }

  /** Marks one piece of furniture (or none) as highlighted. */
  highlight(fid: number | null): void {
    if (!this.layers) return;
    for (const r of this.layers.furniture.querySelectorAll<SVGRectElement>("rect.furn")) {
      r.classList.toggle("hl", fid !== null && Number(r.dataset.fid) === fid);
    }
  }

  /** The focusable element for an entity key ("object:5"), if drawn. */
  find(key: string): (SVGElement & HTMLOrSVGElement) | null {
    const [kind, id] = key.split(":");
    return this.svg.querySelector<SVGElement>(`.ent[data-kind="${kind}"][data-id="${id}"]`);
  }

  private x(m: number): number {
    return MARGIN + (m - this.b[0]) * this.scale;
  }
  private y(m: number): number {
    return MARGIN + (m - this.b[1]) * this.scale;
  }
  private box(r: Rect): Box {
    return { x: this.x(r[0]), y: this.y(r[1]), w: (r[2] - r[0]) * this.scale, h: (r[3] - r[1]) * this.scale };
  }

  private textWidth(s: string, size: number, weight = 400): number {
    const key = `${weight}|${size}|${s}`;
    const hit = this.widthCache.get(key);
    if (hit !== undefined) return hit;
    if (!this.measureCtx) this.measureCtx = document.createElement("canvas").getContext("2d");
    let w = s.length * size * 0.6;
    if (this.measureCtx) {
      this.measureCtx.font = `${weight} ${size}px ${this.family}`;
      w = this.measureCtx.measureText(s).width;
    }
    this.widthCache.set(key, w);
    return w;
  }

  private drawRooms(v: View, g: SVGGElement): void {
    for (const r of v.apartment.rooms) {
      const b = this.box(r.rect);
      el("rect", { ...xywh(b), class: `room room-${roomKind(r.label)}`, "data-ref": `room:${r.id}` }, g);
    }
    // Walls on top of the fills, so doors can cut gaps into them.
    for (const r of v.apartment.rooms) {
      const b = this.box(r.rect);
      el("rect", { ...xywh(b), class: "wall" }, g);
    }
  }

  private drawDoors(v: View, g: SVGGElement): void {
    const half = (DOOR_W / 2) * this.scale;
    for (const [dx, dy] of v.apartment.doors) {
      const vertical = v.apartment.rooms.some(
        (r) => (Math.abs(r.rect[0] - dx) < 1e-6 || Math.abs(r.rect[2] - dx) < 1e-6) && dy > r.rect[1] && dy < r.rect[3],
      );
      const x = this.x(dx);
      const y = this.y(dy);
      if (vertical) {
        el("line", { x1: x, y1: y - half, x2: x, y2: y + half, class: "door-gap" }, g);
        el("line", { x1: x - 5, y1: y - half, x2: x + 5, y2: y - half, class: "door-jamb" }, g);
        el("line", { x1: x - 5, y1: y + half, x2: x + 5, y2: y + half, class: "door-jamb" }, g);
      } else {
        el("line", { x1: x - half, y1: y, x2: x + half, y2: y, class: "door-gap" }, g);
        el("line", { x1: x - half, y1: y - 5, x2: x - half, y2: y + 5, class: "door-jamb" }, g);
        el("line", { x1: x + half, y1: y - 5, x2: x + half, y2: y + 5, class: "door-jamb" }, g);
      }
    }
  }

  private drawFurniture(v: View, g: SVGGElement): void {
    for (const f of v.apartment.furniture) {
      const b = this.box(f.rect);
      el(
        "rect",
        {
          ...xywh(b),
          rx: 2,
          class: `furn ${f.openable ? "openable" : "surface"}`,
          "data-ref": `furniture:${f.id}`,
          "data-fid": f.id,
        },
        g,
      );
    }
  }

  private drawFurnitureState(v: View): void {
    if (!this.layers) return;
    for (const r of this.layers.furniture.querySelectorAll<SVGRectElement>("rect.furn")) {
      const f = v.apartment.furniture[Number(r.dataset.fid)];
      r.classList.toggle("is-open", !!f?.open);
    }
  }

  /** Room names, furniture headers with their objects as chips, laid out without overlaps where possible. */
  private drawLabels(v: View, g: SVGGElement): void {
    g.replaceChildren();
    const S = this.scale;
    const canvas: Box = { x: 2, y: 2, w: this.x(this.b[2]) + MARGIN - 4, h: this.y(this.b[3]) + MARGIN - 4 };
    const furnBoxes = v.apartment.furniture.map((f) => this.box(f.rect));
    const placed: Box[] = [];
    // Doors should stay readable: treat them as small obstacles.
    const doorBoxes = v.apartment.doors.map(([dx, dy]) => grow({ x: this.x(dx), y: this.y(dy), w: 0, h: 0 }, (DOOR_W / 2) * S));

    // Where the agents stand now (circle and name), so labels are not hidden under them.
    const ar = Math.max(8, 0.2 * S);
    const agentSpots: Box[] = v.agents.map((a) => {
      const x = this.x(a.pos[0]);
      const y = this.y(a.pos[1]);
      return a.id === "main"
        ? { x: x - ar - 36, y: y - ar - 2, w: 2 * ar + 36, h: 2 * ar + 4 }
        : { x: x - ar, y: y - ar - 2, w: 2 * ar + 56, h: 2 * ar + 4 };
    });

    // Room labels: preferably a corner with no furniture in the way; placed once before the
    // furniture blocks (which avoid them) and again after (to move off any block that had to overlap).
    const roomLabel = new Map<number, Box>();
    const placeRoomLabel = (r: RoomView, obstacles: Box[]): Box => {
      const rb = this.box(r.rect);
      const text = r.label.toUpperCase();
      const w = this.textWidth(text, ROOM_FONT, 700) + 12;
      const h = ROOM_FONT + 9;
      const pad = 6;
      const cands: Box[] = [
        { x: rb.x + pad, y: rb.y + pad, w, h },
        { x: rb.x + rb.w - pad - w, y: rb.y + pad, w, h },
        { x: rb.x + pad, y: rb.y + rb.h - pad - h, w, h },
        { x: rb.x + rb.w - pad - w, y: rb.y + rb.h - pad - h, w, h },
        { x: rb.x + (rb.w - w) / 2, y: rb.y + pad, w, h },
        { x: rb.x + (rb.w - w) / 2, y: rb.y + rb.h - pad - h, w, h },
        { x: rb.x + (rb.w - w) / 2, y: rb.y + (rb.h - h) / 2, w, h },
      ];
      const nPreferred = cands.length;
      // On the outer wall, like a tab (the label has a solid background).
      const outer: Box[] = [];
      const xs = [rb.x + 12, rb.x + (rb.w - w) / 2, rb.x + rb.w - 12 - w];
      const ys = [rb.y + 12, rb.y + (rb.h - h) / 2, rb.y + rb.h - 12 - h];
      if (Math.abs(r.rect[1] - this.b[1]) < 1e-6) for (const x of xs) outer.push({ x, y: rb.y - h / 2, w, h });
      if (Math.abs(r.rect[3] - this.b[3]) < 1e-6) for (const x of xs) outer.push({ x, y: rb.y + rb.h - h / 2, w, h });
      if (Math.abs(r.rect[0] - this.b[0]) < 1e-6 && w < 2 * MARGIN) for (const y of ys) outer.push({ x: rb.x - w / 2, y, w, h });
      cands.push(...outer);
      const nOuter = cands.length;
      for (let y = rb.y + pad; y + h <= rb.y + rb.h - pad; y += 12) {
        for (let x = rb.x + pad; x + w <= rb.x + rb.w - pad; x += 16) cands.push({ x, y, w, h });
      }
      const prev = this.prevRoom.get(r.id);
      if (prev && prev.w === w) cands.push(prev);
      let best = cands[0]!;
      let bestCost = Infinity;
      cands.forEach((c, i) => {
        let cost = i < nPreferred ? i * 5 : i < nOuter ? 45 : 60;
        if (prev) cost += Math.min(200, (Math.abs(c.x - prev.x) + Math.abs(c.y - prev.y)) * 2);
        for (const fb of furnBoxes) cost += overlap(grow(c, 4), fb) * 4;
        for (const d of doorBoxes) cost += overlap(c, d) * 2;
        for (const o of obstacles) cost += overlap(grow(c, 3), o) * 14;
        if (cost < bestCost) {
          bestCost = cost;
          best = c;
        }
      });
      return best;
    };
    // On the first layout of an episode, keep room names off the agents' starting spots too.
    const agentBoxes: Box[] =
      this.prevRoom.size === 0
        ? v.agents.map((a) => ({ x: this.x(a.pos[0]) - 60, y: this.y(a.pos[1]) - 22, w: 120, h: 40 }))
        : [];
    for (const r of v.apartment.rooms) {
      const best = placeRoomLabel(r, agentBoxes);
      roomLabel.set(r.id, best);
      placed.push(grow(best, 2));
    }

    // Which objects are where.
    const at = new Map<number, ObjectView[]>();
    for (const o of v.objects) {
      const p = placeIn(o.place);
      if (!p) continue;
      let list = at.get(p.furniture);
      if (!list) at.set(p.furniture, (list = []));
      list.push(o);
    }
    for (const list of at.values()) list.sort((a, b) => a.label.localeCompare(b.label) || a.id - b.id);

    // Furniture blocks: a header, then the objects as chips, in one of a few shapes
    // (one column, or rows of chips of a bounded width); placement tries every shape.
    interface Shape {
      w: number;
      h: number;
      /** Chip positions relative to the block's top-left corner. */
      chips: { x: number; y: number }[];
    }
    interface Block {
      f: FurnitureView;
      header: string;
      headerW: number;
      objs: ObjectView[];
      chipW: number[];
      shapes: Shape[];
      shape: Shape | null;
      at: Box | null;
      inside: boolean;
    }
    const blocks: Block[] = v.apartment.furniture.map((f) => {
      const header = f.openable ? `${f.label} (${openWord(f)})` : f.label;
      const headerW = this.textWidth(header, FONT, 600) + 2 * CHIP_PAD;
      const objs = at.get(f.id) ?? [];
      const chipW = objs.map((o) => this.textWidth(o.label, FONT - 1) + 2 * CHIP_PAD);
      const shapes: Shape[] = [];
      const seen = new Set<string>();
      const widest = Math.max(0, ...chipW);
      for (const maxW of [0, Math.max(headerW - INDENT, 150), Math.max(headerW - INDENT, 195), Math.max(headerW - INDENT, 240)]) {
        const chips: { x: number; y: number }[] = [];
        let x = 0;
        let row = 0;
        let rowW = 0;
        chipW.forEach((cw, i) => {
          const limit = maxW === 0 ? 0 : Math.max(maxW, widest);
          if (i > 0 && (limit === 0 || x + cw > limit)) {
            row++;
            x = 0;
          }
          chips.push({ x: INDENT + x, y: CHIP_H + 2 + row * ROW });
          x += cw + 4;
          rowW = Math.max(rowW, x - 4);
        });
        if (maxW === 0 && objs.length > MAX_ROWS) continue;
        const rows = objs.length ? row + 1 : 0;
        const shape = { w: Math.max(headerW, INDENT + rowW), h: CHIP_H + rows * ROW + 1, chips };
        const k = `${Math.round(shape.w)}x${shape.h}`;
        if (!seen.has(k)) {
          seen.add(k);
          shapes.push(shape);
        }
      }
      return { f, header, headerW, objs, chipW, shapes, shape: null, at: null, inside: false };
    });
    const area = (b: Block) => Math.min(...b.shapes.map((s) => s.w * s.h));
    const order = [...blocks].sort((a, b) => area(b) - area(a) || a.f.id - b.f.id);
    const fixed = placed.slice();
    const taken = new Map<number, Box>();
    const bestFor = (bl: Block): { b: Box; inside: boolean; shape: Shape } | null => {
      const fb = furnBoxes[bl.f.id]!;
      const room = roomOfFurniture(v, bl.f);
      const rb = room ? grow(this.box(room.rect), -3) : canvas;
      const otherRooms = v.apartment.rooms.filter((r) => r.id !== room?.id).map((r) => grow(this.box(r.rect), 3));
      const cx = fb.x + fb.w / 2;
      const cy = fb.y + fb.h / 2;
      const others: Box[] = [];
      for (const [id, bx] of taken) if (id !== bl.f.id) others.push(bx);
      let best: { b: Box; inside: boolean; shape: Shape } | null = null;
      let bestCost = Infinity;
      const prev = this.prevBlock.get(bl.f.id);
      bl.shapes.forEach((shape, si) => {
        const { w, h } = shape;
        const cands: { b: Box; cost: number; inside: boolean }[] = [];
        if (prev) {
          // Same top-left corner as last time (with the new size).
          const b = { x: prev.x, y: prev.y, w, h };
          const inside = b.x >= fb.x && b.y >= fb.y && b.x + w <= fb.x + fb.w && b.y + h <= fb.y + fb.h;
          cands.push({ b, cost: si * 20, inside });
        }
        if (w <= fb.w - 4 && h <= fb.h - 4) cands.push({ b: { x: cx - w / 2, y: cy - h / 2, w, h }, cost: -80, inside: true });
        for (const gap of [4, 14, 28, 46, 70, 100]) {
          const gc = (gap - 4) * 12 + si * 20;
          for (let k = -9; k <= 9; k++) {
            const sy = k * 12;
            const sx = k * 16;
            const slide = Math.abs(k) * 12;
            cands.push({ b: { x: fb.x + fb.w + gap, y: cy - h / 2 + sy, w, h }, cost: gc + slide, inside: false });
            cands.push({ b: { x: fb.x - gap - w, y: cy - h / 2 + sy, w, h }, cost: gc + slide, inside: false });
            cands.push({ b: { x: cx - w / 2 + sx, y: fb.y + fb.h + gap, w, h }, cost: gc + slide, inside: false });
            cands.push({ b: { x: cx - w / 2 + sx, y: fb.y - gap - h, w, h }, cost: gc + slide, inside: false });
          }
          for (const y of [fb.y, fb.y + fb.h - h]) {
            cands.push({ b: { x: fb.x + fb.w + gap, y, w, h }, cost: gc, inside: false });
            cands.push({ b: { x: fb.x - gap - w, y, w, h }, cost: gc, inside: false });
          }
          for (const x of [fb.x, fb.x + fb.w - w]) {
            cands.push({ b: { x, y: fb.y + fb.h + gap, w, h }, cost: gc, inside: false });
            cands.push({ b: { x, y: fb.y - gap - h, w, h }, cost: gc, inside: false });
          }
        }
        for (const c of cands) {
          let cost = c.cost;
          const cb = c.b;
          if (prev) cost += Math.min(400, (Math.abs(cb.x - prev.x) + Math.abs(cb.y - prev.y)) * 3);
          cost += outside(cb, canvas) * 60;
          // Spilling into another room is confusing; into the empty space outside the apartment, less so.
          const out = outside(cb, rb);
          if (out > 0) {
            let inOther = 0;
            for (const ob of otherRooms) inOther += overlap(cb, ob);
            cost += inOther * 10 + Math.max(0, out - inOther) * 4;
          }
          if (cost >= bestCost) continue;
          for (const p of fixed) cost += overlap(cb, p) * 40;
          for (const p of others) cost += overlap(cb, p) * 14;
          if (cost >= bestCost) continue;
          for (let i = 0; i < furnBoxes.length; i++) {
            if (i === bl.f.id && c.inside) continue;
            cost += overlap(cb, grow(furnBoxes[i]!, 2)) * (i === bl.f.id ? 3 : 5);
          }
          for (const d of doorBoxes) cost += overlap(cb, d) * 2;
          for (const a of agentSpots) cost += overlap(cb, a) * 8;
          if (cost < bestCost) {
            bestCost = cost;
            best = { b: cb, inside: c.inside, shape };
          }
        }
      });
      return best;
    };
    // Greedy, biggest first; then a few rounds of re-placing each block among all the others.
    for (let pass = 0; pass < 3; pass++) {
      let moved = false;
      for (const bl of order) {
        const chosen = bestFor(bl);
        if (!chosen) continue;
        const same = bl.at && bl.at.x === chosen.b.x && bl.at.y === chosen.b.y && bl.shape === chosen.shape;
        if (!same) moved = true;
        bl.at = chosen.b;
        bl.inside = chosen.inside;
        bl.shape = chosen.shape;
        taken.set(bl.f.id, grow(chosen.b, 2));
      }
      if (!moved) break;
    }

    const blockBoxes = [...taken.values()];
    for (const r of v.apartment.rooms) {
      const best = placeRoomLabel(r, [...blockBoxes, ...agentBoxes]);
      roomLabel.set(r.id, best);
      this.prevRoom.set(r.id, best);
    }
    for (const bl of blocks) if (bl.at) this.prevBlock.set(bl.f.id, bl.at);

    // Emit in reading/tab order: per room, its name, then each piece of furniture followed by its objects.
    const furnIn = new Map<number, FurnitureView[]>();
    for (const f of v.apartment.furniture) {
      const r = roomOfFurniture(v, f);
      const id = r ? r.id : -1;
      let list = furnIn.get(id);
      if (!list) furnIn.set(id, (list = []));
      list.push(f);
    }
    const roomIds = [...v.apartment.rooms.map((r) => r.id), -1];
    for (const rid of roomIds) {
      const room = v.apartment.rooms.find((r) => r.id === rid);
      if (room) {
        const lb = roomLabel.get(room.id)!;
        const gr = el(
          "g",
          {
            class: `ent room-label rl-${roomKind(room.label)}`,
            tabindex: 0,
            role: "button",
            "aria-label": `${room.label}, room`,
            "data-kind": "room",
            "data-id": room.id,
            "data-label": room.label,
          },
          g,
        );
        el("rect", { ...xywh(lb), rx: 4, class: "bg" }, gr);
        el("text", { x: lb.x + 6, y: lb.y + lb.h / 2, class: "room-name" }, gr, room.label.toUpperCase());
      }
      const list = (furnIn.get(rid) ?? []).slice().sort((a, b) => a.rect[1] - b.rect[1] || a.rect[0] - b.rect[0]);
      for (const f of list) {
        const bl = blocks[f.id]!;
        if (bl.at && bl.shape) this.emitBlock(v, g, bl.f, bl.at, bl.header, bl.headerW, bl.objs, bl.chipW, bl.shape.chips, room, furnBoxes[f.id]!, bl.inside);
      }
    }
  }

  private emitBlock(
    v: View,
    g: SVGGElement,
    f: FurnitureView,
    at: Box,
    header: string,
    headerW: number,
    objs: ObjectView[],
    chipW: number[],
    chipAt: { x: number; y: number }[],
    room: RoomView | undefined,
    fb: Box,
    inside: boolean,
  ): void {
    const roomWords = room ? `, in the ${room.label}` : "";
    // A leader line when the block does not touch its furniture.
    if (!inside) {
      const hb: Box = { x: at.x, y: at.y, w: headerW, h: CHIP_H };
      const gapX = Math.max(fb.x - (hb.x + hb.w), hb.x - (fb.x + fb.w), 0);
      const gapY = Math.max(fb.y - (hb.y + hb.h), hb.y - (fb.y + fb.h), 0);
      if (gapX > 8 || gapY > 8) {
        const px = clamp(fb.x + fb.w / 2, hb.x, hb.x + hb.w);
        const py = clamp(fb.y + fb.h / 2, hb.y, hb.y + hb.h);
        const qx = clamp(px, fb.x, fb.x + fb.w);
        const qy = clamp(py, fb.y, fb.y + fb.h);
        el("line", { x1: px, y1: py, x2: qx, y2: qy, class: "leader" }, g);
      }
    }
    const state = openWord(f);
    const gf = el(
      "g",
      {
        class: `ent furn-label${f.openable ? (f.open ? " is-open" : " is-closed") : ""}`,
        tabindex: 0,
        role: "button",
        "aria-label": `${f.label}${state ? `, ${state}` : ""}${roomWords}${objs.length ? `, ${objs.length} object${objs.length > 1 ? "s" : ""}` : ""}`,
        "data-kind": "furniture",
        "data-id": f.id,
        "data-class": f.class,
        "data-label": f.label,
        "data-openable": String(f.openable),
        "data-open": String(f.open),
      },
      g,
    );
    el("rect", { x: at.x, y: at.y, width: headerW, height: CHIP_H, rx: 3, class: "bg" }, gf);
    el("text", { x: at.x + CHIP_PAD, y: at.y + CHIP_H / 2, class: "furn-name" }, gf, header);
    objs.forEach((o, i) => {
      const x = at.x + (chipAt[i]?.x ?? INDENT);
      const y = at.y + (chipAt[i]?.y ?? CHIP_H + 2 + i * ROW);
      const p = placeIn(o.place)!;
      const hidden = p.rel === "in" && f.openable && !f.open;
      const go = el(
        "g",
        {
          class: `ent chip chip-${p.rel}${hidden ? " chip-closed" : ""}`,
          tabindex: 0,
          role: "button",
          "aria-label": `${o.label}, ${placeWords(v, o)}${roomWords}`,
          "data-kind": "object",
          "data-id": o.id,
          "data-class": o.class,
          "data-label": o.label,
          "data-rel": p.rel,
          "data-furniture": f.id,
        },
        g,
      );
      el("rect", { x, y, width: chipW[i]!, height: CHIP_H - 1, rx: 8, class: "bg" }, go);
      el("text", { x: x + CHIP_PAD, y: y + (CHIP_H - 1) / 2, class: "chip-name" }, go, o.label);
    });
  }

  private drawAgents(v: View, g: SVGGElement): void {
    const r = Math.max(8, 0.2 * this.scale);
    v.agents.forEach((a: AgentView, i) => {
      let ag = this.agentEls[i];
      const main = a.id === "main";
      if (!ag) {
        ag = el("g", { class: `agent agent-${a.id}` }, g);
        el("circle", { cx: 0, cy: 0, r, class: "body" }, ag);
        const name = main ? "You" : agentNames.partner;
        const lx = main ? -r - 4 : r + 4;
        const anchor = main ? "end" : "start";
        el("text", { x: lx, y: -2, "text-anchor": anchor, class: "agent-name halo" }, ag, name);
        el("text", { x: lx, y: -2, "text-anchor": anchor, class: "agent-name" }, ag, name);
        el("text", { x: lx, y: 14, "text-anchor": anchor, class: "agent-holds halo" }, ag);
        el("text", { x: lx, y: 14, "text-anchor": anchor, class: "agent-holds" }, ag);
        this.agentEls[i] = ag;
      }
      const held = a.hands.filter((h): h is number => h !== null).map((h) => v.objects[h]?.label ?? `object ${h}`);
      for (const t of ag.querySelectorAll("text.agent-holds")) t.textContent = held.length ? `holding ${held.join(", ")}` : "";
      ag.style.transitionDuration = `${Math.round(this.stepMs)}ms`;
      ag.style.transform = `translate(${this.x(a.pos[0]).toFixed(1)}px, ${this.y(a.pos[1]).toFixed(1)}px)`;
    });
  }
}

function xywh(b: Box): Record<string, number> {
  return { x: b.x, y: b.y, width: b.w, height: b.h };
}

function clamp(x: number, lo: number, hi: number): number {
  return Math.max(lo, Math.min(hi, x));
}
