// granview's page: one panel per unit, fed by the server's Server-Sent
// Events (/api/events): "units" (the list and whether the page may
// command), and per unit "frame" (x-z slices as base64 float32), "status"
// and "state". Commands are POSTed as JSON to /api/units/<unit>/command and
// the daemon's acknowledgement is shown under the controls.
// window.granview holds the page's own measurements (frames drawn per second).
'use strict';

const granview = {
  framesReceived: 0,  // frame events received (all units)
  framesDrawn: 0,     // frames drawn into the heat maps (all units)
  fps: 0,             // frames drawn per second over the last 5 s
  readOnly: true,     // until /api/config says otherwise: no controls before we know
  units: {},          // unit -> panel
};
window.granview = granview;

const FIELDS = [
  {key: 'phi', title: 'packing fraction phi', unit: '', fixed: [0, 0.7]},
  {key: 'speed', title: 'speed |u|', unit: 'sqrt(g d)'},
  {key: 'pressure', title: 'pressure p = -tr(sigma)/3', unit: 'm g/d²'},
];
const HISTORY_SECONDS = 300;
// Cells without material (NaN) and cells of the pushed plate (y-mean solid
// fraction >= SOLID_CELL: at least half the cell inside the rigid plate),
// neither a value: neutral colours outside viridis.
const EMPTY_RGB = [40, 40, 48];
const SOLID_RGB = [150, 150, 150];
const SOLID_CELL = 0.5;

// Viridis (dark purple = low, yellow = high): 33 stops at t = k/32 of
// matplotlib's 256-entry table, rounded; linear between them, within 2 of 255
// of the full map everywhere (the browser test checks drawn pixels against it).
const VIRIDIS = [[68, 1, 84], [71, 13, 96], [72, 24, 106], [72, 35, 116], [71, 45, 123], [69, 54, 129],
  [66, 64, 134], [63, 73, 137], [59, 82, 139], [55, 90, 141], [51, 99, 141], [47, 106, 142], [44, 114, 142],
  [41, 122, 142], [38, 129, 142], [35, 137, 142], [33, 144, 140], [31, 152, 139], [31, 159, 136], [33, 166, 133],
  [40, 174, 128], [49, 181, 123], [62, 188, 116], [76, 194, 108], [93, 201, 99], [110, 206, 88], [130, 211, 76],
  [150, 216, 63], [171, 220, 50], [192, 223, 36], [213, 226, 26], [234, 229, 26], [253, 231, 37]];

function viridis(t) {
  if (!(t >= 0)) t = 0;
  if (t > 1) t = 1;
  const x = t * (VIRIDIS.length - 1), i = Math.min(Math.floor(x), VIRIDIS.length - 2), f = x - i;
  const a = VIRIDIS[i], b = VIRIDIS[i + 1];
  return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
}

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'class') e.className = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function floats(base64) {
  const text = atob(base64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

function fmt(v, digits = 3) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  if (v !== 0 && (Math.abs(v) >= 1e5 || Math.abs(v) < 1e-3)) return v.toExponential(2);
  return Number(v.toPrecision(digits)).toString();
}

function niceStep(range, target) {
  const raw = range / target, p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

// ---- heat maps ------------------------------------------------------------

const MARGIN = {left: 44, right: 74, top: 22, bottom: 34};

// Draws one heat map; returns where its cells are on the canvas (cell (i, k)
// covers x0 + i*scale .. +scale, y0 + (nz-1-k)*scale .. +scale, z up) and the
// colour range, kept per panel for tests (window.granview.units[u].maps).
function drawHeatMap(canvas, frame, field, values, solid, surface) {
  const ctx = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  const nx = frame.nx, nz = frame.nz;
  const availW = W - MARGIN.left - MARGIN.right, availH = H - MARGIN.top - MARGIN.bottom;
  const scale = Math.max(1, Math.min(availW / nx, availH / nz));
  const mapW = nx * scale, mapH = nz * scale;
  const x0 = MARGIN.left, y0 = MARGIN.top + (availH - mapH);

  let low = 0, high;
  if (field.fixed) [low, high] = field.fixed;
  else high = Number.isFinite(frame[field.key + '_max']) && frame[field.key + '_max'] > 0 ? frame[field.key + '_max'] : 1e-6;

  // One pixel per cell, z up, then scaled without smoothing.
  const image = new ImageData(nx, nz);
  for (let k = 0; k < nz; ++k)
    for (let i = 0; i < nx; ++i) {
      const v = values[k * nx + i], p = ((nz - 1 - k) * nx + i) * 4;
      const c = solid && solid[k * nx + i] >= SOLID_CELL ? SOLID_RGB
        : Number.isNaN(v) ? EMPTY_RGB : viridis((v - low) / (high - low));
      image.data[p] = c[0]; image.data[p + 1] = c[1]; image.data[p + 2] = c[2];
      image.data[p + 3] = 255;
    }
  const off = canvas._offscreen && canvas._offscreen.width === nx && canvas._offscreen.height === nz
    ? canvas._offscreen : (canvas._offscreen = Object.assign(document.createElement('canvas'), {width: nx, height: nz}));
  off.getContext('2d').putImageData(image, 0, 0);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(off, x0, y0, mapW, mapH);

  // Free surface: white line through each column's surface height.
  const xOf = (xd) => x0 + (xd - frame.origin_x) / frame.h * scale;
  const zOf = (zd) => y0 + mapH - (zd - frame.origin_z) / frame.h * scale;
  ctx.strokeStyle = '#ffffff';
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  let pen = false;
  for (let i = 0; i < nx; ++i) {
    const z = surface[i];
    if (Number.isNaN(z)) { pen = false; continue; }
    const x = xOf(frame.origin_x + (i + 0.5) * frame.h), y = zOf(z);
    if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
    pen = true;
  }
  ctx.stroke();

  // Axes in d.
  ctx.fillStyle = '#111';
  ctx.strokeStyle = '#444';
  ctx.lineWidth = 1;
  ctx.font = '11px sans-serif';
  ctx.strokeRect(x0 + 0.5, y0 + 0.5, mapW, mapH);
  const xMax = frame.origin_x + nx * frame.h, zMax = frame.origin_z + nz * frame.h;
  const xs = niceStep(xMax - frame.origin_x, 6), zs = niceStep(zMax - frame.origin_z, 5);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (let x = Math.ceil(frame.origin_x / xs) * xs; x <= xMax + 1e-9; x += xs) {
    const px = xOf(x);
    ctx.beginPath(); ctx.moveTo(px, y0 + mapH); ctx.lineTo(px, y0 + mapH + 4); ctx.stroke();
    ctx.fillText(fmt(x), px, y0 + mapH + 5);
  }
  ctx.fillText('x (d)', x0 + mapW / 2, y0 + mapH + 19);
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (let z = Math.ceil(frame.origin_z / zs) * zs; z <= zMax + 1e-9; z += zs) {
    const py = zOf(z);
    ctx.beginPath(); ctx.moveTo(x0, py); ctx.lineTo(x0 - 4, py); ctx.stroke();
    ctx.fillText(fmt(z), x0 - 6, py);
  }
  ctx.save();
  ctx.translate(11, y0 + mapH / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText('z (d)', 0, 0);
  ctx.restore();

  // Title and colour bar.
  ctx.textAlign = 'left';
  ctx.textBaseline = 'top';
  ctx.font = '12px sans-serif';
  ctx.fillText(field.title + (field.unit ? ' (' + field.unit + ')' : ''), x0, 4);
  const barX = x0 + mapW + 12, barW = 14;
  for (let p = 0; p < mapH; ++p) {
    const c = viridis(1 - p / Math.max(1, mapH - 1));
    ctx.fillStyle = `rgb(${c[0] | 0},${c[1] | 0},${c[2] | 0})`;
    ctx.fillRect(barX, y0 + p, barW, 1);
  }
  ctx.strokeRect(barX + 0.5, y0 + 0.5, barW, mapH);
  ctx.fillStyle = '#111';
  ctx.font = '11px sans-serif';
  ctx.textBaseline = 'middle';
  for (let t = 0; t <= 4; ++t) {
    const v = low + (high - low) * t / 4, py = y0 + mapH - t / 4 * mapH;
    ctx.fillText(fmt(v, 2), barX + barW + 4, py);
  }
  return {step: frame.step, nx, nz, x0, y0, scale, low, high};
}

// ---- time plot --------------------------------------------------------------

function drawTimePlot(canvas, points) {
  const ctx = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height, L = 54, R = 54, T = 20, B = 28;
  ctx.clearRect(0, 0, W, H);
  const now = Date.now() / 1000, t0 = now - HISTORY_SECONDS;
  const shown = points.filter((p) => p[0] >= t0);
  const maxOf = (i) => Math.max(1e-9, ...shown.map((p) => (Number.isFinite(p[i]) ? p[i] : 0)));
  const rateMax = maxOf(2) * 1.1, rtfMax = maxOf(3) * 1.1;
  const xOf = (t) => L + (t - t0) / HISTORY_SECONDS * (W - L - R);
  ctx.strokeStyle = '#444';
  ctx.strokeRect(L + 0.5, T + 0.5, W - L - R, H - T - B);
  ctx.font = '11px sans-serif';
  ctx.fillStyle = '#111';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (let s = 0; s <= HISTORY_SECONDS; s += 60) ctx.fillText(s === HISTORY_SECONDS ? 'now' : `-${(HISTORY_SECONDS - s) / 60} min`, xOf(t0 + s), H - B + 4);
  const series = [
    {i: 2, max: rateMax, color: '#2563eb', label: 'discharge rate (particles/tau)', side: 'left'},
    {i: 3, max: rtfMax, color: '#ea580c', label: 'real-time factor', side: 'right'},
  ];
  for (const s of series) {
    ctx.strokeStyle = s.color;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    let pen = false;
    for (const p of shown) {
      const v = p[s.i];
      if (!Number.isFinite(v)) { pen = false; continue; }
      const x = xOf(p[0]), y = H - B - v / s.max * (H - T - B);
      if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
      pen = true;
    }
    ctx.stroke();
    ctx.fillStyle = s.color;
    ctx.textBaseline = 'middle';
    ctx.textAlign = s.side === 'left' ? 'right' : 'left';
    const ax = s.side === 'left' ? L - 4 : W - R + 4;
    ctx.fillText(fmt(s.max, 2), ax, T + 4);
    ctx.fillText('0', ax, H - B);
  }
  ctx.textAlign = 'left';
  ctx.textBaseline = 'top';
  ctx.fillStyle = series[0].color;
  ctx.fillText(series[0].label, L, 4);
  ctx.fillStyle = series[1].color;
  ctx.textAlign = 'right';
  ctx.fillText(series[1].label, W - R, 4);
}

// ---- panels -----------------------------------------------------------------

function definitionList(keys) {
  const dl = el('dl');
  const cells = {};
  for (const [key, label] of keys) {
    cells[key] = el('dd', {}, '–');
    dl.append(el('dt', {}, label), cells[key]);
  }
  return {dl, cells};
}

function makeControls(panel) {
  const u = panel.unit;
  const width = el('input', {id: `${u}-width`, type: 'number', step: 'any', min: '0', value: '0', title: 'slot width in d (0 keeps the current width)'});
  const speed = el('input', {id: `${u}-push-speed`, type: 'number', step: 'any', value: '0', title: 'plate speed in sqrt(g d), + is up'});
  const button = (id, text, body) => {
    const b = el('button', {id: `${u}-${id}`, type: 'button'}, text);
    b.addEventListener('click', () => sendCommand(panel, body()));
    return b;
  };
  const ack = el('div', {id: `${u}-ack`, class: 'ack'});
  panel.ack = ack;
  return el('section', {class: 'controls', id: `${u}-controls`},
    el('h3', {}, 'Controls'),
    el('div', {class: 'row'}, 'width', width, 'd',
      button('orifice-open', 'Open orifice', () => ({kind: 'orifice_open', width: Number(width.value)})),
      button('orifice-close', 'Close orifice', () => ({kind: 'orifice_close'}))),
    el('div', {class: 'row'}, 'push speed', speed, 'sqrt(g d)',
      button('push', 'Set push speed', () => ({kind: 'push', speed: Number(speed.value)}))),
    el('div', {class: 'row'},
      button('pause', 'Pause', () => ({kind: 'pause'})),
      button('resume', 'Resume', () => ({kind: 'resume'})),
      button('reset', 'Reset', () => ({kind: 'reset'}))),
    ack);
}

function ensurePanel(unit) {
  if (granview.units[unit]) return granview.units[unit];
  const none = document.getElementById('no-units');
  if (none) none.remove();
  const panel = {unit, frame: null, maps: {}, history: [], lastStatusAt: 0, lastFrameAt: 0};
  panel.health = el('span', {class: 'badge stale', id: `${unit}-health`}, 'no data');
  panel.age = el('span', {class: 'age'});
  panel.canvases = {};
  const maps = el('div', {class: 'maps'});
  for (const f of FIELDS) {
    const c = el('canvas', {id: `${unit}-${f.key}`, width: '460', height: '260'});
    panel.canvases[f.key] = c;
    maps.append(c);
  }
  panel.status = definitionList([['health_message', 'message'], ['sim_time', 'sim time (tau)'],
    ['real_time_factor', 'real-time factor'], ['discharge_rate', 'discharge (particles/tau)'],
    ['particles', 'particles'], ['discharged', 'discharged'], ['steps', 'steps (continuum / discrete)'],
    ['frame', 'frame']]);
  panel.state = definitionList([['orifice', 'orifice'], ['push_speed', 'push speed (sqrt(g d))'],
    ['plate', 'plate'], ['paused', 'paused'], ['last_accepted', 'last accepted'], ['last_rejected', 'last rejected']]);
  for (const [k, v] of Object.entries(panel.status.cells)) v.id = `${unit}-status-${k}`;
  for (const [k, v] of Object.entries(panel.state.cells)) v.id = `${unit}-state-${k}`;
  panel.plot = el('canvas', {id: `${unit}-plot`, width: '920', height: '170'});
  const info = el('div', {class: 'info'},
    el('section', {}, el('h3', {}, 'Status'), panel.status.dl),
    el('section', {}, el('h3', {}, 'Boundary state'), panel.state.dl));
  if (!granview.readOnly) info.append(makeControls(panel));
  panel.root = el('article', {class: 'unit', id: `unit-${unit}`},
    el('h2', {}, unit, panel.health, panel.age), maps, info, el('div', {class: 'plot'}, panel.plot));
  document.getElementById('units').append(panel.root);
  granview.units[unit] = panel;
  fetch(`/api/units/${unit}/history`).then((r) => (r.ok ? r.json() : null)).then((h) => {
    if (h && Array.isArray(h.points)) { panel.history = h.points.concat(panel.history); drawTimePlot(panel.plot, panel.history); }
  }).catch(() => {});
  drawTimePlot(panel.plot, panel.history);
  return panel;
}

const drawTimes = [];

function onFrame(frame) {
  ++granview.framesReceived;
  const panel = ensurePanel(frame.unit);
  const surface = floats(frame.surface);
  const solid = frame.solid ? floats(frame.solid) : null;  // an older granview server sends none
  for (const f of FIELDS) panel.maps[f.key] = drawHeatMap(panel.canvases[f.key], frame, f, floats(frame[f.key]), solid, surface);
  panel.frame = frame;
  panel.lastFrameAt = Date.now();
  panel.status.cells.frame.textContent = `step ${frame.step}, t = ${fmt(frame.sim_time, 5)} tau, ${frame.nx} × ${frame.nz} cells of ${fmt(frame.h)} d`;
  ++granview.framesDrawn;
  const now = performance.now();
  drawTimes.push(now);
  while (drawTimes.length && drawTimes[0] < now - 5000) drawTimes.shift();
}

function onStatus(s) {
  const panel = ensurePanel(s.unit);
  panel.lastStatusAt = Date.now();
  const replay = s.health === 'replay';
  panel.health.textContent = replay ? 'replay' : s.health;
  panel.health.className = 'badge ' + (['ok', 'idle', 'paused', 'lagging', 'failed', 'replay'].includes(s.health) ? s.health : 'stale');
  const c = panel.status.cells;
  c.health_message.textContent = s.health_message || (replay ? 'recorded session (granreplay)' : '–');
  c.sim_time.textContent = fmt(s.sim_time, 6);
  c.real_time_factor.textContent = fmt(s.real_time_factor);
  c.discharge_rate.textContent = fmt(s.discharge_rate);
  c.particles.textContent = String(s.particles);
  c.discharged.textContent = String(s.discharged);
  c.steps.textContent = `${s.continuum_steps} / ${s.discrete_steps}`;
  panel.history.push([Date.now() / 1000, s.sim_time, s.discharge_rate, s.real_time_factor]);
  while (panel.history.length && panel.history[0][0] < Date.now() / 1000 - HISTORY_SECONDS) panel.history.shift();
  drawTimePlot(panel.plot, panel.history);
}

function onState(s) {
  const panel = ensurePanel(s.unit);
  const c = panel.state.cells;
  c.orifice.textContent = s.orifice_open ? `open, ${fmt(s.orifice_width)} d` : `closed (width ${fmt(s.orifice_width)} d)`;
  c.push_speed.textContent = fmt(s.push_speed);
  c.plate.textContent = s.has_plate ? `height ${fmt(s.plate_height)} d` : 'none';
  c.paused.textContent = s.paused ? 'yes' : 'no';
  c.last_accepted.textContent = s.last_accepted_seq ? `${s.last_accepted_source} seq ${s.last_accepted_seq}` : 'none';
  c.last_rejected.textContent = s.last_rejected_seq ? `${s.last_rejected_source} seq ${s.last_rejected_seq}: ${s.last_rejected_reason}` : 'none';
}

async function sendCommand(panel, body) {
  const ack = panel.ack;
  ack.className = 'ack pending';
  ack.textContent = `sending ${body.kind}…`;
  const buttons = panel.root.querySelectorAll('.controls button');
  buttons.forEach((b) => { b.disabled = true; });
  try {
    const response = await fetch(`/api/units/${panel.unit}/command`, {
      method: 'POST', headers: {'Content-Type': 'application/json'}, body: JSON.stringify(body)});
    const a = await response.json();
    if (a.error) {
      ack.className = 'ack error';
      ack.textContent = `refused (HTTP ${response.status}): ${a.error}`;
    } else {
      ack.className = 'ack ' + a.result;
      ack.textContent = a.result === 'accepted'
        ? `accepted: ${a.command} (seq ${a.seq}), applied at t = ${fmt(a.sim_time_applied, 6)} tau, ${fmt(a.round_trip_ms)} ms`
        : a.result === 'rejected' ? `rejected: ${a.command}: ${a.reason}` : `no answer: ${a.command}: ${a.reason}`;
    }
  } catch (e) {
    ack.className = 'ack error';
    ack.textContent = `request failed: ${e}`;
  } finally {
    buttons.forEach((b) => { b.disabled = false; });
  }
}

function setUnits(list) {
  for (const u of list) ensurePanel(u);
}

function tick() {
  const now = performance.now();
  while (drawTimes.length && drawTimes[0] < now - 5000) drawTimes.shift();
  const span = drawTimes.length > 1 ? Math.min(5000, now - drawTimes[0]) : 5000;
  granview.fps = drawTimes.length > 1 ? (drawTimes.length - 1) / (span / 1000) : 0;
  document.getElementById('page-stats').textContent =
    `frames drawn: ${granview.framesDrawn}, ${granview.fps.toFixed(2)} frames/s (last 5 s, all units)`;
  for (const panel of Object.values(granview.units)) {
    const age = panel.lastFrameAt ? (Date.now() - panel.lastFrameAt) / 1000 : null;
    panel.age.textContent = age === null ? 'no frame yet' : age > 3 ? `no frame for ${age.toFixed(0)} s` : '';
    if (panel.lastStatusAt && Date.now() - panel.lastStatusAt > 10000) {
      panel.health.className = 'badge stale';
      panel.health.textContent = 'no status';
    }
  }
}

async function start() {
  try {
    const config = await (await fetch('/api/config')).json();
    granview.readOnly = !!config.read_only;
    document.getElementById('mode').textContent = granview.readOnly ? 'read-only' : '';
    setUnits(config.units || []);
  } catch (e) {
    document.getElementById('connection').textContent = 'no server';
  }
  const events = new EventSource('/api/events');
  const connection = document.getElementById('connection');
  events.onopen = () => { connection.textContent = 'live'; connection.className = 'badge ok'; };
  events.onerror = () => { connection.textContent = 'reconnecting…'; connection.className = 'badge stale'; };
  const handler = (fn) => (e) => { try { fn(JSON.parse(e.data)); } catch (err) { console.error(err); } };
  events.addEventListener('units', handler((u) => setUnits(u.units || [])));
  events.addEventListener('frame', handler(onFrame));
  events.addEventListener('status', handler(onStatus));
  events.addEventListener('state', handler(onState));
  setInterval(tick, 500);
}

start();
