// The floor plan: an SVG drawn from a View, in screen pixels (1 viewBox unit = 1 CSS px,
// so text keeps its size whatever the apartment). Static layers (rooms, walls, doors,
// furniture pictures) are drawn once per episode and size, and so is the label layout
// (room names, furniture headers, slots for object icons): the labels layer is re-emitted
// at the same places when objects move or something opens/closes; the agents layer (dots
// with what they hold) moves every step.
import type { AgentView, FurnitureView, ObjectView, RoomView } from "../core/types";
import { focusedElement, svgEl as el } from "../core/dom";
import { entityKey, entityOf } from "./entity";
import { defineIcons, drawFurnitureShape, iconId } from "./icons";
import { CHIP_PAD, DOOR_W, ICON, PITCH, grow, layoutLabels, outside, overlap, type BlockLayout, type Box, type Layout, type PlanView } from "./labels";
import { HELPER_NAMES, openWord, placeIn, placeWords, roomOfFurniture, type AgentNames, type Rect } from "./words";


/** Margin around the apartment, px. */
const MARGIN = 14;
/** Label text sizes, px (smaller on a small plan: style.css `.small`). */
const FONT = 13;
const ROOM_FONT = 15;
const SMALL_FONT = 11;
const SMALL_ROOM_FONT = 13;
const CHIP_H_BIG = 18;
/** The smallest target a finger or a pointer gets, CSS px (WCAG 2.2, target size minimum). */
const MIN_TARGET = 24;
/** How far an agent's dot may move off its spot to keep clear of the labels, px. */
const DOT_REACH = 64;
/** An agent's dot, and the icons in its hands, px. */
const AGENT_R = 9;
const HELD = 13;

function roomKind(label: string): string {
  return label.replace(/\s+/g, "");
}

export interface PlanOptions {
  /** Width the plan may use, px. */
  width: number;
  /** Height the plan should fit in, px (soft: a small scale is clamped). */
  height: number;
}

/** The SVG floor plan of one episode. */
export class Plan {
  readonly svg: SVGSVGElement;
  /** Whether the helper's dot is drawn: not in a study's trial where the participant works alone. */
  showPartner = true;
  /** What the other agent is called (its dot's letter and title, the objects it holds). */
  names: AgentNames = HELPER_NAMES;
  private scale = 50;
  private font = FONT;
  private roomFont = ROOM_FONT;
  private chipH = CHIP_H_BIG;
  /** Left margin beside the apartment, px, and the drawing's width. */
  private ox = 0;
  private oy = 0;
  private canvasW = 0;
  private b: Rect = [0, 0, 1, 1];
  private layers: Record<"rooms" | "furniture" | "doors" | "hits" | "labels" | "agents", SVGGElement> | null = null;
  private labelSig = "";
  /** Where the labels go, for the whole episode (see {@link layoutLabels}). */
  private layout: Layout | null = null;
  /** The one plan entity in the Tab order (roving tabindex); arrow keys move it. */
  private rovingKey: string | null = null;
  private agentEls: SVGGElement[] = [];
  /** The drawn labels' boxes (room names, headers, icons), which the agents' dots keep off. */
  private labelBoxes: Box[] = [];
  /** The smallest hit area, in drawing units: 24 CSS px once the page has shrunk the drawing to its box. */
  private hit = MIN_TARGET;
  private measureCtx: CanvasRenderingContext2D | null = null;
  private family = "sans-serif";
  private widthCache = new Map<string, number>();
  /** Step duration, ms, for the walk animation. */
  stepMs = 250;

  constructor(svg: SVGSVGElement) {
    this.svg = svg;
  }

  /** Draws a new episode (or the same one at a new size) from scratch. */
  draw(v: PlanView, opt: PlanOptions): void {
    const b = v.apartment.bounds;
    this.b = b;
    const aw = b[2] - b[0];
    const ah = b[3] - b[1];
    const byW = (opt.width - 2 * MARGIN) / aw;
    const byH = (opt.height - 2 * MARGIN) / ah;
    this.scale = Math.max(26, Math.min(90, byW, byH));
    const small = this.scale < 36;
    this.font = small ? SMALL_FONT : FONT;
    this.roomFont = small ? SMALL_ROOM_FONT : ROOM_FONT;
    this.chipH = small ? 15 : CHIP_H_BIG;
    this.svg.classList.toggle("small", small);
    // Room to spare beside the apartment (up to 200 px a side) takes labels that would crowd it.
    const inner = Math.ceil(aw * this.scale + 2 * MARGIN);
    const W = Math.min(Math.max(inner, Math.floor(opt.width)), inner + 400);
    this.ox = Math.floor((W - inner) / 2);
    // A plan too narrow for room beside it (a phone) gets some above and below instead.
    this.oy = W - inner < 80 ? 44 : 0;
    const H = Math.ceil(ah * this.scale + 2 * MARGIN + 2 * this.oy);
    this.canvasW = W;
    // style.css shrinks a drawing wider than its box (max-width: 100%): targets shrink with it.
    this.hit = Math.ceil((MIN_TARGET + 2) / Math.min(1, Math.floor(opt.width) / W));
    const svg = this.svg;
    svg.replaceChildren();
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    svg.setAttribute("width", String(W));
    svg.setAttribute("height", String(H));
    this.family = getComputedStyle(svg).fontFamily || "sans-serif";
    this.widthCache.clear();
    defineIcons(svg);
    el("rect", { x: 0, y: 0, width: W, height: H, class: "backdrop" }, svg);
    const layers = {
      rooms: el("g", { class: "rooms" }, svg),
      doors: el("g", { class: "doors", "aria-hidden": "true" }, svg),
      furniture: el("g", { class: "furniture" }, svg),
      // Under the labels: a label's hit area never takes a tap from a neighbour's picture.
      hits: el("g", { class: "hits" }, svg),
      labels: el("g", { class: "labels" }, svg),
      agents: el("g", { class: "agents", "aria-hidden": "true" }, svg),
    };
    this.layers = layers;
    this.drawRooms(v, layers.rooms);
    this.drawDoors(v, layers.doors);
    this.drawFurniture(v, layers.furniture);
    this.labelSig = "";
    this.layout = layoutLabels(v, {
      scale: this.scale,
      canvas: { x: 2, y: 2, w: this.canvasW - 4, h: this.y(this.b[3]) + MARGIN + this.oy - 4 },
      x: (m) => this.x(m),
      y: (m) => this.y(m),
      box: (r) => this.box(r),
      textWidth: (t, size, weight) => this.textWidth(t, size, weight),
      font: this.font,
      roomFont: this.roomFont,
      chipH: this.chipH,
    });
    this.agentEls = [];
    this.update(v);
  }

  /** Brings the dynamic layers up to date with `v` (same episode as the last draw). */
  update(v: PlanView): void {
    if (!this.layers) return;
    const sig = JSON.stringify([v.objects.map((o) => o.place), v.apartment.furniture.map((f) => f.open)]);
    if (sig !== this.labelSig) {
      this.labelSig = sig;
      const focused = entityOf(focusedElement());
      const focusKey = focused && this.svg.contains(focused.el) ? entityKey(focused.entity) : null;
      this.drawFurnitureState(v);
      this.drawLabels(v, this.layers.labels);
      this.applyRoving();
      if (focusKey) this.find(focusKey)?.focus({ preventScroll: true });
    }
    this.drawAgents(v, this.layers.agents);
    this.svg.dataset.step = String(v.step);
    this.svg.dataset.busy = String(v.busy);
    for (const f of this.layers.furniture.querySelectorAll<SVGRectElement>("rect.furn")) {
      const id = Number(f.dataset.fid);
      f.classList.toggle("near-main", v.agents.find((a) => a.id === this.names.me)?.near === id);
    }
  }

  /** Marks one piece of furniture (or none) as highlighted. */
  highlight(fid: number | null): void {
    if (!this.layers) return;
    for (const r of this.layers.furniture.querySelectorAll<SVGRectElement>("rect.furn")) {
      r.classList.toggle("hl", fid !== null && Number(r.dataset.fid) === fid);
    }
  }

  /**
   * Makes entity `key` the plan's one Tab stop (the others are reached with the arrow
   * keys); if it is not drawn, the first room name is.
   */
  setRoving(key: string | null): void {
    this.rovingKey = key;
    this.applyRoving();
  }

  private applyRoving(): void {
    const ents = [...this.svg.querySelectorAll<SVGElement>(".ent")];
    const stop = (this.rovingKey && this.find(this.rovingKey)) || ents[0] || null;
    for (const e of ents) e.setAttribute("tabindex", e === stop ? "0" : "-1");
  }

  /** Every focusable entity on the plan with its centre on screen. */
  entities(): { el: SVGElement; key: string; x: number; y: number }[] {
    const out: { el: SVGElement; key: string; x: number; y: number }[] = [];
    for (const e of this.svg.querySelectorAll<SVGElement>(".ent")) {
      const hit = entityOf(e);
      if (!hit) continue;
      const r = (e.querySelector(".bg") ?? e).getBoundingClientRect();
      out.push({ el: e, key: entityKey(hit.entity), x: r.left + r.width / 2, y: r.top + r.height / 2 });
    }
    return out;
  }

  /** The focusable element for an entity key ("object:5"), if drawn. */
  find(key: string): (SVGElement & HTMLOrSVGElement) | null {
    const [kind, id] = key.split(":");
    return this.svg.querySelector<SVGElement>(`.ent[data-kind="${kind}"][data-id="${id}"]`);
  }

  private x(m: number): number {
    return MARGIN + this.ox + (m - this.b[0]) * this.scale;
  }
  private y(m: number): number {
    return MARGIN + this.oy + (m - this.b[1]) * this.scale;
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

  private drawRooms(v: PlanView, g: SVGGElement): void {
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

  private drawDoors(v: PlanView, g: SVGGElement): void {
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

  private drawFurniture(v: PlanView, g: SVGGElement): void {
    // Under every piece of furniture, so a neighbour's own rectangle still wins where they meet.
    for (const f of v.apartment.furniture) this.hitRect(this.box(f.rect), g, { "data-ref": `furniture:${f.id}` });
    for (const f of v.apartment.furniture) {
      const b = this.box(f.rect);
      el(
        "rect",
        {
          ...xywh(b),
          rx: 2,
          class: `furn ${f.openable ? "openable" : "surface"} fc-${f.class}`,
          "data-ref": `furniture:${f.id}`,
          "data-fid": f.id,
        },
        g,
      );
      const deco = el("g", { class: "fp", "data-fid": f.id }, g);
      drawFurnitureShape(f.class, b, deco);
    }
  }

  private drawFurnitureState(v: PlanView): void {
    if (!this.layers) return;
    for (const r of this.layers.furniture.querySelectorAll<SVGRectElement>("rect.furn")) {
      const f = v.apartment.furniture[Number(r.dataset.fid)];
      r.classList.toggle("is-open", !!f?.open);
    }
    for (const d of this.layers.furniture.querySelectorAll<SVGGElement>("g.fp")) {
      d.classList.toggle("is-open", !!v.apartment.furniture[Number(d.dataset.fid)]?.open);
    }
  }

  /** Room names, furniture headers and object icons, at the places {@link layoutLabels} chose. */
  private drawLabels(v: PlanView, g: SVGGElement): void {
    g.replaceChildren();
    this.layers?.hits.replaceChildren();
    this.labelBoxes = [];
    const layout = this.layout;
    if (!layout) return;
    const at = new Map<number, ObjectView[]>();
    for (const o of v.objects) {
      const p = placeIn(o.place);
      if (!p) continue;
      let list = at.get(p.furniture);
      if (!list) at.set(p.furniture, (list = []));
      list.push(o);
    }
    for (const list of at.values()) list.sort((a, b) => a.label.localeCompare(b.label) || a.id - b.id);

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
        const lb = layout.rooms.get(room.id)!;
        const gr = el(
          "g",
          {
            class: `ent room-label rl-${roomKind(room.label)}`,
            tabindex: -1,
            role: "button",
            "aria-label": `${room.label}, room`,
            "data-kind": "room",
            "data-id": room.id,
            "data-label": room.label,
          },
          g,
        );
        this.hitRect(lb, this.layers!.hits, { "data-ref": `room:${room.id}` });
        el("rect", { ...xywh(lb), rx: 4, class: "bg" }, gr);
        this.labelBoxes.push(lb);
        el("text", { x: lb.x + 6, y: lb.y + lb.h / 2, class: "room-name" }, gr, room.label.toUpperCase());
      }
      const list = (furnIn.get(rid) ?? []).slice().sort((a, b) => a.rect[1] - b.rect[1] || a.rect[0] - b.rect[0]);
      for (const f of list) {
        const bl = layout.blocks[f.id];
        if (bl) this.emitBlock(v, g, bl, at.get(f.id) ?? [], room);
      }
    }
  }

  private emitBlock(v: PlanView, g: SVGGElement, bl: BlockLayout, objs: ObjectView[], room: RoomView | undefined): void {
    const f = v.apartment.furniture[bl.f.id] ?? bl.f;
    const roomWords = room ? `, in the ${room.label}` : "";
    const header = f.openable ? `${f.label} (${openWord(f)})` : f.label;
    const hb = bl.head;
    const state = openWord(f);
    const gf = el(
      "g",
      {
        class: `ent furn-label${f.openable ? (f.open ? " is-open" : " is-closed") : ""}`,
        tabindex: -1,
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
    this.hitRect(hb, this.layers!.hits, { "data-ref": `furniture:${f.id}` });
    el("rect", { x: hb.x, y: hb.y, width: hb.w, height: this.chipH, rx: 3, class: "bg" }, gf);
    this.labelBoxes.push(hb);
    el("text", { x: hb.x + CHIP_PAD, y: hb.y + this.chipH / 2, class: "furn-name" }, gf, header);
    const base = bl.slot0;
    objs.forEach((o, i) => {
      const x = base.x + (i % bl.cols) * PITCH;
      const y = base.y + Math.floor(i / bl.cols) * PITCH;
      const p = placeIn(o.place)!;
      const hidden = p.rel === "in" && f.openable && !f.open;
      const go = el(
        "g",
        {
          class: `ent chip chip-${p.rel}${hidden ? " chip-closed" : ""}`,
          tabindex: -1,
          role: "button",
          "aria-label": `${o.label}, ${placeWords(v, o, this.names)}${roomWords}`,
          "data-kind": "object",
          "data-id": o.id,
          "data-class": o.class,
          "data-label": o.label,
          "data-rel": p.rel,
          "data-furniture": f.id,
        },
        g,
      );
      el("title", {}, go, `${o.label}, ${placeWords(v, o, this.names)}`);
      const ib = { x: x - 1.5, y: y - 1.5, w: ICON + 3, h: ICON + 3 };
      this.hitRect(ib, this.layers!.hits, { "data-ref": `object:${o.id}`, "data-furniture": String(f.id) });
      el("rect", { ...xywh(ib), rx: 4, class: "bg" }, go);
      this.labelBoxes.push(ib);
      el("use", { href: `#${iconId(this.svg, o.class)}`, x, y, width: ICON, height: ICON, class: "icon" }, go);
    });
  }

  /**
   * Where to draw a dot of `shape` standing at (x, y): there if it covers none of `keepOff`,
   * else the nearest free spot within {@link DOT_REACH} px (rings of 4 px, 16 directions,
   * inside the drawing); if none is free, the one that covers the least.
   */
  private freeSpot(x: number, y: number, shape: Box, keepOff: readonly Box[]): [number, number] {
    const W = this.canvasW;
    const H = Number(this.svg.getAttribute("height")) || Infinity;
    const cost = (cx: number, cy: number): number => {
      const b = { x: cx + shape.x, y: cy + shape.y, w: shape.w, h: shape.h };
      let c = outside(b, { x: 0, y: 0, w: W, h: H }) * 10;
      for (const o of keepOff) c += overlap(b, o);
      return c;
    };
    let best: [number, number] = [x, y];
    let bestCost = cost(x, y);
    if (bestCost === 0) return best;
    for (let d = 4; d <= DOT_REACH; d += 4) {
      for (let k = 0; k < 16; k++) {
        const a = (k * Math.PI) / 8;
        const cx = x + d * Math.cos(a);
        const cy = y + d * Math.sin(a);
        const c = cost(cx, cy);
        if (c < bestCost) {
          bestCost = c;
          best = [cx, cy];
        }
      }
      if (bestCost === 0) return best;
    }
    return best;
  }

  /**
   * An invisible rectangle around `b` at least {@link hit} a side, in `parent`, naming its
   * entity by `attrs` (`data-ref`), so a small picture is still a target a finger can hit;
   * none when `b` is that big already.
   */
  private hitRect(b: Box, parent: SVGElement, attrs: Record<string, string> = {}): void {
    const w = Math.max(b.w, this.hit);
    const h = Math.max(b.h, this.hit);
    if (w === b.w && h === b.h) return;
    el("rect", { x: b.x - (w - b.w) / 2, y: b.y - (h - b.h) / 2, width: w, height: h, class: "hit", ...attrs }, parent);
  }

  private drawAgents(v: PlanView, g: SVGGElement): void {
    const r = AGENT_R;
    // Each dot (with what it holds) goes to the nearest free spot: off every label and off
    // the dot placed before it, so neither hides a name, an icon or the other agent.
    const keepOff = [...this.labelBoxes];
    const pos = v.agents.map((a) => {
      const held = a.hands.filter((h) => h !== null).length;
      const shape = dotBox(held);
      const spot = this.freeSpot(this.x(a.pos[0]), this.y(a.pos[1]), shape, keepOff);
      if (a.id === this.names.me || this.showPartner) keepOff.push(grow({ x: spot[0] + shape.x, y: spot[1] + shape.y, w: shape.w, h: shape.h }, 1));
      return spot;
    });
    v.agents.forEach((a: AgentView, i) => {
      let ag = this.agentEls[i];
      const mine = a.id === this.names.me;
      if (!ag) {
        ag = el("g", { class: `agent agent-${a.id}${mine ? " agent-you" : ""}`, "data-agent": a.id }, g);
        el("circle", { cx: 0, cy: 0, r, class: "body" }, ag);
        const name = mine ? "You" : this.names.partner;
        el("title", {}, ag, name);
        el("text", { x: 0, y: 0.5, "text-anchor": "middle", class: "agent-letter" }, ag, mine ? "Y" : this.names.letter);
        el("g", { class: "hands" }, ag);
        this.agentEls[i] = ag;
      }
      const hands = ag.querySelector<SVGGElement>("g.hands")!;
      const held = a.hands.filter((h): h is number => h !== null);
      const sig = held.join(",");
      if (hands.dataset.held !== sig) {
        hands.dataset.held = sig;
        hands.replaceChildren();
        held.forEach((h, k) => {
          const o = v.objects[h];
          const hx = k === 0 ? -r - HELD + 3 : r - 3;
          el("rect", { x: hx - 1, y: r - HELD / 2 - 1, width: HELD + 2, height: HELD + 2, rx: 3, class: "held-bg" }, hands);
          el("use", { href: `#${iconId(this.svg, o?.class ?? "")}`, x: hx, y: r - HELD / 2, width: HELD, height: HELD, class: "held-icon", "data-held": h }, hands);
        });
      }
      const [x, y] = pos[i]!;
      if (!mine) ag.setAttribute("visibility", this.showPartner ? "visible" : "hidden");
      ag.dataset.x = x.toFixed(1);
      ag.dataset.y = y.toFixed(1);
      ag.style.transitionDuration = `${Math.round(this.stepMs)}ms`;
      ag.style.transform = `translate(${x.toFixed(1)}px, ${y.toFixed(1)}px)`;
    });
  }
}

/** The box a dot covers around its centre, stroke included, with `held` icons beside it (see drawAgents). */
function dotBox(held: number): Box {
  const r = AGENT_R + 1.5;
  const left = held >= 1 ? AGENT_R + HELD - 2 : r;
  const right = held >= 2 ? AGENT_R + HELD - 2 : r;
  const bottom = held >= 1 ? AGENT_R + HELD / 2 + 1 : r;
  return { x: -left, y: -r, w: left + right, h: r + bottom };
}

function xywh(b: Box): Record<string, number> {
  return { x: b.x, y: b.y, width: b.w, height: b.h };
}
