/**
 * The module Web Worker that owns the wasm game: the page's main thread never plans. It
 * loads the wasm module, posts a {@link Hello}, then answers each {@link Request} with one
 * {@link Response}, one message at a time, in order (see `messages.ts`), by the tables of
 * `ops.ts` (`dispatch.ts`: one dispatcher, no operation written here). Started by `client.ts` with
 * `new Worker(new URL("./worker.js", import.meta.url), { type: "module" })`.
 *
 * @module
 */
import { initNopa } from "../core/raw";
import { message } from "../core/text";
import { Dispatcher } from "./dispatch";
import { SEATS, STATIC, inWorker } from "./ops";
import type { Hello, Request, Response } from "./messages";

const scope = self as unknown as DedicatedWorkerGlobalScope;

const dispatcher = new Dispatcher(SEATS, STATIC);

/** Set if the wasm module failed to load: every request fails with it. */
let unloaded: string | null = null;

function handle(req: Request): Response {
  if (unloaded !== null) return { id: req.id, ok: false, error: `nopa did not load: ${unloaded}` };
  try {
    return dispatcher.answer(req);
  } catch (e) {
    return { id: req.id, ok: false, error: message(e) };
  }
}

// Requests that arrive while the wasm module loads wait here, in order.
const early: Request[] = [];
let loaded = false;

scope.addEventListener("message", (e: MessageEvent<Request>) => {
  if (!loaded) early.push(e.data);
  else scope.postMessage(handle(e.data));
});

// Next to this script (the page's worker.js, or npm/pkg/worker.js beside the glue).
initNopa(new URL("./nopa_bg.wasm", import.meta.url)).then(
  () => {
    loaded = true;
    const hello: Hello = { ready: true, inWorker: inWorker() };
    scope.postMessage(hello);
    for (const r of early.splice(0)) scope.postMessage(handle(r));
  },
  (e: unknown) => {
    const hello: Hello = { ready: false, error: message(e) };
    scope.postMessage(hello);
    // Nothing can be answered properly: fail whatever is waiting and whatever comes.
    unloaded = hello.error;
    loaded = true;
    for (const r of early.splice(0)) scope.postMessage(handle(r));
  },
);
