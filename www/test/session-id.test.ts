/** Session ids as `is_session_id` in src/study/rows.rs accepts them. */
import { expect, test } from "vitest";
import { newSessionId } from "../trial/session-id";

test("session ids are 16 letters and digits, different bytes different ids", () => {
  const zero = newSessionId(new Uint8Array(12));
  expect(zero).toBe("0".repeat(16));
  const a = newSessionId(Uint8Array.from({ length: 12 }, (_, i) => i * 21 + 1));
  const b = newSessionId(Uint8Array.from({ length: 12 }, (_, i) => i * 21 + 2));
  expect(a).toMatch(/^[0-9A-Za-z]{16}$/);
  expect(a).not.toBe(b);
  // 0xff × 12 = 2^96 − 1; 62^16 > 2^95, so the top bits still change the id.
  expect(newSessionId(new Uint8Array(12).fill(255))).not.toBe(newSessionId(Uint8Array.from({ length: 12 }, (_, i) => (i === 0 ? 127 : 255))));
});
