// The "Teach" card: sliders and checkboxes for the settings of a NOPA-family helper (K,
// T_prop, w_r, w_c, w_m, the main-agent model's simulations; inverse planning, putting
// things back, handing over, uniform proposals). Changing one calls `onChange` (the page
// restarts the episode with the new options). Only settings that differ from the helper's
// own values go into the options and the URL, so a shared link reproduces the setup; the
// URL is parsed back on load, ignoring invalid values. The ranges are the Rust
// `HelperOptions::validate` ranges (narrowed for the sliders); this module computes no
// world rule, it only says which overrides to send.
import type { HelperId, HelperOptions } from "./nopa";
import { byId } from "./dom";

type NumKey = "k" | "t_prop" | "w_r" | "w_c" | "w_m" | "sims";
type BoolKey = "inverse_planning" | "return_edges" | "offer_edges" | "uniform";
type Key = NumKey | BoolKey;
type Values = { [K in NumKey]: number } & { [K in BoolKey]: boolean };

interface Slider {
  key: NumKey;
  label: string;
  title: string;
  min: number;
  max: number;
  step: number;
}

const SLIDERS: Slider[] = [
  { key: "k", label: "K", title: "hypotheses (particles) per proposal round", min: 1, max: 100, step: 1 },
  { key: "t_prop", label: "T_prop", title: "steps between proposal rounds", min: 1, max: 100, step: 1 },
  { key: "w_r", label: "w_r", title: "weight of the reward (the main agent's cost saved)", min: 0, max: 10, step: 0.5 },
  { key: "w_c", label: "w_c", title: "weight of the helper's own cost", min: 0, max: 10, step: 0.5 },
  { key: "w_m", label: "w_m", title: "weight of disturbing the main agent (moving what it needs)", min: 0, max: 20, step: 0.5 },
  { key: "sims", label: "sims", title: "MCTS simulations of the main-agent model in inverse planning", min: 10, max: 1000, step: 10 },
];

const CHECKS: { key: BoolKey; label: string; title: string }[] = [
  { key: "inverse_planning", label: "Inverse planning", title: "reject hypotheses the main agent's actions contradict" },
  { key: "return_edges", label: "Put back", title: "the helper may put things back where they were" },
  { key: "offer_edges", label: "Hand over", title: "the helper may hand things to the main agent" },
  { key: "uniform", label: "Uniform proposals", title: "propose goals uniformly at random instead of with the GPN" },
];

const KEYS: Key[] = [...SLIDERS.map((s) => s.key), ...CHECKS.map((c) => c.key)];

/** The settings of the paper's NOPA (Rust `GoalInfConfig` / `HelpConfig` defaults). */
const BASE: Values = {
  k: 20,
  t_prop: 15,
  w_r: 1,
  w_c: 1,
  w_m: 5,
  sims: 100,
  inverse_planning: true,
  return_edges: true,
  offer_edges: true,
  uniform: false,
};

/** The NOPA-family helpers and what each changes from {@link BASE} (as `nopa_variant` in Rust). */
const FAMILY: Partial<Record<HelperId, Partial<Values>>> = {
  nopa: {},
  nopa_gpns: {},
  hp_gpn: { inverse_planning: false },
  hp_gpn_gpns: { inverse_planning: false },
  ours_rg: { uniform: true },
  ours_noinvplan: { inverse_planning: false },
  ours_noreturn: { w_m: 0, return_edges: false },
};

/** Whether the Teach settings apply to `h`. */
export function teachable(h: string): boolean {
  return Object.hasOwn(FAMILY, h);
}

/** The helper's own settings (what it runs with when nothing is overridden). */
function defaultsOf(h: HelperId): Values {
  return { ...BASE, ...(FAMILY[h] ?? {}) };
}

function isBool(k: Key): k is BoolKey {
  return CHECKS.some((c) => c.key === k);
}

function fmt(s: Slider, v: number): string {
  return s.step < 1 ? v.toFixed(1) : String(v);
}

export class TeachPanel {
  private readonly root = byId<HTMLElement>("teach");
  private readonly note = byId<HTMLElement>("teach-note");
  private readonly fields = byId<HTMLFieldSetElement>("teach-fields");
  private readonly resetBtn = byId<HTMLButtonElement>("teach-reset");
  private readonly inputs = new Map<Key, HTMLInputElement>();
  private readonly outputs = new Map<NumKey, HTMLOutputElement>();
  /** What the visitor set (kept across helper changes; values equal to the helper's own are dropped). */
  private overrides: Partial<Values> = {};
  private helper: HelperId = "nopa";
  private timer: ReturnType<typeof setTimeout> | null = null;
  private readonly onChange: () => void;

  constructor(onChange: () => void) {
    this.onChange = onChange;
    const grid = byId<HTMLElement>("teach-sliders");
    for (const s of SLIDERS) {
      const id = `teach-${s.key}`;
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
      what.textContent = s.title;
      label.append(name, " ", what);
      const input = document.createElement("input");
      input.type = "range";
      input.id = id;
      input.name = s.key;
      input.min = String(s.min);
      input.max = String(s.max);
      input.step = String(s.step);
      input.dataset.key = s.key;
      const out = document.createElement("output");
      out.htmlFor.add(id);
      out.id = `${id}-out`;
      out.className = "teach-value";
      row.append(label, input, out);
      grid.append(row);
      this.inputs.set(s.key, input);
      this.outputs.set(s.key, out);
      input.addEventListener("input", () => {
        out.textContent = fmt(s, Number(input.value));
      });
      input.addEventListener("change", () => this.set(s.key, Number(input.value)));
    }
    const checks = byId<HTMLElement>("teach-checks");
    for (const c of CHECKS) {
      const id = `teach-${c.key}`;
      const label = document.createElement("label");
      label.className = "teach-check";
      label.title = c.title;
      const input = document.createElement("input");
      input.type = "checkbox";
      input.id = id;
      input.name = c.key;
      input.dataset.key = c.key;
      label.append(input, ` ${c.label}`);
      checks.append(label);
      this.inputs.set(c.key, input);
      input.addEventListener("change", () => this.set(c.key, input.checked));
    }
    this.resetBtn.addEventListener("click", () => {
      if (!Object.keys(this.overrides).length) return;
      this.overrides = {};
      this.show();
      this.fire(0);
    });
  }

  /** Reads the settings in a URL query (invalid ones are ignored). Call before {@link setHelper}. */
  readUrl(q: URLSearchParams): void {
    const o: Partial<Values> = {};
    for (const s of SLIDERS) {
      const raw = q.get(s.key);
      if (raw === null || !/^\d+(\.\d+)?$/.test(raw.trim())) continue;
      const v = Number(raw);
      const steps = (v - s.min) / s.step;
      if (v < s.min || v > s.max || Math.abs(steps - Math.round(steps)) > 1e-9) continue;
      o[s.key] = v;
    }
    for (const c of CHECKS) {
      const raw = q.get(c.key)?.trim().toLowerCase();
      if (raw === "1" || raw === "true") o[c.key] = true;
      else if (raw === "0" || raw === "false") o[c.key] = false;
    }
    this.overrides = o;
  }

  /** The helper the settings are for: enables or disables the controls and shows its values. */
  setHelper(h: HelperId): void {
    this.helper = h;
    this.prune();
    this.show();
  }

  /** The options to create the episode with: only what differs from the helper's own values. */
  options(): HelperOptions {
    if (!teachable(this.helper)) return {};
    return { ...this.overrides };
  }

  /** Adopts the options an episode ran with (an imported recording). */
  adopt(h: HelperId, o: Partial<Record<string, unknown>>): void {
    const next: Partial<Values> = {};
    for (const k of KEYS) {
      const v = o[k];
      if (isBool(k) ? typeof v === "boolean" : typeof v === "number" && Number.isFinite(v)) (next as Record<Key, unknown>)[k] = v;
    }
    this.overrides = next;
    this.setHelper(h);
  }

  /** Puts the non-default settings into `q` (and removes the others). */
  writeUrl(q: URLSearchParams): void {
    for (const k of KEYS) q.delete(k);
    if (!teachable(this.helper)) return;
    for (const k of KEYS) {
      const v = this.overrides[k];
      if (v === undefined) continue;
      q.set(k, typeof v === "boolean" ? (v ? "1" : "0") : String(v));
    }
  }

  private set(k: Key, v: number | boolean): void {
    (this.overrides as Record<Key, number | boolean>)[k] = v;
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

  private prune(): void {
    const d = defaultsOf(this.helper);
    for (const k of KEYS) if (this.overrides[k] === d[k]) delete this.overrides[k];
  }

  private show(): void {
    const on = teachable(this.helper);
    const d = defaultsOf(this.helper);
    // Disabled: the helper's own values (what it runs with); the overrides wait for a NOPA-family helper.
    const set: Partial<Values> = on ? this.overrides : {};
    const v: Values = { ...d, ...set };
    this.fields.disabled = !on;
    this.root.dataset.enabled = String(on);
    this.note.textContent = on
      ? "Changing a setting starts the episode again with it (same apartment, task, seed and helper)."
      : "These settings apply to NOPA and its variants (NOPA, HP_GPN, the Ours ablations, GPN-S); this helper ignores them.";
    for (const s of SLIDERS) {
      const input = this.inputs.get(s.key)!;
      input.value = String(v[s.key]);
      this.outputs.get(s.key)!.textContent = fmt(s, v[s.key]);
      input.classList.toggle("changed", set[s.key] !== undefined);
      input.setAttribute("aria-valuetext", `${fmt(s, v[s.key])}${set[s.key] !== undefined ? "" : " (default)"}`);
    }
    for (const c of CHECKS) {
      const input = this.inputs.get(c.key)!;
      input.checked = v[c.key];
      input.parentElement?.classList.toggle("changed", set[c.key] !== undefined);
    }
    this.resetBtn.disabled = !on || !Object.keys(this.overrides).length;
  }
}
