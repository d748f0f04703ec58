/**
 * The demo page's elements, found once by their ids in index.html (a missing one is an
 * error at load, not a silent no-op later).
 *
 * @module
 */
import { byId } from "../core/dom";

const svgById = (id: string) => document.getElementById(id) as unknown as SVGSVGElement;

/** Every element the page's modules draw into or listen to, by role. */
export function demoElements() {
  const ui = {
    form: byId<HTMLFormElement>("episode"),
    apartment: byId<HTMLSelectElement>("apartment"),
    task: byId<HTMLSelectElement>("task"),
    seed: byId<HTMLInputElement>("seed"),
    helper: byId<HTMLSelectElement>("helper"),
    planBox: byId<HTMLDivElement>("plan-box"),
    taskTitle: byId<HTMLElement>("task-title"),
    goalText: byId<HTMLElement>("goal-text"),
    goal: byId<HTMLUListElement>("goal"),
    step: byId<HTMLElement>("step"),
    stepMax: byId<HTMLElement>("step-max"),
    failure: byId<HTMLElement>("failure"),
    youHolds: byId<HTMLElement>("you-holds"),
    youLast: byId<HTMLElement>("you-last"),
    helperHolds: byId<HTMLElement>("helper-holds"),
    helperLast: byId<HTMLElement>("helper-last"),
    modePlay: byId<HTMLButtonElement>("mode-play"),
    modeWatch: byId<HTMLButtonElement>("mode-watch"),
    transport: byId<HTMLElement>("transport"),
    watchPlay: byId<HTMLButtonElement>("watch-play"),
    watchPause: byId<HTMLButtonElement>("watch-pause"),
    watchStep: byId<HTMLButtonElement>("watch-step"),
    youWho: byId<HTMLElement>("you-who"),
    engine: byId<HTMLElement>("engine"),
    speed: byId<HTMLInputElement>("speed"),
    speedOut: byId<HTMLOutputElement>("speed-out"),
    stop: byId<HTMLButtonElement>("stop"),
    status: byId<HTMLElement>("status"),
    hash: byId<HTMLElement>("hash"),
    download: byId<HTMLButtonElement>("download"),
    stepBack: byId<HTMLButtonElement>("step-back"),
    wait: byId<HTMLButtonElement>("wait"),
    exportRec: byId<HTMLButtonElement>("export"),
    importRec: byId<HTMLInputElement>("import"),
    importError: byId<HTMLElement>("import-error"),
    success: byId<HTMLDialogElement>("success"),
    successSteps: byId<HTMLElement>("success-steps"),
    playAgain: byId<HTMLButtonElement>("play-again"),
    nextSeed: byId<HTMLButtonElement>("next-seed"),
    successClose: byId<HTMLButtonElement>("success-close"),
    compareWith: byId<HTMLSelectElement>("compare-with"),
    copyLink: byId<HTMLButtonElement>("copy-link"),
    linkField: byId<HTMLInputElement>("link-field"),
    linkNote: byId<HTMLElement>("link-note"),
    nowLast: byId<HTMLElement>("now-last"),
    notice: byId<HTMLElement>("notice"),
    howto: byId<HTMLElement>("howto"),
    roleMain: byId<HTMLButtonElement>("role-main"),
    roleHelper: byId<HTMLButtonElement>("role-helper"),
    seatHolds: byId<HTMLElement>("seat-holds"),
  };
  const svg = svgById("plan");
  return {
    ui,
    stage: { svg, planBox: ui.planBox, menu: byId<HTMLElement>("menu"), side: byId<HTMLElement>("side") },
    main: { panel: ui, stop: ui.stop, svg, belief: byId<HTMLElement>("belief") },
    helper: {
      seat: {
        card: byId<HTMLElement>("seat-card"),
        partnerNow: byId<HTMLElement>("partner-now"),
        partnerLog: byId<HTMLOListElement>("partner-log"),
        end: byId<HTMLElement>("seat-end"),
        score: byId<HTMLElement>("seat-score"),
        goal: byId<HTMLElement>("seat-goal"),
        guess: byId<HTMLElement>("seat-guess"),
        chart: svgById("seat-f1-chart"),
        chartCaption: byId<HTMLElement>("seat-f1-caption"),
        guesses: byId<HTMLOListElement>("seat-guesses"),
        replay: {
          box: byId<HTMLElement>("seat-replay"),
          prev: byId<HTMLButtonElement>("replay-prev"),
          next: byId<HTMLButtonElement>("replay-next"),
          where: byId<HTMLElement>("replay-where"),
          you: byId<HTMLElement>("replay-you"),
          nopa: byId<HTMLElement>("replay-nopa"),
          hyps: byId<HTMLOListElement>("replay-hyps"),
          f1: byId<HTMLElement>("replay-f1"),
        },
      },
      holds: ui.seatHolds,
      nowLast: ui.nowLast,
      failure: ui.failure,
      step: ui.step,
      stepMax: ui.stepMax,
      hash: ui.hash,
      stop: ui.stop,
      svg,
    },
  };
}

/** The page's elements ({@link demoElements}). */
export type DemoElements = ReturnType<typeof demoElements>;
