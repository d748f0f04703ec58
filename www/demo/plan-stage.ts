/**
 * The demo's floor plan and what goes with it, for either seat: the one way the plan is
 * drawn (layout, draw, keep focus), its updates, the action menu of a clicked entity, and
 * a redraw when the window has become wider or narrower.
 *
 * @module
 */
import type { AnyView, Choice, Entity } from "../core/types";
import { entityKey } from "../plan/entity";
import { chooseLayout, planSize } from "../plan/layout";
import { findEntity, focusedKey, restoreFocus } from "../plan/input";
import { ActionMenu, menuHeading, type MenuHeading, type MenuRequest } from "../plan/menu";
import { Plan } from "../plan/plan";

/** The stage's elements (the page's ids in brackets). */
export interface StageElements {
  /** The floor plan (#plan) in its box (#plan-box). */
  svg: SVGSVGElement;
  planBox: HTMLElement;
  /** The action menu (#menu). */
  menu: HTMLElement;
  /** The side panel (#side), whose entity buttons (what You hold) take focus too. */
  side: HTMLElement;
}

/** What a menu shows below its heading. */
export type MenuBody = Pick<MenuRequest, "choices" | "empty" | "extra">;

/** A width change smaller than this does not redraw the plan (scroll bars coming and going). */
const RESIZE_SLACK = 24;

/** The plan, its menu and focus (see the module comment). */
export class PlanStage {
  readonly plan: Plan;
  readonly menu: ActionMenu;
  private drawnWidth = 0;
  /** Bumped by every click that opens a menu, so a slow options reply cannot open a stale menu. */
  private menuToken = 0;
  private resizeTimer: ReturnType<typeof setTimeout> | null = null;

  /**
   * @param choose hears a choice made in the menu
   * @param dialogOpen whether a dialog has the focus (then a redraw leaves it alone)
   */
  constructor(
    private readonly el: StageElements,
    choose: (c: Choice) => void,
    private readonly dialogOpen: () => boolean,
  ) {
    this.plan = new Plan(el.svg);
    this.menu = new ActionMenu(el.menu, choose);
  }

  /**
   * Draws `v` anew at the size the plan's box has now, choosing the layout first, and puts
   * focus back on the entity that had it. `onlyIfResized`: only if that size is another
   * width than the last drawing's.
   */
  draw(v: AnyView, { onlyIfResized = false } = {}): void {
    chooseLayout(v, this.el.planBox);
    const size = planSize(this.el.planBox);
    if (onlyIfResized && Math.abs(size.width - this.drawnWidth) < RESIZE_SLACK) return;
    const key = focusedKey();
    this.drawnWidth = size.width;
    this.plan.draw(v, size);
    this.keepFocus(key);
  }

  /** Moves the drawn plan to `v` (the same episode); `alongside` redraws the rest before focus is put back. */
  update(v: AnyView, alongside?: () => void): void {
    const key = focusedKey();
    this.plan.update(v);
    alongside?.();
    this.keepFocus(key);
  }

  /** From now on, the plan of `view()` is drawn again once the window has been resized. */
  followResize(view: () => AnyView | null): void {
    window.addEventListener("resize", () => {
      if (this.resizeTimer) clearTimeout(this.resizeTimer);
      this.resizeTimer = setTimeout(() => {
        const v = view();
        if (v) this.draw(v, { onlyIfResized: true });
      }, 200);
    });
  }

  /**
   * Opens the menu of `entity` as view `v` shows it, by `anchor`, under its heading, with what
   * `body` puts below it (`null`: no menu). `current` fails once another click has started a
   * menu, so a slow reply cannot open a stale one. Closing it gives the entity focus again.
   */
  async openMenu(v: AnyView, entity: Entity, anchor: DOMRect, body: (h: MenuHeading, current: () => boolean) => Promise<MenuBody | null>): Promise<void> {
    const token = ++this.menuToken;
    const h = menuHeading(v, entity, this.plan.names);
    if (!h) return;
    const b = await body(h, () => token === this.menuToken);
    if (!b) return;
    const key = entityKey(entity);
    this.menu.open({ title: h.title, detail: h.detail, ...b, anchor, restoreFocus: () => this.find(key)?.focus({ preventScroll: true }) });
  }

  /** After a redraw, puts focus back on the same entity if it was lost (not while a menu or dialog has it). */
  private keepFocus(key: string | null): void {
    if (!this.menu.isOpen && !this.dialogOpen()) restoreFocus(key, (k) => this.find(k));
  }

  private find(key: string): HTMLElement | SVGElement | null {
    return findEntity(this.plan, key, this.el.side);
  }
}
