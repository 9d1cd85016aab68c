/* skidpc serve — the results' charts (Plotly, loaded after the page is ready by app.js). */
import { $, fmt, state } from "./core.js";
import { wantsRut } from "./results.js";
import { plotly } from "./app.js";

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
// The chart library's first chart takes half a second more than the next (its styles,
// its text measurer, its code's first runs): one small chart of each kind the results
// draw, off-screen and removed, once the library is in, so a run's charts do not pay it.
export function warmCharts(P) {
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
export function renderCharts() {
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
export function resizeCharts(print) {
  if (!window.Plotly) return;
  for (const id of ["chart-profile", "chart-slip", "chart-rut"]) {
    const el = $(id);
    if (!el.data) continue;
    if (print) Plotly.relayout(el, { width: 330, height: 170, "legend.font.size": 8, "font.size": 8, "margin.t": 22, "margin.b": 30 });
    else Plotly.relayout(el, { width: null, height: null, autosize: true, "legend.font.size": 11, "font.size": 11, "margin.t": 34, "margin.b": 44 });
  }
}
