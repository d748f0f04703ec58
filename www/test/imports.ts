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
  return imports(text).map((i) => i.spec);
}

/** Each import of a file's code: its specifier, and whether it brings types only (`import type`, `export type`). */
export function imports(text: string): { spec: string; typeOnly: boolean }[] {
  const code = text.replace(/\/\*[\s\S]*?\*\//g, "").replace(/(^|[^:"'`])\/\/.*$/gm, "$1");
  const out: { spec: string; typeOnly: boolean }[] = [];
  for (const m of code.matchAll(/(\b(?:import|export)\s+type\b[^;]*?)?(?:\bfrom\s*|\bimport\s*\(\s*|\bimport\s+)(["'])([^"']+)\2/g)) out.push({ spec: m[3]!, typeOnly: m[1] !== undefined });
  return out;
}

/**
 * An import of a file by a www/ file: the importer, the imported file (www/ relative, no
 * extension; one outside www/ starts with `../`), and whether it brings types only.
 */
export interface Edge {
  from: string;
  to: string;
  typeOnly?: boolean;
}

/** The imports of `files` (bare specifiers, packages of node_modules, are left out). */
export function edges(files: string[], read: (f: string) => string = (f) => readFileSync(path.join(WWW, f), "utf8")): Edge[] {
  const out: Edge[] = [];
  for (const f of files) {
    for (const { spec, typeOnly } of imports(read(f))) {
      if (!spec.startsWith(".")) continue;
      const to = path.posix.normalize(path.posix.join(path.posix.dirname(f), spec)).replace(/\.(ts|js)$/, "");
      out.push({ from: f, to, typeOnly });
    }
  }
  return out;
}
