/**
 * An episode out of the page and back in: a file download, a copied link, and the
 * episode settings of an imported recording (read as data: the worker checks that the
 * recording replays).
 *
 * @module
 */
import type { View } from "../core/types";
import { message, steps } from "../core/text";
import { MAX_SEED, type Catalog, type Params } from "./url-state";

/** The file buttons (the page's ids in brackets). */
export interface FileElements {
  /** Export the episode so far as a recording (#export). */
  exportRec: HTMLButtonElement;
  /** Import a recording (#import, a file input). */
  importRec: HTMLInputElement;
  /** Why an import failed (#import-error). */
  importError: HTMLElement;
  /** Download the episode (#download). */
  download: HTMLButtonElement;
}

/** What the file buttons get from the page. */
export interface FileHooks {
  /** The recording so far, its file name and step count; `null` without a game. */
  recording(): Promise<{ json: string; name: string; step: number }> | null;
  /** The episode's JSON and file name; `null` without a game. */
  episode(): { json: Promise<string>; name: string } | null;
  /** Replays the text of an imported file (it shows its own errors). */
  replay(json: string, name: string): Promise<void>;
  status(text: string): void;
}

/** Wires the export, import and download buttons. */
export function wireFiles(el: FileElements, hooks: FileHooks): void {
  el.exportRec.addEventListener("click", async () => {
    const r = hooks.recording();
    if (!r) return;
    let rec: Awaited<typeof r>;
    try {
      rec = await r;
    } catch (e) {
      hooks.status(`Could not export the episode: ${message(e)}`);
      return;
    }
    saveFile(rec.json, rec.name);
    hooks.status(`Exported the episode (${steps(rec.step)}).`);
  });
  el.importRec.addEventListener("change", async () => {
    const f = el.importRec.files?.[0];
    if (!f) return;
    let text: string;
    try {
      text = await f.text();
    } catch (e) {
      el.importError.textContent = `Could not read ${f.name}: ${message(e)}`;
      el.importError.hidden = false;
      return;
    } finally {
      el.importRec.value = "";
    }
    await hooks.replay(text, f.name);
  });
  el.download.addEventListener("click", async () => {
    const ep = hooks.episode();
    if (!ep) return;
    let json: string;
    try {
      json = await ep.json;
    } catch (e) {
      hooks.status(`Could not download the episode: ${message(e)}`);
      return;
    }
    saveFile(json, ep.name);
  });
}

/** The start of the names of episode `p`'s files. */
export function fileStem(p: Params): string {
  return `nopa-apartment${p.apartment}-${p.task}-seed${p.seed}`;
}

/** Offers `json` as a download named `name`. */
export function saveFile(json: string, name: string): void {
  const blob = new Blob([json], { type: "application/json" });
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

/**
 * Copies `href` to the clipboard and says so in `note`; without clipboard access, shows
 * it selected in `field` for the visitor to copy.
 */
export async function copyLink(href: string, field: HTMLInputElement, note: HTMLElement): Promise<void> {
  field.value = href;
  try {
    if (!navigator.clipboard) throw new Error("no clipboard");
    await navigator.clipboard.writeText(href);
    field.hidden = true;
    note.textContent = "Link copied.";
  } catch {
    field.hidden = false;
    field.focus();
    field.select();
    let copied = false;
    try {
      copied = document.execCommand("copy");
    } catch {
      copied = false;
    }
    note.textContent = copied ? "Link copied." : "Press Ctrl+C (⌘C) to copy the selected link.";
  }
}

/** Whether a recording is of the helper seat (a person played the helper: its `external_helper`). */
export function externalHelper(json: string): boolean {
  try {
    return (JSON.parse(json) as { external_helper?: unknown }).external_helper === true;
  } catch {
    return false;
  }
}

/** The helper options a recording ran with (`{}` if it names none). */
export function recordingOptions(json: string): Record<string, unknown> {
  try {
    const o = (JSON.parse(json) as { options?: unknown }).options;
    return o && typeof o === "object" ? (o as Record<string, unknown>) : {};
  } catch {
    return {};
  }
}

/** The selector values of a recording (replayed to the view `v`), if it names a canonical apartment. */
export function recordingParams(json: string, v: View, c: Catalog): Params | null {
  try {
    const r = JSON.parse(json) as { apartment?: unknown; seed?: unknown };
    const a = r.apartment;
    const seed = r.seed;
    if (typeof a !== "number" || typeof seed !== "number" || !Number.isSafeInteger(seed) || seed < 0 || seed > MAX_SEED) return null;
    if (!c.tasks.some((t) => t.id === v.task) || !(c.helpers as readonly string[]).includes(v.helper)) return null;
    return { apartment: a, task: v.task, seed, helper: v.helper };
  } catch {
    return null;
  }
}
