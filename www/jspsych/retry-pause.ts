/**
 * The pause before `on_step` is offered a row again (`hand-over.ts`), as a live trial shows
 * it: on the status line, what failed, when it is tried again, and a button to try at once,
 * so the participant sees why the trial holds and is not kept waiting longer than needed.
 *
 * @module
 */
import type { Failure } from "./hand-over";

/**
 * Waits `f.delayMs`, or less: until the participant clicks "Try again now", or `signal`
 * aborts (the trial is ended). `status` (`null`: no screen) tells what failed meanwhile,
 * then that the row is saved again, unless `stopped()` by then.
 */
export function retryPause(f: Failure, status: HTMLElement | null, signal: AbortSignal, stopped: () => boolean): Promise<void> {
  return new Promise((res) => {
    const go = () => {
      clearTimeout(timer);
      signal.removeEventListener("abort", go);
      if (status && !stopped()) status.textContent = `Saving step ${f.step} again…`;
      res();
    };
    const timer = setTimeout(go, f.delayMs);
    signal.addEventListener("abort", go);
    if (!status) return;
    status.replaceChildren(`Could not save step ${f.step}: ${f.error}. Trying again in ${Math.round(f.delayMs / 1000)} s (attempt ${f.attempt + 1} of ${f.attempts}). `);
    const now = document.createElement("button");
    now.type = "button";
    now.textContent = "Try again now";
    now.addEventListener("click", go, { once: true });
    status.appendChild(now);
  });
}
