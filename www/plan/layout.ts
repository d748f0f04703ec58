/**
 * The page's layout around the floor plan: how big to draw it, and whether the side panel
 * goes to the right of it or underneath.
 *
 * @module
 */
import type { SceneView } from "../core/types";

/** Height kept for the panels under a wide plan, px. */
const WIDE_PANELS = 250;

/**
 * The size to draw the plan at in `box`: its width, and the window's height below its top.
 * What else it reads is `box`'s own ancestors (`body.wide`), never the document's: in the
 * jsPsych trial's shadow root, the host page's body is not the trial's.
 */
export function planSize(box: HTMLElement): { width: number; height: number } {
  const top = box.getBoundingClientRect().top + window.scrollY;
  return {
    width: Math.max(280, box.clientWidth),
    // The legend line under the plan stays in view too; with the panels underneath
    // (`body.wide`), so do the tops of the task card and the belief.
    height: Math.max(300, window.innerHeight - Math.min(top, 220) - 48 - (box.closest("body.wide") ? WIDE_PANELS : 0)),
  };
}

/**
 * The width of the panels beside the plan in `box`'s layout, px (style.css: 19rem + 21rem at
 * ≥ 1280 px, 21rem below or without the helper's mind), or 0 if they go underneath.
 */
function panelWidth(box: HTMLElement): number {
  const rem = parseFloat(getComputedStyle(document.documentElement).fontSize) || 16;
  const w = window.innerWidth;
  // The helper's mind (.mind) is the third column; a layout without it (a study) has two.
  if (w >= 1280 && box.closest(".layout")?.querySelector(":scope > .mind")) return 40 * rem + 24;
  if (w > 1000) return 21 * rem + 12;
  return 0;
}

/**
 * Panels to the right of the plan in `box`, or (for long, flat apartments) underneath
 * (`body.wide`): whichever draws the plan of `v` bigger, keeping the task card on screen in
 * the second case.
 */
export function chooseLayout(v: SceneView, box: HTMLElement): void {
  const [x0, y0, x1, y1] = v.apartment.bounds;
  const aw = Math.max(1, x1 - x0);
  const ah = Math.max(1, y1 - y0);
  const full = document.documentElement.clientWidth - 40;
  const side = panelWidth(box);
  const h = window.innerHeight - 130;
  const sSide = Math.min((full - side) / aw, h / ah);
  const sWide = Math.min(full / aw, (h - WIDE_PANELS) / ah);
  document.body.classList.toggle("wide", side > 0 && sWide > sSide * 1.15);
}
