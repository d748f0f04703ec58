/**
 * The helper seat's controller (`role=helper`): the page's side of {@link Seat}, which runs
 * the seat's game, its partner card, guesses and end card. This draws each view the seat
 * hands over (the plan as the helper sees it, what each agent holds, the step line) and
 * answers the page's presses for the seat. The goal is never in its views, so nothing here
 * can show it; the seat has no Watch mode and hands out no recording.
 *
 * @module
 */
import type { Choice, Entity, HelperView } from "../core/types";
import { message } from "../core/text";
import { SEAT_NAMES } from "../plan/words";
import { overWords, waitChoice, type PageContext, type SeatController, type StartRequest } from "./controller";
import type { TransportState } from "./mode-controls";
import { positionNotice } from "./notice";
import type { MenuBody } from "./plan-stage";
import { currentFragment } from "./resume";
import { Seat, type SeatElements } from "./seat";
import { clearEpisode, countReply, signalEpisode, signalPosition } from "./signals";

/** The helper seat's elements besides the seat's cards (the page's ids in brackets). */
export interface HelperSeatElements {
  seat: SeatElements;
  /** What each agent holds, in words (#seat-holds). */
  holds: HTMLElement;
  /** Both agents' last actions in one line (#now-last). */
  nowLast: HTMLElement;
  /** The out-of-steps note (#failure). */
  failure: HTMLElement;
  /** "Step n" (#step), "of max" (#step-max) and the state hash (#hash). */
  step: HTMLElement;
  stepMax: HTMLElement;
  hash: HTMLElement;
  /** Stop walking (#stop). */
  stop: HTMLButtonElement;
  /** The floor plan (#plan), whose `busy` data attribute tests read. */
  svg: SVGSVGElement;
}

/** The seat game's driver. */
type SeatDriver = NonNullable<Seat["driver"]>;

/** The controller of the helper seat (see the module comment). */
export class HelperSeatController implements SeatController {
  readonly role = "helper";
  readonly names = SEAT_NAMES;
  readonly watches = false;
  readonly running = false;
  /** A recording holds the episode file, goal included: not the seat's to hand out. */
  readonly exportable = false;
  private readonly seat: Seat;
  /** The seat's last view, or `null` while none is drawn. */
  private view: HelperView | null = null;

  constructor(
    private readonly ctx: PageContext,
    private readonly el: HelperSeatElements,
    workerUrl: URL,
  ) {
    this.seat = new Seat(
      el.seat,
      { draw: (v, fresh) => this.draw(v, fresh), status: (t) => ctx.status(t), controls: () => ctx.controlsChanged(), speed: () => ctx.speed() },
      workerUrl,
    );
  }

  enter(): void {
    this.el.seat.card.hidden = false;
    document.body.classList.add("seat");
  }

  leave(): void {
    this.forget();
    this.view = null;
    this.el.seat.card.hidden = true;
    document.body.classList.remove("seat");
  }

  forget(): void {
    this.seat.dispose();
  }

  async start(req: StartRequest): Promise<string[] | null> {
    this.view = null;
    clearEpisode();
    // The seat's position is the helper's actions (Copy link in the seat writes them).
    const pos = req.takePosition();
    try {
      const why = await this.seat.start(req.nw, req.params, pos);
      if (!req.live()) return null;
      if (!pos) return [];
      signalPosition(why);
      return why ? [positionNotice(why)] : [];
    } catch (e) {
      if (req.live()) this.ctx.status(`Could not start this episode: ${message(e)}`);
      return null;
    }
  }

  /** The helper's actions at `entity` (the worker answers for the seat). */
  async openMenu(entity: Entity, anchor: DOMRect): Promise<void> {
    const d = this.seat.driver;
    const v = this.view;
    if (!d || !v) return;
    const extra = v.busy && v.step >= 2 ? [{ label: "Stop walking", run: () => d.stop() }] : [];
    await this.ctx.stage.openMenu(v, entity, anchor, async (h, current) => this.fixedMenu(v, extra) ?? (await this.askMenu(d, entity, { choices: [], empty: h.empty, extra }, current)));
  }

  /** The menu in view `v` when there is nothing to ask the worker (the warm-up, the episode over), else `null`. */
  private fixedMenu(v: HelperView, extra: MenuBody["extra"]): MenuBody | null {
    if (v.finished) return { choices: [], empty: overWords(v), extra };
    if (v.step < 2) return { choices: [], empty: "Your partner starts: the helper waits for the first 2 steps.", extra };
    return null;
  }

  /** `body` with the choices the worker offers at `entity`; `null` if the menu is stale. */
  private async askMenu(d: SeatDriver, entity: Entity, body: MenuBody, current: () => boolean): Promise<MenuBody | null> {
    const choices = await d.game.options(entity).catch((e: unknown) => {
      if (d === this.seat.driver) this.ctx.status(`Error: ${message(e)}`);
      return null;
    });
    return choices && current() && d === this.seat.driver ? { ...body, choices } : null;
  }

  choose(c: Choice): void {
    this.seat.choose(c);
  }

  wait(): void {
    this.seat.choose(waitChoice());
  }

  stop(): void {
    this.seat.driver?.stop();
  }

  stepBack(): void {
    // Once over, the end card has told the goal: the seat's episode cannot be stepped back into.
    if (!this.view?.finished) this.seat.driver?.stepBack();
  }

  /** No Watch mode here: the planner always plays the partner. */
  play(): void {}

  pause(): void {}

  stepOnce(): void {}

  /** The mode stays in the link for the main seat; this seat plays the same in either. */
  setMode(): void {}

  /** No second game beside the seat: it would play the main seat's episode (its plan reserves the goal's slots). */
  setCompare(): void {}

  transport(): TransportState {
    const d = this.seat.driver;
    const v = this.view;
    // Step back is off once over (see stepBack).
    return { game: !!d, over: !!v?.finished, running: false, step: v?.finished ? 0 : (v?.step ?? 0), busy: !v || v.busy || (d?.choicePending() ?? false) };
  }

  planView(): HelperView | null {
    return this.view;
  }

  /** The goal is not told in this seat. */
  goalKeys(): string[] {
    return [];
  }

  async fragment(): Promise<string> {
    // The seat's link holds the helper's actions so far.
    const g = this.seat.driver?.game;
    return g ? currentFragment(g, "helper") : "";
  }

  recording(): null {
    return null;
  }

  episode(): null {
    return null;
  }

  /** Draws the seat's view: the plan as the helper sees it (`fresh`: a new episode), and what each agent holds. */
  private draw(v: HelperView, fresh: boolean): void {
    countReply();
    const stage = this.ctx.stage;
    if (fresh) stage.draw(v);
    else stage.update(v);
    this.view = v;
    const el = this.el;
    const held = (i: number) => v.agents[i]?.hands.filter((h): h is number => h !== null).map((h) => v.objects[h]?.label ?? "?") ?? [];
    const words = (xs: string[]) => (xs.length ? xs.map((x) => `the ${x}`).join(" and ") : "nothing");
    el.holds.textContent = `You hold ${words(held(1))}; your partner holds ${words(held(0))}.`;
    const last = (i: number) => {
      const l = v.agents[i]?.last;
      return l ? `${l.text}${l.ok ? "" : " (failed)"}` : "—";
    };
    el.nowLast.textContent = `Step ${v.step} · You: ${last(1)} · Your partner: ${last(0)}`;
    el.failure.hidden = !(v.finished && !v.success);
    el.step.textContent = `Step ${v.step}`;
    el.stepMax.textContent = `of ${v.max_steps}`;
    el.hash.textContent = v.hash;
    el.stop.disabled = !v.busy || v.step < 2;
    el.svg.dataset.busy = String(v.busy);
    if (fresh) {
      const p = this.ctx.params();
      signalEpisode(`${p.apartment}/${p.seed}/seat`);
    }
    this.ctx.controlsChanged();
  }
}
