// What the plugin's browser tests share: a jsPsych page next to the example's vendor/ files
// (jsPsych and its plugins as script tags, the O-WAH plugin imported from npm/), and the
// moves of a person playing a trial on it.
//
//   const { page, close, wasmRequests } = await openPage({ head, body });
//   await accepting(page);        // the trial takes input
//   await playToEnd(page);        // rooms and menu items until the trial is gone
import assert from "node:assert/strict";
import { openDemo, WAIT } from "./harness.mjs";

/** The page: jsPsych + plugins as script tags, the O-WAH plugin imported; `head` and `body` are the host page's own. */
/** The module that loads the plugin, served as a file (a strict CSP allows no inline script). */
const BOOT = `import jsPsychOwah from "../../npm/jspsych.js";
window.jsPsychOwah = jsPsychOwah;
window.pluginReady = true;
`;

export const pageHtml = ({ head = "", body = "", csp = "" } = {}) => `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>jsPsych test</title>
${csp ? `<meta http-equiv="Content-Security-Policy" content="${csp}">` : ""}
<link rel="icon" href="data:,">
<link rel="stylesheet" href="vendor/jspsych.css">
${head}
<script src="vendor/jspsych.js"></script>
<script src="vendor/plugin-instructions.js"></script>
<script src="vendor/plugin-survey-likert.js"></script>
<script type="module" src="test-boot.js"></script></head><body>${body}</body></html>`;

/**
 * Opens the page at /examples/jspsych/test.html (same origin as the package's files).
 * It counts the workers the page starts (`window.workersStarted`) and the requests for a
 * package's `.wasm` file, the workers' included (`wasmRequests`).
 */
export async function openPage(host = {}) {
  const d = await openDemo({ pathname: "/" });
  const wasmRequests = [];
  d.context.on("request", (r) => {
    // The package's wasm only: the demo page opened first may still be fetching its own copy.
    const { pathname } = new URL(r.url());
    if (pathname.startsWith("/npm/") && pathname.endsWith(".wasm")) wasmRequests.push(r.url());
  });
  await d.page.addInitScript(() => {
    const Native = window.Worker;
    window.workersStarted = 0;
    window.Worker = class extends Native {
      constructor(...args) {
        super(...args);
        window.workersStarted += 1;
      }
    };
  });
  await d.page.addInitScript(() => {
    window.cspViolations = [];
    document.addEventListener("securitypolicyviolation", (e) => window.cspViolations.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  await d.page.route("**/examples/jspsych/test.html", (r) => r.fulfill({ status: 200, contentType: "text/html", body: pageHtml(host) }));
  await d.page.route("**/examples/jspsych/test-boot.js", (r) => r.fulfill({ status: 200, contentType: "text/javascript", body: BOOT }));
  if (host.css) await d.page.route("**/examples/jspsych/host.css", (r) => r.fulfill({ status: 200, contentType: "text/css", body: host.css }));
  await d.page.goto(new URL("/examples/jspsych/test.html", d.url).href);
  await d.page.waitForFunction(() => window.pluginReady === true, null, { timeout: WAIT });
  return { ...d, wasmRequests };
}

/** The trial's shadow host (it carries `data-step` and `data-accepting`). */
export const HOST = ".nopa-owah-host";

/** Waits until the O-WAH trial on screen takes input and returns its step. */
export async function accepting(page) {
  await page.waitForSelector(`${HOST}[data-accepting=true]`, { timeout: WAIT });
  return Number(await page.getAttribute(HOST, "data-step"));
}

/**
 * Plays a trial as a person until it is gone from the page: rooms in turn on the plan (so
 * each move walks somewhere new), then the menu's first item. Resolves with the moves made.
 */
export async function playToEnd(page) {
  await accepting(page);
  const host = await page.$(HOST);
  let moves = 0;
  for (;;) {
    const state = await page.waitForFunction((h) => (!h.isConnected ? "ended" : h.dataset.accepting === "true" ? "turn" : null), host, { timeout: WAIT });
    if ((await state.jsonValue()) === "ended") return moves;
    await move(page, host, moves);
    moves += 1;
    assert.ok(moves < 50, "the trial should end within its step limit");
  }
}

/** One move on the trial of `host`: its `n`-th room (in turn), then the menu's first item. */
export async function move(page, host, n) {
  // Playwright's CSS selectors reach into the trial's open shadow root.
  const rooms = await host.$$("#plan [data-kind=room].ent");
  assert.ok(rooms.length >= 2, "the plan shows its rooms");
  await rooms[n % rooms.length].click();
  const item = await host.waitForSelector("#menu:not([hidden]) .menu-item", { timeout: WAIT });
  await item.click();
}

/** The trial's element `sel` inside its shadow root, as a page script reaches it. */
export function inTrial(sel) {
  return `document.querySelector("${HOST}")?.shadowRoot?.querySelector(${JSON.stringify(sel)})`;
}

/** Resolves once every worker of the page has closed (Playwright lists a worker until its close event). */
export async function noWorkers(page, what = "the worker is stopped") {
  const closed = Promise.all(page.workers().map((w) => new Promise((res) => w.once("close", res))));
  await Promise.race([closed, new Promise((res) => setTimeout(res, 30_000))]);
  assert.equal(page.workers().length, 0, what);
}
