// StrykerJS over the TypeScript modules that hold rules (npm run mutants:ts): each mutant of
// these files runs against the vitest unit tests (www/test/); docs/testing.md has the table.
/** @type {import("@stryker-mutator/api/core").PartialStrykerOptions} */
export default {
  testRunner: "vitest",
  vitest: { configFile: "vitest.config.mjs" },
  mutate: ["www/demo/url-state.ts", "www/plan/goal-keys.ts", "www/experiment/outbox.ts", "www/experiment/resume.ts", "www/experiment/link.ts"],
  coverageAnalysis: "perTest",
  // The sandbox needs www/ and the configs only; the API report test reads the build's output.
  ignorePatterns: ["target", "dist", "pkg", "npm", "artifacts", "e2e", "src", "tests", "data", "assets", "docs", "examples", "scripts", "www/test/api-report.test.ts"],
  // TypeScript 7 has no JavaScript API for Stryker's tsconfig rewrite, and vitest needs none.
  tsconfigFile: "no-tsconfig-rewrite.json",
  reporters: ["clear-text", "progress", "json"],
  jsonReporter: { fileName: "target/stryker/mutation.json" },
  tempDirName: "target/stryker/tmp",
  thresholds: { high: 95, low: 90, break: 90 },
  concurrency: 2,
  cleanTempDir: "always",
};
