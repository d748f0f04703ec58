/**
 * Input on a drawn floor plan ({@link Plan}): clicking or pressing Enter/Space on an
 * entity (room, furniture, object chip) asks for its menu, and hovering or focusing one
 * highlights its piece of furniture. Plus finding an entity again after a redraw, so focus
 * can go back to it.
 *
 * @module
 */
import { focusedElement } from "../core/dom";
import type { Entity } from "../core/types";
import { entityKey, entityOf } from "./entity";
import type { Plan } from "./plan";

/** Called with the entity activated and the screen rect to anchor its menu at. */
export type OpenEntity = (entity: Entity, anchor: DOMRect) => void;

const DIRS: Record<string, [number, number]> = { ArrowRight: [1, 0], ArrowLeft: [-1, 0], ArrowDown: [0, 1], ArrowUp: [0, -1] };

/**
 * The entity nearest to `from` in direction `d` (screen coordinates): ahead of it, with
 * sideways distance counting double, so "right" means "the next thing to the right".
 */
export function nearestInDirection<T extends { x: number; y: number }>(from: { x: number; y: number }, d: [number, number], all: readonly T[]): T | null {
  let best: T | null = null;
  let bestScore = Infinity;
  for (const e of all) {
    const dx = e.x - from.x;
    const dy = e.y - from.y;
    const ahead = dx * d[0] + dy * d[1];
    if (ahead <= 2) continue;
    const side = Math.abs(dx * d[1] - dy * d[0]);
    const score = ahead + 2 * side;
    if (score < bestScore) {
      bestScore = score;
      best = e;
    }
  }
  return best;
}

/**
 * Wires the plan's `svg`: activating an entity calls `open`; hover and focus highlight
 * furniture; arrow keys move focus to the nearest entity in that direction; `G` (anywhere
 * but in a text field) goes through `goalKeys()` (the goal's objects and furniture).
 * Aborting `signal` removes the one listener on `document` (the others die with `svg`).
 */
export function wirePlan(svg: SVGSVGElement, plan: Plan, open: OpenEntity, goalKeys: () => string[] = () => [], signal?: AbortSignal): void {
  const focusKey = (key: string) => {
    const e = plan.find(key);
    if (!e) return false;
    plan.setRoving(key);
    e.focus();
    return true;
  };
  svg.addEventListener("keydown", (e) => {
    const d = DIRS[e.key];
    if (!d || e.altKey || e.ctrlKey || e.metaKey) return;
    const hit = entityOf(e.target as Element);
    if (!hit) return;
    e.preventDefault();
    const all = plan.entities();
    const me = all.find((x) => x.el === hit.el);
    if (!me) return;
    const next = nearestInDirection(me, d, all.filter((x) => x !== me));
    if (next) focusKey(next.key);
  });
  svg.addEventListener("focusin", (e) => {
    const hit = entityOf(e.target as Element);
    if (hit) plan.setRoving(entityKey(hit.entity));
  });
  document.addEventListener("keydown", (e) => {
    if ((e.key !== "g" && e.key !== "G") || e.altKey || e.ctrlKey || e.metaKey) return;
    // The event's first target: from a shadow root, `e.target` here is its host.
    const t = (e.composedPath()[0] ?? e.target) as HTMLElement | null;
    const typing = t instanceof HTMLInputElement ? !/^(range|checkbox|radio|button|submit)$/.test(t.type) : false;
    if (t && (t.isContentEditable || typing || /^(SELECT|TEXTAREA)$/.test(t.tagName) || t.closest("dialog[open], #menu"))) return;
    const keys = goalKeys().filter((k) => plan.find(k));
    if (!keys.length) return;
    e.preventDefault();
    const now = focusedKey();
    const i = now ? keys.indexOf(now) : -1;
    focusKey(keys[(i + 1) % keys.length]!);
  }, { signal });
  svg.addEventListener("click", (e) => {
    let hit = entityOf(e.target as Element);
    if (!hit) return;
    // A tap on the floor next to a label or icon (within 22 px: a 44 px target) means that thing.
    if (hit.entity.kind === "room" && !hit.el.classList.contains("ent") && !hit.el.classList.contains("hit")) {
      const near = nearestWithin(svg, e.clientX, e.clientY, TOUCH_SLOP);
      if (near) hit = entityOf(near);
    }
    if (!hit) return;
    const isEnt = hit.el.classList.contains("ent");
    open(hit.entity, isEnt ? hit.el.getBoundingClientRect() : new DOMRect(e.clientX, e.clientY, 0, 0));
  });
  svg.addEventListener("keydown", (e) => {
    if (e.key !== "Enter" && e.key !== " ") return;
    const hit = entityOf(e.target as Element);
    if (!hit) return;
    e.preventDefault();
    open(hit.entity, hit.el.getBoundingClientRect());
  });
  // A label (or chip) stands for its piece of furniture.
  const highlight = (e: Event) => {
    const hit = entityOf(e.target as Element);
    let fid: number | null = null;
    if (hit?.entity.kind === "furniture") fid = hit.entity.id;
    else if (hit?.entity.kind === "object") {
      const f = (hit.el as HTMLElement | SVGElement).dataset.furniture;
      fid = f === undefined ? null : Number(f);
    }
    plan.highlight(fid);
  };
  svg.addEventListener("pointerover", highlight);
  svg.addEventListener("focusin", highlight);
  svg.addEventListener("pointerleave", () => plan.highlight(null));
  svg.addEventListener("focusout", () => plan.highlight(null));
}

/** Half of the smallest tap target, px. */
const TOUCH_SLOP = 22;

/** The plan entity whose box is nearest to (x, y) on screen, if within `slop` px. */
function nearestWithin(svg: SVGSVGElement, x: number, y: number, slop: number): Element | null {
  let best: Element | null = null;
  let bestD = slop;
  for (const e of svg.querySelectorAll(".ent")) {
    const r = (e.querySelector(".bg") ?? e).getBoundingClientRect();
    const dx = Math.max(r.left - x, 0, x - r.right);
    const dy = Math.max(r.top - y, 0, y - r.bottom);
    const d = Math.hypot(dx, dy);
    if (d <= bestD) {
      bestD = d;
      best = e;
    }
  }
  return best;
}

/** Wires a box of entity buttons outside the plan (e.g. what You hold): a click calls `open`. */
export function wireEntityButtons(box: HTMLElement, open: OpenEntity): void {
  box.addEventListener("click", (e) => {
    const hit = entityOf(e.target as Element);
    if (hit) open(hit.entity, hit.el.getBoundingClientRect());
  });
}

/** The key ({@link entityKey}) of the entity that has focus, if any. */
export function focusedKey(): string | null {
  const hit = entityOf(focusedElement());
  return hit ? entityKey(hit.entity) : null;
}

/** The element of entity `key`: on the plan, else among the buttons in `outside`. */
export function findEntity(plan: Plan, key: string, outside: ParentNode): HTMLElement | SVGElement | null {
  const [kind, id] = key.split(":");
  return plan.find(key) ?? outside.querySelector<HTMLElement>(`[data-kind="${kind}"][data-id="${id}"]`);
}

/** After a redraw, puts focus back on entity `key` (found by `find`) if focus was lost. */
export function restoreFocus(key: string | null, find: (key: string) => HTMLElement | SVGElement | null): void {
  if (!key) return;
  const a = focusedElement();
  if (a && a !== document.body && a.isConnected) return;
  find(key)?.focus({ preventScroll: true });
}
