/**
 * A study session's id: random per start of the study in a browser, in every row and its key
 * (`src/study/rows.rs`: `is_session_id`), so two browsers of one participant never share a row.
 *
 * @module
 */

/** A session id: 16 letters and digits from `random` (12 bytes), as `is_session_id` in Rust accepts. */
export function newSessionId(random: Uint8Array): string {
  const abc = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  let bits = 0n;
  for (const b of random) bits = (bits << 8n) | BigInt(b);
  let s = "";
  for (let i = 0; i < 16; i++) {
    s += abc[Number(bits % 62n)];
    bits /= 62n;
  }
  return s;
}
