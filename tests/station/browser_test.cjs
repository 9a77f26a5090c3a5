// The station page in headless Chromium (playwright-core), driven by browser_test.cpp, which
// runs the station and the robots and reads this script's progress lines from stdout (each with
// the milliseconds since node started; some carry values after the name). One node and one
// Chromium for both pages, side by side: their start is most of a browser test's time on a
// loaded machine. Steps: launched, then per page page-loaded-NAME, logged-in-NAME, its own
// steps, done-NAME; closed at the end.
// Page "fake" (a station with two RobotLinks over UDP): robot-seen (both robots), help-seen,
//   took-over, drove, gamepad-drove, map-click X Y, robot2-drove, viewer-refused, wrong-password-refused, no-cookie-refused,
//   cross-origin-refused, estop-seen.
// Page "sim" (`rb5 explore --station`: the simulated robot over the emulated RN2903 pair):
//   pose-start X Y YAW R G B (the page's robot pose and the colour drawn there),
//   pose-moved ..., drag-start, drag-end, back-start, estop-click, sim-estop-seen,
//   released, handed-back-again, explores-again.
// Usage: node browser_test.cjs FAKE_URL SIM_URL SCREENSHOT_DIR
'use strict';
const http = require('http');
const { chromium } = require('playwright-core');

const [fakeUrl, simUrl, shots] = process.argv.slice(2);
const t0 = Date.now();
// One line per step, "name elapsed-ms": the C++ side acts on some of them.
const step = (name) => console.log(name + ' ' + (Date.now() - t0));
// A guard against hangs only (every check judges simulated time or counts, not this): a loaded
// machine was seen taking 50 s to launch Chromium and 10 s for one selector.
const timeout = 30000;

/// Polls fn (run in the page) until it returns true. Not page.waitForFunction: that evaluates a
/// string in the page, which the page's CSP (no 'unsafe-eval') rightly refuses.
async function until(page, fn, what, ms = timeout, arg = undefined) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (await page.evaluate(fn, arg)) return;
    await page.waitForTimeout(50);
  }
  throw new Error('timed out waiting for ' + what);
}

async function logIn(page, user = 'alice', password = 'alice-password') {
  // The dialog opens by itself without a session.
  await page.fill('#login-user', user, { timeout });
  await page.fill('#login-password', password);
  await page.click('#login-submit');
  await page.waitForSelector('#connection.good', { timeout });
}

/// Robot `id`'s row shows `state` (the robot's telemetry).
async function untilState(page, id, state, ms = timeout) {
  await until(page, ([i, s]) => { const r = st.robots.find((q) => q.id === i); return !!r && r.state === s; },
    'robot ' + id + ' ' + state, ms, [id, state]);
}

/// Opens a WebSocket to `wsUrl` from the page; 'open' or 'closed' (refused before opening).
async function tryWebSocket(page, wsUrl) {
  return page.evaluate((u) => new Promise((resolve) => {
    const ws = new WebSocket(u);
    ws.onopen = () => { ws.close(); resolve('open'); };
    ws.onclose = () => resolve('closed');
    setTimeout(() => resolve('no answer'), 5000);
  }), wsUrl);
}

/// "name x y yaw r g b": robot 1's pose as the page has it and the colour drawn at its place.
async function reportPose(page, name) {
  const p = await page.evaluate(() => {
    const r = st.robots.find((q) => q.id === 1);
    drawMap();  // the canvas as of this state
    const [px, py] = mapView().toPx(r.pose.x, r.pose.y);
    const d = $('map').getContext('2d').getImageData(Math.round(px), Math.round(py), 1, 1).data;
    return [r.pose.x, r.pose.y, r.pose.yaw, d[0], d[1], d[2]];
  });
  console.log(name + ' ' + p.join(' '));
}

/// The simulated robot: drawn where it is, explores when handed back, turns with the joystick,
/// drives with the keyboard, and the e-stop stops it (the C++ side checks the true pose).
async function simulatedRobot(page) {
  await until(page, () => { const r = st.robots.find((q) => q.id === 1); return !!r && !!r.pose; },
    'the simulated robot with a pose');
  await reportPose(page, 'pose-start');
  await page.click('#hand-back');
  await until(page, () => {
    const r = st.robots.find((q) => q.id === 1);
    return !!r && r.state === 'exploring' && r.track.length >= 2 &&
      Math.hypot(r.pose.x - r.track[0][0], r.pose.y - r.track[0][1]) > 0.2;
  }, 'the simulated robot exploring, its track on the map', 30000);
  await reportPose(page, 'pose-moved');
  await page.click('#take-over');
  await until(page, () => { const r = st.robots.find((q) => q.id === 1); return !!r && r.state === 'manual'; },
    'the simulated robot in manual mode');
  // The joystick: press at its centre, drag right (turn clockwise), hold, release.
  const box = await page.locator('#joystick').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 60, cy, { steps: 4 });
  step('drag-start');
  // Held until the page sees the robot turn 0.15 rad (the simulation may lag the wall clock on
  // a loaded machine: the C++ side measures in simulated time).
  const yaw0 = await page.evaluate(() => st.robots.find((q) => q.id === 1).pose.yaw);
  await page.waitForTimeout(800);
  await until(page, (y0) => {
    const r = st.robots.find((q) => q.id === 1);
    return Math.abs(Math.atan2(Math.sin(r.pose.yaw - y0), Math.cos(r.pose.yaw - y0))) > 0.15;
  }, 'the robot turning with the stick', 15000, yaw0);
  step('drag-end');
  await page.mouse.up();
  await page.waitForTimeout(300);
  // The keyboard forward, and the e-stop pressed while the key is still down.
  const p0 = await page.evaluate(() => { const r = st.robots.find((q) => q.id === 1); return [r.pose.x, r.pose.y]; });
  // Backwards, into the space it came through: handed back later it has room to go on.
  await page.keyboard.down('ArrowDown');
  step('back-start');
  await page.waitForTimeout(800);
  await until(page, (p) => {
    const r = st.robots.find((q) => q.id === 1);
    return Math.hypot(r.pose.x - p[0], r.pose.y - p[1]) > 0.15;
  }, 'the robot driving ahead with ArrowDown', 15000, p0);
  step('estop-click');
  await page.click('#estop-all');
  await page.waitForSelector('#robots tr[data-robot="1"] td[data-estop="latched"]', { timeout });
  step('sim-estop-seen');
  await page.keyboard.up('ArrowDown');
  await page.screenshot({ path: shots + '/station-sim.png' });
  // Released (the robot holds), handed back: it explores again, its page pose moving on.
  await page.click('#estop-release');
  await untilState(page, 1, 'hold');
  step('released');
  const from = await page.evaluate(() => { const r = st.robots.find((q) => q.id === 1); return [r.pose.x, r.pose.y]; });
  await page.click('#hand-back');
  step('handed-back-again');
  await until(page, (p) => {
    const r = st.robots.find((q) => q.id === 1);
    return !!r && r.state === 'exploring' && Math.hypot(r.pose.x - p[0], r.pose.y - p[1]) > 0.2;
  }, 'the simulated robot exploring again', 60000, from).catch(async (e) => {
    const r = await page.evaluate(() => st.robots.find((q) => q.id === 1));
    throw new Error(e.message + ' (robot ' + r.state + ' at ' + r.pose.x + ', ' + r.pose.y + ' from ' + from + ')');
  });
  await page.screenshot({ path: shots + '/station-explore.png' });
  step('explores-again');
}

/// A synthetic gamepad (the Gamepad API has no way to plug one in headless): navigator's
/// getGamepads returns it, and the page hears it connect. `axes` change it later.
async function plugGamepad(page, axes) {
  await page.evaluate((a) => {
    window.rb5Pad = { id: 'rb5 synthetic pad', index: 0, connected: true, axes: a, buttons: [], timestamp: 0 };
    Object.defineProperty(navigator, 'getGamepads', { configurable: true, value: () => [window.rb5Pad] });
    const e = new Event('gamepadconnected');
    Object.defineProperty(e, 'gamepad', { value: window.rb5Pad });
    window.dispatchEvent(e);
  }, axes);
}

/// Mode "fake": two robots on one station and everyone who may not drive.
async function twoRobots(browser, page, url) {
  // Both robots appear with their telemetry.
  for (const id of [1, 2]) {
    await until(page, (i) => {
      const row = document.querySelector('#robots tr[data-robot="' + i + '"]');
      return !!row && !/unknown/.test(row.cells[1].textContent);
    }, 'robot ' + id + ' with telemetry', timeout, id);
  }
  if (!(await page.evaluate(() => typeof window.nipplejs === 'object'))) throw new Error('nipplejs did not load');
  step('robot-seen');
  // The help request: banner with the reason, and the title.
  await page.waitForSelector('#help-banner:not([hidden])', { timeout });
  const banner = await page.textContent('#help-banner');
  if (!/recovery failed/.test(banner)) throw new Error('help banner without the reason: ' + banner);
  await until(page, () => /HELP/.test(document.title), 'HELP in the title', 3000);
  await page.screenshot({ path: shots + '/station-help.png' });
  step('help-seen');
  // Take over (the page's button), then drive with the keyboard.
  await page.click('#take-over');
  await until(page, () => {
    const row = document.querySelector('#robots tr[data-robot="1"]');
    return !!row && row.cells[8].textContent === 'alice' && /manual/.test(row.cells[1].textContent);
  }, 'alice driving robot 1 in manual mode');
  step('took-over');
  await page.keyboard.down('ArrowUp');
  await page.waitForTimeout(1000);  // about 20 drive messages at the link's 20 Hz
  await page.keyboard.up('ArrowUp');
  step('drove');
  // The gamepad's left stick pushed 80 % ahead for 0.6 s, then let go (release = stop).
  await plugGamepad(page, [0, -0.8]);
  await until(page, () => /rb5 synthetic pad/.test($('gamepad').textContent), 'the gamepad shown');
  await page.waitForTimeout(600);
  await page.evaluate(() => { window.rb5Pad.axes = [0, 0]; });
  await page.waitForTimeout(200);
  step('gamepad-drove');
  // A click on the map sends robot 1 to that point: 1 m ahead and 0.5 m left of where it is.
  await page.check('#goto-mode');
  const target = await page.evaluate(() => {
    const r = st.robots.find((q) => q.id === 1);
    const x = r.pose.x + 1.0, y = r.pose.y + 0.5;
    const [px, py] = mapView().toPx(x, y);
    const c = $('map'), rect = c.getBoundingClientRect();
    return { x, y, cx: rect.left + px * rect.width / c.width, cy: rect.top + py * rect.height / c.height };
  });
  await page.mouse.click(target.cx, target.cy);
  await until(page, () => /position sent/.test($('drive-status').textContent), 'the position command sent');
  await page.uncheck('#goto-mode');
  console.log('map-click ' + target.x + ' ' + target.y + ' ' + (Date.now() - t0));
  // Robot 2, selected on the page, taken over and turned left; robot 1 stays alice's.
  await page.click('#robots tr[data-robot="2"] button');
  await page.click('#take-over');
  await until(page, () => {
    const row = document.querySelector('#robots tr[data-robot="2"]');
    return !!row && row.cells[8].textContent === 'alice' && /manual/.test(row.cells[1].textContent);
  }, 'alice driving robot 2 in manual mode');
  await page.keyboard.down('ArrowLeft');
  await page.waitForTimeout(600);
  await page.keyboard.up('ArrowLeft');
  step('robot2-drove');

  // A viewer (vera, right view): the page greys the controls out; a take-over sent anyway is
  // refused by the server and the page says so.
  const viewer = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const vpage = await viewer.newPage();
  await vpage.goto(url, { waitUntil: 'domcontentloaded' });
  await logIn(vpage, 'vera', 'vera-password');
  await until(vpage, () => $('take-over').disabled && $('estop-all').disabled, 'the controls greyed out for a viewer');
  await vpage.evaluate(() => send({ type: 'take_over', robot: 1 }));
  await until(vpage, () => /refused: .*may only watch/.test($('drive-status').textContent), 'the refusal shown');
  await vpage.screenshot({ path: shots + '/station-viewer.png' });
  console.log('viewer-refused ' + JSON.stringify(await vpage.textContent('#drive-status')));
  await viewer.close();

  // A wrong password: refused on the page, no session cookie.
  const stranger = await browser.newContext();
  const spage = await stranger.newPage();
  await spage.goto(url, { waitUntil: 'domcontentloaded' });
  await spage.fill('#login-user', 'alice', { timeout });
  await spage.fill('#login-password', 'not-her-password');
  await spage.click('#login-submit');
  await until(spage, () => /wrong user or password/.test($('login-error').textContent), 'the wrong password refused');
  if ((await stranger.cookies()).some((c) => c.name === 'rb5_session')) throw new Error('a session cookie after a wrong password');
  step('wrong-password-refused');
  // No cookie: the WebSocket and the log are refused.
  const noCookie = await tryWebSocket(spage, url.replace('http://', 'ws://') + 'ws');
  if (noCookie !== 'closed') throw new Error('WebSocket without a session: ' + noCookie);
  const logStatus = await spage.evaluate(() => fetch('/api/log').then((r) => r.status));
  if (logStatus !== 401) throw new Error('the log without a session: HTTP ' + logStatus);
  step('no-cookie-refused');
  await stranger.close();

  // Cross-origin: a page of another origin on the same host (the same site, so the browser sends
  // alice's SameSite cookie) opens the station's WebSocket: refused for its Origin.
  const other = http.createServer((req, res) => { res.writeHead(200, { 'Content-Type': 'text/html' }); res.end('<!doctype html><title>another site</title>'); });
  await new Promise((r) => other.listen(0, '127.0.0.1', r));
  const opage = await page.context().newPage();
  await opage.goto('http://127.0.0.1:' + other.address().port + '/');
  const cross = await tryWebSocket(opage, url.replace('http://', 'ws://') + 'ws');
  await opage.close();
  other.close();
  if (cross !== 'closed') throw new Error('cross-origin WebSocket: ' + cross);
  step('cross-origin-refused');

  // E-stop: shown as latched only when each robot's telemetry says so.
  await page.click('#estop-all');
  for (const id of [1, 2])
    await page.waitForSelector('#robots tr[data-robot="' + id + '"] td[data-estop="latched"]', { timeout });
  await page.screenshot({ path: shots + '/station-estop.png' });
  step('estop-seen');
}

/// One page in its own browser context: loads, logs in as alice, runs `scenario`; screenshots
/// the failure.
async function runPage(browser, url, name, scenario) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  try {
    await page.goto(url, { waitUntil: 'domcontentloaded' });  // fill() waits for the dialog
    step('page-loaded-' + name);
    await logIn(page);
    step('logged-in-' + name);
    await scenario(browser, page, url);
    if (errors.length) throw new Error('page errors: ' + errors.join('; '));
    step('done-' + name);
  } catch (e) {
    console.log('FAIL ' + name + ': ' + e.message.split('\n')[0]);
    await page.screenshot({ path: shots + '/station-failure-' + name + '.png' }).catch(() => {});
    process.exitCode = 1;
  }
}

(async () => {
  step('node');
  const browser = await chromium.launch({
    executablePath: process.env.RB5_CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--disable-component-update', '--no-first-run', '--disable-extensions',
           '--disable-dev-shm-usage', '--mute-audio', '--disable-background-timer-throttling',
           '--disable-renderer-backgrounding'],
  });
  step('launched');
  try {
    // Side by side: both scenarios mostly wait for what the robots report.
    await Promise.all([runPage(browser, fakeUrl, 'fake', twoRobots),
                       runPage(browser, simUrl, 'sim', (b, page) => simulatedRobot(page))]);
  } finally {
    // Closing Chromium can take seconds on a busy machine; past 2 s the process exits anyway
    // (playwright kills the browser it launched when node exits).
    await Promise.race([browser.close(), new Promise((r) => setTimeout(r, 2000))]);
    step('closed');
    process.exit();
  }
})();
