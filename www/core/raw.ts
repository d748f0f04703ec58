/**
 * The wasm-bindgen glue (`pkg/nopa.js`, made from `src/wasm/`): the one module of www/ that
 * imports it, as rapier.js keeps its `Raw*` classes behind one module. The rest of `core/`
 * gives its plain JSON values their TypeScript types (`types.ts`); nothing above `core/`
 * imports this file.
 *
 * @module
 */
import init from "../../pkg/nopa.js";
import { asError } from "./call";

export * from "../../pkg/nopa.js";

let ready: Promise<void> | null = null;

/**
 * Loads and instantiates the wasm module; call (and await) once before anything else.
 * Later calls return the same promise; a failed load may be tried again.
 *
 * @param wasm where `nopa_bg.wasm` is (its URL, a `Response` or the bytes), as the entry module
 *   says: this module may be bundled into a chunk elsewhere. Default: next to the glue.
 */
export function initNopa(wasm?: string | URL | Request | Response | BufferSource | WebAssembly.Module): Promise<void> {
  ready ??= init(wasm === undefined ? undefined : { module_or_path: wasm }).then(
    () => undefined,
    (e: unknown) => {
      ready = null;
      throw asError(e);
    },
  );
  return ready;
}
