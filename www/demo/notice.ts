/**
 * The notice under the header: the link's and the form's values that could not be used,
 * each on its own short line under what it was about, with a button to dismiss it (on a
 * phone it must not fill the screen); the status line only points at it.
 *
 * @module
 */

/** The notice for a link's position that did not replay (either seat). */
export function positionNotice(why: string): string {
  return `The position in the link did not replay (${why}); the episode starts from step 0`;
}

/** The values not used, from the link and from the form. */
export interface Unused {
  link: readonly string[];
  form: readonly string[];
}

/**
 * Shows `unused` in the notice box `box` (hidden when there is none) and says in the
 * status line (`status`) where to look; the status line stays one line.
 */
export function showUnused(box: HTMLElement, unused: Unused, status: (text: string) => void): void {
  const count = (n: number) => (n === 1 ? "A value" : `${n} values`);
  if (unused.link.length) status(`${count(unused.link.length)} of the link could not be used: see the notice at the top.`);
  if (unused.form.length) status(`${count(unused.form.length)} of the form could not be used: see the notice at the top.`);
  showNotice(box, [
    ["Not used from the link", unused.link],
    ["Not used from the form", unused.form],
  ]);
}

/** Fills `box` with one list per group that has items, under its heading; no items: hidden. */
function showNotice(box: HTMLElement, groups: [string, readonly string[]][]): void {
  const shown = groups.filter(([, items]) => items.length > 0);
  const close = document.createElement("button");
  close.type = "button";
  close.className = "notice-close";
  close.setAttribute("aria-label", "Dismiss this notice");
  close.textContent = "×";
  close.onclick = () => (box.hidden = true);
  box.replaceChildren(
    close,
    ...shown.flatMap(([head, items]) => {
      const h = document.createElement("p");
      h.textContent = `${head}:`;
      const ul = document.createElement("ul");
      ul.append(...items.map((t) => Object.assign(document.createElement("li"), { textContent: t })));
      return [h, ul];
    }),
  );
  box.hidden = shown.length === 0;
}
