/* skidpc serve — the page's shared state and helpers: the units and the schema from the
   server, the page's state and its saving, field paths, reading and showing numbers, the
   API and the problem and status lines. */

const STORE_KEY = "skidpc.page.v1";
export const VALIDATE_DELAY = 300;

// ------------------------------------------------------------------ units (from the server)
// Each field's unit kind and each kind's label come from GET /api/fields (the schema's
// one declaration per field, skidpc.scenario.FIELD_QUANTITIES, and skidpc.units.UNIT_LABELS);
// the page declares no unit of its own.
let UNITS = { fields: {}, labels: {} };
export const kindLabel = (kind, units) => {
  const l = kind && UNITS.labels[kind];
  return l ? l[units === "si" ? "si" : "us"] : "";
};
export const fieldUnit = (section, key, units) => kindLabel(UNITS.fields[`${section}.${key}`], units);
export const unitOf = (spec, units) => fieldUnit(spec.section, spec.key, units);
// 21.12: a crawler gear's drawbar pull is a weight in SI files (kg, the scenario
// format's meaning, kept); the page shows and takes it in kN, as results give forces,
// and writes kg back (1 kg = 0.00980665 kN).
const KN_PER_KG = 0.00980665;
const pullInKn = (spec, units) => spec.section === "gears" && spec.key === "drawbar_pull" && units === "si";
export const gearUnit = (spec, units) => (pullInKn(spec, units) ? kindLabel("force", units) : unitOf(spec, units));
export const gearShown = (spec, v, units) => (pullInKn(spec, units) && typeof v === "number" ? Number((v * KN_PER_KG).toPrecision(12)) : v);
const PULL_PATH = /^vehicle\.gears\[\d+\]\.drawbar_pull$/;
export const fromShown = (path, v) => (PULL_PATH.test(path) && units() === "si" && typeof v === "number" ? Number((v / KN_PER_KG).toPrecision(12)) : v);

// ------------------------------------------------------------------ the schema (from the server)
// GET /api/schema: the allowed values of the Part C selects and which vehicle kinds take
// which tables ([vehicle.brakes], [vehicle.bogie_tracks]).
let SCHEMA = null;
function schemaProperty(def, prop) {
  const d = SCHEMA && SCHEMA.$defs && SCHEMA.$defs[def];
  return d && d.properties ? d.properties[prop] : undefined;
}
export function schemaChoices(def, prop) {
  const p = schemaProperty(def, prop) || {};
  const withEnum = p.enum ? p : (p.anyOf || []).find((a) => Array.isArray(a.enum)) || {};
  return { values: withEnum.enum || [], fallback: p.default };
}
export function kindTakes(kind, table) {
  const mapping = SCHEMA && SCHEMA.properties && SCHEMA.properties.vehicle && SCHEMA.properties.vehicle.discriminator;
  const ref = mapping && mapping.mapping && mapping.mapping[kind];
  if (!ref) return false;
  return schemaProperty(ref.split("/").pop(), table) !== undefined;
}

// ------------------------------------------------------------------ state
export let state = {
  scenario: null,
  machine: "",
  machineEdited: false,
  compareSel: [],
  lastRun: null,
  stale: false,
  stash: {},
  titleEdited: false,
  compareSettings: {},
  opOrigin: {}, // operation fields set from the catalogue: key → { machine, origin }
};
// GET /api/about: version, the limits note, the model's slip floor (%).
export let ABOUT = { version: "", limits: "", slip_floor_percent: null, max_round_trips: 500, defaults: {} };
// A model default a hint names, in the unit system shown (GET /api/about).
export const defaultText = (path, u) => ((ABOUT.defaults || {})[path] || {})[u === "si" ? "si" : "us"] || "the model's default";
export let catalogue = [];
export let busy = false;
export let ready = false; // true once the page has its units, schema, catalogue and scenario
// Other modules assign these through their setters (an imported binding is read-only).
export const setState = (v) => (state = v);
export const setAbout = (v) => (ABOUT = v);
export const setUnits = (v) => (UNITS = v);
export const setSchema = (v) => (SCHEMA = v);
export const setCatalogue = (v) => (catalogue = v);
export const setBusy = (v) => (busy = v);
export const setReady = (v) => (ready = v);

export const $ = (id) => document.getElementById(id);
export const clone = (o) => JSON.parse(JSON.stringify(o));
export const esc = (s) =>
  String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
export const units = () => (state.scenario && state.scenario.units === "si" ? "si" : "us");

export function saveState() {
  try {
    const { scenario, machine, machineEdited, compareSel, lastRun, stale, stash, titleEdited, compareSettings, opOrigin } = state;
    localStorage.setItem(STORE_KEY, JSON.stringify({ scenario, machine, machineEdited, compareSel, lastRun, stale, stash, titleEdited, compareSettings, opOrigin }));
  } catch (e) {
    /* storage full or disabled: the page still works */
  }
}
export function loadState() {
  try {
    const raw = localStorage.getItem(STORE_KEY);
    if (!raw) return null;
    const s = JSON.parse(raw);
    const sc = s && s.scenario;
    if (!sc || typeof sc !== "object" || !sc.vehicle || !sc.operation || !Array.isArray(sc.segment)) return null;
    // a run saved by an older page (no server-rendered report) is dropped, not shown
    if (s.lastRun && !(s.lastRun.report && s.lastRun.report.result)) {
      s.lastRun = null;
      s.stale = false;
    }
    return s;
  } catch (e) {
    return null;
  }
}

// ------------------------------------------------------------------ paths
function parsePath(path) {
  const parts = [];
  for (const token of path.split(".")) {
    const m = token.match(/^([^[]+)((?:\[\d+\])*)$/);
    if (!m) return null;
    parts.push(m[1]);
    for (const idx of m[2].matchAll(/\[(\d+)\]/g)) parts.push(Number(idx[1]) - 1);
  }
  return parts;
}
export function getPath(obj, path) {
  let o = obj;
  for (const p of parsePath(path) || []) {
    if (o == null) return undefined;
    o = o[p];
  }
  return o;
}
export function setPath(obj, path, value) {
  const parts = parsePath(path);
  let o = obj;
  for (let i = 0; i < parts.length - 1; i++) {
    if (o[parts[i]] == null || typeof o[parts[i]] !== "object") o[parts[i]] = typeof parts[i + 1] === "number" ? [] : {};
    o = o[parts[i]];
  }
  const last = parts[parts.length - 1];
  if (value === undefined) delete o[last];
  else o[last] = value;
}

// ------------------------------------------------------------------ reading numbers
// Every number typed or pasted into the page: a decimal point or a decimal comma
// ("12,5" is 12.5), thousands separators when they cannot be a decimal comma
// ("12,345,678", "1,234.5"); "1,250" could be either and is refused with a message, as is
// anything that is not a finite number. Never a silently dropped character.
export function parseNumber(text) {
  let s = String(text).trim().replace(/[\s\u00a0\u202f%]/g, "").replace(/\u2212/g, "-");
  if (s === "") return { empty: true };
  const shown = String(text).trim();
  if (/^[-+]?\d{1,3},\d{3}$/.test(s)) {
    const [a, b] = s.split(",");
    return { error: `"${shown}" could be ${a}${b} or ${a}.${b}: write it without the comma, or with a decimal point` };
  }
  if (/^[-+]?\d{1,3}(,\d{3}){2,}(\.\d+)?$/.test(s) || /^[-+]?\d{1,3}(,\d{3})+\.\d+$/.test(s)) s = s.replace(/,/g, "");
  else if (/^[-+]?\d*,\d+$/.test(s)) s = s.replace(",", ".");
  if (!/^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(s)) return { error: `"${shown}" is not a number` };
  const v = Number(s);
  if (!Number.isFinite(v)) return { error: `"${shown}" is too large a number` };
  return { value: v };
}

// ------------------------------------------------------------------ number display
// A field's value as shown: 4 significant digits, whole numbers kept (9979.03 kg shows
// 9979, 2.41402 km/h shows 2.414); the field keeps the full value until it is edited,
// and its title gives it.
export function fmtInput(v) {
  if (typeof v !== "number" || !Number.isFinite(v)) return "";
  if (Number.isInteger(v)) return String(v);
  const digits = Math.floor(Math.log10(Math.abs(v))) + 1;
  const dec = Math.min(12, Math.max(0, 4 - digits));
  return String(parseFloat(v.toFixed(dec)));
}
// The full value (hover), as the scenario keeps it.
export function fullInput(v) {
  if (typeof v !== "number" || !Number.isFinite(v) || fmtInput(v) === String(v)) return "";
  return String(v);
}
// A result as shown: `dec` decimals; a negative `dec` rounds to tens (forces, -1).
// One formatter per number of decimals (toLocaleString with options builds one per call:
// a long trail's results took 0.2 s of it).
const formatters = new Map();
const formatter = (dec) => {
  let f = formatters.get(dec);
  if (!f) formatters.set(dec, (f = new Intl.NumberFormat("en-US", { minimumFractionDigits: dec, maximumFractionDigits: dec })));
  return f;
};
export function fmt(v, dec) {
  if (v === null || v === undefined || Number.isNaN(v)) return "—";
  if (dec < 0) {
    const step = 10 ** -dec;
    return formatter(0).format(Math.round(Number(v) / step) * step);
  }
  return formatter(dec).format(Number(v));
}
export const full = (v) => (typeof v === "number" && Number.isFinite(v) ? String(v) : "");

// ------------------------------------------------------------------ API
export async function api(path, body, opts = {}) {
  const init = { method: body === undefined ? "GET" : "POST", headers: {} };
  if (body !== undefined) {
    if (typeof body === "string") {
      init.body = body;
      init.headers["Content-Type"] = "text/plain; charset=utf-8";
    } else {
      init.body = JSON.stringify(body);
      init.headers["Content-Type"] = "application/json";
    }
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    return { ok: false, status: 0, data: { title: "No connection", detail: "cannot reach the skidpc server — is `skidpc serve` still running?" } };
  }
  if (res.ok) {
    if (opts.blob) return { ok: true, status: res.status, blob: await res.blob() };
    try {
      return { ok: true, status: res.status, data: await res.json() };
    } catch (e) {
      return { ok: false, status: res.status, data: { title: "Bad response", detail: "the server's answer could not be read" } };
    }
  }
  let data = null;
  try {
    data = await res.json();
  } catch (e) {
    data = null;
  }
  if (!data || typeof data !== "object") data = { title: "Error", detail: `the server answered ${res.status}` };
  return { ok: false, status: res.status, data };
}
// Only the problem's own text ever reaches the page: title, detail and errors lines.
export function problemText(data) {
  const title = typeof data.title === "string" ? data.title : "Error";
  const detail = typeof data.detail === "string" ? data.detail : "";
  return { title, detail, errors: Array.isArray(data.errors) ? data.errors.filter((e) => typeof e === "string") : [] };
}
export function showProblem(data, context) {
  const box = $("problem");
  if (!data) {
    box.hidden = true;
    box.textContent = "";
    return;
  }
  const p = problemText(data);
  box.innerHTML = "";
  const h = document.createElement("p");
  h.innerHTML = `<strong>${esc(context ? context + ": " : "")}${esc(p.title)}</strong>`;
  box.append(h);
  if (p.errors.length) {
    const ul = document.createElement("ul");
    for (const e of p.errors) {
      const li = document.createElement("li");
      li.textContent = e;
      ul.append(li);
    }
    box.append(ul);
  } else if (p.detail) {
    const d = document.createElement("p");
    d.textContent = p.detail;
    box.append(d);
  }
  const close = document.createElement("button");
  close.type = "button";
  close.textContent = "Dismiss";
  close.addEventListener("click", () => showProblem(null));
  box.append(close);
  box.hidden = false;
}
export function status(text) {
  $("status").textContent = text;
}
