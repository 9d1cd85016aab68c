/* skidpc serve — the browser front-end. Vanilla JS, no build step; talks to the JSON API
   of skidpc.web.app. Every number is kept in the scenario's own unit system; the page
   only rounds for display. */
"use strict";

(() => {
  const STORE_KEY = "skidpc.page.v1";
  const VALIDATE_DELAY = 300;

  // ------------------------------------------------------------------ units (from the server)
  // Each field's unit kind and each kind's label come from GET /api/fields (the schema's
  // one declaration per field, skidpc.scenario.FIELD_QUANTITIES, and skidpc.units.UNIT_LABELS);
  // the page declares no unit of its own.
  let UNITS = { fields: {}, labels: {} };
  const kindLabel = (kind, units) => {
    const l = kind && UNITS.labels[kind];
    return l ? l[units === "si" ? "si" : "us"] : "";
  };
  const fieldUnit = (section, key, units) => kindLabel(UNITS.fields[`${section}.${key}`], units);
  const unitOf = (spec, units) => fieldUnit(spec.section, spec.key, units);
  // 21.12: a crawler gear's drawbar pull is a weight in SI files (kg, the scenario
  // format's meaning, kept); the page shows and takes it in kN, as results give forces,
  // and writes kg back (1 kg = 0.00980665 kN).
  const KN_PER_KG = 0.00980665;
  const pullInKn = (spec, units) => spec.section === "gears" && spec.key === "drawbar_pull" && units === "si";
  const gearUnit = (spec, units) => (pullInKn(spec, units) ? kindLabel("force", units) : unitOf(spec, units));
  const gearShown = (spec, v, units) => (pullInKn(spec, units) && typeof v === "number" ? Number((v * KN_PER_KG).toPrecision(12)) : v);
  const PULL_PATH = /^vehicle\.gears\[\d+\]\.drawbar_pull$/;
  const fromShown = (path, v) => (PULL_PATH.test(path) && units() === "si" && typeof v === "number" ? Number((v / KN_PER_KG).toPrecision(12)) : v);

  // ------------------------------------------------------------------ the schema (from the server)
  // GET /api/schema: the allowed values of the Part C selects and which vehicle kinds take
  // which tables ([vehicle.brakes], [vehicle.bogie_tracks]).
  let SCHEMA = null;
  function schemaProperty(def, prop) {
    const d = SCHEMA && SCHEMA.$defs && SCHEMA.$defs[def];
    return d && d.properties ? d.properties[prop] : undefined;
  }
  function schemaChoices(def, prop) {
    const p = schemaProperty(def, prop) || {};
    const withEnum = p.enum ? p : (p.anyOf || []).find((a) => Array.isArray(a.enum)) || {};
    return { values: withEnum.enum || [], fallback: p.default };
  }
  function kindTakes(kind, table) {
    const mapping = SCHEMA && SCHEMA.properties && SCHEMA.properties.vehicle && SCHEMA.properties.vehicle.discriminator;
    const ref = mapping && mapping.mapping && mapping.mapping[kind];
    if (!ref) return false;
    return schemaProperty(ref.split("/").pop(), table) !== undefined;
  }

  // ------------------------------------------------------------------ field specs (scenario.py)
  // type: num (default) | int | bool | select | text ; opt: may be left empty (default used).
  // section: the scenario table the field belongs to (its unit is looked up by section.key).
  const fieldsOf = (section) => (key, label, extra = {}) => ({ section, key, label, ...extra });
  const F = fieldsOf("vehicle");
  const FT = fieldsOf("tires");
  const FG = fieldsOf("gears");
  const FO = fieldsOf("operation");
  const FS = fieldsOf("segment");
  const FB = fieldsOf("brakes");
  const FK = fieldsOf("bogie_tracks");
  const FM = fieldsOf("model");
  const FX = fieldsOf("max_load");
  const VEHICLE_COMMON = [
    F("weight", "Empty machine weight"),
    F("engine_power", "Engine (flywheel) power"),
    F("driveline_efficiency", "Driveline efficiency"),
    F("cg_x", "Centre of gravity, x", {
      hint: () => (family(currentKind()) === "tracked" ? "behind the front of the track" : "behind the front axle"),
    }),
    F("cg_height", "Centre of gravity height"),
    F("hitch_x", "Lead point / load centre, x", {
      hint: () =>
        ({
          rubber_tired_skidder: "the lead point, behind the rear axle",
          forwarder: "the load centre, ahead of the bogie",
          clambunk_skidder: "the load centre, ahead of the bogie",
          tracked_skidder: "the lead point, from the front of the track",
        })[currentKind()] || "",
    }),
    F("hitch_height", "Lead point height"),
    F("min_speed", "Lowest usable speed", { opt: true, hint: (u) => `empty or 0: ${defaultText("vehicle.min_speed", u)}` }),
    F("max_speed", "Speed cap", { opt: true, hint: (u) => `empty or 0: ${defaultText("vehicle.max_speed", u)}` }),
  ];
  const WHEELED = [
    F("wheelbase", "Wheelbase", { hint: "front axle to rear axle or bogie centre" }),
    F("ballast_per_front_wheel", "Ballast per front wheel", { opt: true }),
  ];
  // Part D (D-5): a forwarder's or clambunk's front axle as a bogie of four tires.
  const FRONT_BOGIE = F("front_bogie", "Front bogie (four front tires, as on eight-wheel machines)", {
    type: "bool",
    opt: true,
    hint: "unticked: one front axle of two tires, SkidPC 2000's model",
  });
  const TIRES = [
    FT("diameter", "Tire diameter"),
    FT("width", "Section width"),
    FT("rim_diameter", "Rim diameter"),
    FT("ply_rating", "Ply rating"),
    FT("front_inflation", "Front inflation pressure"),
    FT("rear_inflation", "Rear inflation pressure"),
    FT("front_rated_load", "Rated load per front tire", { opt: true, hint: "the maker's published rating; empty: the seed's formula" }),
    FT("rear_rated_load", "Rated load per rear tire", { opt: true, hint: "the maker's published rating; empty: the seed's formula" }),
    FT("size", "Tire size", {
      type: "text",
      opt: true,
      placeholder: "none",
      hint: "as makers print it, e.g. 30.5L-32; with its ply rating in the tire table, the maker's rating is the default of the rated loads",
    }),
    FT("deflection_ratio", "Tire deflection ratio (deflection / section height)", {
      opt: true,
      hint: "used by the Brixius traction model and bogie tracks; empty: 0.20",
    }),
  ];
  // Part C tables (extensions.md). Selects with `choices: [schema definition, property]`
  // take their allowed values from /api/schema; `wheeled`: not for a tracked machine.
  const BRAKES = [
    FB("braked", "Braked axles", { type: "select", choices: ["Brakes", "braked"] }),
    FB("adhesion", "Braking adhesion coefficient", { opt: true, hint: "empty: the soil's traction limit at full slip" }),
    FB("brake_power", "Brake and retarder power", { opt: true, hint: "absorbed continuously; gives the brake-capacity speed" }),
  ];
  const BOGIE_TRACKS = [
    FK("width", "Track width", { opt: true, placeholder: "none" }),
    FK("contact_length", "Track length on the ground under one bogie", { opt: true, placeholder: "none" }),
  ];
  const MODEL = [
    FM("traction", "Traction equations", { type: "select", choices: ["ModelOptions", "traction"], implied: "ashmore", wheeled: true }),
    FM("log", "Log model", { type: "select", choices: ["ModelOptions", "log"] }),
    FM("rut", "Rut model", { type: "select", choices: ["ModelOptions", "rut"], implied: "wronski_humphreys", wheeled: true }),
  ];
  const OPERATION_BRAKING = [
    FO("stopping_distance", "Stopping distance", { opt: true, wheeled: true, placeholder: "none", hint: "given: the braking analysis runs" }),
    FO("reaction_time", "Reaction time", { opt: true, wheeled: true, hint: "empty: 1.5" }),
  ];
  // Speed ceilings of every segment (Part D): a surface class's published speeds, or the
  // operator's own ceilings (which win over the surface's).
  const OPERATION_CEILINGS = [
    FO("surface", "Trail surface", { type: "select", choices: ["Operation", "surface"] }),
    FO("speed_limit_loaded", "Speed ceiling, loaded", { opt: true, placeholder: "none", hint: "wins over the surface's" }),
    FO("speed_limit_unloaded", "Speed ceiling, unloaded", { opt: true, placeholder: "none", hint: "wins over the surface's" }),
  ];
  const OPERATION_RIGID = [
    FO("hold_distance", "Hold point from the log's held end", { opt: true, hint: "rigid log model: 0 for a choker, more for a grapple; empty: 0" }),
    FO("log_cg_distance", "Log centre of gravity from the held end", { opt: true, hint: "rigid log model; empty: 0.4 × log length butt first, 0.6 top first" }),
  ];
  const MAX_LOAD = [
    FX("max_slip", "Largest acceptable slip", { opt: true, hint: "a fraction, loaded and unloaded; empty: 0.55" }),
    FX("required_trips", "Round trips each segment must carry", { type: "int", opt: true, hint: "before the rut limit; needs a max rut depth on every segment" }),
    FX("max_rear_front_ratio", "Largest rear / front axle load ratio", { opt: true, wheeled: true, hint: "loaded" }),
    FX("max_front_axle_load", "Largest front axle load", { opt: true, wheeled: true }),
    FX("max_rear_axle_load", "Largest rear axle (bogie) load", { opt: true, wheeled: true }),
  ];
  // How the page names the allowed values the schema gives (a value not named here is
  // shown as it is).
  const CHOICE_NAMES = {
    ashmore: "Ashmore (SkidPC 2000)",
    brixius: "Brixius 1987",
    wismer_luth: "Wismer and Luth 1974",
    wronski_humphreys: "Wronski and Humphreys 1994 (SkidPC 2000)",
    maclaurin: "Maclaurin 1990 (WES mobility number)",
    forest_road: "forest road",
    skid_road: "skid road (built)",
    skid_trail: "skid trail (unprepared)",
    unprepared: "unprepared ground",
    whole_tree: "whole tree (arch / no arch, SkidPC 2000)",
    rigid: "rigid log held at one point",
    all: "all axles",
    rear: "rear axle only",
    front: "front axle only",
  };
  // Tables that are left out of the scenario when none of their fields is given.
  const OPTIONAL_TABLES = ["vehicle.brakes", "vehicle.bogie_tracks", "model", "max_load"];
  // Error codes of a run that fails on its load: the diagnostic offers the largest load
  // that passes on that segment (the maximum-load search).
  const LOAD_ERRORS = new Set([
    "tire_load_exceeded",
    "load_exceeds_capacity",
    "instability_front_tires",
    "instability_rear_tires",
    "insufficient_power",
    "insufficient_power_lowest_gear",
    "insufficient_power_breakout",
    "breakout_exceeds_traction",
    "tractive_effort_exceeded",
    "cannot_hold_on_grade",
    "insufficient_traction",
    "log_lifts_off",
  ]);
  const TRACKED = [
    F("track_length", "Track length on the ground"),
    F("track_width", "Track (shoe) width"),
    F("grouser_height", "Grouser height"),
    F("shoe_area", "Ground area of one shoe"),
    F("track_type", "Track type", {
      type: "select",
      options: [["rigid", "rigid"], ["flexible", "flexible"]],
    }),
    F("track_rollers", "Track rollers per side", { type: "int", opt: true, hint: "rigid track" }),
    F("road_wheels", "Road wheels per side", { type: "int", opt: true, hint: "flexible track" }),
    F("road_wheel_diameter", "Roller / road wheel diameter", {
      opt: true,
      hint: "needed for the rut depth",
    }),
    F("min_clearance", "Minimum ground clearance"),
    F("powershift", "Powershift transmission", { type: "bool" }),
    F("compaction_resistance_factor", "Compaction resistance factor", { opt: true }),
  ];
  const GEAR_COLS = [
    FG("speed", "Speed"),
    FG("drawbar_pull", "Drawbar pull"),
  ];
  const OPERATION = [
    FO("turn_weight", "Turn weight (logs of one turn)"),
    FO("log_length", "Tree / log length", { opt: true, hint: "required when the logs are dragged" }),
    FO("suspension", "Log suspension", {
      type: "select",
      options: [["", "default (forwarder: full, else dragged)"], ["dragged", "dragged"], ["full", "full (carried clear)"]],
    }),
    FO("butt_first", "Butt first", { type: "bool" }),
    FO("arch", "Arch or fairlead", { type: "bool", dragged: true }),
    FO("skid_resistance", "Skidding resistance coefficient", { opt: true, hint: "empty or 0: 0.6", dragged: true }),
    FO("workpace", "Workpace", { opt: true, hint: "of the modelled optimum; empty or 0: 100" }),
    FO("terminal_time", "Terminal time per turn", { hint: "hook, unhook, deck (forwarder: load + unload)" }),
    FO("delay", "Delays", { opt: true }),
    FO("operating_cost", "Operating cost"),
    FO("weight_per_mbf", "Log weight per MBF", { opt: true, hint: "one log weight (per MBF, CCF or m³) is needed" }),
    FO("weight_per_ccf", "Log weight per CCF", { opt: true }),
    FO("weight_per_m3", "Log weight per m³", { opt: true, hint: "gives production in m³/hr and cost per m³" }),
    FO("required_trips", "Round trips the trail must carry", { type: "int", opt: true, placeholder: "none", hint: "a segment whose rut limit comes first is a finding; needs a max rut depth on every segment" }),
  ];
  // SI users think in m³: the page lists the m³ weight first in SI.
  const WEIGHT_KEYS = ["weight_per_mbf", "weight_per_ccf", "weight_per_m3"];
  function operationSpecs(u) {
    if (u !== "si") return OPERATION;
    const rest = OPERATION.filter((s) => !WEIGHT_KEYS.includes(s.key));
    const at = OPERATION.findIndex((s) => s.key === WEIGHT_KEYS[0]);
    const w = OPERATION.filter((s) => WEIGHT_KEYS.includes(s.key));
    return [...rest.slice(0, at), w[2], w[0], w[1], ...rest.slice(at)];
  }
  const SEG_COLS = [
    FS("distance", "Distance"),
    FS("slope", "Slope"),
    FS("cone_index", "Cone index"),
    FS("soil", "Soil", { type: "select", options: [["fine", "fine"], ["coarse", "coarse"]] }),
    FS("traffic", "Traffic", { type: "select", options: [["single", "single"], ["multiple", "multiple"]] }),
    FS("slash", "Slash", { opt: true }),
    FS("max_rut_depth", "Max rut depth", { opt: true }),
    // Part D (D-1): the segment's surface class and its own speed ceilings (empty: the
    // operation's)
    FS("surface", "Surface", { type: "select", choices: ["Segment", "surface"], implied: "the operation's" }),
    FS("speed_limit_loaded", "Speed ceiling loaded", { opt: true }),
    FS("speed_limit_unloaded", "Speed ceiling unloaded", { opt: true }),
  ];
  // A segment column's choices: its own, or the schema's after "default".
  const segOptions = (c) => c.options || selectOptions(c);
  const KIND_NAMES = {
    rubber_tired_skidder: "Rubber-tired skidder",
    forwarder: "Forwarder",
    clambunk_skidder: "Clambunk skidder",
    tracked_skidder: "Tracked skidder",
  };
  const family = (kind) => (kind === "tracked_skidder" ? "tracked" : "wheeled");
  const currentKind = () => (state.scenario && state.scenario.vehicle ? state.scenario.vehicle.kind : "");
  // Whether the logs are dragged (a forwarder carries them unless told otherwise): the
  // arch and the skidding resistance matter only then.
  const dragged = (sc) => {
    const s = (sc.operation || {}).suspension;
    return s === "dragged" || (s === undefined && sc.vehicle.kind !== "forwarder");
  };
  // A field's name as the page shows it ("Empty machine weight", "Segment 2 cone index"),
  // for messages in words rather than field paths.
  const SECTION_SPECS = {
    vehicle: [...VEHICLE_COMMON, ...WHEELED, FRONT_BOGIE, ...TRACKED],
    "vehicle.tires": TIRES,
    "vehicle.brakes": BRAKES,
    "vehicle.bogie_tracks": BOGIE_TRACKS,
    model: MODEL,
    operation: [...OPERATION, ...OPERATION_BRAKING, ...OPERATION_CEILINGS, ...OPERATION_RIGID],
    max_load: MAX_LOAD,
  };
  function fieldLabel(path) {
    if (!path) return "";
    if (path === "title") return "Title";
    let m = path.match(/^segment\[(\d+)\](?:\.(\w+))?$/);
    if (m) {
      const c = m[2] && SEG_COLS.find((x) => x.key === m[2]);
      return `Segment ${m[1]}${c ? " " + c.label.toLowerCase() : m[2] ? " " + m[2].replace(/_/g, " ") : ""}`;
    }
    m = path.match(/^vehicle\.gears\[(\d+)\](?:\.(\w+))?$/);
    if (m) {
      const c = m[2] && GEAR_COLS.find((x) => x.key === m[2]);
      return `Gear ${m[1]}${c ? " " + c.label.toLowerCase() : ""}`;
    }
    const cut = path.lastIndexOf(".");
    const spec = cut > 0 && (SECTION_SPECS[path.slice(0, cut)] || []).find((x) => x.key === path.slice(cut + 1));
    if (spec) return spec.label;
    const group = { vehicle: "The machine", "vehicle.tires": "The tires", "vehicle.gears": "The gears", operation: "The operation", segment: "The profile", max_load: "The largest-load settings", model: "The model" }[path];
    return group || "";
  }
  // The library's wording made plain: "Input should be greater than 0" → "must be
  // greater than 0".
  const plainMessage = (m) =>
    String(m)
      .replace(/^Input should be /, "must be ")
      .replace(/^Field required$/, "is required")
      .replace(/^Input should be a valid number.*$/, "must be a number");
  // "vehicle.weight = -5000: Input should be greater than 0" → "Empty machine weight must
  // be greater than 0 (-5000 given)"; the field path stays on hover.
  function wordLine(line, path, message) {
    const name = fieldLabel(path);
    if (!name) return line;
    const given = line.match(/^[^\s:]+ = ([^:]*):/);
    const text = plainMessage(message);
    return `${name}${/^(must|is) /.test(text) ? " " : ": "}${text}${given ? ` (${given[1].trim()} given)` : ""}`;
  }

  // ------------------------------------------------------------------ state
  let state = {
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
  let ABOUT = { version: "", limits: "", slip_floor_percent: null, max_round_trips: 500, defaults: {} };
  // A model default a hint names, in the unit system shown (GET /api/about).
  const defaultText = (path, u) => ((ABOUT.defaults || {})[path] || {})[u === "si" ? "si" : "us"] || "the model's default";
  let serverWarnings = [];
  let catalogue = [];
  let validity = "pending"; // pending | valid | invalid
  let switchesPending = 0; // kind and unit switches not yet applied (see inTurn)
  let serverErrors = [];
  const clientErrors = new Map();
  let problemCount = 0; // the problems listed (applyErrors)
  let validateTimer = null;
  let validateSeq = 0;
  let busy = false;
  let ready = false; // true once the page has its units, schema, catalogue and scenario

  const $ = (id) => document.getElementById(id);
  const clone = (o) => JSON.parse(JSON.stringify(o));
  const esc = (s) =>
    String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
  const units = () => (state.scenario && state.scenario.units === "si" ? "si" : "us");

  function saveState() {
    try {
      const { scenario, machine, machineEdited, compareSel, lastRun, stale, stash, titleEdited, compareSettings, opOrigin } = state;
      localStorage.setItem(STORE_KEY, JSON.stringify({ scenario, machine, machineEdited, compareSel, lastRun, stale, stash, titleEdited, compareSettings, opOrigin }));
    } catch (e) {
      /* storage full or disabled: the page still works */
    }
  }
  function loadState() {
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
  function getPath(obj, path) {
    let o = obj;
    for (const p of parsePath(path) || []) {
      if (o == null) return undefined;
      o = o[p];
    }
    return o;
  }
  function setPath(obj, path, value) {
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
  function parseNumber(text) {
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
  function fmtInput(v) {
    if (typeof v !== "number" || !Number.isFinite(v)) return "";
    if (Number.isInteger(v)) return String(v);
    const digits = Math.floor(Math.log10(Math.abs(v))) + 1;
    const dec = Math.min(12, Math.max(0, 4 - digits));
    return String(parseFloat(v.toFixed(dec)));
  }
  // The full value (hover), as the scenario keeps it.
  function fullInput(v) {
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
  function fmt(v, dec) {
    if (v === null || v === undefined || Number.isNaN(v)) return "—";
    if (dec < 0) {
      const step = 10 ** -dec;
      return formatter(0).format(Math.round(Number(v) / step) * step);
    }
    return formatter(dec).format(Number(v));
  }
  const full = (v) => (typeof v === "number" && Number.isFinite(v) ? String(v) : "");

  // ------------------------------------------------------------------ API
  async function api(path, body, opts = {}) {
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
  function problemText(data) {
    const title = typeof data.title === "string" ? data.title : "Error";
    const detail = typeof data.detail === "string" ? data.detail : "";
    return { title, detail, errors: Array.isArray(data.errors) ? data.errors.filter((e) => typeof e === "string") : [] };
  }
  function showProblem(data, context) {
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
  function status(text) {
    $("status").textContent = text;
  }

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
  // A select's options: its own, or the schema's allowed values after a "default" choice
  // that leaves the field out.
  function selectOptions(spec) {
    if (spec.options) return spec.options;
    const { values, fallback } = schemaChoices(...spec.choices);
    const dflt = spec.implied ?? fallback;
    const name = (v) => CHOICE_NAMES[v] || v;
    return [["", dflt ? `default (${name(dflt)})` : "default"], ...values.map((v) => [v, name(v)])];
  }
  function groupHtml(title, specs, prefix, obj, u, groupPath, note) {
    const fields = specs.map((s) => fieldHtml(s, `${prefix}.${s.key}`, obj ? obj[s.key] : undefined, u)).join("");
    const hint = note ? `<p class="hint">${esc(note)}</p>` : "";
    return `<fieldset class="group" id="g-${esc(groupPath || prefix)}"><legend>${esc(title)}</legend>${hint}
      <p class="msg group-msg" id="m-${esc(groupPath || prefix)}"></p><div class="fields">${fields}</div></fieldset>`;
  }
  // The fields of a list that apply to a vehicle kind (tracked machines take no `wheeled` field).
  const applying = (specs, kind) => specs.filter((s) => !s.wheeled || family(kind) === "wheeled");

  function renderVehicle() {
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
  function renderOperation() {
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
  function renderKindFields() {
    renderVehicle();
    renderModel();
    renderOperation();
    renderMaxLoadFields();
  }
  // Past LONG_PROFILE segments the profile editor shows PROFILE_PAGE rows at a time (a
  // pager above it): each of its inputs is a layer the browser walks at every layout and
  // paint, and 2,000 rows of them took 4 s of the 5 to show a run (issue 21.18).
  const LONG_PROFILE = 100;
  const PROFILE_PAGE = 50;
  let profilePage = 0;
  const profileRange = (n) => (n > LONG_PROFILE ? [profilePage * PROFILE_PAGE, Math.min(n, (profilePage + 1) * PROFILE_PAGE)] : [0, n]);
  // Shows the page of the editor holding segment `seg` (1-based); true when it changed.
  function profileShow(seg) {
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
  function goToSegment(seg, path) {
    profileShow(seg);
    const el = (path && $("f-" + path)) || $(`f-segment[${seg}].distance`);
    if (el) el.focus();
  }
  function renderProfile() {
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
  function renderMachineNote() {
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
  function renderCompareList() {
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
  function renderAll() {
    $("f-title").value = state.scenario.title || "";
    $("f-units").value = units();
    renderKindFields();
    renderProfile();
    applyErrors();
    renderDiagnosticsInForm();
  }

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
  function onEdit(ev) {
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
  function changed(label, key) {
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
  const snapshot = () =>
    JSON.stringify({ scenario: state.scenario, machine: state.machine, machineEdited: state.machineEdited, titleEdited: state.titleEdited, opOrigin: state.opOrigin, stash: state.stash });
  function record(label, key) {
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
  function loadedNow() {
    const sc = state.scenario;
    const n = (sc.segment || []).length;
    const m = catalogue.find((c) => c.name === state.machine);
    return `${sc.title || "Untitled scenario"} — ${m ? m.label : KIND_NAMES[sc.vehicle.kind] || sc.vehicle.kind}, ${n} segment${n === 1 ? "" : "s"}, ${units() === "si" ? "SI" : "US"} units`;
  }
  function renderHistory() {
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
    state = { ...state, ...s };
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
  function undo() {
    const e = undoStack.pop();
    if (!e) return;
    redoStack.push({ snap: current, label: e.label });
    restore(e.snap);
    status(`Undone: ${e.label}. Loaded now: ${loadedNow()}.`);
  }
  function redo() {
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
  function defaultSegment(from) {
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
  function profileChanged(focusSelector, label) {
    // the row to focus, on its page (a long trail's editor shows a page of rows)
    const m = focusSelector && focusSelector.match(/data-seg-(?:up|down|del)="(\d+)"|f-segment\[(\d+)\]/);
    if (m) profilePage = Math.floor((m[1] !== undefined ? Number(m[1]) : Number(m[2]) - 1) / PROFILE_PAGE);
    renderProfile();
    applyErrors();
    changed(label || "the profile edit");
    if (focusSelector) {
      const el = document.querySelector(focusSelector);
      if (el && !el.disabled) el.focus();
      else if (el) (el.closest("tr").querySelector("input") || el).focus();
    }
  }
  function onProfileClick(ev) {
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
  function onVehicleClick(ev) {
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

  function parseRows(text, startCol) {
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
  function applyPastedRows(parsed, startRow, mode) {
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
  function onTablePaste(ev) {
    const el = ev.target;
    if (!el.dataset || el.dataset.col === undefined) return;
    const text = (ev.clipboardData || window.clipboardData).getData("text");
    if (!/[\t\n]/.test(text.replace(/\s+$/, ""))) return; // a single value: let the input take it
    ev.preventDefault();
    const row = Number(el.closest("tr").dataset.seg) - 1;
    applyPastedRows(parseRows(text, Number(el.dataset.col)), row, "cell");
  }

  // ------------------------------------------------------------------ kind, machine, units
  async function loadMachine(name, quiet) {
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
  function originNote(path) {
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
  let barNote = ""; // why the bar has no results (a unit switch) // what the kind's defaults say (kindChanged shows them)
  function inTurn(job) {
    switchesPending += 1;
    updateButtons();
    const next = switching.then(job, job).finally(() => {
      switchesPending -= 1;
      updateButtons();
    });
    switching = next.catch(() => undefined);
    return next;
  }
  async function switchKind(kind) {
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
  function dropEmptyTables(sc) {
    for (const path of OPTIONAL_TABLES) {
      const cut = path.lastIndexOf(".");
      const parent = cut < 0 ? sc : getPath(sc, path.slice(0, cut));
      const key = path.slice(cut + 1);
      const t = parent && parent[key];
      if (t && typeof t === "object" && !Object.keys(t).length) delete parent[key];
    }
  }
  async function switchUnits(target) {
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

  // ------------------------------------------------------------------ validation
  // An edit drops the checks still out (validateSeq): their answers are for a scenario since
  // edited, and would show its problems and enable Run before the newer check answers.
  function scheduleValidate() {
    validateSeq += 1;
    validity = "pending";
    updateButtons();
    clearTimeout(validateTimer);
    validateTimer = setTimeout(validateNow, VALIDATE_DELAY);
  }
  async function validateNow() {
    clearTimeout(validateTimer);
    const seq = ++validateSeq;
    validity = "pending";
    updateButtons();
    // POST /api/check answers 200 with the problems (no HTTP error, no console noise)
    // and, for a valid scenario, the plausibility warnings.
    const r = await api("/api/check", state.scenario);
    if (seq !== validateSeq) return;
    if (r.ok && r.data && Array.isArray(r.data.problems)) {
      serverWarnings = Array.isArray(r.data.warnings) ? r.data.warnings : [];
      setServerErrors(r.data.problems.filter((e) => typeof e === "string"));
    } else {
      setServerErrors([]);
      showProblem(r.data, "Validation");
      validity = "invalid";
      updateButtons();
      return;
    }
    validity = problemCount ? "invalid" : "valid";
    updateButtons();
  }
  function setServerErrors(errors) {
    serverErrors = errors;
    applyErrors();
  }
  const PATH_RE = /^([A-Za-z_]\w*(?:\[\d+\])*(?:\.[A-Za-z_]\w*(?:\[\d+\])*)*)(?=$| = |: |:$| )/;
  function errorTarget(line) {
    const m = line.match(PATH_RE);
    let path = m ? m[1] : "";
    const after = m ? line.slice(m[1].length) : "";
    // "path = value: message" or "path: message"; a sentence that starts with the path keeps it
    const rest = m && /^( = |:)/.test(after) ? after.replace(/^( = [^:]*)?:?\s*/, "") : line;
    // A table-level rule ("vehicle: min_speed (..) must be below ...") names its field first.
    const first = rest.match(/^([a-z_]+)\b/);
    if (path && first && first[1] !== path.split(".").pop()) {
      if ($("f-" + path + "." + first[1])) path = path + "." + first[1];
      else if ($("m-" + path + "." + first[1] + "s")) path = path + "." + first[1] + "s";
    }
    // a segment on another page of a long trail's editor keeps its path (a link to it)
    const seg = path.match(/^segment\[(\d+)\]/);
    const segs = (state.scenario && state.scenario.segment) || [];
    if (seg && !$(`row-segment[${seg[1]}]`) && Number(seg[1]) >= 1 && Number(seg[1]) <= segs.length) return { path, message: rest || line };
    let p = path;
    while (p) {
      if ($("f-" + p) || $("m-" + p)) return { path: p, message: rest || line };
      const cut = Math.max(p.lastIndexOf("."), p.lastIndexOf("["));
      p = cut > 0 ? p.slice(0, cut) : "";
    }
    return { path: "", message: line };
  }
  function applyErrors() {
    for (const el of document.querySelectorAll("[aria-invalid]")) el.removeAttribute("aria-invalid");
    for (const el of document.querySelectorAll(".msg")) el.textContent = "";
    for (const el of document.querySelectorAll(".seg-note")) el.hidden = !el.querySelector(".diag-note").textContent;
    const list = $("error-list");
    list.innerHTML = "";
    // a number the page could not read: its own message only (the server's about the same
    // field would be of the value kept, not of what is shown); gone with its field
    for (const [p] of clientErrors) {
      const el = $("f-" + p);
      if (!el || !parseNumber(el.value).error) clientErrors.delete(p);
    }
    const all = [...[...clientErrors].map(([p, m]) => ({ line: `${p}: ${m}`, path: p, message: m }))];
    for (const line of serverErrors) {
      const t = errorTarget(line);
      if (t.path && clientErrors.has(t.path)) continue;
      all.push({ line, path: t.path, message: t.message });
    }
    problemCount = all.length;
    for (const e of all) {
      const input = e.path && $("f-" + e.path);
      const msg = e.path && $("m-" + e.path);
      if (input) input.setAttribute("aria-invalid", "true");
      const plain = plainMessage(e.message);
      if (msg) {
        msg.textContent = msg.textContent ? msg.textContent + "; " + plain : plain;
        const note = msg.closest(".seg-note");
        if (note) note.hidden = false;
      }
      const li = document.createElement("li");
      if (input || msg) {
        const b = document.createElement("button");
        b.type = "button";
        b.className = "link";
        b.textContent = wordLine(e.line, e.path, e.message);
        b.title = e.line;
        b.addEventListener("click", () => {
          const target = input || (msg.closest("fieldset, section, tr") || msg).querySelector("input, select") || msg;
          target.focus();
        });
        li.append(b);
      } else if (/^segment\[\d+\]/.test(e.path || "")) {
        // a segment on another page of a long trail's editor
        const b = document.createElement("button");
        b.type = "button";
        b.className = "link";
        b.textContent = wordLine(e.line, e.path, e.message);
        b.title = e.line;
        b.addEventListener("click", () => goToSegment(Number(e.path.match(/\d+/)[0]), e.path));
        li.append(b);
      } else li.textContent = wordLine(e.line, e.path, e.message);
      list.append(li);
    }
    $("error-summary").hidden = all.length === 0;
    applyWarnings();
  }
  // Plausibility warnings (skidpc.plausibility): a valid scenario that is probably a slip
  // (20 kPa tires in SI: "did you mean units = "us"?"), marked at the field and listed.
  function pageWarnings() {
    const out = [];
    const op = (state.scenario && state.scenario.operation) || {};
    if (op.turn_weight === 0)
      out.push({ code: "no_load", message: "operation.turn_weight = 0: the machine carries no logs, so it produces nothing and the cost per unit has no meaning.", suggestion: "give the weight of one turn of logs", plain: "A turn weight of 0: the machine carries no logs, so production is zero." });
    return out;
  }
  function applyWarnings() {
    for (const el of document.querySelectorAll("[data-warn]")) el.removeAttribute("data-warn");
    for (const el of document.querySelectorAll(".warn-msg")) el.remove();
    const list = $("warning-list");
    list.innerHTML = "";
    const warnings = [...serverWarnings, ...pageWarnings()];
    for (const w of warnings) {
      const t = errorTarget(String(w.message || ""));
      const input = t.path && $("f-" + t.path);
      if (input) {
        input.dataset.warn = "true";
        // the warning beside its field, not only in the list at the top
        const msg = $("m-" + t.path);
        if (msg && !(input.getAttribute("aria-invalid") === "true")) {
          const p = document.createElement(msg.tagName === "SPAN" ? "span" : "p");
          p.className = "warn-msg";
          p.textContent = w.plain || plainMessage(t.message);
          msg.after(p);
          const note = msg.closest(".seg-note");
          if (note) note.hidden = false;
        }
      }
      const li = document.createElement("li");
      li.innerHTML = `<code class="code">${esc(w.code)}</code> ${esc(w.message)}${w.suggestion ? ` <span class="suggestion">— ${esc(w.suggestion)}</span>` : ""}`;
      if (input) {
        const b = document.createElement("button");
        b.type = "button";
        b.className = "link";
        b.textContent = "Go to the field";
        b.addEventListener("click", () => input.focus());
        li.append(" ", b);
      }
      list.append(li);
    }
    $("warning-summary").hidden = warnings.length === 0;
  }
  function updateButtons() {
    const ok = ready && validity === "valid" && !busy && !switchesPending;
    for (const b of document.querySelectorAll(".needs-valid")) b.disabled = !ok;
    $("save-toml").disabled = !ready || busy;
    $("save-toml").textContent = validity === "invalid" ? "Save draft (TOML)" : "Save TOML";
    const n = state.compareSel.length;
    $("compare").disabled = !ok || n < 2 || n > 8;
    $("compare-note").textContent = n < 2 ? "Pick at least two machines." : n > 8 ? "Pick at most eight machines." : `${n} machines picked.`;
    const count = problemCount;
    const nw = serverWarnings.length;
    $("validity").textContent = !ready
      ? "Loading…"
      : validity === "pending"
        ? "Checking…"
        : validity === "valid"
          ? `The scenario is valid${nw ? ` (${nw} warning${nw === 1 ? "" : "s"} — see above)` : ""}.`
          : `${count} problem${count === 1 ? "" : "s"} — fix ${count === 1 ? "it" : "them"} to run.`;
    $("validity").className = "validity " + validity;
  }

  // ------------------------------------------------------------------ run and results
  const wantsRut = (sc) => sc.segment.every((s) => typeof s.max_rut_depth === "number");
  async function run() {
    if (validity === "pending") await validateNow();
    if (validity !== "valid") return;
    busy = true;
    updateButtons();
    status("Running…");
    showProblem(null);
    try {
      const sc = clone(state.scenario);
      // One call: the result JSON with its tables, rut curves and profile, all rendered
      // by the server (skidpc.report, skidpc.export, skidpc.trail); the page only shows them.
      // a long trail's rut curves come a page at a time (the first page's here)
      const r = await api(`/api/report?rut_first=1&rut_count=${PAGE}`, sc);
      if (!r.ok) {
        showProblem(r.data, "Run");
        if (r.status === 422) setServerErrors(problemText(r.data).errors);
        status("The run failed.");
        return;
      }
      state.lastRun = { scenario: sc, report: r.data };
      resultPage = 0;
      barNote = "";
      // edited while it ran: the results are of the scenario before the edit
      state.stale = JSON.stringify(sc) !== JSON.stringify(state.scenario);
      saveState();
      // With a [max_load] table the run carries the search (skidpc.run): shown at once.
      const found = r.data.result.max_load;
      if (found) {
        maxLoadAnswers.set(JSON.stringify(sc), Promise.resolve({ ok: true, status: 200, data: found }));
        maxLoadView = { scenario: sc, data: found };
        renderMaxLoad();
      }
      renderResults();
      // the results come into view, and the keyboard's focus with them
      const h = $("h-results");
      h.scrollIntoView({ block: "start", behavior: "auto" });
      h.focus({ preventScroll: true });
      const result = r.data.result;
      const err = result.diagnostics.find((d) => d.severity === "error");
      status(result.ok ? "Run complete." : `Run complete with an error${err && err.segment ? ` at segment ${err.segment}` : ""}: ${err ? err.message : "see the diagnostics"}.`);
    } finally {
      busy = false;
      updateButtons();
    }
  }
  // A long trail's results grid and rut table show PAGE segments at a time; the summary
  // and the charts stay whole (the rut chart draws the page's curves and those that reach
  // their limit first).
  const PAGE = 50;
  let resultPage = 0;
  const pageRange = (n) => [resultPage * PAGE, Math.min(n, (resultPage + 1) * PAGE)];
  let pageFetch = 0;
  async function showPage(p) {
    const run = state.lastRun;
    if (!run) return;
    const n = run.scenario.segment.length;
    const last = Math.max(0, Math.ceil(n / PAGE) - 1);
    p = Math.max(0, Math.min(last, p));
    if (p === resultPage) return;
    resultPage = p;
    renderPaged();
    const rut = run.report.rut;
    if (!rut || !rut.segments || !rut.page) return;
    const ticket = ++pageFetch;
    const r = await api(`/api/rut-curve?rut_first=${p * PAGE + 1}&rut_count=${PAGE}`, run.scenario);
    if (ticket !== pageFetch || state.lastRun !== run || !r.ok || !r.data.segments) return;
    run.report.rut = { ...rut, segments: r.data.segments, page: r.data.page };
    renderCharts();
  }
  function hideResults() {
    $("results").hidden = true;
    renderDiagnosticsInForm();
    clearMaxLoad();
  }
  // One entry for a diagnostic the library gives on every segment with the same words (a
  // machine-level warning: "Rut depth on segment N: …"), listing the segments.
  const machineText = (d) => String(d.message || "").replace(/^([^:]*?)\s*(on|at) segment \d+\s*:\s*/i, "$1: ").replace(/^:\s*/, "");
  function groupedDiagnostics(diags) {
    const out = [];
    const seen = new Map();
    for (const d of diags) {
      if (d.segment == null || d.severity === "error") {
        out.push(d);
        continue;
      }
      const key = `${d.severity}|${d.code}|${machineText(d)}|${d.suggestion || ""}`;
      const g = seen.get(key);
      if (g) g.segments.push(d.segment);
      else {
        const e = { ...d, segments: [d.segment] };
        seen.set(key, e);
        out.push(e);
      }
    }
    for (const e of out) if (e.segments && e.segments.length > 1) e.message = machineText(e);
    return out;
  }
  const repeated = (result) => {
    const n = new Map();
    for (const g of groupedDiagnostics(result.diagnostics)) if (g.segments && g.segments.length > 1) n.set(`${g.code}|${g.message}`, true);
    return (d) => n.has(`${d.code}|${machineText(d)}`);
  };
  function diagBySegment(result) {
    const m = new Map();
    for (const d of result.diagnostics) {
      if (d.segment == null) continue;
      if (!m.has(d.segment)) m.set(d.segment, []);
      m.get(d.segment).push(d);
    }
    return m;
  }
  function renderResults() {
    const run = state.lastRun;
    if (!run) {
      hideResults();
      return;
    }
    const { report, scenario } = run;
    const result = report.result;
    $("results").hidden = false;
    $("stale").hidden = !state.stale;
    $("result-caption").textContent = `${scenario.title || "Scenario"} — ${KIND_NAMES[result.vehicle_kind] || result.vehicle_kind}, ${result.units.toUpperCase()} units${result.ok ? "" : " — the run stopped with an error"}`;

    // diagnostics
    const dbox = $("diagnostics");
    dbox.innerHTML = "";
    for (const d of groupedDiagnostics(result.diagnostics)) {
      const div = document.createElement("div");
      div.className = `diag ${d.severity}`;
      div.setAttribute("role", d.severity === "error" ? "alert" : "note");
      const where = d.segments && d.segments.length > 1 ? ` on segments ${esc(d.segments.join(", "))}` : d.segment != null ? ` at segment ${esc(d.segment)}` : "";
      div.innerHTML = `<p><strong>${esc(d.severity.toUpperCase())}</strong>${where}: ${esc(d.message)} <code class="code" title="the diagnostic's code">${esc(d.code)}</code></p>${
        d.suggestion ? `<p class="suggestion">Suggestion: ${esc(d.suggestion)}</p>` : ""
      }`;
      if (d.segment != null && !(d.segments && d.segments.length > 1)) {
        const b = document.createElement("button");
        b.type = "button";
        b.className = "link no-print";
        b.textContent = `Go to segment ${d.segment} in the profile`;
        b.addEventListener("click", () => goToSegment(d.segment));
        div.append(b);
      }
      if (d.code === RUT_SHORT) div.className = "diag error finding-diag";
      if (d.severity === "error" && d.segment != null && LOAD_ERRORS.has(d.code)) div.append(loadOffer(d.segment, run));
      dbox.append(div);
    }
    if (result.ok) {
      const ok = document.createElement("p");
      const warned = result.diagnostics.filter((d) => d.severity === "warning").length;
      const short = [...rutShort(result)];
      if (short.length) {
        ok.className = "finding";
        ok.textContent = `Runs, but the rut limit comes before the required round trips on segment${short.length === 1 ? "" : "s"} ${short.join(", ")}.`;
      } else {
        ok.className = warned ? "ok warned" : "ok";
        ok.textContent = warned ? `OK — no errors; ${warned} warning${warned === 1 ? "" : "s"} above.` : "OK — no errors.";
      }
      dbox.append(ok);
    }

    renderPaged();
    // under the grid, as skidpc run prints them: the travel check and the sign convention
    $("travel").textContent = report.travel || "";
    $("sign-convention").textContent = report.sign_convention || "";
    // summary
    const srows = report.summary;
    $("summary").innerHTML = srows.length
      ? `<thead><tr><th scope="col">Quantity</th><th scope="col">Unit</th><th scope="col">Value</th></tr></thead><tbody>${srows
          .map((row) => `<tr><th scope="row">${esc(row.quantity)}</th><td class="unit">${esc(row.unit)}</td><td class="num" title="${esc(full(row.value))}">${esc(fmt(row.value, row.decimals))}</td></tr>`)
          .join("")}</tbody>`
      : `<tbody><tr><td>No production summary: the run stopped with an error.</td></tr></tbody>`;

    renderDiagnosticsInForm();
    renderCharts();
    renderPrintInputs();
    renderBar();
  }
  // The results grid and rut table of the page of segments shown; `into` (printing) gives
  // other segments [from, to) and the tables to fill instead, without the pager.
  function renderPaged(from, to, into) {
    const { report, scenario } = state.lastRun;
    const result = report.result;
    const n = scenario.segment.length;
    const [j0, j1] = into ? [from, to] : pageRange(n);
    if (!into) {
      $("pager").hidden = n <= PAGE;
      $("page-range").textContent = `Segments ${j0 + 1}–${j1} of ${n}`;
      $("page-prev").disabled = j0 === 0;
      $("page-next").disabled = j1 >= n;
    }
    const gridOut = into ? into.grid : $("grid");
    const rutOut = into ? into.rut : $("rut");
    const bySeg = diagBySegment(result);
    const colClass = (j) => {
      const ds = bySeg.get(j + 1);
      if (!ds) return "";
      return ds.some((d) => d.severity === "error") ? "diag-error" : "diag-warning";
    };
    const resultCol = (values) => {
      const out = new Array(n).fill(null);
      result.segments.forEach((s, k) => (out[s.index - 1] = values[k]));
      return out;
    };
    let html = `<caption class="vh">Results per segment</caption><thead><tr><th scope="col">Quantity</th><th scope="col">Unit</th>`;
    for (let j = j0; j < j1; j++) html += `<th scope="col" class="${colClass(j)}" data-col="${j + 1}">Seg ${j + 1}</th>`;
    html += "</tr></thead><tbody>";
    if (bySeg.size) {
      html += `<tr class="diag-row"><th scope="row">Diagnostic</th><td></td>`;
      for (let j = j0; j < j1; j++) {
        const ds = bySeg.get(j + 1) || [];
        html += `<td class="${colClass(j)}" data-col="${j + 1}">${ds.map((d) => `<span class="code" title="${esc(d.message)}">${esc(d.code)}</span>`).join(" ")}</td>`;
      }
      html += "</tr>";
    }
    // Values shown to the table's decimals, the full value on hover; a slip at the
    // model's floor (SkidPC 2000's 9.1 %) is marked and explained under the grid.
    const floor = ABOUT.slip_floor_percent;
    const atFloor = (row, v) => row.quantity.startsWith("Slip") && typeof v === "number" && floor != null && Math.abs(v - floor) < 1e-5;
    let floorSeen = false;
    // the inputs of every segment (distance, slope, cone index), also those a failed run
    // did not reach
    const INPUT_ROWS = { Distance: "distance", Slope: "slope", "Cone index": "cone_index" };
    for (const row of report.grid) {
      html += `<tr><th scope="row">${esc(row.quantity)}</th><td class="unit">${esc(row.unit)}</td>`;
      const inputKey = INPUT_ROWS[row.quantity];
      const values = resultCol(row.values);
      if (inputKey && Array.isArray(report.inputs)) values.forEach((v, j) => (values[j] = v ?? (report.inputs[j] || {})[inputKey] ?? null));
      values.forEach((v, j) => {
        if (j < j0 || j >= j1) return;
        const f = atFloor(row, v);
        floorSeen = floorSeen || f;
        html += `<td class="num ${colClass(j)}${f ? " floor" : ""}" data-col="${j + 1}" title="${esc(full(v))}${f ? " — the model's lowest slip" : ""}">${esc(fmt(v, row.decimals))}${f ? '<span class="mark" aria-hidden="true">†</span>' : ""}</td>`;
      });
      html += "</tr>";
    }
    // the braking analysis (when the scenario gives a stopping distance): the governing
    // speed limit of each segment and direction, as text, and the braking quantities
    const braking = report.braking || [];
    if (braking.length) {
      html += `</tbody><tbody class="braking"><tr class="group-row"><th scope="rowgroup" colspan="${j1 - j0 + 2}">Braking analysis</th></tr>`;
      for (const row of braking) {
        html += `<tr data-quantity="${esc(row.field || "")}"><th scope="row">${esc(row.quantity)}</th><td class="unit">${esc(row.unit)}</td>`;
        resultCol(row.values).forEach((v, j) => {
          if (j < j0 || j >= j1) return;
          const text = typeof v === "string";
          html += `<td class="${text ? "text" : "num"} ${colClass(j)}" data-col="${j + 1}">${esc(text ? v : fmt(v, row.decimals))}</td>`;
        });
        html += "</tr>";
      }
    }
    gridOut.innerHTML = html + "</tbody>";
    if (!into)
      $("grid-note").textContent = floorSeen
        ? `† Slip ${fmt(floor, 1)} % is the model's floor (SkidPC 2000's slip search starts there): read it as ${fmt(floor, 1)} % or less.`
        : "";

    // rut
    const ml = report.labels.machine_length;
    const short = rutShort(result);
    if (result.rut) {
      const required = scenario.operation && Number.isInteger(scenario.operation.required_trips) ? scenario.operation.required_trips : null;
      const reqHead = required ? '<th scope="col">Required round trips</th>' : "";
      rutOut.innerHTML = `<thead><tr><th scope="col">Segment</th><th scope="col">Slash (${esc(fieldUnit("segment", "slash", scenario.units))})</th><th scope="col">Rut limit (${esc(ml)})</th><th scope="col">Round trips to limit</th>${reqHead}<th scope="col">End rut depth (${esc(ml)})</th></tr></thead><tbody>${result.rut
        .filter((r) => r.index > j0 && r.index <= j1)
        .map((r) => {
          const s = scenario.segment[r.index - 1] || {};
          const bad = short.has(r.index);
          return `<tr class="${bad ? "diag-error" : ""}"${bad ? ' data-short="true"' : ""}><th scope="row">${r.index}</th><td class="num">${esc(fmt(s.slash ?? 0, 1))}</td><td class="num">${esc(fmt(s.max_rut_depth, 1))}</td><td class="num${bad ? " diag-error" : ""}">${r.passes_exceed_limit ? "&gt; " : ""}${r.passes}${bad ? ' <span class="vh">(before the required round trips)</span>' : ""}</td>${required ? `<td class="num">${esc(required)}</td>` : ""}<td class="num" title="${esc(full(r.end_rut_depth))}">${esc(fmt(r.end_rut_depth, 2))}</td></tr>`;
        })
        .join("")}</tbody>`;
    } else {
      rutOut.innerHTML = `<tbody><tr><td>${wantsRut(scenario) ? "The rut depth analysis could not run (see the diagnostics)." : "No rut depth analysis: give every segment a max rut depth."}</td></tr></tbody>`;
    }
  }
  // Printing a long trail: the whole results grid, PRINT_COLS segments a table, one under
  // the other across the pages, and the whole rut table (the screen shows a page of 50).
  const PRINT_COLS = 10;
  function renderPrintResults() {
    const box = $("print-results");
    const run = state.lastRun;
    const n = run ? run.scenario.segment.length : 0;
    $("results").classList.toggle("print-long", n > PAGE);
    box.innerHTML = "";
    if (!run || n <= PAGE) return;
    const grid = document.createElement("table");
    const rut = document.createElement("table");
    let html = "";
    for (let k = 0; k < n; k += PRINT_COLS) {
      renderPaged(k, Math.min(n, k + PRINT_COLS), { grid, rut });
      html += `<table class="grid print-block">${grid.innerHTML}</table>`;
    }
    renderPaged(0, n, { grid, rut });
    box.innerHTML = `${html}<h3>Rut depth (Wronski and Humphreys 1994)</h3><table class="grid print-rut">${rut.innerHTML}</table>`;
  }
  // The sticky action bar: Run, and the last run's turn time, production, cost and the
  // fewest round trips to the rut limit (the first production and cost rows: m³ first in SI).
  function renderBar() {
    const out = $("bar-results");
    const run = state.lastRun;
    if (!run) {
      out.textContent = barNote || "Not run yet.";
      return;
    }
    const { report } = run;
    const result = report.result;
    const pick = (q) => report.summary.find((r) => r.quantity === q);
    const item = (name, row) => (row ? `<span class="chip"><span class="chip-name">${esc(name)}</span> ${esc(fmt(row.value, row.decimals))} ${esc(row.unit)}</span>` : "");
    let rut = "";
    if (result.rut && result.rut.length) {
      const worst = result.rut.reduce((a, b) => (b.passes < a.passes ? b : a));
      const bad = rutShort(result).size > 0;
      rut = `<span class="chip${bad ? " bad" : ""}"><span class="chip-name">Rut limit</span> ${worst.passes_exceed_limit ? "&gt; " : ""}${esc(worst.passes)} trips${worst.passes_exceed_limit ? "" : ` (seg ${esc(worst.index)})`}</span>`;
    }
    const err = result.diagnostics.find((d) => d.severity === "error");
    out.innerHTML = result.ok
      ? `${item("Turn", pick("Turn time"))}${item("Production", pick("Production"))}${item("Cost", pick("Cost"))}${rut}${state.stale ? '<span class="stale">out of date</span>' : ""}`
      : `<span class="chip bad" title="${esc(err ? err.code : "")}">Stopped${err && err.segment ? ` on segment ${esc(err.segment)}` : ""}: ${esc(err ? shortMessage(err.message) : "see the diagnostics")}</span>${state.stale ? '<span class="stale">out of date</span>' : ""}`;
  }
  // A diagnostic's first sentence, for the bar.
  const shortMessage = (m) => {
    const first = String(m || "").split(/(?<=\.)\s|;\s/)[0].replace(/\.$/, "");
    return first.length > 90 ? first.slice(0, 88) + "…" : first;
  };
  // Segments whose rut limit comes before the required round trips (the library's
  // rut_limit_before_required_trips warnings): findings, error-coloured.
  const RUT_SHORT = "rut_limit_before_required_trips";
  const rutShort = (result) => new Set(result.diagnostics.filter((d) => d.code === RUT_SHORT && d.segment != null).map((d) => d.segment));
  function renderDiagnosticsInForm() {
    for (const tr of document.querySelectorAll(".seg-row")) tr.classList.remove("diag-error", "diag-warning");
    for (const el of document.querySelectorAll(".diag-note")) el.textContent = "";
    const run = state.lastRun;
    if (run && !$("results").hidden) {
      const machineLevel = repeated(run.report.result);
      for (const [seg, all] of diagBySegment(run.report.result)) {
        const row = $(`row-segment[${seg}]`);
        const note = $(`d-segment[${seg}]`);
        const ds = all.filter((d) => !machineLevel(d)); // said once, under Results
        if (!row || !note || !ds.length) continue;
        row.classList.add(ds.some((d) => d.severity === "error") ? "diag-error" : "diag-warning");
        note.innerHTML = ds
          .map((d) => `<p class="diag ${esc(d.severity)}"><strong>${esc(d.severity.toUpperCase())}</strong> <code class="code">${esc(d.code)}</code>: ${esc(d.message)}${d.suggestion ? ` <span class="suggestion">Suggestion: ${esc(d.suggestion)}</span>` : ""}</p>`)
          .join("");
      }
    }
    for (const el of document.querySelectorAll(".seg-note")) {
      el.hidden = !el.querySelector(".diag-note").textContent && !el.querySelector(".msg").textContent;
    }
  }

  // ------------------------------------------------------------------ largest load that passes
  // POST /api/maxload: the maximum-load search of the library (extensions.md C-3) for a
  // scenario, in its units. Answers are kept for the last few scenarios asked about, so a
  // diagnostic's offer and the panel share one search.
  let maxLoadView = null; // { scenario, data } shown in the panel
  const maxLoadAnswers = new Map();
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
  function loadOffer(seg, run) {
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
  async function runMaxLoad() {
    if (validity === "pending") await validateNow();
    if (validity !== "valid") return;
    const sc = clone(state.scenario);
    busy = true;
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
      busy = false;
      updateButtons();
    }
  }
  function clearMaxLoad() {
    maxLoadView = null;
    $("maxload-out").innerHTML = "";
    $("maxload-stale").hidden = true;
    $("maxload-note").textContent = "";
    $("maxload-section").classList.remove("has-results");
  }
  function renderMaxLoad() {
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

  // ------------------------------------------------------------------ charts
  const PLOT_CONFIG = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ["select2d", "lasso2d", "toImage"] };
  // On a phone the legend goes under the chart: the toolbar (top right) would cover it.
  const narrow = () => window.matchMedia("(max-width: 40rem)").matches;
  const baseLayout = () => ({
    margin: narrow() ? { l: 48, r: 48, t: 30, b: 44 } : { l: 56, r: 56, t: 34, b: 44 },
    legend: narrow()
      ? { orientation: "h", x: 0, y: -0.3, yanchor: "top", bgcolor: "rgba(255,255,255,0.7)" }
      : { orientation: "h", x: 0, y: 1.0, yanchor: "bottom", bgcolor: "rgba(255,255,255,0.7)" },
    font: { family: "system-ui, sans-serif", size: 11 },
    paper_bgcolor: "rgba(0,0,0,0)",
    plot_bgcolor: "rgba(0,0,0,0)",
  });
  // The chart library (4.8 MB) is not part of the first load: it is fetched after the page
  // is ready, and a chart drawn before it is in waits for it.
  let plotlyLoading = null;
  function plotly() {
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
  // The chart library's first chart takes half a second more than the next (its styles,
  // its text measurer, its code's first runs): one small chart of each kind the results
  // draw, off-screen and removed, once the library is in, so a run's charts do not pay it.
  function warmCharts(P) {
    const el = document.createElement("div");
    el.setAttribute("aria-hidden", "true");
    el.style.cssText = "position:fixed;left:-2000px;top:0;width:400px;height:300px;";
    document.body.append(el);
    // removed once its drawing (and the margins it redraws for) is over
    const done = () =>
      setTimeout(() => {
        P.purge(el);
        el.remove();
      }, 1500);
    Promise.resolve()
      .then(() =>
        P.newPlot(
          el,
          [
            { x: [1, 2], y: [1, 2], name: "a", mode: "lines+markers", fill: "tozeroy" },
            { x: [1, 2], y: [2, 1], name: "b", yaxis: "y2", mode: "lines", line: { shape: "hv" } },
            { type: "bar", x: [1, 2], y: [0.1, 0.2], name: "c" },
          ],
          { ...baseLayout("warm-up"), yaxis2: { overlaying: "y", side: "right" }, yaxis: { tickformat: ".0%" } },
          { ...PLOT_CONFIG, responsive: false },
        ),
      )
      .then(done, done); // only a warm-up: the results' charts report their own failures
  }
  // past this many segments, the charts draw lines without markers or bars
  const MANY = 300;
  function renderCharts() {
    const ids = ["chart-profile", "chart-slip", "chart-rut"];
    if (!window.Plotly) {
      const run = state.lastRun;
      for (const id of ids) if (!$(id).data) $(id).innerHTML = '<p class="hint">Drawing the chart…</p>';
      plotly().then(
        () => state.lastRun === run && !$("results").hidden && renderCharts(),
        () => {
          for (const id of ids) $(id).textContent = "Charts need /static/plotly.min.js, which did not load.";
        },
      );
      return;
    }
    for (const id of ids) if (!$(id).data && $(id).querySelector(".hint")) $(id).innerHTML = "";
    const { report, scenario } = state.lastRun;
    const result = report.result;
    const curves = report.rut && report.rut.segments;
    const tl = report.labels.trail_length;
    const sp = report.labels.speed;
    // the trail's horizontal distance and elevation at each segment end (skidpc.trail.profile)
    const xs = report.profile.horizontal;
    const ys = report.profile.elevation;
    const step = (dir) => {
      const x = [];
      const y = [];
      // a long trail's speeds as one stepped line (a gap at every segment end is a path
      // piece each, seconds to draw)
      if (result.segments.length > MANY) {
        for (const s of result.segments) {
          x.push(xs[s.index - 1]);
          y.push(s[dir].speed);
        }
        const last = result.segments[result.segments.length - 1];
        x.push(xs[last.index]);
        y.push(last[dir].speed);
        return { x, y, shape: "hv" };
      }
      for (const s of result.segments) {
        x.push(xs[s.index - 1], xs[s.index], null);
        y.push(s[dir].speed, s[dir].speed, null);
      }
      return { x, y };
    };
    const L = step("loaded");
    const U = step("unloaded");
    Plotly.react(
      "chart-profile",
      [
        { x: xs, y: ys, name: "Elevation", mode: xs.length > MANY ? "lines" : "lines+markers", line: { color: "#5e5c64", width: 3 }, fill: "tozeroy", fillcolor: "rgba(94,92,100,0.12)", hovertemplate: `%{x:.1f} ${tl}, elevation %{y:.1f} ${tl}<extra></extra>` },
        { x: L.x, y: L.y, name: "Speed loaded", yaxis: "y2", mode: "lines", line: { color: "#1a5fb4", width: 2, shape: L.shape || "linear" }, hovertemplate: `loaded %{y:.2f} ${sp}<extra></extra>` },
        { x: U.x, y: U.y, name: "Speed unloaded", yaxis: "y2", mode: "lines", line: { color: "#e66100", width: 2, dash: "dot", shape: U.shape || "linear" }, hovertemplate: `unloaded %{y:.2f} ${sp}<extra></extra>` },
      ],
      {
        ...baseLayout("Trail profile and speed"),
        xaxis: { title: { text: `Horizontal distance from the loading point (${tl})` }, zeroline: false },
        yaxis: { title: { text: `Elevation (${tl})` } },
        yaxis2: { title: { text: `Speed (${sp})` }, overlaying: "y", side: "right", rangemode: "tozero", showgrid: false, tickmode: "auto" },
      },
      PLOT_CONFIG,
    );
    const segNames = result.segments.map((s) => `Seg ${s.index}`);
    const segIdx = result.segments.map((s) => s.index);
    const slipEl = $("chart-slip");
    if (!result.segments.length) {
      Plotly.purge(slipEl);
      slipEl.innerHTML = `<p class="hint">No slip to draw: the run stopped on segment 1, before any segment was completed.</p>`;
    } else {
    if (!slipEl.data) slipEl.innerHTML = "";
    Plotly.react(
      slipEl,
      // a long trail's slip as two stepped lines (thousands of bars take seconds to draw)
      segIdx.length > MANY
        ? [
            { x: segIdx, y: result.segments.map((s) => s.loaded.slip), name: "Loaded", mode: "lines", line: { color: "#1a5fb4", shape: "hvh", width: 1.5 }, hovertemplate: "Seg %{x}: %{y:.2%}<extra>loaded</extra>" },
            { x: segIdx, y: result.segments.map((s) => s.unloaded.slip), name: "Unloaded", mode: "lines", line: { color: "#e66100", shape: "hvh", width: 1.5 }, hovertemplate: "Seg %{x}: %{y:.2%}<extra>unloaded</extra>" },
          ]
        : [
            { type: "bar", x: segIdx, y: result.segments.map((s) => s.loaded.slip), name: "Loaded", marker: { color: "#1a5fb4" }, hovertemplate: "Seg %{x}: %{y:.2%}<extra>loaded</extra>" },
            { type: "bar", x: segIdx, y: result.segments.map((s) => s.unloaded.slip), name: "Unloaded", marker: { color: "#e66100" }, hovertemplate: "Seg %{x}: %{y:.2%}<extra>unloaded</extra>" },
          ],
      // segments by number on a linear axis (a category axis measures every label)
      { ...baseLayout("Slip per segment"), barmode: "group", xaxis: { title: { text: "Segment" }, tickmode: segIdx.length <= 12 ? "array" : "auto", tickvals: segIdx.length <= 12 ? segIdx : undefined, ticktext: segIdx.length <= 12 ? segNames : undefined, tickformat: "d" }, yaxis: { title: { text: "Slip" }, tickformat: ".0%", rangemode: "tozero" } },
      PLOT_CONFIG,
    );
    }
    const rutEl = $("chart-rut");
    if (curves && curves.length) {
      if (!rutEl.data) rutEl.innerHTML = "";
      const ml = report.rut.rut_unit;
      // A long trail: the segments that reach their limit first, by name, and the others as
      // one grey bundle (a legend of hundreds of entries takes Plotly minutes to lay out).
      const MAX_NAMED = 12;
      const tripsOf = new Map((result.rut || []).map((r) => [r.index, r.passes_exceed_limit ? Infinity : r.passes]));
      const order = curves.slice().sort((a, b) => (tripsOf.get(a.index) ?? Infinity) - (tripsOf.get(b.index) ?? Infinity) || a.index - b.index);
      const named = new Set((curves.length > MAX_NAMED ? order.slice(0, MAX_NAMED - 2) : curves).map((c) => c.index));
      const traces = curves
        .filter((c) => named.has(c.index))
        .map((c) => ({
          x: c.rut_depth_after_round_trip.map((_, i) => i + 1),
          y: c.rut_depth_after_round_trip,
          name: `Seg ${c.index}`,
          mode: "lines",
          hovertemplate: `Seg ${c.index}: %{y:.2f} ${ml} after %{x} trips<extra></extra>`,
        }));
      const rest = curves.filter((c) => !named.has(c.index));
      if (rest.length) {
        const x = [];
        const y = [];
        const text = [];
        for (const c of rest) {
          c.rut_depth_after_round_trip.forEach((v, i) => {
            x.push(i + 1);
            y.push(v);
            text.push(`Seg ${c.index}`);
          });
          x.push(null);
          y.push(null);
          text.push("");
        }
        traces.push({ x, y, text, name: `${rest.length} other segments`, mode: "lines", line: { color: "rgba(94,92,100,0.35)", width: 1 }, hovertemplate: `%{text}: %{y:.2f} ${ml} after %{x} trips<extra></extra>` });
      }
      const maxN = Math.max(...curves.map((c) => c.rut_depth_after_round_trip.length));
      const limits = [...new Set(curves.map((c) => c.max_rut_depth))];
      for (const lim of limits) {
        const segs = curves.filter((c) => c.max_rut_depth === lim).map((c) => c.index);
        traces.push({
          x: [1, maxN],
          y: [lim, lim],
          name: limits.length === 1 ? "Rut limit" : `Limit ${fmt(lim, 1)} ${ml}, ${segs.length <= 4 ? `seg ${segs.join(", ")}` : `${segs.length} segments`}`,
          mode: "lines",
          line: { color: "#c01c28", dash: "dash", width: 2 },
          hovertemplate: `limit ${fmt(lim, 2)} ${ml}<extra></extra>`,
        });
      }
      // The chart stops near the limit: depth up to 1.5 × the largest limit, trips up to
      // twice the most reached before a limit (all trips when no limit is reached).
      const topLimit = Math.max(...limits);
      const reached = (result.rut || []).filter((r) => !r.passes_exceed_limit).map((r) => r.passes);
      // ... and at least to the required round trips, marked
      const required = scenario.operation && Number.isInteger(scenario.operation.required_trips) ? scenario.operation.required_trips : null;
      let xMax = reached.length ? Math.min(maxN, Math.max(10, 2 * Math.max(...reached))) : maxN;
      if (required) {
        xMax = Math.min(maxN, Math.max(xMax, Math.ceil(required * 1.1)));
        traces.push({ x: [required, required], y: [0, 1.5 * Math.max(...limits)], name: `Required: ${required} round trips`, mode: "lines", line: { color: "#1d1d1f", dash: "dot", width: 2 }, hovertemplate: `${required} round trips required<extra></extra>` });
      }
      Plotly.react(
        rutEl,
        traces,
        {
          ...baseLayout("Rut depth against round trips"),
          xaxis: { title: { text: "Round trips" }, range: [1, xMax] },
          yaxis: { title: { text: `Rut depth (${ml})` }, range: [0, 1.5 * topLimit] },
        },
        PLOT_CONFIG,
      );
    } else {
      Plotly.purge(rutEl);
      rutEl.innerHTML = `<p class="hint">No rut depth curves: ${wantsRut(scenario) ? "the rut analysis did not run." : "give every segment a max rut depth."}</p>`;
    }
  }
  function resizeCharts(print) {
    if (!window.Plotly) return;
    for (const id of ["chart-profile", "chart-slip", "chart-rut"]) {
      const el = $(id);
      if (!el.data) continue;
      if (print) Plotly.relayout(el, { width: 330, height: 170, "legend.font.size": 8, "font.size": 8, "margin.t": 22, "margin.b": 30 });
      else Plotly.relayout(el, { width: null, height: null, autosize: true, "legend.font.size": 11, "font.size": 11, "margin.t": 34, "margin.b": 44 });
    }
  }

  // ------------------------------------------------------------------ print summary of the inputs
  function renderPrintInputs() {
    const sc = (state.lastRun && state.lastRun.scenario) || state.scenario;
    const u = sc.units === "si" ? "si" : "us";
    const v = sc.vehicle;
    const item = (spec, value) => {
      let text;
      if (value === undefined || value === null || value === "") text = "default";
      else if (typeof value === "boolean") text = value ? "yes" : "no";
      else if (typeof value === "number") text = `${fmtInput(value)} ${unitOf(spec, u)}`.trim();
      else text = String(value);
      return `<div><dt>${esc(spec.label)}</dt><dd>${esc(text)}</dd></div>`;
    };
    let specs = VEHICLE_COMMON.map((s) => item(s, v[s.key]));
    if (family(v.kind) === "wheeled") {
      specs = specs.concat(WHEELED.map((s) => item(s, v[s.key])), TIRES.map((s) => item(s, (v.tires || {})[s.key])));
      if (kindTakes(v.kind, "front_bogie")) specs.push(item(FRONT_BOGIE, !!v.front_bogie));
      if (v.brakes) specs = specs.concat(BRAKES.map((s) => item({ ...s, label: `Brakes: ${s.label.toLowerCase()}` }, v.brakes[s.key])));
      if (v.bogie_tracks) specs = specs.concat(BOGIE_TRACKS.map((s) => item({ ...s, label: `Bogie tracks: ${s.label.toLowerCase()}` }, v.bogie_tracks[s.key])));
    } else {
      specs = specs.concat(TRACKED.map((s) => item(s, v[s.key])));
      specs.push(`<div><dt>Gears (speed / pull)</dt><dd>${esc((v.gears || []).map((g) => `${GEAR_COLS.map((c) => `${fmtInput(gearShown(c, g[c.key], u))} ${gearUnit(c, u)}`.trim()).join(" / ")}`).join("; "))}</dd></div>`);
    }
    const ops = [...applying(MODEL, v.kind).map((s) => item(s, (sc.model || {})[s.key]))].concat(
      [...OPERATION, ...applying(OPERATION_BRAKING, v.kind), ...OPERATION_CEILINGS, ...OPERATION_RIGID].map((s) => item(s, sc.operation[s.key])),
    );
    const machine = catalogue.find((m) => m.name === state.machine);
    // The report's heading: date, version and the limits note; a report printed before a
    // run says so instead of printing empty result headings.
    const when = new Date().toISOString().slice(0, 16).replace("T", " ");
    const run = state.lastRun;
    const notRun = !run ? "Not run yet: these are the inputs only — run the scenario to print its results." : state.stale ? "The results below are from an earlier run of other inputs: run again before printing." : "";
    $("print-inputs").innerHTML = `<p class="print-meta">Printed ${esc(when)} UTC by skidpc ${esc(ABOUT.version)}. ${esc(ABOUT.limits)}</p>
      ${notRun ? `<p class="print-meta print-warn">${esc(notRun)}</p>` : ""}
      <h2>${esc(sc.title || "skidpc scenario")}</h2>
      <p class="caption">${esc(KIND_NAMES[v.kind] || v.kind)}${machine ? " — " + esc(machine.label) : ""}, ${u.toUpperCase()} units</p>
      <div class="print-cols"><section class="print-vehicle"><h3>Vehicle</h3><dl>${specs.join("")}</dl></section>
      <section><h3>Operation</h3><dl>${ops.join("")}</dl></section>
      <section><h3>Profile</h3><table class="grid"><thead><tr><th>#</th>${SEG_COLS.map((c) => `<th>${esc(c.label)}${unitOf(c, u) ? ` (${esc(unitOf(c, u))})` : ""}</th>`).join("")}</tr></thead><tbody>${sc.segment
        .map((s, i) => `<tr><th>${i + 1}</th>${SEG_COLS.map((c) => {
          const v = s[c.key] ?? (c.type === "select" ? segOptions(c)[0][0] || "default" : c.key === "slash" ? 0 : undefined);
          return `<td>${esc(v === undefined ? "—" : typeof v === "number" ? fmtInput(v) : v)}</td>`;
        }).join("")}</tr>`)
        .join("")}</tbody></table></section></div>`;
  }

  // ------------------------------------------------------------------ compare
  // POST /api/compare/machines: each machine at its own hourly cost and turn weight (the
  // catalogue's estimates until edited in the table's first rows); "> 500" and the best
  // marks come from the server, never ranked here.
  async function runCompare() {
    const presets = state.compareSel.slice();
    busy = true;
    updateButtons();
    status("Comparing…");
    try {
      const machines = presets.map((p) => ({ preset: p, ...(state.compareSettings[p] || {}) }));
      const r = await api("/api/compare/machines", { scenario: state.scenario, machines, units: units(), rank: $("compare-rank").value });
      if (!r.ok) {
        showProblem(r.data, "Compare");
        status("The comparison failed.");
        return;
      }
      renderCompare(r.data);
      status("Comparison complete.");
    } finally {
      busy = false;
      updateButtons();
    }
  }
  function renderCompare(d) {
    const u = units();
    const name = (n) => (catalogue.find((m) => m.name === n) || {}).label || n;
    const setting = (key, label, unit) => {
      const cells = d.machines
        .map((m, i) => {
          const st = d.settings[i] || {};
          const id = `cmp-${key}-${i}`;
          const est = (st.origin || {})[key] === "catalogue estimate";
          return `<td class="num setting"><label class="vh" for="${esc(id)}">${esc(label)} of ${esc(name(m))} (${esc(unit)})</label><input type="text" inputmode="decimal" autocomplete="off" id="${esc(id)}" data-cmp-key="${esc(key)}" data-cmp-machine="${esc(m)}" value="${esc(fmtInput(st[key]))}" title="${esc(full(st[key]))}">${est ? '<span class="tag" title="the catalogue\'s estimate: edit it for your own figure">est.</span>' : ""}<span class="print-value" aria-hidden="true">${esc(fmtInput(st[key]))}${est ? " (est.)" : ""}</span></td>`;
        })
        .join("");
      return `<tr class="settings"><th scope="row">${esc(label)}</th><td class="unit">${esc(unit)}</td>${cells}</tr>`;
    };
    // a machine that reaches the rut limit before the required round trips is flagged in
    // its column, whatever row it is best in
    const short = new Set((d.rut || []).filter((r) => r.short).map((r) => r.machine));
    let html = `<caption>${esc(state.scenario.title || "This trail")} with ${d.machines.length} catalogue machines, each at its own cost and turn weight (★ best${short.size ? "; ⚠ ruts the trail before the required round trips" : ""})</caption><thead><tr><th scope="col">Quantity</th><th scope="col">Unit</th>${d.machines
      .map((m) => `<th scope="col" class="machine${short.has(m) ? " diag-error" : ""}" title="${esc(m)}">${esc(name(m))}${short.has(m) ? ' <span aria-hidden="true">⚠</span><span class="vh">(reaches the rut limit before the required round trips)</span>' : ""}</th>`)
      .join("")}</tr></thead><tbody>`;
    html += setting("operating_cost", "Operating cost", kindLabel("cost", u));
    html += setting("turn_weight", "Turn weight", kindLabel("weight", u));
    html += `<tr><th scope="row">Run</th><td></td>${d.results
      .map((res) => {
        const e = res.diagnostics.find((x) => x.severity === "error");
        return `<td class="${res.ok ? "" : "diag-error"}">${res.ok ? "OK" : `<span class="code" title="${esc(e ? e.message : "")}">${esc(e ? e.code : "error")}</span>${e && e.segment ? ` (seg ${e.segment})` : ""}`}</td>`;
      })
      .join("")}</tr>`;
    for (const row of d.rows) {
      html += `<tr><th scope="row">${esc(row.quantity)}</th><td class="unit">${esc(row.unit)}</td>${row.values
        .map((v, i) => {
          const best = row.best.includes(d.machines[i]);
          const text = (row.texts || [])[i] ?? fmt(v, 2);
          const flag = row.unit === "trips" && short.has(d.machines[i]);
          return `<td class="num${best ? " best" : ""}${flag ? " diag-error" : ""}" title="${esc(full(v))}"${flag ? ' data-short="true"' : ""}>${esc(text)}${best ? ' <span aria-hidden="true">★</span><span class="vh">(best)</span>' : ""}</td>`;
        })
        .join("")}</tr>`;
    }
    $("compare-table").innerHTML = html + "</tbody>";
    // the winner line names machines by their catalogue label, as the table's columns do
    const named = (text) => d.machines.reduce((t, m) => t.split(m).join(name(m)), text || "");
    $("compare-winner").textContent = named(d.winner);
    $("compare-caveats").innerHTML = (d.caveats || []).map((c) => `<li>${esc(named(c))}</li>`).join("");
    $("compare-section").classList.add("has-results");
  }
  function onCompareSetting(ev) {
    const el = ev.target;
    if (!el.dataset || !el.dataset.cmpKey) return;
    const m = el.dataset.cmpMachine;
    const n = parseNumber(el.value);
    const v = n.empty || n.error ? undefined : n.value;
    const cur = { ...(state.compareSettings[m] || {}) };
    if (v === undefined || !Number.isFinite(v) || v < 0) delete cur[el.dataset.cmpKey];
    else cur[el.dataset.cmpKey] = v;
    state.compareSettings[m] = cur;
    saveState();
    $("compare-note").textContent = "Settings changed — press Compare to run again.";
  }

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
  async function saveToml() {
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
  async function exportXlsx() {
    const r = await api("/api/export/xlsx", { scenario: state.scenario, units: units() }, { blob: true });
    if (!r.ok) return showProblem(r.data, "Excel export");
    download(r.blob, `${slug(state.scenario.title)}.xlsx`);
    status("Workbook exported.");
  }
  async function openFile(ev) {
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
    profilePage = 0;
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
    validateSeq += 1; // a check still out is of the scenario before the file
    setServerErrors(problems);
    validity = "invalid";
    updateButtons();
    status(`Opened ${name} with ${problems.length} problem${problems.length === 1 ? "" : "s"} marked — fix them to run.`);
  }
  // "Load example" replaces the form at once and offers to undo it (the form as it was,
  // edits included, comes back with Undo).
  let undoState = null;
  async function loadExample() {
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
  function showUndo(show) {
    const box = $("undo-bar");
    box.hidden = !show;
    if (show) $("undo-example").focus();
  }
  function undoExample() {
    if (!undoState) return;
    const { scenario, machine, machineEdited, compareSel, stash, titleEdited, compareSettings } = undoState;
    state = { ...state, scenario, machine, machineEdited, compareSel, stash, titleEdited, compareSettings, lastRun: null, stale: false };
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
    if (about.ok && about.data) ABOUT = { ...ABOUT, ...about.data };
    if (f.ok && f.data && f.data.fields && f.data.labels) UNITS = f.data;
    else showProblem(f.data, "Units");
    if (sch.ok && sch.data && sch.data.$defs) SCHEMA = sch.data;
    else showProblem(sch.data, "Schema");
    catalogue = v.ok && Array.isArray(v.data) ? v.data : [];
    if (!v.ok) showProblem(v.data, "Catalogue");
    const saved = loadState();
    if (saved) state = { ...state, ...saved, stash: saved.stash || {}, compareSettings: saved.compareSettings || {}, opOrigin: saved.opOrigin || {} };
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
    current = snapshot();
    renderHistory();
    ready = true;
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
})();
