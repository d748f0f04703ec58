/**
 * What a study's link says: which protocol, which participant (as the recruiting platform
 * names them), which participant number. Pure functions of the link; a value that cannot
 * be used is an error naming it, never replaced by another.
 *
 * @module
 */

/** The link parameters a participant id may come in, first match wins (Prolific, generic, MTurk). */
export const ID_PARAMS = ["PROLIFIC_PID", "pid", "participant", "workerId"] as const;

/**
 * The protocol file of `protocol=V`: a name (a file in experiment/protocols/, next to the
 * study's page `base`) or a .json path on the page's own origin.
 */
export function protocolUrl(v: string | null, base: URL, page: URL): URL {
  if (!v) throw new Error("the link has no protocol: add ?protocol=NAME (a file in experiment/protocols/)");
  if (/^[A-Za-z0-9_-]{1,64}$/.test(v)) return new URL(`experiment/protocols/${v}.json`, base);
  const u = new URL(v, page);
  if (u.origin !== page.origin || !u.pathname.endsWith(".json")) {
    throw new Error(`protocol=${v}: use a protocol name, or a .json file on this server`);
  }
  return u;
}

/** The participant id from the link, as given, or `null`. */
export function idFromUrl(q: URLSearchParams): string | null {
  for (const k of ID_PARAMS) {
    const v = q.get(k);
    if (v !== null) return v;
  }
  return null;
}

/**
 * The participant number of `n=` (which assigns the sequence directly), `undefined` when
 * the link has none.
 */
export function participantNumber(raw: string | null): number | undefined {
  if (raw === null) return undefined;
  if (!/^\d{1,10}$/.test(raw)) throw new Error(`n=${raw}: the participant number must be a whole number ≥ 0`);
  return Number(raw);
}

/** A participant id for a link that gives none: "g-" and 16 hex digits from `random` (8 bytes). */
export function generatedId(random: Uint8Array): string {
  return "g-" + Array.from(random, (x) => x.toString(16).padStart(2, "0")).join("");
}
