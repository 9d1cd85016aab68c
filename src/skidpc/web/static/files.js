/* skidpc serve — files: save TOML (a draft with its problems), export Excel, open a
   scenario file, load the example and undo it. */
import { $, api, clone, saveState, setPath, setState, showProblem, state, status, units } from "./core.js";
import { family, KIND_NAMES } from "./specs.js";
import { renderAll, renderCompareList, setProfilePage } from "./form.js";
import { loadedNow, record } from "./editing.js";
import { clientErrors, problemCount, scheduleValidate, setServerErrors, setValidateSeq, setValidity, updateButtons, validateSeq, validateTimer, validity } from "./validation.js";
import { hideResults } from "./results.js";

// ------------------------------------------------------------------ files
function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}
const slug = (s) => (s || "scenario").toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-+|-+$/g, "").slice(0, 60) || "scenario";
// A valid scenario saves as it runs; one with problems saves as a draft (POST
// /api/draft/toml: the problems as comments at the top), to finish later.
// The uncertainty panel's distributions are written into the file, each at its field (a
// `{dist = ...}` table, as skidpc mc reads it).
function scenarioWithDistributions() {
  const unc = window.skidpc.uncertainty;
  const t = unc ? unc.tables() : null;
  if (!t || !Object.keys(t.distributions).length) return { scenario: state.scenario, n: 0 };
  const sc = clone(state.scenario);
  for (const [path, table] of Object.entries(t.distributions)) if (!path.includes("[*]")) setPath(sc, path, table);
  if (t.correlate_segments) sc.uncertainty = { correlate_segments: true };
  return { scenario: sc, n: Object.keys(t.distributions).length };
}
export async function saveToml() {
  const draft = validity !== "valid";
  const withDists = scenarioWithDistributions();
  // with distributions, as a draft would be: the page's data as they are, and a
  // distribution the library refuses listed at the top (never a failed request)
  const r = await api(draft || withDists.n ? "/api/draft/toml" : "/api/export/toml", withDists.scenario, { blob: true });
  if (!r.ok) return showProblem(r.data, "Save");
  download(r.blob, `${slug(state.scenario.title)}${draft ? "-draft" : ""}.toml`);
  const n = problemCount;
  status(draft ? `Draft saved as TOML with ${n} problem${n === 1 ? "" : "s"} listed at the top.` : "Scenario saved as TOML.");
}
export async function exportXlsx() {
  const r = await api("/api/export/xlsx", { scenario: state.scenario, units: units() }, { blob: true });
  if (!r.ok) return showProblem(r.data, "Excel export");
  download(r.blob, `${slug(state.scenario.title)}.xlsx`);
  status("Workbook exported.");
}
export async function openFile(ev) {
  const input = ev.target;
  const file = input.files && input.files[0];
  if (!file) return;
  input.value = "";
  if (file.size > 900000) return showProblem({ title: "File too large", detail: "a scenario file should be a few kilobytes" }, "Open");
  let text;
  try {
    text = await file.text();
  } catch (e) {
    return showProblem({ title: "Cannot read the file", detail: "the browser could not read it" }, "Open");
  }
  // POST /api/draft/open: the file's scenario and its problems; a file with bad values
  // opens with them marked (only text that is neither TOML nor JSON is refused).
  const r = await api("/api/draft/open?refusal=200", text);
  if (!r.ok) return showProblem(r.data, `Open ${file.name}`);
  if (r.data.refused) return showProblem(r.data.refused, `Open ${file.name}`);
  // the file's distributions go to the uncertainty panel (a file without any clears it)
  const unc = window.skidpc.uncertainty;
  const dists = r.data.distributions || {};
  if (unc) unc.replace(dists, !!r.data.correlate_segments);
  const nd = Object.keys(dists).length;
  const withDists = nd ? ` with ${nd} distribution${nd === 1 ? "" : "s"} (in the Uncertainty panel)` : "";
  const raw = r.data.scenario;
  if (!r.data.ok) return openWithProblems(raw, r.data.problems, file.name + withDists);
  // the full scenario (preset merged, defaults filled), in the file's own units
  const c = await api("/api/convert", { scenario: raw, units: raw.units === "si" ? "si" : "us" });
  if (!c.ok) return showProblem(c.data, `Open ${file.name}`);
  const sc = c.data;
  state.machine = (sc.vehicle && sc.vehicle.preset) || "";
  if (sc.vehicle) delete sc.vehicle.preset;
  adoptOpened(sc);
  scheduleValidate();
  status(`Opened ${file.name}${withDists}. Loaded now: ${loadedNow()}.`);
}
// An opened file's scenario replaces the page's: no run, nothing kept aside, drawn anew.
function adoptOpened(sc) {
  state.scenario = sc;
  state.opOrigin = {};
  state.machineEdited = false;
  state.titleEdited = true;
  state.lastRun = null;
  state.stale = false;
  state.stash = {};
  setProfilePage(0);
  clientErrors.clear();
  showProblem(null);
  record("opening the file");
  renderAll();
  hideResults();
  saveState();
}
function openWithProblems(raw, problems, name) {
  const obj = (o) => (o && typeof o === "object" && !Array.isArray(o) ? o : {});
  const sc = { ...raw, units: raw.units === "si" ? "si" : "us", vehicle: obj(raw.vehicle), operation: obj(raw.operation) };
  sc.segment = Array.isArray(raw.segment) && raw.segment.length ? raw.segment.map(obj) : [{}];
  if (!KIND_NAMES[sc.vehicle.kind]) sc.vehicle.kind = "rubber_tired_skidder";
  if (family(sc.vehicle.kind) === "wheeled") sc.vehicle.tires = obj(sc.vehicle.tires);
  else if (!Array.isArray(sc.vehicle.gears)) sc.vehicle.gears = [{}];
  state.machine = typeof sc.vehicle.preset === "string" ? sc.vehicle.preset : "";
  adoptOpened(sc);
  clearTimeout(validateTimer);
  setValidateSeq(validateSeq + 1); // a check still out is of the scenario before the file
  setServerErrors(problems);
  setValidity("invalid");
  updateButtons();
  status(`Opened ${name} with ${problems.length} problem${problems.length === 1 ? "" : "s"} marked — fix them to run.`);
}
// "Load example" replaces the form at once and offers to undo it (the form as it was,
// edits included, comes back with Undo).
let undoState = null;
export async function loadExample() {
  const r = await api("/static/example.json");
  if (!r.ok) return showProblem(r.data, "Example");
  const same = JSON.stringify(r.data) === JSON.stringify(state.scenario);
  undoState = same ? null : clone({ ...state, lastRun: null });
  state.scenario = r.data;
  state.opOrigin = {};
  state.titleEdited = false;
  state.machine = "";
  state.machineEdited = false;
  state.lastRun = null;
  state.stale = false;
  state.stash = {};
  clientErrors.clear();
  record("loading the example");
  renderAll();
  hideResults();
  saveState();
  scheduleValidate();
  status(same ? "The example is already loaded, ready to run." : "Example loaded, ready to run.");
  showUndo(!same);
}
export function showUndo(show) {
  const box = $("undo-bar");
  box.hidden = !show;
  if (show) $("undo-example").focus();
}
export function undoExample() {
  if (!undoState) return;
  const { scenario, machine, machineEdited, compareSel, stash, titleEdited, compareSettings } = undoState;
  setState({ ...state, scenario, machine, machineEdited, compareSel, stash, titleEdited, compareSettings, lastRun: null, stale: false });
  undoState = null;
  clientErrors.clear();
  record("keeping the example");
  renderAll();
  renderCompareList();
  hideResults();
  saveState();
  scheduleValidate();
  showUndo(false);
  status("Your scenario is back.");
}
