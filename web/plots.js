// emvlio status page: the canvas plots (plain JS, loaded before app.js).
// drawXY: x-y trajectories, the estimate aligned onto the ground truth by the server (the
// evaluation's own alignment) and coloured by its APE, with a colour bar in metres.
// drawApe: APE over time. drawOverlay: several jobs' aligned estimates (compare view).
'use strict';

// Turbo-like ramp (blue -> green -> yellow -> red), t in [0, 1].
const RAMP = [[48, 18, 59], [70, 134, 251], [27, 229, 181], [164, 252, 60], [251, 185, 56], [228, 70, 10], [122, 4, 3]];
function rampColor(t) {
  const x = Math.min(1, Math.max(0, t)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(x)), f = x - i;
  const c = RAMP[i].map((v, k) => Math.round(v + f * (RAMP[i + 1][k] - v)));
  return 'rgb(' + c.join(',') + ')';
}
const SERIES = ['#3ccf7a', '#7cc4ff', '#e26bd0', '#f07a3c', '#c8c85a', '#9b8cff', '#5ad1c8', '#ff9aa2'];

function metres(v) { return v < 0.1 ? (v * 1000).toFixed(1) + ' mm' : v.toFixed(3) + ' m'; }

// Bounds and a uniform scale that fits every polyline in the canvas (minus the right margin).
function frameOf(canvas, lines, rightMargin) {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const pts of lines) for (const [x, y] of pts) {
    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  const pad = 20, w = canvas.width - rightMargin, span = Math.max(x1 - x0, y1 - y0, 1e-3);
  const s = Math.min(w - 2 * pad, canvas.height - 2 * pad) / span;
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  return { span, px: ([x, y]) => [w / 2 + (x - cx) * s, canvas.height / 2 - (y - cy) * s] };
}

function strokeLine(ctx, frame, pts, color, width) {
  if (pts.length < 2) return;
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.beginPath();
  pts.forEach((p, i) => { const [u, v] = frame.px(p); if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
  ctx.stroke();
}

// Largest pixel distance from an estimate point to the nearest ground-truth vertex (the page's
// own check that the aligned lines overlap; kept on the canvas as data-gap-px).
function largestGapPx(frame, est, gt) {
  if (!est.length || !gt.length) return null;
  const g = gt.map(frame.px);
  let worst = 0;
  for (const p of est) {
    const [u, v] = frame.px(p);
    let best = Infinity;
    for (const [a, b] of g) best = Math.min(best, (a - u) * (a - u) + (b - v) * (b - v));
    worst = Math.max(worst, Math.sqrt(best));
  }
  return worst;
}

function drawColorBar(ctx, canvas, max) {
  const x = canvas.width - 46, top = 24, h = canvas.height - 48;
  for (let i = 0; i < h; ++i) { ctx.fillStyle = rampColor(1 - i / h); ctx.fillRect(x, top + i, 10, 1); }
  ctx.fillStyle = '#9a9aa6'; ctx.font = '11px sans-serif';
  ctx.fillText(metres(max), x - 6, top - 6);
  ctx.fillText('0', x + 2, top + h + 14);
  ctx.save(); ctx.translate(x + 24, top + h / 2); ctx.rotate(-Math.PI / 2);
  ctx.fillText('APE', -10, 0); ctx.restore();
}

function drawXY(canvas, t) {
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const est = t.estimate, gt = t.ground_truth, aligned = t.aligned !== 'none';
  canvas.dataset.aligned = t.aligned;
  if (!est.length && !gt.length) return;
  const frame = frameOf(canvas, [est, gt], aligned ? 56 : 0);
  strokeLine(ctx, frame, gt, '#f0b43c', 1.5);
  const max = aligned && t.ape_max > 0 ? t.ape_max : 0;
  if (!max) strokeLine(ctx, frame, est, '#3ccf7a', 2);
  else {
    ctx.lineWidth = 2.5;
    for (let i = 1; i < est.length; ++i) {
      const e = t.ape[i];
      ctx.strokeStyle = e === null ? '#6a6a76' : rampColor(e / max);
      const [a, b] = frame.px(est[i - 1]), [c, d] = frame.px(est[i]);
      ctx.beginPath(); ctx.moveTo(a, b); ctx.lineTo(c, d); ctx.stroke();
    }
    drawColorBar(ctx, canvas, max);
  }
  const gap = aligned ? largestGapPx(frame, est, gt) : null;
  canvas.dataset.gapPx = gap === null ? '' : gap.toFixed(1);
  ctx.fillStyle = '#9a9aa6'; ctx.font = '12px sans-serif';
  ctx.fillText(frame.span.toFixed(1) + ' m across' + (aligned ? ' · aligned ' + t.aligned.toUpperCase() : ' · not aligned'),
               8, canvas.height - 8);
}

function drawApe(canvas, t) {
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const s = t.ape_over_time || [];
  canvas.dataset.points = s.length;
  ctx.fillStyle = '#9a9aa6'; ctx.font = '12px sans-serif';
  if (s.length < 2) { ctx.fillText('no ground truth to compare with', 12, canvas.height / 2); return; }
  const left = 56, bottom = canvas.height - 22, top = 12, right = canvas.width - 10;
  const tmax = Math.max(s[s.length - 1][0], 1e-3), emax = Math.max(...s.map((p) => p[1]), 1e-6);
  const X = (x) => left + (right - left) * x / tmax, Y = (y) => bottom - (bottom - top) * y / emax;
  ctx.strokeStyle = '#2e2e38'; ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(left, top); ctx.lineTo(left, bottom); ctx.lineTo(right, bottom); ctx.stroke();
  ctx.strokeStyle = '#3ccf7a'; ctx.lineWidth = 1.5; ctx.beginPath();
  s.forEach(([x, y], i) => { if (i) ctx.lineTo(X(x), Y(y)); else ctx.moveTo(X(x), Y(y)); });
  ctx.stroke();
  ctx.fillText(metres(emax), 4, top + 10);
  ctx.fillText('0', left - 12, bottom);
  ctx.fillText(tmax.toFixed(0) + ' s', right - 30, canvas.height - 6);
  if (t.ape_rmse !== null) ctx.fillText('RMSE ' + metres(t.ape_rmse), right - 110, top + 10);
}

// Several jobs' aligned estimates over the first one's ground truth; colours as SERIES.
function drawOverlay(canvas, views) {
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const lines = views.flatMap((v) => [v.estimate, v.ground_truth]).filter((l) => l.length);
  if (!lines.length) return;
  const frame = frameOf(canvas, lines, 0);
  if (views[0].ground_truth.length) strokeLine(ctx, frame, views[0].ground_truth, '#f0b43c', 1.5);
  views.forEach((v, i) => strokeLine(ctx, frame, v.estimate, SERIES[i % SERIES.length], 2));
  ctx.fillStyle = '#9a9aa6'; ctx.font = '12px sans-serif';
  ctx.fillText(frame.span.toFixed(1) + ' m across', 8, canvas.height - 8);
}
