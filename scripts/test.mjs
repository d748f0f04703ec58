#!/usr/bin/env node
// npm test: setup (with browser) -> build -> cargo test -> wasm tests -> tsc -> ts unit (vitest) -> e2e.
// Stops at the first failing stage (exit 1). Every child's output streams to the terminal.
import { spawn } from "node:child_process";
import { existsSync, readFileSync, readdirSync } from "node:fs";
import path from "node:path";
import { ROOT, WASM_TARGET, setup } from "./setup.mjs";

const START = Date.now();
const results = []; // { name, status: "ok"|"FAILED"|"skipped", secs, note }
const totals = { passed: 0, failed: 0 };

/** Spawn with stdout tee'd (streamed and scanned for test counts), stderr inherited. */
function runStage(cmd, args, env = {}) {
  return new Promise((resolve, reject) => {
    const child = spawn(cmd, args, {
      cwd: ROOT,
      env: { ...process.env, ...env },
      stdio: ["inherit", "pipe", "inherit"],
    });
    let tail = "";
    const counts = { passed: 0, failed: 0 };
    const scan = (line) => {
      // cargo test / wasm-bindgen-test-runner: "test result: ok. 12 passed; 0 failed; ..."
      let m = /test result: \w+\. (\d+) passed; (\d+) failed/.exec(line);
      if (m) {
        counts.passed += Number(m[1]);
        counts.failed += Number(m[2]);
        return;
      }
      // node --test (TAP "# pass 3" or spec "ℹ pass 3")
      m = /^(?:#|ℹ) (pass|fail) (\d+)\s*$/.exec(line);
      if (m) counts[m[1] === "pass" ? "passed" : "failed"] += Number(m[2]);
    };
    child.stdout.on("data", (chunk) => {
      process.stdout.write(chunk);
      const lines = (tail + chunk.toString("utf8")).split("\n");
      tail = lines.pop();
      lines.forEach(scan);
    });
    child.on("error", (e) => reject(new Error(`${cmd}: ${e.message}`)));
    child.on("close", (code, signal) => {
      if (tail) scan(tail);
      totals.passed += counts.passed;
      totals.failed += counts.failed;
      if (code === 0) resolve(counts);
      else reject(new Error(`${[cmd, ...args].join(" ")} failed (${signal ? "signal " + signal : "exit " + code})`));
    });
  });
}

async function stage(name, fn) {
  const t = Date.now();
  console.log(`\n=== test: ${name} ===`);
  try {
    const note = await fn();
    const skipped = typeof note === "string" && note.startsWith("skipped");
    if (skipped) console.log(`test: ${name} ${note}`);
    results.push({ name, status: skipped ? "skipped" : "ok", secs: (Date.now() - t) / 1000, note });
  } catch (e) {
    results.push({ name, status: "FAILED", secs: (Date.now() - t) / 1000, note: e.message });
    summary();
    process.exit(1);
  }
}

/** Runs `[name, fn]` stages at once, each timed and reported as {@link stage} does; stops if any failed. */
async function together(stages) {
  console.log(`\n=== test: ${stages.map(([n]) => n).join(" + ")} (at once) ===`);
  const done = await Promise.allSettled(
    stages.map(async ([name, fn]) => {
      const t = Date.now();
      try {
        results.push({ name, status: "ok", note: await fn(), secs: (Date.now() - t) / 1000 });
      } catch (e) {
        results.push({ name, status: "FAILED", note: e.message, secs: (Date.now() - t) / 1000 });
        throw e;
      }
    }),
  );
  if (done.some((d) => d.status === "rejected")) {
    summary();
    process.exit(1);
  }
}

function countNote(c) {
  return `${c.passed} passed, ${c.failed} failed`;
}

function summary() {
  console.log("\n=== test summary ===");
  for (const r of results) {
    const note = r.note ? `  ${r.note}` : "";
    console.log(`test: ${r.name.padEnd(12)} ${r.status.padEnd(7)} ${r.secs.toFixed(1).padStart(6)} s${note}`);
  }
  // Wall time: stages run at once overlap.
  console.log(`test: total ${((Date.now() - START) / 1000).toFixed(1)} s`);
  console.log(`tests: ${totals.passed} passed, ${totals.failed} failed`);
}

function findFiles(dir, re) {
  if (!existsSync(dir)) return [];
  const out = [];
  for (const e of readdirSync(dir, { withFileTypes: true })) {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) out.push(...findFiles(p, re));
    else if (re.test(e.name)) out.push(p);
  }
  return out.sort();
}

await stage("setup", async () => {
  await setup({ browser: true });
});

// The page's build (its own target dir) and the native tests at once: the release build's
// link-time optimisation runs on one core for minutes, and the tests compile on the other.
await together([
  [
    "build",
    async () => {
      await runStage(process.execPath, [path.join(ROOT, "scripts", "build.mjs")]);
      const s = JSON.parse(readFileSync(path.join(ROOT, "dist", "sizes.json"), "utf8"));
      return `wasm ${s.wasm.bytes} B (gzip ${s.wasm.gzip} B), dist gzip ${s.dist.totalGzip} B`;
    },
  ],
  ["cargo test", async () => countNote(await runStage("cargo", ["test"]))],
]);

await stage("wasm test", async () => {
  if (!existsSync(path.join(ROOT, "tests", "wasm.rs"))) return "skipped (no tests/wasm.rs)";
  const env = {
    WASM_BINDGEN_TEST_WEBDRIVER_JSON: path.join(ROOT, "webdriver.json"),
    WASM_BINDGEN_TEST_TIMEOUT: process.env.WASM_BINDGEN_TEST_TIMEOUT || "120",
  };
  if (!process.env.CHROMEDRIVER && existsSync("/usr/bin/chromedriver")) env.CHROMEDRIVER = "/usr/bin/chromedriver";
  return countNote(await runStage("cargo", ["test", "--target", WASM_TARGET, "--test", "wasm"], env));
});

await stage("tsc", async () => {
  if (findFiles(path.join(ROOT, "www"), /\.(ts|tsx|mts|cts)$/).length === 0) return "skipped (no www/**/*.ts)";
  const tsc = path.join(ROOT, "node_modules", ".bin", "tsc");
  await runStage(tsc, ["--noEmit", "-p", "."]);
  return "no type errors";
});

await stage("ts unit", async () => {
  // vitest's "Tests  N passed (N)" line is not one the scanner reads: count from its JSON.
  const out = path.join(ROOT, "target", "vitest.json");
  await runStage(path.join(ROOT, "node_modules", ".bin", "vitest"), ["run", "--reporter=default", "--reporter=json", `--outputFile.json=${out}`]);
  const r = JSON.parse(readFileSync(out, "utf8"));
  totals.passed += r.numPassedTests;
  totals.failed += r.numFailedTests;
  return `${r.numPassedTests} passed, ${r.numFailedTests} failed`;
});

await stage("e2e", async () => {
  const files = findFiles(path.join(ROOT, "e2e"), /\.test\.mjs$/).map((f) => path.relative(ROOT, f));
  if (files.length === 0) return "skipped (no e2e/*.test.mjs)";
  // Two files at a time, each with a browser and a server of its own (2 cores): the tests
  // wait for the pages' own signals, never for a time, so sharing the cores slows them only.
  return countNote(await runStage(process.execPath, ["--test", "--test-concurrency=2", ...files]));
});

summary();
