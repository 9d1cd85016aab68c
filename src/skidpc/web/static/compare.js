/* skidpc serve — the comparison panel: the catalogue's machines on this trail
   (POST /api/compare/machines). */
import { $, api, catalogue, esc, fmt, fmtInput, full, kindLabel, parseNumber, saveState, setBusy, showProblem, state, status, units } from "./core.js";
import { updateButtons } from "./validation.js";

// ------------------------------------------------------------------ compare
// POST /api/compare/machines: each machine at its own hourly cost and turn weight (the
// catalogue's estimates until edited in the table's first rows); "> 500" and the best
// marks come from the server, never ranked here.
export async function runCompare() {
  const presets = state.compareSel.slice();
  setBusy(true);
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
    setBusy(false);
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
export function onCompareSetting(ev) {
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
