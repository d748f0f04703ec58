// The nopa demo page's entry: pick an episode (kept in the URL so a link reproduces it),
// click things on the floor plan to choose what "You" do, or switch to Watch mode and let
// the built-in planner play; or take the helper's seat. The page object (page.ts) holds
// the controller of the visitor's seat; the game lives in a Web Worker next to this bundle.
import { registerOffline } from "../offline/register";
import { message } from "../core/text";
import { demoElements } from "./elements";
import { DemoPage } from "./page";

// Found from this module: the bundle's own folder (shared chunks live elsewhere).
const page = new DemoPage(demoElements(), new URL("./worker.js", import.meta.url));
registerOffline(new URL("./sw.js", import.meta.url));
page.run().catch((e: unknown) => {
  page.status(`Could not load nopa: ${message(e)}`);
  console.error(e);
});
