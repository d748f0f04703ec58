// The researcher's page (/experiment/data/): what this browser's IndexedDB holds of every
// study (participants, their stage, rows, rows an HTTP sink has not delivered), exported
// as CSV (jsPsych-style columns, made by the Rust code in the worker) or JSON (what
// `owah analyze` reads), and cleared after confirmation.
import { byId } from "../../core/dom";
import type { Row } from "../../core/types";
import { StudyDb } from "../db";
import { download, rowsJson } from "../sinks";
import { message } from "../../core/text";
import { NopaWorker } from "../../worker/client";
import { registerOffline } from "../../offline/register";

declare global {
  interface Window {
    /** True once the table is drawn (for tests). */
    nopaDataReady?: boolean;
  }
}

async function draw(db: StudyDb): Promise<Row[]> {
  const [rows, sessions, outbox] = await Promise.all([db.allRows(), db.sessions(), db.outbox()]);
  const body = byId("sessions").querySelector("tbody")!;
  body.replaceChildren(
    ...sessions.map((s) => {
      const tr = document.createElement("tr");
      const mine = (r: { study: string; participant: string }) => r.study === s.study && r.participant === s.participant;
      const cells = [s.study, s.participant, s.session ?? "(before sessions)", s.assignedBy ? `${s.assignedBy} (row ${s.number})` : "—", s.stage, String(s.trial), String(rows.filter(mine).length), String(outbox.filter((o) => mine(o.row)).length)];
      tr.append(
        ...cells.map((c) => {
          const td = document.createElement("td");
          td.textContent = c;
          return td;
        }),
      );
      return tr;
    }),
  );
  byId("summary").textContent = `${sessions.length} participant${sessions.length === 1 ? "" : "s"}, ${rows.length} rows, ${outbox.length} not yet sent.`;
  // Where a row came from a hash, say plainly what that means for balance (the protocol's own words).
  const notes = [...new Map(sessions.filter((s) => s.assignedBy === "hash" && s.assignmentNote).map((s) => [s.study, `${s.study}: ${s.assignmentNote}`])).values()];
  const box = byId("balance-note");
  box.textContent = notes.join(" ");
  box.hidden = notes.length === 0;
  return rows;
}

async function main(): Promise<void> {
  const db = await StudyDb.open();
  let nw: NopaWorker | null = null;
  const worker = () => (nw ??= NopaWorker.start(new URL("./worker.js", import.meta.url)));
  await draw(db);
  const stamp = () => new Date().toISOString().slice(0, 19).replace(/[:T]/g, "-");
  byId("export-csv").onclick = async () => download(`nopa-study-${stamp()}.csv`, await worker().rowsCsv(await db.allRows()), "text/csv");
  byId("export-json").onclick = async () => download(`nopa-study-${stamp()}.json`, rowsJson(await db.allRows()), "application/json");
  byId("clear").onclick = async () => {
    if (!confirm("Delete every study row, participant and unsent row stored in this browser? Export first: this cannot be undone.")) return;
    await db.clear();
    await draw(db);
  };
  window.nopaDataReady = true;
}

registerOffline(new URL("./sw.js", import.meta.url));
void main().catch((e: unknown) => {
  byId("summary").textContent = `Could not read this browser's study data: ${message(e)}`;
});
