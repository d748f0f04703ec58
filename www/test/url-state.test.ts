/**
 * The demo's link: what a URL query means (demo/url-state.ts), worked out by hand from the
 * rule "a missing value takes the default silently, an unusable one takes it with a notice
 * naming the key, the value and what is used instead".
 */
import { describe, expect, test } from "vitest";
import type { TaskInfo } from "../core/types";
import { DEFAULTS, MAX_SEED, helperOf, readUrlState, seedOfField, taskOf, writeUrlState, type Catalog } from "../demo/url-state";

const TASKS: TaskInfo[] = [
  { id: "setup_table", title: "Set up the table", aliases: ["set_table"] },
  { id: "put_fridge", title: "Put groceries in the fridge", aliases: ["stock_fridge"] },
  { id: "watch_tv", title: "Watch TV", aliases: ["get_snacks"] },
];
const CAT: Catalog = { apartmentCount: 7, tasks: TASKS, helpers: ["none", "nopa", "hp_gt"] };
const read = (q: string) => readUrlState(new URLSearchParams(q), CAT);

describe("readUrlState", () => {
  test("a full, valid link is read as it is, with no notice", () => {
    const r = read("apartment=6&task=put_fridge&seed=4294967295&helper=hp_gt&mode=watch&compare=none");
    expect(r.params).toEqual({ apartment: 6, task: "put_fridge", seed: 4294967295, helper: "hp_gt" });
    expect(r.mode).toBe("watch");
    expect(r.compare).toBe("none");
    expect(r.notices).toEqual([]);
  });

  test("an empty link is the defaults, silently", () => {
    expect(read("")).toEqual({ params: { apartment: 0, task: "setup_table", seed: 1, helper: "nopa" }, mode: "play", compare: null, role: "main", notices: [] });
    expect(read("apartment=&seed=%20").notices).toEqual([]);
  });

  test("a negative seed is not a seed: the default, with a notice", () => {
    const r = read("seed=-5");
    expect(r.params.seed).toBe(1);
    expect(r.notices).toEqual([`seed=-5 is not a seed (a whole number from 0 to ${MAX_SEED}); seed 1 is used`]);
  });

  test("seeds at and past the u32 range", () => {
    expect(read("seed=0").params.seed).toBe(0);
    expect(read("seed=4294967296").params.seed).toBe(1);
    expect(read("seed=99999999999999999999999").params.seed).toBe(1);
    expect(read("seed=1.5").params.seed).toBe(1);
    expect(read("seed=1e3").params.seed).toBe(1);
    expect(read("seed=%2012%20").params.seed).toBe(12);
  });

  test("apartments 0 to count-1, nothing else", () => {
    expect(read("apartment=6").params.apartment).toBe(6);
    const r = read("apartment=7");
    expect(r.params.apartment).toBe(0);
    expect(r.notices).toEqual(["apartment=7 is not an apartment (0–6); apartment 0 is used"]);
    expect(read("apartment=-1").params.apartment).toBe(0);
  });

  test("tasks by id or alias, in any case, spaces or hyphens for underscores", () => {
    expect(read("task=Set%20Table").params.task).toBe("setup_table");
    expect(read("task=get-snacks").params.task).toBe("watch_tv");
    const r = read("task=cook");
    expect(r.params.task).toBe("setup_table");
    expect(r.notices).toEqual(["task=cook is not a task (setup_table, put_fridge, watch_tv); task setup_table is used"]);
  });

  test("the worker's reading of the task wins over the catalog's", () => {
    expect(readUrlState(new URLSearchParams("task=whatever"), CAT, "watch_tv").params.task).toBe("watch_tv");
    expect(readUrlState(new URLSearchParams("task=put_fridge"), CAT, null).notices).toHaveLength(1);
  });

  test("helpers, mode and compare take only known values", () => {
    const r = read("helper=HP_GT&mode=fast&compare=oracle");
    expect(r.params.helper).toBe("nopa");
    expect(r.mode).toBe("play");
    expect(r.compare).toBeNull();
    expect(r.notices).toEqual([
      "helper=HP_GT is not a helper (none, nopa, hp_gt); helper nopa is used",
      "mode=fast is not a mode (play or watch); play mode is used",
      "compare=oracle is not a helper (none, nopa, hp_gt); no comparison is shown",
    ]);
  });

  test("each mode by name, silently", () => {
    expect(read("mode=play")).toMatchObject({ mode: "play", notices: [] });
    expect(read("mode=watch")).toMatchObject({ mode: "watch", notices: [] });
    expect(read("mode=Watch").notices).toEqual(["mode=Watch is not a mode (play or watch); play mode is used"]);
  });

  test("a long list of choices is cut to four and points to its menu", () => {
    const many = { ...CAT, helpers: ["none", "nopa", "hp_gt", "hp_gpn", "hp_rg", "af_gpn", "empowerment"] as typeof CAT.helpers };
    expect(readUrlState(new URLSearchParams("helper=x"), many).notices).toEqual([
      "helper=x is not a helper (none, nopa, hp_gt, hp_gpn, … 7 in all, listed in the Helper menu); helper nopa is used",
    ]);
  });

  test("a long value is quoted cut at 40 characters", () => {
    const long = "x".repeat(50);
    expect(read(`helper=${long}`).notices[0]).toBe(`helper=${"x".repeat(40)}… is not a helper (none, nopa, hp_gt); helper nopa is used`);
    expect(read(`helper=${"y".repeat(40)}`).notices[0]).toMatch(/^helper=y{40} is/);
  });
});

describe("writeUrlState", () => {
  test("writes every key, keeps others, drops compare when there is none", () => {
    const q = new URLSearchParams("k=5&compare=none");
    writeUrlState(q, { params: { apartment: 3, task: "watch_tv", seed: 10056, helper: "hp_gt" }, mode: "watch", compare: null, role: "main" });
    expect(q.toString()).toBe("k=5&apartment=3&task=watch_tv&seed=10056&helper=hp_gt&mode=watch");
    writeUrlState(q, { params: DEFAULTS, mode: "play", compare: "none", role: "main" });
    expect(q.get("compare")).toBe("none");
    expect(q.get("mode")).toBe("play");
  });

  test("what it writes reads back as the same state", () => {
    const s = { params: { apartment: 5, task: "put_fridge" as const, seed: 0, helper: "none" as const }, mode: "watch" as const, compare: "nopa" as const, role: "main" as const };
    const q = new URLSearchParams();
    writeUrlState(q, s);
    expect(readUrlState(q, CAT)).toEqual({ ...s, notices: [] });
    writeUrlState(q, { ...s, role: "helper" });
    expect(q.get("role")).toBe("helper");
    expect(readUrlState(q, CAT).role).toBe("helper");
  });

  test("role: the main agent by default; a seat that is not one is named in a notice", () => {
    expect(read("").role).toBe("main");
    expect(read("role=helper").role).toBe("helper");
    expect(read("role=boss")).toMatchObject({ role: "main", notices: ["role=boss is not a seat (main or helper); you play the main agent"] });
  });
});

describe("form values", () => {
  test("seedOfField truncates, caps and defaults", () => {
    expect(seedOfField("17")).toBe(17);
    expect(seedOfField("17.9")).toBe(17);
    expect(seedOfField(" ")).toBe(1);
    expect(seedOfField("-3")).toBe(1);
    expect(seedOfField("0")).toBe(0);
    expect(seedOfField("abc")).toBe(1);
    expect(seedOfField("99999999999")).toBe(MAX_SEED);
  });

  test("taskOf and helperOf", () => {
    expect(taskOf(" STOCK fridge ", TASKS)).toBe("put_fridge");
    expect(taskOf("fridge", TASKS)).toBeNull();
    expect(helperOf("nopa", CAT.helpers)).toBe("nopa");
    expect(helperOf("NOPA", CAT.helpers)).toBeNull();
  });
});
