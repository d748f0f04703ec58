// The "Teach" card: controls for the settings of a helper that takes options (NOPA and
// its variants: K, T_prop, w_r, w_c, w_m, sims, threshold and the ablation toggles;
// AF_GPN: its GoalInf ones). Everything it shows comes from the Rust helper registry
// (`meta().helpers`: which options each helper takes and their defaults) and option specs
// (`meta().options`: label, description, range), so the ranges are the Rust ones.
// Changing a control calls `onChange` (the page restarts the episode with it). Only
// settings that differ from the helper's own values go into the options and the URL, so
// a shared link reproduces the setup; a URL value out of range is reported, not used.
// This module computes no world rule, it only says which overrides to send.
import type { HelperKind, HelperEntry, HelperOptions, OptionSpec } from "../core/types";
import { byId } from "../core/dom";

type Key = keyof HelperOptions;
type Value = number | boolean;
type Values = Partial<Record<Key, Value>>;

/** The step of a numeric control: whole numbers for integer options, halves for weights. */
function stepOf(s: OptionSpec): number {
  return s.range.type === "int" ? 1 : 0.5;
}

function fmt(s: OptionSpec, v: number): string {
  return s.range.type === "float" && !Number.isInteger(v) ? v.toFixed(1) : String(v);
}

/** Why `raw` is not a value of option `s` (`null` if it is one), in the Rust range's words. */
export function invalid(s: OptionSpec, raw: string): string | null {
  const t = raw.trim().toLowerCase();
  switch (s.range.type) {
    case "bool":
      return ["1", "0", "true", "false"].includes(t) ? null : "must be 1 or 0";
    case "int": {
      const { min, max } = s.range;
      return /^-?\d+$/.test(t) && Number(t) >= min && Number(t) <= max ? null : `must be a whole number from ${min} to ${max}`;
    }
    case "float": {
      const { min, max } = s.range;
      const v = Number(t);
      return t !== "" && Number.isFinite(v) && v >= min && v <= max ? null : `must be a number from ${min} to ${max}`;
    }
  }
}

function parse(s: OptionSpec, raw: string): Value {
  const t = raw.trim().toLowerCase();
  return s.range.type === "bool" ? t === "1" || t === "true" : Number(t);
}

export class TeachPanel {
  private readonly root = byId<HTMLElement>("teach");
  private readonly note = byId<HTMLElement>("teach-note");
  private readonly fields = byId<HTMLFieldSetElement>("teach-fields");
  private readonly resetBtn = byId<HTMLButtonElement>("teach-reset");
  private readonly inputs = new Map<Key, HTMLInputElement>();
  private readonly outputs = new Map<Key, HTMLOutputElement>();
  private specs: OptionSpec[] = [];
  private registry = new Map<HelperKind, HelperEntry>();
  /** What the visitor set (kept across helper changes; values equal to the helper's own are dropped). */
  private overrides: Values = {};
  private helper: HelperKind = "nopa";
  private timer: ReturnType<typeof setTimeout> | null = null;
  private readonly onChange: () => void;
  /** URL values that were not used, with why (the page shows them). */
  rejected: string[] = [];

  constructor(onChange: () => void) {
    this.onChange = onChange;
    this.resetBtn.addEventListener("click", () => {
      if (!Object.keys(this.overrides).length) return;
      this.overrides = {};
      this.show();
      this.fire(0);
    });
  }

  /** Builds the controls from the Rust registry and option specs (once, after loading). */
  setRegistry(helpers: HelperEntry[], specs: OptionSpec[]): void {
    this.registry = new Map(helpers.map((h) => [h.kind, h]));
    this.specs = specs;
    const grid = byId<HTMLElement>("teach-sliders");
    const checks = byId<HTMLElement>("teach-checks");
    for (const s of specs) {
      const key = s.key as Key;
      const id = `teach-${key}`;
      const input = document.createElement("input");
      input.id = id;
      input.name = key;
      input.dataset.key = key;
      if (s.range.type === "bool") {
        const label = document.createElement("label");
        label.className = "teach-check";
        label.title = s.description;
        input.type = "checkbox";
        label.append(input, ` ${s.label[0].toUpperCase()}${s.label.slice(1)}`);
        checks.append(label);
        input.addEventListener("change", () => this.set(key, input.checked));
      } else {
        const row = document.createElement("div");
        row.className = "teach-row";
        const label = document.createElement("label");
        label.htmlFor = id;
        label.className = "teach-label";
        const name = document.createElement("span");
        name.className = "teach-name";
        name.textContent = s.label;
        const what = document.createElement("span");
        what.className = "teach-what";
        what.textContent = s.description;
        label.append(name, " ", what);
        // Integer options are sliders over the whole Rust range; weights (±1000) are
        // number fields with the same range, which a slider could not make usable.
        input.type = s.range.type === "int" ? "range" : "number";
        input.min = String(s.range.min);
        input.max = String(s.range.max);
        input.step = String(stepOf(s));
        const out = document.createElement("output");
        out.htmlFor.add(id);
        out.id = `${id}-out`;
        out.className = "teach-value";
        row.append(label, input, out);
        grid.append(row);
        this.outputs.set(key, out);
        input.addEventListener("input", () => {
          out.textContent = fmt(s, Number(input.value));
        });
        input.addEventListener("change", () => {
          if (invalid(s, input.value) === null) this.set(key, Number(input.value));
          else this.show();
        });
      }
      this.inputs.set(key, input);
    }
  }

  /** Reads the settings in a URL query; values out of range go to {@link rejected}. Call after {@link setRegistry}. */
  readUrl(q: URLSearchParams): void {
    const o: Values = {};
    this.rejected = [];
    for (const s of this.specs) {
      const raw = q.get(s.key);
      if (raw === null) continue;
      const why = invalid(s, raw);
      if (why) this.rejected.push(`${s.key}=${raw} ${why}; the helper's own value is used`);
      else o[s.key as Key] = parse(s, raw);
    }
    this.overrides = o;
  }

  /** The helper the settings are for: enables the controls it takes and shows its values. */
  setHelper(h: HelperKind): void {
    this.helper = h;
    this.prune();
    this.show();
  }

  /** Whether the helper shown takes option `k` (e.g. "inverse_planning"). */
  takesOption(k: string): boolean {
    return this.takes(k as Key);
  }

  /** Drops every setting the visitor made (the helper's own values again), without restarting. */
  clear(): void {
    this.overrides = {};
    this.show();
  }

  private takes(k: Key): boolean {
    return this.registry.get(this.helper)?.options.includes(k) ?? false;
  }

  /** Whether the helper takes any option. */
  private teachable(): boolean {
    return (this.registry.get(this.helper)?.options.length ?? 0) > 0;
  }

  /** The options to create the episode with: only what the helper takes and differs from its own values. */
  options(): HelperOptions {
    const o: Record<string, Value> = {};
    for (const [k, v] of Object.entries(this.overrides) as [Key, Value][]) if (this.takes(k)) o[k] = v;
    return o as HelperOptions;
  }

  /** Adopts the options an episode ran with (an imported recording). */
  adopt(h: HelperKind, o: Partial<Record<string, unknown>>): void {
    const next: Values = {};
    for (const s of this.specs) {
      const v = o[s.key];
      if (s.range.type === "bool" ? typeof v === "boolean" : typeof v === "number" && Number.isFinite(v)) next[s.key as Key] = v as Value;
    }
    this.overrides = next;
    this.setHelper(h);
  }

  /** Puts the non-default settings the helper takes into `q` (and removes the others). */
  writeUrl(q: URLSearchParams): void {
    for (const s of this.specs) q.delete(s.key);
    for (const [k, v] of Object.entries(this.options())) q.set(k, typeof v === "boolean" ? (v ? "1" : "0") : String(v));
  }

  private set(k: Key, v: Value): void {
    this.overrides[k] = v;
    this.prune();
    this.show();
    this.fire(250);
  }

  /** Restarts soon: a burst of key presses on a slider restarts once. */
  private fire(ms: number): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      this.onChange();
    }, ms);
  }

  private defaults(): HelperOptions {
    return this.registry.get(this.helper)?.defaults ?? {};
  }

  private prune(): void {
    const d = this.defaults();
    for (const k of Object.keys(this.overrides) as Key[]) if (this.overrides[k] === d[k]) delete this.overrides[k];
  }

  private show(): void {
    const on = this.teachable();
    const d = this.defaults();
    this.fields.disabled = !on;
    this.root.dataset.enabled = String(on);
    const info = this.registry.get(this.helper);
    // The paper's names (K, T_prop, w_r …) from the registry, not the URL keys.
    const names = (info?.options ?? []).map((k) => this.specs.find((s) => s.key === k)?.label ?? k);
    this.note.textContent = on
      ? `Changing a setting starts the episode again with it (same apartment, task, seed and helper). ${info?.label ?? this.helper} takes: ${names.join(", ")}.`
      : `${info?.label ?? this.helper} takes no settings; they apply to NOPA and its variants, and some to AF_GPN.`;
    // Options this helper does not take show NOPA's values, greyed out.
    const base = this.registry.get("nopa")?.defaults ?? {};
    for (const s of this.specs) {
      const k = s.key as Key;
      const input = this.inputs.get(k)!;
      const mine = this.takes(k);
      const set = mine ? this.overrides[k] : undefined;
      const v = set ?? (mine ? d[k] : base[k]);
      input.disabled = !mine;
      if (s.range.type === "bool") {
        input.checked = Boolean(v);
        input.parentElement?.classList.toggle("changed", set !== undefined);
      } else {
        const n = Number(v ?? 0);
        input.value = String(n);
        this.outputs.get(k)!.textContent = fmt(s, n);
        input.classList.toggle("changed", set !== undefined);
        input.setAttribute("aria-valuetext", `${fmt(s, n)}${set !== undefined ? "" : " (default)"}`);
      }
    }
    this.resetBtn.disabled = !on || !Object.keys(this.options()).length;
  }
}
