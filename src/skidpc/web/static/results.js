/* skidpc serve — run and results: the summary, the paged results grid and rut table,
   the action bar, the diagnostics at the fields and the printed summary of the inputs. */
import {
  $, ABOUT, api, catalogue, clone, esc, fieldUnit, fmt, fmtInput, full, gearShown, gearUnit,
  kindTakes, problemText, saveState, setBusy, showProblem, state, status, unitOf,
} from "./core.js";
import {
  BOGIE_TRACKS, BRAKES, family, FRONT_BOGIE, GEAR_COLS, KIND_NAMES, LOAD_ERRORS, MODEL, OPERATION,
  OPERATION_BRAKING, OPERATION_CEILINGS, OPERATION_RIGID, SEG_COLS, segOptions, TIRES, TRACKED,
  VEHICLE_COMMON, WHEELED,
} from "./specs.js";
import { applying, goToSegment } from "./form.js";
import { barNote, setBarNote } from "./switching.js";
import { setServerErrors, updateButtons, validateNow, validity } from "./validation.js";
import { clearMaxLoad, loadOffer, maxLoadAnswers, renderMaxLoad, setMaxLoadView } from "./maxload.js";
import { renderCharts } from "./charts.js";

// ------------------------------------------------------------------ run and results
export const wantsRut = (sc) => sc.segment.every((s) => typeof s.max_rut_depth === "number");
export async function run() {
  if (validity === "pending") await validateNow();
  if (validity !== "valid") return;
  setBusy(true);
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
    setBarNote("");
    // edited while it ran: the results are of the scenario before the edit
    state.stale = JSON.stringify(sc) !== JSON.stringify(state.scenario);
    saveState();
    // With a [max_load] table the run carries the search (skidpc.run): shown at once.
    const found = r.data.result.max_load;
    if (found) {
      maxLoadAnswers.set(JSON.stringify(sc), Promise.resolve({ ok: true, status: 200, data: found }));
      setMaxLoadView({ scenario: sc, data: found });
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
    setBusy(false);
    updateButtons();
  }
}
// A long trail's results grid and rut table show PAGE segments at a time; the summary
// and the charts stay whole (the rut chart draws the page's curves and those that reach
// their limit first).
export const PAGE = 50;
export let resultPage = 0;
const pageRange = (n) => [resultPage * PAGE, Math.min(n, (resultPage + 1) * PAGE)];
let pageFetch = 0;
export async function showPage(p) {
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
export function hideResults() {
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
export function renderResults() {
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
export function renderPrintResults() {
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
export function renderBar() {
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
export function renderDiagnosticsInForm() {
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

// ------------------------------------------------------------------ print summary of the inputs
export function renderPrintInputs() {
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
