/* skidpc serve — switching the vehicle kind, the machine and the unit system, one after
   another in the order chosen. */
import { $, api, catalogue, clone, esc, getPath, kindTakes, problemText, saveState, setPath, showProblem, state, status, units } from "./core.js";
import { family, KIND_NAMES, MAX_LOAD, MODEL, OPERATION_BRAKING, OPERATION_CEILINGS, OPERATION_RIGID, OPTIONAL_TABLES } from "./specs.js";
import { renderAll, renderKindFields, renderOperation, renderVehicle } from "./form.js";
import { changed, record } from "./editing.js";
import { applyErrors, clientErrors, scheduleValidate, setServerErrors, updateButtons, validateNow, validity } from "./validation.js";
import { hideResults, renderBar } from "./results.js";

// ------------------------------------------------------------------ kind, machine, units
export async function loadMachine(name, quiet) {
  const r = await api(`/api/vehicles/${encodeURIComponent(name)}?units=${units()}`);
  if (!r.ok) {
    showProblem(r.data, "Catalogue machine");
    return false;
  }
  const v = clone(r.data.vehicle);
  delete v.preset;
  // the brakes and bogie tracks set on the page stay when the catalogue gives none
  const before = state.scenario.vehicle || {};
  for (const table of ["brakes", "bogie_tracks"]) {
    if (before[table] && !v[table] && kindTakes(v.kind, table)) v[table] = clone(before[table]);
  }
  state.scenario.vehicle = v;
  state.machine = name;
  state.machineEdited = false;
  // the machine's own hourly cost and turn weight, as Compare runs it: one machine, one
  // cost wherever it is shown; the fields say they came from the catalogue
  const op = r.data.operation || {};
  for (const [key, value] of Object.entries(op)) state.scenario.operation[key] = value;
  state.opOrigin = {};
  for (const key of Object.keys(op)) state.opOrigin[key] = { machine: r.data.label || name, origin: (r.data.operation_origin || {})[key] || "catalogue" };
  if (quiet) return true;
  if (!state.titleEdited) state.scenario.title = kindTitle(v.kind);
  $("f-title").value = state.scenario.title || "";
  renderVehicle();
  renderOperation();
  applyErrors();
  changed(`loading ${r.data.label || name}`);
  const took = Object.keys(op).length ? ` with its ${Object.keys(op).map((k) => (k === "operating_cost" ? "hourly cost" : "turn weight")).join(" and ")} from the catalogue` : "";
  status(`Loaded ${r.data.label || name}${took}.`);
  return true;
}
// Where an operation field's value came from, beside the field, until it is edited.
export function originNote(path) {
  const key = path.startsWith("operation.") ? path.slice(10) : null;
  const o = key && state.opOrigin && state.opOrigin[key];
  if (!o) return "";
  const how = o.origin === "catalogue estimate" ? "the catalogue's estimate" : o.origin === "largest passing load on the default trail" ? "the largest turn that passes on the default trail (the catalogue's does not)" : "the catalogue";
  return `<p class="hint from-catalogue" id="c-${esc(path)}">From ${esc(how)} for the ${esc(o.machine)}; edit it for your own figure.</p>`;
}
// Switching the kind never keeps the old machine: returning to a kind puts back what it
// had (its machine and operation, in the same units); a kind met for the first time
// loads its first catalogue machine and that kind's operation (GET /api/kind-defaults:
// the `skidpc new` template's, with the machine's hourly cost and payload), so a
// forwarder carries its load. The title follows unless the user has written one.
// A kind, unit or machine switch replaces the scenario after a request: switches run one after
// another in the order chosen (a quick second choice waits for the first), so the page
// always ends in the state of the last choice; Run waits for them.
let switching = Promise.resolve();
let kindNotes = [];
export let barNote = ""; // why the bar has no results (a unit switch) // what the kind's defaults say (kindChanged shows them)
// Other modules assign these through their setters (an imported binding is read-only).
export const setBarNote = (v) => (barNote = v);
export let switchesPending = 0; // kind and unit switches not yet applied (see inTurn)
export function inTurn(job) {
  switchesPending += 1;
  updateButtons();
  const next = switching.then(job, job).finally(() => {
    switchesPending -= 1;
    updateButtons();
  });
  switching = next.catch(() => undefined);
  return next;
}
export async function switchKind(kind) {
  const sc = state.scenario;
  const old = sc.vehicle.kind;
  if (kind === old) return;
  const byKind = (state.stash.kinds = state.stash.kinds || {});
  byKind[old] = { units: units(), vehicle: clone(sc.vehicle), operation: clone(sc.operation), machine: state.machine, title: sc.title, opOrigin: clone(state.opOrigin || {}) };
  const back = byKind[kind];
  if (back && back.units === units()) {
    sc.vehicle = clone(back.vehicle);
    sc.operation = clone(back.operation);
    if (!state.titleEdited && typeof back.title === "string") sc.title = back.title;
    state.machine = catalogue.some((m) => m.name === back.machine && m.kind === kind) ? back.machine : "";
    state.opOrigin = clone(back.opOrigin || {});
    return kindChanged(kind, false);
  }
  const r = await api(`/api/kind-defaults/${encodeURIComponent(kind)}?units=${units()}`);
  if (!r.ok) {
    $("f-vehicle.kind").value = old;
    return showProblem(r.data, "Vehicle kind");
  }
  const d = r.data;
  const extras = {};
  for (const s of [...OPERATION_BRAKING, ...OPERATION_CEILINGS, ...OPERATION_RIGID]) if (sc.operation[s.key] !== undefined) extras[s.key] = sc.operation[s.key];
  sc.operation = { ...d.scenario.operation, ...extras };
  if (d.machine && (await loadMachine(d.machine, true))) {
    // the kind's default turn (a machine whose catalogue turn does not pass carries
    // the largest that does, said so)
    for (const [key, value] of Object.entries(d.operation || {})) {
      sc.operation[key] = value;
      if (state.opOrigin[key]) state.opOrigin[key].origin = (d.origin || {})[key] || state.opOrigin[key].origin;
    }
    kindNotes = d.notes || [];
    return kindChanged(kind, true);
  }
  const v = clone(d.scenario.vehicle);
  delete v.preset;
  sc.vehicle = v;
  state.machine = "";
  kindChanged(kind, true);
}
function kindTitle(kind) {
  const m = catalogue.find((c) => c.name === state.machine);
  return `${m ? m.label : KIND_NAMES[kind] || kind} on this trail`;
}
function kindChanged(kind, retitle) {
  fitToKind(kind);
  if (retitle && !state.titleEdited) state.scenario.title = kindTitle(kind);
  $("f-title").value = state.scenario.title || "";
  renderKindFields();
  renderOperation();
  applyErrors();
  changed(`the switch to ${KIND_NAMES[kind] || kind}`);
  status(`Vehicle kind: ${KIND_NAMES[kind] || kind}${state.machine ? ` — ${(catalogue.find((m) => m.name === state.machine) || {}).label || state.machine} loaded with its operation` : ""}.${kindNotes.length ? " " + kindNotes.join(" ") : ""}`);
  kindNotes = [];
}
// The paths whose presence depends on the vehicle kind: the vehicle's Part C tables and
// the wheeled-only fields of [model], [operation] and [max_load].
const KIND_PATHS = [
  "vehicle.brakes",
  "vehicle.bogie_tracks",
  "vehicle.front_bogie",
  ...MODEL.filter((s) => s.wheeled).map((s) => `model.${s.key}`),
  ...OPERATION_BRAKING.filter((s) => s.wheeled).map((s) => `operation.${s.key}`),
  ...MAX_LOAD.filter((s) => s.wheeled).map((s) => `max_load.${s.key}`),
];
function pathApplies(path, kind) {
  if (path.startsWith("vehicle.")) return kindTakes(kind, path.split(".")[1]);
  return family(kind) === "wheeled";
}
// Takes out what the kind does not take (kept aside, in the page's units) and puts back
// what it takes again, so that switching kinds and back loses nothing.
function fitToKind(kind) {
  const sc = state.scenario;
  const aside = state.stash.extras && state.stash.extras.units === units() ? state.stash.extras : { units: units(), values: {} };
  state.stash.extras = aside;
  for (const path of KIND_PATHS) {
    const value = getPath(sc, path);
    if (!pathApplies(path, kind)) {
      if (value !== undefined) aside.values[path] = clone(value);
      setPath(sc, path, undefined);
    } else if (value === undefined && aside.values[path] !== undefined) {
      setPath(sc, path, clone(aside.values[path]));
      delete aside.values[path];
    }
  }
  dropEmptyTables(sc);
}
export function dropEmptyTables(sc) {
  for (const path of OPTIONAL_TABLES) {
    const cut = path.lastIndexOf(".");
    const parent = cut < 0 ? sc : getPath(sc, path.slice(0, cut));
    const key = path.slice(cut + 1);
    const t = parent && parent[key];
    if (t && typeof t === "object" && !Object.keys(t).length) delete parent[key];
  }
}
export async function switchUnits(target) {
  const from = units();
  if (target === from) return;
  if (validity === "pending") await validateNow();
  if (validity === "invalid") {
    // the server converts only a valid scenario: said here, without a refused request
    $("f-units").value = from;
    showProblem({ title: "Fix the problems first", detail: "the units convert once every field is valid (see the list above)." }, "Cannot convert the units");
    return;
  }
  const r = await api("/api/convert", { scenario: state.scenario, units: target });
  if (!r.ok) {
    $("f-units").value = from;
    showProblem(r.data, "Cannot convert the units until the scenario is valid");
    if (r.status === 422) setServerErrors(problemText(r.data).errors);
    return;
  }
  const sc = r.data;
  if (sc.vehicle) delete sc.vehicle.preset;
  // the machines kept for the other kinds are converted too (each with this trail), so
  // that returning to a kind still finds its machine as it was left
  const before = state.scenario;
  const kinds = (state.stash && state.stash.kinds) || {};
  const lost = [];
  for (const [kind, kept] of Object.entries(kinds)) {
    if (kept.units !== from) continue;
    const c = await api("/api/convert", { scenario: { units: from, title: kept.title || "", vehicle: kept.vehicle, operation: kept.operation, segment: before.segment }, units: target });
    if (c.ok) {
      if (c.data.vehicle) delete c.data.vehicle.preset;
      kinds[kind] = { ...kept, units: target, vehicle: c.data.vehicle, operation: c.data.operation };
    } else {
      delete kinds[kind];
      lost.push(KIND_NAMES[kind] || kind);
    }
  }
  const extras = state.stash && state.stash.extras && Object.keys(state.stash.extras.values || {});
  state.scenario = sc;
  state.stash = { kinds };
  state.lastRun = null;
  state.stale = false;
  record(`the switch to ${target === "si" ? "SI" : "US"} units`);
  barNote = `Converted to ${target === "si" ? "SI" : "US"} units: run again for results in them.`;
  clientErrors.clear();
  renderAll();
  hideResults();
  saveState();
  scheduleValidate();
  renderBar();
  const notes = [];
  if (lost.length) notes.push(`The ${lost.join(" and ")} kept aside could not be converted (its values are not valid) and will start from the catalogue.`);
  if (extras && extras.length) notes.push(`Values kept aside for other kinds (${extras.join(", ")}) were not converted and are dropped.`);
  status(`Converted to ${target === "si" ? "SI" : "US"} units.${notes.length ? " " + notes.join(" ") : ""}`);
}
