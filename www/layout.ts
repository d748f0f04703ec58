/**
 * The page's layout around the floor plan: how big to draw it, and whether the side panel
 * goes to the right of it or underneath.
 *
 * @module
 */
import type { View } from "./nopa";

/** The size to draw the plan at in `box`: its width, and the window's height below its top. */
export function planSize(box: HTMLElement): { width: number; height: number } {
  const top = box.getBoundingClientRect().top + window.scrollY;
  return {
    width: Math.max(320, box.clientWidth),
    height: Math.max(420, window.innerHeight - Math.min(top, 200) - 40),
  };
}

/**
 * Side panel on the right, or (for long, flat apartments) underneath (`body.wide`):
 * whichever draws the plan of `v` bigger, keeping the task card on screen in the second case.
 */
export function chooseLayout(v: View): void {
  const [x0, y0, x1, y1] = v.apartment.bounds;
  const aw = Math.max(1, x1 - x0);
  const ah = Math.max(1, y1 - y0);
  const full = document.documentElement.clientWidth - 40;
  // The panel column is 22rem wide (style.css).
  const side = 22 * (parseFloat(getComputedStyle(document.documentElement).fontSize) || 16);
  const h = window.innerHeight - 110;
  const sSide = Math.min((full - side - 16) / aw, h / ah);
  const sWide = Math.min(full / aw, (h - 230) / ah);
  document.body.classList.toggle("wide", full >= 700 && sWide > sSide * 1.15);
}
