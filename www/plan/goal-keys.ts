/**
 * The order the `G` key goes through the plan: what the goal still needs.
 *
 * @module
 */
import type { View } from "../core/types";

/**
 * What the `G` key goes through: for each goal part not done yet, the objects of its
 * class that are not there yet (Rust's `GoalView::missing`), then its furniture.
 */
export function goalKeys(v: View): string[] {
  const keys: string[] = [];
  for (const g of v.goal) {
    if (g.have >= g.need) continue;
    for (const id of g.missing) {
      const o = v.objects[id];
      if (!o) continue;
      // G visits a closed container before what is in it (so Enter can open it).
      const box = "in" in o.place ? v.apartment.furniture[o.place.in] : undefined;
      if (box?.openable && !box.open) keys.push(`furniture:${box.id}`);
      keys.push(`object:${o.id}`);
    }
    keys.push(`furniture:${g.furniture}`);
  }
  return [...new Set(keys)];
}
