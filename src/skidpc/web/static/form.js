/* skidpc serve — building the form: the vehicle, operation, model and maximum-load fields,
   the profile editor and its pager, the machine select and the compare list. */
import { $, catalogue, esc, fieldUnit, fmtInput, fullInput, gearShown, gearUnit, kindTakes, state, unitOf, units } from "./core.js";
import {
  BOGIE_TRACKS, BRAKES, dragged, family, FRONT_BOGIE, GEAR_COLS, KIND_NAMES, MAX_LOAD, MODEL,
  OPERATION_BRAKING, OPERATION_CEILINGS, OPERATION_RIGID, operationSpecs, SEG_COLS, segOptions,
  selectOptions, TIRES, TRACKED, VEHICLE_COMMON, WHEELED,
} from "./specs.js";
import { originNote } from "./switching.js";
import { applyErrors, updateButtons } from "./validation.js";
import { renderDiagnosticsInForm } from "./results.js";

// ------------------------------------------------------------------ building the form
function fieldHtml(spec, path, value, u) {
  const id = "f-" + path;
  const unit = unitOf(spec, u);
  const hintText = typeof spec.hint === "function" ? spec.hint(u) : spec.hint;
  const hint = hintText ? `<p class="hint" id="h-${esc(path)}">${esc(hintText)}</p>` : "";
  const described = `m-${esc(path)}${spec.hint ? " h-" + esc(path) : ""}`;
  let control;
  if (spec.type === "bool") {
    return `<div class="field check"><input type="checkbox" id="${esc(id)}" data-path="${esc(path)}" data-type="bool" data-opt="${spec.opt ? 1 : 0}" aria-describedby="${described}"${value ? " checked" : ""}>
        <label for="${esc(id)}">${esc(spec.label)}</label>${hint}<p class="msg" id="m-${esc(path)}"></p></div>`;
  }
  if (spec.type === "select") {
    const opts = selectOptions(spec)
      .map(([v, l]) => `<option value="${esc(v)}"${(value ?? "") === v ? " selected" : ""}>${esc(l)}</option>`)
      .join("");
    control = `<select id="${esc(id)}" data-path="${esc(path)}" data-type="select" aria-describedby="${described}">${opts}</select>`;
  } else if (spec.type === "text") {
    control = `<input type="text" id="${esc(id)}" data-path="${esc(path)}" data-type="text" data-opt="1" value="${esc(value ?? "")}" aria-describedby="${described}" placeholder="${esc(spec.placeholder || "")}" autocomplete="off" spellcheck="false">`;
  } else {
    control = `<input type="text" inputmode="${spec.type === "int" ? "numeric" : "decimal"}" autocomplete="off" spellcheck="false" id="${esc(id)}" data-path="${esc(path)}" data-type="${spec.type || "num"}" data-opt="${spec.opt ? 1 : 0}" value="${esc(fmtInput(value))}" title="${esc(fullInput(value))}" aria-describedby="${described}"${spec.opt ? ` placeholder="${esc(spec.placeholder || "default")}"` : ""}>`;
  }
  return `<div class="field"><label for="${esc(id)}">${esc(spec.label)}${unit ? ` <span class="u">(${esc(unit)})</span>` : ""}</label>
      <div class="with-unit">${control}<span class="u" aria-hidden="true">${esc(unit)}</span></div>${hint}${originNote(path)}
      <p class="msg" id="m-${esc(path)}"></p></div>`;
}
function groupHtml(title, specs, prefix, obj, u, groupPath, note) {
  const fields = specs.map((s) => fieldHtml(s, `${prefix}.${s.key}`, obj ? obj[s.key] : undefined, u)).join("");
  const hint = note ? `<p class="hint">${esc(note)}</p>` : "";
  return `<fieldset class="group" id="g-${esc(groupPath || prefix)}"><legend>${esc(title)}</legend>${hint}
      <p class="msg group-msg" id="m-${esc(groupPath || prefix)}"></p><div class="fields">${fields}</div></fieldset>`;
}
// The fields of a list that apply to a vehicle kind (tracked machines take no `wheeled` field).
export const applying = (specs, kind) => specs.filter((s) => !s.wheeled || family(kind) === "wheeled");

export function renderVehicle() {
  const v = state.scenario.vehicle || {};
  const u = units();
  const common =
    family(v.kind) === "tracked"
      ? VEHICLE_COMMON.map((f) =>
          f.key === "driveline_efficiency" ? { ...f, opt: true, hint: "not used by the crawler model (the gear curve carries the power)" } : f,
        )
      : VEHICLE_COMMON;
  let html = groupHtml("Machine", common, "vehicle", v, u, "vehicle.machine");
  if (family(v.kind) === "wheeled") {
    html += groupHtml("Wheels", kindTakes(v.kind, "front_bogie") ? [...WHEELED, FRONT_BOGIE] : WHEELED, "vehicle", v, u, "vehicle.wheels");
    html += groupHtml("Tires", TIRES, "vehicle.tires", v.tires || {}, u);
    if (kindTakes(v.kind, "brakes")) {
      html += groupHtml("Brakes", BRAKES, "vehicle.brakes", v.brakes, u, "vehicle.brakes", "The braking analysis runs when the operation gives a stopping distance.");
    }
    if (kindTakes(v.kind, "bogie_tracks")) {
      html += groupHtml("Bogie tracks", BOGIE_TRACKS, "vehicle.bogie_tracks", v.bogie_tracks, u, "vehicle.bogie_tracks", "A track over each side's bogie; leave both empty for bare tires.");
    }
  } else {
    html += groupHtml("Track", TRACKED, "vehicle", v, u, "vehicle.track");
    html += gearsHtml(v.gears || [], u);
  }
  $("vehicle-fields").innerHTML = html;
  $("f-vehicle.kind").value = v.kind || "rubber_tired_skidder";
  renderMachineSelect();
}
function gearsHtml(gears, u) {
  const rows = gears
    .map((g, i) => {
      const n = i + 1;
      const cells = GEAR_COLS.map((c) => {
        const path = `vehicle.gears[${n}].${c.key}`;
        const v = gearShown(c, g[c.key], u);
        return `<td><label class="vh" for="f-${esc(path)}">Gear ${n} ${esc(c.label.toLowerCase())} (${esc(gearUnit(c, u))})</label>
            <input type="text" inputmode="decimal" autocomplete="off" spellcheck="false" id="f-${esc(path)}" data-path="${esc(path)}" data-type="num" value="${esc(fmtInput(v))}" title="${esc(fullInput(v))}" aria-describedby="m-${esc(path)}">
            <span class="msg" id="m-${esc(path)}"></span></td>`;
      }).join("");
      return `<tr id="row-vehicle.gears[${n}]"><th scope="row">${n}</th>${cells}
          <td class="actions"><button type="button" data-gear-del="${i}"${gears.length <= 1 ? " disabled" : ""}><span aria-hidden="true">✕</span><span class="vh">Delete gear ${n}</span></button>
          <span class="msg" id="m-vehicle.gears[${n}]"></span></td></tr>`;
    })
    .join("");
  return `<fieldset class="group"><legend>Gears (lowest first, 1 to 6)</legend>
      <p class="msg group-msg" id="m-vehicle.gears"></p>
      <div class="scroll"><table class="edit-table" id="gears"><thead><tr><th scope="col">Gear</th>
${GEAR_COLS.map((c) => `<th scope="col">${esc(c.label)} <span class="u">${esc(gearUnit(c, u))}</span></th>`).join("")}
      <th scope="col"><span class="vh">Actions</span></th></tr></thead><tbody>${rows}</tbody></table></div>
      <div class="row-actions"><button type="button" id="add-gear"${gears.length >= 6 ? " disabled" : ""}>Add gear</button></div></fieldset>`;
}
export function renderOperation() {
  const op = state.scenario.operation || {};
  const u = units();
  const kind = state.scenario.vehicle.kind;
  const specs = operationSpecs(u).filter((s) => !s.dragged || dragged(state.scenario));
  let html = `<div class="fields">${specs.map((s) => fieldHtml(s, `operation.${s.key}`, op[s.key], u)).join("")}</div>`;
  const braking = applying(OPERATION_BRAKING, kind);
  if (braking.length) html += groupHtml("Braking", braking, "operation", op, u, "operation.braking", "Give a stopping distance to check the brakes and limit the speed to what stops in time.");
  html += groupHtml("Speed ceilings", OPERATION_CEILINGS, "operation", op, u, "operation.ceilings", "The speed on every segment is at most the surface's published speed (skidpc surfaces) or your own ceiling.");
  html += groupHtml("Rigid log (hold point)", OPERATION_RIGID, "operation", op, u, "operation.rigid", "Used with the rigid log model (Model above).");
  $("operation-fields").innerHTML = html;
}
function renderModel() {
  const kind = state.scenario.vehicle.kind;
  $("model-fields").innerHTML = `<div class="fields">${applying(MODEL, kind)
    .map((s) => fieldHtml(s, `model.${s.key}`, (state.scenario.model || {})[s.key], units()))
    .join("")}</div>`;
}
function renderMaxLoadFields() {
  const kind = state.scenario.vehicle.kind;
  $("maxload-fields").innerHTML = `<div class="fields">${applying(MAX_LOAD, kind)
    .map((s) => fieldHtml(s, `max_load.${s.key}`, (state.scenario.max_load || {})[s.key], units()))
    .join("")}</div>`;
}
// Everything whose fields depend on the vehicle kind.
export function renderKindFields() {
  renderVehicle();
  renderModel();
  renderOperation();
  renderMaxLoadFields();
}
// Past LONG_PROFILE segments the profile editor shows PROFILE_PAGE rows at a time (a
// pager above it): each of its inputs is a layer the browser walks at every layout and
// paint, and 2,000 rows of them took 4 s of the 5 to show a run (issue 21.18).
const LONG_PROFILE = 100;
export const PROFILE_PAGE = 50;
export let profilePage = 0;
// Other modules assign these through their setters (an imported binding is read-only).
export const setProfilePage = (v) => (profilePage = v);
const profileRange = (n) => (n > LONG_PROFILE ? [profilePage * PROFILE_PAGE, Math.min(n, (profilePage + 1) * PROFILE_PAGE)] : [0, n]);
// Shows the page of the editor holding segment `seg` (1-based); true when it changed.
export function profileShow(seg) {
  const n = (state.scenario.segment || []).length;
  const p = n > LONG_PROFILE ? Math.max(0, Math.min(Math.ceil(n / PROFILE_PAGE) - 1, Math.floor((seg - 1) / PROFILE_PAGE))) : 0;
  if (p === profilePage) return false;
  profilePage = p;
  renderProfile();
  applyErrors();
  renderDiagnosticsInForm();
  return true;
}
// Focuses a segment's field (its distance without a field named), on its page.
export function goToSegment(seg, path) {
  profileShow(seg);
  const el = (path && $("f-" + path)) || $(`f-segment[${seg}].distance`);
  if (el) el.focus();
}
export function renderProfile() {
  const segs = state.scenario.segment || [];
  const u = units();
  const body = $("profile-body");
  const last = Math.max(0, Math.ceil(segs.length / PROFILE_PAGE) - 1);
  if (profilePage > last || segs.length <= LONG_PROFILE) profilePage = segs.length <= LONG_PROFILE ? 0 : last;
  const [r0, r1] = profileRange(segs.length);
  $("profile-pager").hidden = segs.length <= LONG_PROFILE;
  $("profile-range").textContent = `Segments ${r0 + 1}–${r1} of ${segs.length}`;
  $("profile-prev").disabled = r0 === 0;
  $("profile-next").disabled = r1 >= segs.length;
  body.innerHTML = segs
    .slice(r0, r1)
    .map((s, k) => {
      const i = r0 + k;
      const n = i + 1;
      const cells = SEG_COLS.map((c, ci) => {
        const path = `segment[${n}].${c.key}`;
        const unit = unitOf(c, u);
        const lab = `<label class="vh" for="f-${esc(path)}">Segment ${n} ${esc(c.label.toLowerCase())}${unit ? ` (${esc(unit)})` : ""}</label>`;
        let control;
        if (c.type === "select") {
          const options = segOptions(c);
          const val = s[c.key] ?? options[0][0];
          control = `<select id="f-${esc(path)}" data-path="${esc(path)}" data-type="select" data-col="${ci}" aria-describedby="m-${esc(path)}">${options
            .map(([v, l]) => `<option value="${esc(v)}"${val === v ? " selected" : ""}>${esc(l)}</option>`)
            .join("")}</select>`;
        } else {
          control = `<input type="text" inputmode="decimal" autocomplete="off" spellcheck="false" id="f-${esc(path)}" data-path="${esc(path)}" data-type="num" data-opt="${c.opt ? 1 : 0}" data-col="${ci}" value="${esc(fmtInput(s[c.key]))}" title="${esc(fullInput(s[c.key]))}" aria-describedby="m-${esc(path)}"${c.key === "max_rut_depth" || c.key.startsWith("speed_limit") ? ` placeholder="${c.key === "max_rut_depth" ? "none" : "default"}"` : ""}>`;
        }
        return `<td>${lab}${control}<span class="msg" id="m-${esc(path)}"></span></td>`;
      }).join("");
      return `<tr id="row-segment[${n}]" class="seg-row" data-seg="${n}"><th scope="row">${n}</th>${cells}
          <td class="actions">
            <button type="button" data-seg-up="${i}"${i === 0 ? " disabled" : ""}><span aria-hidden="true">↑</span><span class="vh">Move segment ${n} up</span></button>
            <button type="button" data-seg-down="${i}"${i === segs.length - 1 ? " disabled" : ""}><span aria-hidden="true">↓</span><span class="vh">Move segment ${n} down</span></button>
            <button type="button" data-seg-del="${i}"${segs.length <= 1 ? " disabled" : ""}><span aria-hidden="true">✕</span><span class="vh">Delete segment ${n}</span></button>
          </td></tr>
          <tr class="seg-note" id="note-segment[${n}]" hidden><td colspan="${SEG_COLS.length + 2}">
            <p class="msg" id="m-segment[${n}]"></p><div class="diag-note" id="d-segment[${n}]"></div></td></tr>`;
    })
    .join("");
  for (const el of document.querySelectorAll("[data-field]")) {
    const [section, key] = el.dataset.field.split(".");
    const unit = fieldUnit(section, key, u);
    el.textContent = unit ? `(${unit})` : "";
  }
}
function renderMachineSelect() {
  const kind = state.scenario.vehicle.kind;
  const sel = $("machine");
  const opts = catalogue
    .filter((m) => m.kind === kind)
    .map((m) => `<option value="${esc(m.name)}">${esc(m.label || m.name)}</option>`)
    .join("");
  sel.innerHTML = `<option value="">(own values — edit the fields below)</option>${opts}`;
  const known = catalogue.some((m) => m.name === state.machine && m.kind === kind);
  sel.value = known ? state.machine : "";
  renderMachineNote();
}
export function renderMachineNote() {
  const note = $("machine-note");
  const figures = $("machine-figures");
  const m = catalogue.find((c) => c.name === state.machine);
  if (!m || $("machine").value !== m.name) {
    note.textContent = "";
    figures.hidden = true;
    return;
  }
  note.textContent = `${m.source ? "Source: " + m.source : ""}${state.machineEdited ? " — fields edited after loading the machine." : ""}`;
  // Which figures are published (with their citation) and which are estimated.
  const published = Object.entries(m.sources || {});
  const estimated = Object.entries(m.estimates || {});
  const rows = (entries, kind) =>
    entries.map(([field, text]) => `<dt>${esc(field)} <span class="tag">${kind}</span></dt><dd>${esc(text)}</dd>`).join("");
  figures.querySelector("summary").textContent =
    `Where the figures come from: ${published.length} published, ${estimated.length} estimated`;
  figures.querySelector("dl").innerHTML = rows(published, "published") + rows(estimated, "estimated");
  figures.hidden = published.length + estimated.length === 0;
}
export function renderCompareList() {
  const box = $("compare-list");
  const kinds = Object.keys(KIND_NAMES);
  box.innerHTML = kinds
    .map((k) => {
      const ms = catalogue.filter((m) => m.kind === k);
      if (!ms.length) return "";
      return `<div class="compare-kind"><p class="kind-name">${esc(KIND_NAMES[k])}</p>${ms
        .map((m, i) => {
          const id = `cmp-${k}-${i}`;
          const on = state.compareSel.includes(m.name) ? " checked" : "";
          return `<div class="check"><input type="checkbox" id="${esc(id)}" value="${esc(m.name)}" data-compare${on}><label for="${esc(id)}">${esc(m.label || m.name)}</label></div>`;
        })
        .join("")}</div>`;
    })
    .join("");
  updateButtons();
}
export function renderAll() {
  $("f-title").value = state.scenario.title || "";
  $("f-units").value = units();
  renderKindFields();
  renderProfile();
  applyErrors();
  renderDiagnosticsInForm();
}
