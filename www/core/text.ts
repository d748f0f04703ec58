// Small text helpers shared by the page's modules.

/** `s` with its first letter in upper case. */
export function capital(s: string): string {
  return s ? s[0]!.toUpperCase() + s.slice(1) : s;
}

/** The message of a thrown value. */
export function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** "1 step", "2 steps". */
export function steps(n: number): string {
  return `${n} step${n === 1 ? "" : "s"}`;
}
