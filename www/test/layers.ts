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

/** Each import against {@link LAYERS}, in words. */
export function violations(es: Edge[]): string[] {
  const out: string[] = [];
  for (const e of es) {
    const a = e.from.split("/")[0]!;
    const b = e.to.split("/")[0]!;
    if (a === b) continue;
    const may = LAYERS[a];
    if (!may) out.push(`${e.from}: its folder ${a}/ has no layer`);
    else if (!may.includes(b)) out.push(`${e.from} imports ${e.to}: ${a} may import only ${may.join(", ")}`);
  }
  return out;
}
