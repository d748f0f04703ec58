// The npm package as people install it: `npm pack` of npm/, installed into a scratch
// project with `npm install <tarball>` (offline: the package has no dependencies), then used
// by name through its "exports" (Vite, no alias), as plain modules from node_modules/, and
// from TypeScript. The jsPsych plugin's cases run once npm/jspsych.js is built.
//
//   node --test e2e/tarball.test.mjs        (needs npm/: npm run build, or node scripts/pack.mjs)
import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import { existsSync, readFileSync, statSync, symlinkSync } from "node:fs";
import { mkdir, mkdtemp, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { launch, newPage, assertClean, serveDist, WAIT } from "./harness.mjs";
import { NPM, tarball } from "../scripts/pack.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const HEX16 = /^[0-9a-f]{16}$/;

let tmp, tgz, app, out, files, browser, appServer, outServer, cspServers;

/** Runs a command; throws with its output if it fails. npm_* variables are dropped so an
 * `npm test` parent (npm_config_local_prefix, ...) cannot point npm at the repository. */
function sh(cmd, args, cwd) {
  const env = Object.fromEntries(Object.entries(process.env).filter(([k]) => !/^npm_/i.test(k)));
  const r = spawnSync(cmd, args, { cwd, env, encoding: "utf8" });
  if (r.error || r.status !== 0) throw new Error(`${cmd} ${args.join(" ")} failed in ${cwd}:\n${r.error?.message ?? ""}${r.stdout}${r.stderr}`);
  return r.stdout;
}

// One episode with the scripting API; `from` is how the page names the package.
const apiPage = (from) => `
import { init, Episode, Rollout } from "${from}";
try {
  await init();
  const ep = Episode.sample(3, "setup_table", 2);
  const r = new Rollout(ep, { helper: "nopa", seed: 2 });
  r.run();
  window.nopaResult = { success: r.success(), length: r.length(), hash: r.trajectoryHash() };
  [r, ep].forEach((x) => x.free());
} catch (e) {
  window.nopaResult = { pageError: String(e?.stack ?? e) };
}`;

/**
 * The policy www/package/README.md gives for the plugin: nothing but these sources. The
 * CSP pages carry it in a <meta> tag, and their server sends it with every file too, so the
 * worker (whose policy is its own script's response's, never the page's tag) has it as well.
 */
const POLICY = "default-src 'none'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self'; style-src 'self'; connect-src 'self'";

// One plugin trial, simulated (data-only); jsPsych comes from `jspsychImport` or the global.
const pluginPage = (plugin, jspsychImport) => `
${jspsychImport}
import jsPsychOwah from "${plugin}";
try {
  const jsPsych = initJsPsych({ display_element: document.getElementById("jspsych") });
  await jsPsych.simulate([{ type: jsPsychOwah, apartment: 3, task: "setup_table", seed: 2, helper: "nopa" }], "data-only");
  window.nopaResult = jsPsych.data.get().values()[0] ?? { pageError: "no data" };
} catch (e) {
  window.nopaResult = { pageError: String(e?.stack ?? e) };
}`;

// One plugin trial simulated on screen (the stylesheet, the plan, the menus clicked), every
// violation of the page's policy kept.
const cspPage = (plugin, jspsychImport) => `
${jspsychImport}
import jsPsychOwah from "${plugin}";
const violations = [];
document.addEventListener("securitypolicyviolation", (e) => violations.push(\`\${e.effectiveDirective} \${e.blockedURI}\`));
try {
  const jsPsych = initJsPsych({ display_element: document.getElementById("jspsych") });
  await jsPsych.simulate([{ type: jsPsychOwah, apartment: 3, task: "setup_table", seed: 2, helper: "nopa", max_steps: 6 }], "visual");
  window.nopaResult = { ...jsPsych.data.get().values()[0], violations };
} catch (e) {
  window.nopaResult = { pageError: String(e?.stack ?? e), violations };
}`;

const html = (body, head = "") => `<!doctype html><html lang="en"><head><meta charset="utf-8">${head}<title>nopa-owah</title></head><body>${body}</body></html>\n`;
const cspMeta = `<meta http-equiv="Content-Security-Policy" content="${POLICY}">`;
const moduleTag = (src) => `<script type="module" src="${src}"></script>`;

before(async () => {
  if (!existsSync(path.join(NPM, "package.json")) || !existsSync(path.join(NPM, "api.js"))) {
    throw new Error("npm/ is not built: run `npm run build` first (or `node scripts/pack.mjs`)");
  }
  tmp = await mkdtemp(path.join(tmpdir(), "nopa-tarball-"));
  tgz = tarball(tmp);
  files = sh("tar", ["-tzf", tgz], tmp).split("\n").filter(Boolean);
  app = path.join(tmp, "app");
  out = path.join(tmp, "vite-out");
  await mkdir(app);
  await writeFile(path.join(app, "package.json"), JSON.stringify({ name: "scratch", private: true, type: "module" }) + "\n");
  sh("npm", ["install", "--offline", "--no-audit", "--no-fund", "--ignore-scripts", tgz], app);
  // jsPsych (an optional peer) from the repository's node_modules, linked after the install
  // so npm neither prunes it nor installs its dependencies; Vite and tsc follow the link to
  // the real folder, whose dependencies resolve from the repository's node_modules.
  symlinkSync(path.join(ROOT, "node_modules", "jspsych"), path.join(app, "node_modules", "jspsych"), "dir");

  // The pages: Vite builds index.html (and jspsych.html); the others are served as they are.
  await writeFile(path.join(app, "index.html"), html(moduleTag("./main.js")));
  await writeFile(path.join(app, "main.js"), apiPage("nopa-owah"));
  await writeFile(path.join(app, "plain.html"), html(`<script type="module">${apiPage("./node_modules/nopa-owah/api.js")}</script>`));
  await writeFile(path.join(app, "jspsych.html"), html(`<div id="jspsych"></div>${moduleTag("./jspsych-main.js")}`));
  await writeFile(path.join(app, "jspsych-main.js"), pluginPage("nopa-owah/jspsych", 'import { initJsPsych } from "jspsych";'));
  await writeFile(
    path.join(app, "jspsych-plain.html"),
    html(`<div id="jspsych"></div><script src="node_modules/jspsych/dist/index.browser.min.js"></script><script type="module">${pluginPage("./node_modules/nopa-owah/jspsych.js", "")}</script>`),
  );
  // Under the policy: scripts from files only (no inline script), bundled or not.
  await writeFile(path.join(app, "jspsych-csp.html"), html(`<div id="jspsych"></div>${moduleTag("./jspsych-csp-main.js")}`, cspMeta));
  await writeFile(path.join(app, "jspsych-csp-main.js"), cspPage("nopa-owah/jspsych", 'import { initJsPsych } from "jspsych";'));
  await writeFile(
    path.join(app, "jspsych-csp-plain.html"),
    html(`<div id="jspsych"></div><script src="node_modules/jspsych/dist/index.browser.min.js"></script>${moduleTag("./jspsych-csp-plain.js")}`, cspMeta),
  );
  await writeFile(path.join(app, "jspsych-csp-plain.js"), cspPage("./node_modules/nopa-owah/jspsych.js", ""));

  browser = await launch();
  appServer = await serveDist({ root: app });
});

// One Vite build for the bundled cases, on first use (so a failing build fails those cases
// only). No alias and no config: "nopa-owah" must resolve from app/node_modules through the
// manifest's "exports". Every warning it prints is kept (`viteWarnings`).
let vite;
const viteWarnings = [];
function viteServer() {
  vite ??= (async () => {
    const { build, createLogger } = await import("vite");
    const logger = createLogger("warn");
    for (const k of ["warn", "warnOnce"]) {
      const print = logger[k].bind(logger);
      logger[k] = (msg, options) => {
        viteWarnings.push(msg.trim());
        print(msg, options);
      };
    }
    const input = { index: path.join(app, "index.html"), jspsych: path.join(app, "jspsych.html"), "jspsych-csp": path.join(app, "jspsych-csp.html") };
    await build({
      root: app,
      configFile: false,
      customLogger: logger,
      build: { outDir: out, emptyOutDir: true, rollupOptions: { input, onwarn: (w) => viteWarnings.push(w.message) } },
    });
    return (outServer = await serveDist({ root: out }));
  })();
  return vite;
}

/** `root` served with {@link POLICY} on every file (as a server that sends the policy would), never cached. */
async function cspServer(root) {
  const server = await serveDist({
    root,
    handle: (_req, res) => {
      res.setHeader("Content-Security-Policy", POLICY);
      res.setHeader("Cache-Control", "no-store");
      return false;
    },
  });
  (cspServers ??= []).push(server);
  return server;
}

after(async () => {
  await browser?.close();
  await appServer?.close();
  await outServer?.close();
  for (const s of cspServers ?? []) await s.close();
  if (tmp) await rm(tmp, { recursive: true, force: true });
});

/** Opens `url`, waits for the page's `window.nopaResult`, asserts the page is clean. A page
 * error or a failed request (e.g. a module that fails to load, so the script never sets a
 * result) fails at once. */
async function result(url) {
  const page = await newPage(browser);
  try {
    await page.goto(url);
    let failed;
    const error = new Promise((_, rej) => (failed = rej));
    page.on("pageerror", (e) => failed(e));
    page.on("requestfailed", (r) => failed(new Error(`${r.url()}: ${r.failure()?.errorText}`)));
    await Promise.race([page.waitForFunction(() => window.nopaResult !== undefined, null, { timeout: WAIT }), error]);
    const r = await page.evaluate(() => window.nopaResult);
    assert.equal(r.pageError, undefined, `${url} failed: ${r.pageError}`);
    assertClean(page);
    return r;
  } finally {
    await page.close();
  }
}

test("the tarball holds exactly the package's files", () => {
  const bytes = statSync(tgz).size;
  console.log(`tarball: ${path.basename(tgz)} ${bytes} bytes, ${files.length} files`);
  assert.ok(files.every((f) => f.startsWith("package/")), `entries outside package/: ${files.filter((f) => !f.startsWith("package/"))}`);
  const rel = files.map((f) => f.slice("package/".length));
  const top = [...new Set(rel.map((f) => f.split("/")[0]))].sort();
  const expectTop = ["README.md", "api.js", "package.json", "pkg", "types", "jspsych.css", "jspsych.js"].sort();
  assert.deepEqual(top, expectTop, "top-level entries");
  const pkg = rel.filter((f) => f.startsWith("pkg/")).sort();
  assert.deepEqual(pkg, ["pkg/nopa.d.ts", "pkg/nopa.js", "pkg/nopa_bg.wasm", "pkg/worker.js"].sort(), "pkg/");
  const stray = rel.filter((f) => f.startsWith("types/") && !f.endsWith(".d.ts"));
  assert.deepEqual(stray, [], "types/ holds only declarations");
  assert.deepEqual(rel.filter((f) => f.endsWith(".map")), [], "no source maps");
  // The manifest as installed: the paths importable by name, no dependencies (the offline
  // install above relies on it), jsPsych an optional peer.
  const manifest = JSON.parse(readFileSync(path.join(app, "node_modules", "nopa-owah", "package.json"), "utf8"));
  assert.deepEqual(Object.keys(manifest.exports).sort(), [".", "./jspsych", "./jspsych.css", "./package.json", "./pkg/nopa_bg.wasm", "./pkg/worker.js"]);
  assert.equal(manifest.dependencies, undefined, "no dependencies");
  assert.deepEqual(manifest.peerDependenciesMeta, { jspsych: { optional: true } });
  // Every "exports" target is in the tarball.
  const targets = Object.values(manifest.exports).flatMap((v) => (typeof v === "string" ? [v] : Object.values(v)));
  for (const t of targets.map((t) => t.replace(/^\.\//, ""))) {
    assert.ok(rel.includes(t), `exports target ./${t} is not in the tarball`);
  }
  assert.ok(bytes < 4 * 1024 * 1024, `tarball ${bytes} bytes: something big got in`);
});

let viteHash;

test("installed, the API works bundled by Vite through the package's exports", { timeout: 5 * 60_000 }, async () => {
  const r = await result((await viteServer()).url);
  assert.equal(r.success, true, JSON.stringify(r));
  assert.ok(r.length > 0 && r.length < 250, `length ${r.length}`);
  assert.match(r.hash, HEX16);
  viteHash = r;
});

test("installed, the API works unbundled from node_modules/ with the same trajectory", { timeout: 5 * 60_000 }, async () => {
  const r = await result(new URL("plain.html", appServer.url).href);
  assert.equal(r.success, true, JSON.stringify(r));
  assert.match(r.hash, HEX16);
  assert.ok(viteHash, "the Vite case did not run");
  assert.deepEqual(r, viteHash, "same episode, helper and seed, bundled or not: same trajectory");
});

/** tsc --noEmit on app/FILE with moduleResolution "bundler", as a Vite + TypeScript project has it. */
async function typecheck(file, source) {
  await writeFile(path.join(app, file), source);
  const config = `tsconfig.${path.basename(file, ".ts")}.json`;
  const compilerOptions = { target: "ES2022", module: "ESNext", moduleResolution: "bundler", lib: ["ES2022", "DOM"], strict: true, noEmit: true, types: [], skipLibCheck: false };
  await writeFile(path.join(app, config), JSON.stringify({ compilerOptions, files: [file] }));
  const r = spawnSync(path.join(ROOT, "node_modules", ".bin", "tsc"), ["-p", config], { cwd: app, encoding: "utf8" });
  assert.equal(r.status, 0, `tsc -p ${config}:\n${r.stdout}${r.stderr}${r.error?.message ?? ""}`);
}

test("the API's types resolve from the installed package", { timeout: 2 * 60_000 }, async () => {
  await typecheck(
    "check-api.ts",
    `import { init, Episode, Rollout, type End } from "nopa-owah";
await init();
const r = new Rollout(Episode.sample(3, "setup_table", 2), { helper: "nopa", seed: 2 });
const steps: number = r.run();
const end: End | null = r.end();
// @ts-expect-error not a task: the declarations are real types, not \`any\`
Episode.sample(3, "set_table", 2);
console.log(steps, end);
`,
  );
});

test("the plugin's types resolve from the installed package", { timeout: 2 * 60_000 }, async () => {
  await typecheck(
    "check-jspsych.ts",
    `import { initJsPsych } from "jspsych";
import jsPsychOwah from "nopa-owah/jspsych";
const jsPsych = initJsPsych();
await jsPsych.run([{ type: jsPsychOwah, apartment: 3, task: "setup_table", seed: 1, helper: "nopa" }]);
const name: string = jsPsychOwah.info.name;
// @ts-expect-error the plugin's info is typed, not \`any\`
const wrong: number = jsPsychOwah.info.name;
console.log(name, wrong);
`,
  );
});

/** What a data-only trial must have stored. */
function checkTrial(d) {
  assert.equal(typeof d.success, "boolean", JSON.stringify(d).slice(0, 500));
  assert.match(d.hash, HEX16);
  assert.equal(d.helper, "nopa");
  assert.equal(d.condition, "nopa", "condition defaults to the helper key");
  assert.equal(d.max_steps, 250);
  assert.ok(Array.isArray(d.steps) && d.steps.length > 0, "steps is a non-empty array");
  d.steps.forEach((s, i) => {
    assert.equal(s.step, i + 1, `steps[${i}].step`);
    assert.match(s.hash, HEX16, `steps[${i}].hash`);
  });
  assert.equal(JSON.parse(d.recording).format, "nopa-recording/1");
}

let pluginVite;

test("installed, the jsPsych plugin runs a trial bundled by Vite", { timeout: 5 * 60_000 }, async () => {
  pluginVite = await result(new URL("jspsych.html", (await viteServer()).url).href);
  checkTrial(pluginVite);
});

test("installed, the jsPsych plugin runs a trial unbundled, next to jsPsych's browser build", { timeout: 5 * 60_000 }, async () => {
  const d = await result(new URL("jspsych-plain.html", appServer.url).href);
  checkTrial(d);
  assert.ok(pluginVite, "the Vite case did not run");
  for (const k of ["success", "length", "hash"]) assert.equal(d[k], pluginVite[k], `${k}: same trial, bundled or not`);
});

test("every file URL the shipped scripts make names a file of the package", () => {
  // A bundler resolves each `new URL("…", import.meta.url)` against the script it is in and
  // warns about (or fails on) one that names no file: a default URL copied into a bundle
  // from a module that lives elsewhere (the glue's "nopa_bg.wasm" in jspsych.js, say) would.
  const rel = new Set(files.map((f) => f.slice("package/".length)));
  const made = [];
  for (const script of [...rel].filter((f) => f.endsWith(".js"))) {
    const code = readFileSync(path.join(app, "node_modules", "nopa-owah", script), "utf8");
    for (const m of code.matchAll(/new URL\(\s*(["'`])([^"'`]+)\1\s*,\s*import\.meta\.url\s*\)/g)) {
      made.push(`${script} -> ${path.posix.join(path.posix.dirname(script), m[2])}`);
    }
  }
  const missing = made.filter((m) => !rel.has(m.split(" -> ")[1]));
  assert.deepEqual(missing, [], "URLs naming no file of the package");
  assert.deepEqual(made.filter((m) => m.startsWith("jspsych.js")).sort(), ["jspsych.js -> jspsych.css", "jspsych.js -> pkg/worker.js"]);
});

test("a Vite build of a host app using the plugin prints no warning", { timeout: 5 * 60_000 }, async () => {
  await viteServer();
  assert.deepEqual(viteWarnings, [], "Vite's warnings");
});

/** What the CSP page must have got: the trial on screen, with no part of it refused. */
function checkCspTrial(r) {
  assert.deepEqual(r.violations, [], "nothing the policy refuses");
  assert.equal(r.error, null);
  assert.equal(r.length, 6, "the trial played to its step limit");
  assert.deepEqual(r.steps.map((s) => s.step), [1, 2, 3, 4, 5, 6]);
  assert.match(r.hash, HEX16);
}

test(`installed and bundled by Vite, the plugin runs on screen under the policy ${POLICY}`, { timeout: 5 * 60_000 }, async () => {
  await viteServer();
  const server = await cspServer(out);
  checkCspTrial(await result(new URL("jspsych-csp.html", server.url).href));
});

test("installed, the plugin runs on screen unbundled under the same policy", { timeout: 5 * 60_000 }, async () => {
  const server = await cspServer(app);
  checkCspTrial(await result(new URL("jspsych-csp-plain.html", server.url).href));
});
