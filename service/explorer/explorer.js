// orbeq explorer: forms -> the public API -> a results table, figures, atlas heat map, precession chart, jobs.
// Plain JavaScript, no library, nothing fetched from anywhere but this server.
"use strict";

const $ = (selector, root = document) => root.querySelector(selector);
const $$ = (selector, root = document) => [...root.querySelectorAll(selector)];
const JOBS = "/v1/jobs";
const POLL_MS = 400;

const MODELS = {
  "rigid-body": {path: "/v1/rigid-body/equilibria", figure: "/v1/rigid-body/figure", bodies: ["body1"]},
  "two-body": {path: "/v1/two-body/equilibria", figure: "/v1/two-body/figure", bodies: ["body1", "body2"]},
  "two-body-dimensionless": {path: "/v1/two-body/equilibria", figure: "/v1/two-body/figure", bodies: ["body1", "body2"]},
  "three-body": {path: "/v1/three-body-planar/equilibria", figure: "/v1/three-body-planar/figure", bodies: ["body1", "body2", "body3"]},
};

const MARGIN_UNITS = {
  energy: "smallest Hessian eigenvalue, kg m\u00b2 per rad\u00b2 (units of |K| for dimensionless input)",
  growth: "largest growth rate max Re \u03bb, in units of the orbital rate \u03c9\u2080",
  krein: "smallest gap between frequencies of opposite Krein signature, units of \u03c9\u2080",
};

// ---------------------------------------------------------------- errors, status, requests

class ApiError extends Error {
  constructor(status, message, body) { super(`${status}: ${message}`); this.status = status; this.body = body; }
}

function messageOf(payload) {
  if (payload && typeof payload.message === "string") return payload.message;
  const detail = payload && payload.detail;
  if (typeof detail === "string") return detail;
  if (Array.isArray(detail)) {
    return detail.map(d => `${(d.loc || []).filter(p => p !== "body").join(".")}: ${d.msg}`).join("; ");
  }
  return JSON.stringify(payload);
}

function setStatus(text, kind = "") {
  const el = $("#status");
  el.textContent = text;
  el.className = kind;
}

async function decode(response) {
  const type = (response.headers.get("content-type") || "").split(";")[0].trim();
  if (type.endsWith("json")) return response.json();
  if (type.startsWith("image/png")) return {media_type: type, blob: await response.blob()};
  return {media_type: type, text: await response.text()};
}

function jobResult(result) {
  // a job keeps a non-JSON answer as {media_type, text} or {media_type, base64}
  if (result && typeof result === "object" && "media_type" in result && ("text" in result || "base64" in result)) {
    if ("base64" in result) {
      const bytes = Uint8Array.from(atob(result.base64), c => c.charCodeAt(0));
      return {media_type: result.media_type, blob: new Blob([bytes], {type: result.media_type})};
    }
    return {media_type: result.media_type, text: result.text};
  }
  return result;
}

// POST a body; 413 naming /v1/jobs -> a job, 202 + Location -> that job; resolves with the answer.
async function call(path, body) {
  const response = await fetch(path, {method: "POST", headers: {"content-type": "application/json"}, body: JSON.stringify(body)});
  if (response.status === 202 && response.headers.get("location") && path !== JOBS) {
    return follow(response.headers.get("location"), path);
  }
  if (response.status === 413) {
    const payload = await response.json().catch(() => ({}));
    if (payload.use === JOBS) {
      setStatus(`over the synchronous budget: running ${path} as a job`);
      const submitted = await fetch(JOBS, {method: "POST", headers: {"content-type": "application/json"},
                                           body: JSON.stringify({path, request: body})});
      const job = await submitted.json().catch(() => ({}));
      if (submitted.status !== 202) throw new ApiError(submitted.status, messageOf(job), job);
      return follow(`${JOBS}/${job.id}`, path);
    }
    throw new ApiError(413, messageOf(payload), payload);
  }
  if (!response.ok) {
    const payload = await response.json().catch(() => ({detail: response.statusText}));
    throw new ApiError(response.status, messageOf(payload), payload);
  }
  return decode(response);
}

// ---------------------------------------------------------------- jobs panel

function jobRow(id, path) {
  let row = $(`#jobs tr[data-job="${id}"]`);
  if (row) return row;
  row = document.createElement("tr");
  row.dataset.job = id;
  row.innerHTML = `<td class="mono"></td><td class="mono"></td><td class="state">queued</td>
    <td><progress max="100" value="0"></progress> <span class="pct">0%</span></td>
    <td><button type="button" class="cancel">Cancel</button></td>`;
  row.cells[0].textContent = id.slice(0, 12);
  row.cells[0].title = id;
  row.cells[1].textContent = path;
  $(".cancel", row).addEventListener("click", async () => {
    const r = await fetch(`${JOBS}/${id}/cancel`, {method: "POST"});
    const payload = await r.json().catch(() => ({}));
    if (!r.ok) setStatus(`cannot cancel: ${messageOf(payload)}`, "error");
  });
  $("#jobs tbody").prepend(row);
  return row;
}

async function follow(location, path) {
  let state = null;
  for (;;) {
    const r = await fetch(location);
    state = await r.json().catch(() => ({}));
    if (!r.ok) throw new ApiError(r.status, messageOf(state), state);
    const row = jobRow(state.id, state.path || path);
    const pct = Math.round(Number(state.progress || 0));
    $("progress", row).value = pct;
    $(".pct", row).textContent = `${pct}%`;
    $(".state", row).textContent = state.state;
    row.dataset.state = state.state;
    if (["done", "failed", "cancelled"].includes(state.state)) {
      $(".cancel", row).disabled = true;
      break;
    }
    await new Promise(resolve => setTimeout(resolve, POLL_MS));
  }
  if (state.state === "done") return jobResult(state.result);
  if (state.state === "cancelled") throw new ApiError(409, `job ${state.id} was cancelled`, state);
  throw new ApiError(state.status_code || 500, `job ${state.id} failed: ${messageOf(state.error)}`, state);
}

// ---------------------------------------------------------------- forms -> request bodies

function setPath(target, keys, value) {
  let node = target;
  keys.forEach((key, i) => {
    const last = i === keys.length - 1;
    if (last) { node[key] = value; return; }
    if (node[key] === undefined) node[key] = /^\d+$/.test(keys[i + 1]) ? [] : {};
    node = node[key];
  });
}

function pairs(text) {
  const out = {};
  for (const part of text.split(",")) {
    const [name, value] = part.split("=").map(s => (s || "").trim());
    if (name) out[name] = value;
  }
  return out;
}

function bodyOf(form, {figure = false} = {}) {
  const body = {};
  const skipped = new Set();
  for (const el of $$("[data-optional]", form)) if (!el.value.trim()) skipped.add(el.dataset.optional);
  for (const el of $$("input[name], select[name]", form)) {
    if (el.dataset.figureOnly && !figure) continue;
    if ([...skipped].some(prefix => el.name.startsWith(prefix + "."))) continue;
    const raw = el.value.trim();
    if (raw === "" && !el.required) continue;
    let value = raw;
    if (el.dataset.type === "int") value = parseInt(raw, 10);
    else if (el.dataset.type === "pairs") value = pairs(raw);
    setPath(body, el.name.split("."), value);
  }
  if (form.dataset.model === "atlas" && body.model !== "two-body") delete body.coupling_sign;
  return body;
}

function showRequest(path, body) {
  $("#request-json").textContent = `POST ${path}\n${JSON.stringify(body, null, 2)}`;
}

// ---------------------------------------------------------------- equilibria table

const state = {model: null, request: null, answer: null, rows: [], sort: {key: "index", dir: 1}, selected: null};

function marginOf(stability) {
  const m = stability && stability.margin;
  if (!m) return {value: null, kind: null};
  const interval = m.smallest_hessian_eigenvalue || m.growth_rate || m.opposite_signature_gap || null;
  const value = Array.isArray(interval) ? (Number(interval[0]) + Number(interval[1])) / 2 : null;
  return {value, kind: m.kind || null};
}

const degrees = r => (r * 180 / Math.PI);

function rowsOf(model, answer) {
  return answer.equilibria.map((e, i) => {
    const margin = marginOf(e.stability);
    const row = {index: i + 1, verdict: e.stability.verdict, margin: margin.value, margin_kind: margin.kind,
                 rule: e.stability.rule, equilibrium: e};
    if (model === "three-body") {
      row.case = `group ${e.group}`;
      e.alpha.forEach((a, k) => { row[`alpha${k + 1}`] = degrees(a); });
    } else {
      row.case = e.alignment ? e.alignment.case : "";
      for (const [name, angles] of Object.entries(e.angles || {})) {
        const n = name.replace("body", "");
        row[`pitch${n}`] = degrees(angles.pitch);
        row[`yaw${n}`] = degrees(angles.yaw);
        row[`roll${n}`] = degrees(angles.roll);
      }
      if ("multiplicity" in e) row.multiplicity = e.multiplicity;
    }
    return row;
  });
}

function columnsOf(model) {
  const head = [["index", "#"], ["verdict", "verdict"], ["margin", "margin"], ["case", model === "three-body" ? "group" : "alignment case"]];
  if (model === "three-body") return head.concat([1, 2, 3].map(k => [`alpha${k}`, `\u03b1${k} (deg)`]));
  const bodies = model === "rigid-body" ? [1] : [1, 2];
  const cols = head.slice();
  for (const n of bodies) {
    const suffix = bodies.length > 1 ? ` ${n}` : "";
    cols.push([`pitch${n}`, `pitch${suffix} (deg)`], [`yaw${n}`, `yaw${suffix} (deg)`], [`roll${n}`, `roll${suffix} (deg)`]);
  }
  if (model !== "rigid-body") cols.push(["multiplicity", "mult."]);
  return cols;
}

function format(key, value) {
  if (value === null || value === undefined) return "";
  if (typeof value === "number" && key !== "index" && key !== "multiplicity") {
    return Math.abs(value) < 1e-12 ? "0" : Number(value.toPrecision(6)).toString();
  }
  return String(value);
}

function renderTable() {
  const cols = columnsOf(state.model);
  const thead = $("#results thead");
  thead.innerHTML = "";
  const tr = document.createElement("tr");
  for (const [key, label] of cols) {
    const th = document.createElement("th");
    th.dataset.col = key;
    th.textContent = label + (state.sort.key === key ? (state.sort.dir > 0 ? " \u25b2" : " \u25bc") : "");
    if (key === "margin") th.title = Object.entries(MARGIN_UNITS).map(([k, v]) => `${k}: ${v}`).join("\n");
    th.addEventListener("click", () => {
      state.sort = {key, dir: state.sort.key === key ? -state.sort.dir : 1};
      renderTable();
    });
    tr.appendChild(th);
  }
  thead.appendChild(tr);

  const verdict = $("#filter-verdict").value;
  const alignment = $("#filter-case").value;
  const marginText = $("#filter-margin").value.trim();
  const least = marginText === "" ? null : Number(marginText);
  const shown = state.rows.filter(r => (!verdict || r.verdict === verdict) && (!alignment || r.case === alignment) &&
                                       (least === null || Number.isNaN(least) || (r.margin !== null && r.margin >= least)));
  const {key, dir} = state.sort;
  shown.sort((a, b) => {
    const x = a[key], y = b[key];
    if (x === y) return a.index - b.index;
    if (x === null || x === undefined) return 1;
    if (y === null || y === undefined) return -1;
    return (typeof x === "number" && typeof y === "number" ? x - y : String(x).localeCompare(String(y), undefined, {numeric: true})) * dir;
  });
  const tbody = $("#results tbody");
  tbody.innerHTML = "";
  const fragment = document.createDocumentFragment();
  for (const row of shown) {
    const tr = document.createElement("tr");
    tr.dataset.index = row.index;
    tr.className = `verdict-${row.verdict}` + (state.selected === row.index ? " selected" : "");
    for (const [k] of cols) {
      const td = document.createElement("td");
      td.dataset.col = k;
      td.textContent = format(k, row[k]);
      if (k === "margin" && row.margin_kind) td.title = `${row.margin_kind}: ${MARGIN_UNITS[row.margin_kind] || ""}`;
      if (k === "verdict") td.title = row.rule;
      tr.appendChild(td);
    }
    tr.addEventListener("click", () => select(row.index));
    fragment.appendChild(tr);
  }
  tbody.appendChild(fragment);
  $("#shown").textContent = `${shown.length} of ${state.rows.length} shown`;
}

function showEquilibria(model, request, answer) {
  state.model = model;
  state.request = request;
  state.answer = answer;
  state.rows = rowsOf(model, answer);
  state.selected = null;
  state.sort = {key: "index", dir: 1};
  const cases = [...new Set(state.rows.map(r => r.case))].sort((a, b) => a.localeCompare(b, undefined, {numeric: true}));
  const select = $("#filter-case");
  select.innerHTML = '<option value="">all</option>';
  for (const c of cases) { const o = document.createElement("option"); o.value = o.textContent = c; select.appendChild(o); }
  $("#filter-verdict").value = "";
  $("#filter-margin").value = "";
  const families = (answer.families || []).length;
  $("#summary").textContent = `${answer.count} real${answer.complete ? " (complete: proven)" : " (completeness not proven)"}` +
    (answer.complex_count !== undefined ? `, ${answer.complex_count} complex` : "") + (families ? `, ${families} families` : "") +
    (answer.seconds !== undefined ? `, ${answer.seconds.toFixed(2)} s` : "");
  const notes = $("#notes");
  notes.replaceChildren(...(answer.notes || []).map(text => { const li = document.createElement("li"); li.textContent = text; return li; }));
  const list = $("#families");
  list.replaceChildren(...(answer.families || []).map(f => {
    const li = document.createElement("li");
    const what = f.group ? `group ${f.group}, ` : "";
    const verdict = f.stability ? `, ${f.stability.verdict.replace("_", " ")}` : "";
    li.textContent = `${what}dimension ${f.dimension}${verdict}: ${(f.equations || []).join("; ")}`;
    return li;
  }));
  $("#families-details").hidden = families === 0;
  $("#selected-figure").innerHTML = "";
  $("#selected-json").textContent = "";
  $("#server-figure-out").innerHTML = "";
  $("#results-section").hidden = false;
  renderTable();
}

// ---------------------------------------------------------------- the selected equilibrium, drawn here

function column(R, n) { return [R[0][n], R[1][n], R[2][n]]; }
function apply(R, v) { return [0, 1, 2].map(m => R[m][0] * v[0] + R[m][1] * v[1] + R[m][2] * v[2]); }
function add(a, b, s = 1) { return a.map((x, i) => x + s * b[i]); }

function halfSizes(body) {
  // the uniform box of the same mass and principal moments: A = m (b^2 + c^2) / 3, ...
  if (!body || !body.inertia) return [0.5, 0.5, 0.5];
  const m = Number(eval_(body.mass)), A = Number(eval_(body.inertia.A)), B = Number(eval_(body.inertia.B)), C = Number(eval_(body.inertia.C));
  const sq = [B + C - A, A + C - B, A + B - C].map(v => Math.max(v, 0) * 3 / (2 * m));
  const h = sq.map(Math.sqrt);
  const biggest = Math.max(...h, 1e-9);
  return h.map(v => Math.max(v, 0.04 * biggest));
}

function eval_(text) {
  // an exact rational typed in a form ("3/10", "0.3", 2) as a float, for drawing only
  const s = String(text).trim();
  if (s.includes("/")) { const [p, q] = s.split("/"); return Number(p) / Number(q); }
  return Number(s);
}

function placements(model, request, e) {
  // [{R, centre, half}] per body in the orbital frame
  const D = e.direction_cosines;
  if (model === "rigid-body") return [{R: D.body1, centre: [0, 0, 0], half: halfSizes(request)}];
  if (model === "three-body") {
    const s = request.body3.hinges.map(eval_);
    const c3 = [0, 0, 0];
    const P1 = apply(D.body3, [s[0], 0, 0]), P2 = apply(D.body3, [s[1], 0, 0]);
    return [
      {R: D.body1, centre: add(P1, apply(D.body1, [eval_(request.body1.hinge), 0, 0]), -1), half: halfSizes(request.body1)},
      {R: D.body2, centre: add(P2, apply(D.body2, [eval_(request.body2.hinge), 0, 0]), -1), half: halfSizes(request.body2)},
      {R: D.body3, centre: c3, half: halfSizes(request.body3)},
    ];
  }
  const dimensionless = !request.body1;
  const a1 = dimensionless ? 1 : eval_(request.body1.hinge);
  const a2 = dimensionless ? (request.dimensionless.coupling_sign || 1) : eval_(request.body2.hinge);
  const P = apply(D.body1, [a1, 0, 0]);
  return [
    {R: D.body1, centre: [0, 0, 0], half: dimensionless ? [0.5, 0.5, 0.5] : halfSizes(request.body1)},
    {R: D.body2, centre: add(P, apply(D.body2, [a2, 0, 0]), -1), half: dimensionless ? [0.5, 0.5, 0.5] : halfSizes(request.body2)},
  ];
}

function drawing(model, request, e) {
  const bodies = placements(model, request, e);
  const project = v => [v[0], -v[2]]; // X right, Z up (screen y grows downwards)
  const pieces = [];
  const points = [];
  const colours = ["#c0392b", "#27ae60", "#2874a6"];
  bodies.forEach((b, i) => {
    const corners = [];
    for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
      corners.push(add(b.centre, apply(b.R, [sx * b.half[0], sy * b.half[1], sz * b.half[2]])));
    }
    corners.forEach(c => points.push(project(c)));
    for (let p = 0; p < 8; p++) for (let q = p + 1; q < 8; q++) {
      const differ = [4, 2, 1].filter(bit => ((p ^ q) & bit) !== 0).length;
      if (differ !== 1) continue;
      const [x1, y1] = project(corners[p]), [x2, y2] = project(corners[q]);
      pieces.push(`<line x1="${x1}" y1="${y1}" x2="${x2}" y2="${y2}" class="edge"/>`);
    }
    const [cx, cy] = project(b.centre);
    for (let n = 0; n < 3; n++) {
      const axis = column(b.R, n);
      const len = Math.max(b.half[n], 0.3 * Math.max(...b.half)) * 1.4;
      const [x, y] = project(add(b.centre, axis, len));
      points.push([x, y]);
      const away = axis[1] > 1e-9; // pointing into the page (+Y, the viewer is on -Y)
      pieces.push(`<line x1="${cx}" y1="${cy}" x2="${x}" y2="${y}" stroke="${colours[n]}" class="axis${away ? " away" : ""}"/>`);
      pieces.push(`<text x="${x}" y="${y}" fill="${colours[n]}" class="label">${"xyz"[n]}${bodies.length > 1 ? i + 1 : ""}</text>`);
    }
  });
  const xs = points.map(p => p[0]), ys = points.map(p => p[1]);
  const pad = 0.15 * Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1e-6);
  const box = [Math.min(...xs) - pad, Math.min(...ys) - pad, Math.max(...xs) - Math.min(...xs) + 2 * pad, Math.max(...ys) - Math.min(...ys) + 2 * pad];
  const stroke = box[2] / 250;
  return `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${box.join(" ")}" width="360" height="300" style="--w:${stroke}px">
    <g stroke-width="${stroke}" font-size="${box[2] / 25}">${pieces.join("")}</g>
    <text x="${box[0] + pad / 4}" y="${box[1] + box[3] - pad / 4}" font-size="${box[2] / 30}" class="frame">X \u2192, Z \u2191</text></svg>`;
}

function select(index) {
  state.selected = index;
  const row = state.rows[index - 1];
  $$("#results tbody tr").forEach(tr => tr.classList.toggle("selected", Number(tr.dataset.index) === index));
  $("#selected-figure").innerHTML = drawing(state.model, state.request, row.equilibrium);
  const e = row.equilibrium;
  const shown = {index, verdict: e.stability.verdict, rule: e.stability.rule, margin: e.stability.margin,
                 alignment: e.alignment, angles: e.angles, alpha: e.alpha, direction_cosines: e.direction_cosines};
  $("#selected-json").textContent = JSON.stringify(shown, null, 1);
}

async function serverFigure() {
  const model = MODELS[state.model];
  const body = {...state.request};
  if (state.model !== "three-body") body.which = $("#figure-which").value;
  const out = $("#server-figure-out");
  out.textContent = "drawing...";
  try {
    const answer = await call(model.figure, body);
    out.innerHTML = "";
    out.appendChild(image(answer));
  } catch (err) {
    out.textContent = err.message;
  }
}

function image(answer) {
  const img = document.createElement("img");
  const blob = answer.blob || new Blob([answer.text], {type: answer.media_type || "image/svg+xml"});
  img.src = URL.createObjectURL(blob);
  img.className = "figure";
  return img;
}

// ---------------------------------------------------------------- precession

function showPrecessionPoint(answer) {
  const fa = answer.first_approximation;
  const lines = [
    `alpha = ${answer.alpha}, e = ${answer.eccentricity}, beta = ${answer.beta}`,
    `first approximation: ${fa.stable ? "stable" : "not stable"} (a1 = ${fa.a1.toPrecision(8)}, a2 = ${fa.a2.toPrecision(8)}, margin ${fa.margin.toPrecision(4)}${fa.on_boundary ? ", on the boundary" : ""})`,
    `multipliers |rho|: ${answer.multipliers.map(m => m.modulus.toPrecision(8)).join(", ")}`,
  ];
  if (answer.lambdas) lines.push(`lambda1 = ${answer.lambdas.lambda1.toPrecision(6)}, lambda2 = ${answer.lambdas.lambda2.toPrecision(6)}, region ${answer.lambdas.region || "-"}`);
  if (answer.nonlinear) lines.push(`nonlinear: ${answer.nonlinear.verdict} - ${answer.nonlinear.explanation}`);
  const pre = document.createElement("pre");
  pre.id = "precession-point-text";
  pre.textContent = lines.join("\n");
  $("#precession-point").replaceChildren(pre);
  $("#precession-section").hidden = false;
}

function showPrecessionChart(answer) {
  const cells = answer.stable.flat();
  const stable = cells.filter(Boolean).length;
  const caption = document.createElement("p");
  caption.id = "chart-summary";
  caption.textContent = `${answer.e.length} x ${answer.alpha.length} points, ${stable} stable in the first approximation (${answer.seconds.toFixed(2)} s)`;
  $("#precession-chart").replaceChildren(caption, image({media_type: "image/svg+xml", text: answer.figure}));
  $("#precession-section").hidden = false;
}

// ---------------------------------------------------------------- atlas

function showAtlas(answer, figure) {
  const names = answer.sweep.map(s => s.name);
  $("#atlas-summary").textContent = `${answer.points.length} points, ${answer.boundaries.length} boundaries ` +
    `(${answer.unexplained_boundaries} unexplained), ${answer.computed} solved, ${answer.cached} from the store`;
  $("#atlas-figure").replaceChildren(image(figure));
  const bif = $("#bifurcations tbody");
  bif.innerHTML = "";
  for (const b of answer.bifurcations) {
    const tr = document.createElement("tr");
    for (const text of [b.name, b.source, b.values.join(", "), b.approx.map(v => v.toPrecision(6)).join(", ")]) {
      const td = document.createElement("td"); td.textContent = text; tr.appendChild(td);
    }
    bif.appendChild(tr);
  }
  const verdicts = ["stable", "linearly_stable", "unstable", "undetermined"];
  const head = $("#atlas-points thead");
  head.innerHTML = "<tr>" + names.concat(["count", "complex", "families", ...verdicts, "complete"]).map(n => `<th>${n}</th>`).join("") + "</tr>";
  const body = $("#atlas-points tbody");
  body.innerHTML = "";
  for (const p of answer.points) {
    const tr = document.createElement("tr");
    const values = names.map(n => (p.exact && p.exact[n]) || p[n]).concat([p.count, p.complex_count, Array.isArray(p.families) ? p.families.length : p.families,
      ...verdicts.map(v => (p.by_verdict || {})[v] || 0), p.excluded ? "excluded" : String(p.complete)]);
    for (const v of values) { const td = document.createElement("td"); td.textContent = v === undefined || v === null ? "" : String(v); tr.appendChild(td); }
    body.appendChild(tr);
  }
  $("#atlas-section").hidden = false;
}

// ---------------------------------------------------------------- wiring

async function submit(form) {
  const model = form.dataset.model;
  const button = $("button[type=submit]", form);
  button.disabled = true;
  const started = performance.now();
  try {
    if (MODELS[model]) {
      const body = bodyOf(form);
      const path = MODELS[model].path;
      showRequest(path, body);
      setStatus(`solving ${path} ...`);
      const answer = await call(path, body);
      showEquilibria(model === "two-body-dimensionless" ? "two-body" : model, body, answer);
    } else if (model === "precession-point") {
      const body = bodyOf(form);
      showRequest("/v1/cylindrical-precession/stability", body);
      showPrecessionPoint(await call("/v1/cylindrical-precession/stability", body));
    } else if (model === "precession-chart") {
      const body = {...bodyOf(form), format: "json"};
      showRequest("/v1/cylindrical-precession/chart", body);
      setStatus("integrating the chart ...");
      showPrecessionChart(await call("/v1/cylindrical-precession/chart", body));
    } else if (model === "atlas") {
      const body = bodyOf(form);
      showRequest("/v1/atlas", body);
      setStatus("counting ...");
      const answer = await call("/v1/atlas", body);
      const figure = await call("/v1/atlas/figure", {...body, show: $("select[name=show]", form).value});
      showAtlas(answer, figure);
    }
    setStatus(`answered in ${((performance.now() - started) / 1000).toFixed(2)} s`, "ok");
  } catch (err) {
    setStatus(err.message, "error");
  } finally {
    button.disabled = false;
  }
}

const ATLAS_DEFAULTS = {
  "rigid-body": {fixed: "A=30, C=50", "sweep.0.name": "B", "sweep.0.from": "25", "sweep.0.to": "55", "sweep.0.steps": "7", refine: "2"},
  "two-body": {fixed: "m2=1/2, n1=1/3, n2=5/7", "sweep.0.name": "m1", "sweep.0.from": "17/10", "sweep.0.to": "23/10",
               "sweep.0.steps": "2", refine: "3"},
};

function atlasModelChanged(form) {
  // a model's own parameters in the fixed and swept fields (the other model's names would be refused)
  const values = ATLAS_DEFAULTS[$("select[name=model]", form).value];
  for (const [name, value] of Object.entries(values)) $(`[name="${name}"]`, form).value = value;
  for (const el of $$("[name^='sweep.1.']", form)) el.value = "";
}

function showTab(name) {
  $$("#tabs button").forEach(b => b.classList.toggle("active", b.dataset.tab === name));
  $$(".model-form").forEach(f => f.classList.toggle("active", f.id === `form-${name}`));
}

document.addEventListener("DOMContentLoaded", () => {
  $$("#tabs button").forEach(b => b.addEventListener("click", () => showTab(b.dataset.tab)));
  $$("form").forEach(form => form.addEventListener("submit", event => { event.preventDefault(); submit(form); }));
  ["#filter-verdict", "#filter-case"].forEach(s => $(s).addEventListener("change", renderTable));
  $("#filter-margin").addEventListener("input", renderTable);
  $("#server-figure").addEventListener("click", serverFigure);
  $("#form-atlas select[name=model]").addEventListener("change", () => atlasModelChanged($("#form-atlas")));
  document.body.dataset.ready = "1";
});
