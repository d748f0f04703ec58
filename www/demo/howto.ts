/**
 * The How to play card: shown until dismissed, the choice remembered in this browser.
 *
 * @module
 */
import { byId } from "../core/dom";

const HOWTO_KEY = "nopa.howto.dismissed";

/** Wires the How to play card `box`; `closed` hears when the visitor closes it (the plan may grow). */
export function wireHowto(box: HTMLElement, closed: () => void): void {
  let dismissed = false;
  try {
    dismissed = localStorage.getItem(HOWTO_KEY) === "1";
  } catch {
    // Storage may be off: show it.
  }
  box.hidden = dismissed;
  // A returning visitor has read it: the belief's explanation starts folded too.
  if (dismissed) byId<HTMLDetailsElement>("belief-about").open = false;
  byId<HTMLButtonElement>("howto-close").addEventListener("click", () => {
    box.hidden = true;
    try {
      localStorage.setItem(HOWTO_KEY, "1");
    } catch {
      // Not remembered; it is still closed for now.
    }
    closed();
  });
  byId<HTMLButtonElement>("howto-show").addEventListener("click", () => {
    box.hidden = false;
    try {
      localStorage.removeItem(HOWTO_KEY);
    } catch {
      // ignore
    }
    box.scrollIntoView({ block: "nearest" });
  });
}
