// The page of sloshd: records, job submission, progress, and the result (peaks, freeboard
// check, elevation chart, particle animation, downloads). Plain JavaScript, no libraries; every
// request goes to the /v1 API of this server, with the bearer token when one is set.
"use strict";

const $ = (id) => document.getElementById(id);

// ---- state

const state = {
  token: sessionStorage.getItem("slosh-token") || "",
  records: [],        // GET /v1/records
  record: null,       // the selected record's summary
  job: null,          // the job shown in sections 3 and 4 (GET /v1/jobs/{id})
  pollTimer: 0,
  result: null,       // GET /v1/jobs/{id}/result
  frames: null,       // GET /v1/jobs/{id}/frames
  frame: 0,           // index into frames.frames
  playing: false,
  lastTick: 0,
};

const kPollMs = 400;            // job status polling period
const kChartPoints = 4000;      // time samples fetched for the elevation chart, at most
const kFrameValues = 600000;    // numbers fetched for the animation, about
const kMaxFrames = 300;         // animation frames fetched, at most
const kAutoFrames = 150;        // snapshots asked for by the automatic frame interval, about

// ---- the API

class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field;
  }
}

// fetch() of an API path with the token; the parsed JSON answer, or throws ApiError.
async function api(path, options = {}) {
  const headers = new Headers(options.headers || {});
  if (state.token) headers.set("Authorization", "Bearer " + state.token);
  const response = await fetch(path, { ...options, headers });
  if (response.status === 204) return null;
  const text = await response.text();
  let body = null;
  try {
    body = text ? JSON.parse(text) : null;
  } catch (e) {
    if (response.ok) throw new ApiError(response.status, "invalid_answer", "the answer is not JSON");
  }
  if (!response.ok) {
    const error = (body && body.error) || {};
    throw new ApiError(response.status, error.code || "http_" + response.status,
                       error.message || response.statusText, error.field || null);
  }
  return body;
}

function describe(error) {
  if (!(error instanceof ApiError)) return String(error && error.message ? error.message : error);
  let text = `HTTP ${error.status} ${error.code}: ${error.message}`;
  if (error.field) text += ` (field ${error.field})`;
  if (error.status === 401) text += ". Paste the server's token under \u201cAPI token\u201d.";
  return text;
}

function showMessage(text, isError = false) {
  const box = $("message");
  box.textContent = text;
  box.className = isError ? "error" : "";
  box.hidden = !text;
}

function report(error) {
  showMessage(describe(error), true);
  if (error instanceof ApiError && error.status === 401) $("auth").open = true;
}

// ---- formatting

function fixed(value, digits) {
  return value === null || value === undefined || !Number.isFinite(value) ? "\u2013"
                                                                         : value.toFixed(digits);
}
const mm = (metres) => fixed(metres === null ? null : metres * 1000, 1);
const signedMm = (metres) => (metres > 0 ? "+" : "") + mm(metres);

function duration(seconds) {
  if (!Number.isFinite(seconds)) return "\u2013";
  if (seconds < 60) return seconds.toFixed(seconds < 10 ? 1 : 0) + " s";
  const m = Math.floor(seconds / 60), s = Math.round(seconds % 60);
  if (m < 60) return `${m} min ${s} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}

// the smallest of 1, 2, 2.5, 5 times a power of ten that is at least x
function niceCeil(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= x * (1 - 1e-9)) return m * p;
  return 10 * p;
}

function niceTicks(lo, hi, count) {
  if (!(hi > lo)) return [lo];
  const step = niceCeil((hi - lo) / count);
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return ticks;
}

// v with as many decimals as the tick step needs (0.25 needs two)
function tickLabel(v, step) {
  let digits = 0;
  while (digits < 6 && Math.abs(step * 10 ** digits - Math.round(step * 10 ** digits)) > 1e-6) {
    ++digits;
  }
  return v.toFixed(digits);
}

// the probes of a result, from the left wall to the right
const probesByX = (result) => Object.entries(result.probes).sort((a, b) => a[1].x - b[1].x);

// ---- canvas helpers

// Sizes the canvas to its CSS box at the device's pixel ratio; the 2-D context in CSS pixels.
function fitCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const width = Math.max(50, canvas.clientWidth), height = Math.max(30, canvas.clientHeight);
  if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
  }
  const g = canvas.getContext("2d");
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.clearRect(0, 0, width, height);
  return { g, width, height };
}

const kSeriesColours = ["#1f6feb", "#cf222e", "#1a7f37", "#9a6700", "#8250df", "#bf3989",
                        "#0a7d8c", "#57606a"];

// A line chart: series [{label, x: [], y: [], colour}] (null y values break the line), with
// axes, ticks and a legend. Returns the number of points drawn.
function lineChart(canvas, series, { xLabel, yLabel }) {
  const { g, width, height } = fitCanvas(canvas);
  const pad = { left: 64, right: 14, top: 12, bottom: 38 };
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const s of series) {
    const columns = s.band ? [s.y, s.band.low, s.band.high] : [s.y];
    for (const ys of columns) {
      for (let i = 0; i < s.x.length; ++i) {
        const y = ys[i];
        if (y === null || !Number.isFinite(y)) continue;
        x0 = Math.min(x0, s.x[i]); x1 = Math.max(x1, s.x[i]);
        y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
    }
  }
  if (!(x1 >= x0)) return 0;
  if (x1 === x0) x1 = x0 + 1;
  if (y1 === y0) { y0 -= 1; y1 += 1; }
  const margin = 0.06 * (y1 - y0);
  y0 -= margin; y1 += margin;
  const px = (x) => pad.left + (x - x0) / (x1 - x0) * (width - pad.left - pad.right);
  const py = (y) => height - pad.bottom - (y - y0) / (y1 - y0) * (height - pad.top - pad.bottom);

  // grid, ticks and labels
  g.font = "12px system-ui, sans-serif";
  g.fillStyle = "#667085";
  g.strokeStyle = "#e4e7ec";
  g.lineWidth = 1;
  const xt = niceTicks(x0, x1, 8), yt = niceTicks(y0, y1, 5);
  const xs = xt.length > 1 ? xt[1] - xt[0] : 1, ys = yt.length > 1 ? yt[1] - yt[0] : 1;
  g.textAlign = "center";
  g.textBaseline = "top";
  for (const v of xt) {
    g.beginPath(); g.moveTo(px(v), pad.top); g.lineTo(px(v), height - pad.bottom); g.stroke();
    g.fillText(tickLabel(v, xs), px(v), height - pad.bottom + 4);
  }
  g.textAlign = "right";
  g.textBaseline = "middle";
  for (const v of yt) {
    g.beginPath(); g.moveTo(pad.left, py(v)); g.lineTo(width - pad.right, py(v)); g.stroke();
    g.fillText(tickLabel(v, ys), pad.left - 6, py(v));
  }
  g.strokeStyle = "#98a2b3";
  g.strokeRect(pad.left, pad.top, width - pad.left - pad.right, height - pad.top - pad.bottom);
  g.textAlign = "center";
  g.textBaseline = "bottom";
  g.fillText(xLabel, (pad.left + width - pad.right) / 2, height - 2);
  g.save();
  g.translate(14, (pad.top + height - pad.bottom) / 2);
  g.rotate(-Math.PI / 2);
  g.textBaseline = "middle";
  g.fillText(yLabel, 0, 0);
  g.restore();

  // the series, clipped to the plot
  let drawn = 0;
  g.save();
  g.beginPath();
  g.rect(pad.left, pad.top, width - pad.left - pad.right, height - pad.top - pad.bottom);
  g.clip();
  // bands first (an ensemble's envelope: low to high at each time), translucent under the lines
  for (const s of series) {
    if (!s.band) continue;
    g.fillStyle = s.colour;
    g.globalAlpha = 0.18;
    g.beginPath();
    let open = false;
    const close = (from, to) => {
      for (let i = to; i >= from; --i) g.lineTo(px(s.x[i]), py(s.band.low[i]));
      g.closePath();
    };
    let start = 0;
    for (let i = 0; i <= s.x.length; ++i) {
      const ok = i < s.x.length && Number.isFinite(s.band.low[i]) && Number.isFinite(s.band.high[i]);
      if (ok && !open) { g.moveTo(px(s.x[i]), py(s.band.high[i])); open = true; start = i; }
      else if (ok) g.lineTo(px(s.x[i]), py(s.band.high[i]));
      else if (open) { close(start, i - 1); open = false; }
    }
    g.fill();
    g.globalAlpha = 1;
  }
  g.lineWidth = 1.3;
  for (const s of series) {
    g.strokeStyle = s.colour;
    g.beginPath();
    let pen = false;
    for (let i = 0; i < s.x.length; ++i) {
      const y = s.y[i];
      if (y === null || !Number.isFinite(y)) { pen = false; continue; }
      if (pen) g.lineTo(px(s.x[i]), py(y)); else g.moveTo(px(s.x[i]), py(y));
      pen = true;
      ++drawn;
    }
    g.stroke();
  }
  g.restore();

  // legend
  if (series.length > 1 || series[0].label) {
    g.textAlign = "left";
    g.textBaseline = "middle";
    let lx = pad.left + 10;
    for (const s of series) {
      g.fillStyle = s.colour;
      g.fillRect(lx, pad.top + 10, 16, 3);
      g.fillStyle = "#1d2433";
      g.fillText(s.label, lx + 20, pad.top + 11);
      lx += 30 + g.measureText(s.label).width;
    }
  }
  return drawn;
}

// ---- records

async function loadRecords(selectId) {
  const list = await api("/v1/records");
  state.records = list.records;
  const select = $("record-select");
  select.replaceChildren();
  if (!state.records.length) {
    select.append(new Option("(none stored yet)", ""));
  }
  for (const r of state.records) {
    const label = `${r.name || r.id} \u2013 ${r.npts} samples, ${fixed(r.duration, 2)} s, ` +
                  `PGA ${fixed(r.pga_g, 3)} g`;
    select.append(new Option(label, r.id));
  }
  const wanted = selectId || (state.record && state.record.id) ||
                 (state.records.length ? state.records[state.records.length - 1].id : "");
  if (wanted && state.records.some((r) => r.id === wanted)) select.value = wanted;
  await showRecord(select.value);
}

async function showRecord(id) {
  state.record = state.records.find((r) => r.id === id) || null;
  $("record-delete").disabled = !state.record;
  const meta = $("record-meta");
  meta.replaceChildren();
  const canvas = $("record-chart");
  if (!state.record) {
    fitCanvas(canvas);
    updateFrameNote();
    return;
  }
  const r = state.record;
  const items = [["name", r.name || "\u2013"], ["format", r.format.toUpperCase()],
                 ["samples", String(r.npts)], ["dt", fixed(r.dt, 4) + " s"],
                 ["duration", fixed(r.duration, 2) + " s"],
                 ["PGA", fixed(r.pga_g, 4) + " g at " + fixed(r.pga_time, 2) + " s"]];
  for (const [name, value] of items) {
    const div = document.createElement("div");
    const dt = document.createElement("dt"), dd = document.createElement("dd");
    dt.textContent = name;
    dd.textContent = value;
    dd.dataset.meta = name;
    div.append(dt, dd);
    meta.append(div);
  }
  updateFrameNote();
  const width = Math.max(200, Math.round(canvas.clientWidth * (window.devicePixelRatio || 1)));
  const samples = await api(`/v1/records/${r.id}/samples?max_points=${Math.min(20000, 2 * width)}`);
  if (!state.record || state.record.id !== r.id) return;
  lineChart(canvas, [{ label: "", x: samples.time, y: samples.accel, colour: "#1d2433" }],
            { xLabel: "t (s)", yLabel: "a_g (g)" });
}

async function uploadRecord(event) {
  event.preventDefault();
  const file = $("record-file").files[0];
  if (!file) return showMessage("Choose a record file first.", true);
  const form = new FormData();
  form.append("file", file, file.name);
  const query = new URLSearchParams();
  if ($("record-format").value) query.set("format", $("record-format").value);
  query.set("units", $("record-units").value);
  $("upload").disabled = true;
  try {
    const record = await api("/v1/records?" + query, { method: "POST", body: form });
    showMessage(`Stored ${record.name || record.id}: ${record.npts} samples, ` +
                `PGA ${fixed(record.pga_g, 4)} g.`);
    await loadRecords(record.id);
  } catch (e) {
    report(e);
  } finally {
    $("upload").disabled = false;
  }
}

async function deleteRecord() {
  if (!state.record) return;
  try {
    await api(`/v1/records/${state.record.id}`, { method: "DELETE" });
    state.record = null;
    await loadRecords();
  } catch (e) {
    report(e);
  }
}

// ---- the job document

function numberOf(id) {
  const text = $(id).value.trim();
  return text === "" ? null : Number(text);
}

// s, the simulated span the form asks for
function span() {
  const r = state.record;
  const start = numberOf("start") ?? 0;
  const end = numberOf("end") ?? (r ? r.duration : 0);
  return Math.max(0, end - start);
}

// s between animation frames: the form's, or one giving about kAutoFrames snapshots
function frameEvery() {
  const given = numberOf("frame-every");
  if (given !== null && given > 0) return given;
  const interval = numberOf("interval") || 0.01;
  const s = span();
  return s > 0 ? Math.max(interval, niceCeil(s / kAutoFrames)) : 0.05;
}

function updateFrameNote() {
  const every = frameEvery();
  const count = Math.floor(span() / every) + 1;
  $("frame-note").textContent = `${fixed(every, 3)} s: about ${count} snapshots`;
  const nx = numberOf("particles-x"), length = numberOf("tank-length"), fill = numberOf("tank-fill");
  if (nx && length && fill) {
    const ny = Math.max(1, Math.round(fill / (length / nx)));
    $("resolution-note").textContent = `dx = ${fixed(length / nx * 1000, 2)} mm, ` +
                                       `${nx} \u00d7 ${ny} = ${nx * ny} particles`;
  }
}

// The pressure gauges of the form, "wall@m, ...", as output.pressure_probes (named wall_m).
function pressureGauges() {
  const text = $("pressure-gauges").value.trim();
  if (!text) return [];
  return text.split(/[,;]\s*|\s+/).filter((t) => t).map((item) => {
    const m = /^(left|right|bottom|roof)@([0-9.eE+-]+)$/.exec(item.trim());
    if (!m || !Number.isFinite(Number(m[2]))) {
      throw new Error(`Pressure gauge "${item}": write wall@m, wall one of left, right, bottom, roof.`);
    }
    return { name: `${m[1]}_${m[2]}`, wall: m[1], at: Number(m[2]) };
  });
}

function jobDocument() {
  if (!state.record) throw new Error("Upload or pick a record first.");
  const model = $("model").value;
  const doc = {
    model,
    tank: { length: numberOf("tank-length"), height: numberOf("tank-height"),
            fill_height: numberOf("tank-fill"), breadth: numberOf("tank-breadth") },
    excitation: { record: { id: state.record.id } },
    output: { interval: numberOf("interval") || 0.01 },
  };
  const gauges = pressureGauges();
  if (gauges.length) doc.output.pressure_probes = gauges;
  for (const [id, key] of [["scale-to-pga", "scale_to_pga"], ["start", "start"], ["end", "end"]]) {
    const v = numberOf(id);
    if (v !== null) doc.excitation[key] = v;
  }
  if (model === "potential") {
    doc.output.snapshots = { every: frameEvery() };
  } else if (model !== "linear") {
    doc.numerics = { preset: $("preset").value, particles_x: numberOf("particles-x") || 60 };
    doc.output.snapshots = { every: frameEvery() };
    // members differing by 1e-6 dx in their initial positions: the spread of a chaotic flow
    const members = numberOf("ensemble-members");
    if (members !== null) doc.ensemble = { members };
  }
  return doc;
}

async function submitJob(event) {
  event.preventDefault();
  let doc;
  try {
    doc = jobDocument();
  } catch (e) {
    return showMessage(e.message, true);
  }
  $("submit").disabled = true;
  try {
    const accepted = await api("/v1/jobs", {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify(doc),
    });
    showMessage("");
    await loadJobs(accepted.id);
  } catch (e) {
    report(e);
  } finally {
    $("submit").disabled = false;
  }
}

// ---- jobs and progress

const isActive = (status) => status === "queued" || status === "running";

async function loadJobs(selectId) {
  const list = await api("/v1/jobs");
  const select = $("job-select");
  select.replaceChildren();
  if (!list.jobs.length) select.append(new Option("(none yet)", ""));
  for (const j of list.jobs.slice().reverse()) {
    const when = (j.created || "").replace("T", " ").replace(/\.\d+Z$/, " UTC");
    select.append(new Option(`${when} \u2013 ${j.status} \u2013 ${j.id.slice(0, 8)}`, j.id));
  }
  if (selectId) select.value = selectId;
  if (select.value && (!state.job || state.job.id !== select.value)) await showJob(select.value);
}

async function showJob(id) {
  clearTimeout(state.pollTimer);
  stopAnimation();
  state.job = null;
  state.result = null;
  state.frames = null;
  $("result-section").hidden = true;
  $("job-status").hidden = !id;
  if (!id) return;
  state.job = { id };
  await poll(id);
}

async function poll(id) {
  let job;
  try {
    job = await api(`/v1/jobs/${id}`);
  } catch (e) {
    report(e);
    return;
  }
  if (!state.job || state.job.id !== id) return;
  state.job = job;
  const badge = $("status-badge");
  badge.textContent = job.status;
  badge.className = "badge " + job.status;
  $("progress").value = job.progress || 0;
  const parts = [`${fixed(100 * (job.progress || 0), 1)} %`];
  if (job.sim_time !== undefined) parts.push(`t = ${fixed(job.sim_time, 2)} s`);
  if (job.steps_per_second) parts.push(`${Math.round(job.steps_per_second)} steps/s`);
  if (job.status === "running" && job.eta_seconds !== undefined) {
    parts.push("ETA " + duration(job.eta_seconds));
  }
  if (job.status === "queued") parts.push("waiting for a worker");
  $("progress-text").textContent = parts.join(" \u00b7 ");
  $("cancel").hidden = !isActive(job.status);
  $("job-reason").textContent = job.error || job.reason || "";
  if (isActive(job.status)) {
    state.pollTimer = setTimeout(() => poll(id), kPollMs);
  } else if (job.status === "succeeded" || job.status === "diverged" ||
             job.status === "out_of_range") {
    await loadResult(job);
    loadJobs(id).catch(report);
  }
}

async function cancelJob() {
  if (!state.job) return;
  try {
    await api(`/v1/jobs/${state.job.id}`, { method: "DELETE" });
  } catch (e) {
    report(e);
  }
}

// ---- the result

async function loadResult(job) {
  const effective = job.effective || {};
  const interval = (effective.output && effective.output.interval) || 0.01;
  const exc = effective.excitation || {};
  const samples = Math.max(1, ((exc.end || 0) - (exc.start || 0)) / interval);
  const every = Math.max(1, Math.ceil(samples / kChartPoints));
  let result;
  try {
    result = await api(`/v1/jobs/${job.id}/result?every=${every}`);
  } catch (e) {
    return report(e);
  }
  if (!state.job || state.job.id !== job.id) return;
  state.result = result;
  $("result-section").hidden = false;
  const diag = result.diagnostics || {};
  let summary = `${result.status}, model ${result.model}, simulated to ${fixed(result.end_time, 2)} s`;
  if (diag.wall_seconds !== undefined) summary += ` in ${duration(diag.wall_seconds)}`;
  if (result.effective && result.effective.particles) {
    summary += `, ${result.effective.particles} particles`;
  }
  if (result.model_choice) summary += `. ${result.model_choice}`;
  if (result.reason) summary += `. ${result.reason}`;
  $("result-summary").textContent = summary;
  showPeaks(result);
  showFreeboard(result);
  showLoadCheck(result);
  drawElevations();
  drawLoads();
  setDownloads(job.id);
  await loadFrames(job, result);
}

function showPeaks(result) {
  const body = $("peaks").tBodies[0];
  body.replaceChildren();
  const peaks = (result.peaks && result.peaks.probes) || {};
  for (const [name, probe] of probesByX(result)) {
    const p = peaks[name] || {};
    const row = body.insertRow();
    const cells = [[name, null], [fixed(probe.x, 3), null], [signedMm(p.max), "max"],
                   [fixed(p.t_max, 2), "t_max"], [signedMm(p.min), "min"], [fixed(p.t_min, 2), "t_min"]];
    for (const [text, key] of cells) {
      const cell = row.insertCell();
      cell.textContent = text;
      if (key) cell.dataset.peak = `${name}.${key}`;
    }
  }
  const force = (result.peaks && result.peaks.force) || {};
  const f = $("force-peak");
  f.replaceChildren("max |base shear| ");
  const value = document.createElement("strong");
  value.textContent = fixed(force.max_abs, 1);
  value.dataset.peak = "force.max_abs";
  const at = document.createElement("span");
  at.textContent = fixed(force.t, 2);
  at.dataset.peak = "force.t";
  f.append(value, " N/m per metre of breadth, at ", at, " s");
  showLoadPeaks(result);
  showQuality(result);
  showEnsemble(result);
}

// The overturning moments and the roof force beside the base shear, and the gauges' peaks.
function showLoadPeaks(result) {
  const peaks = result.peaks || {};
  const m = $("moment-peak");
  m.replaceChildren();
  const strong = (text, key) => {
    const e = document.createElement("strong");
    e.textContent = text;
    e.dataset.peak = key;
    return e;
  };
  const span = (text, key) => {
    const e = document.createElement("span");
    e.textContent = text;
    e.dataset.peak = key;
    return e;
  };
  const moment = peaks.moment || {};
  for (const [label, key] of [["EBP (walls)", "ebp"], ["IBP (walls and bottom)", "ibp"]]) {
    const p = moment[key] || {};
    m.append(`max |overturning moment| ${label} `, strong(fixed(p.max_abs, 2), `moment.${key}.max_abs`),
             " N m/m at ", span(fixed(p.t, 2), `moment.${key}.t`), " s; ");
  }
  const roof = peaks.roof_force || {};
  m.append("max roof force ", strong(fixed(roof.max, 1), "roof_force.max"), " N/m at ",
           span(fixed(roof.t, 2), "roof_force.t"), " s");
  const table = $("pressure-peaks");
  const body = table.tBodies[0];
  body.replaceChildren();
  const gauges = result.pressure_probes || {};
  const gaugePeaks = peaks.pressure_probes || {};
  table.hidden = !Object.keys(gauges).length;
  for (const [name, g] of Object.entries(gauges)) {
    const p = gaugePeaks[name] || {};
    const row = body.insertRow();
    const cells = [[name, null], [g.wall, null], [fixed(g.at, 3), null], [fixed(p.max, 1), "max"],
                   [fixed(p.t, 2), "t"]];
    for (const [text, key] of cells) {
      const cell = row.insertCell();
      cell.textContent = text;
      if (key) cell.dataset.peak = `pressure_probes.${name}.${key}`;
    }
  }
}

// The verdict on an SPH result and its checks, each with its value, limit and reason.
function showQuality(result) {
  const q = result.quality;
  $("quality").hidden = !q;
  if (!q) return;
  const verdict = $("quality-verdict");
  verdict.className = q.verdict === "ok" ? "ok" : "not-ok";
  verdict.dataset.quality = "verdict";
  verdict.textContent = q.verdict === "ok"
      ? "Quality: ok (every premise of the method holds)"
      : "Quality: suspect (the run succeeded, but see the checks marked below)";
  const list = $("quality-checks");
  list.replaceChildren();
  for (const c of q.checks || []) {
    const item = document.createElement("li");
    item.className = c.ok ? "" : "not-ok";
    item.dataset.quality = c.name;
    item.textContent = `${c.ok ? "\u2713" : "\u2717"} ${c.name}: ${Number(c.value).toPrecision(3)} ` +
        `(limit ${Number(c.limit).toPrecision(3)}) \u2013 ${c.why}`;
    list.append(item);
  }
}

// An ensemble's statistics of the peaks over its members, beside member 0's peaks above.
function showEnsemble(result) {
  const e = result.ensemble;
  const table = $("ensemble-peaks");
  const note = $("ensemble-note");
  table.hidden = !e;
  note.hidden = !e;
  if (!e) return;
  note.textContent = `Ensemble of ${e.members} members (seed ${e.seed}), ${e.succeeded} succeeded: ` +
      "the peaks above and the lines below are member 0's, the band spans the members. " +
      "Statistics of the members' peaks (p84: 84th percentile):";
  const body = table.tBodies[0];
  body.replaceChildren();
  const stats = (e.peaks && e.peaks.probes) || {};
  const add = (label, st, key, format) => {
    const row = body.insertRow();
    row.insertCell().textContent = label;
    for (const k of ["mean", "sd", "min", "max", "p84"]) {
      const cell = row.insertCell();
      cell.textContent = format(st ? st[k] : undefined, k);
      cell.dataset.ensemble = `${key}.${k}`;
    }
  };
  const inMm = (v, k) => (k === "sd" ? mm(v) : signedMm(v));
  for (const [name] of probesByX(result)) {
    const st = stats[name] || {};
    add(`${name} max (mm)`, st.max, `${name}.max`, inMm);
    add(`${name} min (mm)`, st.min, `${name}.min`, inMm);
  }
  add("max |base shear| (N/m)", e.peaks && e.peaks.force && e.peaks.force.max_abs, "force.max_abs",
      (v) => fixed(v, 1));
}

// The simulated peak at the walls beside the hand calculation of result.effective.code_check.
function showFreeboard(result) {
  const cc = (result.effective && result.effective.code_check) || null;
  const body = $("freeboard").tBodies[0];
  body.replaceChildren();
  const verdict = $("freeboard-verdict");
  verdict.replaceChildren();
  if (!cc) return;
  let simulated = -Infinity;
  const peaks = (result.peaks && result.peaks.probes) || {};
  for (const p of Object.values(peaks)) if (Number.isFinite(p.max)) simulated = Math.max(simulated, p.max);
  const rows = [
    ["freeboard (height \u2212 fill)", mm(cc.freeboard) + " mm", "freeboard"],
    ["ACI 350.3 sloshing height (L/2) S_a(T_c)/g", mm(cc.sloshing_height_aci) + " mm", "sloshing_height_aci"],
    ["first mode 4L/\u03c0\u00b2 S_a(T_1)/g", mm(cc.sloshing_height_first_mode) + " mm", "sloshing_height_first_mode"],
    ["simulated max elevation (any gauge)", Number.isFinite(simulated) ? mm(simulated) + " mm" : "\u2013", "simulated"],
    ["T_c (ACI) / T_1 (exact)", `${fixed(cc.convective_period, 3)} s / ${fixed(cc.first_mode_period, 3)} s`, null],
    ["S_a(T_c) / S_a(T_1), 0.5 % damping", `${fixed(cc.sa_convective_g, 3)} g / ${fixed(cc.sa_first_mode_g, 3)} g`, null],
  ];
  for (const [label, value, key] of rows) {
    const row = body.insertRow();
    row.insertCell().textContent = label;
    const cell = row.insertCell();
    cell.textContent = value;
    if (key) cell.dataset.check = key;
  }
  const aci = document.createElement("span");
  aci.className = cc.freeboard_ok ? "ok" : "not-ok";
  aci.dataset.check = "freeboard_ok";
  aci.textContent = cc.freeboard_ok ? "ACI height below the freeboard: OK"
                                    : "ACI height reaches the freeboard: NOT OK";
  verdict.append(aci);
  if (Number.isFinite(simulated)) {
    const sim = document.createElement("span");
    const ok = simulated < cc.freeboard;
    sim.className = ok ? "ok" : "not-ok";
    sim.textContent = ok ? "; simulated peak below the freeboard"
                         : "; simulated peak reaches the roof";
    verdict.append(sim);
  }
}

// The wall pressure at the gauges, the base shear and the overturning moments. Returns the
// points drawn in each chart.
function drawLoads() {
  const result = state.result;
  const drawn = { pressure: 0, force: 0, moment: 0 };
  if (!result) return drawn;
  const gauges = Object.entries(result.pressure_probes || {});
  $("pressure-block").hidden = !gauges.length;
  $("pressure-filter").textContent = result.pressure_filter ? `Filter: ${result.pressure_filter}.` : "";
  if (gauges.length) {
    drawn.pressure = lineChart($("pressure-chart"), gauges.map(([name, g], k) => ({
      label: `${name} (${g.wall}, ${fixed(g.at, 3)} m)`, x: result.time, y: g.pressure,
      colour: kSeriesColours[k % kSeriesColours.length],
    })), { xLabel: "t (s)", yLabel: "pressure (Pa)" });
  }
  drawn.force = lineChart($("force-chart"), [{ label: "base shear", x: result.time, y: result.force || [],
                                               colour: kSeriesColours[0] }],
                          { xLabel: "t (s)", yLabel: "N/m" });
  const moment = result.moment || {};
  drawn.moment = lineChart($("moment-chart"), [
    { label: "EBP (walls)", x: result.time, y: moment.ebp || [], colour: kSeriesColours[1] },
    { label: "IBP (walls and bottom)", x: result.time, y: moment.ibp || [], colour: kSeriesColours[2] },
  ], { xLabel: "t (s)", yLabel: "N m/m" });
  return drawn;
}

// The ACI 350.3 load figures of result.effective.code_check.loads beside the simulated peaks.
function showLoadCheck(result) {
  const loads = (result.effective && result.effective.code_check && result.effective.code_check.loads) || null;
  const body = $("load-check").tBodies[0];
  body.replaceChildren();
  $("load-clauses").textContent = loads ? loads.clauses : "";
  if (!loads) return;
  const peaks = result.peaks || {};
  const moment = peaks.moment || {};
  const gaugePeaks = peaks.pressure_probes || {};
  const rows = [
    ["base shear (N/m), SRSS of impulsive " + fixed(loads.impulsive_shear, 1) + " and convective " +
         fixed(loads.convective_shear, 1),
     fixed(loads.base_shear, 1), peaks.force && fixed(peaks.force.max_abs, 1), "base_shear"],
    ["overturning moment EBP (N m/m)", fixed(loads.moment_ebp, 2),
     moment.ebp && fixed(moment.ebp.max_abs, 2), "moment_ebp"],
    ["overturning moment IBP (N m/m)", fixed(loads.moment_ibp, 2),
     moment.ibp && fixed(moment.ibp.max_abs, 2), "moment_ibp"],
  ];
  for (const [name, g] of Object.entries(loads.pressure_probes || {})) {
    const sim = gaugePeaks[name];
    rows.push([`${name}: hydrostatic ${fixed(g.hydrostatic, 0)} + SRSS(impulsive ${fixed(g.impulsive, 0)}, ` +
                   `convective ${fixed(g.convective, 0)}, vertical ${fixed(g.vertical, 0)}) (Pa)`,
               fixed(g.hydrostatic + g.combined, 0), sim && fixed(sim.max, 0), `pressure.${name}`]);
  }
  for (const [label, aci, sim, key] of rows) {
    const row = body.insertRow();
    row.insertCell().textContent = label;
    const a = row.insertCell();
    a.textContent = aci;
    a.dataset.loads = key;
    row.insertCell().textContent = sim === undefined || sim === null ? "\u2013" : sim;
  }
}

function drawElevations() {
  const result = state.result;
  if (!result) return 0;
  const toMm = (values) => values.map((v) => (v === null ? null : v * 1000));
  const envelope = (result.ensemble && result.ensemble.envelope && result.ensemble.envelope.probes) || {};
  const series = probesByX(result).map(([name, probe], k) => ({
    label: `${name} (x = ${fixed(probe.x, 3)} m)`,
    x: result.time,
    y: toMm(probe.elevation),
    band: envelope[name] ? { low: toMm(envelope[name].low), high: toMm(envelope[name].high) } : null,
    colour: kSeriesColours[k % kSeriesColours.length],
  }));
  if (!series.length) return 0;
  return lineChart($("elevation-chart"), series, { xLabel: "t (s)", yLabel: "elevation (mm)" });
}

function setDownloads(id) {
  const links = [["download-h5", `/v1/jobs/${id}/result.h5`, `${id}.h5`],
                 ["download-csv", `/v1/jobs/${id}/result.csv`, `${id}.csv`],
                 ["download-json", `/v1/jobs/${id}/result`, `${id}.json`]];
  for (const [element, href, name] of links) {
    const a = $(element);
    a.href = href;
    a.download = name;
  }
}

// With a token the links cannot carry it: fetch the file with the header, then save the blob.
async function download(event) {
  if (!state.token) return;
  event.preventDefault();
  const a = event.currentTarget;
  try {
    const response = await fetch(a.getAttribute("href"),
                                 { headers: { Authorization: "Bearer " + state.token } });
    if (!response.ok) throw new ApiError(response.status, "http_" + response.status, response.statusText);
    const url = URL.createObjectURL(await response.blob());
    const save = document.createElement("a");
    save.href = url;
    save.download = a.download;
    document.body.append(save);
    save.click();
    save.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  } catch (e) {
    report(e);
  }
}

// ---- the animation

async function loadFrames(job, result) {
  $("frames-note").textContent = "";
  const particles = (result.effective && result.effective.particles) || 0;
  if (!result.snapshot_count || !particles) {
    state.frames = null;
    setFrameControls();
    drawFrame();
    $("frames-note").textContent = result.model === "linear" || result.model === "potential"
        ? `The ${result.model} model has no particles to animate.` : "This run has no snapshots.";
    return;
  }
  const max = Math.max(2, Math.min(kMaxFrames, Math.floor(kFrameValues / (4 * particles))));
  let frames;
  try {
    frames = await api(`/v1/jobs/${job.id}/frames?max_frames=${max}`);
  } catch (e) {
    return report(e);
  }
  if (!state.job || state.job.id !== job.id) return;
  state.frames = frames;
  state.frame = 0;
  setFrameControls();
  drawFrame();
  $("frames-note").textContent =
      `${frames.count} of ${frames.snapshot_count} snapshots, ${frames.particles} particles ` +
      `(positions to ${frames.quantum.position} m, pressure to ${frames.quantum.pressure} Pa, ` +
      `speed to ${frames.quantum.speed} m/s).`;
}

function setFrameControls() {
  const n = state.frames ? state.frames.count : 0;
  $("play").disabled = n < 2;
  $("scrub").disabled = n < 2;
  $("scrub").max = String(Math.max(0, n - 1));
  $("scrub").value = String(state.frame);
}

// colour map: a perceptually ordered ramp (viridis, five stops), f in [0, 1]
const kRamp = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
function rampColour(f) {
  const x = Math.min(1, Math.max(0, f)) * (kRamp.length - 1);
  const i = Math.min(kRamp.length - 2, Math.floor(x)), w = x - i;
  const c = kRamp[i].map((v, k) => Math.round(v + w * (kRamp[i + 1][k] - v)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

function colourRange() {
  const f = state.frames;
  const by = $("colour-by").value;
  const range = f.range[by];
  return { by, lo: range[0], hi: range[1] > range[0] ? range[1] : range[0] + 1 };
}

// Draws frame state.frame: the tank, the still level, the particles coloured by pressure or
// speed and the free-surface outline. Returns the number of particles drawn.
function drawFrame() {
  const canvas = $("particles");
  const { g, width, height } = fitCanvas(canvas);
  const f = state.frames;
  drawColourBar();
  if (!f || !f.count) {
    $("frame-time").textContent = "";
    return 0;
  }
  const frame = f.frames[state.frame];
  const tank = f.tank || { length: 1, height: 1, fill_height: 0 };
  const pad = 14;
  const scale = Math.min((width - 2 * pad) / tank.length, (height - 2 * pad) / tank.height);
  const ox = (width - scale * tank.length) / 2, oy = (height + scale * tank.height) / 2;
  const px = (x) => ox + x * scale, py = (y) => oy - y * scale;

  // tank walls and the still level
  g.strokeStyle = "#1d2433";
  g.lineWidth = 2;
  g.strokeRect(px(0), py(tank.height), scale * tank.length, scale * tank.height);
  g.setLineDash([5, 4]);
  g.strokeStyle = "#98a2b3";
  g.lineWidth = 1;
  g.beginPath();
  g.moveTo(px(0), py(tank.fill_height));
  g.lineTo(px(tank.length), py(tank.fill_height));
  g.stroke();
  g.setLineDash([]);

  // particles, each a square of about its spacing
  const { by, lo, hi } = colourRange();
  const values = frame[by];
  const n = values.length;
  const spacing = Math.sqrt(tank.length * tank.fill_height / Math.max(1, n));
  const size = Math.max(1.5, 0.9 * spacing * scale);
  for (let i = 0; i < n; ++i) {
    const x = frame.position[2 * i], y = frame.position[2 * i + 1];
    if (x === null || y === null) continue;
    g.fillStyle = rampColour((values[i] - lo) / (hi - lo));
    g.fillRect(px(x) - size / 2, py(y) - size / 2, size, size);
  }

  // the free surface
  const s = frame.surface;
  if (s.length >= 4) {
    g.strokeStyle = "#cf222e";
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(px(s[0]), py(s[1]));
    for (let k = 2; k + 1 < s.length; k += 2) g.lineTo(px(s[k]), py(s[k + 1]));
    g.stroke();
  }
  $("frame-time").textContent =
      `t = ${fixed(frame.t, 3)} s (frame ${state.frame + 1} / ${f.count})`;
  $("scrub").value = String(state.frame);
  return n;
}

function drawColourBar() {
  const canvas = $("colour-bar");
  const { g, width, height } = fitCanvas(canvas);
  if (!state.frames || !state.frames.count) return;
  const { lo, hi } = colourRange();
  for (let x = 0; x < width; ++x) {
    g.fillStyle = rampColour(x / (width - 1));
    g.fillRect(x, 0, 1, 14);
  }
  g.fillStyle = "#1d2433";
  g.font = "11px system-ui, sans-serif";
  g.textBaseline = "bottom";
  g.textAlign = "left";
  g.fillText(String(lo), 0, height);
  g.textAlign = "right";
  g.fillText(String(hi), width, height);
}

function tick(now) {
  if (!state.playing || !state.frames) return;
  const f = state.frames;
  const next = state.frame + 1 < f.count ? state.frame + 1 : 0;
  // real time: a frame stays until the simulated time between it and the next has passed
  const wait = next ? 1000 * (f.frames[next].t - f.frames[state.frame].t) : 600;
  if (now - state.lastTick >= Math.max(16, wait)) {
    state.frame = next;
    state.lastTick = now;
    drawFrame();
  }
  requestAnimationFrame(tick);
}

function togglePlay() {
  if (state.playing) return stopAnimation();
  if (!state.frames || state.frames.count < 2) return;
  state.playing = true;
  state.lastTick = performance.now();
  $("play").textContent = "Pause";
  requestAnimationFrame(tick);
}

function stopAnimation() {
  state.playing = false;
  $("play").textContent = "Play";
}

// ---- the token

function setToken(token) {
  state.token = token.trim();
  if (state.token) sessionStorage.setItem("slosh-token", state.token);
  else sessionStorage.removeItem("slosh-token");
  $("token").value = state.token;
  $("auth-state").textContent = state.token ? "(set)" : "(none)";
}

async function connect() {
  try {
    const version = await api("/v1/version");
    $("server-info").textContent = `sloshd ${version.version}, API ${version.api}`;
    showMessage("");
    await loadRecords();
    await loadJobs();
  } catch (e) {
    report(e);
  }
}

// ---- wiring

function init() {
  setToken(state.token);
  $("token-form").addEventListener("submit", (e) => {
    e.preventDefault();
    setToken($("token").value);
    connect();
  });
  $("token-forget").addEventListener("click", () => setToken(""));
  $("upload-form").addEventListener("submit", uploadRecord);
  $("record-select").addEventListener("change", (e) => showRecord(e.target.value).catch(report));
  $("record-delete").addEventListener("click", deleteRecord);
  $("job-form").addEventListener("submit", submitJob);
  $("job-form").addEventListener("input", updateFrameNote);
  // each preset's own resolution (api/src/job.cpp), which the field then overrides
  $("preset").addEventListener("change", (e) => {
    $("particles-x").value = { paper: 60, fast: 30, accurate: 80 }[e.target.value];
    updateFrameNote();
  });
  $("job-select").addEventListener("change", (e) => showJob(e.target.value).catch(report));
  $("jobs-refresh").addEventListener("click", () => loadJobs().catch(report));
  $("cancel").addEventListener("click", cancelJob);
  $("play").addEventListener("click", togglePlay);
  $("scrub").addEventListener("input", (e) => {
    stopAnimation();
    state.frame = Number(e.target.value);
    drawFrame();
  });
  $("colour-by").addEventListener("change", drawFrame);
  for (const id of ["download-h5", "download-csv", "download-json"]) {
    $(id).addEventListener("click", download);
  }
  let resizeTimer = 0;
  window.addEventListener("resize", () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      drawElevations();
      drawLoads();
      drawFrame();
      if (state.record) showRecord(state.record.id).catch(report);
    }, 150);
  });
  updateFrameNote();
  connect();
}

// hooks for tests and the console: what is drawn and what was fetched
window.slosh = { state, drawFrame, drawElevations, drawLoads };

init();
