// The TypeScript unit tests: rules of the page that need no browser (www/**/*.test.ts).
// The browser tests are e2e/*.test.mjs, run by node --test in headless Chromium.
import { defineConfig } from "vitest/config";

export default defineConfig({
  test: {
    include: ["www/**/*.test.ts"],
    environment: "node",
  },
});
