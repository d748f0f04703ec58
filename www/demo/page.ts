/**
 * The demo page: the episode (kept in the URL so a link reproduces it: url-state.ts), the
 * mode and the seat, and the controller of that seat ({@link SeatController}: the main
 * agent's, main-seat.ts, or the helper's, helper-seat.ts), which gets every press about the
 * game. Switching seats switches controllers; the game itself lives in a Web Worker
 * (worker/client.ts) and the page never plans. The Teach card (teach.ts) restarts the
 * episode with other settings; "Compare with" (compare.ts) runs a second game beside it.
 *
 * @module
 */
import type { Entity } from "../core/types";
import { message, steps } from "../core/text";
import { wireEntityButtons, wirePlan } from "../plan/input";
import { NopaWorker } from "../worker/client";
import { Compare } from "./compare";
import type { SeatController } from "./controller";
import type { DemoElements } from "./elements";
import { EpisodeForm, helperTitle } from "./episode-form";
import { HelperSeatController } from "./helper-seat";
import { wireHowto } from "./howto";
import { InversePlanningCard } from "./ip-card";
import { PageLink } from "./link";
import { MainSeatController, type MainContext } from "./main-seat";
import { ModeControls } from "./mode-controls";
import { showUnused } from "./notice";
import { PlanStage } from "./plan-stage";
import { copyLink, externalHelper, recordingOptions, recordingParams, wireFiles } from "./share";
import { SuccessDialog } from "./success";
import { TeachPanel } from "./teach";
import type { Catalog, Mode, Params, Role } from "./url-state";

/** How an episode is started: Watch mode plays on at once (`run`); the values of the link and form not used. */
interface StartOptions {
  run?: boolean;
  notices?: string[];
  formNotices?: string[];
}

/** The demo page (see the module comment). */
export class DemoPage {
  private readonly ui: DemoElements["ui"];
  private readonly svg: SVGSVGElement;
  private readonly stage: PlanStage;
  private readonly form: EpisodeForm;
  private readonly controls: ModeControls;
  private readonly success: SuccessDialog;
  private readonly teach: TeachPanel;
  private readonly compare: Compare;
  private readonly main: MainSeatController;
  private readonly seats: Record<Role, SeatController>;
  /** The controller of the visitor's seat. */
  private ctl: SeatController;
  private readonly link: PageLink;
  private nw: NopaWorker | null = null;
  private speed = 4;
  private catalog: Catalog = { apartmentCount: 7, tasks: [], helpers: ["nopa"] };
  /** Bumped by every start and import, so replies for an older episode are dropped. */
  private startToken = 0;

  /** @param workerUrl the worker script, next to the page's bundle */
  constructor(el: DemoElements, private readonly workerUrl: URL) {
    const ui = el.ui;
    this.ui = ui;
    this.svg = el.stage.svg;
    this.success = new SuccessDialog(ui);
    this.stage = new PlanStage(el.stage, (c) => this.ctl.choose(c), () => this.success.open);
    this.form = new EpisodeForm(ui);
    this.controls = new ModeControls(ui);
    this.teach = new TeachPanel(() => void this.start(this.link.params, { run: this.ctl.running }));
    this.link = new PageLink(this.teach);
    this.compare = new Compare(() => this.speed, workerUrl);
    const ctx: MainContext = {
      stage: this.stage,
      params: () => this.link.params,
      mode: () => this.link.mode,
      speed: () => this.speed,
      status: (text) => this.status(text),
      controlsChanged: () => this.renderTransport(),
      teachOptions: () => this.teach.options(),
      compareWith: () => this.link.compare,
      setMode: (m) => this.setMode(m),
    };
    this.main = new MainSeatController(ctx, el.main, this.compare, this.success);
    this.seats = { main: this.main, helper: new HelperSeatController(ctx, el.helper, workerUrl) };
    this.ctl = this.main;
    // The Teach card's inverse-planning note: measures the episode shown (NOPA's if its helper has no inverse planning).
    const teach = this.teach;
    new InversePlanningCard(
      workerUrl,
      () => ({ ...this.link.params, helper: teach.takesOption("inverse_planning") ? this.link.params.helper : "nopa" }),
      () => (teach.takesOption("inverse_planning") ? teach.options() : {}),
      (ep) => {
        teach.clear();
        return this.start({ ...this.link.params, ...ep });
      },
    );
  }

  /** Loads the worker and its lists, reads the link and starts its episode. */
  async run(): Promise<void> {
    const ui = this.ui;
    this.status("Loading…");
    wireHowto(ui.howto, () => this.redrawPlan());
    const nw = NopaWorker.start(this.workerUrl);
    this.nw = nw;
    window.nopaClient = nw;
    const info = await nw.ready;
    window.nopaWorker = info.inWorker;
    document.body.dataset.engine = info.inWorker ? "worker" : "other";
    ui.engine.textContent = info.inWorker ? "the game runs in a Web Worker" : "the game runs off the page";
    const meta = await nw.meta();
    this.catalog = this.form.fill(meta);
    this.compare.setTitles(meta.helpers.map((h) => ({ id: h.kind, title: helperTitle(h) })));
    this.teach.setRegistry(meta.helpers, meta.options);
    this.wire();
    const link = await this.link.read(nw, this.catalog);
    this.switchTo(link.role);
    this.renderRole();
    this.form.compareWith = this.link.compare;
    await this.start(link.params, { notices: link.notices });
    window.nopaReady = true;
    // For `scripts`/benchmarks: when the first plan was drawn (never asserted in tests).
    performance.mark("nopa-first-plan");
    document.body.classList.add("ready");
  }

  /** A line for the status bar. */
  status(text: string): void {
    if (this.ui.status.textContent !== text) this.ui.status.textContent = text;
  }

  /**
   * Starts an episode in the worker (replacing the current one) in the visitor's seat and
   * draws it. In Watch mode it starts paused, unless `run`. `notices` (about the link) and
   * `formNotices` (about the form's values) go into the status line and the notice.
   */
  private async start(p: Params, { run = false, notices = [], formNotices = [] }: StartOptions = {}): Promise<void> {
    const token = ++this.startToken;
    this.stage.menu.close(false);
    this.success.reset();
    this.link.params = p;
    this.form.show(p);
    this.teach.setHelper(p.helper);
    this.writeUrl();
    // Anything queued was meant for the old episode; its driver drops the replies.
    this.forget();
    const nw = this.nw;
    if (!nw) return;
    const more = await this.ctl.start({
      nw,
      params: p,
      run,
      live: () => token === this.startToken,
      takePosition: () => this.link.takePosition(),
    });
    if (more) this.showUnused([...notices, ...more], formNotices);
  }

  /** The link's and the form's values that were not used, in the notice (the status line says where). */
  private showUnused(notices: string[], formNotices: string[]): void {
    showUnused(this.ui.notice, { link: [...notices, ...this.teach.rejected], form: formNotices }, (t) => this.status(t));
    this.form.noticesShown();
    // Said once: a restart later uses the values shown.
    this.teach.rejected = [];
  }

  /** Drops the current game on the page's side. */
  private forget(): void {
    this.ctl.forget();
    this.renderTransport();
  }

  /**
   * Replays an exported recording in the worker (every state hash is checked there) and
   * makes it the current episode, in the main agent's seat (goal and belief included);
   * shows the worker's message in the page if it fails.
   */
  private async importRecording(json: string, name: string): Promise<void> {
    const nw = this.nw;
    if (!nw) return;
    if (externalHelper(json)) {
      this.importFailed(`Could not import ${name}: it is a recording of the helper seat (a person played the helper), which the demo does not replay yet.`);
      return;
    }
    const token = ++this.startToken;
    this.main.hold();
    this.stage.menu.close(false);
    this.success.close();
    this.ui.importError.hidden = true;
    this.status(`Replaying ${name}…`);
    const r = await this.main.replay(nw, json).catch((e: unknown) => {
      if (token === this.startToken) {
        this.importFailed(`Could not import ${name}: ${message(e)}`);
        this.status(`Could not import ${name}.`);
        // The current episode goes on as before.
        this.main.resume();
      }
      return null;
    });
    if (!r || token !== this.startToken) return;
    if (this.switchTo("main")) this.renderRole();
    this.forget();
    // The episode's apartment, task and seed go into the selectors and the URL.
    const p = recordingParams(json, r.view, this.catalog);
    if (p) {
      this.link.params = p;
      this.form.show(p);
      this.teach.adopt(p.helper, recordingOptions(json));
      this.writeUrl();
    }
    this.success.reset(r.view.success);
    this.main.adopt(r, p);
    this.status(`Imported ${name}: ${steps(r.view.step)} replayed, every state hash matches.`);
  }

  /** Says under the import button why an import failed. */
  private importFailed(text: string): void {
    this.ui.importError.textContent = text;
    this.ui.importError.hidden = false;
  }

  /** Makes the controller of seat `r` the page's; says whether it changed. */
  private switchTo(r: Role): boolean {
    const next = this.seats[r];
    if (next === this.ctl) return false;
    this.ctl.leave();
    this.ctl = next;
    next.enter();
    return true;
  }

  /** Switches the visitor's seat; the same episode starts again in it. */
  private setRole(r: Role): void {
    if (!this.switchTo(r)) return;
    this.renderRole();
    void this.start(this.link.params);
  }

  /** Switches between Play (the visitor) and Watch (the planner plays the main agent); the episode goes on. */
  private setMode(m: Mode): void {
    if (m === this.link.mode) return;
    this.link.mode = m;
    this.writeUrl();
    this.stage.menu.close(false);
    this.ctl.setMode(m);
    this.renderMode();
  }

  /** Shows the seat: the switch, the body's signal, what the agents are called. */
  private renderRole(): void {
    const r = this.ctl.role;
    this.ui.roleMain.setAttribute("aria-pressed", String(r === "main"));
    this.ui.roleHelper.setAttribute("aria-pressed", String(r === "helper"));
    document.body.dataset.role = r;
    this.stage.plan.names = this.ctl.names;
    this.renderMode();
  }

  /** Shows the mode: the switch, Watch mode's buttons or Stop and Wait, the words that depend on it. */
  private renderMode(): void {
    // A seat without Watch mode (the helper's: the planner always plays the partner) shows Play.
    const watch = this.link.mode === "watch" && this.ctl.watches;
    this.controls.showMode(watch ? "watch" : "play");
    document.body.classList.toggle("watching", watch);
    this.ui.youWho.textContent = watch ? "the main agent: the planner plays it (watch mode)" : "the main agent: you choose its actions";
    this.ui.playAgain.textContent = watch ? "Watch again" : "Play again";
    this.renderTransport();
  }

  /** Enables what can be pressed now. */
  private renderTransport(): void {
    this.controls.showTransport(this.ctl.transport());
    this.ui.exportRec.disabled = !this.ctl.exportable;
  }

  /** Draws the plan again at the size its box has now (the layout around it changed). */
  private redrawPlan(): void {
    const v = this.ctl.planView();
    if (v) this.stage.draw(v);
  }

  /** Writes the URL for the seat shown. */
  private writeUrl(): void {
    this.link.write(this.ctl.role);
  }

  /** Wires the plan, the form and every button (once the worker's lists are in). */
  private wire(): void {
    const ui = this.ui;
    const open = (entity: Entity, anchor: DOMRect) => void this.ctl.openMenu(entity, anchor);
    // G goes through what the goal needs: in the seats that are told it.
    wirePlan(this.svg, this.stage.plan, open, () => this.ctl.goalKeys());
    wireEntityButtons(ui.youHolds, open);
    this.form.listen(() => {
      const { params: p, notices } = this.form.readChecked();
      void this.start(p, { formNotices: notices });
    });
    this.controls.listen({
      setMode: (m) => this.setMode(m),
      play: () => this.ctl.play(),
      pause: () => this.ctl.pause(),
      stepOnce: () => this.ctl.stepOnce(),
      stop: () => this.ctl.stop(),
      // The world waits while you decide; Wait lets one step pass (the other agent acts, you do not).
      wait: () => this.ctl.wait(),
      stepBack: () => this.ctl.stepBack(),
      setSpeed: (s) => {
        this.speed = s;
        this.stage.plan.stepMs = Math.min(400, 1000 / s);
      },
    });
    ui.roleMain.addEventListener("click", () => this.setRole("main"));
    ui.roleHelper.addEventListener("click", () => this.setRole("helper"));
    ui.playAgain.addEventListener("click", () => void this.start(this.link.params, { run: this.link.mode === "watch" }));
    ui.nextSeed.addEventListener("click", () => void this.start({ ...this.link.params, seed: (this.link.params.seed + 1) >>> 0 }, { run: this.link.mode === "watch" }));
    document.querySelectorAll<HTMLButtonElement>("[data-action=restart]").forEach((b) => b.addEventListener("click", () => void this.start(this.link.params)));
    ui.compareWith.addEventListener("change", () => {
      this.link.compare = this.form.compareWith;
      this.writeUrl();
      this.ctl.setCompare(this.link.params, this.link.compare);
    });
    ui.copyLink.addEventListener("click", async () => {
      this.writeUrl();
      const at = await this.ctl.fragment().catch((e: unknown) => {
        this.status(`The link has no position: ${message(e)}`);
        return "";
      });
      void copyLink(location.href + at, ui.linkField, ui.linkNote);
    });
    wireFiles(ui, {
      recording: () => this.ctl.recording(),
      episode: () => this.ctl.episode(),
      replay: (json, name) => this.importRecording(json, name),
      status: (t) => this.status(t),
    });
    // A position pasted into the address bar of an open demo changes only the fragment: no reload.
    window.addEventListener("hashchange", () => {
      const notices: string[] = [];
      if (this.link.readPosition(notices) || notices.length) void this.start(this.link.params, { notices });
    });
    this.stage.followResize(() => this.ctl.planView());
  }
}
