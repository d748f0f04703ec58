// The participant's page of a study (/experiment/?protocol=NAME): consent → instructions →
// practice → trials, each followed by questions → debrief, as the protocol file says
// (validated in the worker by the Rust code of `owah protocol check`). The floor plan,
// menus and side panel are the demo's modules; the partner is never named by its method
// and no belief is shown. Every step is stored in IndexedDB (db.ts) before the next
// input is accepted; a reload replays the trial from those rows in the worker, checking
// every state hash, and goes on at the same step. The helper thinks in the worker.
import { ActionMenu } from "../plan/menu";
import { byId } from "../core/dom";
import { chooseLayout, planSize } from "../plan/layout";
import type { Assigned, CheckedProtocol } from "../core/study";
import type { Answer, Choice, Entity, HelperView, Row, StepRow, TrialPlan, View } from "../core/types";
import { wireEntityButtons, wirePlan } from "../plan/input";
import { StudyDb, type Progress } from "./db";
import { generatedId, idFromUrl, participantNumber, protocolUrl } from "./link";
import { PostSink, post } from "./outbox";
import { resume, stepRowsOf } from "./resume";
import { download, jatos, loadJatos, postJson, rowsJson, withJatosQuery } from "./sinks";
import { markComplete, place, type BalanceDeps } from "./balance";
import { draftKey, fillAnswers, questionField, readAnswers } from "./questions";
import { fail, pageState, show, showSaving } from "./screens";
import { holdTabLock } from "./tab-lock";
import { message } from "../core/text";
import { STEP_MS, TrialRunner } from "../trial/runner";
import { newSessionId } from "../trial/session-id";
import { mountTrial } from "../trial/view";
import { HELPER_SEAT, MAIN_SEAT, WAIT_CHOICE, wireWait, type TrialSeat } from "../trial/seat";
import { mountGuesses, toScore } from "../trial/guesses";
import { NopaWorker, type PlayedGame, type SeatGame } from "../worker/client";
import type { AnyView } from "../worker/client";
import { registerOffline } from "../offline/register";

declare global {
  interface Window {
    /** The trial being played, for tools and simulated participants (its seat's operations). */
    nopaTrialGame?: PlayedGame<AnyView>;
  }
}

const state = pageState();
const view = mountTrial(byId("s-trial"));
const ui = {
  progress: byId("progress"),
  saving: byId("saving"),
  status: view.status,
  planBox: view.planBox,
};
const { svg, plan } = view;
plan.stepMs = STEP_MS;
const menu = new ActionMenu(byId("menu"), (c) => void choose(c));

/** The study as loaded: protocol, its text (for the worker), the participant's sequence, the sinks. */
interface Study {
  text: string;
  checked: CheckedProtocol;
  assigned: Assigned;
  db: StudyDb;
  postUrls: string[];
  post: PostSink | null;
  progress: Progress;
  /** The page runs inside JATOS (jatos.js loaded). */
  inJatos: boolean;
}

/** The trial being played (in either seat), with the study and the plan it belongs to. */
interface Current {
  runner: TrialRunner<AnyView>;
  game: PlayedGame<AnyView>;
  s: Study;
  t: TrialPlan;
}

let nw: NopaWorker;
let current: Current | null = null;
let writing = 0;
/** The debrief's completion link (the protocol's, filled from the study link), or `null`. */
let completion: string | null = null;
const renderSaving = () => showSaving(state, writing, ui.saving, completion);

/** Stores a row (and the progress with it) durably; the caller waits before taking input. */
async function store(s: Study, row: Row, progress?: Progress): Promise<void> {
  writing += 1;
  renderSaving();
  try {
    await s.db.putRow(row, s.postUrls, progress);
    if (progress) s.progress = progress;
    state.stored += 1;
  } finally {
    writing -= 1;
    // Sending before the count is read again: the debrief must not take the stale count
    // for "all acknowledged".
    if (s.post) {
      state.sending = true;
      void s.post.kick();
    }
    renderSaving();
  }
}

/** What balanced assignment needs of the page: the network, JATOS, and the Rust rule in the worker. */
function balanceDeps(text: string, inJatos: boolean): BalanceDeps {
  return {
    post: (url, body) => postJson(new URL(url, location.href).href, body),
    jatos: inJatos ? (jatos()?.batchSession ?? null) : null,
    nextSlot: (entries, now) => nw.nextSlot(text, entries, now),
    secondSession: (others) => nw.secondSession(text, others),
    now: () => Date.now(),
    wait: (ms) => new Promise((r) => setTimeout(r, ms)),
  };
}

async function saveProgress(s: Study, p: Progress): Promise<void> {
  await s.db.putProgress(p);
  s.progress = p;
}

// ---- start -------------------------------------------------------------------------------

async function main(): Promise<void> {
  nw = NopaWorker.start(new URL("./worker.js", import.meta.url));
  window.nopaClient = nw;
  let q = new URLSearchParams(location.search);
  // Inside JATOS the study link's parameters (protocol, PROLIFIC_PID, …) reach the page as
  // jatos.urlQueryParameters, not in its own URL: a link without a protocol asks jatos.js.
  if (!q.has("protocol") && (await loadJatos())) q = withJatosQuery(q);
  let text: string;
  let checked: CheckedProtocol;
  try {
    // Next to this script's page (/experiment/), with or without the link's trailing slash.
    const url = protocolUrl(q.get("protocol"), new URL("./", import.meta.url), new URL(location.href));
    await nw.ready;
    const res = await fetch(url, { cache: "no-store" });
    if (!res.ok) throw new Error(`could not load the protocol ${url.pathname}: HTTP ${res.status}`);
    text = await res.text();
    checked = await nw.checkProtocol(text);
  } catch (e) {
    fail(state, message(e));
    return;
  }
  // A collector the page's CSP would block is named now, before consent: never an endless "Saving…".
  const policy = document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute("content") ?? "";
  const blocked = await nw.blockedCollectors(text, policy, location.origin);
  if (blocked.length) {
    fail(state, `This study cannot send its data: ${blocked.join("; ")}. Nothing was recorded. The study's build must allow that origin (README, "Run a study").`);
    return;
  }
  if (checked.protocol.sinks.some((x) => x.kind === "jatos") && (await loadJatos())) q = withJatosQuery(q);
  try {
    // Checked before consent: a participant must not play a study that cannot send them back.
    completion = await nw.completionLink(text, q.toString());
  } catch (e) {
    fail(state, `This study link cannot lead back to where you came from when you finish: ${message(e)}. Nothing was recorded; please tell the researcher.`);
    return;
  }
  const p = checked.protocol;
  let number: number | undefined;
  try {
    number = participantNumber(q.get("n"));
  } catch (e) {
    fail(state, message(e));
    return;
  }
  const given = idFromUrl(q);
  let db: StudyDb;
  try {
    db = await StudyDb.open();
    // A refused id is an error on screen, never replaced.
    if (given !== null) await nw.assign(text, given, number);
  } catch (e) {
    fail(state, given !== null ? `The participant id in the link was refused: ${message(e)}.` : `This browser cannot store the study's data: ${message(e)}`);
    return;
  }
  const id = given ?? (await db.generatedId(p.study_id)) ?? null;
  const postUrls = p.sinks.flatMap((s) => (s.kind === "post" ? [new URL(s.url, location.href).href] : []));
  const begin = async (pid: string, progress: Progress | undefined) => {
    await holdTabLock(`nopa-study/${p.study_id}/${pid}`, () => {
      byId("s-loading").textContent = "This study is open in another tab or window of this browser. Close it to go on here.";
      show(state, "s-loading");
      state.stage = "waiting";
    });
    // The other tab may have started or moved on meanwhile.
    progress = (await db.getProgress(p.study_id, pid)) ?? progress;
    const inJatos = p.sinks.some((x) => x.kind === "jatos") && (await loadJatos());
    let fresh: Progress | null = null;
    if (!progress) {
      byId("s-loading").textContent = "Getting your sequence ready…";
      show(state, "s-loading");
      // Kept before the counts are asked: a reload meanwhile is the same session, not a second one.
      const sessionKey = `nopa-session/${p.study_id}/${pid}`;
      const session = localStorage.getItem(sessionKey) ?? newSessionId(crypto.getRandomValues(new Uint8Array(12)));
      localStorage.setItem(sessionKey, session);
      const who = { study: p.study_id, participant: pid, session };
      const placed = await place(p, checked.slots, who, number, balanceDeps(text, inJatos));
      if (placed.stop) {
        fail(
          state,
          placed.stop === "already_complete"
            ? "You have already completed this study in another browser. Thank you: there is nothing more to do here."
            : "You have started this study in another browser. Please go on there: a second start would not count.",
        );
        return;
      }
      const n = (await nw.assign(text, pid, placed.number)).number;
      fresh = { study: p.study_id, participant: pid, session, number: n, assignedBy: placed.by, assignNotice: placed.notice ?? undefined, assignmentNote: checked.assignment_note, stage: "instructions", trial: 0, trialStartedAt: 0, page: 0, trialEndedAt: 0 };
    }
    const pr = progress ?? fresh!;
    // The number kept with the progress, never derived again: a reload plays the same sequence.
    const assigned = await nw.assign(text, pid, pr.number);
    const s: Study = { text, checked, assigned, db, postUrls, post: null, progress: pr, inJatos };
    state.assigned = { number: assigned.number, by: pr.assignedBy ?? "" };
    if (postUrls.length) {
      state.sending = true;
      const sink = new PostSink(
        { outbox: () => db.outbox(), delivered: (k) => db.delivered(k), refused: (k, st) => db.refused(k, st), send: post, wait: (ms) => new Promise((r) => setTimeout(r, ms)) },
        (n, sending, refused) => {
          state.pending = n;
          state.sending = sending;
          state.refused = refused;
          renderSaving();
        },
      );
      s.post = sink;
      // Leaving with rows unsent asks first (they stay in the outbox either way).
      window.addEventListener("beforeunload", (e) => {
        if (sink.pending > 0) {
          e.preventDefault();
          e.returnValue = "";
        }
      });
      void sink.kick();
    }
    if (!progress) {
      await saveProgress(s, s.progress);
      // From now on the progress holds the session; a later fresh start (after a Clear) is a new one.
      localStorage.removeItem(`nopa-session/${p.study_id}/${pid}`);
    }
    await run(s);
  };
  const progress = id === null ? undefined : await db.getProgress(p.study_id, id);
  if (id !== null && progress) {
    // Consent was given before (this is a reload): go on where it stopped.
    await begin(id, progress);
    return;
  }
  byId("consent-text").innerHTML = checked.consent_html;
  show(state, "s-consent");
  byId("consent-no").onclick = () => show(state, "s-declined");
  byId<HTMLButtonElement>("consent-yes").onclick = async () => {
    byId<HTMLButtonElement>("consent-yes").disabled = true;
    let pid = id;
    if (pid === null) {
      pid = generatedId(crypto.getRandomValues(new Uint8Array(8)));
      await db.keepGeneratedId(p.study_id, pid);
    }
    await begin(pid, undefined);
  };
}

// ---- the protocol's screens -------------------------------------------------------------

function trialLabel(s: Study, t: TrialPlan): string {
  if (t.practice) return "Practice";
  const tests = s.assigned.trials.filter((x) => !x.practice);
  return `Trial ${tests.indexOf(t) + 1} of ${tests.length}`;
}

async function run(s: Study): Promise<void> {
  const pr = s.progress;
  // How the sequence was chosen, when it is not the protocol's way: until the first trial starts.
  const notice = byId("assign-notice");
  notice.textContent = pr.assignNotice ?? "";
  notice.hidden = !pr.assignNotice || !(pr.stage === "instructions" || (pr.stage === "trial" && pr.trial === 0 && pr.trialStartedAt === 0));
  const pages = s.checked.instructions_html;
  if (pr.stage === "instructions") {
    if (pr.page >= pages.length) {
      await saveProgress(s, { ...pr, stage: "trial", trial: 0, trialStartedAt: 0 });
      return run(s);
    }
    const [title, html] = pages[pr.page]!;
    ui.progress.textContent = `Instructions ${pr.page + 1} of ${pages.length}`;
    byId("instr-title").textContent = title;
    byId("instr-text").innerHTML = html;
    show(state, "s-instructions");
    byId("instr-next").onclick = async () => {
      await saveProgress(s, { ...s.progress, page: s.progress.page + 1 });
      await run(s);
    };
    return;
  }
  if (pr.stage === "trial") {
    const t = s.assigned.trials[pr.trial];
    if (!t) {
      await saveProgress(s, { ...pr, stage: "debrief" });
      return run(s);
    }
    ui.progress.textContent = trialLabel(s, t);
    if (pr.trialStartedAt > 0) return startTrial(s, t, true);
    byId("intro-title").textContent = trialLabel(s, t);
    byId("intro-text").textContent = t.practice
      ? "A practice episode to get used to the controls."
      : t.role === "helper"
        ? `In this episode you help ${t.partner}, who knows the task; you are not told it.`
        : t.helper === "none"
          ? "In this episode you work alone."
          : `In this episode ${t.partner} works with you.`;
    show(state, "s-trial-intro");
    byId("intro-start").onclick = async () => {
      await saveProgress(s, { ...s.progress, trialStartedAt: Date.now(), awayMs: 0, guesses: [] });
      await startTrial(s, t, false);
    };
    return;
  }
  if (pr.stage === "questions") {
    const t = s.assigned.trials[pr.trial]!;
    ui.progress.textContent = trialLabel(s, t);
    return askQuestions(s, t);
  }
  return debrief(s);
}

/** The game of the trial just played on this page (its row needs the recording), if any. */
let finished: { trial: number; game: PlayedGame<AnyView> } | null = null;

/**
 * The trial's game: started fresh, then (after a reload) replayed from its stored steps. A
 * helper seat is played on in the worker from its steps (its recording holds the goal, so
 * the page gets none before the end), the main agent deciding again as it did.
 */
async function loadTrial(s: Study, t: TrialPlan): Promise<{ game: PlayedGame<AnyView>; replayed: number }> {
  const steps = stepRowsOf(await s.db.rowsOf(s.progress.study, s.progress.participant), t.trial_index);
  const pr = s.progress;
  const owner = { study: pr.study, participant: pr.participant, session: pr.session ?? "" };
  return resume<PlayedGame<AnyView>>((played) => (t.role === "helper" ? nw.seat.forTrial(t, owner, played) : nw.main.forTrial(t, owner, played)), steps);
}

/**
 * Plays trial `t`; `resuming` when the page opened on a trial already started (a reload,
 * a crash): the time since the last stored row is away time, kept out of `rt` and
 * `time_elapsed` and written on the first row played now.
 */
async function startTrial(s: Study, t: TrialPlan, resuming: boolean): Promise<void> {
  const helper = t.role === "helper";
  view.namePartner(t.partner, helper);
  view.setAlone(!helper && t.helper === "none");
  let loaded: { game: PlayedGame<AnyView>; replayed: number };
  byId("s-loading").textContent = "Getting the episode ready…";
  show(state, "s-loading");
  try {
    loaded = await loadTrial(s, t);
  } catch (e) {
    fail(state, `This trial could not be restored: ${message(e)}. Your data so far are kept in this browser.`);
    return;
  }
  const v = loaded.game.lastView;
  state.resumed = loaded.replayed ? loaded.replayed : state.resumed;
  let awayMs = 0;
  if (resuming) {
    const steps = stepRowsOf(await s.db.rowsOf(s.progress.study, s.progress.participant), t.trial_index);
    const lastAt = s.progress.trialStartedAt + (s.progress.awayMs ?? 0) + (steps[steps.length - 1]?.time_elapsed ?? 0);
    awayMs = Math.max(0, Date.now() - lastAt);
    await saveProgress(s, { ...s.progress, awayMs: (s.progress.awayMs ?? 0) + awayMs });
  }
  show(state, "s-trial");
  chooseLayout(v, ui.planBox);
  plan.draw(v, planSize(ui.planBox));
  const pr = s.progress;
  const seat = (helper ? HELPER_SEAT : MAIN_SEAT) as TrialSeat<AnyView>;
  const runner = new TrialRunner<AnyView>({
    game: loaded.game,
    seat,
    startedAt: pr.trialStartedAt,
    awayMs: pr.awayMs ?? 0,
    resumed: resuming ? { awayMs } : null,
    screen: { view, menu, belief: null },
    stepMs: STEP_MS,
    store: (row, after) => storeStep(s, row, after),
    onAccepting: (on) => (state.accepting = on),
    onDraw: (d) => {
      window.nopaReplies = (window.nopaReplies ?? 0) + 1;
      state.step = d.step;
      state.hash = d.hash;
      state.trial = t.trial_index;
    },
  });
  current = { runner, game: loaded.game, s, t };
  window.nopaTrialGame = loaded.game;
  runner.draw(v);
  if (helper && t.guess && !v.finished) {
    try {
      const box = await mountGuesses(view, loaded.game as SeatGame, runner as TrialRunner<HelperView>, (g) => saveProgress(s, { ...s.progress, guesses: [...(s.progress.guesses ?? []), g] }), s.progress.guesses ?? []);
      runner.onTaking = (on) => box.setEnabled(on);
      box.setEnabled(runner.accepting);
    } catch (e) {
      fail(state, `The guess box could not be set up: ${message(e)}. Your data so far are kept in this browser.`);
      return;
    }
  }
  if (v.finished) return endTrial(s, t, runner, loaded.game);
  ui.status.textContent = loaded.replayed
    ? `Welcome back: you are at step ${v.step}. Go on where you stopped.`
    : helper
      ? `${view.plan.names.partner} starts; watch what it does, then click to help.`
      : seat.turn;
  await go(current, () => runner.start());
}

/** Plays a step of the trial (a choice, or the steps that need none); its end moves on to the questions. */
async function go(cur: Current, play: () => Promise<{ end: string } | null>): Promise<void> {
  try {
    const walk = await play();
    if (walk?.end === "finished") await endTrial(cur.s, cur.t, cur.runner, cur.game);
  } catch (e) {
    ui.status.textContent = `Something went wrong: ${message(e)}. Reload the page to go on where you stopped.`;
  }
}

/** Plays the participant's choice in the current trial; its end moves on to the questions. */
async function choose(c: Choice): Promise<void> {
  const cur = current;
  if (!cur) return;
  await go(cur, () => cur.runner.choose(c));
}

/** Stores a step's row; the last step moves the participant on to the questions in the same transaction. */
async function storeStep(s: Study, step: StepRow, v: View | HelperView): Promise<void> {
  const pr = s.progress;
  const row: Row = { trial_type: "nopa-step", ...step };
  await store(s, row, v.finished ? { ...pr, stage: "questions", trialEndedAt: Date.now() } : undefined);
  state.played.push({ trial: row.trial_index, step: row.step, hash: row.hash });
}

async function endTrial(s: Study, t: TrialPlan, runner: TrialRunner<AnyView>, game: PlayedGame<AnyView>): Promise<void> {
  runner.stop();
  const v = runner.view;
  ui.status.textContent = v.success ? `Task complete in ${v.step} steps.` : `The ${v.max_steps} steps are up.`;
  if (s.progress.stage !== "questions") await saveProgress(s, { ...s.progress, stage: "questions", trialEndedAt: Date.now() });
  current = null;
  finished = { trial: t.trial_index, game };
  await new Promise((res) => setTimeout(res, 600));
  await askQuestions(s, t);
}

const open = (entity: Entity, anchor: DOMRect) => void current?.runner.open(entity, anchor);
wirePlan(svg, plan, open);
wireEntityButtons(view.youHolds, open);
wireWait(view, () => {
  if (!current?.runner.accepting) return;
  menu.close(false);
  void choose(WAIT_CHOICE);
});

// ---- questions, trial rows, debrief -----------------------------------------------------------

async function askQuestions(s: Study, t: TrialPlan): Promise<void> {
  // The questions that follow this trial (each question's `after`, read in Rust).
  const qs = s.checked.protocol.questions.filter((q) => t.questions.includes(q.id));
  if (!qs.length) return finishTrial(s, t, {});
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
  show(state, "s-questions");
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
      await finishTrial(s, t, answers);
    } catch (e) {
      byId("q-error").textContent = `Could not save: ${message(e)}`;
      byId("q-error").hidden = false;
      next.disabled = false;
    }
  };
}

async function finishTrial(s: Study, t: TrialPlan, answers: Record<string, Answer>): Promise<void> {
  // The game just played, or (after a reload at the questions) the trial replayed from
  // its stored rows.
  const game = finished?.trial === t.trial_index ? finished.game : (await loadTrial(s, t)).game;
  finished = null;
  const pr = s.progress;
  // Rust makes the row (src/study/trial.rs), scoring the guesses now the trial is over; the page gives its times.
  const times = { started_at: pr.trialStartedAt, time_elapsed: (pr.trialEndedAt || Date.now()) - pr.trialStartedAt - (pr.awayMs ?? 0), away_ms: pr.awayMs ?? 0 };
  const row: Row = { trial_type: "nopa-trial", ...(await game.trialRow(answers, toScore(pr.guesses ?? []), times)) };
  // The next trial follows this one (not the progress, which a retry may have moved on already).
  await store(s, row, { ...pr, stage: "trial", trial: t.trial_index + 1, trialStartedAt: 0, trialEndedAt: 0, awayMs: 0, guesses: [] });
  sessionStorage.removeItem(draftKey(pr.study, pr.participant, pr.session ?? "", t.trial_index));
  const j = jatos();
  if (j) {
    // The rows are stored here already; the append goes on in the background (jatos.js
    // retries it), and the debrief's submission carries every row anyway.
    const rows = (await s.db.rowsOf(pr.study, pr.participant)).filter((r) => r.trial_index === t.trial_index);
    void j.appendResultData(rows.map((r) => JSON.stringify(r)).join("\n") + "\n").catch((e: unknown) => console.warn(`nopa: JATOS append of trial ${t.trial_index}: ${message(e)}`));
  }
  await run(s);
}

async function debrief(s: Study): Promise<void> {
  ui.progress.textContent = "Done";
  byId("debrief-text").innerHTML = s.checked.debrief_html;
  const link = byId<HTMLAnchorElement>("complete");
  if (s.checked.protocol.completion) link.textContent = s.checked.protocol.completion.label;
  const j = jatos();
  state.jatosPending = j !== null;
  show(state, "s-debrief");
  renderSaving();
  const who = { study: s.progress.study, participant: s.progress.participant, session: s.progress.session ?? "" };
  // The row stays held for this session after the cut-off (the counts only: the data are the sinks').
  if (s.progress.assignedBy) {
    void markComplete(s.checked.protocol, s.progress.assignedBy, who, balanceDeps(s.text, s.inJatos)).catch((e: unknown) => console.warn(`nopa: the assignment count could not be marked complete: ${message(e)}`));
  }
  const pr = s.progress;
  const name = `${pr.study}_${pr.participant}`;
  byId("dl-csv").onclick = async () => download(`${name}.csv`, await nw.rowsCsv(await s.db.rowsOf(pr.study, pr.participant)), "text/csv");
  byId("dl-json").onclick = async () => download(`${name}.json`, rowsJson(await s.db.rowsOf(pr.study, pr.participant)), "application/json");
  if (j) {
    await j.submitResultData(rowsJson(await s.db.rowsOf(pr.study, pr.participant)));
    state.jatosPending = false;
    renderSaving();
  }
}

registerOffline(new URL("./sw.js", import.meta.url));
void main().catch((e: unknown) => fail(state, message(e)));
