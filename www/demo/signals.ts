/**
 * What the demo tells tests and tools besides its DOM: the `window.nopa*` hooks and the
 * `document.body.dataset` signals (`episode`, `episodes`, `link`, `position`, `role`,
 * `engine`). Tests wait on these, never on the URL or on timing.
 *
 * @module
 */
import type { NopaWorker } from "../worker/client";

declare global {
  interface Window {
    /** True once the first episode is drawn (for tests). */
    nopaReady?: boolean;
    /** True once the worker answered from inside a WorkerGlobalScope (for tests). */
    nopaWorker?: boolean;
    /** The worker connection (for tests and `npm run bench:wasm`). */
    nopaClient?: NopaWorker;
    /** How many replies of the worker the game's driver has drawn, steps and step backs alike (for tests and tools). */
    nopaReplies?: number;
  }
}

/** One more reply of the worker drawn (either seat). */
export function countReply(): void {
  window.nopaReplies = (window.nopaReplies ?? 0) + 1;
}

/**
 * The signal that episode `key` is drawn: tests wait for it, never for the URL (written
 * before the worker has made the episode). `link` is the query it was started with.
 */
export function signalEpisode(key: string): void {
  const b = document.body.dataset;
  b.episode = key;
  b.episodes = String(Number(b.episodes ?? 0) + 1);
  b.link = location.search;
}

/** How the link's position went: replayed, or not (`why`). */
export function signalPosition(why: string | null): void {
  document.body.dataset.position = why ? "failed" : "replayed";
}

/** No episode is drawn (the helper seat's is starting). */
export function clearEpisode(): void {
  document.body.dataset.episode = "";
}
