// The operator's page (docs/console.md): draws the scene from the console's frames and sends
// mode switches. World frame W is z-up; poses are [x, y, z, qw, qx, qy, qz] (m, unit quaternion).
'use strict';

// frames: telemetry frames received; rendered: scene redraws (one per new frame or camera move).
const state = { scene: null, frame: null, pending: null, frames: 0, rendered: 0, fps: 0, rps: 0, socket: null, nextId: 1, dirty: true, eventsShown: '', control: 'free', firstControl: true };
// The console's token (the URL it printed): kept for this tab and taken out of the address bar.
const params = new URLSearchParams(location.search);
if (params.has('token')) {
  sessionStorage.setItem('bimanual-token', params.get('token'));
  history.replaceState(null, '', location.pathname);
}
const token = sessionStorage.getItem('bimanual-token') || '';
window.consoleStats = state;  // read by the browser tests (and state.quality)

// ---- three.js scene ------------------------------------------------------------------------
const canvas = document.getElementById('scene');
// No MSAA and Lambert (per-vertex) shading: the page must keep its rate on software rendering.
// Light quality where the WebGL renderer is software (SwiftShader, llvmpipe), or with ?quality=light:
// the views at half resolution, and one of the three fixed views redrawn per redraw (each at a
// third of the rate; the drawing buffer keeps the others) beside the orbit view, so that the page
// keeps its frame rate. ?quality=full forces the full one.
function softwareRenderer() {
  const gl = document.createElement('canvas').getContext('webgl');
  const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
  const name = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : '';
  return /swiftshader|llvmpipe|softpipe|software/i.test(name);
}
const quality = new URLSearchParams(location.search).get('quality') || (softwareRenderer() ? 'light' : 'full');
state.quality = quality;
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: quality === 'light' });
// CSS pixels, not the display's: software rendering draws each one.
renderer.setPixelRatio(quality === 'light' ? 0.5 : 1);
const world = new THREE.Scene();
world.background = new THREE.Color(0x1e2329);
world.add(new THREE.HemisphereLight(0xffffff, 0x404050, 0.9));
const sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(2, -1, 3);
world.add(sun);
const grid = new THREE.GridHelper(3, 30, 0x556070, 0x333a44);
grid.rotation.x = Math.PI / 2;  // into the z = 0 plane
world.add(grid);

function camera(pos, target, up) {
  const c = new THREE.PerspectiveCamera(40, 1, 0.02, 20);
  c.up.set(up[0], up[1], up[2]);
  c.position.set(pos[0], pos[1], pos[2]);
  c.lookAt(target[0], target[1], target[2]);
  return c;
}
const centre = [0.45, -0.3, 0.35];
const views = {
  orbit: camera([1.9, 0.9, 1.2], centre, [0, 0, 1]),
  front: camera([2.2, -0.3, 0.55], centre, [0, 0, 1]),
  side: camera([0.45, 1.6, 0.55], centre, [0, 0, 1]),
  top: camera([0.45, -0.3, 2.6], centre, [1, 0, 0]),
};
const orbit = new THREE.OrbitControls(views.orbit, canvas);
orbit.target.set(centre[0], centre[1], centre[2]);
orbit.update();
orbit.addEventListener('change', () => { state.dirty = true; });
window.addEventListener('resize', () => { state.dirty = true; });

const mat = (color, opts = {}) => new THREE.MeshLambertMaterial(Object.assign({ color }, opts));
function setPose(obj, p) {
  obj.position.set(p[0], p[1], p[2]);
  obj.quaternion.set(p[4], p[5], p[6], p[3]);
}
function addBox(spec, material) {
  const m = new THREE.Mesh(new THREE.BoxGeometry(spec.size[0], spec.size[1], spec.size[2]), material);
  m.position.set(spec.centre[0], spec.centre[1], spec.centre[2]);
  m.rotation.z = spec.yaw || 0;
  world.add(m);
  return m;
}

// A link: a cylinder from a to b (THREE's cylinders run along y).
const linkGeometry = new THREE.CylinderGeometry(0.045, 0.045, 1, 16);
const jointGeometry = new THREE.SphereGeometry(0.055, 16, 12);
const Y = new THREE.Vector3(0, 1, 0);
function placeLink(mesh, a, b) {
  const d = new THREE.Vector3().subVectors(b, a);
  const len = d.length();
  mesh.visible = len > 1e-4;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(Y, d.multiplyScalar(1 / len));
  mesh.scale.set(1, len, 1);
}

const robot = { arms: [], pads: [], commanded: null, adapted: null, arrows: [], handCommanded: [], handAdapted: [] };
// The paper's references: the operator's command as a green box, SEIKO's adaptation as a
// transparent one (the object in bimanual mode, each hand's pad in teleop).
function referenceBoxes(geometry) {
  const commanded = new THREE.Group();
  commanded.add(new THREE.Mesh(geometry, mat(0x2ecc40, { transparent: true, opacity: 0.35 })));
  commanded.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0x2ecc40 })));
  const adapted = new THREE.Group();
  adapted.add(new THREE.Mesh(geometry, mat(0xc8dcff, { transparent: true, opacity: 0.25, depthWrite: false })));
  adapted.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0xc8dcff })));
  world.add(commanded, adapted);
  commanded.visible = adapted.visible = false;
  return [commanded, adapted];
}
function buildScene(s) {
  for (const t of ['table']) if (s[t]) addBox(s[t], mat(0x6b5b45));
  for (const f of s.fixtures) addBox(f, mat(0x707a86));
  const armMat = [mat(0xe8e8e8), mat(0xd0d8e8)];
  for (let a = 0; a < 2; ++a) {
    const arm = { links: [], joints: [] };
    for (let j = 0; j <= s.joints; ++j) {
      const link = new THREE.Mesh(linkGeometry, armMat[a]);
      world.add(link);
      arm.links.push(link);
      if (j < s.joints) {
        const joint = new THREE.Mesh(jointGeometry, mat(0x3d4a5c));
        world.add(joint);
        arm.joints.push(joint);
      }
    }
    robot.arms.push(arm);
    const padGeometry = new THREE.BoxGeometry(s.pad_size[0], s.pad_size[1], s.pad_size[2]);
    const pad = new THREE.Mesh(padGeometry, mat(0x222222));
    world.add(pad);
    robot.pads.push(pad);
    const [handCommanded, handAdapted] = referenceBoxes(padGeometry);
    robot.handCommanded.push(handCommanded);
    robot.handAdapted.push(handAdapted);
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xff851b, 0.04, 0.025);
    world.add(arrow);
    robot.arrows.push(arrow);
  }
  const o = s.object_size;
  const box = new THREE.BoxGeometry(o[0], o[1], o[2]);
  [robot.commanded, robot.adapted] = referenceBoxes(box);
  buildTorqueBars(s);
}

function updateScene(f) {
  const base = state.scene.bases;
  for (const arm of f.arms) {
    const parts = robot.arms[arm.index];
    const points = [new THREE.Vector3(base[arm.index][0], base[arm.index][1], base[arm.index][2])];
    arm.joints.forEach((p, j) => {
      points.push(new THREE.Vector3(p[0], p[1], p[2]));
      setPose(parts.joints[j], p);
    });
    points.push(new THREE.Vector3(arm.hand[0], arm.hand[1], arm.hand[2]));
    for (let j = 0; j + 1 < points.length; ++j) placeLink(parts.links[j], points[j], points[j + 1]);
    setPose(robot.pads[arm.index], arm.hand);
    const teleop = f.mode === 'teleop' && arm.hand_commanded !== undefined;
    robot.handCommanded[arm.index].visible = robot.handAdapted[arm.index].visible = teleop;
    if (teleop) {
      setPose(robot.handCommanded[arm.index], arm.hand_commanded);
      setPose(robot.handAdapted[arm.index], arm.hand_adapted);
    }
  }
  if (f.object) {
    setPose(robot.commanded, f.object.commanded);
    setPose(robot.adapted, f.object.adapted);
    robot.commanded.visible = robot.adapted.visible = f.mode === 'bimanual';
  }
  (f.contacts || []).forEach((c, i) => {
    const v = new THREE.Vector3(c.force_W[0], c.force_W[1], c.force_W[2]);
    const n = v.length();
    const arrow = robot.arrows[i];
    arrow.visible = n > 0.5 && f.mode === 'bimanual';
    if (!arrow.visible) return;
    arrow.position.set(c.at[0], c.at[1], c.at[2]);
    arrow.setDirection(v.multiplyScalar(1 / n));
    arrow.setLength(Math.min(0.4, 0.004 * n), 0.04, 0.025);  // 4 mm per N
  });
}

// Orbit view on the left two thirds; front, side, top stacked on the right.
function layout() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const split = Math.round(w * 2 / 3), third = Math.round(h / 3);
  return {
    orbit: [0, 0, split, h], front: [split, 0, w - split, third],
    side: [split, third, w - split, third], top: [split, 2 * third, w - split, h - 2 * third],
  };
}
function render() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * renderer.getPixelRatio()) || canvas.height !== Math.round(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
  }
  renderer.setScissorTest(true);
  const rects = layout();
  const fixed = ['front', 'side', 'top'][state.rendered % 3];
  for (const [name, r] of Object.entries(rects)) {
    // Light: the orbit view every time, the fixed ones in turn (the scissor keeps the others).
    if (quality === 'light' && name !== 'orbit' && name !== fixed && state.rendered >= 3) continue;
    const [x, y, rw, rh] = r;
    renderer.setViewport(x, h - y - rh, rw, rh);
    renderer.setScissor(x, h - y - rh, rw, rh);
    views[name].aspect = rw / Math.max(rh, 1);
    views[name].updateProjectionMatrix();
    renderer.render(world, views[name]);
    const label = document.getElementById('label-' + name);
    label.style.left = (x + 6) + 'px';
    label.style.top = (y + 6) + 'px';
  }
  state.rendered++;
}
// Frames are applied here, the newest only, at most once per display frame: a page that draws
// slower than frames arrive drops frames instead of queueing them.
// The live device stream comes before the drawing: where the page's 60 Hz device timer runs late
// (a software renderer takes the CPU from the page's thread), the redraw rate halves, down to
// 2 per second, and it recovers by a fifth for every second without a late tick (handles.js).
const redraw = { minMs: quality === 'light' ? 1000 / 30 : 0, floorMs: quality === 'light' ? 1000 / 30 : 0, calmSince: 0 };
function deviceTimerLate(now) {
  redraw.minMs = Math.min(500, Math.max(2 * redraw.minMs, 1000 / 15));
  redraw.calmSince = now;
}
function deviceTimerOnTime(now) {
  if (now - redraw.calmSince < 1000) return;
  redraw.calmSince = now;
  redraw.minMs = Math.max(redraw.floorMs, 0.8 * redraw.minMs);
}
function animate() {
  requestAnimationFrame(animate);
  const f = state.pending;
  const t0 = performance.now();
  if (f) {
    state.pending = null;
    apply(f);
  }
  handlesAnimate();
  const t1 = performance.now();
  if (!state.dirty || t1 - (state.renderedAt || 0) < redraw.minMs) return;
  state.dirty = false;
  state.renderedAt = t1;
  render();
  // Smoothed costs (ms) of applying a frame and of drawing the four views, for the tests' report.
  state.applyMs = 0.9 * (state.applyMs || 0) + 0.1 * (t1 - t0);
  state.renderMs = 0.9 * (state.renderMs || 0) + 0.1 * (performance.now() - t1);
}
// The 3D scene takes every frame; the panels (text, bars, charts: the DOM's repaint is what costs
// in software rendering) are redrawn at most 10 times a second.
function apply(f) {
  state.frame = f;
  if (f.arms.length) updateScene(f);
  handlesFrame(f);
  sampleCharts(f);
  const now = performance.now();
  if (now - (state.panelsAt || 0) >= 100) {
    state.panelsAt = now;
    updateTorques(f);
    updateText(f);
    drawChart(charts.shoulder);
    drawChart(charts.gap);
  }
  state.dirty = true;
}

// ---- panels --------------------------------------------------------------------------------
const bars = [];
function buildTorqueBars(s) {
  const box = document.getElementById('torques');
  box.textContent = '';
  for (let a = 0; a < 2; ++a) {
    for (let j = 0; j < s.joints; ++j) {
      const row = document.createElement('div');
      row.className = 'bar';
      const name = document.createElement('span');
      name.className = 'name';
      name.textContent = (a === 0 ? 'L' : 'R') + (j + 1);
      const track = document.createElement('span');
      track.className = 'track';
      const fill = document.createElement('span');
      fill.className = 'fill';
      const tick = document.createElement('span');
      tick.className = 'tick';
      track.append(fill, tick);
      row.append(name, track);
      box.append(row);
      bars.push({ fill, tick });
    }
  }
}
function updateTorques(f) {
  const act = state.scene.tau_actuator;
  for (const arm of f.arms) {
    arm.tau.forEach((t, j) => {
      const b = bars[arm.index * state.scene.joints + j];
      const configured = state.scene.torque_limit_ratio[arm.index * state.scene.joints + j] * arm.tau_limit[j];
      const ratio = Math.abs(t) / act[j], limit = configured / act[j];
      b.fill.style.width = Math.min(100, 100 * ratio) + '%';
      b.fill.className = 'fill' + (ratio >= limit * 0.999 ? ' over' : ratio > 0.8 * limit ? ' hot' : '');
      b.tick.style.left = Math.min(100, 100 * limit) + '%';
    });
  }
}

function fmt(v, d = 3) { return Number(v).toFixed(d); }
function updateText(f) {
  document.getElementById('mode').textContent = f.mode || '-';
  document.querySelectorAll('button[data-mode]').forEach((b) => b.classList.toggle('active', b.dataset.mode === f.mode));
  const o = f.object;
  if (o) {
    const gap = Math.hypot(o.commanded[0] - o.adapted[0], o.commanded[1] - o.adapted[1], o.commanded[2] - o.adapted[2]);
    document.getElementById('object').textContent =
      `commanded (${fmt(o.commanded[0])}, ${fmt(o.commanded[1])}, ${fmt(o.commanded[2])}) m; ` +
      `adapted (${fmt(o.adapted[0])}, ${fmt(o.adapted[1])}, ${fmt(o.adapted[2])}) m; gap ${fmt(1000 * gap, 1)} mm; mu ${fmt(o.mu, 2)}`;
  }
  const s = f.seiko;
  document.getElementById('seiko').textContent = s
    ? `solve ${fmt(s.solve_time_us, 0)} us, ${s.iterations} iterations, ${s.active_constraints} active constraints, ` +
      `residual ${s.equilibrium_residual.toExponential(1)}, status ${s.status === 0 ? 'solved' : s.status}, ` +
      `failures in a row ${s.consecutive_failures}`
    : 'no SEIKO status (not running)';
  const faults = document.getElementById('faults');
  faults.classList.toggle('hidden', !f.faults.length);
  faults.textContent = f.faults.length ? 'FAULT (latched; reset to leave): ' + f.faults.join('; ') : '';
  const events = f.events.join('\n');
  if (events !== state.eventsShown) {  // rebuilt only when it changes
    // The validator passes a mode request the state machine may still refuse: show that too.
    const newest = f.events[f.events.length - 1];
    if (state.eventsShown && newest && newest.endsWith(' refused')) showVerdict('not applied: ' + newest, false);
    state.eventsShown = events;
    const ev = document.getElementById('events');
    ev.textContent = '';
    for (const e of f.events.slice().reverse()) {
      const li = document.createElement('li');
      li.textContent = e;
      ev.append(li);
    }
  }
  const b = f.bridge;
  document.getElementById('bridge').textContent =
    `console: ${b.pages} page(s), ${b.accepted} page commands passed, ${b.refused_total} refused` +
    (f.loop ? `; controller: ${f.loop.commands_accepted} accepted, ${f.loop.commands_rejected} rejected, cycle ${fmt(f.loop.cycle_time_us, 0)} us` : '');
}

// Strip charts: the last 10 s.
const charts = { shoulder: { data: [[], []], max: 1.1, canvas: 'chart-shoulder', limit: 1 }, gap: { data: [[]], max: 50, canvas: 'chart-gap' } };
function pushChart(c, values) {
  values.forEach((v, i) => { c.data[i].push(v); if (c.data[i].length > 300) c.data[i].shift(); });
}
function drawChart(c) {
  const el = document.getElementById(c.canvas), g = el.getContext('2d');
  g.clearRect(0, 0, el.width, el.height);
  const top = Math.max(c.max, ...c.data.flat()) * 1.05;
  if (c.limit) {
    g.strokeStyle = '#e0453a';
    g.beginPath();
    const y = el.height * (1 - c.limit / top);
    g.moveTo(0, y); g.lineTo(el.width, y); g.stroke();
  }
  const colors = ['#4a90d9', '#e8a33d'];
  c.data.forEach((series, i) => {
    g.strokeStyle = colors[i];
    g.beginPath();
    series.forEach((v, k) => {
      const x = el.width * k / 300, y = el.height * (1 - v / top);
      if (k) g.lineTo(x, y); else g.moveTo(x, y);
    });
    g.stroke();
  });
}
function sampleCharts(f) {
  const n = state.scene.joints, ratio = state.scene.torque_limit_ratio;
  pushChart(charts.shoulder, f.arms.map((a) => Math.abs(a.tau[1]) / (ratio[a.index * n + 1] * a.tau_limit[1])));
  if (f.object) {
    const o = f.object;
    pushChart(charts.gap, [1000 * Math.hypot(o.commanded[0] - o.adapted[0], o.commanded[1] - o.adapted[1], o.commanded[2] - o.adapted[2])]);
  }
}

// ---- the link to the console ---------------------------------------------------------------
function send(msg, withId = true) {
  if (!state.socket || state.socket.readyState !== WebSocket.OPEN) return;
  if (withId) msg.id = 'p' + state.nextId++;
  state.socket.send(JSON.stringify(msg));
}
function showVerdict(text, ok) {
  const v = document.getElementById('verdict');
  v.textContent = text;
  v.className = 'verdict ' + (ok ? 'ok' : 'bad');
}
function onMessage(m) {
  if (m.type === 'scene') {
    if (!state.scene) buildScene(m);
    state.scene = m;
  } else if (m.type === 'frame' && state.scene) {
    state.frames++;
    state.pending = m;
  } else if (m.type === 'control') {
    showControl(m.state);
  } else if (m.type === 'verdict') {
    showVerdict(m.accepted ? 'accepted' : 'rejected: ' + m.text, m.accepted);
  } else if (m.type === 'refused' && m.reason.startsWith('device:')) {
    handlesRefused(m);  // the handles' panel shows it (60 states a second would flood the verdict)
  } else if (m.type === 'refused') {
    showVerdict(`refused (${m.kind}): ${m.reason}`, false);
  }
}
// One page controls the robot, the others watch. A page asks for control when it connects and
// finds nobody in control; later, when control comes free, only when its operator asks.
function showControl(s) {
  if (s === 'free' && state.firstControl) send({ op: 'control' }, false);
  state.firstControl = false;
  state.control = s;
  const el = document.getElementById('control');
  el.textContent = { yours: 'you control', watching: 'watching: another page controls', free: 'nobody controls' }[s];
  el.className = 'control ' + s;
  document.getElementById('take-control').classList.toggle('hidden', s !== 'free');
}
function connect() {
  const link = document.getElementById('link');
  const ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host +
    '/ws?token=' + encodeURIComponent(token));
  state.socket = ws;
  state.firstControl = true;
  ws.onopen = () => { link.textContent = 'connected'; link.className = 'link up'; };
  ws.onmessage = (e) => onMessage(JSON.parse(e.data));
  ws.onclose = () => {
    link.textContent = token ? 'disconnected (retrying)' : 'no token: open the URL bimanual_console printed';
    link.className = 'link down';
    state.control = 'free';
    setTimeout(connect, 1000);
  };
}
document.getElementById('take-control').addEventListener('click', () => send({ op: 'control' }, false));
document.querySelectorAll('button[data-mode]').forEach((b) => b.addEventListener('click', () => send({ op: 'mode', mode: b.dataset.mode })));
document.getElementById('reset').addEventListener('click', () => send({ op: 'reset' }));
let lastFrames = 0, lastRendered = 0;
setInterval(() => {
  state.fps = state.frames - lastFrames;
  state.rps = state.rendered - lastRendered;
  lastFrames = state.frames;
  lastRendered = state.rendered;
  document.getElementById('rate').textContent = `${state.fps} frames/s, ${state.rps} redraws/s` +
    (quality === 'light' ? ' (light quality: software rendering)' : '');
}, 1000);
// After every script of the page (handles.js) has loaded.
window.addEventListener('load', () => {
  connect();
  animate();
});
