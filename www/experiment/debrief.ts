/**
 * The debrief: its text, what is still being saved where (the completion link only once
 * every row is at every sink), the downloads of the participant's rows, the session marked
 * complete where its row was counted, and inside JATOS every row submitted as the result.
 *
 * @module
 */
import { byId } from "../core/dom";
import { message } from "../core/text";
import { markComplete } from "./balance";
import type { StudyPage } from "./page";
import { show } from "./screens";
import { download, jatos, rowsJson } from "./sinks";
import { balanceDeps } from "./study";

/** Shows the debrief and hands the rows to the sinks that take them at the end. */
export async function debrief(page: StudyPage): Promise<void> {
  const { state, nw } = page;
  const s = page.study;
  page.progressLine.textContent = "Done";
  byId("debrief-text").innerHTML = s.checked.debrief_html;
  const link = byId<HTMLAnchorElement>("complete");
  if (s.checked.protocol.completion) link.textContent = s.checked.protocol.completion.label;
  const j = jatos();
  state.jatosPending = j !== null;
  show(state, "s-debrief");
  page.saving.render();
  const who = { study: s.progress.study, participant: s.progress.participant, session: s.progress.session ?? "" };
  // The row stays held for this session after the cut-off (the counts only: the data are the sinks').
  if (s.progress.assignedBy) {
    void markComplete(s.checked.protocol, s.progress.assignedBy, who, balanceDeps(nw, s.text, s.inJatos)).catch((e: unknown) => console.warn(`nopa: the assignment count could not be marked complete: ${message(e)}`));
  }
  const pr = s.progress;
  const name = `${pr.study}_${pr.participant}`;
  byId("dl-csv").onclick = async () => download(`${name}.csv`, await nw.rowsCsv(await s.db.rowsOf(pr.study, pr.participant)), "text/csv");
  byId("dl-json").onclick = async () => download(`${name}.json`, rowsJson(await s.db.rowsOf(pr.study, pr.participant)), "application/json");
  if (j) {
    await j.submitResultData(rowsJson(await s.db.rowsOf(pr.study, pr.participant)));
    state.jatosPending = false;
    page.saving.render();
  }
}
