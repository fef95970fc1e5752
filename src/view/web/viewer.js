// The gamma viewer page. Loads one GLB of the result folder (`gamma view` lists them at
// /api/list), plays every body's animation together, and draws what summary.json knows:
// populate's paths, starts and goals (green: reached, red: not). The world of our GLBs is
// Z-up under a root node turned to glTF's Y-up; overlays use the same turn, so they take
// summary.json's coordinates as they are.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
$('view').appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0xdde3ea);
scene3.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(5, 12, 7);
scene3.add(sun);
const grid = new THREE.GridHelper(40, 40, 0x99a3ad, 0xbcc5cf);
scene3.add(grid);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = true;

const state = {
  gltf: null, mixer: null, duration: 0, time: 0, playing: true, speed: 1,
  bodies: [], follow: -1, lastTarget: new THREE.Vector3(), overlay: null, items: [],
  counts: { paths: 0, goals: 0, reached: 0 },
};

function resize() {
  const w = window.innerWidth, h = window.innerHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

function message(text) {
  $('msg').textContent = text;
  $('msg').style.display = text ? 'block' : 'none';
}

// The page hook the tests read: posted to the server once a file is shown.
function report(obj) {
  window.gammaView = obj;
  document.title = obj.error ? `gamma view: error` :
    `gamma view: ${obj.bodies} bodies, ${obj.duration.toFixed(3)} s`;
  fetch('/api/report', { method: 'POST', body: JSON.stringify(obj) }).catch(() => {});
}

function clearFile() {
  if (!state.gltf) return;
  scene3.remove(state.gltf.scene);
  if (state.overlay) scene3.remove(state.overlay);
  state.gltf = null;
  state.mixer = null;
  state.overlay = null;
  state.bodies = [];
}

// Summary rows by body name: populate ("body_003" <-> bodies[3]) and generate
// (sequences[].name).
function summaryRows(summary) {
  const rows = new Map();
  if (!summary) return rows;
  for (const b of summary.bodies || [])
    rows.set(`body_${String(b.body).padStart(3, '0')}`, b);
  for (const s of summary.sequences || []) rows.set(s.name, s);
  return rows;
}

function bodyHue(i, n) { return new THREE.Color().setHSL((i / Math.max(1, n)) * 0.85, 0.75, 0.45); }

function buildOverlay(rows) {
  const g = new THREE.Group();
  g.quaternion.set(-Math.SQRT1_2, 0, 0, Math.SQRT1_2);  // Z-up -> Y-up, as the GLB root
  const n = state.bodies.length;
  state.counts = { paths: 0, goals: 0, reached: 0 };
  state.bodies.forEach((b, i) => {
    const r = rows.get(b.name);
    if (!r) return;
    const col = bodyHue(i, n);
    if (Array.isArray(r.path) && r.path.length > 1) {
      const pts = r.path.map((p) => new THREE.Vector3(p[0], p[1], p[2] + 0.02));
      const geo = new THREE.BufferGeometry().setFromPoints(pts);
      g.add(new THREE.Line(geo, new THREE.LineBasicMaterial({ color: col })));
      state.counts.paths++;
    }
    if (Array.isArray(r.start)) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(0.08, 12, 8),
                               new THREE.MeshBasicMaterial({ color: col }));
      s.position.set(r.start[0], r.start[1], r.start[2] + 0.08);
      g.add(s);
    }
    if (Array.isArray(r.goal)) {
      const ring = new THREE.Mesh(new THREE.RingGeometry(0.25, 0.35, 32),
                                  new THREE.MeshBasicMaterial({
                                    color: r.reached ? 0x1a7f37 : 0xc62828,
                                    side: THREE.DoubleSide }));
      ring.position.set(r.goal[0], r.goal[1], r.goal[2] + 0.03);
      g.add(ring);
      state.counts.goals++;
      state.counts.reached += r.reached ? 1 : 0;
    }
  });
  g.visible = $('overlay').checked;
  return g;
}

function describe(row) {
  if (!row) return '';
  if ('reached' in row) {
    const t = row.time_to_goal_s >= 0 ? ` in ${row.time_to_goal_s.toFixed(1)} s` : '';
    const cls = row.reached ? 'ok' : 'no';
    const what = row.reached ? `reached${t}` :
      (row.path_status !== 'ok' ? `goal unreachable (${row.path_status})` : 'not reached');
    return ` <span class="${cls}">${what}</span>`;
  }
  if ('seconds' in row) return ` ${row.seconds.toFixed(1)} s, contact ${row.contact_median.toFixed(2)}`;
  return '';
}

function listBodies(rows) {
  const sel = $('body');
  sel.length = 1;
  const div = $('bodies');
  div.innerHTML = '';
  state.bodies.forEach((b, i) => {
    sel.add(new Option(b.name, String(i)));
    const row = document.createElement('div');
    row.className = 'row';
    row.dataset.index = String(i);
    row.innerHTML = `<span style="color:#${bodyHue(i, state.bodies.length).getHexString()}">■</span> ` +
      `${b.name}${describe(rows.get(b.name))}`;
    row.onclick = () => setFollow(state.follow === i ? -1 : i);
    div.appendChild(row);
  });
}

function setFollow(i) {
  state.follow = i;
  $('body').value = String(i);
  for (const r of $('bodies').children) r.classList.toggle('sel', Number(r.dataset.index) === i);
  if (i < 0) return;
  // Look at the body from 5 m in the current direction; then follow its pelvis.
  const p = state.bodies[i].pelvis.getWorldPosition(new THREE.Vector3());
  const dir = camera.position.clone().sub(controls.target).normalize();
  controls.target.copy(p);
  camera.position.copy(p).addScaledVector(dir, 5);
  state.lastTarget.copy(p);
}

function frameAll() {
  const box = new THREE.Box3().setFromObject(state.gltf.scene);
  if (box.isEmpty()) box.set(new THREE.Vector3(-2, 0, -2), new THREE.Vector3(2, 2, 2));
  const c = box.getCenter(new THREE.Vector3());
  // At least 4 m across: a lone body (generate) is seen with the floor around it.
  const size = Math.max(4, box.getSize(new THREE.Vector3()).length());
  controls.target.copy(c);
  camera.position.set(c.x + 0.25 * size, c.y + 0.85 * size, c.z + 0.55 * size);
  camera.near = Math.max(0.01, size / 1000);
  camera.far = size * 20 + 10;
  camera.updateProjectionMatrix();
  controls.update();
}

async function loadItem(k) {
  clearFile();
  const item = state.items[k];
  message(`loading ${item.glb}…`);
  const gltf = await new GLTFLoader().loadAsync(`/files/${item.glb}`);
  let summary = null;
  if (item.summary) {
    try { summary = await (await fetch(`/files/${item.summary}`)).json(); } catch (e) { summary = null; }
  }
  state.gltf = gltf;
  scene3.add(gltf.scene);
  gltf.scene.traverse((o) => {
    if (o.isSkinnedMesh) state.bodies.push({ name: o.name, mesh: o, pelvis: o.skeleton.bones[0] });
  });
  // Each body in its own colour, the one the panel, the path and the start use.
  state.bodies.forEach((b, i) => {
    b.mesh.material = b.mesh.material.clone();
    b.mesh.material.color.copy(bodyHue(i, state.bodies.length)).lerp(new THREE.Color(0xffffff), 0.25);
  });
  state.mixer = new THREE.AnimationMixer(gltf.scene);
  state.duration = 0;
  for (const clip of gltf.animations) {
    state.mixer.clipAction(clip).play();
    state.duration = Math.max(state.duration, clip.duration);
  }
  const rows = summaryRows(summary);
  state.overlay = buildOverlay(rows);
  scene3.add(state.overlay);
  listBodies(rows);
  const nb = state.bodies.length;
  $('title').textContent = `${item.glb} — ${nb} ${nb === 1 ? 'body' : 'bodies'}, ${state.duration.toFixed(2)} s`;
  $('time').max = String(state.duration);
  setTime(Math.min(Number(params.get('t') || 0), state.duration));
  frameAll();
  const follow = Number(params.get('body') ?? -1);
  setFollow(follow >= 0 && follow < state.bodies.length ? follow : -1);
  message('');
  // Report after a frame has been drawn, so a screenshot taken then shows it.
  requestAnimationFrame(() => requestAnimationFrame(() => report({
    file: item.glb, bodies: state.bodies.length, duration: state.duration,
    animations: gltf.animations.length, summary: item.summary || '',
    body_names: state.bodies.map((b) => b.name), overlay_paths: state.counts.paths,
    overlay_goals: state.counts.goals, overlay_reached: state.counts.reached,
  })));
}

function setTime(t) {
  state.time = t;
  if (state.mixer) state.mixer.setTime(t);
  $('time').value = String(t);
  $('clock').textContent = `${t.toFixed(2)} / ${state.duration.toFixed(2)} s`;
}

function setPlaying(p) {
  state.playing = p;
  $('play').textContent = p ? 'pause' : 'play';
}

$('play').onclick = () => setPlaying(!state.playing);
$('time').oninput = () => { setPlaying(false); setTime(Number($('time').value)); };
$('speed').onchange = () => { state.speed = Number($('speed').value); };
$('body').onchange = () => setFollow(Number($('body').value));
$('overlay').onchange = () => { if (state.overlay) state.overlay.visible = $('overlay').checked; };
$('file').onchange = () => loadItem(Number($('file').value)).catch(fail);
window.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target.tagName !== 'INPUT') { setPlaying(!state.playing); e.preventDefault(); }
});

const clock = new THREE.Clock();
const tmp = new THREE.Vector3();
function animate() {
  requestAnimationFrame(animate);
  const dt = clock.getDelta();
  if (state.mixer && state.playing && state.duration > 0)
    setTime((state.time + dt * state.speed) % state.duration);
  if (state.follow >= 0 && state.bodies[state.follow]) {
    // Follow camera: move target and camera by the pelvis's motion; orbiting still works.
    state.bodies[state.follow].pelvis.getWorldPosition(tmp);
    const d = tmp.clone().sub(state.lastTarget);
    controls.target.add(d);
    camera.position.add(d);
    state.lastTarget.copy(tmp);
  }
  controls.update();
  renderer.render(scene3, camera);
}

function fail(e) {
  message(`error: ${e.message || e}`);
  report({ error: String(e.message || e), bodies: 0, duration: 0 });
}

async function main() {
  const list = await (await fetch('/api/list')).json();
  state.items = list.items;
  list.items.forEach((it, k) => $('file').add(new Option(it.glb, String(k))));
  const wanted = params.get('file');
  let k = Math.max(0, list.items.findIndex((it) => it.glb === wanted));
  $('file').value = String(k);
  if (params.get('paused') === '1') setPlaying(false);
  animate();
  await loadItem(k);
}
main().catch(fail);
