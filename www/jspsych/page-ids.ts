/**
 * The ids a page load gives each of its trials: its session (in every row and `row_id`, so
 * two loads never share a key) and, for a timeline that names no participant, an anonymous
 * participant (so row ids stay unique across loads). Each is drawn when first asked for and
 * kept for the page's life: one of each per page load.
 *
 * @module
 */
import { newSessionId } from "../trial/session-id";

class PageIds {
  private sessionId: string | null = null;
  private participantId: string | null = null;

  /** This page load's session id. */
  session(): string {
    this.sessionId ??= newSessionId(crypto.getRandomValues(new Uint8Array(12)));
    return this.sessionId;
  }

  /** This page load's participant id when the timeline gives none ("anon-" and 12 hex digits). */
  anonymous(): string {
    if (!this.participantId) {
      const b = crypto.getRandomValues(new Uint8Array(6));
      this.participantId = "anon-" + Array.from(b, (x) => x.toString(16).padStart(2, "0")).join("");
    }
    return this.participantId;
  }
}

/** The page's ids, shared by every O-WAH trial it runs. */
export const PAGE_IDS = new PageIds();
