/**
 * The episode selectors: apartment, task, seed and helper (changing one, or submitting
 * the form, asks for a restart) and the "Compare with" helper. Their options are the
 * worker's `meta` lists, which also make the {@link Catalog} that URL values are checked
 * against.
 *
 * @module
 */
import type { HelperEntry } from "../core/types";
import type { Meta } from "../core/meta";
import { DEFAULTS, MAX_SEED, helperOf, seedOfField, type Catalog, type Params } from "./url-state";

/** The elements of the selectors (the page's ids in brackets). */
export interface FormElements {
  /** The form with the apartment, task and seed, and a submit button (#episode). */
  form: HTMLFormElement;
  apartment: HTMLSelectElement;
  task: HTMLSelectElement;
  seed: HTMLInputElement;
  helper: HTMLSelectElement;
  /** "Compare with" (#compare-with): "" for no comparison. */
  compareWith: HTMLSelectElement;
}

/** How a helper is named in the selectors: "NOPA: infers the goal". */
export function helperTitle(h: HelperEntry): string {
  return `${h.label}: ${h.description}`;
}

/** The episode selectors (see the module comment). */
export class EpisodeForm {
  private readonly el: FormElements;
  private catalog: Catalog = { apartmentCount: 0, tasks: [], helpers: [] };

  constructor(el: FormElements) {
    this.el = el;
  }

  /** From now on, a change of a selector or a submit calls `onRestart`. */
  listen(onRestart: () => void): void {
    const el = this.el;
    el.form.addEventListener("submit", (e) => {
      e.preventDefault();
      onRestart();
    });
    for (const s of [el.apartment, el.task, el.seed, el.helper]) s.addEventListener("change", onRestart);
  }

  /** Fills the selectors from the worker's lists; returns what is valid. */
  fill(meta: Meta): Catalog {
    const hs: HelperEntry[] = meta.helpers;
    this.catalog = { apartmentCount: meta.apartments.length, tasks: meta.tasks, helpers: hs.map((h) => h.kind) };
    const el = this.el;
    el.apartment.replaceChildren(
      ...meta.apartments.map((a) => new Option(`${a.id} (${a.split === "test" ? "test" : "train"})`, String(a.id))),
    );
    el.task.replaceChildren(...meta.tasks.map((t) => new Option(t.title, t.id)));
    el.helper.replaceChildren(...hs.map((h) => new Option(helperTitle(h), h.kind)));
    el.compareWith.replaceChildren(new Option("— (no comparison)", ""), ...hs.map((h) => new Option(helperTitle(h), h.kind)));
    return this.catalog;
  }

  /** Shows the episode `p`. */
  show(p: Params): void {
    this.el.apartment.value = String(p.apartment);
    this.el.task.value = p.task;
    this.el.seed.value = String(p.seed);
    this.shownSeed = this.el.seed.value;
    this.el.helper.value = p.helper;
  }

  /** The episode the selectors show (the options are valid ids; a bad seed or helper takes the default). */
  read(): Params {
    return {
      apartment: Number(this.el.apartment.value),
      task: this.el.task.value as Params["task"],
      seed: seedOfField(this.el.seed.value),
      helper: helperOf(this.el.helper.value, this.catalog.helpers) ?? DEFAULTS.helper,
    };
  }

  /**
   * As {@link read}, with a notice for a Seed box value that is not a seed (naming it and
   * the seed used instead).
   */
  readChecked(): { params: Params; notices: string[] } {
    const params = this.read();
    const raw = this.el.seed.value;
    const notices: string[] = [];
    // A number input reports "" for text it cannot read; validity tells those apart from an empty box.
    const shown = raw === "" ? (this.el.seed.validity.badInput ? "(not a number)" : "(empty)") : raw;
    if (String(params.seed) !== raw.trim()) notices.push(`Seed ${shown} is not a seed (a whole number from 0 to ${MAX_SEED}); seed ${params.seed} is used`);
    // One edit can ask twice (change, then submit): the second read sees the seed already
    // corrected by show(), and keeps the first read's notice until it has been shown.
    if (notices.length) this.carry = notices;
    else if (raw === this.shownSeed) return { params, notices: this.carry };
    else this.carry = [];
    return { params, notices };
  }

  /** The form's notices have been shown: forget them. */
  noticesShown(): void {
    this.carry = [];
  }

  private carry: string[] = [];
  private shownSeed = "";

  /** The "Compare with" helper, or `null`. */
  get compareWith(): Params["helper"] | null {
    return helperOf(this.el.compareWith.value, this.catalog.helpers);
  }

  set compareWith(h: Params["helper"] | null) {
    this.el.compareWith.value = h ?? "";
  }
}
