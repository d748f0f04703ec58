/**
 * The contract between the demo page (`page.ts`) and the controller of the visitor's seat:
 * the main agent's (`main-seat.ts`) or the helper's (`helper-seat.ts`). The page holds one
 * controller at a time and hands it every press that is about the game; what only one seat
 * has (Watch mode, a recording, the second game) is a no-op, `null` or `false` in the other.
 *
 * @module
 */
import type { AnyView, Choice, Entity } from "../core/types";
import type { Position } from "../core/position";
import type { AgentNames } from "../plan/words";
import type { NopaWorker } from "../worker/client";
import type { TransportState } from "./mode-controls";
import type { PlanStage } from "./plan-stage";
import type { Mode, Params, Role } from "./url-state";

/** What the page asks of a seat controller (see the module comment). */
export interface SeatController {
  /** The seat it plays. */
  readonly role: Role;
  /** What the agents are called on the plan and in the side panel. */
  readonly names: AgentNames;
  /** Whether the seat has Watch mode (the planner playing the visitor's agent). */
  readonly watches: boolean;
  /** Whether the planner plays on by itself now (Watch mode's Play). */
  readonly running: boolean;

  /** It becomes the page's controller: shows its cards. */
  enter(): void;
  /** Another seat's controller takes over: drops the game and empties what only this seat shows. */
  leave(): void;
  /** Drops the game on the page's side (a new one is about to start); later replies are ignored. */
  forget(): void;

  /**
   * Starts the episode of `req` in the worker and draws it. Resolves with the notices to
   * add to the link's (a position that did not replay), or `null` if it did not start
   * (it failed, saying so in the status line, or another start came first).
   */
  start(req: StartRequest): Promise<string[] | null>;
  /** Opens the action menu of `entity` (clicked at `anchor`). */
  openMenu(entity: Entity, anchor: DOMRect): Promise<void>;
  /** The visitor chose `c` in the menu. */
  choose(c: Choice): void;
  /** The visitor lets one step pass without acting (the other agent and the world go on). */
  wait(): void;
  /** Stop walking. */
  stop(): void;
  /** Undoes the visitor's last choice. */
  stepBack(): void;
  /** Watch mode's Play, Pause and Step. */
  play(): void;
  pause(): void;
  stepOnce(): void;
  /** The page switched to mode `m` (the URL and the buttons are the page's). */
  setMode(m: Mode): void;
  /** "Compare with" changed to `helper` (`null`: none) for episode `p`. */
  setCompare(p: Params, helper: Params["helper"] | null): void;

  /** What the transport buttons may do now. */
  transport(): TransportState;
  /** Whether Export may hand out a recording now. */
  readonly exportable: boolean;
  /** The view the plan shows, or `null` while none is drawn. */
  planView(): AnyView | null;
  /** The entities the G key goes through (what the goal needs; none where the goal is not told). */
  goalKeys(): string[];
  /** `#at=…` for the game now (Copy link), or "" without one. */
  fragment(): Promise<string>;
  /** The recording so far with its file name, or `null`. */
  recording(): Promise<{ json: string; name: string; step: number }> | null;
  /** The episode file with its name, or `null`. */
  episode(): { json: Promise<string>; name: string } | null;
}

/** One start of an episode, as the page asks a controller for it. */
export interface StartRequest {
  nw: NopaWorker;
  params: Params;
  /** Watch mode: play on at once instead of starting paused. */
  run: boolean;
  /** Whether this start is still the page's latest. */
  live(): boolean;
  /** The link's position to replay (`#at=…`), once: later starts get `null`. */
  takePosition(): Position | null;
}

/** What a seat controller asks of the page. */
export interface PageContext {
  readonly stage: PlanStage;
  /** The episode shown (the selectors'). */
  params(): Params;
  /** The page's mode (kept in the URL in either seat). */
  mode(): Mode;
  /** Steps per second while the world plays on. */
  speed(): number;
  /** A line for the status bar. */
  status(text: string): void;
  /** What can be pressed may have changed. */
  controlsChanged(): void;
}

/** The choice that lets one step pass ({@link SeatController.wait}). */
export function waitChoice(): Choice {
  return { label: "Wait", action: { type: "noop" } };
}

/** Where the episode is over, the menu says so in place of choices. */
export function overWords(v: { success: boolean }): string {
  return v.success ? "The task is done." : "The episode is over (out of steps).";
}

