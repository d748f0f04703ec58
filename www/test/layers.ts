/**
 * What each folder of www/ may import (besides itself). Test code (test/) may read anything.
 */
import type { Edge } from "./imports";

const PAGE = ["trial", "plan", "worker", "core", "gen"];
/** The site's own pages also register its service worker (the plugin runs in someone else's site). */
const SITE_PAGE = [...PAGE, "offline"];

export const LAYERS: Record<string, string[]> = {
  gen: [],
  offline: [],
  core: ["gen"],
  worker: ["core", "gen"],
  plan: ["core", "gen"],
  trial: ["plan", "worker", "core", "gen"],
  demo: SITE_PAGE,
  experiment: SITE_PAGE,
  lessons: SITE_PAGE,
  jspsych: PAGE,
  package: ["core", "gen"],
  test: ["gen", "offline", "core", "worker", "plan", "trial", "demo", "experiment", "lessons", "jspsych", "package"],
};

/** The one module that imports the wasm glue, `pkg/nopa.js` (the facade's raw layer). */
export const RAW = "core/raw.ts";

/**
 * The modules of core/ that load the wasm glue when imported (they call the raw layer). Only
 * the worker and the npm package may import them for their code; the pages run no wasm and
 * may import their types.
 */
export const WASM_SIDE = ["core/raw", "core/game", "core/seat", "core/meta", "core/study", "core/bench", "core/world", "core/rollout"];
const WASM_USERS = ["worker", "package", "core", "test"];

/** Each import against {@link LAYERS}, in words. */
export function violations(es: Edge[]): string[] {
  const out: string[] = [];
  for (const e of es) {
    const a = e.from.split("/")[0]!;
    if (e.to.startsWith("../")) {
      // Out of www/: only the raw layer reaches the glue; nothing else leaves www/.
      if (e.to !== "../pkg/nopa" || e.from !== RAW) out.push(`${e.from} imports ${e.to}: only ${RAW} may import the wasm glue (../pkg/nopa.js), and nothing else outside www/`);
      continue;
    }
    if (!e.typeOnly && WASM_SIDE.includes(e.to) && !WASM_USERS.includes(a)) {
      out.push(`${e.from} imports ${e.to}: it loads the wasm glue; a page imports its types only (the worker runs it)`);
      continue;
    }
    const b = e.to.split("/")[0]!;
    if (a === b) continue;
    const may = LAYERS[a];
    if (!may) out.push(`${e.from}: its folder ${a}/ has no layer`);
    else if (!may.includes(b)) out.push(`${e.from} imports ${e.to}: ${a} may import only ${may.join(", ")}`);
  }
  return out;
}
