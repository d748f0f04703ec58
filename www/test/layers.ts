/**
 * What each folder of www/ may import (besides itself). Test code (test/) may read anything.
 */
import type { Edge } from "./imports";

const PAGE = ["trial", "plan", "worker", "core", "gen"];

export const LAYERS: Record<string, string[]> = {
  gen: [],
  core: ["gen"],
  worker: ["core", "gen"],
  plan: ["core", "gen"],
  trial: ["plan", "worker", "core", "gen"],
  demo: PAGE,
  experiment: PAGE,
  lessons: PAGE,
  jspsych: PAGE,
  package: ["core", "gen"],
  test: ["gen", "core", "worker", "plan", "trial", "demo", "experiment", "lessons", "jspsych", "package"],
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
