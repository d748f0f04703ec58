/**
 * The Play/Watch switch and the controls that go with it: Watch mode's Play, Pause and
 * Step, Play mode's Wait (one step without acting, key W) and Stop, Step back and the
 * speed slider. They only call their
 * {@link ModeActions}; what can be pressed is shown from the state the page passes in
 * ({@link TransportState}).
 *
 * @module
 */
import { steps } from "../core/text";
import type { Mode } from "./url-state";

/** The elements (the page's ids in brackets). */
export interface ModeElements {
  modePlay: HTMLButtonElement;
  modeWatch: HTMLButtonElement;
  /** The group of Watch mode's buttons (#transport). */
  transport: HTMLElement;
  watchPlay: HTMLButtonElement;
  watchPause: HTMLButtonElement;
  watchStep: HTMLButtonElement;
  /** Play mode: stop walking (#stop); the page enables it from the view. */
  stop: HTMLButtonElement;
  /** Play mode: let one step pass without acting (#wait). */
  wait: HTMLButtonElement;
  stepBack: HTMLButtonElement;
  /** Steps per second, 1 to 20 (#speed), and its value in words (#speed-out). */
  speed: HTMLInputElement;
  speedOut: HTMLOutputElement;
}

/** What the buttons do. */
export interface ModeActions {
  setMode(m: Mode): void;
  play(): void;
  pause(): void;
  stepOnce(): void;
  stop(): void;
  /** The main agent waits one step (the helper and the world go on). */
  wait(): void;
  stepBack(): void;
  /** The speed is now `stepsPerSecond` (also called once by {@link ModeControls.listen}). */
  setSpeed(stepsPerSecond: number): void;
}

/** What can be pressed. */
export interface TransportState {
  /** Whether there is a game (not while an episode starts). */
  game: boolean;
  /** Whether the episode is over. */
  over: boolean;
  /** Whether the planner plays on (Watch mode). */
  running: boolean;
  /** The step count now. */
  step: number;
  /** Whether a walk or a queued choice is under way (Wait would have to queue behind it). */
  busy: boolean;
}

/** The mode switch and transport buttons (see the module comment). */
export class ModeControls {
  private readonly el: ModeElements;

  constructor(el: ModeElements) {
    this.el = el;
  }

  /** From now on, the buttons call `actions`. */
  listen(actions: ModeActions): void {
    const el = this.el;
    el.modePlay.addEventListener("click", () => actions.setMode("play"));
    el.modeWatch.addEventListener("click", () => actions.setMode("watch"));
    el.watchPlay.addEventListener("click", () => actions.play());
    el.watchPause.addEventListener("click", () => actions.pause());
    el.watchStep.addEventListener("click", () => actions.stepOnce());
    el.stop.addEventListener("click", () => actions.stop());
    el.wait.addEventListener("click", () => actions.wait());
    document.addEventListener("keydown", (e) => {
      // W waits, unless the key is typed somewhere or a menu has the keyboard.
      const t = e.target as HTMLElement | null;
      if (e.key !== "w" && e.key !== "W") return;
      if (e.ctrlKey || e.metaKey || e.altKey || t?.closest("input, textarea, select, [role=menu], [contenteditable]")) return;
      if (el.wait.hidden || el.wait.disabled) return;
      e.preventDefault();
      actions.wait();
    });
    el.stepBack.addEventListener("click", () => actions.stepBack());
    const setSpeed = () => {
      const speed = Math.max(1, Math.min(20, Number(el.speed.value) || 4));
      el.speedOut.textContent = `${steps(speed)}/s`;
      actions.setSpeed(speed);
    };
    el.speed.addEventListener("input", setSpeed);
    setSpeed();
  }

  /** Shows mode `m`: which switch is pressed, Watch mode's buttons or Stop. */
  showMode(m: Mode): void {
    const watch = m === "watch";
    this.el.modePlay.setAttribute("aria-pressed", String(!watch));
    this.el.modeWatch.setAttribute("aria-pressed", String(watch));
    this.el.transport.hidden = !watch;
    this.el.stop.hidden = watch;
    this.el.wait.hidden = watch;
  }

  /** Enables what can be pressed in state `s`. */
  showTransport(s: TransportState): void {
    const over = !s.game || s.over;
    this.el.watchPlay.disabled = over || s.running;
    this.el.watchPause.disabled = !s.running;
    this.el.watchStep.disabled = over;
    this.el.transport.dataset.running = String(s.running);
    this.el.stepBack.disabled = !s.game || s.step === 0;
    this.el.wait.disabled = over || s.running || s.busy;
  }
}
