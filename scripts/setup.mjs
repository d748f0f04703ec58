#!/usr/bin/env node
// Idempotent machine/project set-up for nopa. Node built-ins only: node_modules may not exist yet.
//
//   node scripts/setup.mjs            # Rust wasm target, wasm-bindgen CLI, npm deps
//   node scripts/setup.mjs --browser  # ... plus Debian chromium + chromium-driver (for tests)
//
// Also imported by build.mjs / test.mjs / start.mjs (setup(), run(), ROOT, ...).
import { spawnSync } from "node:child_process";
import { existsSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { homedir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
export const WASM_TARGET = "wasm32-unknown-unknown";
const NPM_STAMP = path.join(ROOT, "node_modules", ".nopa-npm-ci-stamp");

// ~/.cargo/bin (or $CARGO_HOME/bin) first on PATH, for this process and every child it spawns.
export const CARGO_BIN = path.join(process.env.CARGO_HOME || path.join(homedir(), ".cargo"), "bin");
{
  const parts = (process.env.PATH || "").split(path.delimiter).filter((p) => p && p !== CARGO_BIN);
  process.env.PATH = [CARGO_BIN, ...parts].join(path.delimiter);
}

/** Run a command with inherited stdio (output streams to the terminal). Throws on failure. */
export function run(cmd, args = [], opts = {}) {
  const res = spawnSync(cmd, args, { cwd: ROOT, stdio: "inherit", env: process.env, ...opts });
  if (res.error) throw new Error(`${cmd}: ${res.error.message}`);
  if (res.status !== 0) {
    throw new Error(`${[cmd, ...args].join(" ")} failed (${res.signal ? "signal " + res.signal : "exit " + res.status})`);
  }
  return res;
}

/** Run a command and capture stdout; returns null if it cannot be run or fails. */
export function capture(cmd, args = [], opts = {}) {
  const res = spawnSync(cmd, args, { cwd: ROOT, encoding: "utf8", env: process.env, ...opts });
  if (res.error || res.status !== 0) return null;
  return res.stdout.trim();
}

function log(msg) {
  console.log(`setup: ${msg}`);
}

/** Modification time in ms, or -Infinity when the file is missing. */
export function mtime(p) {
  try {
    return statSync(p).mtimeMs;
  } catch {
    return -Infinity;
  }
}

/** Version of the `wasm-bindgen` crate resolved in Cargo.lock. */
export function lockedWasmBindgenVersion() {
  const lock = path.join(ROOT, "Cargo.lock");
  if (!existsSync(lock)) {
    log("Cargo.lock missing: cargo generate-lockfile");
    run("cargo", ["generate-lockfile"]);
  }
  const text = readFileSync(lock, "utf8");
  const m = /\[\[package\]\]\s*\nname = "wasm-bindgen"\s*\nversion = "([^"]+)"/.exec(text);
  if (!m) throw new Error('no "wasm-bindgen" package in Cargo.lock');
  return m[1];
}

function ensureRustTarget() {
  const installed = capture("rustup", ["target", "list", "--installed"]);
  if (installed === null) {
    // No rustup: accept a toolchain that already has the target's std, otherwise give up clearly.
    const libdir = capture("rustc", ["--print", "target-libdir", "--target", WASM_TARGET]);
    if (libdir && existsSync(libdir)) return log(`${WASM_TARGET} ok (no rustup)`);
    throw new Error("rustup not found (install Rust with rustup first)");
  }
  if (installed.split(/\s+/).includes(WASM_TARGET)) return log(`${WASM_TARGET} ok`);
  log(`rustup target add ${WASM_TARGET}`);
  run("rustup", ["target", "add", WASM_TARGET]);
  log(`${WASM_TARGET} installed`);
}

function ensureWasmBindgen() {
  const want = lockedWasmBindgenVersion();
  const have = capture("wasm-bindgen", ["--version"]);
  const runner = capture("wasm-bindgen-test-runner", ["--version"]);
  if (have === `wasm-bindgen ${want}` && runner === `wasm-bindgen-test-runner ${want}`) {
    return log(`wasm-bindgen ${want} ok`);
  }
  log(`wasm-bindgen ${want} needed (found: ${have || "none"}); cargo install wasm-bindgen-cli (~200 s)`);
  // No --locked: the registry index here lacks a crate version pinned in the CLI's lockfile.
  // --force: replace a different version or binaries not installed by cargo.
  run("cargo", ["install", "wasm-bindgen-cli", "--version", want, "--force"]);
  const now = capture("wasm-bindgen", ["--version"]);
  if (now !== `wasm-bindgen ${want}`) {
    throw new Error(`after install, wasm-bindgen --version says "${now}" (is ${CARGO_BIN} shadowed?)`);
  }
  log(`wasm-bindgen ${want} installed`);
}

function ensureNodeModules() {
  const lock = path.join(ROOT, "package-lock.json");
  const nm = path.join(ROOT, "node_modules");
  if (!existsSync(lock)) {
    log("package-lock.json missing: npm install");
    run("npm", ["install", "--no-fund", "--no-audit"]);
  } else if (!existsSync(nm) || mtime(NPM_STAMP) < mtime(lock)) {
    log("npm ci");
    run("npm", ["ci", "--no-fund", "--no-audit"]);
  } else {
    return log("node_modules ok");
  }
  writeFileSync(NPM_STAMP, new Date().toISOString() + "\n");
  log("node_modules installed");
}

function ensureBrowser() {
  const need = ["/usr/bin/chromium", "/usr/bin/chromedriver"];
  if (need.every((p) => existsSync(p))) return log("chromium + chromedriver ok");
  log("apt-get install chromium chromium-driver (~40 s)");
  const sudo = typeof process.getuid === "function" && process.getuid() !== 0 ? "sudo " : "";
  run("sh", [
    "-c",
    `${sudo}apt-get update && ${sudo}env DEBIAN_FRONTEND=noninteractive apt-get install -y chromium chromium-driver`,
  ]);
  const missing = need.filter((p) => !existsSync(p));
  if (missing.length) throw new Error(`still missing after apt-get: ${missing.join(", ")}`);
  log("chromium + chromedriver installed");
}

/**
 * Install whatever is missing. Fast (~1 s) when everything is present.
 * @param {{browser?: boolean}} [opts] browser: also ensure Debian chromium + chromedriver.
 */
export async function setup({ browser = false } = {}) {
  ensureRustTarget();
  ensureWasmBindgen();
  ensureNodeModules();
  if (browser) ensureBrowser();
}

export function isMain(metaUrl) {
  return !!process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(metaUrl);
}

if (isMain(import.meta.url)) {
  setup({ browser: process.argv.includes("--browser") }).catch((e) => {
    console.error(`setup: FAILED: ${e.message}`);
    process.exit(1);
  });
}
