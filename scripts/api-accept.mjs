#!/usr/bin/env node
// npm run api:accept: takes the public API as the last build made it. Copies each fresh API
// report (target/api-report/, written by scripts/pack.mjs) over the committed one in
// www/package/api/, so the change of the npm package's surface shows in review.
import { copyFileSync, existsSync, mkdirSync } from "node:fs";
import path from "node:path";
import { API_REPORTS, API_REPORTS_NEW, ENTRY_POINTS } from "./pack.mjs";

mkdirSync(API_REPORTS, { recursive: true });
for (const e of ENTRY_POINTS) {
  const fresh = path.join(API_REPORTS_NEW, e.report);
  if (!existsSync(fresh)) {
    console.error(`api:accept: ${path.relative(process.cwd(), fresh)} missing: run \`npm run build\` first`);
    process.exit(1);
  }
  copyFileSync(fresh, path.join(API_REPORTS, e.report));
  console.log(`api:accept: www/package/api/${e.report} updated`);
}
