/**
 * How every facade function calls the raw wasm layer: whatever it throws (a string, a
 * `JsError`) comes out as an `Error` with a readable message.
 *
 * @module
 */

/** Turns anything thrown by the raw layer into an `Error` with a readable message. */
export function asError(e: unknown): Error {
  if (e instanceof Error) return e;
  return new Error(typeof e === "string" ? e : String(e));
}

export function call<T>(f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw asError(e);
  }
}

