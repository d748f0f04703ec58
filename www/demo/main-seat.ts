/**
 * The main agent's seat (`role=main`): the visitor has the goal and chooses the main
 * agent's actions (Play mode), or lets the built-in planner play them (Watch mode), while
 * the helper infers the goal. The game is driven by a {@link GameDriver}; each reply is
 * drawn into the plan, the side panel with the goal checklist, the helper's belief panel
 * and its F1 chart, and followed by the second game of "Compare with". Its games can be
 * exported as recordings and replayed from one.
 *
 * @module
 */
import type { Choice, Entity, HelperKind, HelperOptions, View } from "../core/types";
import { byId } from "../core/dom";
import type { Position } from "../core/position";
import { message, steps } from "../core/text";
import { mountBelief, type BeliefPanel } from "../plan/belief";
import { F1Chart } from "../plan/f1chart";
import { goalKeys } from "../plan/goal-keys";
import { SidePanel, stepMessage, type PanelElements } from "../plan/panel";
import { HELPER_NAMES } from "../plan/words";
import type { MainGame, NopaWorker } from "../worker/client";
import type { Compare } from "./compare";
import { overWords, waitChoice, type PageContext, type SeatController, type StartRequest } from "./controller";
import { GameDriver, type DriverHooks } from "./driver";
import type { TransportState } from "./mode-controls";
import { positionNotice } from "./notice";
import type { MenuBody } from "./plan-stage";
import { currentFragment, replayPosition } from "./resume";
import { fileStem } from "./share";
import { countReply, signalEpisode, signalPosition } from "./signals";
import type { SuccessDialog } from "./success";
import type { Mode, Params } from "./url-state";

/** The status line once an episode is ready, by mode. */
const READY: Readonly<Record<Mode, string>> = {
  watch: "Watch mode: press Play to let the planner play, or Step for one step.",
  play: "Your turn: click a room, a piece of furniture or an object.",
};

/** The main seat's elements (the page's ids in brackets). */
export interface MainSeatElements {
  /** The side panel's parts (the task card's included), Stop walking (#stop) and the floor plan (#plan). */
  panel: PanelElements;
  stop: HTMLButtonElement;
  svg: SVGSVGElement;
  /** The belief panel's box (#belief), which it fills, the F1 chart included. */
  belief: HTMLElement;
}

/** What the main seat asks of the page besides the {@link PageContext}. */
export interface MainContext extends PageContext {
  /** The Teach card's options for a new game. */
  teachOptions(): HelperOptions;
  /** The helper of the second game ("Compare with"), or `null`. */
  compareWith(): HelperKind | null;
  /** Switches the page's mode (the menu offers Play mode in Watch mode). */
  setMode(m: Mode): void;
}

/** A game made from a recording, and its view in the page's mode. */
export type Replayed = { game: MainGame; view: View };

/** The controller of the main agent's seat (see the module comment). */
export class MainSeatController implements SeatController {
  readonly role = "main";
  readonly names = HELPER_NAMES;
  readonly watches = true;
  /** The current game's driver; null while an episode starts. */
  private driver: GameDriver | null = null;
  private view: View | null = null;
  private episodeJson: Promise<string> | null = null;
  private readonly panel: SidePanel;
  private readonly belief: BeliefPanel;
  private readonly f1: F1Chart;
  private readonly hooks: DriverHooks;

  constructor(
    private readonly ctx: MainContext,
    private readonly el: MainSeatElements,
    private readonly compare: Compare,
    private readonly success: SuccessDialog,
  ) {
    this.panel = new SidePanel(el.panel);
    this.belief = mountBelief(el.belief);
    // The chart and its caption are parts of the panel just mounted.
    this.f1 = new F1Chart(document.getElementById("f1-chart") as unknown as SVGSVGElement, byId<HTMLElement>("f1-caption"));
    this.hooks = {
      mode: () => ctx.mode(),
      speed: () => ctx.speed(),
      onView: (v, back) => {
        countReply();
        if (back && !v.success) success.reset();
        this.view = v;
        ctx.stage.update(v, () => this.renderSide(v));
      },
      onBelief: (g) => {
        this.renderBelief(g);
        compare.follow(g.lastView);
      },
      onRecord: (rec, v) => {
        const text = stepMessage(rec, v);
        if (text !== null) ctx.status(text);
      },
      onStatus: (text) => ctx.status(text),
      onControls: () => ctx.controlsChanged(),
    };
  }

  get running(): boolean {
    return this.driver?.running ?? false;
  }

  get exportable(): boolean {
    return !!this.driver;
  }

  /** Its cards are the page's own: always shown. */
  enter(): void {}

  /**
   * Nothing of this seat's game stays in the page: the task card, the belief panel and the
   * F1 chart are emptied, not just hidden, since the helper seat is not told the goal.
   */
  leave(): void {
    this.forget();
    this.view = null;
    const el = this.el.panel;
    el.taskTitle.textContent = "Task";
    el.goalText.textContent = "";
    el.goal.replaceChildren();
    this.panel.reset();
    // No second game beside the helper seat: it would play this seat's episode (its plan reserves the goal's slots).
    void this.compare.reset(this.ctx.params(), null);
  }

  forget(): void {
    this.driver?.dispose();
    this.driver = null;
    this.episodeJson = null;
    this.belief.reset();
    this.f1.reset();
  }

  async start(req: StartRequest): Promise<string[] | null> {
    const opened = await this.open(req).catch((e: unknown) => {
      if (req.live()) this.ctx.status(`Could not start this episode: ${message(e)}`);
      return null;
    });
    if (!opened || !req.live()) return null;
    // The second game starts again first, so it follows the new game from step 0.
    void this.compare.reset(req.params, this.ctx.compareWith());
    const d = this.show(opened.game, opened.view);
    const mode = this.ctx.mode();
    this.ctx.status(READY[mode]);
    if (mode === "watch" && req.run) d.play();
    return opened.notices;
  }

  /**
   * Makes the game of `req` in the worker and, with the link's position, replays it there
   * (a position that does not replay leaves a fresh game and a notice).
   */
  private async open(req: StartRequest): Promise<Replayed & { notices: string[] }> {
    const { nw, params: p } = req;
    const create = () => nw.main.create(p.apartment, p.task, p.seed, p.helper, this.ctx.teachOptions());
    const first = await create();
    const pos = req.takePosition();
    const why = pos ? await this.replayLink(first, pos) : null;
    const game = why ? await create() : first;
    return { game, view: await this.inMode(game), notices: why ? [positionNotice(why)] : [] };
  }

  /** Replays the link's position `pos` in `g`; resolves with why it did not replay, else `null`. */
  private async replayLink(g: MainGame, pos: Position): Promise<string | null> {
    this.ctx.status(`Replaying the link's ${steps(pos.actions.length)}…`);
    const why = await replayPosition(g, pos);
    signalPosition(why);
    return why;
  }

  /** Replays a recording in the worker (every state hash is checked there); the current game goes on meanwhile. */
  async replay(nw: NopaWorker, json: string): Promise<Replayed> {
    const game = await nw.main.fromRecording(json);
    return { game, view: await this.inMode(game) };
  }

  /** Makes a replayed recording the seat's game; `p`: the episode it names, for the second game. */
  adopt(r: Replayed, p: Params | null): void {
    if (p) void this.compare.reset(p, this.ctx.compareWith());
    this.show(r.game, r.view);
  }

  /** Holds back the next timed step (a recording is being replayed). */
  hold(): void {
    this.driver?.stopTimer();
  }

  /** Goes on after {@link hold} (the import failed). */
  resume(): void {
    this.driver?.pump();
  }

  async openMenu(entity: Entity, anchor: DOMRect): Promise<void> {
    const d = this.driver;
    const v = this.view;
    if (!d || !v) return;
    await this.ctx.stage.openMenu(v, entity, anchor, async (h, current) => this.fixedMenu(v) ?? (await this.askMenu(d, entity, h.empty, current)));
  }

  /** The menu in view `v` when there is nothing to ask the worker (Watch mode, the episode over), else `null`. */
  private fixedMenu(v: View): MenuBody | null {
    if (this.ctx.mode() === "watch") {
      const take = { label: "Switch to Play mode", run: () => this.ctx.setMode("play") };
      return { choices: [], empty: "Watch mode is on: the planner plays You. Switch to Play mode to take over.", extra: [take] };
    }
    return v.finished ? { choices: [], empty: overWords(v), extra: [] } : null;
  }

  /** The menu of `entity` with the choices the worker offers (`empty`: its words for none); `null` if it is stale. */
  private async askMenu(d: GameDriver, entity: Entity, empty: string, current: () => boolean): Promise<MenuBody | null> {
    const choices = await d.game.options(entity).catch((e: unknown) => {
      if (d === this.driver) this.ctx.status(`Error: ${message(e)}`);
      return null;
    });
    // Another click, a new episode or a mode switch came first: this menu is stale.
    if (!choices || !current() || d !== this.driver || this.ctx.mode() !== "play") return null;
    const extra = this.el.stop.disabled ? [] : [{ label: "Stop walking", run: () => this.stop() }];
    // The episode may have ended while the choices were on their way.
    const now = this.view;
    return now?.finished ? { choices: [], empty: overWords(now), extra } : { choices, empty, extra };
  }

  choose(c: Choice): void {
    // A walk can be stopped before its first step has come back (the Stop goes with the next tick).
    if (this.driver?.choose(c)) this.el.stop.disabled = false;
  }

  wait(): void {
    this.choose(waitChoice());
  }

  stop(): void {
    this.driver?.stop();
  }

  stepBack(): void {
    this.driver?.stepBack();
  }

  play(): void {
    this.driver?.play();
  }

  pause(): void {
    this.driver?.pause();
  }

  stepOnce(): void {
    this.driver?.stepOnce();
  }

  setMode(m: Mode): void {
    this.driver?.setAutopilot(m === "watch");
    if (!this.driver || this.view?.finished) return;
    this.ctx.status(READY[m]);
  }

  setCompare(p: Params, helper: HelperKind | null): void {
    if (!this.driver) return;
    void this.compare.reset(p, helper);
    if (this.view) this.compare.follow(this.view);
  }

  transport(): TransportState {
    const d = this.driver;
    const v = this.view;
    return { game: !!d, over: !!v?.finished, running: d?.running ?? false, step: v?.step ?? 0, busy: !!v?.busy || (d?.choicePending() ?? false) };
  }

  planView(): View | null {
    return this.view;
  }

  goalKeys(): string[] {
    return this.view ? goalKeys(this.view) : [];
  }

  async fragment(): Promise<string> {
    // The main seat's link holds the main agent's actions so far.
    const g = this.driver?.game;
    return g ? currentFragment(g) : "";
  }

  recording(): Promise<{ json: string; name: string; step: number }> | null {
    const g = this.driver?.game;
    if (!g) return null;
    return g.recordingJson().then((json) => {
      const p = this.ctx.params();
      const step = g.lastView.step;
      return { json, name: `${fileStem(p)}-${p.helper}-step${step}.json`, step };
    });
  }

  episode(): { json: Promise<string>; name: string } | null {
    return this.episodeJson ? { json: this.episodeJson, name: `${fileStem(this.ctx.params())}.json` } : null;
  }

  /** The game's view in the page's mode (Watch mode: the planner plays the main agent). */
  private async inMode(g: MainGame): Promise<View> {
    return this.ctx.mode() === "watch" ? (await g.setAutopilot(true)).view : g.lastView;
  }

  /** Makes `g` (with its view `v`) the seat's game and draws it. */
  private show(g: MainGame, v: View): GameDriver {
    const d = new GameDriver(g, this.hooks);
    this.driver = d;
    this.view = v;
    this.episodeJson = g.episodeJson();
    this.episodeJson.catch(() => undefined);
    this.ctx.stage.draw(v);
    this.renderSide(v);
    this.renderBelief(g);
    this.compare.follow(v);
    this.ctx.controlsChanged();
    const p = this.ctx.params();
    signalEpisode(`${p.apartment}/${p.task}/${p.seed}/${p.helper}`);
    return d;
  }

  /** The side panel, the Stop button, the plan's state attributes and (once) the success dialog. */
  private renderSide(v: View): void {
    this.panel.render(v);
    // A choice still waiting in the queue (sent with the next tick) can be stopped too: an
    // older reply that comes back meanwhile must not disable Stop under it.
    this.el.stop.disabled = v.autopilot || !(v.busy || (this.driver?.choicePending() ?? false));
    const data = this.el.svg.dataset;
    data.helper = v.helper;
    data.autopilot = String(v.autopilot);
    data.busy = String(v.busy);
    if (this.success.show(v)) this.ctx.stage.menu.close(false);
  }

  /** The belief panel and the F1 chart, from the game's last reply. */
  private renderBelief(g: MainGame): void {
    this.belief.render(g.lastBelief, g.lastLog);
    this.f1.render(g.lastF1, g.lastView.step);
  }
}
