/* skidpc serve — the largest load that passes (POST /api/maxload): the panel and the
   offer of a load error's diagnostic. */
import { $, api, clone, esc, fmt, kindLabel, problemText, setBusy, showProblem, state, status } from "./core.js";
import { renderOperation } from "./form.js";
import { changed } from "./editing.js";
import { applyErrors, setServerErrors, updateButtons, validateNow, validity } from "./validation.js";

// ------------------------------------------------------------------ largest load that passes
// POST /api/maxload: the maximum-load search of the library (extensions.md C-3) for a
// scenario, in its units. Answers are kept for the last few scenarios asked about, so a
// diagnostic's offer and the panel share one search.
export let maxLoadView = null; // { scenario, data } shown in the panel
export const maxLoadAnswers = new Map();
// Other modules assign these through their setters (an imported binding is read-only).
export const setMaxLoadView = (v) => (maxLoadView = v);
function maxLoadFor(scenario) {
  const key = JSON.stringify(scenario);
  if (!maxLoadAnswers.has(key)) {
    const pending = api("/api/maxload", scenario).then((r) => {
      if (!r.ok) maxLoadAnswers.delete(key); // a failure is not kept
      return r;
    });
    maxLoadAnswers.set(key, pending);
    while (maxLoadAnswers.size > 4) maxLoadAnswers.delete(maxLoadAnswers.keys().next().value);
  }
  return maxLoadAnswers.get(key);
}
const loadText = (v, u) => `${fmt(v, 0)} ${kindLabel("mass", u)}`;
const BINDING_NAMES = {
  search_limit: "the search limit (3 × the machine's weight)",
  max_slip_exceeded: "slip above the largest acceptable",
  rear_front_ratio_exceeded: "rear / front axle load ratio above the largest",
  axle_load_exceeded: "an axle load above its largest",
  stopping_speed_below_min: "cannot stop in time at the lowest usable speed",
  rut_trips_short: "fewer round trips than required before the rut limit",
};
const bindingHtml = (code) =>
  code ? `<code class="code">${esc(code)}</code>${BINDING_NAMES[code] ? ` (${esc(BINDING_NAMES[code])})` : ""}` : "—";
// A load error's offer: the largest load that passes on its segment, searched for in the
// background once the run is shown (the run itself never waits for it).
export function loadOffer(seg, run) {
  const p = document.createElement("p");
  p.className = "maxload-offer";
  p.id = `offer-segment[${seg}]`;
  p.textContent = `Finding the largest passing load for segment ${seg}…`;
  maxLoadFor(run.scenario).then((r) => {
    if (state.lastRun !== run) return;
    const u = run.scenario.units === "si" ? "si" : "us";
    if (!r.ok) {
      const t = problemText(r.data);
      p.textContent = `The largest passing load could not be found: ${t.detail || t.title}`;
      return;
    }
    const s = (r.data.segments || []).find((x) => x.index === seg);
    if (!s) p.textContent = "";
    else if (s.turn_weight == null) {
      p.innerHTML = `No load passes on segment ${esc(seg)}, even an empty turn: ${bindingHtml(s.binding)}.`;
    } else {
      const min = s.min_turn_weight != null ? `, from a smallest load of ${esc(loadText(s.min_turn_weight, u))}` : "";
      p.innerHTML = `Largest passing load for segment ${esc(seg)}: <strong>${esc(loadText(s.turn_weight, u))}</strong>${min}; above it ${bindingHtml(s.binding)}.`;
    }
  });
  return p;
}
export async function runMaxLoad() {
  if (validity === "pending") await validateNow();
  if (validity !== "valid") return;
  const sc = clone(state.scenario);
  setBusy(true);
  updateButtons();
  $("maxload-note").textContent = "Searching…";
  try {
    const r = await maxLoadFor(sc);
    if (!r.ok) {
      showProblem(r.data, "Largest load");
      if (r.status === 422) setServerErrors(problemText(r.data).errors);
      $("maxload-note").textContent = "The search failed.";
      return;
    }
    maxLoadView = { scenario: sc, data: r.data };
    renderMaxLoad();
    $("maxload-note").textContent = "Search complete.";
  } finally {
    setBusy(false);
    updateButtons();
  }
}
export function clearMaxLoad() {
  maxLoadView = null;
  $("maxload-out").innerHTML = "";
  $("maxload-stale").hidden = true;
  $("maxload-note").textContent = "";
  $("maxload-section").classList.remove("has-results");
}
export function renderMaxLoad() {
  const { scenario, data } = maxLoadView;
  const u = scenario.units === "si" ? "si" : "us";
  const w = kindLabel("mass", u);
  const found = data.turn_weight != null;
  const main = found
    ? `<p class="maxload-main">Largest turn weight on the whole trail: <strong id="maxload-value">${esc(loadText(data.turn_weight, u))}</strong></p>`
    : `<p class="maxload-main diag error" id="maxload-value">No turn weight passes on every segment.</p>`;
  const where = data.segment != null ? ` at segment ${esc(data.segment)}` : "";
  const facts = [
    [found ? "Binding constraint" : "Why", `${bindingHtml(data.binding)}${where}`],
    ["Smallest turn weight that passes", data.min_turn_weight != null ? esc(loadText(data.min_turn_weight, u)) : found ? "none needed: an empty turn passes" : "—"],
    ["Passing loads contiguous", data.contiguous ? "yes" : "no: some loads between the smallest and the largest fail"],
  ];
  const rows = (data.segments || [])
    .map(
      (s) => `<tr><th scope="row">${esc(s.index)}</th><td class="num">${esc(fmt(s.turn_weight, 0))}</td><td>${bindingHtml(s.binding)}</td><td class="num">${esc(fmt(s.min_turn_weight, 0))}</td><td>${s.contiguous ? "yes" : "no"}</td></tr>`,
    )
    .join("");
  const use = found ? `<div class="run-bar no-print"><button type="button" id="maxload-use">Use ${esc(loadText(data.turn_weight, u))} as the turn weight</button></div>` : "";
  $("maxload-out").innerHTML = `${main}<dl class="maxload-facts">${facts.map(([t, d]) => `<div><dt>${esc(t)}</dt><dd>${d}</dd></div>`).join("")}</dl>${use}
      <h3 id="h-maxload-segments">Each segment on its own</h3>
      <div class="scroll" role="region" aria-labelledby="h-maxload-segments" tabindex="0"><table id="maxload-table" class="grid">
      <thead><tr><th scope="col">Segment</th><th scope="col">Largest load (${esc(w)})</th><th scope="col">Binding constraint</th><th scope="col">Smallest load (${esc(w)})</th><th scope="col">Contiguous</th></tr></thead>
      <tbody>${rows}</tbody></table></div>`;
  $("maxload-stale").hidden = JSON.stringify(scenario) === JSON.stringify(state.scenario);
  $("maxload-section").classList.add("has-results");
  const b = $("maxload-use");
  if (b)
    b.addEventListener("click", () => {
      if ((state.scenario.units === "si" ? "si" : "us") !== u) return;
      state.scenario.operation.turn_weight = data.turn_weight;
      renderOperation();
      applyErrors();
      changed("using the largest passing load");
      status(`Turn weight set to ${loadText(data.turn_weight, u)}.`);
    });
}
