// Plays one O-WAH episode with the package's scripting API: the built-in planner as the
// main agent, a helper by its method key, and prints what happened. Plain ES modules,
// no bundler: the package's files are served next to this page.
import { init, Episode, World, Helper, Planner, Rollout } from "../npm/api.js";

const $ = (id) => document.getElementById(id);
const out = $("out");

function play(apartment, task, seed, helperKey) {
  const ep = Episode.sample(apartment, task, seed);
  const world = new World(ep, seed);
  const main = new Planner(ep, seed);
  const helper = new Helper(ep, helperKey, seed);
  const lines = [`Goal: ${ep.goalText}`];
  try {
    while (!world.success() && world.steps < 250) {
      const a = main.act(world);
      const h = world.steps < 2 ? { type: "noop" } : helper.act(world); // two warm-up steps, as in O-WAH
      const [om, oh] = world.step(a, h);
      if (h.type !== "noop" && h.type !== "walktowards" && "Ok" in oh) lines.push(`step ${world.steps}: helper ${h.type} → ${oh.Ok}`);
      if ("Err" in om) lines.push(`step ${world.steps}: main ${a.type} failed (${om.Err.reason})`);
    }
    const b = helper.belief(world);
    lines.push(`${world.success() ? "Success" : "Not done"} after ${world.steps} steps; state hash ${world.hash()}`);
    if (b) lines.push(`Belief: ${b.particles.filter((p) => p.alive).length} of ${b.particles.length} particles alive after ${b.rounds} proposal rounds`);
    return { steps: world.steps, success: world.success(), hash: world.hash(), text: lines.join("\n") };
  } finally {
    [helper, main, world, ep].forEach((x) => x.free());
  }
}

// Your script in the helper seat (as a person plays it on the demo page with "You are:
// the helper"): the built-in planner is the main agent, and the rollout waits for the
// helper's action each step after the 2-step warm-up. This script only follows the main
// agent around and waits there; a real one would read `r.history()` to guess the goal.
function playAsHelper(apartment, task, seed) {
  const ep = Episode.sample(apartment, task, seed);
  const r = new Rollout(ep, { seed, external_helper: true });
  try {
    while (!r.end()) {
      if (r.awaiting() === "helper") {
        const last = r.history().at(-1);
        const mainWalking = last && last.actions[0].type === "walktowards";
        r.chooseHelper(mainWalking ? { type: "walktowards", target: { agent: "main" } } : { type: "noop" });
      }
      r.step();
    }
    return `Helper seat (a script that follows the main agent): ${r.end()} after ${r.length()} steps; trajectory ${r.trajectoryHash()}`;
  } finally {
    [r, ep].forEach((x) => x.free());
  }
}

await init();
$("run").disabled = false;
out.textContent = "Ready.";
$("run").addEventListener("click", () => {
  out.textContent = "Playing…";
  // Let the text paint before the episode's planning blocks the thread.
  setTimeout(() => {
    try {
      const r = play(Number($("apartment").value), $("task").value, Number($("seed").value), $("helper").value);
      out.textContent = `${r.text}\n\n${playAsHelper(Number($("apartment").value), $("task").value, Number($("seed").value))}`;
      out.dataset.steps = String(r.steps);
      out.dataset.success = String(r.success);
      out.dataset.hash = r.hash;
    } catch (e) {
      out.textContent = `Error: ${e.message}`;
    }
  }, 20);
});
