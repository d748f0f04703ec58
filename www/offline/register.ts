/**
 * Registers the site's service worker (www/offline/sw.ts) and, when a new build has
 * installed beside the running one, shows "A new version is ready — reload": pressing it
 * activates the new build and reloads, so a page never runs on files of two builds.
 * Failing to register (a browser without service workers, a private window) only means no
 * offline use: the page says nothing and works as before.
 *
 * @module
 */

/** Registers `swUrl` (the built sw.js next to the site's root). */
export function registerOffline(swUrl: URL): void {
  if (!("serviceWorker" in navigator)) return;
  const sw = navigator.serviceWorker;
  let reloading = false;
  sw.addEventListener("controllerchange", () => {
    // Only a reload the visitor asked for: the first install takes control quietly.
    if (reloading) location.reload();
  });
  void sw
    .register(swUrl.href)
    .then((reg) => {
      const offer = (w: ServiceWorker) =>
        showUpdate(() => {
          reloading = true;
          w.postMessage({ type: "skip-waiting" });
        });
      if (reg.waiting && sw.controller) offer(reg.waiting);
      reg.addEventListener("updatefound", () => {
        const w = reg.installing;
        w?.addEventListener("statechange", () => {
          if (w.state === "installed" && sw.controller) offer(w);
        });
      });
    })
    .catch((e: unknown) => console.info(`nopa: no offline use (${e instanceof Error ? e.message : String(e)})`));
}

function showUpdate(activate: () => void): void {
  if (document.getElementById("nopa-update")) return;
  const bar = document.createElement("p");
  bar.id = "nopa-update";
  bar.className = "notice update-notice";
  bar.setAttribute("role", "status");
  bar.textContent = "A new version is ready. ";
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = "Reload";
  b.onclick = () => {
    b.disabled = true;
    activate();
  };
  bar.appendChild(b);
  document.body.prepend(bar);
}
