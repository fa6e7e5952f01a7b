// LaFlector live dashboard: draws the site plan (GET api/site), then every
// state object from the WebSocket /ws (one per TRACKS update): people with
// trails, zone and line counts, sensor health, the occupancy chart
// (GET api/history, then extended live). Plain JavaScript, no libraries.
//
// For tests and benchmarks the drawn people are in the DOM (circle.person:
// data-id, cx, cy in site metres) and window.laflector.drawLog lists, per
// drawn update, its seq and the wall time [ms since the epoch] of the
// animation frame that drew it.
'use strict';

const NS = 'http://www.w3.org/2000/svg';
const TRAIL_S = 8;         // trail length [s of the run]
const TRAIL_POINTS = 6000; // points of all trails together: a crowd gets shorter trails
const LABEL_MAX = 40;      // more people than this: no id labels (a crowd would be all text)
const token = new URLSearchParams(location.search).get('token');
const withToken = (u) => (token ? u + (u.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token) : u);

const laflector = (window.laflector = {
  plan: null, state: null, drawLog: [], received: 0, drawnSeq: -1, superseded: 0,
});

const $ = (id) => document.getElementById(id);
function el(tag, attrs, parent) {
  const e = document.createElementNS(NS, tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}
function hue(i) { return (Number(i) * 137.508) % 360; }
function personColour(id) { return 'hsl(' + hue(id).toFixed(1) + ',70%,42%)'; }
function zoneColour(i) { return 'hsl(' + ((i * 67 + 200) % 360) + ',60%,45%)'; }
function stateClass(s) {
  const k = String(s || 'none').toLowerCase().replace(/[^a-z]/g, '');
  return 'st-' + (['ok', 'starting', 'stale', 'silent', 'error', 'bumped', 'ended'].includes(k) ? k : 'none');
}
function fmtS(s) {
  if (!(s > 0)) return '–';
  if (s < 60) return s.toFixed(0) + ' s';
  if (s < 3600) return (s / 60).toFixed(1) + ' min';
  return (s / 3600).toFixed(1) + ' h';
}
function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
  return td;
}

// ---- site plan ----
let bounds = null;
function grow(x, y) {
  if (!isFinite(x) || !isFinite(y)) return;
  if (!bounds) bounds = { x0: x, x1: x, y0: y, y1: y };
  bounds.x0 = Math.min(bounds.x0, x); bounds.x1 = Math.max(bounds.x1, x);
  bounds.y0 = Math.min(bounds.y0, y); bounds.y1 = Math.max(bounds.y1, y);
}
function setViewBox() {
  const b = bounds || { x0: -5, x1: 5, y0: -5, y1: 5 };
  const pad = 1.2;  // room for the labels beside sensors at the edge
  const box = [b.x0 - pad, -(b.y1 + pad), b.x1 - b.x0 + 2 * pad, b.y1 - b.y0 + 2 * pad].join(' ');
  $('plan-static').setAttribute('viewBox', box);
  $('plan').setAttribute('viewBox', box);
  fitCanvas();
}
function label(text, x, y, cls) {
  const t = el('text', { x: x, y: -y, class: cls || '' }, $('labels'));
  t.textContent = text;
  return t;
}

function drawPlan(plan) {
  laflector.plan = plan;
  $('site-name').textContent = plan.name || 'LaFlector';
  document.title = (plan.name || 'LaFlector') + ' – live';
  let d = '';
  const h = plan.walls.cell_m;
  for (const [x0, x1, y] of plan.walls.runs) {
    d += 'M' + x0 + ' ' + (y - h / 2) + 'H' + x1 + 'V' + (y + h / 2) + 'H' + x0 + 'Z';
    grow(x0, y); grow(x1, y);
  }
  $('walls').setAttribute('d', d);
  plan.zones.forEach((z, i) => {
    const c = zoneColour(i);
    el('polygon', { class: 'zone', points: z.polygon.map((p) => p.join(',')).join(' '), fill: c, stroke: c }, $('zones'));
    let lx = Infinity, ly = -Infinity;
    for (const [x, y] of z.polygon) { grow(x, y); lx = Math.min(lx, x); ly = Math.max(ly, y); }
    label(z.name, lx + 0.15, ly - 0.5, 'zl').setAttribute('fill', c);
  });
  for (const l of plan.lines) {
    const [ax, ay] = l.a, [bx, by] = l.b;
    el('line', { class: 'cline', x1: ax, y1: ay, x2: bx, y2: by }, $('lines'));
    const dx = bx - ax, dy = by - ay, n = Math.hypot(dx, dy) || 1;
    const mx = (ax + bx) / 2, my = (ay + by) / 2, lx = -dy / n, ly = dx / n;  // entry: towards the left normal
    el('line', { class: 'carrow', x1: mx - 0.4 * lx, y1: my - 0.4 * ly, x2: mx + 0.4 * lx, y2: my + 0.4 * ly }, $('lines'));
    el('circle', { cx: mx + 0.4 * lx, cy: my + 0.4 * ly, r: 0.07, fill: '#2a8a2a' }, $('lines'));
    grow(ax, ay); grow(bx, by);
    label(l.name, mx + 0.5 * lx, my + 0.5 * ly);  // the green arrow points the entry way
  }
  for (const s of plan.sensors) {
    if (s.x === null) continue;
    const r = 0.3, pts = [0, 2.5, -2.5].map((a) => [s.x + r * Math.cos(s.yaw + a), s.y + r * Math.sin(s.yaw + a)]);
    el('polygon', { points: pts.map((p) => p.join(',')).join(' '), class: 'sensor st-none', 'data-sensor': s.name }, $('sensors'));
    grow(s.x, s.y);
    label(s.name, s.x + 0.3, s.y - 0.45);
  }
  setViewBox();
}

// ---- people ----
// People are SVG circles (their positions are in the DOM); trails are drawn
// on a canvas under them: redrawing hundreds of SVG polylines every update
// costs the browser far more.
const shapes = new Map();  // id -> {dot, text, colour, trail: [[t, x, y], ...]}
let view = null;  // site metres -> canvas pixels, as the SVG's viewBox maps them

function fitCanvas() {
  const c = $('trails'), r = c.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
  c.width = Math.max(1, Math.round(r.width * dpr));
  c.height = Math.max(1, Math.round(r.height * dpr));
  const vb = $('plan').viewBox.baseVal;
  if (!vb || !vb.width) return;
  const k = Math.min(c.width / vb.width, c.height / vb.height);  // preserveAspectRatio xMidYMid meet
  view = { k: k, ox: (c.width - k * vb.width) / 2 - k * vb.x, oy: (c.height - k * vb.height) / 2 - k * vb.y };
}
window.addEventListener('resize', () => { fitCanvas(); drawTrails(); });

function drawTrails() {
  const c = $('trails'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  if (!view) return;
  const { k, ox, oy } = view;
  ctx.lineWidth = Math.max(1, 0.06 * k);
  ctx.lineJoin = 'round';
  ctx.globalAlpha = 0.55;
  for (const s of shapes.values()) {
    if (s.trail.length < 2) continue;
    ctx.strokeStyle = s.colour;
    ctx.beginPath();
    s.trail.forEach(([, x, y], i) => (i ? ctx.lineTo(ox + k * x, oy - k * y) : ctx.moveTo(ox + k * x, oy - k * y)));
    ctx.stroke();
  }
}

function drawPeople(st) {
  const t = st.utime / 1e6;
  const seen = new Set();
  const trailMax = Math.max(15, Math.min(120, Math.floor(TRAIL_POINTS / Math.max(1, st.tracks.length))));
  const labels = st.tracks.length <= LABEL_MAX;
  $('person-labels').setAttribute('class', labels ? '' : 'crowd');
  for (const tr of st.tracks) {
    seen.add(tr.id);
    let s = shapes.get(tr.id);
    if (!s) {
      const c = personColour(tr.id);
      s = {
        dot: el('circle', { class: 'person', r: 0.22, fill: c, 'data-id': tr.id }, $('persons')),
        text: el('text', {}, $('person-labels')),
        colour: c,
        trail: [],
        state: '',
      };
      s.text.textContent = tr.id;
      shapes.set(tr.id, s);
    }
    s.trail.push([t, tr.x, tr.y]);
    while (s.trail.length > trailMax || (s.trail.length > 1 && t - s.trail[0][0] > TRAIL_S)) s.trail.shift();
    s.dot.setAttribute('cx', tr.x);
    s.dot.setAttribute('cy', tr.y);
    if (s.state !== tr.state) {
      s.dot.setAttribute('class', 'person ' + tr.state);
      s.state = tr.state;
    }
    if (labels) {
      s.text.setAttribute('x', tr.x + 0.25);
      s.text.setAttribute('y', -tr.y - 0.25);
    }
  }
  for (const [id, s] of shapes) {
    if (seen.has(id)) continue;
    s.dot.remove(); s.text.remove();
    shapes.delete(id);
  }
  drawTrails();
}

// ---- tables ----
let tablesKey = '';
function drawTables(st) {
  $('people').textContent = st.people;
  const plan = laflector.plan;
  const key = JSON.stringify([st.zones, st.lines, st.sensors, st.sensor_info && Object.values(st.sensor_info).map((i) => [i.rate_hz, i.last_error]),
    Object.values(st.dwell).map((d) => [fmtS(d.now_mean_s), d.visits, fmtS(d.mean_s)])]);
  if (key === tablesKey) return;
  tablesKey = key;
  const zb = $('zone-table').tBodies[0];
  zb.textContent = '';
  for (const z of plan ? plan.zones.map((z) => z.name) : Object.keys(st.zones)) {
    const tr = zb.insertRow(), d = st.dwell[z] || {};
    cell(tr, z); cell(tr, st.zones[z], 'n'); cell(tr, fmtS(d.now_mean_s), 'n'); cell(tr, d.visits, 'n'); cell(tr, fmtS(d.mean_s), 'n');
  }
  const lb = $('line-table').tBodies[0];
  lb.textContent = '';
  for (const l of plan ? plan.lines.map((l) => l.name) : Object.keys(st.lines)) {
    const tr = lb.insertRow(), c = st.lines[l] || {};
    cell(tr, l); cell(tr, c.entries, 'n'); cell(tr, c.exits, 'n');
  }
  const sb = $('sensor-table').tBodies[0];
  sb.textContent = '';
  for (const name of Object.keys(st.sensors)) {
    const state = st.sensors[name], info = (st.sensor_info || {})[name] || {};
    const tr = sb.insertRow();
    const td = cell(tr, '');
    const dot = document.createElement('span');
    dot.className = 'dot ' + stateClass(state);
    td.appendChild(dot);
    td.appendChild(document.createTextNode(name));
    cell(tr, state);
    cell(tr, info.rate_hz > 0 ? info.rate_hz.toFixed(1) + ' Hz' : '–', 'n');
    cell(tr, info.last_error || (info.scans_dropped > 0 ? info.scans_dropped + ' dropped' : ''));
    const tri = document.querySelector('polygon.sensor[data-sensor="' + CSS.escape(name) + '"]');
    if (tri) tri.setAttribute('class', 'sensor ' + stateClass(state));
  }
}

// ---- occupancy chart ----
let history = { step_s: 10, t: [], people: [] };
function addToHistory(st) {
  if (!st.utime) return;  // the empty state before the first TRACKS
  const b = Math.floor(st.utime / 1e6 / history.step_s) * history.step_s, n = history.t.length;
  if (n && history.t[n - 1] > b + 1e-9) return loadHistory();  // a new run: start from the server's
  if (n && Math.abs(history.t[n - 1] - b) < 1e-9) history.people[n - 1] = Math.max(history.people[n - 1], st.people);
  else { history.t.push(b); history.people.push(st.people); }
}
function drawChart() {
  const n = history.t.length, W = 400, H = 140, top = 18, bottom = 6;
  const max = Math.max(1, ...history.people);
  const t0 = n ? history.t[0] : 0, t1 = n ? history.t[n - 1] : 1, span = Math.max(history.step_s, t1 - t0);
  // A step line: each bucket's most people held over its step.
  const x = (t) => ((t - t0) / (span + history.step_s) * W).toFixed(1);
  const y = (n) => (H - bottom - n / max * (H - top - bottom)).toFixed(1);
  $('chart-line').setAttribute('points', history.t.map((t, i) =>
    x(t) + ',' + y(history.people[i]) + ' ' + x(t + history.step_s) + ',' + y(history.people[i])).join(' '));
  $('chart-max').textContent = 'max ' + max + ' people';
  $('chart-span').textContent = n ? '(last ' + fmtS(span) + ')' : '';
}
function loadHistory() {
  fetch(withToken('api/history')).then((r) => r.json()).then((h) => { history = h; drawChart(); }).catch(() => {});
}

// ---- live updates ----
let pending = null, frameRequested = false;
function frame() {
  frameRequested = false;
  const st = pending;
  pending = null;
  if (!st) return;
  if (st.seq !== laflector.drawnSeq || st.utime !== (laflector.state && laflector.state.utime)) {
    drawPeople(st);
    addToHistory(st);
    drawChart();
  }
  drawTables(st);
  laflector.state = st;
  laflector.drawnSeq = st.seq;
  const drawn = performance.timeOrigin + performance.now();
  laflector.drawLog.push({ seq: st.seq, utime: st.utime, drawn_ms: drawn });
  if (laflector.drawLog.length > 20000) laflector.drawLog.splice(0, 10000);
  $('age').textContent = 'update ' + st.seq;
}
function onState(st) {
  ++laflector.received;
  if (pending) ++laflector.superseded;  // two updates within one frame: only the newer is drawn
  pending = st;
  if (!frameRequested) { frameRequested = true; requestAnimationFrame(frame); }
}
function connect() {
  const ws = new WebSocket(withToken((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws'));
  ws.onopen = () => { $('link').textContent = 'live'; $('link').className = 'link up'; };
  ws.onmessage = (ev) => onState(JSON.parse(ev.data));
  ws.onclose = () => { $('link').textContent = 'disconnected'; $('link').className = 'link down'; setTimeout(connect, 1000); };
}

fetch(withToken('api/site')).then((r) => r.json()).then((plan) => {
  drawPlan(plan);
  loadHistory();
  connect();
}).catch((e) => { $('link').textContent = 'cannot load the site: ' + e; });
