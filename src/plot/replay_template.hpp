#pragma once
// The page of replay.html. "@@FLEETFORM_DATA@@" is replaced by the run's JSON and
// "@@FLEETFORM_TITLE@@" by its name. No external URL: the page works offline from file://.
//
// Test hooks: window.fleetformReplay = {ready, frames, frame, draws, errors, setFrame(k), play(),
// pause(), robotPixels()}; document.title ends with "[ready]" after the first draw. With the URL
// hash "#selftest" the page plays the whole run fast, then writes a JSON report into
// <pre id="ff-selftest"> and sets the title to "fleetform-selftest:done"; "#frame=last" or
// "#frame=N" shows one frame, paused.
//
// "@@FF_EVENTS_...@@" markers are hooks for faults and the radio: replay.cpp fills them with the
// pieces of kReplayEvents for a run with events.csv or messages.csv and with nothing otherwise,
// so the page of a run without them stays byte for byte what it was.
namespace fleetform::plot::detail {

inline constexpr const char* kReplayTemplate = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>fleetform replay: @@FLEETFORM_TITLE@@</title>
<style>
html,body{margin:0;height:100%;font:13px/1.35 system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;color:#222;background:#f4f4f4}
#app{display:flex;height:100%}
#view{flex:1;position:relative;min-width:200px;background:#fff}
#cv{position:absolute;left:0;top:0;width:100%;height:100%;cursor:grab}
#side{width:300px;overflow:auto;padding:10px 12px;box-sizing:border-box;border-left:1px solid #ccc;background:#fafafa}
h1{font-size:15px;margin:0 0 8px}
.row{display:flex;gap:6px;align-items:center;margin:6px 0;flex-wrap:wrap}
button{min-width:64px;padding:3px 8px}
input[type=range]{width:100%}
table{border-collapse:collapse;width:100%;font-variant-numeric:tabular-nums}
table{table-layout:fixed}
td{padding:1px 4px;border-bottom:1px solid #eee;vertical-align:top;overflow-wrap:anywhere}
td:first-child{width:62%}
td:last-child{text-align:right}
th{text-align:left;padding:1px 4px;border-bottom:1px solid #ccc;font-weight:600}
h2{font-size:13px;margin:10px 0 2px;color:#444}
#ff-faults td:first-child{width:auto}
#ff-faults td,#ff-faults th{text-align:left}
#ff-errors{color:#b00;white-space:pre-wrap}
#ff-selftest{display:none}
@media (max-width:700px){#app{flex-direction:column}#side{width:100%;height:45%}}
</style></head><body>
<div id="app">
<div id="view"><canvas id="cv"></canvas></div>
<div id="side">
<h1 id="ff-name"></h1>
<div class="row"><button id="play">Play</button>
<label>speed <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>5</option><option>10</option><option>50</option></select></label>
<label><input type="checkbox" id="loop"> loop</label></div>
<input type="range" id="slider" min="0" max="0" value="0">
<div class="row"><b id="time">t = 0 s</b><span id="fr"></span></div>
<div class="row"><label><input type="checkbox" id="trails" checked> trails</label>
<select id="traillen"><option value="40">short</option><option value="150" selected>medium</option><option value="1e9">full</option></select>
<label><input type="checkbox" id="poly" checked> formation</label>
<label><input type="checkbox" id="sense"> sensing ranges</label>
<label><input type="checkbox" id="slamck" checked> SLAM</label>
<label id="learnedl" style="display:none"><input type="checkbox" id="learnedck" checked> learned map</label>
<label id="beamsl" style="display:none">beams <select id="beams"><option value="">none</option></select></label></div>
<div class="row" style="color:#666">wheel: zoom, drag: pan, double-click: reset</div>
<h1>Now</h1><table id="now"></table>
<h1>Run metrics</h1><div id="metrics">
@@FLEETFORM_METRICS@@</div>
<div id="ff-errors"></div>
<pre id="ff-selftest"></pre>
</div></div>
<script type="application/json" id="ff-data">@@FLEETFORM_DATA@@</script>
<script>
"use strict";
(function(){
const FF = window.fleetformReplay = {ready:false, frames:0, frame:0, draws:0, errors:[], playing:false};
function report(msg){ FF.errors.push(String(msg)); const e=document.getElementById('ff-errors'); if(e) e.textContent=FF.errors.join('\n'); }
window.addEventListener('error', ev => report((ev.message||'error')+' (line '+(ev.lineno||'?')+')'));
window.addEventListener('unhandledrejection', ev => report('unhandled rejection: '+ev.reason));
const cerr = console.error.bind(console);
console.error = function(){ report(Array.from(arguments).join(' ')); cerr.apply(null, arguments); };

const D = JSON.parse(document.getElementById('ff-data').textContent);
// Positions in the data's rows by column name (C.formation.in_formation, ...), and the words of
// events.csv and fleet.csv (KIND.stop, ROLE.leader): all from the run-folder schema in D.
const C = {};
for (const k of Object.keys(D.columns)) { C[k] = {}; D.columns[k].forEach((n, i) => { C[k][n] = i; }); }
const KIND = Object.fromEntries(D.kinds.map(k => [k, k])), ROLE = Object.fromEntries(D.roles.map(r => [r, r]));
const NF = D.t.length, NR = D.robots.length;
FF.frames = NF; FF.robots = NR;
// Poses: delta-encoded integers of mm / mrad per robot.
const X = new Float64Array(NF*NR), Y = new Float64Array(NF*NR), TH = new Float64Array(NF*NR);
for (let i = 0; i < NR; i++) {
  const p = D.pose[i]; let ax = 0, ay = 0, at = 0;
  for (let f = 0; f < NF; f++) { ax += p.x[f]; ay += p.y[f]; at += p.th[f];
    X[f*NR+i] = ax/1000; Y[f*NR+i] = ay/1000; TH[f*NR+i] = at/1000; }
}
// Formation groups: followers and the leader of each group.
const groups = new Map();
D.robots.forEach((r, i) => { if (r.group < 0) return;
  if (!groups.has(r.group)) groups.set(r.group, {leader:-1, followers:[]});
  const g = groups.get(r.group);
  if (r.role === ROLE.leader || r.role === ROLE.virtual_leader) g.leader = i; else g.followers.push(i); });
const many = NR > 20;
const colors = D.robots.map(r => r.color);
const rgb = colors.map(c => [parseInt(c.substr(1,2),16), parseInt(c.substr(3,2),16), parseInt(c.substr(5,2),16)]);
@@FF_EVENTS_SETUP@@
const $ = id => document.getElementById(id);
const cv = $('cv'), ctx = cv.getContext('2d');
$('ff-name').textContent = 'fleetform replay: ' + D.name;
const slider = $('slider'); slider.max = String(Math.max(NF-1, 0));

// View: world window fitted with equal aspect, then user zoom/pan.
let zoom = 1, panX = 0, panY = 0, scale = 1, ox = 0, oy = 0, dpr = 1;
function layout(){
  const v = $('view'); dpr = window.devicePixelRatio || 1;
  cv.width = Math.max(1, Math.round(v.clientWidth*dpr)); cv.height = Math.max(1, Math.round(v.clientHeight*dpr));
  const w = D.window, W = cv.width, H = cv.height;
  scale = Math.min(W/(w[1]-w[0]), H/(w[3]-w[2])) * zoom;
  ox = W/2 - scale*(w[0]+w[1])/2 + panX*dpr; oy = H/2 + scale*(w[2]+w[3])/2 + panY*dpr;
}
const sx = x => ox + scale*x, sy = y => oy - scale*y;

let frame = 0, simT = NF ? D.t[0] : 0, speed = 1, lastNow = null;
const opt = {trails:true, trailLen:150, poly:true, sense:false, slam:true, learned:true, beams:''};

function niceStep(span){ const raw = span/8, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw/p; return (m < 2 ? 2 : m < 5 ? 5 : 10)*p; }
function drawGrid(){
  const x0 = (0-ox)/scale, x1 = (cv.width-ox)/scale, y1 = (oy-0)/scale, y0 = (oy-cv.height)/scale;
  let st = niceStep(Math.max(x1-x0, y1-y0)); if (!(st > 0)) return;
  ctx.strokeStyle = '#ececec'; ctx.lineWidth = 1; ctx.beginPath();
  for (let x = Math.ceil(x0/st)*st; x <= x1; x += st) { ctx.moveTo(sx(x), 0); ctx.lineTo(sx(x), cv.height); }
  for (let y = Math.ceil(y0/st)*st; y <= y1; y += st) { ctx.moveTo(0, sy(y)); ctx.lineTo(cv.width, sy(y)); }
  ctx.stroke();
  ctx.fillStyle = '#888'; ctx.font = (11*dpr)+'px sans-serif';
  for (let x = Math.ceil(x0/st)*st; x <= x1; x += st) ctx.fillText(+x.toFixed(3)+' m', sx(x)+2*dpr, cv.height-4*dpr);
  for (let y = Math.ceil(y0/st)*st; y <= y1; y += st) ctx.fillText(+y.toFixed(3)+' m', 2*dpr, sy(y)-2*dpr);
}
function ellipse(x, y, a, b, ang){ if (a == null || b == null) return; ctx.beginPath();
  ctx.ellipse(sx(x), sy(y), Math.max(a*scale, 0.5), Math.max(b*scale, 0.5), -(ang||0), 0, 2*Math.PI); ctx.stroke(); }
function cross(x, y, h, diag){ const X0 = sx(x), Y0 = sy(y); ctx.beginPath();
  if (diag) { ctx.moveTo(X0-h, Y0-h); ctx.lineTo(X0+h, Y0+h); ctx.moveTo(X0-h, Y0+h); ctx.lineTo(X0+h, Y0-h); }
  else { ctx.moveTo(X0-h, Y0); ctx.lineTo(X0+h, Y0); ctx.moveTo(X0, Y0-h); ctx.lineTo(X0, Y0+h); }
  ctx.stroke(); }
function ctrl(f, i){ const k = f*NR+i, d = D.robots[i].d; return [X[k] + d*Math.cos(TH[k]), Y[k] + d*Math.sin(TH[k])]; }

// The learned map as it was at frame f: the last snapshot at or before its time (the first before
// any), the map at the end on the last frame or without snapshots.
function learnedAt(f){ const H = D.learned.history;
  if (!H || !H.t.length || !NF || f >= NF-1) return D.learned;
  const t = D.t[f]; let j = 0;
  for (let lo = 0, hi = H.t.length-1; lo <= hi;) { const m = (lo+hi) >> 1; if (H.t[m] <= t + 1e-9) { j = m; lo = m+1; } else hi = m-1; }
  return {unknown: H.unknown[j], occupied: H.occupied[j]}; }
function draw(){
  layout();
  const f = frame;
@@FF_EVENTS_REGROUP@@  ctx.setTransform(1,0,0,1,0,0); ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, cv.width, cv.height);
  drawGrid();
  const cells = (M, runs, color) => { const c = Math.cos(M.origin[2]), s = Math.sin(M.origin[2]), q = M.res;
    ctx.save(); ctx.setTransform(scale*c, -scale*s, -scale*s, -scale*c, sx(M.origin[0]), sy(M.origin[1]));
    ctx.fillStyle = color; for (const r of runs) ctx.fillRect(r[1]*q, r[0]*q, (r[2]-r[1])*q, q); ctx.restore(); };
  const LM = D.learned && opt.learned ? learnedAt(f) : null;
  if (LM) cells(D.learned, LM.unknown, '#e2e2e2');
  for (const o of D.obstacles) { ctx.beginPath(); ctx.arc(sx(o[0]), sy(o[1]), o[2]*scale, 0, 2*Math.PI);
    ctx.fillStyle = '#bebebe'; ctx.fill(); ctx.strokeStyle = '#6e6e6e'; ctx.lineWidth = dpr; ctx.stroke(); }
  for (const o of (D.shapes || [])) { ctx.beginPath(); o.p.forEach((q, k) => k ? ctx.lineTo(sx(q[0]), sy(q[1])) : ctx.moveTo(sx(q[0]), sy(q[1])));
    if (o.w > 0) { ctx.lineCap = 'round'; ctx.lineJoin = 'round'; ctx.strokeStyle = '#bebebe'; ctx.lineWidth = o.w*scale; ctx.stroke(); ctx.lineCap = 'butt'; ctx.lineJoin = 'miter'; }
    else { ctx.closePath(); ctx.fillStyle = '#bebebe'; ctx.fill(); ctx.strokeStyle = '#6e6e6e'; ctx.lineWidth = dpr; ctx.stroke(); } }
  if (D.map) { const M = D.map, c = Math.cos(M.origin[2]), s = Math.sin(M.origin[2]), q = M.res;
    ctx.save(); ctx.setTransform(scale*c, -scale*s, -scale*s, -scale*c, sx(M.origin[0]), sy(M.origin[1]));
    ctx.fillStyle = '#6e6e6e'; for (const r of M.runs) ctx.fillRect(r[1]*q, r[0]*q, (r[2]-r[1])*q, q); ctx.restore(); }
  if (LM) { cells(D.learned, LM.occupied, '#606060');
    ctx.strokeStyle = '#1f77b4'; ctx.lineWidth = 1.5*dpr; ctx.setLineDash([6*dpr, 4*dpr]); ctx.beginPath();
    (D.learned.path || []).forEach((q, k) => k ? ctx.lineTo(sx(q[0]), sy(q[1])) : ctx.moveTo(sx(q[0]), sy(q[1])));
    ctx.stroke(); ctx.setLineDash([]); }
  ctx.strokeStyle = '#282828'; ctx.lineWidth = 1.5*dpr;
  for (const l of D.landmarks_true) cross(l[0], l[1], 5*dpr, false);
  if (opt.slam) { ctx.strokeStyle = '#c80078'; ctx.lineWidth = dpr;
    const L = C.landmarks_est;
    for (const l of D.landmarks_est) { const x = l[L.x_est], y = l[L.y_est]; cross(x, y, 4*dpr, true);
      ellipse(x, y, l[L.ellipse_a_m], l[L.ellipse_b_m], l[L.ellipse_angle_rad]); } }
  if (NF === 0) return;
  if (opt.sense && D.sensing_range) { ctx.strokeStyle = 'rgba(0,0,0,0.15)'; ctx.lineWidth = dpr;
    for (let i = 0; i < NR; i++) { const p = ctrl(f, i); ctx.beginPath(); ctx.arc(sx(p[0]), sy(p[1]), D.sensing_range*scale, 0, 2*Math.PI); ctx.stroke(); } }
  if (opt.trails) {
    const f0 = Math.max(0, f - opt.trailLen); ctx.lineWidth = (many ? 1 : 1.6)*dpr; ctx.lineJoin = 'round';
    for (let i = 0; i < NR; i++) { ctx.strokeStyle = colors[i]; ctx.beginPath();@@FF_EVENTS_TRAIL@@
      for (let g = f0; g <= f; g++) { const k = g*NR+i; if (g === f0) ctx.moveTo(sx(X[k]), sy(Y[k])); else ctx.lineTo(sx(X[k]), sy(Y[k])); }
      ctx.stroke(); }
  }
  if (opt.poly) { ctx.strokeStyle = '#464646'; ctx.lineWidth = 1.3*dpr; ctx.setLineDash([6*dpr, 4*dpr]);
    for (const g of groups.values()) { if (g.followers.length < 2) continue;
      let c; if (g.leader >= 0) c = ctrl(f, g.leader); else { c = [0,0]; for (const i of g.followers) { const p = ctrl(f, i); c[0] += p[0]/g.followers.length; c[1] += p[1]/g.followers.length; } }
      const pts = g.followers.map(i => ctrl(f, i)).sort((a, b) => Math.atan2(a[1]-c[1], a[0]-c[0]) - Math.atan2(b[1]-c[1], b[0]-c[0]));
      ctx.beginPath(); pts.forEach((p, j) => j ? ctx.lineTo(sx(p[0]), sy(p[1])) : ctx.moveTo(sx(p[0]), sy(p[1])));
      if (pts.length > 2) ctx.closePath(); ctx.stroke(); }
    ctx.setLineDash([]); }
  if (opt.beams !== '' && D.scans && D.scans[opt.beams]) { const scn = D.scans[opt.beams], i = +opt.beams, t = D.t[f];
    let j = -1; for (let lo = 0, hi = scn.t.length-1; lo <= hi;) { const m = (lo+hi) >> 1; if (scn.t[m] <= t + 1e-9) { j = m; lo = m+1; } else hi = m-1; }
    if (j >= 0) { const k = f*NR+i, x0 = sx(X[k]), y0 = sy(Y[k]), rr = scn.r[j]; ctx.strokeStyle = 'rgba(220,60,0,0.35)'; ctx.lineWidth = dpr; ctx.beginPath();
      for (let b = 0; b < scn.a.length; b++) { const a = TH[k] + scn.a[b]; ctx.moveTo(x0, y0); ctx.lineTo(x0 + rr[b]*scale*Math.cos(a), y0 - rr[b]*scale*Math.sin(a)); }
      ctx.stroke(); } }
  // Bodies: opaque discs in the robot's colour (the self-test counts these pixels) + heading.
  for (let i = 0; i < NR; i++) {
    const k = f*NR+i, r = D.robots[i], X0 = sx(X[k]), Y0 = sy(Y[k]), c = Math.cos(TH[k]), s = Math.sin(TH[k]);
    if (r.role === ROLE.virtual_leader) { const h = 7*dpr; ctx.fillStyle = '#000'; ctx.beginPath();
      ctx.moveTo(X0+h, Y0); ctx.lineTo(X0, Y0-h); ctx.lineTo(X0-h, Y0); ctx.lineTo(X0, Y0+h); ctx.closePath(); ctx.fill(); continue; }
    const R = Math.max(r.r*scale, 2*dpr);
@@FF_EVENTS_BODY@@    ctx.beginPath(); ctx.arc(X0, Y0, R, 0, 2*Math.PI); ctx.fillStyle = colors[i]; ctx.fill();
    if (!many || R > 4*dpr) { ctx.strokeStyle = 'rgba(0,0,0,0.7)'; ctx.lineWidth = dpr; ctx.stroke();
      ctx.strokeStyle = '#fff'; ctx.lineWidth = Math.max(1.5*dpr, R*0.12); ctx.beginPath(); ctx.moveTo(X0, Y0); ctx.lineTo(X0 + R*c, Y0 - R*s); ctx.stroke(); }
  }
@@FF_EVENTS_MESSAGES@@  if (opt.slam && D.slam) { const s = D.slam[f], S = C.slam;
    if (s && s[S.x_est] != null) { const x = s[S.x_est], y = s[S.y_est], th = s[S.theta_est];
      ctx.strokeStyle = '#c80078'; ctx.lineWidth = 1.5*dpr; cross(x, y, 6*dpr, true); ellipse(x, y, s[S.ellipse_a_m], s[S.ellipse_b_m], s[S.ellipse_angle_rad]);
      ctx.beginPath(); ctx.moveTo(sx(x), sy(y)); ctx.lineTo(sx(x) + 14*dpr*Math.cos(th), sy(y) - 14*dpr*Math.sin(th)); ctx.stroke(); } }
  ctx.fillStyle = '#000'; ctx.font = 'bold '+(14*dpr)+'px sans-serif'; ctx.fillText('t = '+D.t[f].toFixed(2)+' s', 10*dpr, 20*dpr);
  FF.draws++; FF.frame = f;
  if (!FF.ready) { FF.ready = true; document.title = 'fleetform replay: ' + D.name + ' [ready]'; }
}

function fmtv(v, unit, dig){ return v == null ? '–' : (typeof v === 'number' ? v.toFixed(dig === undefined ? 4 : dig) : String(v)) + (unit ? ' '+unit : ''); }
function updatePanel(){
  $('time').textContent = 't = ' + (NF ? D.t[frame].toFixed(2) : '0') + ' s';
  $('fr').textContent = 'frame ' + (frame+1) + ' / ' + NF;
  slider.value = String(frame);
  const rows = [];
  if (D.formation) { const r = D.formation[frame], F = C.formation, inf = r[F.in_formation];
    rows.push(['radius error rms', fmtv(r[F.radius_error_rms_m], 'm')], ['radius error max', fmtv(r[F.radius_error_max_m], 'm')],
              ['spacing error max', fmtv(r[F.spacing_error_max_m], 'm')], ['min robot distance', fmtv(r[F.min_robot_distance_m], 'm', 3)],
              ['in formation', inf == null ? '–' : (inf ? 'yes' : 'no')]); }
  if (D.slam) { const s = D.slam[frame]; rows.push(['pose NEES', fmtv(s[C.slam.nees], '', 2)], ['landmarks mapped', fmtv(s[C.slam.landmarks_mapped], '', 0)]); }
@@FF_EVENTS_PANEL@@  $('now').innerHTML = '';
  for (const [k, v] of rows) { const tr = document.createElement('tr'); tr.innerHTML = '<td></td><td></td>';
    tr.children[0].textContent = k; tr.children[1].textContent = v; $('now').appendChild(tr); }
}
function frameAt(t){ let lo = 0, hi = NF-1; while (lo < hi) { const m = (lo+hi+1) >> 1; if (D.t[m] <= t + 1e-9) lo = m; else hi = m-1; } return lo; }
function setFrame(k){ frame = Math.max(0, Math.min(NF-1, k|0)); simT = NF ? D.t[frame] : 0; draw(); updatePanel(); }
function play(){ if (NF && frame >= NF-1) setFrame(0); FF.playing = true; lastNow = null; $('play').textContent = 'Pause'; }
function pause(){ FF.playing = false; $('play').textContent = 'Play'; }
FF.setFrame = setFrame; FF.play = play; FF.pause = pause;
FF.robotPixels = function(){
  // Pixels exactly of a robot body colour, and the area the bodies should cover (for tests).
  const img = ctx.getImageData(0, 0, cv.width, cv.height).data, want = new Set();
  D.robots.forEach((r, i) => { if (r.role !== ROLE.virtual_leader) want.add((rgb[i][0]<<16)|(rgb[i][1]<<8)|rgb[i][2]); });
  let n = 0; for (let p = 0; p < img.length; p += 4) if (want.has((img[p]<<16)|(img[p+1]<<8)|img[p+2])) n++;
  let area = 0; D.robots.forEach(r => { if (r.role !== ROLE.virtual_leader) { const R = Math.max(r.r*scale, 2*dpr); area += Math.PI*R*R; } });
  return {pixels:n, expected:Math.round(area), width:cv.width, height:cv.height};
};

function step(now){
  if (FF.playing && NF) {
    if (lastNow !== null) simT += Math.max(0, now - lastNow)/1000*speed;
    lastNow = now;
    let f = frameAt(simT);
    if (f >= NF-1) { f = NF-1; if ($('loop').checked) { simT = D.t[0]; f = 0; } else pause(); }
    if (f !== frame) { frame = f; draw(); updatePanel(); }
  }
}
// requestAnimationFrame drives playback; a timer takes over when frames are not being produced
// (background tab, headless virtual time) so playback still advances.
let lastRaf = -1e9;
function rafTick(){ const n = performance.now(); lastRaf = n; step(n); requestAnimationFrame(rafTick); }
requestAnimationFrame(rafTick);
setInterval(() => { const n = performance.now(); if (n - lastRaf > 100) step(n); }, 40);
$('play').onclick = () => FF.playing ? pause() : play();
$('speed').onchange = e => { speed = parseFloat(e.target.value); };
slider.oninput = e => { setFrame(parseInt(e.target.value, 10)); };
$('trails').onchange = e => { opt.trails = e.target.checked; draw(); };
$('traillen').onchange = e => { opt.trailLen = parseFloat(e.target.value); draw(); };
$('poly').onchange = e => { opt.poly = e.target.checked; draw(); };
$('sense').onchange = e => { opt.sense = e.target.checked; draw(); };
$('slamck').onchange = e => { opt.slam = e.target.checked; draw(); };
if (D.learned) { $('learnedl').style.display = ''; $('learnedck').onchange = e => { opt.learned = e.target.checked; draw(); }; }
if (D.scans) { const sel = $('beams'); for (const i of Object.keys(D.scans)) { const o = document.createElement('option'); o.value = i; o.textContent = D.robots[+i] ? D.robots[+i].name : i; sel.appendChild(o); }
  $('beamsl').style.display = ''; opt.beams = sel.value = Object.keys(D.scans)[0]; sel.onchange = e => { opt.beams = e.target.value; draw(); }; }
cv.addEventListener('wheel', e => { e.preventDefault(); const k = e.deltaY < 0 ? 1.2 : 1/1.2;
  const r = cv.getBoundingClientRect(), mx = e.clientX - r.left - r.width/2, my = e.clientY - r.top - r.height/2;
  panX = mx - (mx - panX)*k; panY = my - (my - panY)*k; zoom *= k; draw(); }, {passive:false});
let drag = null;
cv.addEventListener('mousedown', e => { drag = [e.clientX - panX, e.clientY - panY]; });
window.addEventListener('mousemove', e => { if (drag) { panX = e.clientX - drag[0]; panY = e.clientY - drag[1]; draw(); } });
window.addEventListener('mouseup', () => { drag = null; });
cv.addEventListener('dblclick', () => { zoom = 1; panX = panY = 0; draw(); });
window.addEventListener('resize', draw);
document.addEventListener('keydown', e => { if (e.key === ' ') { e.preventDefault(); FF.playing ? pause() : play(); }
  else if (e.key === 'ArrowRight') setFrame(frame+1); else if (e.key === 'ArrowLeft') setFrame(frame-1); });

setFrame(0);
const hash = location.hash || '';
const fm = /frame=(last|\d+)/.exec(hash);
if (fm) { setFrame(fm[1] === 'last' ? NF-1 : parseInt(fm[1], 10)); }
else if (/selftest/.test(hash)) {
  // Plays the whole run in about one second of page time, then reports.
  const start = performance.now(), f0 = frame;
  speed = NF > 1 ? (D.t[NF-1] - D.t[0]) / 1.0 : 1; play();
  const done = () => { const px = FF.robotPixels();
    $('ff-selftest').textContent = JSON.stringify({errors:FF.errors, frames:NF, startFrame:f0, frame:frame, draws:FF.draws,
      ready:FF.ready, robotPixels:px.pixels, expectedRobotPixels:px.expected, canvas:[px.width, px.height], elapsedMs:Math.round(performance.now()-start)});
    document.title = 'fleetform-selftest:done'; };
  const wait = () => { if ((!FF.playing && frame === NF-1) || performance.now() - start > 5000) done(); else setTimeout(wait, 50); };
  setTimeout(wait, 50);
} else if (NF > 1) { play(); }
})();
</script>
</body></html>
)HTML";

/// The hooks of kReplayTemplate for runs with faults, outages or messages: marker name, code.
/// The setup runs once after the poses are decoded; the others are single statements at their
/// place in draw() and updatePanel().
///
/// Test hooks: window.fleetformReplay.events = {present(i, t), failed(i, t), inFlight(t),
/// lostRecently(t)}; the "Now" table lists the stopped and removed robots and the messages in
/// flight and lost so far.
struct ReplayHook {
  const char* marker;
  const char* code;
};
inline constexpr ReplayHook kReplayEvents[] = {
    {"@@FF_EVENTS_SETUP@@",
     R"JS(// Faults (D.faults, rows of C.faults: t_s, kind, robot, successor), sensor outages (D.outages,
// rows of C.outages: t_s, t_end_s) and the leaders' messages (D.messages: sent, arrival (null:
// lost), group, leader), from events.csv and messages.csv.
const EV = (function(){
  const faults = D.faults || [], outages = D.outages || [], M = D.messages || null, eps = 1e-6;
  const stopT = new Array(NR).fill(Infinity), removeT = new Array(NR).fill(Infinity), joinT = new Array(NR).fill(-Infinity);
  const FC = C.faults, t0 = o => o[C.outages.t_s], t1 = o => o[C.outages.t_end_s];
  for (const e of faults) { const t = e[FC.t_s], kind = e[FC.kind], i = e[FC.robot];
    if (kind === KIND.stop || kind === KIND.lost) stopT[i] = Math.min(stopT[i], t);
    else if (kind === KIND.remove) removeT[i] = Math.min(removeT[i], t); else if (kind === KIND.join) joinT[i] = t; }
  const present = (i, t) => t >= joinT[i] - eps && t < removeT[i] - eps;
  const failed = (i, t) => t >= stopT[i] - eps;
  // The groups of fleet.csv; at time t a successor leads and the followers still in formation are
  // those present and not stopped.
  const base = Array.from(groups.entries()).map(([k, g]) => [k, g.leader, g.followers.slice()]);
  function regroup(t){ groups.clear();
    for (const [k, leader0, followers0] of base) { let leader = leader0;
      for (const e of faults) { const succ = e[FC.successor];
        if (succ >= 0 && e[FC.t_s] <= t + eps && D.robots[e[FC.robot]].group === k) leader = succ; }
      groups.set(k, {leader, followers: followers0.filter(i => i !== leader && present(i, t) && !failed(i, t))}); } }
  const NM = M ? M.sent.length : 0;
  let span = 0; for (let m = 0; m < NM; m++) if (M.arrival[m] != null) span = Math.max(span, M.arrival[m] - M.sent[m]);
  const dtFrame = NF > 1 ? (D.t[NF-1] - D.t[0])/(NF-1) : 0, lostWindow = Math.max(0.3, 1.5*dtFrame);
  function firstSentAfter(t){ let lo = 0, hi = NM; while (lo < hi) { const m = (lo+hi) >> 1; if (M.sent[m] <= t) lo = m+1; else hi = m; } return lo; }
  // Messages sent by t and still travelling; messages lost within the last lostWindow seconds.
  function inFlight(t){ const out = []; if (!NM) return out;
    for (let m = firstSentAfter(t - span - eps); m < NM && M.sent[m] <= t + eps; m++)
      if (M.arrival[m] != null && t < M.arrival[m] - eps) out.push(m); return out; }
  function lostRecently(t){ const out = []; if (!NM) return out;
    for (let m = firstSentAfter(t - lostWindow); m < NM && M.sent[m] <= t + eps; m++) if (M.arrival[m] == null) out.push(m); return out; }
  function lostBy(t){ let n = 0; for (let m = 0; m < NM && M.sent[m] <= t + eps; m++) n += M.arrival[m] == null; return n; }
  function drawFailed(X0, Y0, R){ ctx.beginPath(); ctx.arc(X0, Y0, R, 0, 2*Math.PI); ctx.fillStyle = '#b4b4b4'; ctx.fill();
    ctx.strokeStyle = '#505050'; ctx.lineWidth = Math.max(1.5*dpr, R*0.15); const h = R*0.7; ctx.beginPath();
    ctx.moveTo(X0-h, Y0-h); ctx.lineTo(X0+h, Y0+h); ctx.moveTo(X0-h, Y0+h); ctx.lineTo(X0+h, Y0-h); ctx.stroke(); }
  function drawMessages(f){ const t = D.t[f]; if (!NM) return;
    ctx.fillStyle = '#0a8f5a';
    for (const m of inFlight(t)) { const g = groups.get(M.group[m]); if (!g) continue;
      const fs = frameAt(M.sent[m]), L = fs*NR + M.leader[m], u = Math.min(1, Math.max(0, (t - M.sent[m])/(M.arrival[m] - M.sent[m])));
      for (const i of g.followers) { const k = f*NR+i, x = X[L] + u*(X[k] - X[L]), y = Y[L] + u*(Y[k] - Y[L]);
        ctx.beginPath(); ctx.arc(sx(x), sy(y), 3*dpr, 0, 2*Math.PI); ctx.fill(); } }
    ctx.strokeStyle = '#e00000'; ctx.lineWidth = 2.5*dpr;
    for (const m of lostRecently(t)) { const k = f*NR + M.leader[m], h = 8*dpr, X0 = sx(X[k]), Y0 = sy(Y[k]) - 14*dpr;
      ctx.beginPath(); ctx.moveTo(X0-h, Y0-h); ctx.lineTo(X0+h, Y0+h); ctx.moveTo(X0-h, Y0+h); ctx.lineTo(X0+h, Y0-h); ctx.stroke(); } }
  function names(pred){ const out = []; for (let i = 0; i < NR; i++) if (pred(i)) out.push(D.robots[i].name); return out.length ? out.join(', ') : '–'; }
  function panelRows(rows, t){
    if (faults.length) rows.push(['stopped', names(i => failed(i, t) && present(i, t))], ['removed', names(i => t >= removeT[i] - eps)],
                                 ['not joined yet', names(i => t < joinT[i] - eps)]);
    if (outages.length) rows.push(['landmark sensor', outages.some(o => t >= t0(o) - eps && t <= t1(o) + eps) ? 'outage' : 'on']);
    if (NM) rows.push(['messages in flight', String(inFlight(t).length)], ['messages lost so far', String(lostBy(t))]); }
  FF.events = {present, failed, inFlight, lostRecently};
  return {present, failed, regroup, drawFailed, drawMessages, panelRows};
})();
)JS"},
    {"@@FF_EVENTS_REGROUP@@", "  EV.regroup(NF ? D.t[f] : 0);\n"},
    {"@@FF_EVENTS_TRAIL@@",
     " if (!EV.present(i, D.t[f])) continue; if (EV.failed(i, D.t[f])) ctx.strokeStyle = "
     "'#b4b4b4';"},
    {"@@FF_EVENTS_BODY@@",
     "    if (!EV.present(i, D.t[f])) continue;\n"
     "    if (EV.failed(i, D.t[f])) { EV.drawFailed(X0, Y0, R); continue; }\n"},
    {"@@FF_EVENTS_MESSAGES@@", "  EV.drawMessages(f);\n"},
    {"@@FF_EVENTS_PANEL@@", "  EV.panelRows(rows, NF ? D.t[frame] : 0);\n"},
};

}  // namespace fleetform::plot::detail
