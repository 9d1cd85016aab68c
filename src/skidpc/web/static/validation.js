/* skidpc serve — validation: the server's checks of the scenario as it is edited, the
   errors and plausibility warnings at the fields and in the summaries, the buttons. */
import { $, api, busy, esc, parseNumber, ready, showProblem, state, VALIDATE_DELAY } from "./core.js";
import { plainMessage, wordLine } from "./specs.js";
import { goToSegment } from "./form.js";
import { switchesPending } from "./switching.js";

// ------------------------------------------------------------------ validation
let serverWarnings = [];
export let validity = "pending"; // pending | valid | invalid
let serverErrors = [];
export const clientErrors = new Map();
export let problemCount = 0; // the problems listed (applyErrors)
export let validateTimer = null;
export let validateSeq = 0;
// Other modules assign these through their setters (an imported binding is read-only).
export const setValidateSeq = (v) => (validateSeq = v);
export const setValidity = (v) => (validity = v);
// An edit drops the checks still out (validateSeq): their answers are for a scenario since
// edited, and would show its problems and enable Run before the newer check answers.
export function scheduleValidate() {
  validateSeq += 1;
  validity = "pending";
  updateButtons();
  clearTimeout(validateTimer);
  validateTimer = setTimeout(validateNow, VALIDATE_DELAY);
}
export async function validateNow() {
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
export function setServerErrors(errors) {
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
export function applyErrors() {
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
export function updateButtons() {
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
