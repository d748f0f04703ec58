/**
 * Where a study's rows go besides IndexedDB and the HTTP sink (outbox.ts): JATOS (when
 * jatos.js is on the page), and files to download (CSV and JSON).
 *
 * @module
 */
import type { Row } from "../core/types";
import type { JatosBatch } from "./balance";

interface Jatos {
  appendResultData(data: string): Promise<unknown>;
  submitResultData(data: string): Promise<unknown>;
  onLoad?(cb: () => void): void;
  /** Shared by every participant of a batch (balanced assignment's counts). */
  batchSession?: JatosBatch;
  /** The study link's query parameters (JATOS keeps them off the component's own URL). */
  urlQueryParameters?: Record<string, unknown>;
}

/** `q` with the study link's parameters JATOS holds added (those of the page's own URL win). */
export function withJatosQuery(q: URLSearchParams): URLSearchParams {
  const out = new URLSearchParams(q);
  for (const [k, v] of Object.entries(jatos()?.urlQueryParameters ?? {})) if (!out.has(k) && v != null) out.set(k, String(v));
  return out;
}

/** `window.jatos` when the page runs inside JATOS. */
export function jatos(): Jatos | null {
  const j = (window as unknown as { jatos?: Jatos }).jatos;
  return j && typeof j.appendResultData === "function" ? j : null;
}

/** Loads JATOS's `jatos.js` (served by JATOS next to the page) and waits for its `onLoad` (the batch session is read by then); resolves false outside JATOS. */
export async function loadJatos(): Promise<boolean> {
  if (!jatos()) {
    const loaded = await new Promise<boolean>((resolve) => {
      const s = document.createElement("script");
      s.src = "jatos.js";
      s.onload = () => resolve(jatos() !== null);
      s.onerror = () => resolve(false);
      document.head.appendChild(s);
    });
    if (!loaded) return false;
  }
  const j = jatos()!;
  if (j.onLoad) await new Promise<void>((resolve) => j.onLoad!(resolve));
  return true;
}

/** POSTs `body` as JSON and reads the JSON answer; rejects with the status or the network error. */
export async function postJson(url: string, body: unknown): Promise<unknown> {
  const res = await fetch(url, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body), credentials: "same-origin", cache: "no-store" });
  if (!res.ok) throw new Error(`${new URL(url, location.href).origin} answered HTTP ${res.status}`);
  return res.json();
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
