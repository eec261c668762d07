#!/usr/bin/env node
// Benchmarks of `ceilsim serve` in headless chromium on loopback (docs/web.md "## Benchmarks"):
//   1. frames/s reaching the page while a slider is dragged (target >= 20),
//   2. click-to-visible-frame latency, median of 20 clicks (target <= 100 ms),
//   3. server CPU while a viewer is connected and nothing happens (target < 5 % of a core).
// While dragging it also reports the frames the server published (and how many were deltas) and
// the CPU the server and chromium (all its processes) used.
// Usage: node tools/bench_web/bench_web.js [--binary build/bin/ceilsim] [--ui sim|probe] [--slider NAME]
// Uses tests/e2e's playwright-core (run `npm ci` in tests/e2e first) and /usr/bin/chromium.
"use strict";
const path = require("node:path");
const fs = require("node:fs");
const args = process.argv.slice(2);
const opt = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : dflt; };
const root = path.join(__dirname, "..", "..");
process.env.CEILSIM_BINARY = path.resolve(opt("--binary", process.env.CEILSIM_BINARY || path.join(root, "build", "bin", "ceilsim")));
const h = require(path.join(root, "tests", "e2e", "lib", "harness.js"));
const ui = opt("--ui", "sim");
const slider = opt("--slider", ui === "probe" ? "Value" : "camera.hfov");
const toggle = opt("--toggle", ui === "probe" ? "Toggle" : "Colour");
const W = 1280, H = 800;
const sleep = ms => new Promise(r => setTimeout(r, ms));

function cpuSeconds(pid) {  // utime + stime of the process, /proc/<pid>/stat fields 14 and 15
  const f = fs.readFileSync(`/proc/${pid}/stat`, "utf8").split(") ")[1].split(" ");
  return (+f[11] + +f[12]) / 100;  // USER_HZ = 100 on Linux
}
// CPU seconds of the processes below `root` (this node's children: chromium, the server), `skip` excluded.
function treeCpuSeconds(root, skip) {
  const children = {}, cpu = {};
  for (const d of fs.readdirSync("/proc")) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const f = fs.readFileSync(`/proc/${d}/stat`, "utf8").split(") ")[1].split(" ");
      (children[f[1]] = children[f[1]] || []).push(d);
      cpu[d] = (+f[11] + +f[12]) / 100;
    } catch (e) { /* gone meanwhile */ }
  }
  let sum = 0;
  const todo = [...(children[String(root)] || [])];
  while (todo.length) {
    const p = todo.pop();
    if (p === String(skip)) continue;
    sum += cpu[p] || 0;
    todo.push(...(children[p] || []));
  }
  return sum;
}
const median = a => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };
async function quiet(page, ms = 400) {  // waits until no frame arrived for `ms`
  for (;;) {
    const n = await page.evaluate(() => window.ceilsim.frames);
    await sleep(ms);
    if (await page.evaluate(() => window.ceilsim.frames) === n) return;
  }
}

(async () => {
  const server = await h.startServer(["--ui", ui]);
  const browser = await h.launchBrowser();
  try {
    const page = await h.openViewer(browser, server.url, { width: W, height: H });
    await quiet(page);

    // 1. Slider drag: 5 s of mouse moves at 60 Hz sweeping the slider back and forth.
    const s = await h.widgetCentre(server.url, slider);
    const [x0, , x1] = s.rect;
    await page.mouse.move(x0 + 4, s.y);
    await page.mouse.down();
    const st0 = (await h.getJson(`${server.url}/api/state`)).body.server;
    const sc0 = cpuSeconds(server.child.pid), bc0 = treeCpuSeconds(process.pid, server.child.pid);
    const f0 = await page.evaluate(() => window.ceilsim.frames), t0 = Date.now();
    let moves = 0;
    for (let i = 0; Date.now() - t0 < 5000; i++) {
      const phase = ((Date.now() - t0) % 2000) / 1000;  // 2 s period
      const f = phase < 1 ? phase : 2 - phase;
      await page.mouse.move(x0 + 4 + f * (x1 - x0 - 8), s.y);
      moves++;
      const wait = t0 + (i + 1) * 1000 / 60 - Date.now();  // 60 moves/s when the browser keeps up
      if (wait > 0) await sleep(wait);
    }
    const f1 = await page.evaluate(() => window.ceilsim.frames), seconds = (Date.now() - t0) / 1000;
    const serverCpu = cpuSeconds(server.child.pid) - sc0, browserCpu = treeCpuSeconds(process.pid, server.child.pid) - bc0;
    await page.mouse.up();
    const fps = (f1 - f0) / seconds;
    await quiet(page);
    const st1 = (await h.getJson(`${server.url}/api/state`)).body.server;
    const drag = {
      frames_published: st1.frames_published - st0.frames_published, deltas: st1.delta_frames - st0.delta_frames,
      server_cpu_percent: +(serverCpu / seconds * 100).toFixed(0), chromium_cpu_percent: +(browserCpu / seconds * 100).toFixed(0),
      server_cpu_ms_per_frame: +(serverCpu * 1000 / Math.max(1, st1.frames_published - st0.frames_published)).toFixed(1),
    };

    // 2. Click latency: the page's own mousedown time to the first frame drawn after it.
    await page.evaluate(() => {
      window.ceilsim.downs = [];
      document.getElementById("screen").addEventListener("mousedown", () => window.ceilsim.downs.push(performance.now()), true);
    });
    const c = await h.widgetCentre(server.url, toggle);
    const latencies = [];
    for (let i = 0; i < 20; i++) {
      await page.mouse.move(c.x, c.y);
      await quiet(page, 300);
      await page.mouse.click(c.x, c.y);
      const ms = await h.until(() => page.evaluate(() => {
        const t = window.ceilsim.downs[window.ceilsim.downs.length - 1];
        const f = window.ceilsim.frameTimes.find(x => x > t);
        return f === undefined ? 0 : f - t;
      }), { what: "a frame after the click" });
      latencies.push(ms);
      await quiet(page, 300);
    }
    // 3. Idle CPU with the viewer connected.
    await quiet(page, 500);
    const c0 = cpuSeconds(server.child.pid), w0 = Date.now();
    await sleep(10000);
    const idle = (cpuSeconds(server.child.pid) - c0) / ((Date.now() - w0) / 1000) * 100;
    const state = (await h.getJson(`${server.url}/api/state`)).body.server;

    console.log(JSON.stringify({
      ui, size: `${W}x${H}`, slider, toggle,
      slider_drag_fps: +fps.toFixed(1), mouse_moves_per_s: +(moves / seconds).toFixed(1), drag,
      click_latency_ms: { median: +median(latencies).toFixed(1), min: +Math.min(...latencies).toFixed(1),
                          max: +Math.max(...latencies).toFixed(1) },
      idle_cpu_percent_of_core: +idle.toFixed(2),
      last_render_ms: state.render_ms, last_encode_ms: state.encode_ms,
    }, null, 1));
  } finally {
    await browser.close();
    await server.stop();
  }
})().catch(e => { console.error(e); process.exit(1); });
