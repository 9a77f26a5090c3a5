// The station page in headless Chromium (playwright-core), driven by browser_test.cpp, which
// runs the station and the robot and reads this script's progress lines from stdout:
//   launched, page-loaded, logged-in, robot-seen, help-seen, took-over, drove, estop-seen, done,
//   closed (each with the milliseconds since node started).
// Usage: node browser_test.cjs URL SCREENSHOT_DIR
'use strict';
const { chromium } = require('playwright-core');

const [url, shots] = process.argv.slice(2);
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
    // Log in: the dialog opens by itself without a session.
    await page.fill('#login-user', 'alice', { timeout });
    await page.fill('#login-password', 'alice-password');
    await page.click('#login-submit');
    await page.waitForSelector('#connection.good', { timeout });
    step('logged-in');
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
