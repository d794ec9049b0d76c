// The page in a real browser, as a person uses it: headless Chromium (Debian's
// chromium, driven by playwright-core) opens the page of `motiondb serve`,
// picks a capture, runs a query through the form, and a screenshot must show
// stick figures in the 3D views of the example and of the first hit.
//
//   node browser_test.mjs MOTIONDB_BINARY WORK_DIR
//
// Exits 0 on success, 77 (ctest's skip) when Chromium, playwright-core or
// three.js is missing outside CI, 1 on failure (and under CI=true when any of
// them is missing).
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { createRequire } from 'node:module';

const [binary, work] = process.argv.slice(2);
const ci = process.env.CI === 'true';
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

function missing(what) {
  console.log(`${ci ? 'FAIL' : 'SKIP'}: ${what}`);
  process.exit(ci ? 1 : 77);
}

function fail(what) {
  console.log(`FAIL: ${what}`);
  process.exitCode = 1;
}

// A PNG (8-bit RGB or RGBA, not interlaced, as Chromium writes) as RGBA.
function decodePng(buf) {
  let at = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < buf.length) {
    const len = buf.readUInt32BE(at), type = buf.toString('latin1', at + 4, at + 8), data = buf.subarray(at + 8, at + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('unsupported PNG');
      channels = { 2: 3, 6: 4 }[data[9]];
      if (!channels) throw new Error('unsupported PNG colour type');
    } else if (type === 'IDAT') idat.push(data);
    at += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat)), stride = width * channels;
  const out = Buffer.alloc(width * height * 4), prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    raw.copy(cur, 0, y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? cur[x - channels] : 0, b = prev[x], c = x >= channels ? prev[x - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const pred = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      cur[x] = (cur[x] + pred) & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) out[(y * width + x) * 4 + k] = cur[x * channels + k];
      out[(y * width + x) * 4 + 3] = channels === 4 ? cur[x * channels + 3] : 255;
    }
    cur.copy(prev);
  }
  return { width, height, data: out };
}

// Pixels of a strong colour (bones; the background and grid are grey) in a box.
function colouredPixels(image, box, scale) {
  let n = 0;
  const x0 = Math.max(0, Math.floor(box.x * scale)), x1 = Math.min(image.width, Math.ceil((box.x + box.width) * scale));
  const y0 = Math.max(0, Math.floor(box.y * scale)), y1 = Math.min(image.height, Math.ceil((box.y + box.height) * scale));
  for (let y = y0; y < y1; y++)
    for (let x = x0; x < x1; x++) {
      const i = (y * image.width + x) * 4, r = image.data[i], g = image.data[i + 1], b = image.data[i + 2];
      if (Math.max(r, g, b) - Math.min(r, g, b) > 60) n++;
    }
  return n;
}

const run = (args) => execFileSync(binary, args, { stdio: ['ignore', 'pipe', 'inherit'] }).toString();

async function main() {
  if (!fs.existsSync(chromiumPath)) missing(`no Chromium at ${chromiumPath} (apt-get install chromium)`);
  let chromium;
  try {
    const require = createRequire(path.join(work, 'node', 'package.json'));
    ({ chromium } = require('playwright-core'));
  } catch (e) {
    missing(`playwright-core was not fetched from npm at build time (${e.message.split('\n')[0]})`);
  }
  fs.rmSync(path.join(work, 'run'), { recursive: true, force: true });
  const caps = path.join(work, 'run', 'caps'), db = path.join(work, 'run', 'db');
  run(['synth', caps, '--count', '12', '--seed', '11']);
  run(['init', db]);
  run(['ingest', db, caps, '--labels', path.join(caps, 'labels.tsv')]);
  run(['index', 'build', db]);

  const server = spawn(binary, ['serve', db, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  let browser;
  try {
    const url = await new Promise((resolve, reject) => {
      let out = '';
      const timer = setTimeout(() => reject(new Error('serve printed no address in 30 s')), 30000);
      server.stdout.on('data', (d) => {
        out += d;
        const m = out.match(/http:\/\/[^\s]+\//);
        if (m) { clearTimeout(timer); resolve(m[0]); }
      });
      server.on('exit', (code) => reject(new Error(`serve exited with ${code}`)));
    });
    const info = await (await fetch(url + 'api/info')).json();
    if (!info.three) missing('three.js was not fetched from npm when motiondb was built: the page has no 3D view');

    browser = await chromium.launch({
      executablePath: chromiumPath,
      headless: true,
      args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
             '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 }, deviceScaleFactor: 1 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(url);
    await page.waitForSelector('body[data-state="ready"]', { timeout: 30000 });
    // Pick a capture from the list, select frames and a part, and ask.
    const item = page.locator('#sequences li', { hasText: 'wave' }).first();
    await (await item.count() ? item : page.locator('#sequences li').first()).click();
    await page.waitForSelector('body[data-state="playing"]', { timeout: 30000 });
    await page.fill('#from', '0');
    await page.fill('#to', '90');
    await page.selectOption('#node', 'upper_body');
    await page.fill('#top', '3');
    await page.click('#query');
    await page.waitForSelector('body[data-state="results"]', { timeout: 60000 });
    const hits = await page.locator('.hit').count();
    if (hits < 2) fail(`the query showed ${hits} cards (the example and at least one hit expected)`);
    const title = await page.textContent('#results-title');
    if (!/hits for/.test(title)) fail(`results title: ${title}`);
    await page.waitForTimeout(1500);  // a few frames of play
    const shot = await page.screenshot({ fullPage: false });
    fs.writeFileSync(path.join(work, 'screenshot.png'), shot);
    const image = decodePng(shot);
    const boxes = { 'the player': await page.locator('#main-view').boundingBox() };
    const views = page.locator('.hit .view');
    boxes['the example'] = await views.nth(0).boundingBox();
    boxes['the first hit'] = await views.nth(1).boundingBox();
    for (const [name, box] of Object.entries(boxes)) {
      const n = box ? colouredPixels(image, box, image.width / 1280) : 0;
      console.log(`${name}: ${n} coloured pixels`);
      if (n < 40) fail(`${name}'s 3D view is blank in the screenshot (${n} coloured pixels)`);
    }
    if (errors.length) fail(`page errors: ${errors.join('; ')}`);
    if (!process.exitCode) console.log(`PASS: ${hits - 1} hits shown and drawn; screenshot ${path.join(work, 'screenshot.png')}`);
  } finally {
    if (browser) await browser.close();
    server.kill('SIGTERM');
  }
}

main().catch((e) => { console.log(`FAIL: ${e.stack || e}`); process.exit(1); });
