/**
 * How the plan's elements name what they stand for: `data-kind`/`data-id` (or
 * `data-ref="kind:id"`) on the element, and a key "furniture:3" to find it again after a
 * redraw.
 *
 * @module
 */
import type { Entity } from "../core/types";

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
