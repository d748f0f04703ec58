// A complete small study with the jsPsych plugin of nopa-owah: consent, instructions,
// three O-WAH trials whose helpers are counterbalanced over participants (a 3 × 3 Latin
// square: NOPA, HP_GPN, working alone), a question after each, and the data to download.
// jsPsych and its plugins come from script tags (globals); the O-WAH plugin is imported
// from the package's files as they are. In a bundled project:
//   import { initJsPsych } from "jspsych"; import jsPsychOwah from "nopa-owah/jspsych";
//
// Link parameters: ?n=0|1|2… picks the row of the Latin square (default: a random one);
// ?participant=ID is written into every row; ?simulate=visual or data-only runs the whole
// study with jsPsych's simulated participant (the O-WAH trials are played by the built-in
// planner), to try the study out.
import jsPsychOwah from "../../npm/jspsych.js";

const q = new URLSearchParams(location.search);
// The plugin refuses a bad id with a message; none given: it makes one for this page load.
const participant = q.get("participant") ?? "";
const CONDITIONS = [
  { key: "nopa", helper: "nopa" },
  { key: "hp_gpn", helper: "hp_gpn" },
  { key: "alone", helper: "none" },
];
// Three episodes of the test set, one per trial position.
const EPISODES = [{ test: 0 }, { test: 1 }, { test: 2 }];

const jsPsych = initJsPsych({ on_finish: showData });
// For tools and tests: the running study.
window.jsPsychExample = jsPsych;
const n = /^\d{1,9}$/.test(q.get("n") ?? "") ? Number(q.get("n")) : jsPsych.randomization.randomInt(0, 2);
jsPsych.data.addProperties({ participant, latin_row: n % 3 });

// Every step row is kept as soon as it is played (before the next input is taken): here in
// this browser's storage; a real study sends it to its server, e.g. jatos.appendResultData.
// on_step is called again only after a failed save, so appending stores each row once; a
// reload plays the trials anew under a new "anon-…" id (or the same ?participant=).
const KEY = "owah-example-steps";
function keepStep(row) {
  const rows = JSON.parse(localStorage.getItem(KEY) ?? "[]");
  rows.push(row);
  localStorage.setItem(KEY, JSON.stringify(rows)); // throws when full: the trial retries, then ends with the row in its data
}

const consent = {
  type: jsPsychHtmlButtonResponse,
  stimulus: "<h1>A household task with a partner</h1><p>You will play three short episodes in a simulated home. Nothing but your moves and answers is recorded, and only in this browser.</p><p>Do you agree to take part?</p>",
  choices: ["I agree"],
};
const instructions = {
  type: jsPsychInstructions,
  pages: [
    "<h2>How to play</h2><p>Click a room, a piece of furniture or an object on the floor plan, then pick what to do in the menu. The task card on the right says what to bring where.</p>",
    "<h2>Your partner</h2><p>In some episodes a partner works with you. It does not know your goal: it watches what you do and tries to help.</p>",
  ],
  show_clickable_nav: true,
};
const trials = EPISODES.map((episode, i) => {
  const c = CONDITIONS[(i + n) % 3];
  return {
    timeline: [
      {
        type: jsPsychHtmlButtonResponse,
        stimulus: `<h2>Episode ${i + 1} of 3</h2><p>${c.helper === "none" ? "In this episode you work alone." : "In this episode your partner works with you."}</p>`,
        choices: ["Start"],
      },
      { type: jsPsychOwah, episode, helper: c.helper, condition: c.key, participant, study: "owah-example", max_steps: 150, on_step: keepStep },
      {
        type: jsPsychSurveyLikert,
        questions: [{ prompt: "How well did this episode go?", name: "went_well", labels: ["1 badly", "2", "3", "4", "5 very well"], required: true }],
        // survey-likert 2.2.0's visual simulation looks for radios by the question's name,
        // which its trial does not use: simulate this one without a screen.
        simulation_options: { mode: "data-only" },
      },
    ],
  };
});

function showData() {
  const csv = jsPsych.data.get().ignore("recording").csv();
  const done = document.createElement("main");
  done.style.maxWidth = "40rem";
  done.style.margin = "2rem auto";
  const h = document.createElement("h1");
  h.textContent = "Thank you!";
  const p = document.createElement("p");
  p.textContent = `${jsPsych.data.get().filter({ trial_type: "owah" }).count()} episodes and your answers are recorded in this browser.`;
  const dl = document.createElement("button");
  dl.id = "download";
  dl.textContent = "Download the data (CSV)";
  dl.onclick = () => jsPsych.data.get().localSave("csv", "owah-example.csv");
  done.append(h, p, dl);
  document.body.replaceChildren(done);
  document.body.dataset.rows = String(csv.split("\n").length - 1);
}

const timeline = [consent, instructions, ...trials];
const simulate = q.get("simulate");
if (simulate === "visual" || simulate === "data-only") jsPsych.simulate(timeline, simulate);
else jsPsych.run(timeline);
