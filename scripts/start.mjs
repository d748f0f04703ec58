#!/usr/bin/env node
// npm start: set up (no browser), build, then serve dist/ on PORT (default 8080) until Ctrl-C.
import { setup } from "./setup.mjs";
import { build } from "./build.mjs";
import { serveForever } from "./serve.mjs";

try {
  await setup();
  await build();
  await serveForever({ port: Number(process.env.PORT ?? 8080) });
} catch (e) {
  console.error(`start: FAILED: ${e.message}`);
  process.exit(1);
}
