/* skidpc serve — the scenario's fields as the page shows them (scenario.py): the field
   specs of every table, the names of the allowed values and the words of the messages. */
import { defaultText, schemaChoices, state } from "./core.js";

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
export const VEHICLE_COMMON = [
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
export const WHEELED = [
  F("wheelbase", "Wheelbase", { hint: "front axle to rear axle or bogie centre" }),
  F("ballast_per_front_wheel", "Ballast per front wheel", { opt: true }),
];
// Part D (D-5): a forwarder's or clambunk's front axle as a bogie of four tires.
export const FRONT_BOGIE = F("front_bogie", "Front bogie (four front tires, as on eight-wheel machines)", {
  type: "bool",
  opt: true,
  hint: "unticked: one front axle of two tires, SkidPC 2000's model",
});
export const TIRES = [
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
export const BRAKES = [
  FB("braked", "Braked axles", { type: "select", choices: ["Brakes", "braked"] }),
  FB("adhesion", "Braking adhesion coefficient", { opt: true, hint: "empty: the soil's traction limit at full slip" }),
  FB("brake_power", "Brake and retarder power", { opt: true, hint: "absorbed continuously; gives the brake-capacity speed" }),
];
export const BOGIE_TRACKS = [
  FK("width", "Track width", { opt: true, placeholder: "none" }),
  FK("contact_length", "Track length on the ground under one bogie", { opt: true, placeholder: "none" }),
];
export const MODEL = [
  FM("traction", "Traction equations", { type: "select", choices: ["ModelOptions", "traction"], implied: "ashmore", wheeled: true }),
  FM("log", "Log model", { type: "select", choices: ["ModelOptions", "log"] }),
  FM("rut", "Rut model", { type: "select", choices: ["ModelOptions", "rut"], implied: "wronski_humphreys", wheeled: true }),
];
export const OPERATION_BRAKING = [
  FO("stopping_distance", "Stopping distance", { opt: true, wheeled: true, placeholder: "none", hint: "given: the braking analysis runs" }),
  FO("reaction_time", "Reaction time", { opt: true, wheeled: true, hint: "empty: 1.5" }),
];
// Speed ceilings of every segment (Part D): a surface class's published speeds, or the
// operator's own ceilings (which win over the surface's).
export const OPERATION_CEILINGS = [
  FO("surface", "Trail surface", { type: "select", choices: ["Operation", "surface"] }),
  FO("speed_limit_loaded", "Speed ceiling, loaded", { opt: true, placeholder: "none", hint: "wins over the surface's" }),
  FO("speed_limit_unloaded", "Speed ceiling, unloaded", { opt: true, placeholder: "none", hint: "wins over the surface's" }),
];
export const OPERATION_RIGID = [
  FO("hold_distance", "Hold point from the log's held end", { opt: true, hint: "rigid log model: 0 for a choker, more for a grapple; empty: 0" }),
  FO("log_cg_distance", "Log centre of gravity from the held end", { opt: true, hint: "rigid log model; empty: 0.4 × log length butt first, 0.6 top first" }),
];
export const MAX_LOAD = [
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
export const OPTIONAL_TABLES = ["vehicle.brakes", "vehicle.bogie_tracks", "model", "max_load"];
// Error codes of a run that fails on its load: the diagnostic offers the largest load
// that passes on that segment (the maximum-load search).
export const LOAD_ERRORS = new Set([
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
export const TRACKED = [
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
export const GEAR_COLS = [
  FG("speed", "Speed"),
  FG("drawbar_pull", "Drawbar pull"),
];
export const OPERATION = [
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
export function operationSpecs(u) {
  if (u !== "si") return OPERATION;
  const rest = OPERATION.filter((s) => !WEIGHT_KEYS.includes(s.key));
  const at = OPERATION.findIndex((s) => s.key === WEIGHT_KEYS[0]);
  const w = OPERATION.filter((s) => WEIGHT_KEYS.includes(s.key));
  return [...rest.slice(0, at), w[2], w[0], w[1], ...rest.slice(at)];
}
export const SEG_COLS = [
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
// A select's options: its own, or the schema's allowed values after a "default" choice
// that leaves the field out.
export function selectOptions(spec) {
  if (spec.options) return spec.options;
  const { values, fallback } = schemaChoices(...spec.choices);
  const dflt = spec.implied ?? fallback;
  const name = (v) => CHOICE_NAMES[v] || v;
  return [["", dflt ? `default (${name(dflt)})` : "default"], ...values.map((v) => [v, name(v)])];
}
// A segment column's choices: its own, or the schema's after "default".
export const segOptions = (c) => c.options || selectOptions(c);
export const KIND_NAMES = {
  rubber_tired_skidder: "Rubber-tired skidder",
  forwarder: "Forwarder",
  clambunk_skidder: "Clambunk skidder",
  tracked_skidder: "Tracked skidder",
};
export const family = (kind) => (kind === "tracked_skidder" ? "tracked" : "wheeled");
const currentKind = () => (state.scenario && state.scenario.vehicle ? state.scenario.vehicle.kind : "");
// Whether the logs are dragged (a forwarder carries them unless told otherwise): the
// arch and the skidding resistance matter only then.
export const dragged = (sc) => {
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
export function fieldLabel(path) {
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
export const plainMessage = (m) =>
  String(m)
    .replace(/^Input should be /, "must be ")
    .replace(/^Field required$/, "is required")
    .replace(/^Input should be a valid number.*$/, "must be a number");
// "vehicle.weight = -5000: Input should be greater than 0" → "Empty machine weight must
// be greater than 0 (-5000 given)"; the field path stays on hover.
export function wordLine(line, path, message) {
  const name = fieldLabel(path);
  if (!name) return line;
  const given = line.match(/^[^\s:]+ = ([^:]*):/);
  const text = plainMessage(message);
  return `${name}${/^(must|is) /.test(text) ? " " : ": "}${text}${given ? ` (${given[1].trim()} given)` : ""}`;
}
