/**
 * Input on a drawn floor plan ({@link Plan}): clicking or pressing Enter/Space on an
 * entity (room, furniture, object chip) asks for its menu, and hovering or focusing one
 * highlights its piece of furniture. Plus finding an entity again after a redraw, so focus
 * can go back to it.
 *
 * @module
 */
import type { Entity } from "./nopa";
import { Plan, entityKey, entityOf } from "./render";

/** Called with the entity activated and the screen rect to anchor its menu at. */
export type OpenEntity = (entity: Entity, anchor: DOMRect) => void;

/** Wires the plan's `svg`: activating an entity calls `open`; hover and focus highlight furniture. */
export function wirePlan(svg: SVGSVGElement, plan: Plan, open: OpenEntity): void {
  svg.addEventListener("click", (e) => {
    const hit = entityOf(e.target as Element);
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

/** Wires a box of entity buttons outside the plan (e.g. what You hold): a click calls `open`. */
export function wireEntityButtons(box: HTMLElement, open: OpenEntity): void {
  box.addEventListener("click", (e) => {
    const hit = entityOf(e.target as Element);
    if (hit) open(hit.entity, hit.el.getBoundingClientRect());
  });
}

/** The key ({@link entityKey}) of the entity that has focus, if any. */
export function focusedKey(): string | null {
  const hit = entityOf(document.activeElement);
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
  const a = document.activeElement;
  if (a && a !== document.body && a.isConnected) return;
  find(key)?.focus({ preventScroll: true });
}
