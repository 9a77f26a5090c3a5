// The station page in headless Chromium (playwright-core), driven by browser_test.cpp, which
// runs the station and the robot and reads this script's progress lines from stdout:
//   launched, page-loaded, logged-in, robot-seen, help-seen, took-over, drove, estop-seen, done,
//   closed (each with the milliseconds since node started).
// In mode "sim" (a station with the simulated robot) instead: logged-in, pose-start X Y YAW R G B
// (the page's robot pose and the colour drawn there), pose-moved ..., drag-start, drag-end,
// forward-start, estop-click, sim-estop-seen, done, closed.
// Usage: node browser_test.cjs fake|sim URL SCREENSHOT_DIR
'use strict';
const { chromium } = require('playwright-core');

const [mode, url, shots] = process.argv.slice(2);
const t0 = Date.now();
// One line per step, "name elapsed-ms": the C++ side acts on some of them.
const step = (name) => console.log(name + ' ' + (Date.now() - t0));
const timeout = 10000;

/// Polls fn (run in the page) until it returns true. Not page.waitForFunction: that evaluates a
/// string in the page, which the page's CSP (no 'unsafe-eval') rightly refuses.
async function until(page, fn, what, ms = timeout) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (await page.evaluate(fn)) return;
    await page.waitForTimeout(50);
  }
  throw new Error('timed out waiting for ' + what);
}

async function logIn(page) {
  // The dialog opens by itself without a session.
  await page.fill('#login-user', 'alice', { timeout });
  await page.fill('#login-password', 'alice-password');
  await page.click('#login-submit');
  await page.waitForSelector('#connection.good', { timeout });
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
  await page.waitForTimeout(1000);
  step('drag-end');
  await page.mouse.up();
  await page.waitForTimeout(300);
  // The keyboard forward, and the e-stop pressed while the key is still down.
  await page.keyboard.down('ArrowUp');
  step('forward-start');
  await page.waitForTimeout(1000);
  step('estop-click');
  await page.click('#estop-all');
  await page.waitForSelector('#robots tr[data-robot="1"] td[data-estop="latched"]', { timeout });
  step('sim-estop-seen');
  await page.keyboard.up('ArrowUp');
  await page.screenshot({ path: shots + '/station-sim.png' });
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
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  try {
    await page.goto(url, { waitUntil: 'domcontentloaded' });  // fill() waits for the dialog
    step('page-loaded');
    await logIn(page);
    step('logged-in');
    if (mode === 'sim') {
      await simulatedRobot(page);
      if (errors.length) throw new Error('page errors: ' + errors.join('; '));
      step('done');
      return;
    }
    // The robot appears with its telemetry.
    await until(page, () => {
      const row = document.querySelector('#robots tr[data-robot="1"]');
      return !!row && !/unknown/.test(row.cells[1].textContent);
    }, 'the robot with telemetry');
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
    // E-stop: shown as latched only when the robot's telemetry says so.
    await page.click('#estop-all');
    await page.waitForSelector('#robots tr[data-robot="1"] td[data-estop="latched"]', { timeout });
    await page.screenshot({ path: shots + '/station-estop.png' });
    step('estop-seen');
    if (errors.length) throw new Error('page errors: ' + errors.join('; '));
    step('done');
  } catch (e) {
    console.log('FAIL ' + e.message.split('\n')[0]);
    await page.screenshot({ path: shots + '/station-failure.png' }).catch(() => {});
    process.exitCode = 1;
  } finally {
    // Closing Chromium can take seconds on a busy machine; past 2 s the process exits anyway
    // (playwright kills the browser it launched when node exits).
    await Promise.race([browser.close(), new Promise((r) => setTimeout(r, 2000))]);
    step('closed');
    process.exit();
  }
})();
