/**
 * Where the participant's rows and progress are stored, and what the page says while they
 * are: IndexedDB first (a row is durable before the caller takes the next input), then the
 * HTTP sink's outbox; the saving indicator, and at the debrief the completion link once
 * every row is at every sink.
 *
 * @module
 */
import type { Row } from "../core/types";
import type { Progress } from "./db";
import { PostSink, post } from "./outbox";
import { showSaving, type StudyState } from "./screens";
import type { Study } from "./study";

/** The page's saving: rows on their way to IndexedDB, the sink's sending, the indicator. */
export class Saving {
  /** Rows on their way to IndexedDB. */
  private writing = 0;
  /** The debrief's completion link (the protocol's, filled from the study link), or `null`. */
  completion: string | null = null;

  constructor(
    private readonly state: StudyState,
    private readonly box: HTMLElement,
  ) {}

  /** Shows what is still being saved (see {@link showSaving}). */
  render(): void {
    showSaving(this.state, this.writing, this.box, this.completion);
  }

  /** Stores a row (and the progress with it) durably; the caller waits before taking input. */
  async store(s: Study, row: Row, progress?: Progress): Promise<void> {
    this.writing += 1;
    this.render();
    try {
      await s.db.putRow(row, s.postUrls, progress);
      if (progress) s.progress = progress;
      this.state.stored += 1;
    } finally {
      this.writing -= 1;
      // Sending before the count is read again: the debrief must not take the stale count
      // for "all acknowledged".
      if (s.post) {
        this.state.sending = true;
        void s.post.kick();
      }
      this.render();
    }
  }

  /** Stores the participant's progress alone. */
  async saveProgress(s: Study, p: Progress): Promise<void> {
    await s.db.putProgress(p);
    s.progress = p;
  }

  /** Starts the HTTP sink of `s` (its outbox, sent until acknowledged), as `s.post`. */
  send(s: Study): void {
    this.state.sending = true;
    const db = s.db;
    const sink = new PostSink(
      { outbox: () => db.outbox(), delivered: (k) => db.delivered(k), refused: (k, st) => db.refused(k, st), send: post, wait: (ms) => new Promise((r) => setTimeout(r, ms)) },
      (n, sending, refused) => {
        this.state.pending = n;
        this.state.sending = sending;
        this.state.refused = refused;
        this.render();
      },
    );
    s.post = sink;
    // Leaving with rows unsent asks first (they stay in the outbox either way).
    window.addEventListener("beforeunload", (e) => {
      if (sink.pending > 0) {
        e.preventDefault();
        e.returnValue = "";
      }
    });
    void sink.kick();
  }
}
