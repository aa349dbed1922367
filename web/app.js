// emvlio status page: plain JS, no build step, no external assets.
// Jobs table (polled), submit form, and per job: live snapshot (refreshed on SSE "snapshot"
// events), x-y trajectory aligned onto the ground truth and coloured by APE, APE over time,
// stage timings, one panel per camera (its image with tracked features), downloads; several
// completed jobs side by side (compare view, CSV export). Plots are in plots.js.
// ?once=1 renders once without polling or SSE (deterministic screenshots); #job=<id> selects,
// #compare=<id>,<id> opens the compare view.
'use strict';

const once = new URLSearchParams(location.search).has('once');
const state = { jobs: [], selected: null, view: 'top', events: null, lastSnapshot: 0, rigs: {}, compare: new Set() };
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
    // style through the CSSOM: the server's Content-Security-Policy (no 'unsafe-inline')
    // ignores style attributes, which left every bar at its default width.
    if (k === 'class') e.className = v; else if (k === 'text') e.textContent = v;
    else if (k === 'style') e.style.cssText = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function inputLabel(job) {
  const [kind, value] = Object.entries(job.input)[0];
  return kind === 'scenario' ? value : kind + ': ' + value.split('/').slice(-2).join('/');
}

// A cell whose text truncates with an ellipsis; the whole text in its tooltip.
function textCell(text) { return el('td', { text, title: text }); }

function renderJobs() {
  const body = $('jobs').tBodies[0];
  body.replaceChildren();
  $('no-jobs').hidden = state.jobs.length > 0;
  for (const job of state.jobs) {
    const pct = Math.round(job.progress.fraction * 100);
    const bar = el('div', { class: 'bar', role: 'progressbar', 'aria-valuenow': pct, 'aria-valuemin': 0, 'aria-valuemax': 100 },
      el('span', { style: 'width:' + pct + '%' }));
    const pick = el('input', { type: 'checkbox', 'aria-label': 'compare ' + job.id, 'data-compare': job.id });
    pick.checked = state.compare.has(job.id);
    pick.disabled = job.state !== 'completed';
    pick.addEventListener('click', (ev) => ev.stopPropagation());
    pick.addEventListener('change', () => {
      if (pick.checked) state.compare.add(job.id); else state.compare.delete(job.id);
      updateCompareButton();
    });
    const row = el('tr', { 'data-id': job.id, class: job.id === state.selected ? 'selected' : '' },
      el('td', { class: 'pick' }, pick), textCell(job.name ? job.id + ' ' + job.name : job.id), textCell(inputLabel(job)),
      el('td', { class: 'state ' + job.state, text: job.state }), el('td', {}, bar),
      el('td', { text: job.progress.real_time_factor ? job.progress.real_time_factor.toFixed(1) + 'x' : '' }),
      textCell(job.progress.health));
    row.addEventListener('click', () => select(job.id));
    body.append(row);
  }
  const wrap = $('jobs').parentElement;
  $('jobs').dataset.fits = wrap.scrollWidth <= wrap.clientWidth ? '1' : '0';
  updateCompareButton();
}

function updateCompareButton() {
  const n = state.compare.size;
  $('compare-button').disabled = n < 2;
  $('compare-button').textContent = 'Compare' + (n ? ' ' + n : '') + ' selected';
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
    ' scans · ' + p.sensor_time_s.toFixed(1) + ' s sensor time' +
    (p.loops ? ' · ' + p.loops + (p.loops === 1 ? ' loop closed' : ' loops closed') : '') + (job.error ? ' · ' + job.error : '');
  renderTimings(p.stage_timings);
  renderCameraPanels(job);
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

// One panel per camera: the newest image with its tracked features (the server draws it),
// a badge with the frontend's verdict and reason, and the feature count. Panels are kept
// across refreshes so an image only reloads when the job has a newer snapshot.
function renderCameraPanels(job) {
  const box = $('camera-panels');
  const cams = job.progress.cameras;
  $('no-cameras').hidden = cams.length > 0;
  const ids = cams.map((c) => c.id);
  for (const fig of [...box.children]) if (!ids.includes(fig.dataset.camera) || fig.dataset.job !== job.id) fig.remove();
  for (const c of cams) {
    let fig = [...box.children].find((f) => f.dataset.camera === c.id);
    if (!fig) {
      const img = el('img', { alt: 'camera ' + c.id + ' with tracked features', width: 480, height: 300 });
      img.onload = () => { img.dataset.loaded = '1'; fig.classList.remove('empty'); };
      img.onerror = () => { fig.classList.add('empty'); };
      fig = el('figure', { class: 'camera empty', 'data-camera': c.id, 'data-job': job.id }, img,
        el('figcaption', {}, el('span', { class: 'badge' }), el('span', { class: 'camera-id', text: c.id }),
          el('span', { class: 'count' })));
      box.append(fig);
    }
    const verdict = c.status || c.health;
    const badge = fig.querySelector('.badge');
    badge.className = 'badge ' + (verdict === 'blind' ? 'failed' : verdict === 'degraded' ? 'degraded' : c.health);
    badge.textContent = verdict + (c.reason ? ': ' + c.reason : '');
    fig.querySelector('.count').textContent = c.tracked_features + ' features';
    const img = fig.querySelector('img');
    const url = withToken('/api/jobs/' + job.id + '/cameras/' + encodeURIComponent(c.id) + '.jpg?width=480&v=' + job.progress.snapshot_version);
    if (img.dataset.src !== url) { img.dataset.src = url; img.src = url; }
  }
}

async function refreshPlot(job) {
  const t = await api('/api/jobs/' + job.id + '/trajectory.json');
  drawXY($('xy'), t);
  drawApe($('ape'), t);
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

// #job=<id>&compare=<id>,<id>: the selection survives a reload.
function updateHash() {
  const parts = [];
  if (state.selected) parts.push('job=' + state.selected);
  if (!$('compare').hidden && state.compared) parts.push('compare=' + state.compared.join(','));
  history.replaceState(null, '', location.pathname + location.search + '#' + parts.join('&'));
}

function select(id) {
  state.selected = id;
  updateHash();
  renderJobs();
  listen(id);
  refreshSelected().catch((e) => { $('detail-state').textContent = String(e); });
}

async function loadJobs() {
  state.jobs = (await api('/api/jobs')).jobs;
  renderJobs();
  const compareHash = (location.hash.match(/compare=((?:j\d{8},?)+)/) || [])[1];
  if (compareHash && $('compare').hidden) {
    for (const id of compareHash.split(',').filter(Boolean)) state.compare.add(id);
    renderJobs();
    await showCompare([...state.compare]).catch((e) => { $('compare-status').textContent = String(e.message || e); });
  }
  if (!state.selected && state.jobs.length) {
    const fromHash = (location.hash.match(/job=(j\d{8})/) || [])[1];
    select(fromHash && state.jobs.some((j) => j.id === fromHash) ? fromHash : state.jobs[0].id);
  }
}

// Several completed jobs side by side: aligned estimates overlaid, the numbers in a table
// (the server's /api/compare, also as CSV).
async function showCompare(ids) {
  $('compare').hidden = false;
  state.compared = ids;
  updateHash();
  const list = ids.join(',');
  const [table, ...views] = await Promise.all([api('/api/compare?jobs=' + list),
    ...ids.map((id) => api('/api/jobs/' + id + '/trajectory.json'))]);
  drawOverlay($('compare-xy'), views);
  const fmt = (v, d) => (v === null || v === undefined ? '–' : v.toFixed(d));
  const body = $('compare-table').tBodies[0];
  body.replaceChildren(...table.jobs.map((j, i) => el('tr', { 'data-id': j.id },
    el('td', {}, el('span', { class: 'swatch', style: 'background:' + SERIES[i % SERIES.length] }), j.id),
    textCell(j.name), textCell(j.input), textCell(j.cameras),
    el('td', { class: 'num', text: fmt(j.ate_rmse_m, 4) }), el('td', { class: 'num', text: fmt(j.rpe_rmse_m, 4) }),
    el('td', { class: 'num', text: fmt(j.real_time_factor, 1) + 'x' }), el('td', { class: 'num', text: String(j.vio_resets) }))));
  $('compare-csv').href = withToken('/api/compare?jobs=' + list + '&format=csv');
  $('compare').dataset.ready = '1';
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
  $('compare-button').addEventListener('click', () => {
    showCompare([...state.compare]).catch((e) => { $('compare-status').textContent = String(e.message || e); });
  });
  $('compare-close').addEventListener('click', () => { $('compare').hidden = true; updateHash(); });
  $('cancel').addEventListener('click', async () => {
    if (state.selected) await api('/api/jobs/' + state.selected, { method: 'DELETE' }).catch(() => {});
    await loadJobs();
  });
  Promise.all([loadForm(), loadJobs()]).catch((e) => { $('submit-status').textContent = String(e.message || e); })
    .finally(() => { document.body.dataset.ready = '1'; });
  if (!once) setInterval(() => loadJobs().catch(() => {}), 2000);
}

init();
