/**
 * After a trial: the questions that follow it (their answers kept as a draft until stored),
 * then the trial's row, made in Rust by the trial's game with the page's times, stored with
 * the progress at the next trial; inside JATOS the trial's rows are appended to the result.
 *
 * @module
 */
import { byId } from "../core/dom";
import { message } from "../core/text";
import type { Answer, Row, TrialPlan } from "../core/types";
import { toScore } from "../trial/guesses";
import type { StudyPage } from "./page";
import { draftKey, fillAnswers, questionField, readAnswers } from "./questions";
import { loadTrial } from "./resume";
import { show } from "./screens";
import { jatos } from "./sinks";

/** Asks the questions that follow trial `t` (each question's `after`, read in Rust); then its row. */
export async function askQuestions(page: StudyPage, t: TrialPlan): Promise<void> {
  const s = page.study;
  const qs = s.checked.protocol.questions.filter((q) => t.questions.includes(q.id));
  if (!qs.length) return finishTrial(page, t, {});
  const form = byId<HTMLFormElement>("q-form");
  form.replaceChildren(...qs.map(questionField));
  // What was answered before a reload or a step back in history is kept as a draft.
  const key = draftKey(s.progress.study, s.progress.participant, s.progress.session ?? "", t.trial_index);
  try {
    fillAnswers(form, qs, JSON.parse(sessionStorage.getItem(key) ?? "{}") as Record<string, Answer>);
  } catch {
    sessionStorage.removeItem(key);
  }
  form.oninput = () => sessionStorage.setItem(key, JSON.stringify(readAnswers(form, qs).answers));
  byId("q-error").hidden = true;
  show(page.state, "s-questions");
  const next = byId<HTMLButtonElement>("q-next");
  next.disabled = false;
  next.onclick = async () => {
    const { answers, missing } = readAnswers(form, qs);
    if (missing.length) {
      byId("q-error").textContent = `Please answer: ${missing.join("; ")}`;
      byId("q-error").hidden = false;
      return;
    }
    next.disabled = true;
    try {
      await finishTrial(page, t, answers);
    } catch (e) {
      byId("q-error").textContent = `Could not save: ${message(e)}`;
      byId("q-error").hidden = false;
      next.disabled = false;
    }
  };
}

/** Stores trial `t`'s row with `answers`, and the progress at the next trial; then shows it. */
async function finishTrial(page: StudyPage, t: TrialPlan, answers: Record<string, Answer>): Promise<void> {
  const s = page.study;
  // The game just played, or (after a reload at the questions) the trial replayed from
  // its stored rows.
  const game = page.finished?.trial === t.trial_index ? page.finished.game : (await loadTrial(page.nw, s, t)).game;
  page.finished = null;
  const pr = s.progress;
  // Rust makes the row (src/study/trial.rs), scoring the guesses now the trial is over; the page gives its times.
  const times = { started_at: pr.trialStartedAt, time_elapsed: (pr.trialEndedAt || Date.now()) - pr.trialStartedAt - (pr.awayMs ?? 0), away_ms: pr.awayMs ?? 0 };
  const row: Row = { trial_type: "nopa-trial", ...(await game.trialRow(answers, toScore(pr.guesses ?? []), times)) };
  // The next trial follows this one (not the progress, which a retry may have moved on already).
  await page.store(row, { ...pr, stage: "trial", trial: t.trial_index + 1, trialStartedAt: 0, trialEndedAt: 0, awayMs: 0, guesses: [] });
  sessionStorage.removeItem(draftKey(pr.study, pr.participant, pr.session ?? "", t.trial_index));
  const j = jatos();
  if (j) {
    // The rows are stored here already; the append goes on in the background (jatos.js
    // retries it), and the debrief's submission carries every row anyway.
    const rows = (await s.db.rowsOf(pr.study, pr.participant)).filter((r) => r.trial_index === t.trial_index);
    void j.appendResultData(rows.map((r) => JSON.stringify(r)).join("\n") + "\n").catch((e: unknown) => console.warn(`nopa: JATOS append of trial ${t.trial_index}: ${message(e)}`));
  }
  await page.run();
}
