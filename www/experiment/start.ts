/**
 * Opening a study from the page's link: the protocol (checked in the worker by the Rust code
 * of `owah protocol check`), what must hold before consent (every collector reachable under
 * the page's CSP, a completion link the study link can fill, a usable participant number and
 * id, a store in this browser), then consent, or (a reload) straight on where it stopped.
 * Anything that fails is an error on screen, with nothing recorded.
 *
 * @module
 */
import { byId } from "../core/dom";
import type { CheckedProtocol } from "../core/study";
import { message } from "../core/text";
import type { NopaWorker } from "../worker/client";
import { begin, type Opened } from "./begin";
import { StudyDb } from "./db";
import { generatedId, idFromUrl, participantNumber, protocolUrl } from "./link";
import type { StudyPage } from "./page";
import { fail, show } from "./screens";
import { loadJatos, withJatosQuery } from "./sinks";

/** The protocol of link `q` (next to the page's folder `base`, with or without the link's trailing slash), checked. */
async function loadProtocol(nw: NopaWorker, q: URLSearchParams, base: URL): Promise<{ text: string; checked: CheckedProtocol }> {
  const url = protocolUrl(q.get("protocol"), base, new URL(location.href));
  await nw.ready;
  const res = await fetch(url, { cache: "no-store" });
  if (!res.ok) throw new Error(`could not load the protocol ${url.pathname}: HTTP ${res.status}`);
  const text = await res.text();
  return { text, checked: await nw.checkProtocol(text) };
}

/** Opens the study of the page's link, up to consent or (consent given before) the participant's screen. */
export async function openStudy(page: StudyPage, base: URL): Promise<void> {
  const { nw, state } = page;
  let q = new URLSearchParams(location.search);
  // Inside JATOS the study link's parameters (protocol, PROLIFIC_PID, …) reach the page as
  // jatos.urlQueryParameters, not in its own URL: a link without a protocol asks jatos.js.
  if (!q.has("protocol") && (await loadJatos())) q = withJatosQuery(q);
  let loaded: { text: string; checked: CheckedProtocol };
  try {
    loaded = await loadProtocol(nw, q, base);
  } catch (e) {
    fail(state, message(e));
    return;
  }
  const { text, checked } = loaded;
  // A collector the page's CSP would block is named now, before consent: never an endless "Saving…".
  const policy = document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute("content") ?? "";
  const blocked = await nw.blockedCollectors(text, policy, location.origin);
  if (blocked.length) {
    fail(state, `This study cannot send its data: ${blocked.join("; ")}. Nothing was recorded. The study's build must allow that origin (README, "Run a study").`);
    return;
  }
  if (checked.protocol.sinks.some((x) => x.kind === "jatos") && (await loadJatos())) q = withJatosQuery(q);
  try {
    // Checked before consent: a participant must not play a study that cannot send them back.
    page.saving.completion = await nw.completionLink(text, q.toString());
  } catch (e) {
    fail(state, `This study link cannot lead back to where you came from when you finish: ${message(e)}. Nothing was recorded; please tell the researcher.`);
    return;
  }
  const p = checked.protocol;
  let number: number | undefined;
  try {
    number = participantNumber(q.get("n"));
  } catch (e) {
    fail(state, message(e));
    return;
  }
  const given = idFromUrl(q);
  let db: StudyDb;
  try {
    db = await StudyDb.open();
    // A refused id is an error on screen, never replaced.
    if (given !== null) await nw.assign(text, given, number);
  } catch (e) {
    fail(state, given !== null ? `The participant id in the link was refused: ${message(e)}.` : `This browser cannot store the study's data: ${message(e)}`);
    return;
  }
  const id = given ?? (await db.generatedId(p.study_id)) ?? null;
  const postUrls = p.sinks.flatMap((s) => (s.kind === "post" ? [new URL(s.url, location.href).href] : []));
  const opened: Opened = { text, checked, number, db, postUrls };
  const progress = id === null ? undefined : await db.getProgress(p.study_id, id);
  if (id !== null && progress) {
    // Consent was given before (this is a reload): go on where it stopped.
    await begin(page, opened, id, progress);
    return;
  }
  askConsent(page, opened, id);
}

/** The consent screen; agreeing begins the study (with an id made for this browser when the link gives none). */
function askConsent(page: StudyPage, o: Opened, id: string | null): void {
  const { state } = page;
  const p = o.checked.protocol;
  byId("consent-text").innerHTML = o.checked.consent_html;
  show(state, "s-consent");
  byId("consent-no").onclick = () => show(state, "s-declined");
  byId<HTMLButtonElement>("consent-yes").onclick = async () => {
    byId<HTMLButtonElement>("consent-yes").disabled = true;
    let pid = id;
    if (pid === null) {
      pid = generatedId(crypto.getRandomValues(new Uint8Array(8)));
      await o.db.keepGeneratedId(p.study_id, pid);
    }
    await begin(page, o, pid, undefined);
  };
}
