// SPDX-License-Identifier: Apache-2.0
// The viewer: a recording's scene in three.js (orbit camera in 3-D, an orthographic view for
// planar scenes), played back at its dt with play, pause, scrub, speed and episode choice, and
// under it a timeline: a coloured track per categorical dimension, then the continuous
// actions, the reward and the signals, with a cursor that follows playback. A second tab plots
// learning curves (curves.js) from run CSV files: seeds overlaid, their mean and spread.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { parse } from "./format.js";
import { draw as drawCurves, groupCurves, parseCurve } from "./curves.js";

const $ = (id) => document.getElementById(id);
const status = (text, error = false) => {
  $("status").textContent = text;
  $("status").classList.toggle("error", error);
};

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
$("scene").appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x30343a);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(1, -2, 3);
scene.add(sun);
let camera = new THREE.PerspectiveCamera(45, 1, 0.005, 100);
let controls = null;

const state = { rec: null, episode: 0, frame: 0, playing: false, speed: 1, clock: 0, bodies: [], root: null };
window.hympoViewer = state;  // for the browser tests: what is loaded, which frame is shown

function meshOf(s) {
  const [a, b, c] = s.size;
  let g;
  switch (s.type) {
    case "box": g = new THREE.BoxGeometry(a, b, c); break;
    case "sphere": g = new THREE.SphereGeometry(a, 24, 16); break;
    case "capsule": g = new THREE.CapsuleGeometry(a, b, 8, 16).rotateX(Math.PI / 2); break;
    case "cylinder": g = new THREE.CylinderGeometry(a, a, b, 24).rotateX(Math.PI / 2); break;
    case "plane": g = new THREE.PlaneGeometry(a, b); break;
    case "circle": g = new THREE.CircleGeometry(a, 32); break;
    case "polygon": g = new THREE.ShapeGeometry(new THREE.Shape(s.points.map(([x, y]) => new THREE.Vector2(x, y)))); break;
  }
  const [r, gr, bl, al] = s.color;
  const m = new THREE.MeshStandardMaterial({ color: new THREE.Color(r, gr, bl), transparent: al < 1, opacity: al,
                                             side: THREE.DoubleSide, roughness: 0.7 });
  const mesh = new THREE.Mesh(g, m);
  mesh.position.set(...s.pos);
  mesh.quaternion.set(s.quat[1], s.quat[2], s.quat[3], s.quat[0]);
  return mesh;
}

function build(rec) {
  if (state.root) scene.remove(state.root);
  state.root = new THREE.Group();
  state.bodies = rec.bodies.map(() => new THREE.Group());
  state.bodies.forEach((b) => state.root.add(b));
  for (const s of rec.shapes) (s.body < 0 ? state.root : state.bodies[s.body]).add(meshOf(s));
  scene.add(state.root);
  // Frame the moving bodies (over the first episode) and what is near them. In 2-D each body's
  // path is widened by its reach (the farthest point of its shapes from its origin), so a pole
  // hanging from a cart stays in view; in 3-D the origins alone frame it.
  const box = new THREE.Box3();
  const e = rec.episodes[0], nb = rec.bodies.length;
  const reach = rec.bodies.map(() => 0);
  if (rec.planar)
    for (const s of rec.shapes) {
      if (s.body < 0) continue;
      const pts = s.type === "polygon" ? s.points : [[s.pos[0], s.pos[1]]];
      const pad = s.type === "circle" ? s.size[0] : 0;
      for (const [x, y] of pts) reach[s.body] = Math.max(reach[s.body], Math.hypot(x, y) + pad);
    }
  for (let t = 0; t < e.frames; t += Math.max(1, Math.floor(e.frames / 50)))
    for (let k = 0; k < nb; ++k) {
      const o = (t * nb + k) * 7, r = reach[k];
      box.expandByPoint(new THREE.Vector3(e.poses[o] - r, e.poses[o + 1] - r, e.poses[o + 2]));
      box.expandByPoint(new THREE.Vector3(e.poses[o] + r, e.poses[o + 1] + r, e.poses[o + 2]));
    }
  if (box.isEmpty()) box.setFromObject(state.root);
  // At least 0.3 (m): a peg moves by centimetres, its block and the arm are around it.
  const centre = box.getCenter(new THREE.Vector3()), size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.3);
  if (controls) controls.dispose();
  if (rec.planar) {
    // The whole course or pitch and the bodies' paths, fitted to the view (the frustum is
    // +-aspect by +-1 before the zoom).
    const all = new THREE.Box3().setFromObject(state.root).union(box);
    const mid = all.getCenter(new THREE.Vector3()), ext = all.getSize(new THREE.Vector3());
    const el = $("scene"), aspect = el.clientWidth / Math.max(el.clientHeight, 1);
    camera = new THREE.OrthographicCamera(-aspect, aspect, 1, -1, -100, 100);
    camera.position.set(mid.x, mid.y, 10);
    camera.zoom = 0.9 * Math.min((2 * aspect) / Math.max(ext.x, 1e-6), 2 / Math.max(ext.y, 1e-6));
    centre.copy(mid).setZ(0);
  } else {
    camera = new THREE.PerspectiveCamera(45, 1, size / 200, size * 50);
    camera.up.set(0, 0, 1);  // the tasks are z-up
    camera.position.copy(centre).add(new THREE.Vector3(size * 1.2, -size * 1.6, size * 0.9));
  }
  controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  if (rec.planar) controls.enableRotate = false;
  controls.update();
  resize();
}

function show(frame) {
  const rec = state.rec;
  if (!rec) return;
  const e = rec.episodes[state.episode];
  state.frame = Math.max(0, Math.min(frame, e.frames - 1));
  const nb = rec.bodies.length;
  for (let k = 0; k < nb; ++k) {
    const o = (state.frame * nb + k) * 7, p = e.poses;
    state.bodies[k].position.set(p[o], p[o + 1], p[o + 2]);
    state.bodies[k].quaternion.set(p[o + 4], p[o + 5], p[o + 6], p[o + 3]);
  }
  $("scrub").value = String(state.frame);
  const t = (state.frame * rec.dt).toFixed(2);
  status(`${rec.name}: episode ${state.episode + 1}/${rec.episodes.length}, step ${state.frame}/${e.frames - 1} (${t} s), return ${Number(e.ret).toFixed(3)}`);
  drawTimeline();
}

const PALETTE = ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#b07aa1", "#76b7b2", "#edc948", "#ff9da7"];

state.show = show;  // for the browser tests
state.chooseEpisode = (i) => chooseEpisode(i);

function drawTimeline() {
  const cv = $("timeline"), ctx = cv.getContext("2d");
  const W = (cv.width = cv.clientWidth * devicePixelRatio), H = (cv.height = cv.clientHeight * devicePixelRatio);
  ctx.clearRect(0, 0, W, H);
  const rec = state.rec;
  if (!rec) return;
  const e = rec.episodes[state.episode], steps = Math.max(e.frames - 1, 1);
  const left = 90 * devicePixelRatio, x = (t) => left + ((W - left - 8) * t) / steps;
  ctx.font = `${11 * devicePixelRatio}px system-ui`;
  let y = 4 * devicePixelRatio;
  const trackH = 16 * devicePixelRatio;
  rec.categorical.forEach((c, k) => {
    const v = e.categorical[k];
    for (let t = 0; t < v.length; ++t) {
      ctx.fillStyle = PALETTE[v[t] % PALETTE.length];
      ctx.fillRect(x(t), y, Math.max(x(t + 1) - x(t), 1), trackH);
    }
    ctx.fillStyle = "#ccc";
    ctx.fillText(c.name, 4, y + trackH * 0.75);
    let lx = left;
    c.choices.forEach((name, i) => {  // the legend, under the track
      ctx.fillStyle = PALETTE[i % PALETTE.length];
      ctx.fillRect(lx, y + trackH + 2, 8 * devicePixelRatio, 8 * devicePixelRatio);
      ctx.fillStyle = "#aaa";
      ctx.fillText(name, lx + 11 * devicePixelRatio, y + trackH + 9 * devicePixelRatio);
      lx += ctx.measureText(name).width + 24 * devicePixelRatio;
    });
    y += trackH + 14 * devicePixelRatio;
  });
  const plots = [["reward", [e.reward]], ["actions", e.continuous], ["signals", e.signals]].filter(([, l]) => l.length);
  const plotH = (H - y - 4) / Math.max(plots.length, 1);
  for (const [name, lists] of plots) {
    let lo = Infinity, hi = -Infinity;
    for (const l of lists) for (const v of l) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!(hi > lo)) { hi = lo + 1; lo -= 1; }
    const yy = (v) => y + plotH - 4 - ((plotH - 8) * (v - lo)) / (hi - lo);
    lists.forEach((l, i) => {
      ctx.strokeStyle = PALETTE[i % PALETTE.length];
      ctx.lineWidth = devicePixelRatio;
      ctx.beginPath();
      l.forEach((v, t) => (t ? ctx.lineTo(x(t + 0.5), yy(v)) : ctx.moveTo(x(t + 0.5), yy(v))));
      ctx.stroke();
    });
    ctx.fillStyle = "#ccc";
    ctx.fillText(name, 4, y + plotH / 2);
    ctx.fillStyle = "#777";
    ctx.fillText(hi.toPrecision(3), 4, y + 10 * devicePixelRatio);
    ctx.fillText(lo.toPrecision(3), 4, y + plotH - 4);
    y += plotH;
  }
  ctx.strokeStyle = "#fff";
  ctx.beginPath();
  ctx.moveTo(x(state.frame), 0);
  ctx.lineTo(x(state.frame), H);
  ctx.stroke();
}

function load(text, name) {
  try {
    state.rec = parse(text);
  } catch (err) {
    status(`${name}: ${err.message}`, true);
    console.warn(err.message);
    return;
  }
  $("drop").style.display = "none";
  const sel = $("episode");
  sel.innerHTML = "";
  state.rec.episodes.forEach((e, i) => sel.add(new Option(`episode ${i + 1} (return ${Number(e.ret).toFixed(2)})`, String(i))));
  state.episode = 0;
  build(state.rec);
  chooseEpisode(0);
}

function chooseEpisode(i) {
  state.episode = i;
  $("episode").value = String(i);
  const e = state.rec.episodes[i];
  $("scrub").max = String(e.frames - 1);
  state.clock = 0;
  show(0);
}

function resize() {
  const el = $("scene"), w = el.clientWidth, h = el.clientHeight;
  renderer.setSize(w, h, false);
  if (camera.isPerspectiveCamera) camera.aspect = w / Math.max(h, 1);
  else Object.assign(camera, { left: -w / h, right: w / h, top: 1, bottom: -1 });
  camera.updateProjectionMatrix();
  drawTimeline();
}

let last = performance.now();
function tick(now) {
  const dt = (now - last) / 1000;
  last = now;
  if (state.playing && state.rec) {
    state.clock += dt * state.speed;
    const frame = Math.floor(state.clock / state.rec.dt);
    const e = state.rec.episodes[state.episode];
    if (frame >= e.frames - 1) {
      state.playing = false;
      $("play").textContent = "play";
      show(e.frames - 1);
    } else if (frame !== state.frame) {
      show(frame);
    }
  }
  if (controls) controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(tick);
}

$("play").onclick = () => {
  if (!state.rec) return;
  state.playing = !state.playing;
  if (state.playing && state.frame >= state.rec.episodes[state.episode].frames - 1) state.frame = 0;
  state.clock = state.frame * state.rec.dt;
  $("play").textContent = state.playing ? "pause" : "play";
};
$("speed").onchange = (ev) => (state.speed = Number(ev.target.value));
$("scrub").oninput = (ev) => {
  show(Number(ev.target.value));
  state.clock = state.frame * (state.rec ? state.rec.dt : 0);
};
$("episode").onchange = (ev) => chooseEpisode(Number(ev.target.value));
$("open").onchange = async (ev) => {
  const f = ev.target.files[0];
  if (f) load(await f.text(), f.name);
};
document.body.addEventListener("dragover", (ev) => ev.preventDefault());
document.body.addEventListener("drop", async (ev) => {
  ev.preventDefault();
  const f = ev.dataTransfer.files[0];
  if (f) load(await f.text(), f.name);
});
window.addEventListener("resize", resize);
// For tests and links: ?file=URL&frame=N&episode=K.
const params = new URLSearchParams(location.search);
if (params.get("file")) {
  fetch(params.get("file"))
    .then((r) => (r.ok ? r.text() : Promise.reject(new Error(`${params.get("file")}: HTTP ${r.status}`))))
    .then((text) => {
      load(text, params.get("file"));
      if (params.get("episode")) chooseEpisode(Number(params.get("episode")));
      if (params.get("frame")) show(Number(params.get("frame")));
      state.ready = true;
    })
    .catch((err) => status(err.message, true));
}
resize();
requestAnimationFrame(tick);
// Keyboard: space plays or pauses, the arrows step.
window.addEventListener("keydown", (ev) => {
  if (ev.key === " ") $("play").click();
  else if (ev.key === "ArrowRight") show(state.frame + 1);
  else if (ev.key === "ArrowLeft") show(state.frame - 1);
  else return;
  ev.preventDefault();
});

// --- The learning-curves tab ---------------------------------------------------------------
const curves = { runs: [], groups: [], column: "eval_return", ready: false };
window.hympoCurves = curves;  // for the browser tests
function showTab(name) {
  $("recview").hidden = name !== "recording";
  $("curveview").hidden = name !== "curves";
  $("tab-rec").classList.toggle("on", name === "recording");
  $("tab-curves").classList.toggle("on", name === "curves");
  if (name === "curves") redrawCurves();
  else resize();
}
curves.showTab = showTab;
function redrawCurves() {
  const cv = $("curves");
  const W = (cv.width = cv.clientWidth * devicePixelRatio), H = (cv.height = cv.clientHeight * devicePixelRatio);
  curves.groups = groupCurves(curves.runs, curves.column);
  drawCurves(cv.getContext("2d"), W, H, curves.groups, curves.column, PALETTE, devicePixelRatio);
}
function setRuns(runs) {
  curves.runs = runs;
  const cols = new Set();
  for (const r of runs) for (const c of Object.keys(r.columns)) if (c !== "env_steps") cols.add(c);
  const sel = $("column");
  sel.innerHTML = "";
  for (const c of cols) sel.add(new Option(c, c));
  if (!cols.has(curves.column) && cols.size) curves.column = [...cols][0];
  sel.value = curves.column;
  $("cstatus").textContent = `${runs.length} run${runs.length === 1 ? "" : "s"}`;
  $("cstatus").classList.remove("error");
  redrawCurves();
}
async function loadCsvFiles(files) {
  const runs = [];
  try {
    for (const f of files)
      if (/\.csv$/i.test(f.name)) runs.push(parseCurve(await f.text(), f.webkitRelativePath || f.name));
    setRuns(runs);
  } catch (err) {
    $("cstatus").textContent = err.message;
    $("cstatus").classList.add("error");
    console.warn(err.message);
  }
}
$("tab-rec").onclick = () => showTab("recording");
$("tab-curves").onclick = () => showTab("curves");
$("csvs").onchange = (ev) => loadCsvFiles([...ev.target.files]);
$("folder").onchange = (ev) => loadCsvFiles([...ev.target.files]);
$("column").onchange = (ev) => {
  curves.column = ev.target.value;
  redrawCurves();
};
window.addEventListener("resize", () => { if (!$("curveview").hidden) redrawCurves(); });
if (params.get("curves")) {
  const urls = params.get("curves").split(",").filter(Boolean);
  Promise.all(urls.map((u) => fetch(u).then((r) => (r.ok ? r.text() : Promise.reject(new Error(`${u}: HTTP ${r.status}`))))))
    .then((texts) => {
      showTab("curves");
      setRuns(texts.map((t, i) => parseCurve(t, decodeURIComponent(urls[i].replace(/^.*\/data\//, "")))));
      curves.ready = true;
    })
    .catch((err) => {
      $("cstatus").textContent = err.message;
      $("cstatus").classList.add("error");
      console.error(err.message);
    });
}
