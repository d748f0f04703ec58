#!/usr/bin/env node
// The npm package in npm/ (never committed), from pkg/ (wasm-bindgen output) and the
// scripting facade www/package/api.ts:
//   npm/api.js          www/package/api.ts as ESM, importing ./pkg/nopa.js (no bundler needed)
//   npm/pkg/            nopa.js, nopa_bg.wasm, nopa.d.ts
//   npm/types/          api.d.ts (+ the facade types it uses), by tsc
//   npm/package.json    "exports" with types; `npm publish npm/` or `npm pack npm/`
//   npm/README.md       www/package/README.md (npm shows it on the package's page)
// and, from the jsPsych plugin www/jspsych/ (when it is built): npm/jspsych.js, npm/jspsych.css,
// npm/pkg/worker.js, npm/types/jspsych/index.d.ts. The manifest lists them in any case.
//
//   node scripts/pack.mjs             # npm/
//   node scripts/pack.mjs --tarball   # npm/, then `npm pack` it to ./nopa-owah-VERSION.tgz (git-ignored):
//                                     # prints its path and size in bytes (= npm run pack)
// Vite resolves `new URL("nopa_bg.wasm", import.meta.url)` in the glue, so the same files
// work bundled or served as they are (www/package/examples/ loads them with no bundler).
import { spawnSync } from "node:child_process";
import { copyFileSync, existsSync, mkdirSync, readFileSync, rmSync, statSync, writeFileSync } from "node:fs";
import path from "node:path";
import { ROOT, isMain, run } from "./setup.mjs";

export const NPM = path.join(ROOT, "npm");
const PKG = path.join(ROOT, "pkg");
const README = path.join(ROOT, "www", "package", "README.md");

export async function pack() {
  for (const f of ["nopa.js", "nopa_bg.wasm", "nopa.d.ts"]) {
    try {
      readFileSync(path.join(PKG, f));
    } catch {
      throw new Error(`pkg/${f} missing: run \`npm run build\` first`);
    }
  }
  rmSync(NPM, { recursive: true, force: true });
  mkdirSync(path.join(NPM, "pkg"), { recursive: true });
  for (const f of ["nopa.js", "nopa_bg.wasm"]) copyFileSync(path.join(PKG, f), path.join(NPM, "pkg", f));
  // wasm-bindgen declares `[Symbol.dispose]()` on every class, which is an error in a project
  // whose `lib` stops at ES2022 and checks libraries (skipLibCheck false): ask for that lib here.
  const dts = readFileSync(path.join(PKG, "nopa.d.ts"), "utf8");
  writeFileSync(path.join(NPM, "pkg", "nopa.d.ts"), (dts.includes("Symbol.dispose") ? '/// <reference lib="esnext.disposable" />\n' : "") + dts);
  const esbuild = await import("esbuild");
  await esbuild.build({
    absWorkingDir: ROOT,
    entryPoints: [path.join(ROOT, "www", "package", "api.ts")],
    outfile: path.join(NPM, "api.js"),
    bundle: true,
    format: "esm",
    platform: "browser",
    target: "es2022",
    logLevel: "warning",
    plugins: [
      {
        name: "glue-next-door",
        setup(b) {
          b.onResolve({ filter: /pkg\/nopa\.js$/ }, () => ({ path: "./pkg/nopa.js", external: true }));
        },
      },
    ],
  });
  // The jsPsych plugin (nopa-owah/jspsych): no bare import, so it also loads unbundled;
  // its worker next to the glue, where the worker (www/worker/worker.ts) finds nopa_bg.wasm; its stylesheet.
  await esbuild.build({
    absWorkingDir: ROOT,
    entryPoints: [path.join(ROOT, "www", "jspsych", "index.ts")],
    outfile: path.join(NPM, "jspsych.js"),
    bundle: true,
    format: "esm",
    platform: "browser",
    target: "es2022",
    logLevel: "warning",
  });
  await esbuild.build({
    absWorkingDir: ROOT,
    entryPoints: [path.join(ROOT, "www", "worker", "worker.ts")],
    outfile: path.join(NPM, "pkg", "worker.js"),
    bundle: true,
    format: "esm",
    platform: "browser",
    target: "es2022",
    minify: true,
    logLevel: "warning",
  });
  writeFileSync(path.join(NPM, "jspsych.css"), await pluginCss());
  await publicTypes();
  const root = JSON.parse(readFileSync(path.join(ROOT, "package.json"), "utf8"));
  // Cargo.toml's license; no repository/homepage: the repository has no public URL yet
  // (Cargo.toml's is a placeholder).
  const manifest = {
    name: "nopa-owah",
    version: root.version,
    description: "NOPA online goal inference and helping (Puig et al., ICRA 2023) in WebAssembly: the O-WAH world, the helpers, the built-in planner, a jsPsych plugin",
    license: "MIT",
    type: "module",
    main: "./api.js",
    types: "./types/api.d.ts",
    // Only these paths can be imported by name ("nopa-owah/..."): the API, the plugin, its
    // stylesheet, and the two files a bundler or a page may have to locate on their own.
    exports: {
      ".": { types: "./types/api.d.ts", import: "./api.js" },
      "./jspsych": { types: "./types/jspsych.d.ts", import: "./jspsych.js" },
      "./jspsych.css": "./jspsych.css",
      "./pkg/nopa_bg.wasm": "./pkg/nopa_bg.wasm",
      "./pkg/worker.js": "./pkg/worker.js",
      "./package.json": "./package.json",
    },
    // npm adds package.json itself; names missing from npm/ are skipped, not an error.
    files: ["api.js", "jspsych.js", "jspsych.css", "pkg/", "types/", "README.md"],
    // Only the stylesheet has an effect when imported (a bundler must keep `import "nopa-owah/jspsych.css"`).
    sideEffects: ["*.css"],
    // Only the plugin needs jsPsych, and it imports nothing from it at run time (the
    // trial's jsPsych instance is handed to it); the scripting API needs nothing.
    // 8.3.x: the plugin writes out jsPsych's ParameterType values (checked against 8.3's types).
    peerDependencies: { jspsych: "~8.3.0" },
    peerDependenciesMeta: { jspsych: { optional: true } },
  };
  writeFileSync(path.join(NPM, "package.json"), JSON.stringify(manifest, null, 2) + "\n");
  copyFileSync(README, path.join(NPM, "README.md"));
  return NPM;
}

/** The package's entry points: the source, the rolled-up types in npm/types/, the committed API report. */
export const ENTRY_POINTS = [
  { src: "www/package/api.ts", types: "api.d.ts", report: "nopa-owah.api.md" },
  { src: "www/jspsych/index.ts", types: "jspsych.d.ts", report: "nopa-owah-jspsych.api.md" },
];
/** Where the committed API reports live, and where each build writes the fresh ones. */
export const API_REPORTS = path.join(ROOT, "www", "package", "api");
export const API_REPORTS_NEW = path.join(ROOT, "target", "api-report");

/**
 * The package's types, one file per entry point with only what it exports (api-extractor's
 * d.ts rollup: the page modules an entry imports stay out, `@internal` items are trimmed),
 * and the API report of each (target/api-report/), which the tests hold against the
 * committed one in www/package/api/.
 */
async function publicTypes() {
  const tmp = path.join(NPM, ".dts");
  run(path.join(ROOT, "node_modules", ".bin", "tsc"), [
    ...ENTRY_POINTS.map((e) => e.src),
    "--ignoreConfig",
    "--declaration",
    "--emitDeclarationOnly",
    "--rootDir",
    "www",
    "--outDir",
    path.relative(ROOT, tmp),
    "--target",
    "ES2022",
    "--module",
    "ESNext",
    "--moduleResolution",
    "bundler",
    "--skipLibCheck",
    "--strict",
    "--lib",
    "ES2022,DOM",
    "--types",
    "",
  ]);
  const { Extractor, ExtractorConfig } = await import("@microsoft/api-extractor");
  mkdirSync(API_REPORTS_NEW, { recursive: true });
  for (const e of ENTRY_POINTS) {
    const entry = path.join(tmp, e.src.replace(/^www\//, "").replace(/\.ts$/, ".d.ts"));
    const config = ExtractorConfig.prepare({
      configObjectFullPath: path.join(ROOT, "api-extractor.json"),
      packageJsonFullPath: path.join(NPM, "package.json"),
      packageJson: { name: "nopa-owah", version: JSON.parse(readFileSync(path.join(ROOT, "package.json"), "utf8")).version },
      configObject: {
        projectFolder: ROOT,
        mainEntryPointFilePath: entry,
        compiler: {
          overrideTsconfig: {
            compilerOptions: { target: "ES2022", module: "ESNext", moduleResolution: "bundler", lib: ["ES2022", "DOM"], strict: true, skipLibCheck: true, types: [] },
            files: [entry],
          },
        },
        apiReport: { enabled: true, reportFileName: e.report, reportFolder: API_REPORTS, reportTempFolder: API_REPORTS_NEW },
        docModel: { enabled: false },
        tsdocMetadata: { enabled: false },
        dtsRollup: { enabled: true, untrimmedFilePath: "", publicTrimmedFilePath: path.join(NPM, "types", e.types) },
        messages: {
          compilerMessageReporting: { default: { logLevel: "error" } },
          extractorMessageReporting: {
            default: { logLevel: "error" },
            // Every export is public unless tagged; the report shows the surface either way.
            "ae-missing-release-tag": { logLevel: "none" },
            // Members are documented where a reader needs it (README.md), not each getter.
            "ae-undocumented": { logLevel: "none" },
            // The raw wasm class a wrapper holds (its `@internal` field, trimmed from the
            // types) is not exported: noted in the report, so a new such leak shows in review.
            "ae-forgotten-export": { logLevel: "none", addToApiReportFile: true },
            "ae-internal-missing-underscore": { logLevel: "none" },
          },
          tsdocMessageReporting: { default: { logLevel: "none" } },
        },
      },
    });
    // localBuild: never rewrite the committed report here (`npm run api:accept` does, on purpose).
    const result = Extractor.invoke(config, {
      localBuild: false,
      messageCallback: (m) => {
        // A changed surface fails the test against the committed report (www/test/api-report.test.ts), not the build.
        if (m.messageId === "console-api-report-not-copied") m.handled = true;
      },
    });
    if (result.errorCount > 0) throw new Error(`api-extractor: ${result.errorCount} error(s) in the types of ${e.src}`);
    if (result.apiReportChanged) console.log(`pack: the public API of ${e.src} differs from www/package/api/${e.report} (see the API report test; \`npm run api:accept\` takes it)`);
  }
  rmSync(tmp, { recursive: true, force: true });
}

/** The prefix that scopes the plugin's styles (its root element's class). */
const SCOPE = ".nopa-owah";

/**
 * The demo's style.css scoped under `.nopa-owah` (postcss-prefix-selector), then
 * www/jspsych/plugin.css. The trial links it inside its shadow root, where the page's
 * rules never reach; the prefix maps the page-level selectors onto the trial's root
 * element (`:root`, `html` and `body` become it, `body.study …` its `.nopa-owah.study …`),
 * and `:host` rules style the shadow host as they are.
 */
export async function pluginCss() {
  const postcss = (await import("postcss")).default;
  const prefixer = (await import("postcss-prefix-selector")).default;
  const css = readFileSync(path.join(ROOT, "www", "style.css"), "utf8") + "\n" + readFileSync(path.join(ROOT, "www", "jspsych", "plugin.css"), "utf8");
  const out = postcss()
    .use(
      prefixer({
        prefix: SCOPE,
        transform(prefix, selector, prefixed) {
          if (selector.startsWith(SCOPE) || selector.startsWith(":host")) return selector;
          if (selector === ":root" || selector === "html" || selector === "body") return prefix;
          const m = /^body((?:\.[\w-]+)*)(.*)$/.exec(selector);
          if (m) return `${prefix}${m[1]}${m[2]}`;
          if (selector === "*") return `${prefix}, ${prefixed}`;
          return prefixed;
        },
      }),
    )
    .process(css, { from: undefined }).css;
  return `/* nopa-owah/jspsych: generated from www/style.css and www/jspsych/plugin.css by scripts/pack.mjs. */\n${out}`;
}

/**
 * `npm pack` of npm/ (as built by {@link pack}) into `outDir`; returns the .tgz path.
 * npm applies the manifest's `files`, so the tarball holds what `npm install` would.
 */
export function tarball(outDir = ROOT) {
  if (!existsSync(path.join(NPM, "package.json"))) throw new Error("npm/package.json missing: run `npm run build` first");
  mkdirSync(outDir, { recursive: true });
  const res = spawnSync("npm", ["pack", "--json", "--pack-destination", path.resolve(outDir)], { cwd: NPM, encoding: "utf8" });
  if (res.error || res.status !== 0) throw new Error(`npm pack in ${path.relative(ROOT, NPM)}/ failed: ${res.error?.message ?? res.stderr.trim()}`);
  const [{ filename }] = JSON.parse(res.stdout);
  const file = path.join(path.resolve(outDir), filename);
  if (!existsSync(file)) throw new Error(`npm pack reported ${filename} but ${file} does not exist`);
  return file;
}

if (isMain(import.meta.url)) {
  pack()
    .then((d) => {
      console.log(`pack: ${path.relative(ROOT, d)}/ ready (npm pack ${path.relative(ROOT, d)})`);
      if (process.argv.includes("--tarball")) {
        const file = tarball();
        console.log(`pack: ${path.relative(ROOT, file)} ${statSync(file).size} bytes`);
      }
    })
    .catch((e) => {
      console.error(`pack: FAILED: ${e.message}`);
      process.exit(1);
    });
}
