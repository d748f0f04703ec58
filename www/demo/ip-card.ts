/**
 * The Teach card's note on inverse planning: why turning it off can raise the F1 early on,
 * a button that measures both settings on the episode shown (in a worker of its own:
 * ip-measure.ts), and a one-click shipped episode where turning it off lowers the F1.
 * Every figure shown is the worker's; the card only compares them.
 *
 * @module
 */
import { byId } from "../core/dom";
import type { HelperOptions } from "../core/types";
import { message } from "../core/text";
import { f1At, measureInversePlanning, type InversePlanningRuns, type MeasuredEpisode } from "./ip-measure";

/**
 * A shipped episode where NOPA without inverse planning ends with the lower F1, the planner
 * playing the main agent: about even at step 5, far lower from step 10 to 30, still lower
 * at 40 (e2e/phone.test.mjs checks that it still ends lower).
 */
export const IP_CASE: Readonly<MeasuredEpisode> = Object.freeze({ apartment: 5, task: "setup_table", seed: 1, helper: "nopa" });

/** How many steps each run plays at most, and the steps whose F1 the table shows. */
export const IP_STEPS = 40;
const SHOWN = [5, 10, 20, 30, 40];

export class InversePlanningCard {
  private readonly measureBtn = byId<HTMLButtonElement>("ip-measure");
  private readonly caseBtn = byId<HTMLButtonElement>("ip-case");
  private readonly status = byId<HTMLElement>("ip-status");
  private readonly table = byId<HTMLTableElement>("ip-table");
  private token = 0;

  /**
   * @param episode the episode shown now (with its helper)
   * @param options the card's other settings for that helper
   * @param showCase starts {@link IP_CASE} on the page with the helper's own settings
   */
  constructor(
    private readonly workerUrl: URL,
    private readonly episode: () => MeasuredEpisode,
    private readonly options: () => HelperOptions,
    private readonly showCase: (ep: MeasuredEpisode) => Promise<void>,
  ) {
    this.measureBtn.addEventListener("click", () => void this.measure(this.episode()));
    this.caseBtn.addEventListener("click", () => {
      void this.showCase(IP_CASE).then(() => this.measure(IP_CASE));
    });
  }

  /** Enables measuring for helpers that infer a goal with inverse planning (NOPA and its variants). */
  setEnabled(on: boolean): void {
    this.measureBtn.disabled = !on;
  }

  private async measure(ep: MeasuredEpisode): Promise<void> {
    const token = ++this.token;
    const root = this.table.closest("details");
    if (root) root.open = true;
    this.table.hidden = true;
    delete this.table.dataset.done;
    this.measureBtn.disabled = true;
    this.caseBtn.disabled = true;
    this.status.textContent = "Measuring: the planner plays this episode twice in a second worker…";
    try {
      const runs = await measureInversePlanning(this.workerUrl, ep, this.options(), IP_STEPS, (run, step) => {
        if (token === this.token) this.status.textContent = `Measuring: inverse planning ${run}, step ${step} of ${IP_STEPS}…`;
      });
      if (token !== this.token) return;
      this.show(ep, runs);
    } catch (e) {
      if (token === this.token) this.status.textContent = `Could not measure: ${message(e)}`;
    } finally {
      if (token === this.token) {
        this.measureBtn.disabled = false;
        this.caseBtn.disabled = false;
      }
    }
  }

  private show(ep: MeasuredEpisode, runs: InversePlanningRuns): void {
    const n = Math.max(runs.on.length, runs.off.length);
    const cols = SHOWN.filter((s) => s <= n);
    if (!cols.includes(n) && n > 0) cols.push(n);
    const row = (head: string, series: number[], key: string): HTMLTableRowElement => {
      const tr = document.createElement("tr");
      tr.dataset.run = key;
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = head;
      tr.append(th);
      for (const s of cols) {
        const td = document.createElement("td");
        const v = f1At(series, s);
        td.dataset.step = String(s);
        td.dataset.f1 = v === null ? "" : String(v);
        td.textContent = v === null ? "—" : v.toFixed(2);
        tr.append(td);
      }
      return tr;
    };
    const head = document.createElement("tr");
    const corner = document.createElement("th");
    corner.scope = "col";
    corner.textContent = "F1 (of 1) after";
    head.append(corner, ...cols.map((s) => Object.assign(document.createElement("th"), { scope: "col", textContent: `step ${s}` })));
    this.table.replaceChildren(head, row("inverse planning on", runs.on, "on"), row("off", runs.off, "off"));
    this.table.hidden = false;
    this.table.dataset.done = `${ep.apartment}/${ep.task}/${ep.seed}`;
    this.status.textContent = verdict(runs, cols);
  }
}

/** What the two runs show, in words, from the worker's figures. */
function verdict(runs: InversePlanningRuns, cols: number[]): string {
  const last = cols[cols.length - 1];
  if (last === undefined) return "Neither run played a step.";
  const early = cols.find((s) => (f1At(runs.off, s) ?? 0) > (f1At(runs.on, s) ?? 0));
  const onEnd = f1At(runs.on, last) ?? 0;
  const offEnd = f1At(runs.off, last) ?? 0;
  const end =
    offEnd < onEnd
      ? `by step ${last} turning it off lowers the F1 (${offEnd.toFixed(2)} against ${onEnd.toFixed(2)})`
      : offEnd > onEnd
        ? `by step ${last} it is still higher without (${offEnd.toFixed(2)} against ${onEnd.toFixed(2)}): here the rejections did not pay off`
        : `by step ${last} both are at ${onEnd.toFixed(2)}`;
  const start = early !== undefined ? `Without inverse planning the F1 is higher at step ${early}; ` : "";
  return `${start}${start ? end : end.charAt(0).toUpperCase() + end.slice(1)}. The planner played you in both runs, ${IP_STEPS} steps at most.`;
}
