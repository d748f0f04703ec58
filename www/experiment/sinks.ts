/**
 * Where a study's rows go besides IndexedDB: the HTTP POST sink (an outbox in IndexedDB,
 * one row per request with its `row_id` as `Idempotency-Key`, retried with exponential
 * backoff until a 2xx, so a dropped connection or a 500 loses nothing and a server that
 * keeps one row per key gets each row once), JATOS (when jatos.js is on the page), and
 * files to download (CSV and JSON).
 *
 * @module
 */
import type { Row } from "../core/nopa";
import type { StudyDb } from "./db";

/** Sends the outbox, oldest first, one request at a time; retries with backoff. */
export class PostSink {
  private running = false;
  private fails = 0;
  private left = 0;

  /** `onPending` hears how many rows are not acknowledged yet (0: all saved). */
  constructor(
    private readonly db: StudyDb,
    private readonly onPending: (n: number) => void,
  ) {
    window.addEventListener("beforeunload", (e) => {
      if (this.left > 0) {
        e.preventDefault();
        e.returnValue = "";
      }
    });
  }

  /** Rows waiting for an acknowledgement, as of the last attempt. */
  get pending(): number {
    return this.left;
  }

  /** Starts sending (no-op while it runs). */
  kick(): void {
    if (this.running) return;
    this.running = true;
    void this.loop().finally(() => {
      this.running = false;
    });
  }

  private async loop(): Promise<void> {
    for (;;) {
      const queue = await this.db.outbox();
      queue.sort((a, b) => (a.row_id < b.row_id ? -1 : 1));
      this.left = queue.length;
      this.onPending(this.left);
      const next = queue[0];
      if (!next) return;
      let ok = false;
      try {
        const res = await fetch(next.url, {
          method: "POST",
          headers: { "Content-Type": "application/json", "Idempotency-Key": next.row.row_id },
          body: JSON.stringify(next.row),
          credentials: "same-origin",
          cache: "no-store",
        });
        ok = res.ok;
      } catch {
        ok = false;
      }
      if (ok) {
        this.fails = 0;
        await this.db.delivered(next.row_id);
      } else {
        this.fails += 1;
        // 250 ms, 500 ms, 1 s, … capped at 8 s.
        await new Promise((r) => setTimeout(r, Math.min(8000, 250 * 2 ** (this.fails - 1))));
      }
    }
  }
}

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
