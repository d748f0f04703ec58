/**
 * The trial's own part of the host page: one element in jsPsych's display element, with an
 * open shadow root in which the trial draws and the plugin's stylesheet is linked.
 *
 * A shadow root rather than prefixed classes: the host page's rules of any kind and weight
 * (`h2`, `svg`, `#status`, `!important`) cannot match inside it, so there is nothing to
 * out-rank; the trial's ids (`#plan`, `#menu`, `#status`, …) are its own and collide with
 * none of the page's; and the study page keeps the very same markup. What inheritance
 * would carry in (the page's font, colour, spacing) is cut by the stylesheet's
 * `:host { all: initial }`. The root is open, so scripts and test tools can reach in.
 *
 * @module
 */
import { message } from "../core/text";

/** The class of the host element (in jsPsych's display element). */
export const HOST_CLASS = "nopa-owah-host";

export interface Stage {
  /** The element in the display element; `data-step` and `data-accepting` are on it. */
  host: HTMLElement;
  /** Where the trial draws. */
  root: ShadowRoot;
  /** Resolves once the plugin's stylesheet has loaded; rejects if it cannot be. */
  styled: Promise<void>;
}

/** Empties `display` and puts a stage in it, linking the stylesheet at `href` (none if `null`). */
export function openStage(display: HTMLElement, href: string | null): Stage {
  const host = document.createElement("div");
  host.className = HOST_CLASS;
  const root = host.attachShadow({ mode: "open" });
  let styled = Promise.resolve();
  if (href) {
    const link = document.createElement("link");
    link.rel = "stylesheet";
    link.href = href;
    styled = new Promise((res, rej) => {
      link.addEventListener("load", () => res(), { once: true });
      link.addEventListener("error", () => rej(new Error(`jsPsychOwah: its stylesheet ${href} could not be loaded`)), { once: true });
    });
    styled.catch(() => undefined);
    root.appendChild(link);
  }
  display.replaceChildren(host);
  return { host, root, styled };
}

/** Shows `e` in `display` as the trial's error (on a stage of its own: the page's rules cannot hide it). */
export function showError(display: HTMLElement, e: unknown): void {
  const err = document.createElement("p");
  err.className = "nopa-owah-error";
  err.setAttribute("role", "alert");
  err.textContent = message(e);
  openStage(display, null).root.appendChild(err);
}
