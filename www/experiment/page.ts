/**
 * The study page's controller: the worker, the trial screen and its input, the study once
 * the participant has begun it, the trial being played, and the saving. The flow is in the
 * modules it hands over to: start.ts (the link, the protocol, consent), begin.ts (the tab,
 * the assignment, the progress), flow.ts (the protocol's screens), trial.ts (one trial
 * played), after-trial.ts (its questions and its row), debrief.ts.
 *
 * @module
 */
import { byId } from "../core/dom";
import type { Entity, Row } from "../core/types";
import { wireEntityButtons, wirePlan } from "../plan/input";
import { ActionMenu } from "../plan/menu";
import { STEP_MS } from "../trial/runner";
import { WAIT_CHOICE, wireWait } from "../trial/seat";
import { mountTrial, type TrialView } from "../trial/view";
import type { AnyView, NopaWorker, PlayedGame } from "../worker/client";
import type { Progress } from "./db";
import { runProtocol } from "./flow";
import { Saving } from "./saving";
import { pageState, type StudyState } from "./screens";
import { openStudy } from "./start";
import type { Study } from "./study";
import type { TrialPlay } from "./trial";

/** The participant's page of a study. */
export class StudyPage {
  /** What the page shows to tests and tools (`window.nopaStudy`). */
  readonly state: StudyState = pageState();
  readonly view: TrialView;
  readonly menu: ActionMenu;
  /** The line that says where in the protocol the participant is. */
  readonly progressLine: HTMLElement = byId("progress");
  readonly saving: Saving;
  /** The trial being played, while it takes input. */
  trial: TrialPlay | null = null;
  /** The game of the trial just played on this page (its row needs the recording), if any. */
  finished: { trial: number; game: PlayedGame<AnyView> } | null = null;
  private begun: Study | null = null;

  /** `base`: the page's folder, where the protocols are. */
  constructor(
    readonly nw: NopaWorker,
    private readonly base: URL,
  ) {
    window.nopaClient = nw;
    this.view = mountTrial(byId("s-trial"));
    this.view.plan.stepMs = STEP_MS;
    this.saving = new Saving(this.state, byId("saving"));
    this.menu = new ActionMenu(byId("menu"), (c) => void this.trial?.choose(c));
    // The trial screen's input goes to the trial being played, if any.
    const open = (entity: Entity, anchor: DOMRect) => void this.trial?.runner.open(entity, anchor);
    wirePlan(this.view.svg, this.view.plan, open);
    wireEntityButtons(this.view.youHolds, open);
    wireWait(this.view, () => {
      if (!this.trial?.runner.accepting) return;
      this.menu.close(false);
      void this.trial.choose(WAIT_CHOICE);
    });
  }

  /** The study; set once the participant has begun it (consent given, sequence assigned). */
  get study(): Study {
    if (!this.begun) throw new Error("the study has not begun");
    return this.begun;
  }

  set study(s: Study) {
    this.begun = s;
  }

  /** Opens the study of the page's link: from its protocol to the participant's screen. */
  start(): Promise<void> {
    return openStudy(this, this.base);
  }

  /** Shows the participant's next screen, as their progress says. */
  run(): Promise<void> {
    return runProtocol(this);
  }

  /** Stores a row (and the progress with it) durably; the caller waits before taking input. */
  store(row: Row, progress?: Progress): Promise<void> {
    return this.saving.store(this.study, row, progress);
  }

  /** Stores the participant's progress. */
  saveProgress(p: Progress): Promise<void> {
    return this.saving.saveProgress(this.study, p);
  }
}
