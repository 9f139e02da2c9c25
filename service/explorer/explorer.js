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
  "chain": {path: "/v1/chain/equilibria", figure: "/v1/chain/figure"},
};
const MAX_BODIES = 6; // schemas.chain.MAX_BODIES

// Where each answer came from (the X-Orbeq-Stored header, or the job that ran it), by answer object.
const ORIGIN = new WeakMap();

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

let activeTab = "rigid-body";
let busyTab = null;
const tabStatus = {};

function setStatus(text, kind = "", tab = busyTab || activeTab) {
  // each tab keeps its own status line: switching tabs shows that tab's, never another's
  tabStatus[tab] = {text, kind};
  if (tab !== activeTab) return;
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
  const started = performance.now();
  const response = await fetch(path, {method: "POST", headers: {"content-type": "application/json"}, body: JSON.stringify(body)});
  if (response.status === 202 && response.headers.get("location") && path !== JOBS) {
    setStatus(`${path} handed off to a job (202): following it`);
    return follow(response.headers.get("location"), path, started,
                  "the solve ran past the synchronous wait and went on as a job (202, Location)");
  }
  if (response.status === 413) {
    const payload = await response.json().catch(() => ({}));
    if (payload.use === JOBS) {
      setStatus(`over the synchronous budget (413) - ${messageOf(payload)} - running ${path} as a job`);
      const submitted = await fetch(JOBS, {method: "POST", headers: {"content-type": "application/json"},
                                           body: JSON.stringify({path, request: body})});
      const job = await submitted.json().catch(() => ({}));
      if (submitted.status !== 202) throw new ApiError(submitted.status, messageOf(job), job);
      return follow(`${JOBS}/${job.id}`, path, started, messageOf(payload));
    }
    throw new ApiError(413, messageOf(payload), payload);
  }
  if (!response.ok) {
    const payload = await response.json().catch(() => ({detail: response.statusText}));
    throw new ApiError(response.status, messageOf(payload), payload);
  }
  const answer = await decode(response);
  const stored = response.headers.get("x-orbeq-stored");
  ORIGIN.set(answer, {stored: stored === null ? null : stored === "true", wall: (performance.now() - started) / 1000});
  return answer;
}

function originText(answer) {
  // "computed in N s" or "served from the store"; a job's answer names its job (the job record does not say
  // whether it was finished from the store)
  const o = (answer && typeof answer === "object" && ORIGIN.get(answer)) || {};
  const seconds = answer && typeof answer.seconds === "number" ? answer.seconds : null;
  const took = seconds === null ? "" : ` in ${seconds.toFixed(2)} s`;
  if (o.job) return `ran as job ${o.job.slice(0, 12)} (${o.wall.toFixed(1)} s from submission): computed${took} by the job` +
    (o.why ? `; sent to a job because: ${o.why}` : "");
  if (o.stored === true) return `served from the store (X-Orbeq-Stored: true): computed earlier${took}, not now`;
  if (o.stored === false) return `computed now${took} on the server (X-Orbeq-Stored: false)`;
  return took ? `computed${took} on the server` : "";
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

async function follow(location, path, started = performance.now(), why = null) {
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
    if (state.state === "queued" || state.state === "running") {
      setStatus(`job ${state.id.slice(0, 12)} (${state.path || path}): ${state.state}, ${pct}% done`);
    }
    if (["done", "failed", "cancelled"].includes(state.state)) {
      $(".cancel", row).disabled = true;
      break;
    }
    await new Promise(resolve => setTimeout(resolve, POLL_MS));
  }
  if (state.state === "done") {
    const result = jobResult(state.result);
    if (result && typeof result === "object") {
      ORIGIN.set(result, {job: state.id, why, wall: (performance.now() - started) / 1000});
    }
    return result;
  }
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

const tabRequest = {};

function showRequest(path, body, tab = busyTab || activeTab) {
  // like the status line, the request shown is the open tab's own
  tabRequest[tab] = `POST ${path}\n${JSON.stringify(body, null, 2)}`;
  if (tab === activeTab) $("#request-json").textContent = tabRequest[tab];
}

// ---------------------------------------------------------------- the chain form (/v1/chain/equilibria)

const ROD = {A: "1", B: "2", C: "2"};
const CHAIN_PRESETS = {
  // seed 000: body 1, body 3, body 2 of /v1/three-body-planar (body 3 the middle one), in the orbital plane
  seed000: {planar: true, bodies: [
    {mass: "1", inertia: {A: "1/10", B: "1/3", C: "2/5"}, next: ["1", "0", "0"]},
    {mass: "3", inertia: {A: "1/4", B: "1", C: "6/5"}, prev: ["-1", "0", "0"], next: ["3/2", "0", "0"]},
    {mass: "2", inertia: {A: "1/5", B: "1/2", C: "3/5"}, prev: ["-1", "0", "0"]}]},
  // seed 001: two bodies hinged on their x axes (the two-body tab's physical example)
  seed001: {planar: false, bodies: [
    {mass: "100", inertia: {A: "30", B: "40", C: "50"}, next: ["1", "0", "0"]},
    {mass: "10", inertia: {A: "2", B: "12", C: "13"}, prev: ["-2", "0", "0"]}]},
  boom: {planar: false, bodies: [
    {mass: "100", inertia: {A: "30", B: "40", C: "50"}, next: ["1", "0", "0"], shape: {box: ["1.9", "1.5", "1.1"]}},
    {mass: "10", inertia: {A: "2", B: "12", C: "13"}, prev: ["-2", "0", "0"],
     shape: {cylinder: {radius: "0.4", length: "3.6", axis: "x"}}}]},
  rods: {planar: true, bodies: [
    {mass: "1", inertia: ROD, next: ["1", "0", "0"]}, {mass: "1", inertia: ROD, prev: ["-1", "0", "0"]}]},
};

function input(name, value, size = 6) {
  const el = document.createElement("input");
  el.name = name;
  el.value = value === undefined || value === null ? "" : String(value);
  el.size = size;
  return el;
}

function labelled(text, ...children) {
  const label = document.createElement("label");
  label.append(text + " ", ...children);
  return label;
}

function vectorRow(prefix, text, v) {
  const span = document.createElement("span");
  span.className = "vector";
  ["x", "y", "z"].forEach((c, k) => span.append(input(`${prefix}.${k}`, v ? v[k] : "0", 4)));
  const label = labelled(text, span);
  label.append(" ", Object.assign(document.createElement("span"), {className: "unit", textContent: "m, body axes"}));
  return label;
}

function chainBodyFieldset(i, n, b) {
  const p = `bodies.${i}`;
  const fs = document.createElement("fieldset");
  fs.className = "chain-body";
  fs.dataset.index = i;
  const legend = document.createElement("legend");
  legend.textContent = `Body ${i + 1} `;
  const remove = document.createElement("button");
  remove.type = "button";
  remove.className = "chain-remove";
  remove.textContent = "remove";
  remove.disabled = n <= 1;
  remove.addEventListener("click", () => writeChain(removeBody(readChain(), i)));
  legend.appendChild(remove);
  fs.appendChild(legend);
  fs.appendChild(labelled("mass", input(`${p}.mass`, b.mass)));
  const kind = document.createElement("select");
  kind.name = `${p}.inertia-kind`;
  kind.innerHTML = '<option value="principal">principal moments A, B, C</option><option value="tensor">full tensor</option>';
  kind.value = b.inertia_tensor ? "tensor" : "principal";
  fs.appendChild(labelled("inertia", kind));
  const principal = document.createElement("div");
  principal.className = "inertia-principal";
  const I = b.inertia || {A: "1", B: "2", C: "2"};
  for (const k of ["A", "B", "C"]) principal.appendChild(labelled(k, input(`${p}.inertia.${k}`, I[k])));
  const tensor = document.createElement("div");
  tensor.className = "inertia-tensor";
  const J = b.inertia_tensor || [[I.A, "0", "0"], ["0", I.B, "0"], ["0", "0", I.C]];
  const grid = document.createElement("span");
  grid.className = "tensor";
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) {
    const cell = input(`${p}.inertia_tensor.${r}.${c}`, J[r][c], 4);
    cell.title = `J${"xyz"[r]}${"xyz"[c]}` + (r > c ? " (the symmetric entry is used)" : "");
    cell.disabled = r > c; // symmetric: the lower triangle mirrors the upper one
    grid.appendChild(cell);
  }
  tensor.appendChild(labelled("J (kg m\u00b2, body axes)", grid));
  fs.append(principal, tensor);
  const sync = () => { principal.hidden = kind.value !== "principal"; tensor.hidden = kind.value !== "tensor"; };
  kind.addEventListener("change", sync);
  sync();
  for (let r = 0; r < 3; r++) for (let c = r + 1; c < 3; c++) {
    const upper = $(`[name="${p}.inertia_tensor.${r}.${c}"]`, fs), lower = $(`[name="${p}.inertia_tensor.${c}.${r}"]`, fs);
    const mirror = () => { lower.value = upper.value; };
    upper.addEventListener("input", mirror);
    mirror();
  }
  if (i > 0) fs.appendChild(vectorRow(`${p}.prev`, "prev", b.prev));
  if (i < n - 1) fs.appendChild(vectorRow(`${p}.next`, "next", b.next));
  const shape = document.createElement("select");
  shape.name = `${p}.shape-kind`;
  shape.innerHTML = '<option value="">none: the equivalent box</option><option value="box">box</option><option value="cylinder">cylinder</option>';
  shape.value = b.shape ? (b.shape.box ? "box" : "cylinder") : "";
  fs.appendChild(labelled("shape", shape));
  const box = document.createElement("div");
  box.className = "shape-box";
  const sides = (b.shape && b.shape.box) || ["1", "1", "1"];
  const boxSpan = document.createElement("span");
  ["a", "b", "c"].forEach((_, k) => boxSpan.append(input(`${p}.shape.box.${k}`, sides[k], 4)));
  box.appendChild(labelled("sides along x, y, z", boxSpan));
  const cyl = document.createElement("div");
  cyl.className = "shape-cylinder";
  const C = (b.shape && b.shape.cylinder) || {radius: "0.5", length: "1", axis: "x"};
  const axis = document.createElement("select");
  axis.name = `${p}.shape.cylinder.axis`;
  axis.innerHTML = '<option>x</option><option>y</option><option>z</option>';
  axis.value = C.axis;
  cyl.append(labelled("radius", input(`${p}.shape.cylinder.radius`, C.radius, 4)),
             labelled("length", input(`${p}.shape.cylinder.length`, C.length, 4)), labelled("along", axis));
  fs.append(box, cyl);
  const syncShape = () => { box.hidden = shape.value !== "box"; cyl.hidden = shape.value !== "cylinder"; };
  shape.addEventListener("change", syncShape);
  syncShape();
  return fs;
}

function readChain() {
  // the chain as typed: {planar, select, feasible_only, bodies: [{mass, inertia | inertia_tensor, prev, next, shape}]}
  const form = $("#form-chain");
  const value = name => { const el = $(`[name="${name}"]`, form); return el ? el.value.trim() : undefined; };
  const bodies = $$(".chain-body", form).map((fs, i) => {
    const p = `bodies.${i}`;
    const b = {mass: value(`${p}.mass`)};
    if (value(`${p}.inertia-kind`) === "tensor") {
      b.inertia_tensor = [0, 1, 2].map(r => [0, 1, 2].map(c => value(`${p}.inertia_tensor.${Math.min(r, c)}.${Math.max(r, c)}`)));
    } else {
      b.inertia = {A: value(`${p}.inertia.A`), B: value(`${p}.inertia.B`), C: value(`${p}.inertia.C`)};
    }
    for (const end of ["prev", "next"]) {
      if ($(`[name="${p}.${end}.0"]`, form)) b[end] = [0, 1, 2].map(k => value(`${p}.${end}.${k}`));
    }
    const shape = value(`${p}.shape-kind`);
    if (shape === "box") b.shape = {box: [0, 1, 2].map(k => value(`${p}.shape.box.${k}`))};
    if (shape === "cylinder") {
      b.shape = {cylinder: {radius: value(`${p}.shape.cylinder.radius`), length: value(`${p}.shape.cylinder.length`),
                            axis: value(`${p}.shape.cylinder.axis`)}};
    }
    return b;
  });
  return {planar: $("[name=planar]", form).checked, select: value("select"), feasible_only: $("[name=feasible_only]", form).checked, bodies};
}

function writeChain(chain) {
  const form = $("#form-chain");
  const n = chain.bodies.length;
  $("[name=planar]", form).checked = !!chain.planar;
  if (chain.select !== undefined) $("[name=select]", form).value = chain.select || "all";
  if (chain.feasible_only !== undefined) $("[name=feasible_only]", form).checked = !!chain.feasible_only;
  $("#chain-bodies").replaceChildren(...chain.bodies.map((b, i) => chainBodyFieldset(i, n, b)));
  $("#chain-add").disabled = n >= MAX_BODIES;
  $("#chain-count").textContent = `${n} bod${n === 1 ? "y" : "ies"} (the API takes 1 to ${MAX_BODIES})`;
}

function addBody(chain) {
  if (chain.bodies.length >= MAX_BODIES) return chain;
  const last = chain.bodies[chain.bodies.length - 1];
  if (!last.next) last.next = ["1", "0", "0"];
  const copy = JSON.parse(JSON.stringify(last));
  delete copy.next;
  copy.prev = ["-1", "0", "0"];
  chain.bodies.push(copy);
  return chain;
}

function removeBody(chain, i) {
  if (chain.bodies.length <= 1) return chain;
  chain.bodies.splice(i, 1);
  delete chain.bodies[0].prev;
  delete chain.bodies[chain.bodies.length - 1].next;
  chain.bodies.forEach((b, k) => {
    if (k > 0 && !b.prev) b.prev = ["-1", "0", "0"];
    if (k < chain.bodies.length - 1 && !b.next) b.next = ["1", "0", "0"];
  });
  return chain;
}

function chainRequest() {
  // the request body of /v1/chain/equilibria; select and feasible_only only when not their defaults
  const chain = readChain();
  const body = {bodies: chain.bodies, planar: chain.planar};
  if (chain.select && chain.select !== "all") body.select = chain.select;
  if (chain.feasible_only) body.feasible_only = true;
  return body;
}

function preset(name) {
  writeChain({select: "all", feasible_only: false, ...JSON.parse(JSON.stringify(CHAIN_PRESETS[name]))});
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

function anglesOf(R) {
  // pitch alpha, yaw beta, roll gamma (radians) of a direction-cosine matrix (rows X, Y, Z; columns x, y, z): the
  // inverse of seed 001 (1.1), as mechanics.core.orientation.angles computes it for the two-body and rigid-body
  // answers (a21 = sin beta; at cos beta = 0, gimbal lock, gamma = 0)
  const a11 = R[0][0], a21 = R[1][0], a31 = R[2][0];
  const yaw = Math.asin(Math.max(-1, Math.min(1, a21)));
  if (Math.hypot(a11, a31) > 1e-12) return {pitch: Math.atan2(-a31, a11), yaw, roll: Math.atan2(-R[1][2], R[1][1])};
  return {pitch: Math.atan2(R[2][1] * a21, R[2][2]), yaw, roll: 0};
}

function feasibleText(f) { return f === true ? "yes" : f === false ? "no" : "undecided"; }

function hasFeasibility(model, answer) {
  // two-body and chain answers carry `feasible` (null throughout for dimensionless input)
  return (model === "two-body" || model === "chain") && !!answer && answer.feasibility !== undefined;
}

function rowsOf(model, answer) {
  const feasibility = hasFeasibility(model, answer);
  return answer.equilibria.map((e, i) => {
    const margin = marginOf(e.stability);
    const row = {index: i + 1, verdict: e.stability.verdict, margin: margin.value, margin_kind: margin.kind,
                 rule: e.stability.rule, equilibrium: e};
    if (feasibility) row.feasible = feasibleText(e.feasible);
    if (model === "three-body") {
      row.case = `group ${e.group}`;
      e.alpha.forEach((a, k) => { row[`alpha${k + 1}`] = degrees(a); });
    } else if (model === "chain") {
      row.case = e.alignment ? e.alignment.case : "";
      (e.pitch || []).forEach((a, k) => { row[`pitch${k + 1}`] = degrees(a); });
      if (!answer.planar) {
        // spatial chains carry no angles, only each body's matrix: pitch/yaw/roll per body, one column per body
        (e.direction_cosines || []).forEach((R, k) => {
          const a = anglesOf(R);
          row[`angles${k + 1}`] = [degrees(a.pitch), degrees(a.yaw), degrees(a.roll)];
        });
      }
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

function columnsOf(model, answer) {
  const head = [["index", "#"], ["verdict", "verdict"], ["margin", "margin"], ["case", model === "three-body" ? "group" : "alignment case"]];
  if (hasFeasibility(model, answer)) head.push(["feasible", "feasible"]);
  if (model === "three-body") return head.concat([1, 2, 3].map(k => [`alpha${k}`, `\u03b1${k} (deg)`]));
  if (model === "chain") {
    if (!answer.planar) {
      return head.concat(Array.from({length: answer.bodies}, (_, k) => [`angles${k + 1}`, `body ${k + 1}: pitch/yaw/roll (deg)`]));
    }
    return head.concat(Array.from({length: answer.bodies}, (_, k) => [`pitch${k + 1}`, `pitch ${k + 1} (deg)`]));
  }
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
  if (Array.isArray(value)) return value.map(v => format(key, v)).join(" / ");
  if (typeof value === "number" && key !== "index" && key !== "multiplicity") {
    return Math.abs(value) < 1e-12 ? "0" : Number(value.toPrecision(6)).toString();
  }
  return String(value);
}

function compare(x, y) {
  // numbers by value, triples (pitch, yaw, roll) entry by entry, text in natural order
  if (typeof x === "number" && typeof y === "number") return x - y;
  if (Array.isArray(x) && Array.isArray(y)) {
    for (let i = 0; i < Math.min(x.length, y.length); i++) if (x[i] !== y[i]) return compare(x[i], y[i]);
    return x.length - y.length;
  }
  return String(x).localeCompare(String(y), undefined, {numeric: true});
}

function renderTable() {
  const cols = columnsOf(state.model, state.answer);
  const thead = $("#results thead");
  thead.innerHTML = "";
  const tr = document.createElement("tr");
  for (const [key, label] of cols) {
    const th = document.createElement("th");
    th.dataset.col = key;
    th.textContent = label + (state.sort.key === key ? (state.sort.dir > 0 ? " \u25b2" : " \u25bc") : "");
    if (key === "margin") th.title = Object.entries(MARGIN_UNITS).map(([k, v]) => `${k}: ${v}`).join("\n");
    if (key.startsWith("angles")) th.title = "pitch / yaw / roll of seed 001 (1.1), degrees, from the body's direction cosines; sorted by pitch, then yaw, then roll";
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
  const feasible = $("#filter-feasible").value;
  const shown = state.rows.filter(r => (!verdict || r.verdict === verdict) && (!alignment || r.case === alignment) &&
                                       (!feasible || r.feasible === feasible) &&
                                       (least === null || Number.isNaN(least) || (r.margin !== null && r.margin >= least)));
  const {key, dir} = state.sort;
  shown.sort((a, b) => {
    const x = a[key], y = b[key];
    if (x === y) return a.index - b.index;
    if (x === null || x === undefined) return 1;
    if (y === null || y === undefined) return -1;
    return compare(x, y) * dir || a.index - b.index;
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
      if (k === "feasible") td.title = row.feasible === "no" ? "infeasible: two bodies interpenetrate; select the row to see which" : "";
      tr.appendChild(td);
    }
    tr.addEventListener("click", () => select(row.index));
    fragment.appendChild(tr);
  }
  tbody.appendChild(fragment);
  $("#shown").textContent = `${shown.length} of ${state.rows.length} shown`;
}

function showEquilibria(model, request, answer, tab = activeTab) {
  state.model = model;
  state.request = request;
  state.answer = answer;
  state.rows = rowsOf(model, answer);
  state.geometry = null;
  state.selected = null;
  state.sort = {key: "index", dir: 1};
  const cases = [...new Set(state.rows.map(r => r.case))].sort((a, b) => a.localeCompare(b, undefined, {numeric: true}));
  const select = $("#filter-case");
  select.innerHTML = '<option value="">all</option>';
  for (const c of cases) { const o = document.createElement("option"); o.value = o.textContent = c; select.appendChild(o); }
  $("#filter-verdict").value = "";
  $("#filter-margin").value = "";
  $("#filter-feasible").value = "";
  $("#filter-feasible-label").hidden = !hasFeasibility(model, answer);
  const families = (answer.families || []).length;
  const f = answer.feasibility;
  $("#summary").textContent = `${answer.count} real${answer.complete ? " (complete: proven)" : " (completeness not proven)"}` +
    (answer.listed !== undefined && answer.listed !== answer.count ? `, ${answer.listed} listed (select: ${answer.select})` : "") +
    (answer.complex_count !== undefined ? `, ${answer.complex_count} complex` : "") + (families ? `, ${families} families` : "") +
    (f && f.feasible_count !== null && f.feasible_count !== undefined ? `, ${f.feasible_count} feasible` : "") +
    (answer.seconds !== undefined ? `, ${answer.seconds.toFixed(2)} s` : "");
  $("#origin").textContent = originText(answer);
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
  $("#feasibility-why").textContent = "";
  $("#server-figure-out").innerHTML = "";
  view.scene = null;
  view.reset();
  paintView();
  showResults("#results-section", tab);
  renderTable();
  renderGallery();
}

// ---------------------------------------------------------------- the selected equilibrium: geometry and scene

function column(R, n) { return [R[0][n], R[1][n], R[2][n]]; }
function apply(R, v) { return [0, 1, 2].map(m => R[m][0] * v[0] + R[m][1] * v[1] + R[m][2] * v[2]); }
function add(a, b, s = 1) { return a.map((x, i) => x + s * b[i]); }
function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function matmul(P, Q) { return [0, 1, 2].map(i => [0, 1, 2].map(j => P[i][0] * Q[0][j] + P[i][1] * Q[1][j] + P[i][2] * Q[2][j])); }
function transpose(P) { return [0, 1, 2].map(i => [0, 1, 2].map(j => P[j][i])); }
const IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];

function eval_(text) {
  // an exact rational typed in a form ("3/10", "0.3", 2) as a float, for drawing only
  const s = String(text).trim();
  if (s.includes("/")) { const [p, q] = s.split("/"); return Number(p) / Number(q); }
  return Number(s);
}

function symmetricEigen(J) {
  // Jacobi rotations on a symmetric 3 x 3 matrix: eigenvalues ascending, eigenvectors as the columns of a proper
  // frame (numpy.linalg.eigh's order, its third column turned when det < 0, as the server's shapes use)
  const a = J.map(row => row.slice());
  let V = IDENTITY.map(row => row.slice());
  for (let sweep = 0; sweep < 50; sweep++) {
    const off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2;
    if (off < 1e-30 * (1 + a[0][0] ** 2 + a[1][1] ** 2 + a[2][2] ** 2)) break;
    for (const [p, q] of [[0, 1], [0, 2], [1, 2]]) {
      if (Math.abs(a[p][q]) < 1e-300) continue;
      const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
      const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
      const c = 1 / Math.sqrt(t * t + 1), s = t * c;
      const G = IDENTITY.map(row => row.slice());
      G[p][p] = c; G[q][q] = c; G[p][q] = s; G[q][p] = -s;
      const B = matmul(matmul(transpose(G), a), G);
      for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) a[i][j] = B[i][j];
      V = matmul(V, G);
    }
  }
  const order = [0, 1, 2].sort((i, j) => a[i][i] - a[j][j]);
  const values = order.map(i => a[i][i]);
  const E = [0, 1, 2].map(r => order.map(i => V[r][i]));
  const det = dot(column(E, 0), cross(column(E, 1), column(E, 2)));
  if (det < 0) for (let r = 0; r < 3; r++) E[r][2] = -E[r][2];
  return {values, E};
}

function equivalentHalf(mass, A, B, C) {
  // the uniform box of this mass and principal moments: side^2 = 6 (B + C - A) / m cyclically; null for a rod/plate
  const squares = [B + C - A, A + C - B, A + B - C].map(v => 6 * v / mass);
  if (Math.min(...squares) <= 0 || !squares.every(Number.isFinite)) return null;
  return squares.map(v => Math.sqrt(v) / 2);
}

function thinHalf(mass, A, B, C) {
  // a rod or a plate (no equivalent box): the box drawn thin, 4% of its largest half size where a side is zero
  const h = [B + C - A, A + C - B, A + B - C].map(v => Math.sqrt(Math.max(v, 0) * 3 / (2 * (mass || 1))));
  const biggest = Math.max(...h, 1e-9);
  return h.map(v => Math.max(v || 0, 0.04 * biggest));
}

function shapeDescription(shape) {
  const f = v => Number(v.toPrecision(3));
  if (shape.kind === "cylinder") return `cylinder of radius ${f(shape.radius)} m, ${f(2 * shape.halfLength)} m along ${"xyz"[shape.axis]}`;
  const sides = shape.half.map(h => f(2 * h)).join(" x ");
  return `${shape.kind} ${sides} m`;
}

function chainBodiesOf(model, request) {
  // every model as a chain: bodies in chain order {mass, inertia | inertia_tensor, prev, next, shape, label}
  const vec = a => [a, 0, 0];
  if (model === "chain") return request.bodies.map((b, i) => ({...b, label: String(i + 1)}));
  if (model === "rigid-body") return [{mass: "1", inertia: request.inertia, label: "1"}];
  if (model === "three-body") {
    const [s1, s2] = request.body3.hinges;
    return [{...request.body1, next: vec(request.body1.hinge), label: "1"},
            {...request.body3, prev: vec(s1), next: vec(s2), label: "3"},
            {...request.body2, prev: vec(request.body2.hinge), label: "2"}];
  }
  if (!request.body1) {  // dimensionless: no geometry, unit cubes hinged at a1 = 1, a2 = sign of K
    const sign = (request.dimensionless && request.dimensionless.coupling_sign) || 1;
    return [{mass: "1", next: vec(1), label: "1", unit: true}, {mass: "1", prev: vec(sign), label: "2", unit: true}];
  }
  return [{...request.body1, next: vec(request.body1.hinge), label: "1"},
          {...request.body2, prev: vec(request.body2.hinge), label: "2"}];
}

function geometryOf(model, request, answer) {
  // each body: mass, hinge points, its shape (half sizes, or a cylinder) and the frame E of the shape's axes in the
  // body's; the server's shapes (answer.feasibility.shapes) where the answer gives them
  const served = (answer && answer.feasibility && answer.feasibility.shapes) || [];
  return chainBodiesOf(model, request).map((b, i) => {
    const mass = eval_(b.mass);
    const out = {mass, label: b.label, prev: b.prev ? b.prev.map(eval_) : null, next: b.next ? b.next.map(eval_) : null,
                 E: IDENTITY, note: null};
    let moments = null;
    if (b.inertia_tensor) {
      const {values, E} = symmetricEigen(b.inertia_tensor.map(row => row.map(eval_)));
      moments = values;
      if (!b.shape) out.E = E;
    } else if (b.inertia) {
      moments = ["A", "B", "C"].map(k => eval_(b.inertia[k]));
    }
    const s = served[i];
    if (s && s.kind === "cylinder" && s.cylinder) {
      out.shape = {kind: "cylinder", radius: s.cylinder.radius, halfLength: s.cylinder.length / 2, axis: "xyz".indexOf(s.cylinder.axis)};
    } else if (s && s.kind && s.box) {
      out.shape = {kind: s.kind, half: s.box.map(v => v / 2)};
    } else if (b.shape && b.shape.box) {
      out.shape = {kind: "box", half: b.shape.box.map(v => eval_(v) / 2)};
    } else if (b.shape && b.shape.cylinder) {
      const c = b.shape.cylinder;
      out.shape = {kind: "cylinder", radius: eval_(c.radius), halfLength: eval_(c.length) / 2, axis: "xyz".indexOf(c.axis)};
    } else if (moments) {
      const half = equivalentHalf(mass, ...moments);
      out.shape = {kind: half ? "equivalent box" : "thin box", half: half || thinHalf(mass, ...moments)};
      if (!half) out.note = (s && s.note) || "no equivalent box (a rod or a plate): drawn thin";
    } else {
      out.shape = {kind: "unit cube", half: [0.5, 0.5, 0.5]};
      out.note = "dimensionless input: no geometry, drawn as a unit cube";
    }
    if (out.shape.kind === "cylinder") {
      const h = [out.shape.radius, out.shape.radius, out.shape.radius];
      h[out.shape.axis] = out.shape.halfLength;
      out.shape.half = h; // the box around it (extent, the side view)
    }
    return out;
  });
}

function matricesOf(model, e) {
  const D = e.direction_cosines;
  if (Array.isArray(D)) return D;
  if (model === "three-body") return [D.body1, D.body3, D.body2];
  return Object.keys(D).sort((a, b) => a.localeCompare(b, undefined, {numeric: true})).map(k => D[k]);
}

const BODY_FILLS = [[205, 183, 140], [160, 170, 205], [150, 200, 190], [215, 160, 175], [190, 190, 150], [170, 150, 200]];

function sceneOf(geometry, mats) {
  // the bodies in the orbital frame: c_{i+1} = c_i + R_i next_i - R_{i+1} prev_{i+1}, then about the centre of mass
  const n = geometry.length;
  const p = [[0, 0, 0]];
  for (let i = 0; i + 1 < n; i++) p.push(add(add(p[i], apply(mats[i], geometry[i].next)), apply(mats[i + 1], geometry[i + 1].prev), -1));
  const total = geometry.reduce((s, g) => s + g.mass, 0);
  const mean = [0, 1, 2].map(k => geometry.reduce((s, g, i) => s + g.mass * p[i][k], 0) / total);
  const centres = p.map(c => add(c, mean, -1));
  const hinges = [];
  for (let i = 0; i + 1 < n; i++) hinges.push(add(centres[i], apply(mats[i], geometry[i].next)));
  const bodies = geometry.map((g, i) => ({...g, R: mats[i], S: matmul(mats[i], g.E), centre: centres[i], fill: BODY_FILLS[i % BODY_FILLS.length]}));
  return {bodies, hinges};
}

function facesOf(body) {
  // outward polygons of the body's shape in the orbital frame: [{points, normal}]
  const {S, centre, shape} = body;
  const at = q => add(centre, apply(S, q));
  const faces = [];
  if (shape.kind === "cylinder") {
    const k = shape.axis, u = (k + 1) % 3, v = (k + 2) % 3, N = 24;
    const ring = sign => Array.from({length: N}, (_, j) => {
      const q = [0, 0, 0];
      q[k] = sign * shape.halfLength; q[u] = shape.radius * Math.cos(2 * Math.PI * j / N); q[v] = shape.radius * Math.sin(2 * Math.PI * j / N);
      return q;
    });
    const top = ring(1), bottom = ring(-1);
    const axis = column(S, k);
    faces.push({points: top.map(at), normal: axis}, {points: bottom.map(at).reverse(), normal: axis.map(x => -x)});
    for (let j = 0; j < N; j++) {
      const j2 = (j + 1) % N;
      const mid = [0, 0, 0];
      mid[u] = Math.cos(2 * Math.PI * (j + 0.5) / N); mid[v] = Math.sin(2 * Math.PI * (j + 0.5) / N);
      faces.push({points: [bottom[j], bottom[j2], top[j2], top[j]].map(at), normal: apply(S, mid)});
    }
    return faces;
  }
  const h = shape.half;
  for (let k = 0; k < 3; k++) for (const sign of [-1, 1]) {
    const u = (k + 1) % 3, v = (k + 2) % 3;
    const corners = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(([a, b]) => {
      const q = [0, 0, 0];
      q[k] = sign * h[k]; q[u] = a * h[u]; q[v] = b * h[v];
      return at(q);
    });
    faces.push({points: corners, normal: column(S, k).map(x => sign * x)});
  }
  return faces;
}

function axisLength(body, k) {
  // how far the body reaches along its own axis k (support function), at least a third of its size, times 1.35
  const dir = body.E[k]; // body axis k in the shape's axes: row k of E
  const h = body.shape.half;
  const reach = Math.abs(dir[0]) * h[0] + Math.abs(dir[1]) * h[1] + Math.abs(dir[2]) * h[2];
  return 1.35 * Math.max(reach, 0.35 * Math.max(...h));
}

// ---------------------------------------------------------------- the 3-D view (canvas 2D, orthographic)

const AZ0 = -30 * Math.PI / 180, EL0 = 20 * Math.PI / 180;
const AXIS_COLOURS = ["#d62728", "#2ca02c", "#1f77b4"];

function viewMatrix(az, el) {
  // orbital -> screen (x right, y up, z towards the viewer): V = Rx(el) B Rz(az), B the view az = el = 0:
  // X to the right, Z up, the viewer on -Y; az turns the scene about Z, el > 0 looks from above (+Z)
  const ca = Math.cos(az), sa = Math.sin(az), ce = Math.cos(el), se = Math.sin(el);
  return [[ca, -sa, 0], [se * sa, se * ca, ce], [-ce * sa, -ce * ca, se]];
}

const view = {
  az: AZ0, el: EL0, zoom: 1, scene: null, scale: null, origin: null,
  reset() { this.az = AZ0; this.el = EL0; this.zoom = 1; },
  set(az, el, zoom = 1) { this.az = az; this.el = el; this.zoom = zoom; paintView(); return this.state(); },
  state() { return {az: this.az, el: this.el, zoom: this.zoom, scale: this.scale, origin: this.origin}; },
  project(p) { return this.projector ? this.projector(p) : null; },
};
window.orbeqView = view; // for a person at the console, and the browser tests

function extentOf(scene) {
  // centre and radius of a sphere around every corner of every body
  const pts = [];
  for (const b of scene.bodies) for (const f of facesOf(b)) pts.push(...f.points);
  const lo = [0, 1, 2].map(k => Math.min(...pts.map(p => p[k]))), hi = [0, 1, 2].map(k => Math.max(...pts.map(p => p[k])));
  const centre = lo.map((v, k) => (v + hi[k]) / 2);
  const radius = Math.max(...pts.map(p => Math.hypot(p[0] - centre[0], p[1] - centre[1], p[2] - centre[2])), 1e-9);
  return {centre, radius};
}

function rgb(c, light = 1, alpha = 1) {
  return `rgba(${c.map(v => Math.round(Math.min(255, v * light))).join(",")},${alpha})`;
}

function arrow(ctx, from, to, colour, width, label) {
  const [x1, y1] = from, [x2, y2] = to;
  const len = Math.hypot(x2 - x1, y2 - y1);
  ctx.strokeStyle = colour; ctx.fillStyle = colour; ctx.lineWidth = width;
  ctx.beginPath(); ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); ctx.stroke();
  if (len > 4) {
    const ux = (x2 - x1) / len, uy = (y2 - y1) / len, head = Math.min(7, len / 2.5);
    ctx.beginPath(); ctx.moveTo(x2, y2);
    ctx.lineTo(x2 - head * ux - head * 0.5 * uy, y2 - head * uy + head * 0.5 * ux);
    ctx.lineTo(x2 - head * ux + head * 0.5 * uy, y2 - head * uy - head * 0.5 * ux);
    ctx.closePath(); ctx.fill();
  }
  if (label) ctx.fillText(label, x2 + (len > 1 ? 6 * (x2 - x1) / len : 4) - 4, y2 + (len > 1 ? 6 * (y2 - y1) / len : 0) + 4);
}

function paintScene(canvas, scene, az, el, zoom, {frame = true, small = false} = {}) {
  // returns the projection used: p (orbital) -> [screen x, screen y], and the pixels per metre
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = "#fcfcfc";
  ctx.fillRect(0, 0, W, H);
  if (!scene) {
    ctx.fillStyle = "#888"; ctx.font = "13px system-ui, sans-serif";
    ctx.fillText("select an equilibrium in the table", 16, 24);
    return null;
  }
  const V = viewMatrix(az, el);
  const {centre, radius} = extentOf(scene);
  const scale = zoom * (small ? 0.46 : 0.40) * Math.min(W, H) / radius;
  const camera = p => apply(V, add(p, centre, -1));
  const project = p => { const q = camera(p); return [W / 2 + scale * q[0], H / 2 - scale * q[1]]; };
  // faces of every body, back faces culled (convex shapes), painted far to near
  const faces = [];
  for (const b of scene.bodies) {
    for (const f of facesOf(b)) {
      const nz = apply(V, f.normal)[2];
      if (nz <= 1e-9) continue;
      const depth = f.points.reduce((s, p) => s + camera(p)[2], 0) / f.points.length;
      faces.push({b, f, nz, depth});
    }
  }
  faces.sort((a, b) => a.depth - b.depth);
  ctx.lineJoin = "round";
  for (const {b, f, nz} of faces) {
    ctx.beginPath();
    f.points.map(project).forEach(([x, y], j) => (j ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.closePath();
    ctx.fillStyle = rgb(b.fill, 0.72 + 0.33 * nz, 0.92);
    ctx.fill();
    ctx.strokeStyle = b.shape.kind === "cylinder" ? rgb(b.fill, 0.55, 0.5) : "#444";
    ctx.lineWidth = small ? 0.6 : 1;
    ctx.stroke();
  }
  // the body axes x, y, z on top, then the hinges
  ctx.font = small ? "9px system-ui, sans-serif" : "12px system-ui, sans-serif";
  for (const b of scene.bodies) {
    const c = project(b.centre);
    for (let k = 0; k < 3; k++) {
      const tip = project(add(b.centre, column(b.R, k), axisLength(b, k)));
      arrow(ctx, c, tip, AXIS_COLOURS[k], small ? 1.5 : 3, small ? "" : `${"xyz"[k]}${scene.bodies.length > 1 ? b.label : ""}`);
    }
  }
  for (const h of scene.hinges) {
    const [x, y] = project(h);
    ctx.beginPath(); ctx.arc(x, y, small ? 2.5 : 4.5, 0, 2 * Math.PI);
    ctx.fillStyle = "#000"; ctx.fill();
    ctx.strokeStyle = "#fff"; ctx.lineWidth = 1.2; ctx.stroke();
  }
  if (frame) paintFrame(ctx, V, small ? 26 : 62, H - (small ? 22 : 62), small ? 16 : 40, small);
  return {project, scale, V};
}

function paintFrame(ctx, V, ox, oy, len, small) {
  // the orbital frame in a corner: X (the velocity), Y (the orbit normal), Z (the radius vector), and the Earth (-Z)
  const tip = v => { const q = apply(V, v); return [ox + len * q[0], oy - len * q[1]]; };
  ctx.font = small ? "8px system-ui, sans-serif" : "11px system-ui, sans-serif";
  const items = [
    {v: [0, 0, -1.25], colour: "#8d5524", label: small ? "E" : "Earth (-Z)", width: 2.5},
    {v: [1, 0, 0], colour: "#e67e00", label: small ? "X" : "X velocity", width: 2.5},
    {v: [0, 1, 0], colour: "#555", label: small ? "Y" : "Y normal", width: 1.5},
    {v: [0, 0, 1], colour: "#555", label: small ? "Z" : "Z radius", width: 1.5},
  ];
  items.sort((a, b) => apply(V, a.v)[2] - apply(V, b.v)[2]);
  for (const it of items) arrow(ctx, [ox, oy], tip(it.v), it.colour, small ? 1 : it.width, it.label);
  const earth = tip([0, 0, -1.25]);
  ctx.beginPath(); ctx.arc(earth[0], earth[1], small ? 2.5 : 5, 0, 2 * Math.PI);
  ctx.fillStyle = "#2e86c1"; ctx.fill();
}

function paintView() {
  const canvas = $("#view3d");
  if (!canvas) return;
  const used = paintScene(canvas, view.scene, view.az, view.el, view.zoom);
  view.projector = used ? used.project : null;
  view.scale = used ? used.scale : null;
  view.origin = used ? used.project([0, 0, 0]) : null;
  canvas.dataset.az = view.az.toFixed(4);
  canvas.dataset.el = view.el.toFixed(4);
  canvas.dataset.zoom = view.zoom.toFixed(4);
}

function wireView(canvas) {
  let drag = null;
  canvas.addEventListener("mousedown", ev => { drag = {x: ev.clientX, y: ev.clientY}; ev.preventDefault(); });
  window.addEventListener("mousemove", ev => {
    if (!drag) return;
    view.az += (ev.clientX - drag.x) * 0.01;
    view.el = Math.max(-Math.PI / 2, Math.min(Math.PI / 2, view.el + (ev.clientY - drag.y) * 0.01));
    drag = {x: ev.clientX, y: ev.clientY};
    paintView();
  });
  window.addEventListener("mouseup", () => { drag = null; });
  canvas.addEventListener("wheel", ev => {
    ev.preventDefault();
    view.zoom = Math.max(0.1, Math.min(20, view.zoom * Math.exp(-ev.deltaY * 0.0015)));
    paintView();
  }, {passive: false});
  canvas.addEventListener("dblclick", () => { view.reset(); paintView(); });
}

// ---------------------------------------------------------------- feasibility, said in words

function depthInside(body, p) {
  // how deep the orbital point p lies inside the body's shape (negative: outside)
  const q = apply(transpose(body.S), add(p, body.centre, -1));
  const s = body.shape;
  if (s.kind === "cylinder") {
    const k = s.axis;
    return Math.min(s.halfLength - Math.abs(q[k]), s.radius - Math.hypot(q[(k + 1) % 3], q[(k + 2) % 3]));
  }
  return Math.min(...s.half.map((h, k) => h - Math.abs(q[k])));
}

function boxesOverlap(Sa, ha, Sb, hb, d) {
  // separating-axis test of two open boxes (axes: the columns of S, half sizes h), centres 0 and d
  const A = [0, 1, 2].map(k => column(Sa, k)), B = [0, 1, 2].map(k => column(Sb, k));
  const axes = [...A, ...B];
  for (const a of A) for (const b of B) { const c = cross(a, b); if (dot(c, c) > 1e-24) axes.push(c); }
  return !axes.some(L => Math.abs(dot(L, d)) >= A.reduce((s, a, k) => s + Math.abs(dot(L, a)) * ha[k], 0) +
                                           B.reduce((s, b, k) => s + Math.abs(dot(L, b)) * hb[k], 0));
}

function largest(shape) { return shape.kind === "cylinder" ? Math.max(shape.radius, shape.halfLength) : Math.max(...shape.half); }

function pairOverlap(a, b) {
  // "yes" / "no" / "unsure": the bodies' boxes shrunk by the tolerance (1e-6 of the larger half size), a cylinder
  // by its inscribed box (yes) and its circumscribed one (no)
  const t = 1e-6 * Math.max(largest(a.shape), largest(b.shape));
  const boxOf = (body, inscribed) => {
    const s = body.shape;
    if (s.kind !== "cylinder") return s.half;
    const h = [0, 1, 2].map(() => inscribed ? s.radius / Math.SQRT2 : s.radius);
    h[s.axis] = s.halfLength;
    return h;
  };
  const d = add(b.centre, a.centre, -1);
  const test = inscribed => {
    const ha = boxOf(a, inscribed).map(h => h - t), hb = boxOf(b, inscribed).map(h => h - t);
    if (Math.min(...ha, ...hb) <= 0) return false;
    return boxesOverlap(a.S, ha, b.S, hb, d);
  };
  if (!test(false)) return "no";
  if (a.shape.kind !== "cylinder" && b.shape.kind !== "cylinder") return "yes";
  return test(true) ? "yes" : "unsure";
}

function feasibilityWhy(scene, e, answer) {
  // why an equilibrium is (in)feasible, from the answer's `feasible` and the shapes it used
  if (!answer.feasibility) return e.feasible === undefined ? "" : "feasibility not decided: dimensionless input has no geometry";
  const shapes = scene.bodies.map(b => `body ${b.label}: ${shapeDescription(b.shape)}`).join("; ");
  if (e.feasible === true) return `feasible: no two bodies interpenetrate (${shapes}).`;
  if (e.feasible === null) {
    const why = answer.feasibility.shapes.map((s, i) => s.note ? `body ${scene.bodies[i].label}: ${s.note}` : "").filter(Boolean);
    return `feasibility not decided: ${why.join("; ") || "a body has no shape"}`;
  }
  const reasons = [];
  const n = scene.bodies.length;
  for (let i = 0; i < n; i++) for (let j = i + 1; j < n; j++) {
    const a = scene.bodies[i], b = scene.bodies[j];
    const o = pairOverlap(a, b);
    if (o === "yes") reasons.push(`bodies ${a.label} and ${b.label} interpenetrate`);
    else if (o === "unsure") reasons.push(`bodies ${a.label} and ${b.label} may interpenetrate (the boxes around their cylinders overlap; the server's prism test decided)`);
  }
  scene.hinges.forEach((h, i) => {
    const pair = `${scene.bodies[i].label} and ${scene.bodies[i + 1].label}`;
    const ends = [scene.bodies[i], scene.bodies[i + 1]];
    ends.forEach((own, k) => {
      const other = ends[1 - k];
      const depth = depthInside(own, h);
      if (depth <= 1e-6 * largest(own.shape)) return;
      // the hinge is a point of the other body too: when it lies in (or on) that body's shape, the other body
      // has volume right at the hinge, inside this one, whatever the orientations
      const always = depthInside(other, h) >= -1e-6 * largest(other.shape);
      reasons.push(`the hinge of bodies ${pair} lies ${Number(depth.toPrecision(3))} m inside body ${own.label}'s ${own.shape.kind}` +
                   (always ? `, and body ${other.label}'s ${other.shape.kind} reaches it: these two interpenetrate in every orientation (a smaller shape or a hinge further out is needed)` : ""));
    });
  });
  if (!reasons.length) reasons.push("two bodies interpenetrate (by the server's test; the page's box test does not resolve which)");
  return `infeasible: ${reasons.join("; ")}. Shapes: ${shapes}.`;
}

// ---------------------------------------------------------------- the side view (SVG), the selection, the gallery

function drawing(scene) {
  // the bodies' boxes (a cylinder: the box around it) projected on the orbital plane: X right, Z up, viewer on -Y
  const project = v => [v[0], -v[2]];
  const pieces = [];
  const points = [];
  scene.bodies.forEach(b => {
    const corners = [];
    for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
      corners.push(add(b.centre, apply(b.S, [sx * b.shape.half[0], sy * b.shape.half[1], sz * b.shape.half[2]])));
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
      const [x, y] = project(add(b.centre, axis, axisLength(b, n)));
      points.push([x, y]);
      const away = axis[1] > 1e-9; // pointing into the page (+Y, the viewer is on -Y)
      pieces.push(`<line x1="${cx}" y1="${cy}" x2="${x}" y2="${y}" stroke="${AXIS_COLOURS[n]}" class="axis${away ? " away" : ""}"/>`);
      pieces.push(`<text x="${x}" y="${y}" fill="${AXIS_COLOURS[n]}" class="label">${"xyz"[n]}${scene.bodies.length > 1 ? b.label : ""}</text>`);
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

function sceneOfRow(row) {
  if (!state.geometry) state.geometry = geometryOf(state.model, state.request, state.answer);
  return sceneOf(state.geometry, matricesOf(state.model, row.equilibrium));
}

function select(index) {
  state.selected = index;
  const row = state.rows[index - 1];
  $$("#results tbody tr").forEach(tr => tr.classList.toggle("selected", Number(tr.dataset.index) === index));
  $$("#gallery canvas").forEach(c => c.classList.toggle("selected", Number(c.dataset.index) === index));
  const scene = sceneOfRow(row);
  view.scene = scene;
  paintView();
  $("#view3d").dataset.index = index;
  $("#selected-figure").innerHTML = drawing(scene);
  const e = row.equilibrium;
  $("#feasibility-why").textContent = feasibilityWhy(scene, e, state.answer);
  $("#feasibility-why").className = e.feasible === false ? "infeasible" : "";
  const notes = scene.bodies.filter(b => b.note).map(b => `body ${b.label}: ${b.note}`);
  if (notes.length) {
    const why = $("#feasibility-why").textContent;
    $("#feasibility-why").textContent = (why ? why.replace(/\.?$/, ". ") : "") + `Drawing: ${notes.join("; ")}.`;
  }
  const shown = {index, verdict: e.stability.verdict, rule: e.stability.rule, margin: e.stability.margin, feasible: e.feasible,
                 alignment: e.alignment, angles: e.angles, alpha: e.alpha, pitch: e.pitch, direction_cosines: e.direction_cosines};
  $("#selected-json").textContent = JSON.stringify(shown, null, 1);
}

const GALLERY_MAX = 48;

function renderGallery() {
  // the stable and linearly stable equilibria at a glance, each in a small fixed view; a click selects one
  const picked = state.rows.filter(r => r.verdict === "stable" || r.verdict === "linearly_stable");
  const wrap = $("#gallery-wrap"), gallery = $("#gallery");
  gallery.replaceChildren();
  wrap.hidden = picked.length === 0;
  $("#gallery-count").textContent = picked.length > GALLERY_MAX ? `(${GALLERY_MAX} of ${picked.length})` : `(${picked.length})`;
  for (const row of picked.slice(0, GALLERY_MAX)) {
    const figure = document.createElement("figure");
    const canvas = document.createElement("canvas");
    canvas.width = 150; canvas.height = 120;
    canvas.dataset.index = row.index;
    canvas.className = `verdict-${row.verdict}`;
    paintScene(canvas, sceneOfRow(row), AZ0, EL0, 1, {small: true});
    canvas.addEventListener("click", () => select(row.index));
    const caption = document.createElement("figcaption");
    caption.textContent = `#${row.index} ${row.verdict.replace("_", " ")}` + (row.feasible === "no" ? ", infeasible" : "");
    figure.append(canvas, caption);
    gallery.appendChild(figure);
  }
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
  $("#precession-origin").textContent = originText(answer);
  showResults("#precession-section", busyTab || activeTab);
}

function showPrecessionChart(answer) {
  const cells = answer.stable.flat();
  const stable = cells.filter(Boolean).length;
  const caption = document.createElement("p");
  caption.id = "chart-summary";
  caption.textContent = `${answer.e.length} x ${answer.alpha.length} points, ${stable} stable in the first approximation (${answer.seconds.toFixed(2)} s)`;
  $("#precession-chart").replaceChildren(caption, image({media_type: "image/svg+xml", text: answer.figure}));
  $("#precession-origin").textContent = originText(answer);
  showResults("#precession-section", busyTab || activeTab);
}

// ---------------------------------------------------------------- atlas: the points that were computed, drawn here

const SVG_NS = "http://www.w3.org/2000/svg";

function svgEl(name, attrs = {}, text = null) {
  const el = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, String(v));
  if (text !== null) el.textContent = text;
  return el;
}

function quantityOf(p, show) {
  if (p.excluded) return null;
  return show === "count" ? p.count : ((p.by_verdict || {})[show] || 0);
}

function familiesOf(p) { return Array.isArray(p.families) ? p.families.length : (p.families || 0); }

function atlasPlot(answer, show) {
  // one sweep: the quantity against the swept value, a marker at each grid point and nothing in between; two
  // sweeps: a marker per grid point with its count. Boundaries as brackets over the interval bisected, the
  // bifurcation values as dashed lines, families as diamonds: only what the answer holds.
  const names = answer.sweep.map(s => s.name);
  const W = 680, H = names.length === 1 ? 320 : 460, left = 56, right = 20, top = 56, bottom = 48;
  const svg = svgEl("svg", {width: W, height: H, viewBox: `0 0 ${W} ${H}`, id: "atlas-plot", class: "atlas-plot"});
  const xs = answer.points.map(p => p[names[0]]);
  const span = (lo, hi) => (hi > lo ? [lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)] : [lo - 1, hi + 1]);
  const [x0, x1] = span(Math.min(...xs), Math.max(...xs));
  const X = v => left + (v - x0) / (x1 - x0) * (W - left - right);
  const label = `${show === "count" ? "real equilibria" : show.replace("_", " ")}`;
  svg.appendChild(svgEl("line", {x1: left, y1: H - bottom, x2: W - right, y2: H - bottom, class: "frame-line"}));
  svg.appendChild(svgEl("line", {x1: left, y1: top - 10, x2: left, y2: H - bottom, class: "frame-line"}));
  svg.appendChild(svgEl("text", {x: (left + W - right) / 2, y: H - 8, "text-anchor": "middle", class: "axis-label"},
                        `${names[0]} (${answer.sweep[0].units || ""})`));
  const sweepValues = (answer.sweep[0].values || []);
  [...new Set(xs)].forEach((v, i) => {
    svg.appendChild(svgEl("line", {x1: X(v), y1: H - bottom, x2: X(v), y2: H - bottom + 5, class: "frame-line"}));
    svg.appendChild(svgEl("text", {x: X(v), y: H - bottom + 18, "text-anchor": "middle", class: "tick"}, sweepValues[i] || Number(v.toPrecision(4))));
  });
  let Y;
  if (names.length === 1) {
    const ys = answer.points.map(p => quantityOf(p, show)).filter(v => v !== null);
    const yMax = Math.max(1, ...ys);
    Y = v => H - bottom - v / yMax * (H - top - bottom - 10);
    svg.appendChild(svgEl("text", {x: 14, y: top - 18, class: "axis-label"}, label));
    const step = Math.max(1, Math.ceil(yMax / 6));
    for (let v = 0; v <= yMax; v += step) {
      svg.appendChild(svgEl("line", {x1: left - 5, y1: Y(v), x2: left, y2: Y(v), class: "frame-line"}));
      svg.appendChild(svgEl("text", {x: left - 8, y: Y(v) + 4, "text-anchor": "end", class: "tick"}, v));
    }
  } else {
    const ys = answer.points.map(p => p[names[1]]);
    const [y0, y1] = span(Math.min(...ys), Math.max(...ys));
    Y = v => H - bottom - (v - y0) / (y1 - y0) * (H - top - bottom);
    svg.appendChild(svgEl("text", {x: 14, y: top - 18, class: "axis-label"}, `${names[1]} (${answer.sweep[1].units || ""}); markers: ${label}`));
    const values2 = answer.sweep[1].values || [];
    [...new Set(ys)].forEach((v, i) => {
      svg.appendChild(svgEl("text", {x: left - 8, y: Y(v) + 4, "text-anchor": "end", class: "tick"}, values2[i] || Number(v.toPrecision(4))));
    });
  }
  // bifurcation values that explain a change along the (first) swept axis: dashed vertical lines
  if (names.length === 1) {
    for (const b of answer.bifurcations || []) {
      if (b.axes && !b.axes.includes(names[0])) continue;
      b.approx.forEach((v, k) => {
        if (v < x0 || v > x1) return;
        svg.appendChild(svgEl("line", {x1: X(v), y1: top - 6, x2: X(v), y2: H - bottom, class: "bifurcation",
                                       "data-value": v, "data-name": b.name}));
        svg.appendChild(svgEl("text", {x: X(v) + 3, y: top - 8, class: "bifurcation-label"}, `${b.name} (${b.values[k]})`));
      });
    }
  }
  // boundaries: the count changes somewhere in [lo, hi] (both ends solved)
  (answer.boundaries || []).forEach((b, k) => {
    const [lo, hi] = b.interval_approx;
    const title = `${b.kind}: ${b.counts ? `count ${b.counts[0]} -> ${b.counts[1]}` : ""} within [${b.interval.join(", ")}]` +
      (b.crossings && b.crossings.length ? `, explained by ${b.crossings.map(c => c.name).join(", ")}` : ", unexplained");
    let line;
    if (names.length === 1 || b.axis === names[0]) {
      const y = names.length === 1 ? top + 4 + 7 * (k % 3) : Y(b.at[names[1]]);
      line = svgEl("path", {d: `M${X(lo)},${y - 4}v8M${X(lo)},${y}H${X(hi)}M${X(hi)},${y - 4}v8`, class: "boundary"});
    } else {
      const x = X(b.at[names[0]]);
      line = svgEl("path", {d: `M${x - 4},${Y(lo)}h8M${x},${Y(lo)}V${Y(hi)}M${x - 4},${Y(hi)}h8`, class: "boundary"});
    }
    line.setAttribute("data-lo", lo);
    line.setAttribute("data-hi", hi);
    line.appendChild(svgEl("title", {}, title));
    svg.appendChild(line);
  });
  // the grid points
  for (const p of answer.points) {
    const v = p[names[0]];
    const q = quantityOf(p, show);
    const x = X(v), y = names.length === 1 ? Y(q === null ? 0 : q) : Y(p[names[1]]);
    const title = names.map(n => `${n} = ${(p.exact && p.exact[n]) || p[n]}`).join(", ") +
      (p.excluded ? `: excluded (${p.excluded})` : `: ${p.count} real, ${familiesOf(p)} families${p.complete ? "" : ", completeness not proven"}`);
    let marker;
    if (p.excluded) {
      marker = svgEl("path", {d: `M${x - 5},${y - 5}l10,10M${x - 5},${y + 5}l10,-10`, class: "point excluded"});
    } else {
      marker = svgEl("circle", {cx: x, cy: y, r: names.length === 1 ? 5 : 9, class: `point${p.complete ? "" : " incomplete"}`});
    }
    marker.setAttribute("data-value", v);
    if (names.length > 1) marker.setAttribute("data-value2", p[names[1]]);
    marker.setAttribute("data-y", q === null ? "" : q);
    marker.appendChild(svgEl("title", {}, title));
    svg.appendChild(marker);
    if (q !== null) {
      svg.appendChild(svgEl("text", {x, y: names.length === 1 ? y - 9 : y + 3.5, "text-anchor": "middle",
                                     class: names.length > 1 && p.complete ? "count inside" : "count"}, q));
    }
    if (familiesOf(p) > 0) {
      const d = svgEl("path", {d: `M${x + 14},${y - 7}l7,7l-7,7l-7,-7z`, class: "family", "data-value": v, "data-families": familiesOf(p)});
      d.appendChild(svgEl("title", {}, `${familiesOf(p)} families at ${title}`));
      svg.appendChild(d);
      if (names.length === 1) {
        svg.appendChild(svgEl("text", {x: x + 24, y: y + 4, class: "family-label"}, `${familiesOf(p)} famil${familiesOf(p) === 1 ? "y" : "ies"}`));
      }
    }
  }
  return svg;
}


function showAtlas(answer, request, show, tab = activeTab) {
  const names = answer.sweep.map(s => s.name);
  state.atlas = {answer, request, show};
  $("#atlas-summary").textContent = `${answer.points.length} points, ${answer.boundaries.length} boundaries ` +
    `(${answer.unexplained_boundaries} unexplained), ${answer.computed} solved, ${answer.cached} from the store`;
  $("#atlas-origin").textContent = originText(answer);
  $("#atlas-figure").replaceChildren(atlasPlot(answer, show));
  $("#atlas-server-figure-out").replaceChildren();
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
  showResults("#atlas-section", tab);
}

// ---------------------------------------------------------------- wiring

const RESULT_SECTIONS = ["#results-section", "#precession-section", "#atlas-section"];

function showResults(selector, tab) {
  // a section shows the answer of the tab that asked for it, and only while that tab is open
  const section = $(selector);
  section.dataset.tab = tab;
  section.hidden = tab !== activeTab;
}

function tabOf(form) { return form.closest(".model-form").id.replace(/^form-/, ""); }

async function submit(form) {
  const model = form.dataset.model;
  const tab = tabOf(form);
  const button = $("button[type=submit]", form);
  button.disabled = true;
  busyTab = tab;
  const started = performance.now();
  let answered = null;
  try {
    if (model === "chain") {
      const body = chainRequest();
      const path = MODELS.chain.path;
      showRequest(path, body);
      setStatus(`solving ${path} ...`, "", tab);
      answered = await call(path, body);
      showEquilibria("chain", body, answered, tab);
    } else if (MODELS[model]) {
      const body = bodyOf(form);
      const path = MODELS[model].path;
      showRequest(path, body);
      setStatus(`solving ${path} ...`, "", tab);
      answered = await call(path, body);
      showEquilibria(model === "two-body-dimensionless" ? "two-body" : model, body, answered, tab);
    } else if (model === "precession-point") {
      const body = bodyOf(form);
      showRequest("/v1/cylindrical-precession/stability", body);
      answered = await call("/v1/cylindrical-precession/stability", body);
      showPrecessionPoint(answered);
    } else if (model === "precession-chart") {
      const body = {...bodyOf(form), format: "json"};
      showRequest("/v1/cylindrical-precession/chart", body);
      setStatus("integrating the chart ...", "", tab);
      answered = await call("/v1/cylindrical-precession/chart", body);
      showPrecessionChart(answered);
    } else if (model === "atlas") {
      const body = bodyOf(form);
      showRequest("/v1/atlas", body);
      setStatus("counting ...", "", tab);
      answered = await call("/v1/atlas", body);
      showAtlas(answered, body, $("select[name=show]", form).value, tab);
    }
    const origin = originText(answered);
    setStatus(`answered in ${((performance.now() - started) / 1000).toFixed(2)} s` + (origin ? `: ${origin}` : ""), "ok", tab);
  } catch (err) {
    setStatus(err.message, "error", tab);
  } finally {
    button.disabled = false;
    if (busyTab === tab) busyTab = null;
  }
}

async function atlasServerFigure() {
  const out = $("#atlas-server-figure-out");
  if (!state.atlas) return;
  out.textContent = "drawing...";
  try {
    out.replaceChildren(image(await call("/v1/atlas/figure", {...state.atlas.request, show: state.atlas.show})));
  } catch (err) {
    out.textContent = err.message;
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
  activeTab = name;
  $$("#tabs button").forEach(b => b.classList.toggle("active", b.dataset.tab === name));
  $$(".model-form").forEach(f => f.classList.toggle("active", f.id === `form-${name}`));
  for (const selector of RESULT_SECTIONS) {
    const section = $(selector);
    section.hidden = !section.dataset.tab || section.dataset.tab !== name;
  }
  const status = tabStatus[name] || {text: "", kind: ""};
  $("#status").textContent = status.text;
  $("#status").className = status.kind;
  $("#request-json").textContent = tabRequest[name] || "";
}

document.addEventListener("DOMContentLoaded", () => {
  $$("#tabs button").forEach(b => b.addEventListener("click", () => showTab(b.dataset.tab)));
  $$("form").forEach(form => form.addEventListener("submit", event => { event.preventDefault(); submit(form); }));
  ["#filter-verdict", "#filter-case", "#filter-feasible"].forEach(s => $(s).addEventListener("change", renderTable));
  $("#filter-margin").addEventListener("input", renderTable);
  $("#server-figure").addEventListener("click", serverFigure);
  $("#atlas-server-figure").addEventListener("click", atlasServerFigure);
  $$("#chain-presets button").forEach(b => b.addEventListener("click", () => preset(b.dataset.preset)));
  $("#chain-add").addEventListener("click", () => writeChain(addBody(readChain())));
  preset("seed000");
  wireView($("#view3d"));
  paintView();
  $("#form-atlas select[name=model]").addEventListener("change", () => atlasModelChanged($("#form-atlas")));
  document.body.dataset.ready = "1";
});
