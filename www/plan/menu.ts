// The action menu (#menu): a small pop-up list of buttons for the choices of one entity.
// Keyboard: the first item is focused on open; ArrowUp/ArrowDown/Home/End move; Enter or
// Space chooses; Escape (or Tab) closes and gives focus back to where the menu came from.
// menuHeading says what the menu of an entity is headed with, from the View alone.
import type { Choice, Entity, SceneView } from "../core/types";
import { openWord, placeWords, roomOfFurniture, type AgentNames } from "./words";
import { capital } from "../core/text";

export interface MenuRequest {
  /** Heading, e.g. "Fridge (closed)". */
  title: string;
  /** Extra line under the heading, e.g. where an object is. */
  detail?: string;
  choices: Choice[];
  /** Shown instead of buttons when there are no choices. */
  empty?: string;
  /** Extra non-world buttons (e.g. "Stop walking"). */
  extra?: { label: string; run: () => void }[];
  /** Screen rect of the element the menu belongs to. */
  anchor: DOMRect;
  /** Puts focus back on the element the menu came from (it may have been redrawn). */
  restoreFocus: () => void;
}

export class ActionMenu {
  readonly root: HTMLElement;
  private req: MenuRequest | null = null;
  private onChoose: (c: Choice) => void;

  /** @param signal removes the menu's document listener when aborted (a jsPsych trial's end) */
  constructor(root: HTMLElement, onChoose: (c: Choice) => void, signal?: AbortSignal) {
    this.root = root;
    this.onChoose = onChoose;
    root.hidden = true;
    root.addEventListener("keydown", (e) => this.key(e));
    // The event's path, not its target: from inside a shadow root (the jsPsych trial's) the
    // target seen here is the shadow host, outside the menu even for a press on its items.
    document.addEventListener(
      "pointerdown",
      (e) => {
        if (this.req && !e.composedPath().includes(root)) this.close(false);
      },
      { signal },
    );
  }

  get isOpen(): boolean {
    return this.req !== null;
  }

  open(req: MenuRequest): void {
    this.req = req;
    const root = this.root;
    root.replaceChildren();
    root.setAttribute("aria-label", req.title);
    const h = document.createElement("div");
    h.className = "menu-title";
    h.textContent = req.title;
    root.appendChild(h);
    if (req.detail) {
      const d = document.createElement("div");
      d.className = "menu-detail";
      d.textContent = req.detail;
      root.appendChild(d);
    }
    const items: HTMLButtonElement[] = [];
    for (const c of req.choices) {
      items.push(this.item(c.label, () => this.onChoose(c)));
    }
    for (const x of req.extra ?? []) items.push(this.item(x.label, x.run, "extra"));
    if (req.choices.length === 0) {
      const p = document.createElement("div");
      p.className = "menu-empty";
      p.textContent = req.empty ?? "Nothing to do here right now.";
      root.appendChild(p);
    }
    items.push(this.item("Cancel", () => undefined, "cancel"));
    for (const b of items) root.appendChild(b);
    root.hidden = false;
    this.position(req.anchor);
    // Deferred, so the key press that opened the menu does not also press its first item.
    setTimeout(() => {
      if (this.req === req) items[0]?.focus();
    }, 0);
  }

  /** Closes the menu; with `restore`, focus goes back to where it came from. */
  close(restore: boolean): void {
    const req = this.req;
    if (!req) return;
    this.req = null;
    this.root.hidden = true;
    this.root.replaceChildren();
    if (restore) req.restoreFocus();
  }

  private item(label: string, run: () => void, cls = ""): HTMLButtonElement {
    const b = document.createElement("button");
    b.type = "button";
    b.setAttribute("role", "menuitem");
    b.tabIndex = -1;
    b.className = `menu-item ${cls}`.trim();
    b.textContent = label;
    b.addEventListener("click", () => {
      this.close(true);
      run();
    });
    return b;
  }

  /** Beside `a` (a rect in the window), kept in the window. */
  private position(a: DOMRect): void {
    const r = this.root;
    r.style.left = "0px";
    r.style.top = "0px";
    const mw = r.offsetWidth;
    const mh = r.offsetHeight;
    const vw = document.documentElement.clientWidth;
    const vh = window.innerHeight;
    let left = a.right + 8;
    if (left + mw > vw - 8) left = Math.max(8, a.left - 8 - mw);
    let top = a.top;
    if (top + mh > vh - 8) top = Math.max(8, vh - 8 - mh);
    const o = this.origin();
    r.style.left = `${Math.round(left - o.x)}px`;
    r.style.top = `${Math.round(top - o.y)}px`;
  }

  /**
   * Where the menu's `left: 0; top: 0` is in the window: the page's corner for a menu in
   * `<body>` (the demo, the study page), else the box it is positioned in (the jsPsych
   * trial's root), whose scrolling and border count too.
   */
  private origin(): { x: number; y: number } {
    const box = this.root.offsetParent;
    if (!box || box === document.body) return { x: -window.scrollX, y: -window.scrollY };
    const b = box.getBoundingClientRect();
    return { x: b.left + box.clientLeft - box.scrollLeft, y: b.top + box.clientTop - box.scrollTop };
  }

  private key(e: KeyboardEvent): void {
    const items = [...this.root.querySelectorAll<HTMLButtonElement>("button.menu-item")];
    // The focus as the menu's own tree sees it (a shadow root's, inside the jsPsych trial).
    const focused = (this.root.getRootNode() as Document | ShadowRoot).activeElement;
    const i = items.indexOf(focused as HTMLButtonElement);
    const go = (k: number) => {
      e.preventDefault();
      items[(k + items.length) % items.length]?.focus();
    };
    switch (e.key) {
      case "ArrowDown":
        return go(i + 1);
      case "ArrowUp":
        return go(i < 0 ? items.length - 1 : i - 1);
      case "Home":
        return go(0);
      case "End":
        return go(items.length - 1);
      case "Escape":
      case "Tab":
        e.preventDefault();
        e.stopPropagation();
        this.close(true);
        return;
    }
  }
}

/** The heading of an entity's menu, and what it says when nothing can be done there. */
export interface MenuHeading {
  title: string;
  detail: string;
  empty: string;
}

/**
 * The heading of the menu of `entity` in `v` (from the main agent's side), or `null` if `v`
 * has no such entity; the other agent is called as `names` say.
 */
export function menuHeading(v: SceneView, entity: Entity, names: AgentNames): MenuHeading | null {
  const me = v.agents.find((a) => a.id === names.me);
  const empty = "Nothing you can do with it right now.";
  if (entity.kind === "room") {
    const r = v.apartment.rooms[entity.id];
    return { title: capital(r?.label ?? "room"), detail: me?.room === entity.id ? "You are in this room." : "", empty };
  }
  if (entity.kind === "furniture") {
    const f = v.apartment.furniture[entity.id];
    if (!f) return null;
    const st = openWord(f);
    const room = roomOfFurniture(v, f);
    return {
      title: capital(f.label) + (st ? ` (${st})` : ""),
      detail: me?.near === f.id ? "You are standing at it." : room ? `In the ${room.label}.` : "",
      empty,
    };
  }
  const o = v.objects[entity.id];
  if (!o) return null;
  const h: MenuHeading = { title: capital(o.label), detail: capital(placeWords(v, o, names)) + ".", empty };
  if ("in" in o.place) {
    const f = v.apartment.furniture[o.place.in];
    if (f?.openable && !f.open) h.empty = `It is inside the closed ${f.label}: walk there and open it first.`;
  } else if ("held" in o.place && o.place.held[0] === names.me) {
    h.empty = "Walk to a piece of furniture to put it there.";
  } else if ("held" in o.place) {
    h.empty = `${capital(names.thePartner)} is holding it.`;
  }
  return h;
}
