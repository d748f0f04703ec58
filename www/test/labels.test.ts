// The plan's label layout (www/plan/labels.ts) on hand-made rooms: a header always
// overlaps or touches its furniture, however crowded the furniture around it, and stays in
// its room when there is space for it there. e2e/phone.test.mjs checks the 7 apartments as drawn.
import { describe, expect, it } from "vitest";
import type { FurnitureView, View } from "../core/types";
import { PITCH, layoutLabels, overlap, type Box, type Metrics } from "../plan/labels";

type Rect = [number, number, number, number];

function furniture(id: number, label: string, rect: Rect, openable = false): FurnitureView {
  return { id, class: label.replace(/\s+/g, ""), label, rect, stand: [rect[0], rect[3]], openable, open: false };
}

/** A view with two rooms side by side (0–5 m and 5–10 m wide, 6 m deep) and `furn` in them. */
function view(furn: FurnitureView[]): View {
  return {
    apartment: {
      name: "test",
      bounds: [0, 0, 10, 6],
      rooms: [
        { id: 0, label: "kitchen", rect: [0, 0, 5, 6] },
        { id: 1, label: "bathroom", rect: [5, 0, 10, 6] },
      ],
      doors: [[5, 3]],
      furniture: furn,
    },
    objects: [],
    goal: [],
  } as unknown as View;
}

/** A phone-sized plan: 30 px a metre, 11 px text, text 0.6 em wide a letter. */
function metrics(): Metrics {
  const S = 30;
  const M = 14;
  return {
    scale: S,
    canvas: { x: 2, y: 2, w: 10 * S + 2 * M - 4, h: 6 * S + 2 * M - 4 },
    x: (m) => M + m * S,
    y: (m) => M + m * S,
    box: (r) => ({ x: M + r[0] * S, y: M + r[1] * S, w: (r[2] - r[0]) * S, h: (r[3] - r[1]) * S }),
    textWidth: (s, size) => s.length * size * 0.6,
    font: 11,
    roomFont: 13,
    chipH: 15,
  };
}

function gap(a: Box, b: Box): number {
  const dx = Math.max(b.x - (a.x + a.w), a.x - (b.x + b.w), 0);
  const dy = Math.max(b.y - (a.y + a.h), a.y - (b.y + b.h), 0);
  return Math.hypot(dx, dy);
}

function centreIn(a: Box, r: Box): boolean {
  const cx = a.x + a.w / 2;
  const cy = a.y + a.h / 2;
  return cx >= r.x && cx <= r.x + r.w && cy >= r.y && cy <= r.y + r.h;
}

describe("layoutLabels", () => {
  // Along the kitchen's top wall, next to the bathroom: a fridge between two cupboards and a
  // stove under it, so every place right beside the fridge lies on other furniture, while
  // the kitchen's floor is empty 2 m further down.
  const crowded = [
    furniture(0, "kitchen cabinet", [2.2, 0.05, 3.4, 0.65], true),
    furniture(1, "fridge", [3.4, 0.05, 4.2, 0.85], true),
    furniture(2, "kitchen cabinet", [4.2, 0.05, 4.95, 1.6], true),
    furniture(3, "stove", [3.3, 0.85, 4.2, 1.5]),
    furniture(4, "kitchen counter", [2.2, 0.65, 3.3, 1.5]),
  ];

  it("keeps every header on or beside its furniture, in its room, in a crowded corner", () => {
    const m = metrics();
    const v = view(crowded);
    const { blocks } = layoutLabels(v, m);
    const kitchen = m.box([0, 0, 5, 6]);
    for (const bl of blocks) {
      const fb = m.box(bl.f.rect);
      expect(gap(bl.head, fb), `${bl.f.label} #${bl.f.id}`).toBeLessThanOrEqual(1);
      expect(centreIn(bl.head, kitchen), `${bl.f.label} #${bl.f.id} in the kitchen`).toBe(true);
    }
  });

  it("gives objects that do not fit on their furniture a tray off it, by a header that touches it", () => {
    const m = metrics();
    const table = furniture(0, "table", [1, 2, 4, 4.5]);
    const shelf = furniture(1, "bookshelf", [0.05, 5.6, 0.5, 5.95]);
    const v = view([table, shelf]);
    // Four books on the small shelf: they cannot lie on it, so they go in a tray by its header.
    (v as { objects: unknown[] }).objects = [0, 1, 2, 3].map((id) => ({ id, class: "book", label: "book", place: { on: 1 } }));
    const { blocks } = layoutLabels(v, m);
    const [tb, sb] = blocks;
    expect(gap(tb!.head, m.box(table.rect))).toBeLessThanOrEqual(1);
    const fb = m.box(shelf.rect);
    expect(sb!.onFurniture).toBe(false);
    expect(gap(sb!.head, fb)).toBeLessThanOrEqual(1);
    // Its icons are not drawn over the shelf they stand on.
    const tray: Box = { x: sb!.slot0.x, y: sb!.slot0.y, w: sb!.cols * PITCH, h: sb!.rows * PITCH };
    expect(overlap(tray, fb)).toBe(0);
  });
});
