/**
 * Where a study's rows go besides IndexedDB and the HTTP sink (outbox.ts): JATOS (when
 * jatos.js is on the page), and files to download (CSV and JSON).
 *
 * @module
 */
import type { Row } from "../core/nopa";

interface Jatos {
  appendResultData(data: string): Promise<unknown>;
  submitResultData(data: string): Promise<unknown>;
  onLoad?(cb: () => void): void;
}

/** `window.jatos` when the page runs inside JATOS. */
export function jatos(): Jatos | null {
  const j = (window as unknown as { jatos?: Jatos }).jatos;
  return j && typeof j.appendResultData === "function" ? j : null;
}

/** Loads JATOS's `jatos.js` (served by JATOS next to the page); resolves false outside JATOS. */
export function loadJatos(): Promise<boolean> {
  if (jatos()) return Promise.resolve(true);
  return new Promise((resolve) => {
    const s = document.createElement("script");
    s.src = "jatos.js";
    s.onload = () => resolve(jatos() !== null);
    s.onerror = () => resolve(false);
    document.head.appendChild(s);
  });
}

/** Offers `text` as a file download. */
export function download(name: string, text: string, type: string): void {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** The JSON export: the rows as an array (what `owah analyze` reads). */
export function rowsJson(rows: Row[]): string {
  return JSON.stringify(rows, null, 1);
}
