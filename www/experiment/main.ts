// The participant's page of a study (/experiment/?protocol=NAME): consent → instructions →
// practice → trials, each followed by questions → debrief, as the protocol file says
// (validated in the worker by the Rust code of `owah protocol check`). The floor plan,
// menus and side panel are the demo's modules; the partner is never named by its method
// and no belief is shown. Every step is stored in IndexedDB (db.ts) before the next
// input is accepted; a reload replays the trial from those rows in the worker, checking
// every state hash, and goes on at the same step. The helper thinks in the worker.
//
// This entry only says where the page's files are (its bundle stays next to them); the
// page itself is a StudyPage (page.ts).
import { message } from "../core/text";
import { registerOffline } from "../offline/register";
import { NopaWorker } from "../worker/client";
import { StudyPage } from "./page";
import { fail } from "./screens";

const page = new StudyPage(NopaWorker.start(new URL("./worker.js", import.meta.url)), new URL("./", import.meta.url));
registerOffline(new URL("./sw.js", import.meta.url));
void page.start().catch((e: unknown) => fail(page.state, message(e)));
