/**
 * "Guess the goal": a person in the helper seat composes a guess of the main agent's goal
 * from predicates (count × object class × on/in × container), adds and removes rows, and
 * saves it. The choices are the scene's, from Rust (`GuessOptions`: the goal classes this
 * scene has, how many of each, its goal containers and the relations each allows), and a
 * guess is checked by Rust before it is kept (`checkGuess`, the check of a study's rows);
 * nothing here decides what a goal may be. The box never sees the goal nor a score: scoring
 * waits for the end (`scoreGuesses`), outside it. Shared by the demo's seat, the study page
 * and the jsPsych plugin.
 *
 * {@link GuessDraft} is the composing (plain data, tested without a page); {@link GuessBox}
 * draws it and saves through a {@link GuessSource}, the worker's game.
 *
 * @module
 */
import type { Goal, GoalPred, GuessOptions } from "../core/types";
import { message } from "../core/text";

type GoalClass = GoalPred["obj"];
type Rel = GoalPred["rel"];

/** Where the box gets its choices and its check: the helper seat's game (`SeatGame`). */
export interface GuessSource {
  guessOptions(): Promise<GuessOptions>;
  /** Resolves if the goal could be one of this scene's; rejects naming the predicate otherwise. */
  checkGuess(goal: Goal): Promise<unknown>;
}

/** One predicate being composed. */
export interface GuessRow {
  count: number;
  obj: GoalClass;
  rel: Rel;
  container: number;
}

/** A guess kept by the box: the step it was saved at, its predicates and their words. */
export interface SavedGuess {
  step: number;
  goal: Goal;
  text: string;
}

/** The rows of a guess being composed, kept within the choices Rust offers. */
export class GuessDraft {
  readonly rows: GuessRow[] = [];

  constructor(readonly options: GuessOptions) {}

  /** A new row: the first class, once, at the first container, in its first relation. */
  add(): GuessRow {
    const k = this.options.classes[0];
    const f = this.options.containers[0];
    if (!k || !f) throw new Error("this scene offers nothing to guess");
    const row: GuessRow = { count: 1, obj: k.class, rel: f.rels[0]!, container: f.furniture };
    this.rows.push(row);
    return row;
  }

  remove(i: number): void {
    this.rows.splice(i, 1);
  }

  /**
   * Changes row `i`. A new class keeps the count if the class has that many, else takes its
   * largest; a new container keeps the relation if it allows it, else takes its first.
   */
  set(i: number, change: Partial<GuessRow>): void {
    const r = this.rows[i];
    if (!r) throw new Error(`no row ${i}`);
    Object.assign(r, change);
    const max = this.counts(i).length;
    if (r.count > max) r.count = max;
    const rels = this.rels(i);
    if (!rels.includes(r.rel)) r.rel = rels[0]!;
  }

  /** The counts row `i` may ask: 1 to as many as the scene has of its class. */
  counts(i: number): number[] {
    const k = this.options.classes.find((c) => c.class === this.rows[i]?.obj);
    return Array.from({ length: k?.max_count ?? 0 }, (_, n) => n + 1);
  }

  /** The relations row `i`'s container allows. */
  rels(i: number): Rel[] {
    return this.options.containers.find((f) => f.furniture === this.rows[i]?.container)?.rels ?? [];
  }

  /** The rows as a goal (the episode's own ids). */
  goal(): Goal {
    return { preds: this.rows.map((r) => ({ rel: r.rel, obj: r.obj, container: r.container, count: r.count })) };
  }

  /** "2 plates on the kitchen table", one per row, in the scene's words. */
  text(): string {
    return this.rows.map((r) => predText(this.options, r)).join("; ");
  }
}

/** One predicate in the scene's words. */
export function predText(o: GuessOptions, r: GuessRow): string {
  const k = o.classes.find((c) => c.class === r.obj);
  const f = o.containers.find((c) => c.furniture === r.container);
  const what = k ? (r.count === 1 ? k.one : k.many) : r.obj;
  return `${r.count} ${what} ${r.rel === "on" ? "on" : "in"} the ${f?.label ?? `furniture ${r.container}`}`;
}

/** Checks the draft in Rust; the guess to keep, or the check's words. */
export async function checkDraft(d: GuessDraft, source: GuessSource): Promise<{ ok: true; goal: Goal; text: string } | { ok: false; error: string }> {
  // Read before the check: the draft may change while Rust answers.
  const goal = d.goal();
  const text = d.text();
  try {
    await source.checkGuess(goal);
  } catch (e) {
    return { ok: false, error: message(e) };
  }
  return { ok: true, goal, text };
}

/** What the box asks of its page. */
export interface GuessHooks {
  /** The step the world is at now (a saved guess carries it). */
  step(): number;
  /** A guess was saved (also in {@link GuessBox.saved}). */
  onSave?(g: SavedGuess): void;
}

const FIELDS = ["count", "obj", "rel", "container"] as const;

/**
 * The box: a row of four selects per predicate with a remove button, "Add a predicate",
 * "Save guess", the check's message when it refuses, and the guesses saved so far, newest last.
 */
export class GuessBox {
  /** The guesses saved, oldest first. */
  readonly saved: SavedGuess[] = [];
  private draft: GuessDraft | null = null;
  private saving: Promise<SavedGuess | null> | null = null;
  private readonly rowsEl: HTMLElement;
  private readonly errorEl: HTMLElement;
  private readonly listEl: HTMLOListElement;
  private readonly saveBtn: HTMLButtonElement;
  private readonly addBtn: HTMLButtonElement;
  private enabled = true;
  private busy = false;

  constructor(
    private readonly host: HTMLElement,
    private readonly source: GuessSource,
    private readonly hooks: GuessHooks,
  ) {
    const doc = host.ownerDocument;
    host.classList.add("guess");
    const legend = doc.createElement("p");
    legend.className = "guess-title";
    legend.textContent = "Your guess of your partner's goal";
    this.rowsEl = doc.createElement("div");
    this.rowsEl.className = "guess-rows";
    this.addBtn = button(doc, "Add a predicate", "add");
    this.saveBtn = button(doc, "Save guess", "save");
    this.errorEl = doc.createElement("p");
    this.errorEl.className = "guess-error";
    this.errorEl.setAttribute("role", "alert");
    this.listEl = doc.createElement("ol");
    this.listEl.className = "guess-saved";
    this.listEl.setAttribute("aria-label", "Your saved guesses");
    const actions = doc.createElement("p");
    actions.className = "guess-actions";
    actions.append(this.addBtn, " ", this.saveBtn);
    host.replaceChildren(legend, this.rowsEl, actions, this.errorEl, this.listEl);
    this.addBtn.addEventListener("click", () => {
      this.draft?.add();
      this.render();
    });
    this.saveBtn.addEventListener("click", () => void this.save());
  }

  /** Asks the source for this episode's choices and starts with one row; rejects with the worker's message. */
  async load(): Promise<void> {
    this.draft = new GuessDraft(await this.source.guessOptions());
    this.draft.add();
    this.saved.length = 0;
    this.errorEl.textContent = "";
    this.render();
  }

  /** Whether a guess may be composed and saved now (not once the episode is over). */
  setEnabled(on: boolean): void {
    // Redrawn only on a change: a select the person has open must survive the partner's steps.
    if (on === this.enabled) return;
    this.enabled = on;
    this.render();
  }

  /** The guess being composed, in words. */
  draftText(): string {
    return this.draft?.text() ?? "";
  }

  /** Shows guesses saved before (kept by the page, e.g. across a reload), oldest first. */
  restore(saved: readonly SavedGuess[]): void {
    this.saved.splice(0, this.saved.length, ...saved);
    this.renderSaved();
  }

  /** Drops the guesses saved after step `step` (after a step back: they were of another branch). */
  dropAfter(step: number): void {
    const keep = this.saved.filter((g) => g.step <= step);
    if (keep.length === this.saved.length) return;
    this.saved.splice(0, this.saved.length, ...keep);
    this.renderSaved();
  }

  /** Checks the draft in Rust and keeps it with the step now, or says what is wrong. */
  async save(): Promise<SavedGuess | null> {
    const d = this.draft;
    if (!d || !this.enabled || this.busy) return null;
    this.busy = true;
    this.render();
    const saving = this.saveNow(d);
    this.saving = saving;
    try {
      return await saving;
    } finally {
      this.saving = null;
      this.busy = false;
      this.render();
    }
  }

  /** Resolves once a save under way is kept or refused (at once if none is). */
  async settled(): Promise<void> {
    await this.saving;
  }

  private async saveNow(d: GuessDraft): Promise<SavedGuess | null> {
    // The step of the click, not of the check's answer (the world may play on meanwhile).
    const step = this.hooks.step();
    const r = await checkDraft(d, this.source);
    if (!r.ok) {
      this.errorEl.textContent = `This guess was not saved: ${r.error}`;
      return null;
    }
    const g: SavedGuess = { step, goal: r.goal, text: r.text };
    this.saved.push(g);
    this.errorEl.textContent = "";
    this.renderSaved();
    this.hooks.onSave?.(g);
    return g;
  }

  private render(): void {
    const d = this.draft;
    const doc = this.host.ownerDocument;
    const off = !this.enabled || !d;
    this.addBtn.disabled = off;
    this.saveBtn.disabled = off || this.busy;
    if (!d) {
      this.rowsEl.replaceChildren();
      return;
    }
    this.rowsEl.replaceChildren(
      ...d.rows.map((r, i) => {
        const row = doc.createElement("div");
        row.className = "guess-row";
        row.dataset.row = String(i);
        const sel = (field: (typeof FIELDS)[number], label: string, opts: [string, string][], value: string) => {
          const s = doc.createElement("select");
          s.dataset.field = field;
          s.setAttribute("aria-label", `${label} (predicate ${i + 1})`);
          // Fixed while a save is checked: what is saved is what was shown.
          s.disabled = off || this.busy;
          for (const [v, t] of opts) s.append(Object.assign(doc.createElement("option"), { value: v, textContent: t }));
          s.value = value;
          s.addEventListener("change", () => {
            const v = s.value;
            d.set(i, field === "count" || field === "container" ? { [field]: Number(v) } : { [field]: v });
            this.render();
          });
          return s;
        };
        const k = d.options.classes;
        row.append(
          sel("count", "How many", d.counts(i).map((n) => [String(n), String(n)]), String(r.count)),
          sel("obj", "Object", k.map((c) => [c.class, r.count === 1 ? c.one : c.many]), r.obj),
          sel("rel", "On or in", d.rels(i).map((x) => [x, x === "on" ? "on" : "in"]), r.rel),
          sel("container", "Where", d.options.containers.map((f) => [String(f.furniture), `the ${f.label}`]), String(r.container)),
        );
        const rm = button(doc, "Remove", "remove");
        rm.setAttribute("aria-label", `Remove predicate ${i + 1}`);
        rm.disabled = off;
        rm.addEventListener("click", () => {
          d.remove(i);
          this.render();
        });
        row.append(" ", rm);
        return row;
      }),
    );
  }

  private renderSaved(): void {
    const doc = this.host.ownerDocument;
    this.listEl.replaceChildren(
      ...this.saved.map((g) => {
        const li = doc.createElement("li");
        li.dataset.step = String(g.step);
        li.textContent = `Step ${g.step}: ${g.text}`;
        return li;
      }),
    );
  }
}

function button(doc: Document, text: string, act: string): HTMLButtonElement {
  const b = doc.createElement("button");
  b.type = "button";
  b.textContent = text;
  b.dataset.act = act;
  return b;
}
