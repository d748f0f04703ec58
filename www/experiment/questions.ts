/**
 * The questions after a trial, as the protocol lists them: a Likert scale (radio buttons
 * from `min` to `max` between its two end labels) or free text, and what was answered.
 *
 * @module
 */
import type { Answer, Question } from "../core/types";

/** The field of question `q` (the `i`-th). */
export function questionField(q: Question, i: number): HTMLElement {
  const box = document.createElement("fieldset");
  box.className = "question";
  const legend = document.createElement("legend");
  legend.textContent = q.text;
  box.appendChild(legend);
  if (q.kind === "likert") {
    const scale = document.createElement("div");
    scale.className = "likert";
    const left = document.createElement("span");
    left.className = "likert-end";
    left.textContent = q.left;
    scale.appendChild(left);
    for (let v = q.min; v <= q.max; v++) {
      const l = document.createElement("label");
      const r = document.createElement("input");
      r.type = "radio";
      r.name = `q${i}`;
      r.value = String(v);
      r.dataset.q = q.id;
      l.append(r, String(v));
      scale.appendChild(l);
    }
    const right = document.createElement("span");
    right.className = "likert-end";
    right.textContent = q.right;
    scale.appendChild(right);
    box.appendChild(scale);
  } else {
    const t = document.createElement("textarea");
    t.name = `q${i}`;
    t.rows = 3;
    t.maxLength = 2000;
    t.dataset.q = q.id;
    box.appendChild(t);
  }
  return box;
}

/** Puts `answers` (by question id) back into `form`: a draft kept across a reload or a step back in history. */
export function fillAnswers(form: HTMLFormElement, qs: Question[], answers: Record<string, Answer>): void {
  qs.forEach((q, i) => {
    const a = answers[q.id];
    if (a === undefined) return;
    if (q.kind === "likert") {
      const r = form.querySelector<HTMLInputElement>(`input[name="q${i}"][value="${Number(a)}"]`);
      if (r) r.checked = true;
    } else {
      const t = form.querySelector<HTMLTextAreaElement>(`textarea[name="q${i}"]`);
      if (t) t.value = String(a);
    }
  });
}

/** Where a trial's unsent answers wait (this tab and its history; gone once the trial's row is stored). */
export function draftKey(study: string, participant: string, session: string, trialIndex: number): string {
  return `nopa-draft/${study}/${participant}/${session}/${trialIndex}`;
}

/** The answers given in `form`, by question id, and the texts of required questions left open. */
export function readAnswers(form: HTMLFormElement, qs: Question[]): { answers: Record<string, Answer>; missing: string[] } {
  const answers: Record<string, Answer> = {};
  const missing: string[] = [];
  qs.forEach((q, i) => {
    if (q.kind === "likert") {
      const c = form.querySelector<HTMLInputElement>(`input[name="q${i}"]:checked`);
      if (c) answers[q.id] = Number(c.value);
      else missing.push(q.text);
    } else {
      const v = form.querySelector<HTMLTextAreaElement>(`textarea[name="q${i}"]`)?.value.trim() ?? "";
      if (v) answers[q.id] = v;
      else if (q.required) missing.push(q.text);
    }
  });
  return { answers, missing };
}
