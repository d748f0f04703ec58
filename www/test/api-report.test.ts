/// <reference types="node" />
/**
 * The npm package's public surface is the committed API report: the build (scripts/pack.mjs,
 * api-extractor) writes a fresh report of each entry point's rolled-up types, and it must
 * equal the one in www/package/api/. A change of the surface fails here until it is taken on
 * purpose (`npm run api:accept`), so it shows in review.
 */
import { existsSync, readFileSync, readdirSync } from "node:fs";
import path from "node:path";
import { describe, expect, test } from "vitest";

const ROOT = path.resolve(import.meta.dirname, "../..");
const COMMITTED = path.join(ROOT, "www", "package", "api");
const FRESH = path.join(ROOT, "target", "api-report");
/** One report per entry point of the package (scripts/pack.mjs's ENTRY_POINTS), as committed. */
const REPORTS = readdirSync(COMMITTED).filter((f) => f.endsWith(".api.md"));

describe("npm API report", () => {
  test("the build reported every entry point, and only those committed", () => {
    expect(existsSync(FRESH), `${FRESH} missing: run \`npm run build\` first`).toBe(true);
    expect(readdirSync(FRESH).filter((f) => f.endsWith(".api.md")).sort()).toEqual([...REPORTS].sort());
    expect(REPORTS.length).toBe(2);
  });

  for (const name of REPORTS) {
    test(`${name}: the built types are the committed surface`, () => {
      const fresh = path.join(FRESH, name);
      expect(existsSync(fresh), `${fresh} missing: run \`npm run build\` first`).toBe(true);
      const committed = readFileSync(path.join(COMMITTED, name), "utf8");
      const built = readFileSync(fresh, "utf8");
      expect(built, "the public API changed: if meant, run `npm run api:accept` and commit www/package/api/").toBe(committed);
    });
  }

  test("the rolled-up types hold no page module and no internal member", () => {
    const api = readFileSync(path.join(ROOT, "npm", "types", "api.d.ts"), "utf8");
    // Page modules the entry's imports reach (the worker client, the plan) stay out.
    expect(api).not.toMatch(/\b(NopaWorker|WorkerLink|GameHandle)\b|class (Plan|SidePanel)\b/);
    // @internal members are trimmed: a wrapper's raw wasm object is not part of the surface.
    expect(api).not.toMatch(/^\s+raw: /m);
    expect(api).toMatch(/export declare class Rollout\b/);
  });
});
