/**
 * A trial's screen on its stage: the trial screen of the experiment mode (`trial/view.ts`),
 * the helper's belief beside it when the trial shows it, the action menu over the plan, and
 * the plan's clicks, keys and Wait wired to the run that owns the trial.
 *
 * @module
 */
import { mountBelief, type BeliefPanel } from "../plan/belief";
import { wireEntityButtons, wirePlan } from "../plan/input";
import { planSize } from "../plan/layout";
import { ActionMenu } from "../plan/menu";
import type { Choice, Entity, TrialPlan } from "../core/types";
import type { TrialScreen } from "../trial/runner";
import { MAIN_SEAT, wireWait } from "../trial/seat";
import { mountTrial } from "../trial/view";
import type { AnyView } from "../worker/client";
import type { Stage } from "./stage";

/** The class of the note a stage shows until the trial's screen replaces it. */
const LOADING_CLASS = "nopa-owah-loading";

/** A mounted screen: its root on the stage, and what the runner draws on. */
export interface Screen {
  root: HTMLElement;
  trial: TrialScreen;
}

/** What the screen shows beyond the plan (the trial's `show_belief`), and how fast a walk is drawn. */
export interface ScreenSettings {
  showBelief: boolean;
  stepMs: number;
}

/** Where the screen's input goes: the run that owns the trial. */
export interface ScreenInput {
  /** The helper's name from the registry (`show_helper_name`), or `null` to use the plan's name for the partner. */
  helperName: (() => Promise<string>) | null;
  /** A menu item was chosen. */
  choose(c: Choice): void;
  /** An entity was clicked on the plan or in what the participant holds: its menu is to open at `anchor`. */
  open(entity: Entity, anchor: DOMRect): void;
  /** Wait was pressed (its button, or W). */
  wait(): void;
}

/** Shows that the episode is being made, until {@link mountScreen} replaces it. */
export function showLoading(stage: Stage): void {
  const note = document.createElement("p");
  note.className = LOADING_CLASS;
  note.textContent = "Getting the episode ready…";
  stage.root.appendChild(note);
}

/**
 * Draws the trial's screen on `stage` with `view` (the game's first reply), its listeners
 * removed by `signal`. Rejects if `input.helperName` does (the trial was ended meanwhile).
 */
export async function mountScreen(stage: Stage, plan: TrialPlan, view: AnyView, s: ScreenSettings, input: ScreenInput, signal: AbortSignal): Promise<Screen> {
  const root = document.createElement("div");
  root.className = "nopa-owah study";
  const layout = document.createElement("div");
  layout.className = "layout";
  root.appendChild(layout);
  stage.root.querySelector(`.${LOADING_CLASS}`)?.remove();
  stage.root.appendChild(root);
  const tv = mountTrial(layout);
  const belief = s.showBelief ? mountMind(root, layout) : null;
  const name = input.helperName ? await input.helperName() : plan.partner;
  const helper = plan.role === "helper";
  tv.namePartner(name, helper);
  tv.setAlone(!helper && plan.helper === "none");
  // The menu is placed over the plan, in the coordinates of the trial's root (the stylesheet
  // positions that root), so it stays on the stage and under its stylesheet.
  const menuEl = document.createElement("div");
  menuEl.id = "menu";
  menuEl.className = "menu";
  menuEl.setAttribute("role", "menu");
  root.appendChild(menuEl);
  const menu = new ActionMenu(menuEl, (c) => input.choose(c), signal);
  tv.plan.stepMs = s.stepMs;
  tv.plan.draw(view, planSize(tv.planBox));
  const open = (entity: Entity, anchor: DOMRect) => input.open(entity, anchor);
  wirePlan(tv.svg, tv.plan, open, () => [], signal);
  wireEntityButtons(tv.youHolds, open);
  wireWait(tv, () => input.wait(), signal);
  tv.status.textContent = helper ? `${tv.plan.names.partner} starts; watch what it does, then click to help.` : MAIN_SEAT.turn;
  return { root, trial: { view: tv, menu, belief } };
}

/** The helper's mind beside the trial screen (`show_belief`): its belief panel. */
function mountMind(root: HTMLElement, layout: HTMLElement): BeliefPanel {
  const mind = document.createElement("aside");
  mind.className = "mind";
  mind.setAttribute("aria-label", "The helper's mind");
  const sec = document.createElement("section");
  sec.id = "belief";
  sec.className = "card belief";
  mind.appendChild(sec);
  layout.appendChild(mind);
  root.classList.add("with-belief");
  const belief = mountBelief(sec);
  // The F1 chart needs the true goal: the demo's, not a participant's.
  sec.querySelector<HTMLElement>("figure.f1")?.setAttribute("hidden", "");
  return belief;
}
