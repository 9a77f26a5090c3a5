// rb5 station page: talks to the station over one WebSocket (/ws). The station checks every
// right itself; this page only hides what the user may not do.
'use strict';

const $ = (id) => document.getElementById(id);
const st = {
  ws: null, me: null, link: null, robots: [], selected: null, log: [],
  inputT: 0,  // wall-clock ms of the last input event (sent with drive: latency in the log)
  keys: new Set(), stick: null, gamepad: null, driving: false, helpSeen: new Set(),
  titleTimer: null,
  maps: new Map(),  // robot id -> Map of 'x,y,cell' -> {x, y, cell_m, image}: the explored grid
  mapBounds: null,  // [minx, miny, maxx, maxy] of every tile
};

// ---------- login
async function whoAmI() {
  const r = await fetch('/api/me', { credentials: 'same-origin' });
  return r.ok ? r.json() : null;
}

async function login(user, password) {
  const r = await fetch('/api/login', {
    method: 'POST', credentials: 'same-origin',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ user, password }),
  });
  const body = await r.json().catch(() => ({}));
  if (!r.ok) throw new Error(body.error || ('HTTP ' + r.status));
  return body;
}

$('login-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  try {
    await login($('login-user').value, $('login-password').value);
    $('login-dialog').close();
    $('login-error').textContent = '';
    start();
  } catch (err) {
    $('login-error').textContent = err.message;
  }
});
$('login-open').onclick = () => $('login-dialog').showModal();
$('logout').onclick = async () => {
  await fetch('/api/logout', { method: 'POST', credentials: 'same-origin' });
  location.reload();
};

// ---------- the WebSocket
function send(message) {
  if (st.ws && st.ws.readyState === WebSocket.OPEN) st.ws.send(JSON.stringify(message));
}

function connect() {
  const proto = location.protocol === 'https:' ? 'wss://' : 'ws://';
  const ws = new WebSocket(proto + location.host + '/ws');
  st.ws = ws;
  ws.onopen = () => { $('connection').textContent = 'online'; $('connection').className = 'good'; };
  ws.onclose = () => {
    $('connection').textContent = 'offline'; $('connection').className = 'bad';
    setTimeout(() => { if (st.ws === ws) start(); }, 1500);
  };
  ws.onmessage = (e) => {
    let m;
    try { m = JSON.parse(e.data); } catch { return; }
    if (m.type === 'hello') onHello(m);
    else if (m.type === 'state') onState(m);
    else if (m.type === 'event') onEvent(m.event);
    else if (m.type === 'map_tiles') onMapTiles(m);
    else if (m.type === 'error') showStatus('refused: ' + m.error, true);
    else if (m.type === 'result' && m.command !== 'drive') showStatus(m.command + ' sent');
  };
}

async function start() {
  st.me = await whoAmI();
  if (!st.me) { $('login-dialog').showModal(); return; }
  $('who').textContent = st.me.user ? st.me.user + ' (' + st.me.right + ')' : 'watching (not logged in)';
  $('login-open').hidden = !!st.me.user;
  $('logout').hidden = !st.me.user;
  connect();
}

function onHello(m) {
  st.link = m.link;
  const hz = m.link.drive_rate_hz;
  let text = 'drive ' + hz.toFixed(2) + ' Hz over ' + (m.link.radio === 'lora' ? 'LoRa' : 'Wi-Fi (UDP)');
  if (m.link.lora) {
    text += ' · SF' + m.link.lora.sf + '/' + m.link.lora.bw_khz + ' · drive frame ' +
      m.link.lora.drive_frame_ms.toFixed(1) + ' ms on air, ' + Math.round(m.link.lora.drive_share * 100) + ' % of the channel';
  }
  $('link-budget').textContent = text;
  $('drive-rate').textContent = hz.toFixed(2) + ' Hz';
  if (st.selected === null && m.robots.length) st.selected = m.robots[0];
  for (const b of document.querySelectorAll('.controls button, #estop-all')) b.disabled = !m.can_drive;
  restartDriveLoop();
}

// ---------- robots table
function fmt(v, unit, digits = 0) { return v === null || v === undefined ? '–' : Number(v).toFixed(digits) + unit; }

function onState(m) {
  st.robots = m.robots;
  const body = document.querySelector('#robots tbody');
  body.textContent = '';
  const lora = !!(st.link && st.link.radio === 'lora');
  for (const r of m.robots) {
    const tr = document.createElement('tr');
    tr.dataset.robot = r.id;
    if (r.id === st.selected) tr.classList.add('selected');
    if (r.help_active) tr.classList.add('help');
    const heard = r.last_heard_s === null ? 'never' : r.last_heard_s.toFixed(1) + ' s ago';
    const estop = r.estop_latched ? 'LATCHED' : (r.estop_pending ? 'sending…' : 'off');
    const cells = [
      r.id, r.state, estop, (r.link_lost ? 'LOST · ' : '') + heard,
      // RSSI and SNR exist on LoRa only (over UDP the robot reports zeros).
      lora ? fmt(r.uplink_rssi_dbm, ' dBm') + ' / ' + fmt(r.uplink_snr_db, ' dB') + ' · ' +
        fmt(r.downlink_rssi_dbm, ' dBm') + ' / ' + fmt(r.downlink_snr_db, ' dB') : 'n/a (Wi-Fi)',
      'up ' + fmt(r.uplink_lost, '') + ' · down ' + r.downlink_lost_of_100 + '/100',
      r.battery_percent === undefined ? '–' : r.battery_percent + ' % (' + fmt(r.battery_v, ' V', 1) + ')',
      // The robot's estimate of its boundary V, not the simulator's truth (docs/station.md).
      fmt(r.coverage_percent, ' %', 1) +
        (r.map_free_m2 === null || r.map_free_m2 === undefined ? '' : ' · ' + fmt(r.map_free_m2, ' m²')),
      r.driver || '–',
    ];
    cells.forEach((c, i) => {
      const td = document.createElement('td');
      td.textContent = c;
      if (i === 1) td.className = 'state-' + r.state;
      if (i === 2) { td.className = r.estop_latched ? 'latched' : ''; td.dataset.estop = r.estop_latched ? 'latched' : 'off'; }
      if (i === 3 && (r.link_lost || r.last_heard_s === null)) td.className = 'stale';
      tr.appendChild(td);
    });
    const td = document.createElement('td');
    const b = document.createElement('button');
    b.textContent = r.id === st.selected ? 'selected' : 'select';
    b.onclick = () => { st.selected = r.id; onState({ robots: st.robots }); };
    td.appendChild(b);
    tr.appendChild(td);
    body.appendChild(tr);
  }
  const sel = selectedRobot();
  $('drive-robot').textContent = sel ? 'robot ' + sel.id + (sel.driver ? ' (driven by ' + sel.driver + ')' : '') : '(select a robot)';
  updateHelp();
  drawMap();
}

function selectedRobot() { return st.robots.find((r) => r.id === st.selected) || null; }

// ---------- help alert: banner, sound, notification, title
function updateHelp() {
  const asking = st.robots.filter((r) => r.help_active);
  const banner = $('help-banner');
  if (!asking.length) {
    banner.hidden = true;
    if (st.titleTimer) { clearInterval(st.titleTimer); st.titleTimer = null; document.title = 'rb5 station'; }
    return;
  }
  banner.hidden = false;
  banner.textContent = '';
  for (const r of asking) {
    const last = r.help[r.help.length - 1];
    const span = document.createElement('span');
    span.textContent = 'HELP: robot ' + r.id + ' asks for a person (' + (last ? last.reason.replace('_', ' ') : '?') + ') ';
    banner.appendChild(span);
    const take = document.createElement('button');
    take.textContent = 'take over robot ' + r.id;
    take.onclick = () => { st.selected = r.id; send({ type: 'take_over', robot: r.id }); };
    banner.appendChild(take);
    const seen = document.createElement('button');
    seen.textContent = 'seen';
    seen.onclick = () => send({ type: 'ack_help', robot: r.id });
    banner.appendChild(seen);
  }
  if (!st.titleTimer) {
    let on = false;
    st.titleTimer = setInterval(() => {
      on = !on;
      document.title = on ? '⚠ HELP: robot ' + asking.map((r) => r.id).join(', ') : 'rb5 station';
    }, 700);
  }
}

function alertHelp(event) {
  try {
    const ctx = new (window.AudioContext || window.webkitAudioContext)();
    for (let i = 0; i < 3; ++i) {
      const o = ctx.createOscillator();
      const g = ctx.createGain();
      o.frequency.value = 880;
      o.connect(g); g.connect(ctx.destination);
      g.gain.value = 0.2;
      o.start(ctx.currentTime + i * 0.35);
      o.stop(ctx.currentTime + i * 0.35 + 0.2);
    }
  } catch { /* no audio */ }
  if ('Notification' in window) {
    const show = () => new Notification('rb5: robot ' + event.robot + ' needs help', { body: event.reason });
    if (Notification.permission === 'granted') show();
    else if (Notification.permission !== 'denied') Notification.requestPermission().then((p) => { if (p === 'granted') show(); });
  }
}

// ---------- log
function onEvent(e) {
  st.log.push(e);
  if (st.log.length > 500) st.log.shift();
  const li = document.createElement('li');
  const when = e.time ? new Date(e.time * 1000).toLocaleTimeString() : e.t_s.toFixed(1) + ' s';
  const rest = Object.entries(e).filter(([k]) => !['t_s', 'time', 'event', 'seq'].includes(k))
    .map(([k, v]) => k + '=' + (typeof v === 'object' ? JSON.stringify(v) : v)).join(' ');
  li.textContent = when + ' ' + e.event + ' ' + rest;
  const log = $('log');
  log.insertBefore(li, log.firstChild);
  while (log.children.length > 300) log.removeChild(log.lastChild);
  if (e.event === 'help_request' && !st.helpSeen.has(e.seq)) { st.helpSeen.add(e.seq); alertHelp(e); }
}

// ---------- map
// Each tile (16 x 16 cells) becomes a 16 x 16 pixel image once, drawn scaled on every redraw.
const cellColours = [null, [224, 242, 241, 255], [69, 90, 100, 255]];  // unknown, free, occupied
function onMapTiles(m) {
  if (!st.maps.has(m.robot)) st.maps.set(m.robot, new Map());
  const tiles = st.maps.get(m.robot);
  for (const t of m.tiles) {
    if (typeof t.cells !== 'string' || t.cells.length !== 256) continue;
    const image = new ImageData(16, 16);
    for (let i = 0; i < 256; i++) {
      const c = cellColours[t.cells.charCodeAt(i) - 48];
      if (!c) continue;
      const row = 15 - Math.floor(i / 16), col = i % 16;  // the image's row 0 is the tile's top
      image.data.set(c, (row * 16 + col) * 4);
    }
    const canvas = document.createElement('canvas');
    canvas.width = 16; canvas.height = 16;
    canvas.getContext('2d').putImageData(image, 0, 0);
    tiles.set(t.x + ',' + t.y + ',' + t.cell_m, { x: t.x, y: t.y, cell_m: t.cell_m, image: canvas });
    const side = 16 * t.cell_m;
    const b = st.mapBounds || [t.x, t.y, t.x + side, t.y + side];
    st.mapBounds = [Math.min(b[0], t.x), Math.min(b[1], t.y), Math.max(b[2], t.x + side), Math.max(b[3], t.y + side)];
  }
  drawMap();
}

function mapView() {
  const pts = [];
  for (const r of st.robots) {
    for (const p of r.track) pts.push(p);
    for (const h of r.help) pts.push([h.x, h.y]);
  }
  if (st.mapBounds) pts.push([st.mapBounds[0], st.mapBounds[1]], [st.mapBounds[2], st.mapBounds[3]]);
  let minx = -5, maxx = 5, miny = -5, maxy = 5;
  for (const [x, y] of pts) { minx = Math.min(minx, x); maxx = Math.max(maxx, x); miny = Math.min(miny, y); maxy = Math.max(maxy, y); }
  const c = $('map');
  const pad = 20;
  const scale = Math.min((c.width - 2 * pad) / (maxx - minx), (c.height - 2 * pad) / (maxy - miny));
  return {
    scale,
    toPx: (x, y) => [pad + (x - minx) * scale, c.height - pad - (y - miny) * scale],
    toMap: (px, py) => [minx + (px - pad) / scale, miny + (c.height - pad - py) / scale],
  };
}

const colours = ['#1565c0', '#2e7d32', '#6a1b9a', '#ef6c00', '#00838f'];
function drawMap() {
  const c = $('map');
  const g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  const v = mapView();
  g.strokeStyle = '#ddd';
  g.beginPath();
  const [ox, oy] = v.toPx(0, 0);
  g.moveTo(ox - 6, oy); g.lineTo(ox + 6, oy); g.moveTo(ox, oy - 6); g.lineTo(ox, oy + 6);
  g.stroke();
  // The explored grids first (coarse LoRa summary tiles under the fine Wi-Fi ones).
  g.imageSmoothingEnabled = false;
  for (const tiles of st.maps.values()) {
    const sorted = [...tiles.values()].sort((a, b) => b.cell_m - a.cell_m);
    for (const t of sorted) {
      const [px, py] = v.toPx(t.x, t.y + 16 * t.cell_m);
      const side = 16 * t.cell_m * v.scale;
      g.drawImage(t.image, px, py, side, side);
    }
  }
  st.robots.forEach((r, i) => {
    const col = colours[i % colours.length];
    if (r.path && r.path.length > 1) {  // the path it follows now, dashed
      g.strokeStyle = col; g.lineWidth = 2; g.setLineDash([6, 4]);
      g.beginPath();
      r.path.forEach(([x, y], k) => { const [px, py] = v.toPx(x, y); if (k) g.lineTo(px, py); else g.moveTo(px, py); });
      g.stroke();
      g.setLineDash([]);
    }
    g.strokeStyle = col; g.lineWidth = 2;
    g.beginPath();
    r.track.forEach(([x, y], k) => { const [px, py] = v.toPx(x, y); if (k) g.lineTo(px, py); else g.moveTo(px, py); });
    g.stroke();
    g.fillStyle = '#d50000'; g.font = 'bold 14px sans-serif';
    for (const h of r.help) { const [px, py] = v.toPx(h.x, h.y); g.fillText('✕', px - 5, py + 5); }
    if (r.pose) {
      const [px, py] = v.toPx(r.pose.x, r.pose.y);
      g.fillStyle = col;
      g.beginPath();
      g.arc(px, py, r.id === st.selected ? 7 : 5, 0, 2 * Math.PI);
      g.fill();
      g.beginPath(); g.moveTo(px, py);
      g.lineTo(px + 14 * Math.cos(r.pose.yaw), py - 14 * Math.sin(r.pose.yaw));
      g.stroke();
      g.fillText(String(r.id), px + 8, py - 8);
    }
  });
}

$('map').addEventListener('click', (e) => {
  if (!$('goto-mode').checked || st.selected === null) return;
  const c = $('map');
  const rect = c.getBoundingClientRect();
  const [x, y] = mapView().toMap((e.clientX - rect.left) * c.width / rect.width, (e.clientY - rect.top) * c.height / rect.height);
  send({ type: 'position', robot: st.selected, x: Math.round(x * 50) / 50, y: Math.round(y * 50) / 50 });
});

// ---------- buttons
$('estop-all').onclick = () => send({ type: 'estop' });
$('take-over').onclick = () => {
  const r = selectedRobot();
  if (!r) return;
  if (r.driver && st.me && r.driver !== st.me.user) {
    if (!confirm('Robot ' + r.id + ' is driven by ' + r.driver + '. Take it from them?')) return;
    send({ type: 'take_over', robot: r.id, force: true });
  } else {
    send({ type: 'take_over', robot: r.id });
  }
};
$('hand-back').onclick = () => st.selected !== null && send({ type: 'hand_back', robot: st.selected });
$('hold').onclick = () => st.selected !== null && send({ type: 'hold', robot: st.selected });
$('estop-release').onclick = () => st.selected !== null && send({ type: 'estop_release', robot: st.selected });
$('speed').oninput = () => { $('speed-value').textContent = $('speed').value + ' %'; };

function showStatus(text, bad = false) {
  $('drive-status').textContent = text;
  $('drive-status').className = bad ? 'error' : '';
}

// ---------- drive: joystick, keyboard, gamepad -> one command at the link's rate
if (window.nipplejs) {
  const manager = window.nipplejs.create({ zone: $('joystick'), mode: 'static', position: { left: '50%', top: '50%' }, color: '#1565c0', size: 150 });
  manager.on('move', (evt) => {
    const d = evt.data;
    if (!d || !d.angle) return;
    const mag = Math.min(1, d.distance / 75);
    st.stick = { x: Math.cos(d.angle.radian) * mag, y: Math.sin(d.angle.radian) * mag };
    st.inputT = wallNow();
  });
  manager.on('end', () => { st.stick = null; st.inputT = wallNow(); });
} else {
  $('joystick').textContent = 'joystick library missing (nipplejs: run the CMake build); keyboard and gamepad still work';
}

function wallNow() { return performance.timeOrigin + performance.now(); }

const keyMap = { ArrowUp: 'up', KeyW: 'up', ArrowDown: 'down', KeyS: 'down', ArrowLeft: 'left', KeyA: 'left', ArrowRight: 'right', KeyD: 'right' };
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT') return;
  if (e.code === 'Space') { e.preventDefault(); st.keys.clear(); st.stick = null; stopDriving(); return; }
  const k = keyMap[e.code];
  if (k) {
    e.preventDefault();
    if (!st.keys.has(k)) st.inputT = performance.timeOrigin + e.timeStamp;
    st.keys.add(k);
  }
});
window.addEventListener('keyup', (e) => {
  const k = keyMap[e.code];
  if (k) { st.keys.delete(k); st.inputT = performance.timeOrigin + e.timeStamp; }
});
window.addEventListener('blur', () => st.keys.clear());
window.addEventListener('gamepadconnected', (e) => { $('gamepad').textContent = 'gamepad: ' + e.gamepad.id.slice(0, 30); });
window.addEventListener('gamepaddisconnected', () => { $('gamepad').textContent = 'no gamepad'; });

/// The wanted motion in -1..1 (x right, y ahead), or null when nothing is held.
function wanted() {
  if (st.keys.size) {
    return { x: (st.keys.has('right') ? 1 : 0) - (st.keys.has('left') ? 1 : 0), y: (st.keys.has('up') ? 1 : 0) - (st.keys.has('down') ? 1 : 0) };
  }
  if (st.stick) return st.stick;
  const pads = navigator.getGamepads ? navigator.getGamepads() : [];
  for (const p of pads) {
    if (!p) continue;
    const x = p.axes[0] || 0, y = -(p.axes[1] || 0);
    if (Math.hypot(x, y) > 0.15) {  // dead zone
      st.inputT = wallNow();  // polled: the poll is the first the page knows of it
      return { x, y };
    }
  }
  return null;
}

function stopDriving() {
  if (st.selected !== null) send({ type: 'drive', robot: st.selected, turn: 0, forward: 0, t: st.inputT || wallNow() });
  st.driving = false;
}

let driveTimer = null;
function restartDriveLoop() {
  if (driveTimer) clearInterval(driveTimer);
  const interval = Math.max(50, 1000 * (st.link ? st.link.drive_interval_s : 0.2));
  driveTimer = setInterval(() => {
    const w = wanted();
    const r = selectedRobot();
    if (!r || !st.me || !st.me.user || r.driver !== st.me.user) { st.driving = false; return; }
    if (!w) { if (st.driving) stopDriving(); return; }  // release = stop
    const limit = Number($('speed').value);
    const clamp = (v) => Math.max(-100, Math.min(100, Math.round(v * limit)));
    send({ type: 'drive', robot: r.id, turn: clamp(w.x), forward: clamp(w.y), t: st.inputT || wallNow() });
    st.driving = true;
  }, interval);
}

start();
