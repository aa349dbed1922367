// emvlio status page: plain JS, no build step, no external assets.
// Jobs table (polled), submit form, and per job: live snapshot (refreshed on SSE "snapshot"
// events), x-y trajectory with ground truth, stage timings, camera lights, downloads.
// ?once=1 renders once without polling or SSE (deterministic screenshots); #job=<id> selects.
'use strict';

const once = new URLSearchParams(location.search).has('once');
const state = { jobs: [], selected: null, view: 'top', events: null, lastSnapshot: 0, rigs: {} };
const $ = (id) => document.getElementById(id);

function token() { return localStorage.getItem('emvlio_token') || ''; }
function withToken(url) {
  const t = token();
  return t ? url + (url.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(t) : url;
}

async function api(path, options = {}) {
  const headers = Object.assign({}, options.headers || {});
  if (token()) headers.Authorization = 'Bearer ' + token();
  const res = await fetch(path, Object.assign({}, options, { headers }));
  if (res.status === 401) { $('token-form').hidden = false; throw new Error('token required'); }
  const text = await res.text();
  const body = text && res.headers.get('Content-Type') === 'application/json' ? JSON.parse(text) : text;
  if (!res.ok) throw new Error(body && body.error ? body.error.field + ': ' + body.error.message : res.status);
  return body;
}

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v; else if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function inputLabel(job) {
  const [kind, value] = Object.entries(job.input)[0];
  return kind === 'scenario' ? value : kind + ': ' + value.split('/').slice(-2).join('/');
}

function renderJobs() {
  const body = $('jobs').tBodies[0];
  body.replaceChildren();
  $('no-jobs').hidden = state.jobs.length > 0;
  for (const job of state.jobs) {
    const pct = Math.round(job.progress.fraction * 100);
    const bar = el('div', { class: 'bar', role: 'progressbar', 'aria-valuenow': pct, 'aria-valuemin': 0, 'aria-valuemax': 100 },
      el('span', { style: 'width:' + pct + '%' }));
    const row = el('tr', { 'data-id': job.id, class: job.id === state.selected ? 'selected' : '' },
      el('td', { text: job.name ? job.id + ' ' + job.name : job.id }), el('td', { text: inputLabel(job) }),
      el('td', { class: 'state ' + job.state, text: job.state }), el('td', {}, bar),
      el('td', { text: job.progress.real_time_factor ? job.progress.real_time_factor.toFixed(1) + 'x' : '' }),
      el('td', { text: job.progress.health }));
    row.addEventListener('click', () => select(job.id));
    body.append(row);
  }
}

function drawXY(canvas, est, gt) {
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const all = est.concat(gt);
  if (!all.length) return;
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of all) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
  const pad = 20, span = Math.max(x1 - x0, y1 - y0, 1e-3);
  const s = Math.min(canvas.width - 2 * pad, canvas.height - 2 * pad) / span;
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const px = ([x, y]) => [canvas.width / 2 + (x - cx) * s, canvas.height / 2 - (y - cy) * s];
  const line = (pts, color, width) => {
    if (!pts.length) return;
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.beginPath();
    pts.forEach((p, i) => { const [u, v] = px(p); if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
    ctx.stroke();
  };
  line(gt, '#f0b43c', 1.5);
  line(est, '#3ccf7a', 2);
  ctx.fillStyle = '#9a9aa6'; ctx.font = '12px sans-serif';
  ctx.fillText(span.toFixed(1) + ' m across', 8, canvas.height - 8);
}

function renderTimings(timings) {
  const box = $('timings');
  box.replaceChildren();
  const entries = Object.entries(timings);
  const max = Math.max(1e-6, ...entries.map(([, t]) => t.p95_ms));
  for (const [name, t] of entries) {
    const track = el('div', { class: 'track' }, el('span', { class: 'median', style: 'width:' + (100 * t.median_ms / max) + '%' }),
      el('span', { class: 'p95', style: 'left:' + (100 * t.p95_ms / max) + '%' }));
    box.append(el('div', { class: 'timing' }, el('span', { text: name }), track,
      el('span', { text: t.median_ms.toFixed(1) + ' / ' + t.p95_ms.toFixed(1) })));
  }
  if (!entries.length) box.append(el('p', { class: 'muted', text: 'no timings yet' }));
}

// The VIO's state next to the camera lights: tracking/starting/off, its starts and resets.
function renderVio(v) {
  const box = $('vio-state');
  box.dataset.state = v ? v.state : 'off';
  if (!v || v.state === 'off') { box.textContent = 'VIO off'; return; }
  const starts = v.initializations + ' start' + (v.initializations === 1 ? '' : 's') +
    (v.sfm_initializations ? ' (' + v.sfm_initializations + ' from its own SfM)' : '');
  box.textContent = 'VIO ' + v.state + (v.state === 'tracking' ? ' · ' + v.features + ' features' : '') + ' · ' +
    starts + ' · ' + v.resets + ' reset' + (v.resets === 1 ? '' : 's') +
    (v.last_failure ? ' · last: ' + v.last_failure : '');
}

function renderDetail(job) {
  $('detail').hidden = false;
  $('detail-title').textContent = job.id + (job.name ? ' · ' + job.name : '') + ' · ' + inputLabel(job);
  const p = job.progress;
  $('detail-state').textContent = job.state + ' · ' + Math.round(p.fraction * 100) + '% · ' + p.scans_processed +
    ' scans · ' + p.sensor_time_s.toFixed(1) + ' s sensor time' + (job.error ? ' · ' + job.error : '');
  renderTimings(p.stage_timings);
  const lights = $('camera-lights');
  lights.replaceChildren();
  for (const c of p.cameras) {
    const verdict = (c.status || c.health) + (c.reason ? ': ' + c.reason : '');
    lights.append(el('li', {}, el('span', { class: 'light ' + c.health, title: verdict }), c.id + ' ' + c.tracked_features));
  }
  if (!p.cameras.length) lights.append(el('li', { class: 'muted', text: 'no cameras' }));
  renderVio(p.vio);
  const dl = $('downloads');
  dl.replaceChildren();
  for (const a of job.artifacts) dl.append(el('li', {}, el('a', { href: withToken(a.url), download: '', text: a.name })));
  if (!job.artifacts.length) dl.append(el('li', { class: 'muted', text: 'available when the job completes' }));
  $('cancel').hidden = !(job.state === 'queued' || job.state === 'running');
}

function refreshSnapshot(job) {
  if (!job.progress.snapshot_version) return;
  const img = $('snapshot');
  const url = withToken('/api/jobs/' + job.id + '/snapshot.png?view=' + state.view + '&width=960&height=540&v=' + job.progress.snapshot_version);
  if (img.dataset.src === url) return;
  img.dataset.src = url;
  img.onload = () => { img.dataset.loaded = '1'; };
  img.src = url;
}

async function refreshPlot(job) {
  const t = await api('/api/jobs/' + job.id + '/trajectory.json');
  drawXY($('xy'), t.estimate, t.ground_truth);
}

async function refreshSelected() {
  if (!state.selected) return;
  const job = await api('/api/jobs/' + state.selected);
  renderDetail(job);
  refreshSnapshot(job);
  await refreshPlot(job);
}

function listen(id) {
  if (state.events) state.events.close();
  state.events = null;
  if (once) return;
  const es = new EventSource(withToken('/api/jobs/' + id + '/events'));
  // Snapshots come often: refresh at most once a second.
  es.addEventListener('snapshot', () => {
    const now = Date.now();
    if (now - state.lastSnapshot < 1000) return;
    state.lastSnapshot = now;
    refreshSelected().catch(() => {});
  });
  es.addEventListener('state', () => { refreshSelected().catch(() => {}); loadJobs().catch(() => {}); });
  state.events = es;
}

function select(id) {
  state.selected = id;
  history.replaceState(null, '', location.pathname + location.search + '#job=' + id);
  renderJobs();
  listen(id);
  refreshSelected().catch((e) => { $('detail-state').textContent = String(e); });
}

async function loadJobs() {
  state.jobs = (await api('/api/jobs')).jobs;
  renderJobs();
  if (!state.selected && state.jobs.length) {
    const fromHash = (location.hash.match(/job=(j\d{8})/) || [])[1];
    select(fromHash && state.jobs.some((j) => j.id === fromHash) ? fromHash : state.jobs[0].id);
  }
}

function renderCameras() {
  const box = $('cameras');
  box.replaceChildren(el('legend', { text: 'Cameras' }));
  for (const id of state.rigs[$('rig').value] || [])
    box.append(el('label', {}, el('input', { type: 'checkbox', value: id, checked: '' }), id));
  if (!(state.rigs[$('rig').value] || []).length) box.append(el('span', { class: 'muted', text: 'none in this rig' }));
}

async function loadForm() {
  const s = await api('/api/scenarios');
  $('scenario').replaceChildren(...s.scenarios.map((n) => el('option', { value: n, text: n })));
  state.rigs = s.rigs;
  $('rig').replaceChildren(...Object.keys(s.rigs).map((n) => el('option', { value: n, text: n })));
  if (s.rigs.sim_default) $('rig').value = 'sim_default';
  renderCameras();
  const v = await api('/api/version');
  $('version').textContent = 'v' + v.version;
}

async function submitJob(ev) {
  ev.preventDefault();
  const boxes = [...$('cameras').querySelectorAll('input[type=checkbox]')];
  const chosen = boxes.filter((b) => b.checked).map((b) => b.value);
  const body = { input: { scenario: $('scenario').value }, rig: $('rig').value,
                 cameras: chosen.length === boxes.length ? 'all' : (chosen.length ? chosen : 'none') };
  if ($('name').value) body.name = $('name').value;
  try {
    const job = await api('/api/jobs', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    $('submit-status').textContent = 'submitted ' + job.id;
    await loadJobs();
    select(job.id);
  } catch (e) { $('submit-status').textContent = String(e.message || e); }
}

function init() {
  $('submit-form').addEventListener('submit', submitJob);
  $('rig').addEventListener('change', renderCameras);
  $('token-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    localStorage.setItem('emvlio_token', $('token').value);
    location.reload();
  });
  document.querySelectorAll('.views button').forEach((b) => b.addEventListener('click', () => {
    document.querySelectorAll('.views button').forEach((x) => x.classList.toggle('active', x === b));
    state.view = b.dataset.view;
    refreshSelected().catch(() => {});
  }));
  $('cancel').addEventListener('click', async () => {
    if (state.selected) await api('/api/jobs/' + state.selected, { method: 'DELETE' }).catch(() => {});
    await loadJobs();
  });
  Promise.all([loadForm(), loadJobs()]).catch((e) => { $('submit-status').textContent = String(e.message || e); })
    .finally(() => { document.body.dataset.ready = '1'; });
  if (!once) setInterval(() => loadJobs().catch(() => {}), 2000);
}

init();
