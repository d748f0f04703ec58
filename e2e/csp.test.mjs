// The study page's connect-src at build time (scripts/csp.mjs) and its check by
// `owah protocol check --site dist`: the built page allows its own origin and the shipped
// protocols' collectors; a protocol whose collector it would block fails the check, named.
// Needs a build (npm run build) and target/debug/owah (cargo test builds it).
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { collectorOrigins, settingOrigins, withConnectSrc } from "../scripts/csp.mjs";

const ROOT = new URL("..", import.meta.url).pathname;
const owah = path.join(ROOT, "target/debug/owah");
const DIST = path.join(ROOT, "dist");
const PAGE = `<meta http-equiv="Content-Security-Policy" content="default-src 'self'; connect-src 'self'; img-src 'self' data:">`;

test("connect-src gains each collector origin once; the setting takes origins only", () => {
  assert.equal(
    withConnectSrc(PAGE, ["https://c.org", "https://c.org", "http://127.0.0.1:9000"]),
    `<meta http-equiv="Content-Security-Policy" content="default-src 'self'; connect-src 'self' https://c.org http://127.0.0.1:9000; img-src 'self' data:">`,
  );
  assert.deepEqual(collectorOrigins({ sinks: [{ kind: "post", url: "/collect" }, { kind: "post", url: "https://c.org:443/rows" }, { kind: "jatos" }], assign: { url: "https://a.org/assign" } }), ["https://c.org", "https://a.org"]);
  assert.deepEqual(settingOrigins(" https://c.org  http://localhost:8090 "), ["https://c.org", "http://localhost:8090"]);
  assert.deepEqual(settingOrigins(undefined), []);
  for (const bad of ["c.org", "http://c.org", "https://c.org/rows", "javascript:1"]) assert.throws(() => settingOrigins(bad), /NOPA_CONNECT_SRC/, bad);
  assert.throws(() => withConnectSrc("<head></head>", []), /no CSP meta tag/);
});

test("owah protocol check --site dist passes the shipped protocols and names a collector the built page would block", async () => {
  const html = await readFile(new URL("../dist/experiment/index.html", import.meta.url), "utf8");
  assert.match(html, /connect-src 'self'[;"]/, "the shipped protocols name no other origin");
  for (const f of ["paper", "pilot"]) {
    const out = execFileSync(owah, ["protocol", "check", path.join(ROOT, `examples/protocols/${f}.json`), "--site", DIST], { encoding: "utf8" });
    assert.match(out, /may reach every collector/);
    assert.match(out, /balances only in expectation/);
  }
  const dir = await mkdtemp(path.join(tmpdir(), "nopa-csp-"));
  try {
    const p = JSON.parse(await readFile(path.join(ROOT, "examples/protocols/pilot.json"), "utf8"));
    p.sinks = [{ kind: "download" }, { kind: "post", url: "https://collect.lab.example/rows" }];
    await writeFile(path.join(dir, "p.json"), JSON.stringify(p));
    const r = spawnSync(owah, ["protocol", "check", path.join(dir, "p.json"), "--site", DIST], { encoding: "utf8" });
    assert.equal(r.status, 2, r.stdout + r.stderr);
    assert.match(r.stderr, /sinks\[1\]\.url: https:\/\/collect\.lab\.example is not in the page's connect-src \('self'\)/);
    assert.match(r.stderr, /NOPA_CONNECT_SRC/);
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});
