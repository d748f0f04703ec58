/**
 * Small top-down pictures for the floor plan, shipped with the page (no fetch): one
 * `<symbol>` per object class in a 16×16 box, and the furniture drawings (what a bed, a
 * sofa or a stove looks like from above) drawn into a piece of furniture's rectangle.
 * Pictures only: no rule of the world is read or decided here.
 *
 * @module
 */
import { svgEl as el } from "../core/dom";

type Shape = [keyof SVGElementTagNameMap, Record<string, string | number>];

const DARK = "#374151";

/** Object pictures, 16×16, by object class (the ones a class name does not list get a parcel). */
const OBJECTS: Record<string, Shape[]> = {
  apple: [
    ["circle", { cx: 8, cy: 9, r: 5.5, fill: "#dc2626" }],
    ["path", { d: "M8 4 Q9 1.5 11 2", stroke: "#166534", "stroke-width": 1.5, fill: "none" }],
  ],
  chips: [
    ["path", { d: "M3 2h10l-1 12H4z", fill: "#facc15", stroke: "#a16207" }],
    ["rect", { x: 5, y: 6, width: 6, height: 4, rx: 1, fill: "#dc2626" }],
  ],
  condimentbottle: [
    ["rect", { x: 6.5, y: 1, width: 3, height: 3, fill: "#fbbf24" }],
    ["path", { d: "M5 5h6v9a1 1 0 0 1-1 1H6a1 1 0 0 1-1-1z", fill: "#b91c1c" }],
  ],
  condimentshaker: [
    ["path", { d: "M4.5 6 Q8 1 11.5 6v8h-7z", fill: "#e5e7eb", stroke: DARK }],
    ["circle", { cx: 7, cy: 4.5, r: 0.7, fill: DARK }],
    ["circle", { cx: 9, cy: 4.5, r: 0.7, fill: DARK }],
  ],
  cupcake: [
    ["path", { d: "M3 8h10l-2 6H5z", fill: "#a16207" }],
    ["path", { d: "M3 8 Q3 2 8 2.5 Q13 2 13 8z", fill: "#f9a8d4", stroke: "#be185d", "stroke-width": 0.8 }],
  ],
  cutleryfork: [
    ["path", { d: "M5 1v5M8 1v5M11 1v5M5 6h6M8 6v9", stroke: "#4b5563", "stroke-width": 1.6, fill: "none", "stroke-linecap": "round" }],
  ],
  plate: [
    ["circle", { cx: 8, cy: 8, r: 7, fill: "#fff", stroke: "#6b7280" }],
    ["circle", { cx: 8, cy: 8, r: 4, fill: "none", stroke: "#9ca3af" }],
  ],
  pudding: [
    ["path", { d: "M3 6h10l-1.5 8h-7z", fill: "#fde68a", stroke: "#a16207" }],
    ["ellipse", { cx: 8, cy: 6, rx: 5, ry: 2, fill: "#92400e" }],
  ],
  remotecontrol: [
    ["rect", { x: 5, y: 1, width: 6, height: 14, rx: 2, fill: "#1f2937" }],
    ["circle", { cx: 8, cy: 4, r: 1.2, fill: "#ef4444" }],
    ["path", { d: "M6.5 8h3M6.5 10.5h3", stroke: "#9ca3af" }],
  ],
  salmon: [
    ["path", { d: "M1 8 Q6 2 11 8 Q6 14 1 8z", fill: "#fb923c", stroke: "#c2410c", "stroke-width": 0.8 }],
    ["path", { d: "M11 8l4-4v8z", fill: "#fb923c", stroke: "#c2410c", "stroke-width": 0.8 }],
  ],
  waterglass: [["path", { d: "M4 2h8l-1 12H5z", fill: "#bfdbfe", stroke: "#1d4ed8" }]],
  wineglass: [
    ["path", { d: "M4 2h8 Q12 8 8 8 Q4 8 4 2z", fill: "#fecdd3", stroke: "#9f1239" }],
    ["path", { d: "M8 8v6M5 14h6", stroke: "#9f1239", "stroke-width": 1.2 }],
  ],
  book: [
    ["rect", { x: 3, y: 2, width: 10, height: 12, rx: 1, fill: "#2563eb" }],
    ["path", { d: "M5 2v12", stroke: "#1e3a8a" }],
  ],
  mug: [
    ["rect", { x: 3, y: 4, width: 8, height: 10, rx: 1.5, fill: "#f97316" }],
    ["path", { d: "M11 6h2v4h-2", stroke: "#f97316", "stroke-width": 1.5, fill: "none" }],
  ],
  towel: [
    ["rect", { x: 2, y: 3, width: 12, height: 10, rx: 1, fill: "#5eead4" }],
    ["path", { d: "M2 6h12M2 10h12", stroke: "#0f766e" }],
  ],
  toothbrush: [
    ["path", { d: "M3 14 12 3", stroke: "#0ea5e9", "stroke-width": 2, "stroke-linecap": "round" }],
    ["path", { d: "M11 2l3 2-1.5 1.5-3-2z", fill: "#e5e7eb", stroke: DARK, "stroke-width": 0.6 }],
  ],
  soap: [
    ["rect", { x: 2, y: 5, width: 12, height: 7, rx: 3, fill: "#c4b5fd", stroke: "#6d28d9" }],
    ["circle", { cx: 11, cy: 4, r: 1.5, fill: "#ddd6fe", stroke: "#6d28d9", "stroke-width": 0.6 }],
  ],
  cellphone: [
    ["rect", { x: 4.5, y: 1, width: 7, height: 14, rx: 1.5, fill: "#111827" }],
    ["rect", { x: 5.5, y: 2.5, width: 5, height: 9, fill: "#60a5fa" }],
  ],
  candle: [
    ["rect", { x: 5.5, y: 7, width: 5, height: 8, fill: "#fef3c7", stroke: "#a16207" }],
    ["path", { d: "M8 1 Q10.5 4 8 6.5 Q5.5 4 8 1z", fill: "#f59e0b" }],
  ],
  pillow: [["rect", { x: 1.5, y: 4, width: 13, height: 8, rx: 3.5, fill: "#f5f5f4", stroke: "#78716c" }]],
  cereal: [
    ["rect", { x: 3.5, y: 1.5, width: 9, height: 13, fill: "#eab308", stroke: "#854d0e" }],
    ["circle", { cx: 8, cy: 8, r: 2.5, fill: "#dc2626" }],
  ],
  bananas: [
    ["path", { d: "M2 5 Q4 14 14 11 Q6 11 4 4z", fill: "#fde047", stroke: "#a16207", "stroke-width": 0.8 }],
    ["path", { d: "M4 3 Q7 10 14 9", stroke: "#a16207", "stroke-width": 0.8, fill: "none" }],
  ],
  folder: [["path", { d: "M1.5 4h5l1.5 1.5h6.5v8h-13z", fill: "#fcd34d", stroke: "#b45309" }]],
};

const PARCEL: Shape[] = [
  ["rect", { x: 2.5, y: 3.5, width: 11, height: 10, rx: 1, fill: "#d6d3d1", stroke: "#57534e" }],
  ["path", { d: "M2.5 7h11M8 3.5V7", stroke: "#57534e" }],
];

/** The `<symbol>` id of an object class's picture in the plan `svg` (ids are per plan: a page can have two). */
export function iconId(svg: SVGSVGElement, cls: string): string {
  return `${svg.id || "plan"}-ico-${OBJECTS[cls] ? cls : "parcel"}`;
}

/** Adds every object picture to `svg` as a `<symbol>` in a `<defs>`. */
export function defineIcons(svg: SVGSVGElement): void {
  const defs = el("defs", {}, svg);
  const all: [string, Shape[]][] = [...Object.entries(OBJECTS), ["parcel", PARCEL]];
  for (const [cls, shapes] of all) {
    const s = el("symbol", { id: iconId(svg, cls), viewBox: "0 0 16 16" }, defs);
    for (const [tag, attrs] of shapes) el(tag, attrs, s);
  }
}

interface R {
  x: number;
  y: number;
  w: number;
  h: number;
}

/**
 * Draws the top-down picture of a `cls` piece of furniture into `g`, inside `b` (px).
 * Parts are decoration: they take no pointer events (the rectangle under them does).
 */
export function drawFurnitureShape(cls: string, b: R, g: SVGGElement): void {
  const { x, y, w, h } = b;
  const long = w >= h;
  const cx = x + w / 2;
  const cy = y + h / 2;
  const m = Math.min(w, h);
  const line = (x1: number, y1: number, x2: number, y2: number, cls2 = "fp-line") =>
    el("line", { x1, y1, x2, y2, class: cls2 }, g);
  const rect = (rx: number, ry: number, rw: number, rh: number, c: string, r = 2) =>
    el("rect", { x: rx, y: ry, width: Math.max(0, rw), height: Math.max(0, rh), rx: r, class: c }, g);
  const circle = (ccx: number, ccy: number, r: number, c: string) => el("circle", { cx: ccx, cy: ccy, r: Math.max(0.5, r), class: c }, g);
  switch (cls) {
    case "bed": {
      // Pillows at the head (a short side), a fold in the blanket.
      if (long) {
        rect(x + 3, y + 3, w * 0.18, h / 2 - 4.5, "fp-soft");
        rect(x + 3, cy + 1.5, w * 0.18, h / 2 - 4.5, "fp-soft");
        line(x + w * 0.3, y + 2, x + w * 0.3, y + h - 2);
      } else {
        rect(x + 3, y + 3, w / 2 - 4.5, h * 0.18, "fp-soft");
        rect(cx + 1.5, y + 3, w / 2 - 4.5, h * 0.18, "fp-soft");
        line(x + 2, y + h * 0.3, x + w - 2, y + h * 0.3);
      }
      break;
    }
    case "sofa": {
      // Back along a long side, arms on the short ones, two seat cushions.
      const t = Math.max(3, m * 0.25);
      if (long) {
        rect(x, y, w, t, "fp-dark", 2);
        rect(x, y, t, h, "fp-dark", 2);
        rect(x + w - t, y, t, h, "fp-dark", 2);
        line(cx, y + t, cx, y + h - 1);
      } else {
        rect(x, y, t, h, "fp-dark", 2);
        rect(x, y, w, t, "fp-dark", 2);
        rect(x, y + h - t, w, t, "fp-dark", 2);
        line(x + t, cy, x + w - 1, cy);
      }
      break;
    }
    case "kitchentable":
    case "coffeetable":
    case "desk": {
      // Chairs around a kitchen table, one at a desk, none at a coffee table.
      const c = Math.max(5, m * 0.3);
      const chair = (px: number, py: number) => rect(px - c / 2, py - c / 2, c, c, "fp-chair", 1.5);
      if (cls === "kitchentable") {
        for (const f of [0.28, 0.72]) {
          if (long) {
            chair(x + w * f, y - c * 0.6);
            chair(x + w * f, y + h + c * 0.6);
          } else {
            chair(x - c * 0.6, y + h * f);
            chair(x + w + c * 0.6, y + h * f);
          }
        }
      } else if (cls === "desk") {
        if (long) chair(cx, y + h + c * 0.6);
        else chair(x + w + c * 0.6, cy);
      } else {
        rect(x + 3, y + 3, w - 6, h - 6, "fp-glass", 3);
      }
      break;
    }
    case "fridge": {
      if (long) line(x + w * 0.35, y + 1, x + w * 0.35, y + h - 1);
      else line(x + 1, y + h * 0.35, x + w - 1, y + h * 0.35);
      circle(x + w - 4, y + h - 4, 1.3, "fp-knob");
      break;
    }
    case "stove": {
      const r = Math.max(2, m * 0.16);
      for (const fx of [0.3, 0.7]) for (const fy of [0.3, 0.7]) circle(x + w * fx, y + h * fy, r, "fp-burner");
      break;
    }
    case "microwave": {
      rect(x + 2.5, y + 2.5, w * 0.62, h - 5, "fp-glass", 1);
      circle(x + w * 0.82, cy, Math.max(1.2, m * 0.08), "fp-knob");
      break;
    }
    case "dishwasher": {
      rect(x + 3, y + 3, w - 6, h - 6, "fp-none", 1);
      line(x + 4, y + 4, x + w - 4, y + h - 4, "fp-thin");
      line(x + w - 4, y + 4, x + 4, y + h - 4, "fp-thin");
      break;
    }
    case "kitchencabinet":
    case "cabinet":
    case "bathroomcabinet": {
      // Two doors and their handles.
      if (long) {
        line(cx, y + 1, cx, y + h - 1);
        circle(cx - 3, cy, 1.2, "fp-knob");
        circle(cx + 3, cy, 1.2, "fp-knob");
      } else {
        line(x + 1, cy, x + w - 1, cy);
        circle(cx, cy - 3, 1.2, "fp-knob");
        circle(cx, cy + 3, 1.2, "fp-knob");
      }
      break;
    }
    case "kitchencounter":
    case "bathroomcounter": {
      // A sink.
      const sw = long ? Math.min(w * 0.3, 22) : w - 7;
      const sh = long ? h - 7 : Math.min(h * 0.3, 22);
      el("ellipse", { cx, cy, rx: sw / 2, ry: sh / 2, class: "fp-sink" }, g);
      circle(long ? cx : x + w - 3, long ? y + 3 : cy, 1.2, "fp-knob");
      break;
    }
    case "toilet": {
      if (long) {
        rect(x + 1, y + 1, w * 0.28, h - 2, "fp-soft", 1.5);
        el("ellipse", { cx: x + w * 0.64, cy, rx: w * 0.32, ry: h * 0.4, class: "fp-soft" }, g);
      } else {
        rect(x + 1, y + 1, w - 2, h * 0.28, "fp-soft", 1.5);
        el("ellipse", { cx, cy: y + h * 0.64, rx: w * 0.4, ry: h * 0.32, class: "fp-soft" }, g);
      }
      break;
    }
    case "tvstand": {
      // The screen, seen from above: a thin dark bar.
      if (long) rect(x + w * 0.1, y + 1, w * 0.8, Math.max(2, h * 0.25), "fp-dark", 1);
      else rect(x + 1, y + h * 0.1, Math.max(2, w * 0.25), h * 0.8, "fp-dark", 1);
      break;
    }
    case "bookshelf": {
      const n = 4;
      for (let i = 1; i < n; i++) {
        if (long) line(x + (w * i) / n, y + 1, x + (w * i) / n, y + h - 1, "fp-thin");
        else line(x + 1, y + (h * i) / n, x + w - 1, y + (h * i) / n, "fp-thin");
      }
      break;
    }
    case "nightstand": {
      circle(cx, cy, Math.max(2, m * 0.25), "fp-lamp");
      break;
    }
    default:
      break;
  }
}
