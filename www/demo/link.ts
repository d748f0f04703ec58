/**
 * What the demo's URL keeps (url-state.ts: the episode, mode, "Compare with" and seat; the
 * Teach card's settings) and the position of a link (`#at=…`), which waits for the next
 * start to replay it. It reads the link once the worker's lists are in, and writes the URL
 * again whenever one of them changes.
 *
 * @module
 */
import type { HelperKind } from "../core/types";
import { readPositionFragment, type Position } from "../core/position";
import { message } from "../core/text";
import type { NopaWorker } from "../worker/client";
import type { TeachPanel } from "./teach";
import { DEFAULTS, readUrlState, writeUrlState, type Catalog, type Mode, type Params, type Role } from "./url-state";

/** The page's link (see the module comment). */
export class PageLink {
  /** The episode shown (the selectors'). */
  params: Params = { ...DEFAULTS };
  mode: Mode = "play";
  /** The helper of the side-by-side game ("Compare with"), or null. */
  compare: HelperKind | null = null;
  /** The position the link opened with, replayed by the next start only. */
  private position: Position | null = null;

  constructor(private readonly teach: TeachPanel) {}

  /**
   * Reads the page's link against `catalog` (the task name is read by Rust in `nw`, as the
   * CLI reads it, paper names included): sets the mode, the compared helper, the Teach
   * settings and the position, and resolves with the episode and seat it names and one
   * notice for each value it could not use.
   */
  async read(nw: NopaWorker, catalog: Catalog): Promise<{ params: Params; role: Role; notices: string[] }> {
    const q = new URLSearchParams(location.search);
    const rawTask = q.get("task");
    const parsedTask = rawTask !== null && rawTask.trim() !== "" ? await nw.parseTask(rawTask) : undefined;
    const link = readUrlState(q, catalog, parsedTask);
    this.teach.readUrl(q);
    const notices = [...link.notices];
    this.readPosition(notices);
    this.mode = link.mode;
    this.compare = link.compare;
    return { params: link.params, role: link.role, notices };
  }

  /**
   * Reads the position in the address bar's fragment for the next start (a position
   * pasted into an open demo changes only the fragment); why it cannot be read goes into
   * `notices`. Says whether there is one.
   */
  readPosition(notices: string[]): boolean {
    try {
      this.position = readPositionFragment(location.hash);
    } catch (e) {
      notices.push(`${message(e)}; the episode starts from step 0`);
    }
    return this.position !== null;
  }

  /** The position to replay, once: later starts get `null`. */
  takePosition(): Position | null {
    const pos = this.position;
    this.position = null;
    return pos;
  }

  /** Writes the URL for the visitor's seat `role`, without a position. */
  write(role: Role): void {
    const u = new URL(location.href);
    // The position (#at=…) is the link's until the episode starts; Copy link writes the one of now.
    u.hash = "";
    writeUrlState(u.searchParams, { params: this.params, mode: this.mode, compare: this.compare, role });
    this.teach.writeUrl(u.searchParams);
    history.replaceState(null, "", u);
  }
}
