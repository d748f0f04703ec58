/**
 * The "Task complete" dialog: it opens once per episode, the first time a view says the
 * task is done, with the step count; stepping back before that step lets it open again.
 *
 * @module
 */
import type { View } from "../core/types";
import { steps } from "../core/text";

/** The dialog's elements (the page's ids in brackets). */
export interface SuccessElements {
  /** The dialog (#success). */
  success: HTMLDialogElement;
  /** "n steps" in its title (#success-steps). */
  successSteps: HTMLElement;
  /** Its Close button (#success-close). */
  successClose: HTMLButtonElement;
}

/** The "Task complete" dialog (see the module comment). */
export class SuccessDialog {
  private readonly el: SuccessElements;
  private shown = false;

  constructor(el: SuccessElements) {
    this.el = el;
    el.successClose.addEventListener("click", () => this.close());
  }

  /** Whether it is open. */
  get open(): boolean {
    return this.el.success.open;
  }

  /** Opens it if `v` is a success it has not been shown for; says whether it opened. */
  show(v: View): boolean {
    if (!v.success || this.shown) return false;
    this.shown = true;
    this.el.successSteps.textContent = steps(v.step);
    this.el.success.showModal();
    return true;
  }

  /** Closes it (if open). */
  close(): void {
    if (this.el.success.open) this.el.success.close();
  }

  /** Closes it; it opens again at the next success, unless `shown` (the episode's success was seen already). */
  reset(shown = false): void {
    this.close();
    this.shown = shown;
  }
}
