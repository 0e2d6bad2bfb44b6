// The browser test of report.html (issue "Pictures", acceptance): open the page from a file://
// URL in headless Chromium with the network off, fail on any console error, page error or
// request that is not the page itself or a data: URL, then play the animation, move the slider
// and check that the canvas draws something, and something different at another instant; then
// that the collision check's obstacles are meshes in the scene and that a colliding body is
// red inside its contact interval and not outside it.
//
// Usage: node report.test.mjs REPORT.html [SCREENSHOT.png]   (run by .ci/browser-test)
import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';

const [report, screenshotPath] = process.argv.slice(2);
if (!report) {
  console.error('usage: node report.test.mjs REPORT.html [SCREENSHOT.png]');
  process.exit(2);
}
const url = pathToFileURL(report).href;
const failures = [];
const fail = (what) => failures.push(what);

// The flags this machine's Chromium needs (env notes): no sandbox as root, no background
// networking on a closed network; WebGL through SwiftShader, since there is no GPU. Playwright
// starts it with a new empty profile of its own.
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: [
    '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  ],
});
try {
  const context = await browser.newContext({ offline: true, viewport: { width: 1200, height: 900 } });
  const page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error') fail(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => fail(`page error: ${e.message}`));
  page.on('request', (r) => {
    const u = r.url();
    if (u !== url && !u.startsWith('data:')) fail(`request for ${u}`);
  });

  await page.goto(url);
  await page.waitForFunction(() => window.coopViewer?.ready === true, null, { timeout: 20000 });
  const frames = await page.evaluate(() => window.coopViewer.frames);
  if (!(frames > 1)) fail(`the animation has ${frames} frames`);

  // Distinct colours and non-background pixels of the canvas, read from a screenshot.
  const canvas = page.locator('#viewer canvas');
  const measure = async () => {
    const png = await canvas.screenshot();
    return page.evaluate(async (b64) => {
      const image = new Image();
      image.src = `data:image/png;base64,${b64}`;
      await image.decode();
      const c = document.createElement('canvas');
      c.width = image.width;
      c.height = image.height;
      const g = c.getContext('2d');
      g.drawImage(image, 0, 0);
      const { data } = g.getImageData(0, 0, c.width, c.height);
      const colours = new Set();
      let drawn = 0;
      const [r0, g0, b0] = [data[0], data[1], data[2]];
      for (let k = 0; k < data.length; k += 4) {
        colours.add((data[k] << 16) | (data[k + 1] << 8) | data[k + 2]);
        if (Math.abs(data[k] - r0) + Math.abs(data[k + 1] - g0) + Math.abs(data[k + 2] - b0) > 30) drawn++;
      }
      return { colours: colours.size, drawn: drawn / (data.length / 4), pixels: Array.from(data) };
    }, png.toString('base64')).then((m) => ({ ...m, png }));
  };

  const readout = page.locator('#readout');
  const slider = page.locator('#time');
  const first = await measure();
  if (first.colours < 50 || first.drawn < 0.02) {
    fail(`the canvas looks blank at t = 0: ${first.colours} colours, ${(100 * first.drawn).toFixed(2)} % drawn`);
  }

  // Play: the slider and the readout move on their own; pause stops them.
  await page.click('#play');
  await page.waitForTimeout(1200);
  await page.click('#play');
  const played = Number(await slider.inputValue());
  if (!(played > 0)) fail(`after 1.2 s of play the slider is still at ${played}`);
  const playedText = await readout.textContent();
  await page.waitForTimeout(300);
  if ((await slider.inputValue()) !== String(played)) fail('pause did not stop the animation');

  // The slider to the last instant: the readout names t_f and the picture changes.
  await slider.fill(String(frames - 1));
  const lastText = await readout.textContent();
  if (lastText === playedText) fail(`moving the slider left the readout at "${lastText}"`);
  if (!/^t = \d+\.\d{3} s/.test(lastText ?? '')) fail(`unexpected readout "${lastText}"`);
  const end = await measure();
  if (end.colours < 50 || end.drawn < 0.02) fail('the canvas looks blank at t_f');
  let changed = 0;
  for (let k = 0; k < first.pixels.length; k += 4) {
    if (first.pixels[k] !== end.pixels[k] || first.pixels[k + 1] !== end.pixels[k + 1]) changed++;
  }
  if (changed < 100) fail(`t = 0 and t_f look the same (${changed} pixels differ)`);

  // The collision check's bodies: every obstacle and the floor is a mesh in the scene, and a
  // body of a colliding pair is red at a frame inside the check's contact interval, and not at
  // a frame outside every interval it has (COOP_EXPECT_CONTACT=1: the page must show one).
  const data = await page.evaluate(() => JSON.parse(document.getElementById('coop-data').textContent));
  const describe = (name) => page.evaluate((n) => window.coopViewer.describe(n), name);
  const times = await page.evaluate(() => window.coopViewer.times);
  const at = async (k) => {
    await slider.fill(String(k));
    return measure();
  };
  const reddish = (m) => {
    let n = 0;
    for (let k = 0; k < m.pixels.length; k += 4) {
      if (m.pixels[k] > 200 && m.pixels[k + 1] < 90 && m.pixels[k + 2] < 90) n++;
    }
    return n;
  };
  let fixed = 0;
  for (const body of data.bodies.filter((b) => b.role === 'obstacle' || b.role === 'floor')) {
    const d = await describe(body.name);
    if (!d?.inScene || d.meshes < 1 || d.vertices < 4) {
      fail(`${body.name} is not drawn: ${JSON.stringify(d)}`);
    }
    fixed++;
  }
  let shownContacts = 0;
  for (const contact of data.contacts.filter((c) => c.t_first !== undefined)) {
    const inside = times.findIndex((t) => t >= contact.t_first && t <= contact.t_last);
    if (inside < 0) continue; // between the instants shown: drawn at none (the page says so)
    for (const body of [contact.a, contact.b]) {
      const name = data.bodies[body].name;
      const intervals = data.contacts.filter((c) => c.a === body || c.b === body);
      const outside = times.findIndex((t) => intervals.every((c) => t < c.t_first || t > c.t_last));
      const hot = await at(inside);
      const d = await describe(name);
      if (!d.red || d.colour !== d.contactColour) {
        fail(`${name} is not red at t = ${times[inside]} s, inside its contact ${contact.t_first} to ${contact.t_last} s`);
      }
      if (outside < 0) continue;
      const cold = await at(outside);
      const e = await describe(name);
      if (e.red || e.colour === e.contactColour) fail(`${name} is red at t = ${times[outside]} s, outside its contacts`);
      if (!(reddish(hot) > reddish(cold) + 200)) {
        fail(`the contact adds no red pixels: ${reddish(hot)} at t = ${times[inside]} s, ${reddish(cold)} at ${times[outside]} s`);
      }
    }
    shownContacts++;
  }
  if (process.env.COOP_EXPECT_CONTACT === '1' && shownContacts === 0) {
    fail('the page shows no collision, though the task has one');
  }

  if (screenshotPath) {
    await page.locator("#viewer").scrollIntoViewIfNeeded();
    await page.screenshot({ path: screenshotPath });
  }
  console.log(
    `report.html: ${frames} frames; after play: "${playedText}"; at the end: "${lastText}"; ` +
      `canvas ${end.colours} colours, ${(100 * end.drawn).toFixed(1)} % drawn, ${changed} pixels moved; ` +
      `${data.bodies.length} bodies (${fixed} obstacles and floor), ${shownContacts} contacts shown red`,
  );
} catch (e) {
  fail(`the test stopped: ${e.message.split('\n')[0]}`);
} finally {
  await browser.close();
}
if (failures.length) {
  for (const f of failures) console.error(`FAIL ${f}`);
  process.exit(1);
}
console.log('browser test passed');
