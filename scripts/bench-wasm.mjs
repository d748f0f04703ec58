#!/usr/bin/env node
// Planner latency in the browser's wasm: serves dist/ (build it first: npm run build),
// opens the page in headless Chromium (e2e/harness.mjs launch()), asks the page's nopa
// worker to run the facade's benchPlanner(EPISODES) (the same worker that plays the game),
// and prints one JSON line (plus the time to interactive of 5 fresh page loads, the GPN's
// latency and NOPA's per decision, the facade's benchNopa(5) through the same worker):
//   {main_p50_us, main_p99_us, helper_p50_us, helper_p99_us, ..., nopa_p50_us, nopa_p99_us,
//    nopa_samples, samples, episodes, where}
// Microseconds per planner call; `samples` is the number of timed states per planner.
// A benchmark: figures vary with the machine and its load; nothing asserts on them.
//
//   npm run bench:wasm            # 30 episodes
//   node scripts/bench-wasm.mjs 5 # fewer, faster
import { existsSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { launch, newPage } from "../e2e/harness.mjs";
import { DIST, startServer } from "./serve.mjs";

const episodes = Number(process.argv[2] ?? 30);
/** Test episodes for the NOPA decision benchmark (each decision is slow: a few is enough). */
const NOPA_EPISODES = 5;
if (!Number.isInteger(episodes) || episodes < 1) {
  console.error(`bench-wasm: episodes must be a positive integer, not ${process.argv[2]}`);
  process.exit(2);
}

/** Nearest-rank percentile of an ascending array. */
function percentile(sorted, p) {
  if (!sorted.length) return null;
  const k = Math.min(sorted.length - 1, Math.max(0, Math.ceil((p / 100) * sorted.length) - 1));
  return Math.round(sorted[k] * 10) / 10;
}

async function main() {
  if (!existsSync(path.join(DIST, "index.html")) || !existsSync(path.join(DIST, "worker.js"))) {
    throw new Error("dist/ is not built (no index.html or worker.js): run `npm run build` first");
  }
  const server = await startServer({ port: 0, host: "127.0.0.1" });
  let context;
  try {
    context = await launch();
    // Time to interactive: navigation start until the first view is drawn (fresh page each time).
    const loads = [];
    for (let i = 0; i < 5; i++) {
      const p = await newPage(context);
      const t0 = Date.now();
      await p.goto(`${server.url}?apartment=3&task=setup_table&seed=${i + 1}`, { waitUntil: "load" });
      await p.waitForFunction(() => window.nopaReady === true, null, { timeout: 120_000 });
      loads.push(Date.now() - t0);
      await p.close();
    }
    loads.sort((a, b) => a - b);
    const page = await newPage(context);
    // The default page, so the worker is the one the game uses; wait until it answered.
    await page.goto(server.url, { waitUntil: "load" });
    await page.waitForFunction(() => window.nopaReady === true, null, { timeout: 120_000 });
    const where = (await page.evaluate(() => window.nopaWorker)) ? "worker" : "page";
    const t = Date.now();
    console.error(`bench-wasm: benchPlanner(${episodes}) in the ${where} ...`);
    const r = await page.evaluate((n) => window.nopaClient.benchPlanner(n), episodes);
    console.error(`bench-wasm: done in ${((Date.now() - t) / 1000).toFixed(1)} s`);
    const gpn = [...(await page.evaluate((n) => window.nopaClient.benchGpn(n, 20), Math.min(episodes, 10)))].sort((a, b) => a - b);
    const tn = Date.now();
    console.error(`bench-wasm: benchNopa(${NOPA_EPISODES}) in the ${where} ...`);
    const nopa = [...(await page.evaluate((n) => window.nopaClient.benchNopa(n), NOPA_EPISODES))].sort((a, b) => a - b);
    console.error(`bench-wasm: done in ${((Date.now() - tn) / 1000).toFixed(1)} s`);
    const main = [...r.main_us].sort((a, b) => a - b);
    const helper = [...r.helper_us].sort((a, b) => a - b);
    if (!main.length) throw new Error("no samples (did the test set load?)");
    const out = {
      main_p50_us: percentile(main, 50),
      main_p99_us: percentile(main, 99),
      helper_p50_us: percentile(helper, 50),
      helper_p99_us: percentile(helper, 99),
      interactive_p50_ms: percentile(loads, 50),
      gpn_k20_p50_us: percentile(gpn, 50),
      gpn_k20_p99_us: percentile(gpn, 99),
      nopa_p50_us: percentile(nopa, 50),
      nopa_p99_us: percentile(nopa, 99),
      nopa_samples: nopa.length,
      nopa_episodes: NOPA_EPISODES,
      samples: main.length,
      episodes,
      where,
    };
    console.log(JSON.stringify(out));
    return out;
  } finally {
    await context?.close();
    await server.close();
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(`bench-wasm: FAILED: ${e.message}`);
    process.exit(1);
  });
}
