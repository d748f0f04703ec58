/**
 * The package's files next to the plugin's bundle (npm/jspsych.js): its worker script and
 * its stylesheet. The only module of the plugin that reads `import.meta.url`, each URL
 * written out in full where it is used, so bundlers (Vite, webpack 5) see the files and
 * emit them with the host app.
 *
 * @module
 */
import { NopaWorker } from "../worker/client";

/** Starts a nopa worker from `pkg/worker.js` (it finds `nopa_bg.wasm` next to itself). */
export function startWorker(): NopaWorker {
  return NopaWorker.from(new Worker(new URL("./pkg/worker.js", import.meta.url), { type: "module", name: "nopa" }));
}

/** The plugin's stylesheet, `jspsych.css`. */
export function stylesheetUrl(): string {
  return new URL("./jspsych.css", import.meta.url).href;
}
