/* skidpc serve — the browser front-end. Vanilla JS, no build step; talks to the JSON API
   of skidpc.web.app. Every number is kept in the scenario's own unit system; the page
   only rounds for display.

   This is the page's entry module (index.html): it loads the chart library once the page
   is ready, wires the page's controls, fetches the units, schema, catalogue and scenario,
   and gives the panels (terrain.js, uncertainty.js, plan.js) window.skidpc. The other
   modules: core.js (shared state and helpers), specs.js, form.js, editing.js,
   switching.js, validation.js, results.js, maxload.js, charts.js, compare.js, files.js. */
import {
  $, ABOUT, api, busy, catalogue, clone, esc, loadState, parseNumber, ready, saveState, setAbout,
  setCatalogue, setReady, setSchema, setState, setUnits, showProblem, state, status, units,
} from "./core.js";
import { goToSegment, PROFILE_PAGE, profilePage, profileShow, renderAll, renderCompareList, renderMachineNote } from "./form.js";
import {
  applyPastedRows, defaultSegment, loadedNow, onEdit, onProfileClick, onTablePaste, onVehicleClick,
  parseRows, profileChanged, redo, renderHistory, setCurrent, snapshot, undo,
} from "./editing.js";
import { inTurn, loadMachine, switchesPending } from "./switching.js";
import { updateButtons, validateNow, validity } from "./validation.js";
import { PAGE, renderBar, renderPrintInputs, renderPrintResults, renderResults, resultPage, run, showPage } from "./results.js";
import { runMaxLoad } from "./maxload.js";
import { resizeCharts, warmCharts } from "./charts.js";
import { onCompareSetting, runCompare } from "./compare.js";
import { exportXlsx, loadExample, openFile, saveToml, showUndo, undoExample } from "./files.js";

// The chart library (4.8 MB) is not part of the first load: it is fetched after the page
// is ready, and a chart drawn before it is in waits for it.
let plotlyLoading = null;
export function plotly() {
  if (window.Plotly) return Promise.resolve(window.Plotly);
  if (!plotlyLoading) {
    plotlyLoading = new Promise((resolve, reject) => {
      const s = document.createElement("script");
      s.src = "/static/plotly.min.js";
      s.onload = () => (window.Plotly ? resolve(window.Plotly) : reject(new Error("no Plotly")));
      s.onerror = () => {
        plotlyLoading = null;
        s.remove();
        reject(new Error("/static/plotly.min.js did not load"));
      };
      document.head.append(s);
    });
  }
  return plotlyLoading;
}
// ------------------------------------------------------------------ start
async function init() {
  const form = $("scenario-form");
  form.addEventListener("input", onEdit);
  form.addEventListener("change", onEdit);
  $("maxload-section").addEventListener("input", onEdit);
  $("maxload-section").addEventListener("change", onEdit);
  $("maxload-run").addEventListener("click", runMaxLoad);
  form.addEventListener("submit", (e) => e.preventDefault());
  // Enter in a field runs the scenario (once it is valid)
  const enterRuns = (e) => {
    const t = e.target;
    if (e.key !== "Enter" || e.isComposing || !t.matches || !t.matches("input:not([type=checkbox]):not([type=file]), select")) return;
    if (t.dataset.cmpKey || t.id === "profile-seg") return;
    e.preventDefault();
    if (t.dataset.type === "num" || t.dataset.type === "int" || t.type === "text") t.dispatchEvent(new Event("input", { bubbles: true }));
    if (busy || switchesPending || !ready) return;
    if (!$("run").disabled || validity === "pending") run();
  };
  form.addEventListener("keydown", enterRuns);
  $("maxload-section").addEventListener("keydown", enterRuns);
  $("profile-body").addEventListener("click", onProfileClick);
  $("profile-body").addEventListener("paste", onTablePaste);
  $("vehicle-fields").addEventListener("click", onVehicleClick);
  $("add-segment").addEventListener("click", () => {
    const segs = state.scenario.segment;
    segs.push(defaultSegment(segs[segs.length - 1]));
    profileChanged(`[id="f-segment[${segs.length}].distance"]`, "adding a segment");
  });
  $("paste-append").addEventListener("click", () => applyPastedRows(parseRows($("paste-area").value, 0), 0, "append"));
  $("paste-replace").addEventListener("click", () => {
    const parsed = parseRows($("paste-area").value, 0);
    if (!parsed.rows.length) {
      $("paste-status").textContent = "Nothing to paste.";
      return;
    }
    applyPastedRows(parsed, 0, "replace");
  });
  $("machine").addEventListener("change", async (e) => {
    const name = e.target.value;
    if (name) await inTurn(() => loadMachine(name));
    else {
      state.machine = "";
      renderMachineNote();
      saveState();
    }
  });
  $("compare-list").addEventListener("change", (e) => {
    if (!e.target.matches("[data-compare]")) return;
    const sel = new Set(state.compareSel);
    if (e.target.checked) sel.add(e.target.value);
    else sel.delete(e.target.value);
    state.compareSel = catalogue.map((m) => m.name).filter((n) => sel.has(n));
    saveState();
    updateButtons();
  });
  $("run").addEventListener("click", run);
  const profileTo = (p) => profileShow(p * PROFILE_PAGE + 1);
  $("profile-prev").addEventListener("click", () => profileTo(profilePage - 1));
  $("profile-next").addEventListener("click", () => profileTo(profilePage + 1));
  const profileGo = () => {
    const k = parseNumber($("profile-seg").value).value;
    if (Number.isFinite(k)) goToSegment(Math.round(k));
  };
  $("profile-go").addEventListener("click", profileGo);
  $("profile-seg").addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") {
      ev.preventDefault();
      profileGo();
    }
  });
  $("page-prev").addEventListener("click", () => showPage(resultPage - 1));
  $("page-next").addEventListener("click", () => showPage(resultPage + 1));
  const goSeg = () => {
    const k = parseNumber($("page-seg").value).value;
    if (typeof k === "number") showPage(Math.floor((Math.round(k) - 1) / PAGE));
  };
  $("page-go").addEventListener("click", goSeg);
  $("page-seg").addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") {
      ev.preventDefault();
      ev.stopPropagation();
      goSeg();
    }
  });
  $("compare-table").addEventListener("change", onCompareSetting);
  $("compare").addEventListener("click", runCompare);
  $("save-toml").addEventListener("click", saveToml);
  $("export-xlsx").addEventListener("click", exportXlsx);
  $("open-file").addEventListener("change", openFile);
  $("load-example").addEventListener("click", loadExample);
  $("undo-example").addEventListener("click", undoExample);
  $("undo-dismiss").addEventListener("click", () => showUndo(false));
  $("print").addEventListener("click", () => window.print());
  $("undo").addEventListener("click", undo);
  $("redo").addEventListener("click", redo);
  // Ctrl+Z / Ctrl+Shift+Z (Ctrl+Y) outside a text field: the page's undo and redo
  document.addEventListener("keydown", (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.altKey) return;
    const t = e.target;
    if (t && t.matches && t.matches("input[type=text], textarea, input:not([type])")) return;
    const k = e.key.toLowerCase();
    if (k === "z" && !e.shiftKey) undo();
    else if ((k === "z" && e.shiftKey) || k === "y") redo();
    else return;
    e.preventDefault();
  });
  window.addEventListener("beforeprint", () => {
    renderPrintInputs();
    renderPrintResults();
    resizeCharts(true);
  });
  // print media without a beforeprint (a browser's PDF export): the whole long trail too
  window.matchMedia("print").addEventListener("change", (e) => e.matches && renderPrintResults());
  window.addEventListener("afterprint", () => resizeCharts(false));

  const [f, v, sch, about] = await Promise.all([api("/api/fields"), api("/api/vehicles"), api("/api/schema"), api("/api/about")]);
  if (about.ok && about.data) setAbout({ ...ABOUT, ...about.data });
  if (f.ok && f.data && f.data.fields && f.data.labels) setUnits(f.data);
  else showProblem(f.data, "Units");
  if (sch.ok && sch.data && sch.data.$defs) setSchema(sch.data);
  else showProblem(sch.data, "Schema");
  setCatalogue(v.ok && Array.isArray(v.data) ? v.data : []);
  if (!v.ok) showProblem(v.data, "Catalogue");
  const saved = loadState();
  if (saved) setState({ ...state, ...saved, stash: saved.stash || {}, compareSettings: saved.compareSettings || {}, opOrigin: saved.opOrigin || {} });
  else {
    const ex = await api("/static/example.json");
    if (!ex.ok) {
      showProblem(ex.data, "Example");
      state.scenario = { units: "us", title: "", vehicle: { kind: "rubber_tired_skidder", tires: {} }, operation: {}, segment: [{}] };
    } else state.scenario = ex.data;
  }
  state.compareSel = (state.compareSel || []).filter((n) => catalogue.some((m) => m.name === n));
  if (!state.scenario.units) state.scenario.units = "us";
  renderAll();
  renderCompareList();
  renderPrintInputs();
  if (state.lastRun) renderResults();
  setCurrent(snapshot());
  renderHistory();
  setReady(true);
  await validateNow();
  document.body.dataset.ready = "true";
  $("loading").hidden = true;
  setTimeout(() => plotly().then(warmCharts, () => undefined), 50); // in the background, for the charts
  if (!saved && validity === "valid") status("The bundled example is loaded and ready: press Run to see its results.");
  else if (saved) status(`Your scenario from the last visit is loaded: ${loadedNow()}.`);
  renderBar();
}
// The page's panels (terrain.js, uncertainty.js): read the scenario, its units, replace the profile.
// A panel's problem box (static/terrain.js, static/uncertainty.js): the problem
// document's title and its errors (else its detail); null hides the box.
function problemBox(box, data) {
  if (!data) {
    box.hidden = true;
    box.innerHTML = "";
    return;
  }
  const errors = Array.isArray(data.errors) ? data.errors.filter((e) => typeof e === "string") : [];
  const lines = errors.length ? errors : [typeof data.detail === "string" ? data.detail : ""];
  box.innerHTML = `<p><strong>${esc(typeof data.title === "string" ? data.title : "Error")}</strong></p><ul>${lines
    .map((l) => `<li>${esc(l)}</li>`)
    .join("")}</ul>`;
  box.hidden = false;
}
window.skidpc = {
  scenario: () => (state.scenario ? clone(state.scenario) : null),
  units: () => units(),
  setSegments: (segs, label) => {
    state.scenario.segment = clone(segs);
    profileChanged(undefined, label || "Read the trail into the profile");
  },
  problemBox,
  parseNumber,
  plotly,
};
if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init);
else init();
