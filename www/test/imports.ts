/// <reference types="node" />
/**
 * The imports of www/'s TypeScript, read from the source: each file's folder (its layer)
 * and the www/ files it imports. For the layer test, which holds them against the order.
 *
 * @module
 */
import { readdirSync, readFileSync, statSync } from "node:fs";
import path from "node:path";

export const WWW = path.resolve(import.meta.dirname, "..");

/** Every .ts file under `dir` (www/ relative paths, "/" separated), tests and generated types included. */
export function tsFiles(dir = WWW): string[] {
  const out: string[] = [];
  const visit = (d: string) => {
    for (const e of readdirSync(d)) {
      const p = path.join(d, e);
      if (statSync(p).isDirectory()) visit(p);
      else if (p.endsWith(".ts")) out.push(path.relative(WWW, p).split(path.sep).join("/"));
    }
  };
  visit(dir);
  return out.sort();
}

/** The module specifiers of a file's `import … from`, `export … from` and `import("…")`, comments ignored. */
export function specifiers(text: string): string[] {
  const code = text.replace(/\/\*[\s\S]*?\*\//g, "").replace(/(^|[^:"'`])\/\/.*$/gm, "$1");
  const out: string[] = [];
  for (const m of code.matchAll(/(?:\bfrom\s*|\bimport\s*\(\s*|\bimport\s+)(["'])([^"']+)\1/g)) out.push(m[2]!);
  return out;
}

/** An import of a www/ file: the importer, the imported file (www/ relative, no extension). */
export interface Edge {
  from: string;
  to: string;
}

/** The imports between www/ files of `files` (bare and out-of-www/ specifiers are left out). */
export function edges(files: string[], read: (f: string) => string = (f) => readFileSync(path.join(WWW, f), "utf8")): Edge[] {
  const out: Edge[] = [];
  for (const f of files) {
    for (const s of specifiers(read(f))) {
      if (!s.startsWith(".")) continue;
      const to = path.posix.normalize(path.posix.join(path.posix.dirname(f), s)).replace(/\.(ts|js)$/, "");
      if (to.startsWith("..")) continue;
      out.push({ from: f, to });
    }
  }
  return out;
}
