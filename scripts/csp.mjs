// The study page's Content-Security-Policy at build time: `connect-src` allows the page's
// own origin plus every collector origin the shipped protocols name (absolute POST sink
// and assign URLs) and those of the one setting NOPA_CONNECT_SRC (space-separated
// origins, for protocols added to dist/ after the build). The page and
// `owah protocol check --site dist` read the result back (src/study/csp.rs).

/** The absolute http(s) collector origins of a protocol (paths are the page's own). */
export function collectorOrigins(protocol) {
  const urls = [...(protocol.sinks ?? []).filter((s) => s.kind === "post").map((s) => s.url), protocol.assign?.url].filter(Boolean);
  return urls.filter((u) => /^https?:\/\//i.test(u)).map((u) => new URL(u).origin);
}

/** The origins of NOPA_CONNECT_SRC, checked: https://HOST[:PORT], or http:// to this machine. */
export function settingOrigins(value) {
  const out = [];
  for (const v of (value ?? "").split(/\s+/).filter(Boolean)) {
    let u;
    try {
      u = new URL(v);
    } catch {
      throw new Error(`NOPA_CONNECT_SRC: '${v}' is not an origin (write https://collect.example.org)`);
    }
    const local = u.protocol === "http:" && ["127.0.0.1", "localhost"].includes(u.hostname);
    if ((u.protocol !== "https:" && !local) || u.origin !== v.replace(/\/$/, "")) {
      throw new Error(`NOPA_CONNECT_SRC: '${v}' must be an origin, https://HOST[:PORT] (http:// only to 127.0.0.1 or localhost)`);
    }
    out.push(u.origin);
  }
  return out;
}

/** `html` with `origins` added to the connect-src of its CSP meta tag (each once). */
export function withConnectSrc(html, origins) {
  const re = /(<meta http-equiv="Content-Security-Policy" content="[^"]*connect-src 'self')([^";]*)/;
  if (!re.test(html)) throw new Error("the study page has no CSP meta tag with connect-src 'self'");
  return html.replace(re, (_, head, rest) => {
    const have = rest.split(/\s+/).filter(Boolean);
    return head + [...new Set([...have, ...origins])].map((o) => " " + o).join("");
  });
}
