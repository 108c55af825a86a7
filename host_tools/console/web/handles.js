// The operator's two 6-DoF handles (docs/console.md, "Driving the robot"): each is a Sigma.7 as
// the controller sees it (bimanual_fw --haptic dds). The page sends every handle's state 60 times
// a second in the device frame D of the scene's mapping; the controller's operator mapping (eq. 6),
// clutch and force feedback do the rest, exactly as with a Sigma.7. Inputs:
//   mouse (orbit view): drag a handle sphere to move it in the horizontal plane (Alt: along x or
//     y only, whichever the drag is more along), Ctrl+drag to move it up and down, Shift+drag to
//     turn it;
//   keyboard: 1 / 2 select the left / right handle; W/S (x), A/D (y), R/F (z) move it, with Shift
//     they turn it about those axes; Space held is the clutch;
//   a gamepad (the browser's Gamepad API): left stick x/y, right stick z and yaw, button A clutch.
// In twist mode a released handle springs back to the centre of the workspace (as the Sigma.7's
// centring spring brings it back): a displacement commands a velocity. In pose mode it stays.
'use strict';

const handles = {
  selected: 1,  // the key and gamepad input's handle
  dev: [0, 1].map(() => ({
    offset: new THREE.Vector3(), rot: new THREE.Quaternion(), clutch: false, clutchKey: false,
    dragging: false, keys: new Set(), pD: null, sentAt: 0, link: 'waiting', mesh: null, arrow: null, ring: null,
  })),
  seq: 0,
  // The device stream's stalls: [page time s, gap ms] of each send more than 50 ms after the
  // last (the controller holds after its link age, 100 ms); the last 20, for the tests' reports.
  stalls: [], lastTick: 0,
};
window.consoleHandles = handles;  // read and driven by the browser tests

const kSendHz = 60, kReturnTime = 0.1, kKeySpeed = 0.05, kKeyTurn = 0.6;  // s, m/s, rad/s

function mapping(h) { return state.scene.devices.mapping[h]; }
// The device's command modes now (the controller's, in each frame), else the configured ones.
function modes(h) {
  const f = state.frame;
  return (f && f.object && f.object.command_modes && f.object.command_modes[h]) || mapping(h);
}
function radius() { return 0.9 * state.scene.devices.workspace_radius; }
function quat(q) { return new THREE.Quaternion(q[1], q[2], q[3], q[0]); }
function partIsTwist(h) { const m = modes(h); return { t: m.translation === 'twist', r: m.rotation === 'twist' }; }

// Where a handle is drawn: on the body it moves (the object's command for the bimanual device in
// bimanual mode, else its hand), displaced by the handle's offset.
function anchor(h) {
  const f = state.frame;
  if (!f) return new THREE.Vector3();
  if (f.mode === 'bimanual' && f.object && h === state.scene.devices.bimanual_device) {
    const c = f.object.commanded;
    return new THREE.Vector3(c[0], c[1], c[2]);
  }
  const arm = f.arms.find((a) => a.index === h);
  return arm ? new THREE.Vector3(arm.hand[0], arm.hand[1], arm.hand[2]) : new THREE.Vector3();
}
function handlePosition(h) { return anchor(h).add(handles.dev[h].offset); }

function buildHandles() {
  const colors = [0x39cccc, 0xf012be];
  handles.dev.forEach((d, h) => {
    d.mesh = new THREE.Group();
    d.mesh.add(new THREE.Mesh(new THREE.SphereGeometry(0.018, 16, 12), mat(colors[h])));
    d.mesh.add(new THREE.AxesHelper(0.05));
    d.ring = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.IcosahedronGeometry(radius() / 0.9, 1)),
      new THREE.LineBasicMaterial({ color: colors[h], transparent: true, opacity: 0.35 }));
    d.arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xffdc00, 0.02, 0.012);
    world.add(d.mesh, d.ring, d.arrow);
  });
  renderer.compile(world, views.orbit);  // now, not when an arrow first shows (a stall)
}

// The handle's state in D: p_D = nominal + R_W_D^T offset_W, R_D = R_W_D^T rot_W R_W_D R_nominal.
function deviceState(h, dt) {
  const d = handles.dev[h], m = mapping(h);
  const R = quat(m.R_W_D), Rt = R.clone().inverse(), nom = m.nominal_D;
  const p = d.offset.clone().applyQuaternion(Rt).add(new THREE.Vector3(nom[0], nom[1], nom[2]));
  const q = Rt.clone().multiply(d.rot).multiply(R).multiply(quat(nom.slice(3))).normalize();
  const v = d.pD && dt > 0 ? p.clone().sub(d.pD).multiplyScalar(1 / dt) : new THREE.Vector3();
  d.pD = p;
  return { position: p.toArray(), orientation: [q.w, q.x, q.y, q.z], velocity: v.toArray(), angular_velocity: [0, 0, 0] };
}

// A late tick of the device timer (its period is 17 ms) slows the redraws (console.js).
function noteStall(now) {
  const gap = handles.lastTick ? now - handles.lastTick : 0;
  handles.lastTick = now;
  if (gap > 40) deviceTimerLate(now);
  else deviceTimerOnTime(now);
  if (gap <= 50) return;
  handles.stalls.push([+(now / 1000).toFixed(2), Math.round(gap)]);
  if (handles.stalls.length > 20) handles.stalls.shift();
}

function sendDevices() {
  // Not before the page has settled (its first second of redraws): its start stalls a
  // software-rendered page for more than the controller's link age, which would hold the devices
  // before they were ever used.
  if (!state.scene || !state.scene.devices || state.control !== 'yours' || state.rendered < 30) {
    handles.lastTick = 0;
    return;
  }
  const now = performance.now();
  noteStall(now);
  handles.dev.forEach((d, h) => {
    const dt = d.sentAt ? (now - d.sentAt) / 1000 : 0;
    d.sentAt = now;
    const s = deviceState(h, dt);
    send(Object.assign({ op: 'device', hand: h === 0 ? 'left' : 'right', clutch: d.clutch || d.clutchKey }, s), false);
    handles.seq++;
  });
}

function clampOffset(d) {
  if (d.offset.length() > radius()) d.offset.setLength(radius());
  const angle = 2 * Math.acos(Math.min(1, Math.abs(d.rot.w)));
  if (angle > 0.6) d.rot.slerp(new THREE.Quaternion(), 1 - 0.6 / angle);  // the wrist's range
}

// Keys, the gamepad and the spring back, once per display frame.
const keyAxes = { KeyW: [0, 1], KeyS: [0, -1], KeyA: [1, 1], KeyD: [1, -1], KeyR: [2, 1], KeyF: [2, -1] };
let lastStep = 0;
function stepHandles() {
  const now = performance.now(), dt = lastStep ? Math.min(0.1, (now - lastStep) / 1000) : 0;
  lastStep = now;
  const pads = navigator.getGamepads ? Array.from(navigator.getGamepads()).filter((g) => g) : [];
  handles.dev.forEach((d, h) => {
    let held = d.dragging;
    for (const k of d.keys) {
      const [axis, sign] = keyAxes[k.code];
      const e = new THREE.Vector3().setComponent(axis, sign);
      if (k.shift) d.rot.premultiply(new THREE.Quaternion().setFromAxisAngle(e, kKeyTurn * dt));
      else d.offset.addScaledVector(e, kKeySpeed * dt);
      held = true;
    }
    if (pads.length && h === handles.selected) {
      const g = pads[0], dz = (v) => (Math.abs(v) > 0.1 ? v : 0);
      const a = g.axes.map(dz);
      if (a.some((v) => v)) {
        d.offset.set(-(a[1] || 0), -(a[0] || 0), -(a[3] || 0)).multiplyScalar(radius());
        d.rot.setFromAxisAngle(new THREE.Vector3(0, 0, 1), -0.5 * (a[2] || 0));
        held = true;
      }
      d.clutch = !!(g.buttons[0] && g.buttons[0].pressed);
    }
    const twist = partIsTwist(h);
    if (!held && dt > 0) {  // the centring spring of twist-mode parts
      const k = Math.exp(-dt / kReturnTime);
      if (twist.t) d.offset.multiplyScalar(k);
      if (twist.r) d.rot.slerp(new THREE.Quaternion(), 1 - k);
      if (d.offset.length() < 1e-4) d.offset.set(0, 0, 0);
    }
    clampOffset(d);
  });
}

function drawHandles() {
  if (!handles.dev[0].mesh) return;
  const f = state.frame;
  handles.dev.forEach((d, h) => {
    const p = handlePosition(h);
    d.mesh.position.copy(p);
    d.mesh.quaternion.copy(d.rot);
    d.ring.position.copy(anchor(h));
    d.ring.visible = d.dragging || d.keys.size > 0 || h === handles.selected;
    const fb = f && f.devices && f.devices[h];
    d.link = fb ? fb.link : 'waiting';
    const force = fb ? new THREE.Vector3(fb.force_W[0], fb.force_W[1], fb.force_W[2]) : new THREE.Vector3();
    const n = force.length();
    d.arrow.visible = n > 0.2;
    if (d.arrow.visible) {
      d.arrow.position.copy(p);
      d.arrow.setDirection(force.multiplyScalar(1 / n));
      d.arrow.setLength(Math.min(0.2, 0.01 * n), 0.02, 0.012);  // 1 cm per N
    }
  });
}

function updateDevicePanel() {
  const el = document.getElementById('devices');
  if (!el || !state.scene || !state.scene.devices) return;
  const names = ['left', 'right'];
  el.textContent = state.control === 'watching' ? 'another page drives the devices' : handles.dev.map((d, h) => {
    const m = modes(h), fb = state.frame && state.frame.devices && state.frame.devices[h];
    const force = fb ? Math.hypot(...fb.force_W).toFixed(1) : '-';
    const hint = d.link === 'lost' ? ' (holding: link lost)' : d.link === 're-engage clutch' ? ' (press and release Space)' : '';
    return `${h === handles.selected ? '>' : ' '} ${names[h]}: link ${d.link}${hint}, ${m.translation}/${m.rotation}, ` +
      `offset ${(1000 * d.offset.length()).toFixed(0)} mm, feedback ${force} N${d.clutch || d.clutchKey ? ', clutch' : ''}`;
  }).join('\n');
  document.querySelectorAll('#device-modes button').forEach((b) => {
    const m = modes(Number(b.dataset.hand));
    b.textContent = `${b.dataset.hand === '0' ? 'left' : 'right'} ${b.dataset.part}: ${m[b.dataset.part]}`;
  });
}

// The pose/twist toggles (the paper's hybrid): each click switches one part of one device; the
// controller re-anchors it, so nothing moves at the switch.
document.querySelectorAll('#device-modes button').forEach((b) => b.addEventListener('click', () => {
  if (!state.scene || !state.scene.devices) return;
  const h = Number(b.dataset.hand), m = Object.assign({}, modes(h));
  m[b.dataset.part] = m[b.dataset.part] === 'twist' ? 'pose' : 'twist';
  send({ op: 'modes', hand: h === 0 ? 'left' : 'right', rotation: m.rotation, translation: m.translation });
}));

// ---- mouse: pick and drag in the orbit view -------------------------------------------------
const raycaster = new THREE.Raycaster();
function orbitRay(e) {
  const r = canvas.getBoundingClientRect(), [x, y, w, h] = layout().orbit;
  const cx = e.clientX - r.left - x, cy = e.clientY - r.top - y;
  if (cx < 0 || cy < 0 || cx > w || cy > h) return null;
  raycaster.setFromCamera(new THREE.Vector2(2 * cx / w - 1, 1 - 2 * cy / h), views.orbit);
  return raycaster.ray;
}
let drag = null;
canvas.addEventListener('pointerdown', (e) => {
  const ray = orbitRay(e);
  if (!ray || !handles.dev[0].mesh) return;
  raycaster.ray.copy(ray);
  const hit = raycaster.intersectObjects(handles.dev.map((d) => d.mesh.children[0]))[0];
  if (!hit) return;
  const h = handles.dev.findIndex((d) => d.mesh.children[0] === hit.object);
  const d = handles.dev[h];
  const p = handlePosition(h);
  // Plain: the horizontal plane through the handle; Ctrl: the vertical plane facing the camera.
  const normal = e.ctrlKey ? views.orbit.getWorldDirection(new THREE.Vector3()).setZ(0).normalize() : new THREE.Vector3(0, 0, 1);
  drag = { h, plane: new THREE.Plane().setFromNormalAndCoplanarPoint(normal, p), start: null, offset0: d.offset.clone(),
           rot0: d.rot.clone(), x0: e.clientX, y0: e.clientY, turn: e.shiftKey, vertical: e.ctrlKey };
  drag.start = ray.intersectPlane(drag.plane, new THREE.Vector3()) || p;
  d.dragging = true;
  handles.selected = h;
  orbit.enabled = false;  // the handle, not the camera
  canvas.setPointerCapture(e.pointerId);
  e.preventDefault();
}, true);
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return;
  const d = handles.dev[drag.h];
  if (drag.turn) {
    const cam = views.orbit, up = cam.up.clone(), right = new THREE.Vector3().crossVectors(cam.getWorldDirection(new THREE.Vector3()), up).normalize();
    d.rot.copy(drag.rot0)
      .premultiply(new THREE.Quaternion().setFromAxisAngle(up, 0.01 * (e.clientX - drag.x0)))
      .premultiply(new THREE.Quaternion().setFromAxisAngle(right, 0.01 * (e.clientY - drag.y0)));
  } else {
    const ray = orbitRay(e);
    const p = ray && ray.intersectPlane(drag.plane, new THREE.Vector3());
    if (!p) return;
    const delta = p.sub(drag.start);
    if (drag.vertical) delta.set(0, 0, delta.z);
    else if (e.altKey) delta.set(Math.abs(delta.x) >= Math.abs(delta.y) ? delta.x : 0, Math.abs(delta.x) >= Math.abs(delta.y) ? 0 : delta.y, 0);
    d.offset.copy(drag.offset0).add(delta);
  }
  clampOffset(d);
  state.dirty = true;
});
function endDrag() {
  if (!drag) return;
  handles.dev[drag.h].dragging = false;
  drag = null;
  orbit.enabled = true;
}
canvas.addEventListener('pointerup', endDrag);
canvas.addEventListener('pointercancel', endDrag);

// ---- keyboard -------------------------------------------------------------------------------
window.addEventListener('keydown', (e) => {
  if (e.code === 'Digit1' || e.code === 'Digit2') handles.selected = e.code === 'Digit1' ? 0 : 1;
  else if (e.code === 'Space') handles.dev[handles.selected].clutchKey = true;
  else if (keyAxes[e.code]) {
    const keys = handles.dev[handles.selected].keys;
    for (const k of keys) if (k.code === e.code) keys.delete(k);
    keys.add({ code: e.code, shift: e.shiftKey });
  } else return;
  e.preventDefault();
});
window.addEventListener('keyup', (e) => {
  for (const d of handles.dev) {
    if (e.code === 'Space') d.clutchKey = false;
    for (const k of d.keys) if (k.code === e.code) d.keys.delete(k);
  }
});
window.addEventListener('blur', () => handles.dev.forEach((d) => { d.keys.clear(); d.clutchKey = false; }));

// For the browser tests: the client pixel of a point `d_W` (m) away from a handle, in the orbit view.
handles.screen = (h, d_W = [0, 0, 0]) => {
  const p = handlePosition(h).add(new THREE.Vector3(d_W[0], d_W[1], d_W[2])).project(views.orbit);
  const r = canvas.getBoundingClientRect(), [x, y, w, hh] = layout().orbit;
  return { x: r.left + x + (p.x + 1) / 2 * w, y: r.top + y + (1 - p.y) / 2 * hh };
};
handles.offset = (h) => handles.dev[h].offset.toArray();

// Hooks of console.js: every frame (the anchors move) and every display frame (the inputs).
function handlesFrame() {
  if (!handles.dev[0].mesh && state.scene && state.scene.devices) buildHandles();
  drawHandles();
}
let drawnPose = '';
function handlesAnimate() {
  if (!handles.dev[0].mesh) return;
  stepHandles();
  const pose = handles.dev.map((d) => d.offset.toArray().concat(d.rot.toArray()).map((v) => v.toFixed(4))).join();
  if (pose === drawnPose) return;  // nothing moved: no redraw (software rendering is costly)
  drawnPose = pose;
  drawHandles();
  state.dirty = true;
}
function handlesRefused(m) {
  handles.lastRefusal = m.reason;
}
setInterval(sendDevices, 1000 / kSendHz);
setInterval(updateDevicePanel, 200);
