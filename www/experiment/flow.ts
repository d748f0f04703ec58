/**
 * The protocol's screens in order, as the participant's stored progress says: the
 * instructions page by page, each trial's intro (then the trial, trial.ts), the questions
 * after it (after-trial.ts), the debrief. Each step forward is stored before its screen is
 * shown, so a reload opens the same screen.
 *
 * @module
 */
import { byId } from "../core/dom";
import type { TrialPlan } from "../core/types";
import { askQuestions } from "./after-trial";
import { debrief } from "./debrief";
import type { StudyPage } from "./page";
import { show } from "./screens";
import type { Study } from "./study";
import { playTrial } from "./trial";

/** "Practice", or "Trial k of n" among the test trials. */
function trialLabel(s: Study, t: TrialPlan): string {
  if (t.practice) return "Practice";
  const tests = s.assigned.trials.filter((x) => !x.practice);
  return `Trial ${tests.indexOf(t) + 1} of ${tests.length}`;
}

/** Shows the screen the participant's progress is at (a stage that is over moves on first). */
export async function runProtocol(page: StudyPage): Promise<void> {
  const s = page.study;
  const pr = s.progress;
  // How the sequence was chosen, when it is not the protocol's way: until the first trial starts.
  const notice = byId("assign-notice");
  notice.textContent = pr.assignNotice ?? "";
  notice.hidden = !pr.assignNotice || !(pr.stage === "instructions" || (pr.stage === "trial" && pr.trial === 0 && pr.trialStartedAt === 0));
  if (pr.stage === "instructions") {
    if (pr.page >= s.checked.instructions_html.length) {
      await page.saveProgress({ ...pr, stage: "trial", trial: 0, trialStartedAt: 0 });
      return runProtocol(page);
    }
    return instructions(page);
  }
  if (pr.stage === "trial") {
    const t = s.assigned.trials[pr.trial];
    if (!t) {
      await page.saveProgress({ ...pr, stage: "debrief" });
      return runProtocol(page);
    }
    page.progressLine.textContent = trialLabel(s, t);
    if (pr.trialStartedAt > 0) return playTrial(page, t, true);
    return trialIntro(page, t);
  }
  if (pr.stage === "questions") {
    const t = s.assigned.trials[pr.trial]!;
    page.progressLine.textContent = trialLabel(s, t);
    return askQuestions(page, t);
  }
  return debrief(page);
}

/** The instructions page the progress is at; Next stores the next one, then shows it. */
function instructions(page: StudyPage): void {
  const s = page.study;
  const pages = s.checked.instructions_html;
  const [title, html] = pages[s.progress.page]!;
  page.progressLine.textContent = `Instructions ${s.progress.page + 1} of ${pages.length}`;
  byId("instr-title").textContent = title;
  byId("instr-text").innerHTML = html;
  show(page.state, "s-instructions");
  byId("instr-next").onclick = async () => {
    await page.saveProgress({ ...s.progress, page: s.progress.page + 1 });
    await runProtocol(page);
  };
}

/** The intro of trial `t`: who the participant plays with; Start stores the trial's start, then plays it. */
function trialIntro(page: StudyPage, t: TrialPlan): void {
  const s = page.study;
  byId("intro-title").textContent = trialLabel(s, t);
  byId("intro-text").textContent = t.practice
    ? "A practice episode to get used to the controls."
    : t.role === "helper"
      ? `In this episode you help ${t.partner}, who knows the task; you are not told it.`
      : t.helper === "none"
        ? "In this episode you work alone."
        : `In this episode ${t.partner} works with you.`;
  show(page.state, "s-trial-intro");
  byId("intro-start").onclick = async () => {
    await page.saveProgress({ ...s.progress, trialStartedAt: Date.now(), awayMs: 0, guesses: [] });
    await playTrial(page, t, false);
  };
}
