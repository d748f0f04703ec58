#!/usr/bin/env node
// Build nopa for the browser:
//   1. cargo build --lib --profile wasm --target wasm32-unknown-unknown (in target/page/)
//      wasm-bindgen --target web --out-dir pkg      (root pkg/, never committed)
//      wasm-opt -Oz (npm binaryen) in place
//   2. esbuild each page's entry (ENTRIES: www/demo/main.ts -> dist/main.js, …; ESM, bundled,
//      minified, sourcemaps, the code pages share in dist/chunks/); www/demo/index.html, www/style.css, www/favicon.svg,
//      pkg/nopa_bg.wasm -> dist/; www/experiment/ (the study pages) -> dist/experiment/ and
//      examples/protocols/ -> dist/experiment/protocols/; the lessons' html and json files ->
//      dist/lessons/. A missing input is an error naming it.
//   3. print + write dist/sizes.json (wasm bytes/gzip, dist total gzip)
// Each step is skipped when its inputs (src/, data/, assets/, Cargo.*, the recipe in pkg/.recipe.json; www/, pkg/)
// are older than its outputs (use --force to rebuild).
import { collectorOrigins, settingOrigins, withConnectSrc } from "./csp.mjs";
import { cpSync, existsSync, mkdirSync, readdirSync, readFileSync, renameSync, rmSync, statSync, copyFileSync, writeFileSync } from "node:fs";
import path from "node:path";
import { gzipSync } from "node:zlib";
import { createHash } from "node:crypto";
import { ROOT, WASM_TARGET, run, isMain, mtime } from "./setup.mjs";
import { API_REPORTS_NEW, ENTRY_POINTS, NPM, pack } from "./pack.mjs";

const PKG = path.join(ROOT, "pkg");
const DIST = path.join(ROOT, "dist");
const WWW = path.join(ROOT, "www");
const WASM_OUT = path.join(PKG, "nopa_bg.wasm");
const GLUE = path.join(PKG, "nopa.js");
const SIZES = path.join(DIST, "sizes.json");
// The page's build has a target dir of its own, so `npm test` compiles it and the native
// tests at once (one cargo may not build while another holds the same target dir).
const PAGE_TARGET = path.join(ROOT, "target", "page");
const CARGO_WASM = path.join(PAGE_TARGET, WASM_TARGET, "wasm", "nopa.wasm");
const BIN = path.join(ROOT, "node_modules", ".bin");
const SELF = path.join(ROOT, "scripts", "build.mjs");
const PROTOCOLS = path.join(ROOT, "examples", "protocols");

export const WASM_OPT_FEATURES = [
  "--enable-bulk-memory",
  "--enable-nontrapping-float-to-int",
  "--enable-sign-ext",
  "--enable-mutable-globals",
  "--enable-reference-types",
  "--enable-multivalue",
  "--enable-simd",
];

const TS_RE = /\.(ts|tsx|mts|cts)$/;

function log(msg) {
  console.log(`build: ${msg}`);
}


/** Newest mtime under the given files/dirs (directories count too, so deletions are noticed). */
function newest(paths) {
  let max = -Infinity;
  const visit = (p) => {
    let st;
    try {
      st = statSync(p);
    } catch {
      return;
    }
    max = Math.max(max, st.mtimeMs);
    if (st.isDirectory()) for (const e of readdirSync(p)) visit(path.join(p, e));
  };
  paths.forEach(visit);
  return max;
}

function rustInputs() {
  // data/ and assets/ (the GPN weights) are include_str!/include_bytes!'d by the crate.
  const inputs = ["src", "data", "assets", "Cargo.toml", "Cargo.lock", ".cargo/config.toml"];
  return inputs.map((p) => path.join(ROOT, p));
}

/** How pkg/ is made, beside its inputs: a change of these rebuilds it (an edit elsewhere in this script does not). */
const WASM_RECIPE = path.join(PKG, ".recipe.json");
const BINDGEN_ARGS = ["--target", "web"];
const OPT_ARGS = ["-Oz", ...WASM_OPT_FEATURES];
function recipe() {
  return JSON.stringify({ target: WASM_TARGET, bindgen: BINDGEN_ARGS, opt: OPT_ARGS });
}
function recipeChanged() {
  try {
    return readFileSync(WASM_RECIPE, "utf8") !== recipe();
  } catch {
    return true;
  }
}

function buildWasm(force) {
  const outTime = Math.min(mtime(WASM_OUT), mtime(GLUE));
  if (!force && !recipeChanged() && outTime >= newest(rustInputs())) {
    log("pkg/ up to date (src/, Cargo.* unchanged)");
    return false;
  }
  let t = Date.now();
  run("cargo", ["build", "--lib", "--profile", "wasm", "--target", WASM_TARGET], { env: { ...process.env, CARGO_TARGET_DIR: PAGE_TARGET } });
  log(`cargo build ${secs(t)}`);

  t = Date.now();
  run("wasm-bindgen", [...BINDGEN_ARGS, "--out-dir", "pkg", path.relative(ROOT, CARGO_WASM)]);
  log(`wasm-bindgen ${secs(t)}`);

  const wasmOpt = path.join(BIN, "wasm-opt");
  if (!existsSync(wasmOpt)) throw new Error("node_modules/.bin/wasm-opt missing: run `node scripts/setup.mjs`");
  t = Date.now();
  const before = statSync(WASM_OUT).size;
  const tmp = WASM_OUT + ".opt.tmp";
  try {
    run(wasmOpt, [...OPT_ARGS, path.relative(ROOT, WASM_OUT), "-o", path.relative(ROOT, tmp)]);
  } catch (e) {
    // Never leave an un-optimised wasm that a later run would consider up to date.
    rmSync(WASM_OUT, { force: true });
    rmSync(tmp, { force: true });
    throw e;
  }
  renameSync(tmp, WASM_OUT);
  writeFileSync(WASM_RECIPE, recipe());
  log(`wasm-opt -Oz ${fmt(before)} -> ${fmt(statSync(WASM_OUT).size)} ${secs(t)}`);
  return true;
}

/** The site's shared static files at the top of www/ (the stylesheet, the icon). */
function staticFiles() {
  return readdirSync(WWW, { withFileTypes: true })
    .filter((e) => e.isFile() && !e.name.startsWith(".") && !TS_RE.test(e.name))
    .map((e) => e.name);
}

/** A file or folder the build needs; its absence is an error naming it, never a skipped step. */
function need(p) {
  if (!existsSync(p)) throw new Error(`${path.relative(ROOT, p)} missing (the build needs it)`);
  return p;
}

/**
 * The pages' bundles: where each lives in www/ and the name it has in dist/ (the pages'
 * HTML loads these names, so a file moved within www/ changes no URL).
 */
const ENTRIES = {
  main: "demo/main.ts",
  worker: "worker/worker.ts",
  experiment: "experiment/main.ts",
  "experiment-data": "experiment/data/main.ts",
  "lessons/lessons": "lessons/lessons.ts",
};

async function buildFrontEnd(force) {
  const entries = Object.entries(ENTRIES).map(([out, src]) => ({ out, in: need(path.join(WWW, src)) }));
  // pack.mjs writes npm/ (its manifest and entries live there, not in www/).
  const inputs = [WWW, PROTOCOLS, path.join(ROOT, "examples", "jspsych"), WASM_OUT, GLUE, path.join(ROOT, "package-lock.json"), path.join(ROOT, "tsconfig.json"), SELF, path.join(ROOT, "scripts", "pack.mjs")];
  // The API reports live in target/ (a `cargo clean` drops them): without them, pack again.
  const reports = ENTRY_POINTS.map((e) => path.join(API_REPORTS_NEW, e.report));
  if (!force && existsSync(SIZES) && existsSync(path.join(NPM, "package.json")) && reports.every((r) => existsSync(r)) && mtime(SIZES) >= newest(inputs)) {
    log("dist/ up to date (www/, pkg/ unchanged)");
    return false;
  }
  const t = Date.now();
  rmSync(DIST, { recursive: true, force: true });
  mkdirSync(DIST, { recursive: true });

  let esbuild;
  try {
    esbuild = await import("esbuild");
  } catch {
    throw new Error("esbuild not installed: run `node scripts/setup.mjs`");
  }
  await esbuild.build({
    absWorkingDir: ROOT,
    entryPoints: entries,
    outdir: DIST,
    bundle: true,
    format: "esm",
    platform: "browser",
    target: "es2022",
    minify: true,
    sourcemap: true,
    // The pages share plan/, core/ and the worker client: one copy each, in chunks/.
    splitting: true,
    chunkNames: "chunks/[name]-[hash]",
    logLevel: "warning",
  });
  for (const f of staticFiles()) copyFileSync(path.join(WWW, f), path.join(DIST, f));
  copyFileSync(need(path.join(WWW, "demo", "index.html")), path.join(DIST, "index.html"));
  copyFileSync(WASM_OUT, path.join(DIST, "nopa_bg.wasm"));
  // The npm package, and the example page that loads it with no bundler.
  await pack();
  cpSync(NPM, path.join(DIST, "npm"), { recursive: true });
  // The study pages (the TypeScript is bundled above) and the shipped protocols (/experiment/?protocol=paper).
  cpSync(need(path.join(WWW, "experiment")), path.join(DIST, "experiment"), { recursive: true, filter: (f) => !TS_RE.test(f) });
  cpSync(need(PROTOCOLS), path.join(DIST, "experiment", "protocols"), { recursive: true });
  // The study page may reach the collectors the shipped protocols name, and NOPA_CONNECT_SRC's.
  const origins = [
    ...readdirSync(PROTOCOLS)
      .filter((f) => f.endsWith(".json"))
      .flatMap((f) => collectorOrigins(JSON.parse(readFileSync(path.join(PROTOCOLS, f), "utf8")))),
    ...settingOrigins(process.env.NOPA_CONNECT_SRC),
  ];
  const studyPage = path.join(DIST, "experiment", "index.html");
  writeFileSync(studyPage, withConnectSrc(readFileSync(studyPage, "utf8"), origins));
  cpSync(need(path.join(WWW, "package", "examples")), path.join(DIST, "examples"), { recursive: true });
  jspsychExample();
  // The guided lessons (/lessons/): their page, and each lesson with its recording as data.
  const lessons = need(path.join(WWW, "lessons"));
  for (const f of readdirSync(lessons)) if (!TS_RE.test(f)) copyFileSync(path.join(lessons, f), path.join(DIST, "lessons", f));
  await offline(esbuild);
  log(`dist/ bundled (${entries.map((e) => path.relative(ROOT, e.in)).join(", ")}) ${secs(t)}`);
  return true;
}

/**
 * The web app manifest and the service worker (www/offline/sw.ts), last: the worker gets
 * the list of every file of dist/ (no source maps) and a hash of their contents, which
 * names its cache, so a new build is a new cache and never mixes with the old.
 */
async function offline(esbuild) {
  copyFileSync(need(path.join(WWW, "offline", "manifest.webmanifest")), path.join(DIST, "manifest.webmanifest"));
  const files = [];
  const walk = (dir) => {
    for (const e of readdirSync(dir, { withFileTypes: true })) {
      const p = path.join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (!/\.(map|tgz)$/.test(e.name)) files.push(path.relative(DIST, p).split(path.sep).join("/"));
    }
  };
  walk(DIST);
  files.sort();
  const hash = createHash("sha256");
  for (const f of files) hash.update(f).update("\0").update(readFileSync(path.join(DIST, f))).update("\0");
  const version = hash.digest("hex").slice(0, 16);
  const out = await esbuild.build({
    absWorkingDir: ROOT,
    entryPoints: [need(path.join(WWW, "offline", "sw.ts"))],
    bundle: true,
    format: "iife",
    platform: "browser",
    target: "es2022",
    minify: true,
    write: false,
    logLevel: "warning",
  });
  const code = out.outputFiles[0].text;
  if (!code.includes("__NOPA_PRECACHE__") || !code.includes("__NOPA_VERSION__")) throw new Error("sw.ts: the build's placeholders are gone");
  const list = JSON.stringify(JSON.stringify(files)).slice(1, -1);
  writeFileSync(path.join(DIST, "sw.js"), code.replaceAll("__NOPA_PRECACHE__", list).replaceAll("__NOPA_VERSION__", version));
  log(`offline: ${files.length} files precached, cache nopa-${version}`);
}

/**
 * examples/jspsych/ -> dist/examples/jspsych/, with jsPsych and the official plugins it
 * uses copied from node_modules into vendor/ (their source-map comments point at unpkg.com
 * and are dropped, so nothing can ask a third party for them).
 */
function jspsychExample() {
  const src = need(path.join(ROOT, "examples", "jspsych"));
  const out = path.join(DIST, "examples", "jspsych");
  cpSync(src, out, { recursive: true });
  mkdirSync(path.join(out, "vendor"), { recursive: true });
  const nm = path.join(ROOT, "node_modules");
  const files = {
    "jspsych.js": "jspsych/dist/index.browser.min.js",
    "jspsych.css": "jspsych/css/jspsych.css",
    "plugin-html-button-response.js": "@jspsych/plugin-html-button-response/dist/index.browser.min.js",
    "plugin-instructions.js": "@jspsych/plugin-instructions/dist/index.browser.min.js",
    "plugin-survey-likert.js": "@jspsych/plugin-survey-likert/dist/index.browser.min.js",
  };
  for (const [name, from] of Object.entries(files)) {
    const file = path.join(nm, from);
    if (!existsSync(file)) throw new Error(`${from} missing in node_modules: run \`node scripts/setup.mjs\``);
    writeFileSync(path.join(out, "vendor", name), readFileSync(file, "utf8").replace(/\n?\/[/*]# sourceMappingURL=\S+(\s*\*\/)?\s*$/, "\n"));
  }
}

function gz(buf) {
  return gzipSync(buf, { level: 9 }).length;
}

function sizes() {
  const wasm = readFileSync(WASM_OUT);
  const files = {};
  let totalBytes = 0;
  let totalGzip = 0;
  const walk = (dir) => {
    for (const e of readdirSync(dir, { withFileTypes: true })) {
      const p = path.join(dir, e.name);
      // The package copy, the example page and the lessons are not part of the demo's page weight.
      if (e.isDirectory() && dir === DIST && (e.name === "npm" || e.name === "examples" || e.name === "lessons")) continue;
      if (e.isDirectory()) walk(p);
      else if (!e.name.endsWith(".map") && p !== SIZES) {
        const buf = readFileSync(p);
        const rel = path.relative(DIST, p).split(path.sep).join("/");
        files[rel] = { bytes: buf.length, gzip: gz(buf) };
        totalBytes += buf.length;
        totalGzip += files[rel].gzip;
      }
    }
  };
  walk(DIST);
  return {
    wasm: { file: "pkg/nopa_bg.wasm", bytes: wasm.length, gzip: gz(wasm) },
    dist: { totalBytes, totalGzip, note: "gzip -9 per file, summed; *.map and sizes.json excluded", files },
  };
}

function fmt(n) {
  return n >= 1024 ? `${(n / 1024).toFixed(1)} KiB` : `${n} B`;
}

function secs(t) {
  return `(${((Date.now() - t) / 1000).toFixed(1)} s)`;
}

/** Build pkg/ and dist/. Returns the sizes object (also written to dist/sizes.json). */
export async function build({ force = false } = {}) {
  const t = Date.now();
  const wasmChanged = buildWasm(force);
  const distChanged = await buildFrontEnd(force || wasmChanged);
  const s = sizes();
  if (distChanged || !existsSync(SIZES)) writeFileSync(SIZES, JSON.stringify(s, null, 2) + "\n");
  log(`wasm ${s.wasm.bytes} bytes, gzip ${s.wasm.gzip} bytes (pkg/nopa_bg.wasm)`);
  log(`dist ${s.dist.totalBytes} bytes, gzip ${s.dist.totalGzip} bytes total (${Object.keys(s.dist.files).length} files)`);
  log(`done ${secs(t)}`);
  return s;
}

if (isMain(import.meta.url)) {
  build({ force: process.argv.includes("--force") }).catch((e) => {
    console.error(`build: FAILED: ${e.message}`);
    process.exit(1);
  });
}
