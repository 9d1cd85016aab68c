/* skidpc serve — editing the form: reading the controls, undo and redo, the profile's
   and the vehicle's buttons and pasting rows from a spreadsheet. */
import { $, catalogue, fromShown, parseNumber, saveState, setPath, setState, state, status, units } from "./core.js";
import { fieldLabel, KIND_NAMES, SEG_COLS, segOptions } from "./specs.js";
import { PROFILE_PAGE, renderAll, renderMachineNote, renderOperation, renderProfile, renderVehicle, setProfilePage } from "./form.js";
import { dropEmptyTables, inTurn, switchKind, switchUnits } from "./switching.js";
import { applyErrors, clientErrors, scheduleValidate } from "./validation.js";
import { renderBar, renderDiagnosticsInForm } from "./results.js";
import { maxLoadView } from "./maxload.js";

// ------------------------------------------------------------------ editing
function readControl(el) {
  const t = el.dataset.type;
  if (t === "bool") return el.checked || el.dataset.opt !== "1" ? el.checked : undefined;
  if (t === "select") return el.value === "" ? undefined : el.value;
  if (t === "text") return el.value.trim() === "" ? undefined : el.value.trim();
  if (t !== "num" && t !== "int") return el.value;
  const n = parseNumber(el.value);
  return n.empty ? undefined : n.value;
}
export function onEdit(ev) {
  const el = ev.target;
  const path = el.dataset && el.dataset.path;
  if (!path) return;
  if (path === "units") {
    if (ev.type === "change") inTurn(() => switchUnits(el.value));
    return;
  }
  if (path === "vehicle.kind") {
    if (ev.type === "change") inTurn(() => switchKind(el.value));
    return;
  }
  if (path === "title") state.titleEdited = true;
  if (state.opOrigin && path.startsWith("operation.") && state.opOrigin[path.slice(10)]) {
    delete state.opOrigin[path.slice(10)];
    const note = $("c-" + path);
    if (note) note.remove();
  }
  // selects and check boxes on "change"; typed fields on "input" only (their "change" on
  // blur would re-validate and disable Run just as it is clicked)
  const onChange = el.tagName === "SELECT" || el.type === "checkbox";
  if (onChange !== (ev.type === "change")) return;
  clientErrors.delete(path);
  // A number the page cannot read (text, "1,250": a thousands separator or a decimal
  // comma?) is refused beside its field, and the scenario keeps its last value; a
  // decimal comma ("12,5") is read as 12.5.
  const t = el.dataset.type;
  const parsed = t === "num" || t === "int" ? parseNumber(el.value) : null;
  if (parsed && parsed.error) clientErrors.set(path, parsed.error);
  else setPath(state.scenario, path, fromShown(path, readControl(el)));
  dropEmptyTables(state.scenario);
  if (path === "operation.suspension") {
    // the arch and skidding resistance fields come and go with the dragging
    renderOperation();
    applyErrors();
    const again = $("f-operation.suspension");
    if (again) again.focus();
  }
  if (path.startsWith("vehicle.") && state.machine) {
    state.machineEdited = true;
    renderMachineNote();
  }
  changed(`the edit of ${fieldLabel(path) || path}`, path);
}
// Every edit: the results are out of date, the page is saved and checked, and the edit
// can be undone (`label` names it; typing in one field within a moment is one edit).
export function changed(label, key) {
  record(label || "the last edit", key);
  markStale();
  saveState();
  scheduleValidate();
}

// ------------------------------------------------------------------ undo and redo
// Snapshots of what an edit changes (the scenario, the machine, the kinds kept aside);
// the results stay as they are, marked out of date.
const HISTORY_MAX = 100;
let undoStack = [];
let redoStack = [];
let current = null;
let lastKey = "";
let lastAt = 0;
// Other modules assign these through their setters (an imported binding is read-only).
export const setCurrent = (v) => (current = v);
export const snapshot = () =>
  JSON.stringify({ scenario: state.scenario, machine: state.machine, machineEdited: state.machineEdited, titleEdited: state.titleEdited, opOrigin: state.opOrigin, stash: state.stash });
export function record(label, key) {
  const now = snapshot();
  if (current === null || now === current) {
    current = now;
    return;
  }
  const t = Date.now();
  const typing = key && key === lastKey && t - lastAt < 1500 && undoStack.length && !redoStack.length;
  if (!typing) {
    undoStack.push({ snap: current, label });
    if (undoStack.length > HISTORY_MAX) undoStack.shift();
  }
  lastKey = key || "";
  lastAt = t;
  redoStack = [];
  current = now;
  renderHistory();
}
// What is loaded now, in words, for the status line.
export function loadedNow() {
  const sc = state.scenario;
  const n = (sc.segment || []).length;
  const m = catalogue.find((c) => c.name === state.machine);
  return `${sc.title || "Untitled scenario"} — ${m ? m.label : KIND_NAMES[sc.vehicle.kind] || sc.vehicle.kind}, ${n} segment${n === 1 ? "" : "s"}, ${units() === "si" ? "SI" : "US"} units`;
}
export function renderHistory() {
  const u = $("undo");
  const r = $("redo");
  if (!u || !r) return;
  u.disabled = !undoStack.length;
  r.disabled = !redoStack.length;
  u.title = undoStack.length ? `Undo ${undoStack[undoStack.length - 1].label}` : "Nothing to undo";
  r.title = redoStack.length ? `Redo ${redoStack[redoStack.length - 1].label}` : "Nothing to redo";
}
function restore(snap) {
  const s = JSON.parse(snap);
  setState({ ...state, ...s });
  current = snap;
  lastKey = "";
  clientErrors.clear();
  renderAll();
  if (state.lastRun && !$("results").hidden) renderDiagnosticsInForm();
  markStale();
  saveState();
  scheduleValidate();
  renderHistory();
}
export function undo() {
  const e = undoStack.pop();
  if (!e) return;
  redoStack.push({ snap: current, label: e.label });
  restore(e.snap);
  status(`Undone: ${e.label}. Loaded now: ${loadedNow()}.`);
}
export function redo() {
  const e = redoStack.pop();
  if (!e) return;
  undoStack.push({ snap: current, label: e.label });
  restore(e.snap);
  status(`Redone: ${e.label}. Loaded now: ${loadedNow()}.`);
}
function markStale() {
  if (state.lastRun) {
    state.stale = true;
    $("stale").hidden = false;
  }
  if (maxLoadView) $("maxload-stale").hidden = false;
  renderBar();
}
export function defaultSegment(from) {
  const s = { distance: 100, slope: 0, cone_index: units() === "si" ? 1000 : 150, soil: "fine", traffic: "single", slash: 0 };
  if (from && from.max_rut_depth !== undefined) s.max_rut_depth = from.max_rut_depth;
  if (from) {
    s.cone_index = from.cone_index ?? s.cone_index;
    s.soil = from.soil ?? s.soil;
    s.traffic = from.traffic ?? s.traffic;
    if (from.surface !== undefined) s.surface = from.surface;
  }
  return s;
}
export function profileChanged(focusSelector, label) {
  // the row to focus, on its page (a long trail's editor shows a page of rows)
  const m = focusSelector && focusSelector.match(/data-seg-(?:up|down|del)="(\d+)"|f-segment\[(\d+)\]/);
  if (m) setProfilePage(Math.floor((m[1] !== undefined ? Number(m[1]) : Number(m[2]) - 1) / PROFILE_PAGE));
  renderProfile();
  applyErrors();
  changed(label || "the profile edit");
  if (focusSelector) {
    const el = document.querySelector(focusSelector);
    if (el && !el.disabled) el.focus();
    else if (el) (el.closest("tr").querySelector("input") || el).focus();
  }
}
export function onProfileClick(ev) {
  const b = ev.target.closest("button");
  if (!b) return;
  const segs = state.scenario.segment;
  if (b.dataset.segUp !== undefined) {
    const i = Number(b.dataset.segUp);
    if (i > 0) [segs[i - 1], segs[i]] = [segs[i], segs[i - 1]];
    profileChanged(`[data-seg-up="${i - 1}"]`, `moving segment ${i + 1} up`);
  } else if (b.dataset.segDown !== undefined) {
    const i = Number(b.dataset.segDown);
    if (i < segs.length - 1) [segs[i + 1], segs[i]] = [segs[i], segs[i + 1]];
    profileChanged(`[data-seg-down="${i + 1}"]`, `moving segment ${i + 1} down`);
  } else if (b.dataset.segDel !== undefined) {
    const i = Number(b.dataset.segDel);
    if (segs.length > 1) segs.splice(i, 1);
    status(`Segment ${i + 1} deleted.`);
    profileChanged(`[data-seg-del="${Math.min(i, segs.length - 1)}"]`, `the deletion of segment ${i + 1}`);
  }
}
export function onVehicleClick(ev) {
  const b = ev.target.closest("button");
  if (!b) return;
  const v = state.scenario.vehicle;
  if (b.id === "add-gear") {
    v.gears = v.gears || [];
    if (v.gears.length >= 6) return;
    const last = v.gears[v.gears.length - 1];
    v.gears.push(last ? { speed: last.speed * 1.4, drawbar_pull: last.drawbar_pull * 0.7 } : { speed: 1.5, drawbar_pull: 10000 });
    renderVehicle();
    applyErrors();
    changed("adding a gear");
    const n = v.gears.length;
    $(`f-vehicle.gears[${n}].speed`).focus();
  } else if (b.dataset.gearDel !== undefined) {
    const i = Number(b.dataset.gearDel);
    if (v.gears.length > 1) v.gears.splice(i, 1);
    renderVehicle();
    applyErrors();
    changed(`the deletion of gear ${i + 1}`);
    $("add-gear").focus();
  }
}

// ------------------------------------------------------------------ paste from a spreadsheet

export function parseRows(text, startCol) {
  const lines = text.replace(/\r\n?/g, "\n").split("\n").filter((l) => l.trim() !== "");
  const rows = [];
  const problems = [];
  let skippedHeader = false;
  lines.forEach((line, li) => {
    const cells = line.includes("\t") ? line.split("\t") : line.trim().split(/[;\s]+/);
    const row = {};
    let bad = 0;
    cells.forEach((cell, k) => {
      const col = SEG_COLS[startCol + k];
      if (!col) return;
      const t = cell.trim();
      if (col.type === "select") {
        if (t === "") return;
        const v = t.toLowerCase().replace(/ /g, "_");
        const allowed = segOptions(col).map((o) => o[0]).filter(Boolean);
        if (allowed.includes(v)) row[col.key] = v;
        else {
          bad++;
          problems.push(`line ${li + 1}: ${col.label.toLowerCase()} '${t}' is not one of ${allowed.join(", ")}`);
        }
        return;
      }
      const n = parseNumber(t);
      if (n.empty) row[col.key] = undefined;
      else if (n.error) {
        bad++;
        problems.push(`line ${li + 1}: ${col.label.toLowerCase()} ${n.error}`);
      } else row[col.key] = n.value;
    });
    if (li === 0 && bad > 0 && bad === cells.filter((c) => c.trim() !== "").length) {
      skippedHeader = true; // a header line: every cell is text
      problems.length = 0;
      return;
    }
    rows.push(row);
  });
  return { rows, problems, skippedHeader };
}
export function applyPastedRows(parsed, startRow, mode) {
  const segs = state.scenario.segment;
  let target = mode === "replace" ? [] : segs;
  if (mode === "append") startRow = segs.length;
  parsed.rows.forEach((row, k) => {
    const i = startRow + k;
    if (!target[i]) target[i] = mode === "cell" ? defaultSegment(target[i - 1]) : { soil: "fine", traffic: "single", slash: 0 };
    for (const [key, value] of Object.entries(row)) {
      if (value === undefined) delete target[i][key];
      else target[i][key] = value;
    }
  });
  if (mode === "replace") {
    if (!target.length) return;
    state.scenario.segment = target;
  }
  const note = [
    `${parsed.rows.length} row${parsed.rows.length === 1 ? "" : "s"} pasted`,
    parsed.skippedHeader ? "header line skipped" : "",
    ...parsed.problems,
  ].filter(Boolean);
  $("paste-status").textContent = note.join("; ") + ".";
  status(note[0] + ".");
  profileChanged(undefined, mode === "replace" ? "Replace the profile" : mode === "append" ? "appending pasted rows" : "the paste into the profile");
}
export function onTablePaste(ev) {
  const el = ev.target;
  if (!el.dataset || el.dataset.col === undefined) return;
  const text = (ev.clipboardData || window.clipboardData).getData("text");
  if (!/[\t\n]/.test(text.replace(/\s+$/, ""))) return; // a single value: let the input take it
  ev.preventDefault();
  const row = Number(el.closest("tr").dataset.seg) - 1;
  applyPastedRows(parseRows(text, Number(el.dataset.col)), row, "cell");
}
