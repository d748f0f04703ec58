/// <reference types="node" />
/**
 * The layering of www/ that docs/architecture.md promises, read from the imports: the pages
 * (demo, experiment, lessons, jspsych, package) sit on trial/, which sits on plan/ and
 * worker/, which sit on core/ (with the generated types, gen/); no page imports another.
 */
import { describe, expect, test } from "vitest";
import { readFileSync } from "node:fs";
import { WWW, edges, tsFiles } from "./imports";
import { violations, LAYERS } from "./layers";

describe("www/ layers", () => {
  test("every folder of www/ has a layer", () => {
    const folders = new Set(tsFiles().map((f) => f.split("/")[0]!));
    const missing = [...folders].filter((d) => !(d in LAYERS));
    expect(missing).toEqual([]);
  });

  test("no import points against the order", () => {
    expect(violations(edges(tsFiles()))).toEqual([]);
  });

  test("a planted back-edge is found: plan/ importing trial/", () => {
    const planted = [{ from: "plan/plan.ts", to: "trial/runner" }];
    expect(violations(planted)).toEqual(["plan/plan.ts imports trial/runner: plan may import only core, gen"]);
  });

  test("a planted page-to-page import is found", () => {
    expect(violations([{ from: "experiment/main.ts", to: "demo/share" }])).toHaveLength(1);
    expect(violations([{ from: "experiment/main.ts", to: "experiment/db" }])).toEqual([]);
  });

  test("only the raw layer imports the wasm glue, and a page imports the wasm side's types only", () => {
    expect(violations([{ from: "package/api.ts", to: "../pkg/nopa", typeOnly: false }])).toEqual([
      "package/api.ts imports ../pkg/nopa: only core/raw.ts may import the wasm glue (../pkg/nopa.js), and nothing else outside www/",
    ]);
    expect(violations([{ from: "core/raw.ts", to: "../pkg/nopa", typeOnly: false }])).toEqual([]);
    expect(violations([{ from: "demo/main.ts", to: "core/game", typeOnly: false }])).toHaveLength(1);
    expect(violations([{ from: "demo/main.ts", to: "core/game", typeOnly: true }])).toEqual([]);
    // The reader tells a type import from a value import.
    expect(edges(["worker/client.ts"]).filter((e) => e.to === "core/game").map((e) => e.typeOnly)).toEqual([true]);
    expect(edges(["core/raw.ts"]).some((e) => e.to === "../pkg/nopa" && !e.typeOnly)).toBe(true);
  });

  test("the import reader sees what the layer check rests on", () => {
    const found = edges(["trial/runner.ts"]);
    expect(found.map((e) => e.to)).toContain("plan/menu");
    expect(found.map((e) => e.to)).toContain("worker/client");
  });
});

describe("where a script may find its neighbours", () => {
  // The pages' shared code is bundled into chunks (dist/chunks/), so `import.meta.url` in a
  // shared module names the chunk, not the page: the worker or the wasm would be looked for
  // in the wrong folder. Only the modules that stay where their bundle is loaded may use it.
  const ENTRIES = ["demo/main.ts", "worker/worker.ts", "experiment/main.ts", "experiment/data/main.ts", "lessons/lessons.ts", "package/api.ts", "jspsych/files.ts"];

  test("import.meta.url only in the bundles' entry modules", () => {
    const users = tsFiles()
      .filter((f) => !f.startsWith("test/"))
      .filter((f) => /import\.meta\.url/.test(readFileSync(`${WWW}/${f}`, "utf8").replace(/\/\*[\s\S]*?\*\//g, "").replace(/\/\/.*$/gm, "")));
    expect(users.filter((f) => !ENTRIES.includes(f))).toEqual([]);
    expect(users.length).toBeGreaterThan(3);
  });
});
