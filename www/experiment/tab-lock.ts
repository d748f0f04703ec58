/**
 * One tab per participant: a Web Lock held for the page's life, so two tabs never play the
 * same trial. A second tab waits (saying so) until the first one closes, then goes on from
 * the rows the first one stored.
 *
 * @module
 */

/** Resolves once this tab holds the lock `name` (at once if it is free; `onWait` is told otherwise). */
export async function holdTabLock(name: string, onWait: () => void): Promise<void> {
  if (!("locks" in navigator)) return;
  const forever = new Promise<void>(() => undefined);
  await new Promise<void>((resolve) => {
    let got = false;
    void navigator.locks
      .request(name, { ifAvailable: true }, async (lock) => {
        if (!lock) return;
        got = true;
        resolve();
        await forever;
      })
      .then(() => {
        if (got) return;
        onWait();
        void navigator.locks.request(name, async () => {
          resolve();
          await forever;
        });
      });
  });
}
