// End-to-end test of the Trunk build in Debian's headless Chromium (playwright-core).
// Run by scripts/check.sh after `trunk build`; DIST points at the built page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';

const dist = process.env.DIST ?? path.resolve(import.meta.dirname, '../../dist');
const shots = process.env.SHOTS ?? '/tmp';
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.svg': 'image/svg+xml' };

function serve() {
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    const file = path.join(dist, url.pathname === '/' ? 'index.html' : decodeURIComponent(url.pathname));
    if (!file.startsWith(dist) || !fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': types[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

async function state(page) {
  return JSON.parse(await page.evaluate(() => window.wasmBindings.opspace_state()));
}

function colours(png) {
  return Number(execFileSync('convert', [png, '-colors', '16', '-format', '%k', 'info:']).toString());
}

const launchOptions = {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
};

// Chromium's processes of one type ('gpu-process', 'renderer') and their CPU time, from
// /proc (Linux).
function chromiumProcesses(type) {
  const found = [];
  for (const pid of fs.readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      const cmd = fs.readFileSync(`/proc/${pid}/cmdline`, 'utf8');
      if (cmd.includes('chromium') && cmd.includes(`--type=${type}`)) found.push(pid);
    } catch { /* gone */ }
  }
  return found;
}

// With `mainThread`, only each process's main thread (its task whose id is the pid): in a
// renderer, the thread that runs the page's script, wasm and Blink.
function cpuSeconds(pids, mainThread = false) {
  let total = 0;
  for (const pid of pids) {
    try {
      const stat = mainThread ? `/proc/${pid}/task/${pid}/stat` : `/proc/${pid}/stat`;
      // Fields after the command name: utime and stime are the 12th and 13th.
      const fields = fs.readFileSync(stat, 'utf8').split(') ')[1].split(' ');
      total += (Number(fields[11]) + Number(fields[12])) / 100;
    } catch { /* gone */ }
  }
  return total;
}

// The main thread's CPU time of each animation frame in a Chromium trace (ms): each
// animation frame's callbacks with their thread time (`tdur`, µs). The callbacks of one
// frame (eframe's, and a test's own that wait for it) run back to back: summed per frame.
function frameCpuOf(trace) {
  const callbacks = (trace.traceEvents ?? trace)
    .filter((e) => e.name === 'FireAnimationFrame' && e.ph === 'X' && typeof e.tdur === 'number')
    .sort((a, b) => a.ts - b.ts);
  const frameCpu = [];
  let end = -Infinity;
  for (const e of callbacks) {
    if (e.ts > end + 1000) frameCpu.push(0);
    frameCpu[frameCpu.length - 1] += e.tdur / 1000;
    end = Math.max(end, e.ts + e.dur);
  }
  return frameCpu;
}

// A page of the explorer at `url`, loaded and drawing; `errors` collects console errors.
// The file chooser the button at the snapshot's `chain[key]` opens. The page opens it from
// its next frame after the click; on a loaded machine a click can land while a frame is
// still being drawn, so try again if none came. The button is found anew before each
// click: the summary above it refines and can move it.
async function chooserFrom(page, key) {
  let chooser = null;
  let clicks = 0;
  for (; clicks < 6 && !chooser; clicks++) {
    await page.waitForTimeout(500);
    const button = (await state(page)).chain[key];
    assert.ok(button, `the ${key} is on screen`);
    [chooser] = await Promise.all([
      page.waitForEvent('filechooser', { timeout: 5_000 }).catch(() => null),
      page.mouse.click(button[0], button[1]),
    ]);
  }
  assert.ok(chooser, `the ${key} opened a file chooser`);
  console.log(`browser, upload: the file chooser of ${key} opened after ${clicks} click(s)`);
  return chooser;
}

async function openExplorer(browser, url, ready = () => true) {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForSelector('#loading_text', { state: 'detached', timeout: 60_000 });
  await page.waitForFunction((check) => window.wasmBindings && window.wasmBindings.opspace_state().length > 0
    && new Function('s', `return (${check})(s)`)(JSON.parse(window.wasmBindings.opspace_state())), ready.toString(), { timeout: 30_000, polling: 200 });
  await page.waitForTimeout(1500);
  return { page, errors };
}

test('the explorer loads a design from the URL, renders it and follows a drag', async () => {
  const server = await serve();
  const port = server.address().port;
  const browser = await chromium.launch(launchOptions);
  try {
    const design = JSON.parse(fs.readFileSync(path.resolve(import.meta.dirname, '../fixtures/url-design.json'), 'utf8'));
    const url = `http://127.0.0.1:${port}/#design=${encodeURIComponent(JSON.stringify(design))}`;
    const { page, errors } = await openExplorer(browser, url);

    const first = await state(page);
    assert.equal(first.design.name, design.name, 'the URL design is the one shown');
    assert.equal(first.design.gravity, design.gravity);
    assert.equal(first.design.links[1].actuator.peak_torque, design.links[1].actuator.peak_torque);
    assert.ok(first.iso_accel_zero > 0, 'metrics computed');

    const shot = path.join(shots, 'opspace-web.png');
    await page.screenshot({ path: shot });
    assert.ok(colours(shot) > 4, 'the canvas is not blank');

    // Drag the gravity slider's handle to the right: the design must change. First a drag
    // there and back, timed apart: the first seconds after loading are slower (V8 runs
    // wasm in a baseline tier first and optimizes hot functions as it goes).
    // The frames measured after `from` (the histories keep the last 120).
    const since = (history, total, from) => history.slice(Math.max(0, history.length - (total - from)));
    const start = { x: first.gravity_slider[0], y: first.gravity_slider[1] };
    const warmBefore = await state(page);
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    for (let k = 1; k <= 30; k++) {
      await page.mouse.move(start.x + (k <= 15 ? 2 * k : 60 - 2 * k), start.y);
      await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    }
    await page.mouse.up();
    const warmed = await state(page);
    const warm = since(warmed.frame_cpu_ms_history, warmed.frames_measured, warmBefore.frames_measured);
    await page.waitForTimeout(1000);
    const before = await state(page);
    const gpu = chromiumProcesses('gpu-process');
    const renderer = chromiumProcesses('renderer');
    const gpuBefore = cpuSeconds(gpu);
    const rendererBefore = cpuSeconds(renderer, true);
    const dragStart = performance.now();
    const presented = [];
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    for (let k = 1; k <= 30; k++) {
      await page.mouse.move(start.x + 2 * k, start.y);
      // From the move to the second animation frame after it: the frame that shows it.
      presented.push(await page.evaluate(() => new Promise((done) => {
        const t0 = performance.now();
        requestAnimationFrame(() => requestAnimationFrame(() => done(performance.now() - t0)));
      })));
    }
    await page.mouse.up();
    const during = await state(page);
    const gpuShare = (100 * (cpuSeconds(gpu) - gpuBefore)) / ((performance.now() - dragStart) / 1000);
    const rendererSeconds = cpuSeconds(renderer, true) - rendererBefore;
    await page.waitForTimeout(500);
    const after = await state(page);
    assert.notEqual(after.design.gravity, first.design.gravity, 'a drag on the canvas changed the design');
    // The frames of the drag: those measured after the press.
    const cpu = since(during.frame_cpu_ms_history, during.frames_measured, before.frames_measured);
    const updates = since(during.ui_ms_history, during.updates, before.updates);
    const compute = since(during.compute_ms_history, during.updates, before.updates);
    assert.ok(cpu.length > 0 && updates.length > 0, 'frames were measured during the drag');
    const stats = (xs) => {
      const sorted = [...xs].sort((a, b) => a - b);
      const p95 = sorted[Math.min(xs.length - 1, Math.floor(0.95 * xs.length))];
      return `${xs.length} frames: mean ${(xs.reduce((a, b) => a + b, 0) / xs.length).toFixed(1)} ms, 95th percentile ${p95.toFixed(1)} ms, worst ${sorted[xs.length - 1].toFixed(1)} ms`;
    };
    console.log(`browser, first drag after loading, there and back: frame CPU ${stats(warm)}`);
    console.log(`browser, second drag, with a 128x128 heatmap: frame CPU ${stats(cpu)}`);
    console.log(`browser, drag: app update ${stats(updates)}`);
    console.log(`browser, drag: of which the core's computations ${stats(compute)}`);
    console.log(`browser, drag: move to the second animation frame (on screen, SwiftShader) ${stats(presented)}`);
    console.log(`browser, drag: the GPU process (SwiftShader) used ${gpuShare.toFixed(0)} % of one core (of 2 cores)`);
    // CPU time, not wall time: what the page's main thread spent per frame of the drag
    // (the test's own calls into the page included), from the kernel's 10 ms ticks.
    console.log(`browser, drag: the page's main thread used ${(1000 * rendererSeconds / cpu.length).toFixed(1)} ms of CPU per frame`);

    // Run the optimizer from the page: it must converge without freezing the UI.
    const run = (await state(page)).run_button;
    assert.ok(run, 'the Run button is on screen');
    await page.mouse.click(run[0], run[1]);
    await page.waitForFunction(() => {
      const s = JSON.parse(window.wasmBindings.opspace_state());
      return s.optimizer && (s.optimizer.done || s.optimizer.error);
    }, null, { timeout: 120_000, polling: 250 });
    const opt = (await state(page)).optimizer;
    assert.equal(opt.error, null, 'the optimizer ran');
    assert.ok(opt.mean_iso_accel_zero_after > after.mean_iso_accel_zero, 'and improved ā0');
    console.log(`browser optimizer: ${opt.iterations} iterations, slowest update ${opt.worst_ui_ms.toFixed(1)} ms`);

    // The URL is the session (a usability finding): the fragment follows the accepted edits, a reload
    // keeps them, a link pasted into the open tab loads its design, a broken one keeps it.
    await page.waitForTimeout(1500);
    const edited = await state(page);
    const inUrl = JSON.parse(decodeURIComponent(new URL(page.url()).hash.slice('#design='.length)));
    assert.equal(inUrl.gravity, edited.design.gravity, 'the fragment holds the design shown');
    assert.notEqual(inUrl.gravity, design.gravity, 'and it is the edited one');
    await page.reload();
    await page.waitForSelector('#loading_text', { state: 'detached', timeout: 60_000 });
    await page.waitForFunction(() => window.wasmBindings && window.wasmBindings.opspace_state().length > 0, null, { timeout: 30_000 });
    await page.waitForTimeout(1500);
    const reloaded = await state(page);
    assert.equal(reloaded.design.gravity, edited.design.gravity, 'the edit survived a reload');
    const other = { ...design, name: 'pasted link', gravity: 5 };
    await page.evaluate((h) => { window.location.hash = h; }, `#design=${encodeURIComponent(JSON.stringify(other))}`);
    await page.waitForFunction(() => JSON.parse(window.wasmBindings.opspace_state()).design.name === 'pasted link', null, { timeout: 15_000, polling: 200 });
    await page.evaluate(() => { window.location.hash = '#design=%7Bbroken'; });
    await page.waitForTimeout(1000);
    const kept = await state(page);
    assert.equal(kept.design.name, 'pasted link', 'a broken link keeps the design');
    assert.equal(kept.design.gravity, 5);
    // Copy share link puts on the clipboard a link that opens the same design.
    await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: `http://127.0.0.1:${port}` });
    const share = kept.share_button;
    assert.ok(share, 'the Copy share link button is on screen');
    await page.mouse.click(share[0], share[1]);
    await page.waitForTimeout(1000);
    const copied = await page.evaluate(() => navigator.clipboard.readText());
    assert.ok(copied.startsWith(`http://127.0.0.1:${port}/#design=`), `a link: ${copied.slice(0, 80)}`);
    const linked = JSON.parse(decodeURIComponent(new URL(copied).hash.slice('#design='.length)));
    assert.equal(linked.name, 'pasted link');
    assert.equal(linked.gravity, 5);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
    server.close();
  }
});

test('the Panda opens in 3-D from #preset=franka-panda, follows a joint drag and takes an uploaded URDF', async () => {
  const server = await serve();
  const port = server.address().port;
  const browser = await chromium.launch(launchOptions);
  try {
    const { page, errors } = await openExplorer(browser, `http://127.0.0.1:${port}/#preset=franka-panda`, (s) => s.chain);
    const first = await state(page);
    assert.equal(first.chain.joints, 7, 'the Panda has 7 joints');
    assert.equal(first.chain.tip, 'panda_hand_tcp');
    // r0 at the shown configuration is the native CLI's (another build of the core).
    const cli = process.env.OPSPACE_CLI;
    if (cli) {
      const evaluated = JSON.parse(execFileSync(cli, ['eval', 'preset:franka-panda', '--q', first.chain.q.join(',')]).toString());
      assert.ok(Math.abs(first.chain.iso_accel_zero - evaluated.iso_accel_zero) <= 1e-9 * evaluated.iso_accel_zero,
        `r0 ${first.chain.iso_accel_zero} against the CLI's ${evaluated.iso_accel_zero}`);
    } else {
      assert.ok(first.chain.iso_accel_zero > 0, 'r0 computed');
    }
    const shot = path.join(shots, 'opspace-web-panda.png');
    await page.screenshot({ path: shot });
    assert.ok(colours(shot) > 4, 'the 3-D view is not blank');

    // A drag of joint 1's slider, there and back (a warm-up), then the measured one.
    const since = (history, total, from) => history.slice(Math.max(0, history.length - (total - from)));
    const start = { x: first.chain.joint_slider[0], y: first.chain.joint_slider[1] };
    const drag = async (measure) => {
      await page.mouse.move(start.x, start.y);
      await page.mouse.down();
      for (let k = 1; k <= 30; k++) {
        await page.mouse.move(start.x + (measure ? k : (k <= 15 ? k : 30 - k)), start.y);
        await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
      }
      await page.mouse.up();
    };
    await drag(false);
    await page.waitForTimeout(1000);
    const before = await state(page);
    const renderer = chromiumProcesses('renderer');
    const rendererBefore = cpuSeconds(renderer, true);
    // Chromium's trace gives each animation frame's callback (eframe's update and paint)
    // with its thread CPU time (`tdur`, µs): the main thread's CPU per frame, not wall time.
    await browser.startTracing(page, { categories: ['devtools.timeline'] });
    await drag(true);
    const trace = JSON.parse((await browser.stopTracing()).toString());
    const during = await state(page);
    const rendererSeconds = cpuSeconds(renderer, true) - rendererBefore;
    const frameCpu = frameCpuOf(trace);
    assert.notDeepEqual(during.chain.q, first.chain.q, 'the drag moved the arm');
    const cpu = since(during.frame_cpu_ms_history, during.frames_measured, before.frames_measured);
    const updates = since(during.ui_ms_history, during.updates, before.updates);
    assert.ok(cpu.length > 0, 'frames were measured during the drag');
    const stats = (xs) => {
      const sorted = [...xs].sort((a, b) => a - b);
      const p95 = sorted[Math.min(xs.length - 1, Math.floor(0.95 * xs.length))];
      return `${xs.length} frames: mean ${(xs.reduce((a, b) => a + b, 0) / xs.length).toFixed(1)} ms, 95th percentile ${p95.toFixed(1)} ms, worst ${sorted[xs.length - 1].toFixed(1)} ms`;
    };
    console.log(`browser, Panda joint drag: frame CPU ${stats(cpu)}`);
    console.log(`browser, Panda joint drag: app update ${stats(updates)}`);
    console.log(`browser, Panda joint drag: the page's main thread used ${(1000 * rendererSeconds / cpu.length).toFixed(1)} ms of CPU per frame`);
    assert.ok(frameCpu.length > 0, 'the trace has the animation frames');
    console.log(`browser, Panda joint drag: main-thread CPU of each animation frame (trace, thread time) ${stats(frameCpu)}`);

    // A URDF uploaded through the page's file input is the design shown.
    const chooser = await chooserFrom(page, 'file_button');
    await chooser.setFiles(path.resolve(import.meta.dirname, '../../assets/robots/ur5/ur5_robot.urdf'));
    // The frame that opens the UR5 draws the panels of the robot before it: wait for one
    // that drew the UR5's (its gravity slider placed).
    await page.waitForFunction(() => { const c = JSON.parse(window.wasmBindings.opspace_state()).chain; return c.joints === 6 && c.gravity_slider; }, null, { timeout: 15_000, polling: 200 });
    const uploaded = await state(page);
    assert.equal(uploaded.chain.error, null);
    assert.ok(uploaded.chain.iso_accel_zero > 0, 'the UR5 is analysed');

    // An edit of the UR5 (its gravity, dragged), then a reload: the UR5 is shown with its
    // edit, from the kept session (its tip links still there); the address holds it too.
    const g = uploaded.chain.gravity_slider;
    assert.ok(g && g[1] < 900, `the gravity slider is on screen: ${g}`);
    await page.mouse.move(g[0], g[1]);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) {
      await page.mouse.move(g[0] + 4 * k, g[1]);
      await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    }
    await page.mouse.up();
    await page.waitForTimeout(2500);
    const edited = await state(page);
    assert.notDeepEqual(edited.chain.gravity, uploaded.chain.gravity, 'the drag edited the UR5');
    const address = page.url();
    assert.ok(new URL(address).hash.startsWith('#z='), `a robot's link is deflated: ${address.slice(0, 80)}`);
    console.log(`browser, the UR5's link: ${address.length} characters`);
    await page.reload();
    await page.waitForSelector('#loading_text', { state: 'detached', timeout: 60_000 });
    await page.waitForFunction(() => { const t = window.wasmBindings && window.wasmBindings.opspace_state(); return t && JSON.parse(t).chain && JSON.parse(t).share_button; }, null, { timeout: 30_000, polling: 200 });
    const reloaded = await state(page);
    assert.equal(reloaded.chain.joints, 6, 'the UR5 after a reload');
    assert.deepEqual(reloaded.chain.gravity, edited.chain.gravity, 'with its edit');
    assert.equal(reloaded.chain.tip, edited.chain.tip, 'and its URDF (the tip)');
    assert.equal(reloaded.chain.iso_accel_zero, edited.chain.iso_accel_zero, 'the same r0');

    // Copy share link: the status says so, and the link on the clipboard is the address.
    await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: `http://127.0.0.1:${port}` });
    const share = reloaded.share_button;
    assert.ok(share, 'the robot panel has Copy share link');
    await page.mouse.click(share[0], share[1]);
    await page.waitForFunction(() => JSON.parse(window.wasmBindings.opspace_state()).chain.status === 'link copied', null, { timeout: 10_000, polling: 200 });
    const copied = await page.evaluate(() => navigator.clipboard.readText());
    assert.equal(copied, page.url(), 'the copied link is the address');

    // The address opened in a fresh page (no kept session) shows the same design.
    const fresh = await openExplorer(browser, copied, (s) => s.chain && s.chain.pin_button);
    const linked = await state(fresh.page);
    assert.equal(linked.chain.joints, 6);
    assert.equal(linked.chain.name, edited.chain.name);
    assert.deepEqual(linked.chain.gravity, edited.chain.gravity);
    assert.equal(linked.chain.iso_accel_zero, edited.chain.iso_accel_zero, 'the same r0 from the link');
    // Pin it: the 3-D view draws the reference (its ghost arm: base, 6 joints, tool; its
    // D_a0 outlined), and the metrics and the summary compare with it.
    const pin = linked.chain.pin_button;
    assert.ok(pin, 'the summary has Pin as reference');
    await fresh.page.mouse.click(pin[0], pin[1]);
    await fresh.page.waitForFunction(() => JSON.parse(window.wasmBindings.opspace_state()).chain.reference_drawn, null, { timeout: 10_000, polling: 200 });
    const pinned = (await state(fresh.page)).chain;
    assert.equal(pinned.reference, linked.chain.name, 'the reference is the design shown');
    assert.equal(pinned.reference_drawn.links, 7, 'its ghost: base, 6 joints, tool');
    assert.ok(pinned.reference_drawn.polytope_edges >= 12, `its D_a0 outlined: ${pinned.reference_drawn.polytope_edges} edges`);

    // The spatial optimizer with the user's reference pinned: an edit (the gravity dragged
    // again), Optimize, Apply: the result is shown and the pin is still the user's (not the
    // run's start); then the trade-off's sweep runs to its first budget.
    const p = fresh.page;
    const pinnedR0 = pinned.reference_iso_accel_zero;
    assert.ok(pinnedR0 > 0, 'the reference is analysed');
    const g2 = pinned.gravity_slider;
    await p.mouse.move(g2[0], g2[1]);
    await p.mouse.down();
    for (let k = 1; k <= 10; k++) {
      await p.mouse.move(g2[0] - 4 * k, g2[1]);
      await p.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    }
    await p.mouse.up();
    await p.waitForTimeout(1500);
    const edit = (await state(p)).chain;
    assert.notDeepEqual(edit.gravity, pinned.gravity, 'the design shown is no longer the pinned one');
    // The left panel scrolls: the wheel over it until the control is on screen.
    const onScreen = async (pick, what) => {
      for (let k = 0; k < 60; k++) {
        const at = pick((await state(p)).chain);
        if (at && at[1] > 40 && at[1] < 885) return at;
        // The wheel over the panel the button is in (the robot's on the left, the
        // optimizer's on the right).
        await p.mouse.move(at ? at[0] : 200, 500);
        await p.mouse.wheel(0, at && at[1] < 40 ? -200 : 200);
        await p.waitForTimeout(120);
      }
      throw new Error(`${what} never came on screen`);
    };
    const optimize = await onScreen((c) => c.optimizer.buttons[0], 'Optimize');
    await p.mouse.click(optimize[0], optimize[1]);
    const t0 = Date.now();
    await p.waitForFunction(() => JSON.parse(window.wasmBindings.opspace_state()).chain.optimizer.done, null, { timeout: 600_000, polling: 500 });
    const ran = (await state(p)).chain;
    assert.equal(ran.optimizer.error, null);
    console.log(`browser, the UR5's optimizer: ${ran.optimizer.steps} steps in ${((Date.now() - t0) / 1000).toFixed(1)} s (wall clock, while the page kept drawing)`);
    const apply = await onScreen((c) => c.optimizer.buttons[1], 'Apply');
    await p.mouse.click(apply[0], apply[1]);
    await p.waitForFunction(() => !JSON.parse(window.wasmBindings.opspace_state()).chain.optimizer.done, null, { timeout: 10_000, polling: 200 });
    await p.waitForTimeout(500);
    const applied = (await state(p)).chain;
    assert.notEqual(applied.iso_accel_zero, edit.iso_accel_zero, 'Apply shows the result');
    assert.deepEqual(applied.history, [true, false], 'Apply is one undo step');
    assert.equal(applied.reference, pinned.reference, 'a reference is still pinned');
    assert.equal(applied.reference_iso_accel_zero, pinnedR0, "and it is the user's, not the run's start");
    const header = await onScreen((c) => c.optimizer.buttons[3], 'the trade-off');
    await p.mouse.click(header[0], header[1]);
    await p.waitForTimeout(500);
    const sweep = await onScreen((c) => c.optimizer.buttons[2], 'Sweep');
    await p.mouse.click(sweep[0], sweep[1]);
    const t1 = Date.now();
    await p.waitForFunction(() => JSON.parse(window.wasmBindings.opspace_state()).chain.optimizer.sweep_points >= 1, null, { timeout: 600_000, polling: 500 });
    const swept = (await state(p)).chain;
    assert.ok(swept.optimizer.sweeping || swept.optimizer.sweep_points >= 1, 'the sweep runs');
    console.log(`browser, the UR5's trade-off: its first budget in ${((Date.now() - t1) / 1000).toFixed(1)} s (wall clock)`);
    assert.deepEqual(fresh.errors, [], 'no console errors in the linked page');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
    server.close();
  }
});

// A URDF uploaded with its mesh files (several files chosen at once) is drawn with them:
// its package:// mesh is found among the uploaded files by name. The presets' meshes are
// built in; the test's robot (tests/fixtures/test_arm) has a mesh no build holds.
test('a URDF uploaded with its mesh files is drawn with its meshes', async () => {
  const server = await serve();
  const port = server.address().port;
  const browser = await chromium.launch(launchOptions);
  try {
    const fixture = path.resolve(import.meta.dirname, '../fixtures/test_arm');
    const urdf = path.join(fixture, 'urdf', 'arm.urdf');
    const stl = path.join(fixture, 'meshes', 'link.stl');
    const { page, errors } = await openExplorer(browser, `http://127.0.0.1:${port}/#preset=franka-panda`, (s) => s.chain && s.chain.file_button);
    const before = await state(page);
    assert.ok(before.chain.mesh_triangles > 0, `the Panda is drawn with its built-in meshes: ${before.chain.mesh_triangles}`);
    console.log(`browser, the Panda's meshes: ${before.chain.mesh_triangles} triangles drawn`);
    const chooser = await chooserFrom(page, 'file_button');
    assert.ok(chooser.isMultiple(), 'the chooser takes several files');
    // Waited for in full: the snapshot's joints follow the session at once, its triangles
    // the last frame drawn, which may still be the Panda's.
    await chooser.setFiles([urdf, stl]);
    await page.waitForFunction(() => { const c = JSON.parse(window.wasmBindings.opspace_state()).chain; return c && c.joints === 2 && c.mesh_triangles > 100 && c.mesh_triangles < 458; }, null, { timeout: 15_000, polling: 200 });
    const after = await state(page);
    assert.equal(after.chain.error, null);
    // The wrist mesh's 446 triangles and the box's 12, about half of them facing the eye.
    assert.ok(after.chain.mesh_triangles > 100 && after.chain.mesh_triangles < 458, `${after.chain.mesh_triangles}`);
    console.log(`browser, an uploaded URDF with its mesh: ${after.chain.mesh_triangles} triangles drawn`);
    const shot = path.join(shots, 'opspace-web-uploaded-meshes.png');
    await page.screenshot({ path: shot });
    assert.deepEqual(errors, [], 'no errors in the console');
  } finally {
    await browser.close();
    server.close();
  }
});

// A robot's whole folder uploaded (a folder chooser): its URDF is the one .urdf in it, and
// its package:// mesh is the file at that path in the folder, not the decoy of the same
// name elsewhere in it (tests/fixtures/test_arm/other/link.stl, one triangle); a reload
// keeps both.
test('a robot folder uploaded whole is drawn with the mesh at its path', async () => {
  const server = await serve();
  const port = server.address().port;
  const browser = await chromium.launch(launchOptions);
  try {
    const fixture = path.resolve(import.meta.dirname, '../fixtures/test_arm');
    const { page, errors } = await openExplorer(browser, `http://127.0.0.1:${port}/#preset=franka-panda`, (s) => s.chain && s.chain.folder_button);
    const chooser = await chooserFrom(page, 'folder_button');
    await chooser.setFiles(fixture);
    await page.waitForFunction(() => { const c = JSON.parse(window.wasmBindings.opspace_state()).chain; return c && c.joints === 2 && c.mesh_triangles > 100 && c.mesh_triangles < 458; }, null, { timeout: 15_000, polling: 200 });
    const after = await state(page);
    assert.equal(after.chain.error, null);
    assert.ok(after.chain.mesh_triangles > 100 && after.chain.mesh_triangles < 458, `${after.chain.mesh_triangles}`);
    console.log(`browser, an uploaded robot folder: ${after.chain.mesh_triangles} triangles drawn`);
    // A reload keeps the robot and its uploaded meshes (the page's storage holds them).
    await page.waitForTimeout(2500);
    await page.reload();
    await page.waitForSelector('#loading_text', { state: 'detached', timeout: 60_000 });
    await page.waitForFunction(() => { const t = window.wasmBindings && window.wasmBindings.opspace_state(); const c = t && JSON.parse(t).chain; return c && c.joints === 2 && c.mesh_triangles > 100 && c.mesh_triangles < 458; }, null, { timeout: 30_000, polling: 200 });
    const reloaded = await state(page);
    assert.equal(reloaded.chain.mesh_triangles, after.chain.mesh_triangles, 'the same mesh after a reload');
    console.log(`browser, the robot folder after a reload: ${reloaded.chain.mesh_triangles} triangles drawn`);
    assert.deepEqual(errors, [], 'no errors in the console');
  } finally {
    await browser.close();
    server.close();
  }
});

// What this machine's headless Chromium does to any page, without egui: a fixed amount of
// script work per animation frame, timed (wall clock, as eframe times a frame) while the
// page's WebGL2 canvas is idle and while it presents a frame every time (a clear and as
// many triangles as the explorer draws, about 11 000), with the GPU process's share of
// the machine's cores meanwhile. There is no GPU here: SwiftShader rasterises on the same
// two cores as the page. The figures are printed, not asserted (timing depends on the
// machine); the test asserts that the frames ran and the work was the same.
// The capability map builds in Web Workers (crates/opspace-worker, each its own wasm):
// asked for by a link pasted into an open tab, a first slice shows within a fraction of a
// second and the map of 2^20 configurations fills in seconds while the page's own frames
// stay short. The figures are printed (wall clock for the map, the trace's thread time for
// the frames), not asserted; what is asserted: workers did the work, and the map is the
// native CLI's (the same voxels reached, the tool's voxel with the same count and best r0).
test('the capability map builds in Web Workers, off the main thread, and is the CLI\'s map', async () => {
  const server = await serve();
  const port = server.address().port;
  const browser = await chromium.launch(launchOptions);
  try {
    const { page, errors } = await openExplorer(browser, `http://127.0.0.1:${port}/#preset=franka-panda`,
      (s) => s.chain && s.capability.done_ms);
    const paper = fs.readFileSync(path.resolve(import.meta.dirname, '../fixtures/url-design.json'), 'utf8');
    await page.evaluate((h) => { window.location.hash = h; }, `#design=${encodeURIComponent(paper)}`);
    await page.waitForFunction(() => !JSON.parse(window.wasmBindings.opspace_state()).chain, null, { timeout: 10_000, polling: 100 });
    await page.waitForTimeout(1000);
    // Ask: the Panda's link pasted into the open tab. The frames are traced from the first
    // slice on: the frame that opens the design is the design's, not the map's.
    const t0 = Date.now();
    await page.evaluate(() => { window.location.hash = '#preset=franka-panda'; });
    let first = null;
    let s = null;
    for (let k = 0; k < 1200; k++) {
      await page.waitForTimeout(first === null ? 10 : 50);
      s = await state(page);
      if (s.chain && s.capability.samples > 0 && first === null) {
        first = Date.now() - t0;
        await browser.startTracing(page, { categories: ['devtools.timeline'] });
      }
      if (s.chain && s.capability.done_ms) break;
    }
    const wall = Date.now() - t0;
    assert.ok(first !== null, `a first slice: ${JSON.stringify(s.capability)}`);
    const trace = JSON.parse((await browser.stopTracing()).toString());
    const c = s.capability;
    assert.ok(c.done_ms, `the map finished: ${JSON.stringify(c)}`);
    assert.ok(c.workers >= 1, 'Web Workers built it');
    assert.equal(c.samples, 1 << 20);
    assert.equal(c.error, null);
    const frameCpu = frameCpuOf(trace);
    assert.ok(frameCpu.length > 10, 'frames were drawn while the map built');
    const sorted = [...frameCpu].sort((a, b) => a - b);
    console.log(`browser, Panda capability map on ${c.workers} Web Workers: first slice ${first} ms after the link (app: grid ${c.grid_ms.toFixed(0)} ms, first part ${c.first_ms.toFixed(0)} ms), ${c.samples} configurations in ${(c.done_ms / 1000).toFixed(1)} s (wall clock ${(wall / 1000).toFixed(1)} s), ${c.reached} voxels reached`);
    console.log(`browser, Panda capability map: main-thread CPU of each animation frame while it built, from the first slice on (trace, thread time): ${frameCpu.length} frames, mean ${(frameCpu.reduce((a, b) => a + b, 0) / frameCpu.length).toFixed(1)} ms, 95th percentile ${sorted[Math.floor(0.95 * sorted.length)].toFixed(1)} ms, worst ${sorted[sorted.length - 1].toFixed(1)} ms`);
    const cli = process.env.OPSPACE_CLI;
    if (cli) {
      const out = path.join(shots, 'opspace-web-capability.csv');
      execFileSync(cli, ['capability', 'preset:franka-panda', '--voxel', '0.08', '--samples', String(1 << 20), '--seed', '1', '--out', out]);
      const rows = fs.readFileSync(out, 'utf8').trim().split('\n');
      const header = rows[0].split(',');
      assert.equal(rows.length - 1, c.reached, 'the voxels reached are the CLI\'s');
      const [centre, count, best] = c.tool_voxel;
      const row = rows.slice(1).map((r) => r.split(',').map(Number))
        .find((r) => [0, 1, 2].every((a) => Math.abs(r[a] - centre[a]) < 1e-9));
      assert.ok(row, `the tool's voxel ${centre} is in the CLI's map`);
      assert.equal(row[header.indexOf('count')], count, 'its count is the CLI\'s');
      const want = row[header.indexOf('best_iso_accel_zero')];
      assert.ok(Math.abs(best - want) <= 1e-9 * want, `its best r0 ${best} against the CLI's ${want}`);
    }
    const shot = path.join(shots, 'opspace-web-capability.png');
    await page.screenshot({ path: shot });
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
    server.close();
  }
});

test('the arm view exports its SVG and a PNG the browser rasterises, as downloads', async () => {
  const server = await serve();
  const port = server.address().port;
  const browser = await chromium.launch(launchOptions);
  try {
    const { page, errors } = await openExplorer(browser, `http://127.0.0.1:${port}/`, (s) => s.export && s.export.menu);
    const first = await state(page);
    const download = async (item) => {
      const menu = (await state(page)).export.menu;
      await page.mouse.click(menu[0], menu[1]);
      await page.waitForFunction((name) => JSON.parse(window.wasmBindings.opspace_state()).export.items[name], item, { timeout: 10_000, polling: 100 });
      // A popup's first frame only measures it: read where the item is once it has settled.
      await page.waitForTimeout(500);
      const at = (await state(page)).export.items[item];
      assert.ok(at, `the menu shows ${item}`);
      const [file] = await Promise.all([
        page.waitForEvent('download', { timeout: 20_000 }).catch(() => null),
        page.mouse.click(at[0], at[1]),
      ]);
      assert.ok(file, `${item} downloaded (the menu said: ${(await state(page)).export.status})`);
      return { name: file.suggestedFilename(), bytes: fs.readFileSync(await file.path()) };
    };
    const svg = await download('arm view SVG');
    assert.ok(svg.name.endsWith('-arm-view.svg'), svg.name);
    const text = svg.bytes.toString();
    const match = text.match(/id="polytope-zero" points="([^"]+)"/);
    assert.ok(match, 'the SVG holds D_a0');
    const drawn = match[1].trim().split(/\s+/).map((p) => p.split(',').map(Number));
    const cli = process.env.OPSPACE_CLI;
    if (cli) {
      // The page's own drawing of D_a0 is eval's, from the native build of the core.
      const design = path.join(shots, 'opspace-export-design.json');
      fs.writeFileSync(design, JSON.stringify(first.design));
      const evaluated = JSON.parse(execFileSync(cli, ['eval', design, '--q', first.q.join(',')]).toString());
      assert.equal(drawn.length, evaluated.polytope_zero.length);
      for (const w of evaluated.polytope_zero) {
        assert.ok(drawn.some((d) => Math.abs(d[0] - w[0]) < 1e-9 && Math.abs(d[1] - w[1]) < 1e-9), `${w} drawn`);
      }
    } else {
      assert.ok(drawn.length >= 4);
    }
    const png = await download('arm view PNG');
    assert.ok(png.name.endsWith('-arm-view.png'), png.name);
    assert.deepEqual([...png.bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], 'a PNG');
    assert.equal(png.bytes.readUInt32BE(16), 1600, 'the menu\'s width');
    const shot = path.join(shots, 'opspace-web-export.png');
    fs.writeFileSync(shot, png.bytes);
    assert.ok(colours(shot) > 4, 'the PNG is a drawing, not blank');
    console.log(`browser, export: ${svg.name} (${svg.bytes.length} bytes), ${png.name} (${png.bytes.length} bytes)`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
    server.close();
  }
});

test('baseline: fixed work per frame with and without WebGL presenting', async () => {
  const html = `<html><body style="margin:0"><canvas id=c width=1440 height=900></canvas><script>
const g = document.getElementById('c').getContext('webgl2', { antialias: false });
const sh = (type, src) => { const s = g.createShader(type); g.shaderSource(s, src); g.compileShader(s); return s; };
const p = g.createProgram();
g.attachShader(p, sh(g.VERTEX_SHADER, '#version 300 es\\nin vec2 v; void main() { gl_Position = vec4(v, 0, 1); }'));
g.attachShader(p, sh(g.FRAGMENT_SHADER, '#version 300 es\\nprecision mediump float; out vec4 o; void main() { o = vec4(0.3, 0.6, 1, 0.5); }'));
g.linkProgram(p); g.useProgram(p);
const triangles = 11000;
const xy = new Float32Array(6 * triangles);
for (let i = 0; i < triangles; i++) {
  const x = (i % 120) / 60 - 1, y = Math.floor(i / 120) / 60 - 1;
  xy.set([x, y, x + 0.01, y, x, y + 0.01], 6 * i);
}
g.bindBuffer(g.ARRAY_BUFFER, g.createBuffer()); g.bufferData(g.ARRAY_BUFFER, xy, g.STREAM_DRAW);
g.enableVertexAttribArray(0); g.vertexAttribPointer(0, 2, g.FLOAT, false, 0, 0);
g.enable(g.BLEND); g.blendFunc(g.ONE, g.ONE_MINUS_SRC_ALPHA);
// A fixed, deterministic amount of work: the same loop count every frame.
const spin = (n) => { let x = 0; for (let i = 0; i < n; i++) x = (x * 1.0000001 + i) % 1e9; return x; };
window.frames = (n, loops, present) => new Promise((done) => {
  const wall = []; let k = 0;
  const frame = () => {
    const t0 = performance.now(); spin(loops); wall.push(performance.now() - t0);
    if (present) {
      g.clearColor(k++ % 2, 0, 0, 1); g.clear(g.COLOR_BUFFER_BIT);
      g.drawArrays(g.TRIANGLES, 0, 3 * triangles);
    }
    if (wall.length < n) requestAnimationFrame(frame); else done(wall);
  };
  requestAnimationFrame(frame);
});
</script></body></html>`;
  const server = http.createServer((req, res) => { res.writeHead(200, { 'content-type': 'text/html' }); res.end(html); });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const browser = await chromium.launch(launchOptions);
  try {
    const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    assert.ok(await page.evaluate(() => document.getElementById('c').getContext('webgl2') !== null), 'WebGL2 is available');
    await page.evaluate(() => window.frames(60, 2e5, false)); // warm the JIT up
    const gpu = chromiumProcesses('gpu-process');
    for (const present of [false, true]) {
      const before = cpuSeconds(gpu);
      const t0 = performance.now();
      const xs = (await page.evaluate(([p]) => window.frames(240, 2e5, p), [present])).sort((a, b) => a - b);
      const share = (100 * (cpuSeconds(gpu) - before)) / ((performance.now() - t0) / 1000);
      assert.equal(xs.length, 240, 'the page ran its frames');
      const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
      console.log(`baseline, the same script work every frame, WebGL ${present ? 'presenting every frame' : 'idle'}: ` +
        `mean ${mean.toFixed(1)} ms, 95th percentile ${xs[227].toFixed(1)} ms, worst ${xs[239].toFixed(1)} ms; ` +
        `GPU process ${share.toFixed(0)} % of one core`);
    }
  } finally {
    await browser.close();
    server.close();
  }
});
