// The simulator's UI in the browser and the scripting API (the default `--ui sim`).
"use strict";
const test = require("node:test");
const assert = require("node:assert/strict");
const { spawnSync } = require("node:child_process");
const h = require("./lib/harness");

// A binary built without engine/sim or the UI says so; these tests then have nothing to test.
const probe = spawnSync(h.BINARY, ["serve", "--port", "1", "--host", "256.0.0.1"], { encoding: "utf8", timeout: h.scaled(20000) });
const noSim = /built without the simulator's UI/.test(probe.stderr);

const near = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b} (tol ${tol})`);
const wrapDeg = d => ((d + 540) % 360 + 360) % 360 - 180;

test("simulator UI in the browser", { skip: noSim && "ceilsim built without the simulator's UI" }, async t => {
  const server = await h.startServer([]);
  const browser = await h.launchBrowser();
  t.after(async () => { await browser.close(); await server.stop(); });
  const page = await h.openViewer(browser, server.url, { width: 1280, height: 800 });
  const state = async () => (await h.getJson(`${server.url}/api/state`)).body;

  await t.test("the page shows the UI with its panels", async () => {
    const s = await state();
    assert.equal(s.ui, "sim");
    assert.equal(s.server.frame_width, 1280);
    for (const name of ["Measure", "Forward", "Range image", "World file", "Load world"])
      await h.widgetCentre(server.url, name);
  });

  await t.test("clicking Measure changes the range panel", async () => {
    const r = (await h.widgetCentre(server.url, "Range image")).rect.map(Math.round);
    const rect = [r[0], r[1], r[2] - r[0], r[3] - r[1]];
    // The panel shows the view after a 90 deg turn (each step measures); resetting the robot
    // moves it back without measuring, so Measure must show a different view.
    await h.postJson(`${server.url}/api/command`, { turn: 90 });
    const reset = await h.postJson(`${server.url}/api/command`, { reset: "robot" });
    assert.equal(reset.body.counts.measurements, (await state()).counts.measurements);
    await new Promise(res => setTimeout(res, h.scaled(400)));
    const old = await h.canvasPixels(page, rect);
    const m = await h.widgetCentre(server.url, "Measure");
    await page.mouse.click(m.x, m.y);
    const after = await h.until(async () => { const s = await state(); return s.counts.measurements > reset.body.counts.measurements && s; },
                                { what: "a measurement" });
    assert.equal(after.counts.measurements, reset.body.counts.measurements + 1, "one click, one measurement");
    await h.until(async () => {
      const now = await h.canvasPixels(page, rect);
      let changed = 0;
      for (let i = 0; i < now.data.length; i += 4) if (Math.abs(now.data[i] - old.data[i]) > 8) changed++;
      return changed > now.data.length / 4 / 20;  // more than 5 % of the panel's pixels
    }, { what: "the range panel to change" });
  });

  await t.test("driving with the keyboard moves the true pose", async () => {
    await page.mouse.click(640, 790);  // focus the page, away from text fields
    const a = await state();
    await page.keyboard.down("KeyW");
    await page.keyboard.up("KeyW");
    const b = await h.until(async () => {
      const s = await state();
      return s.counts.queued_motions === 0 && s.counts.measurements > a.counts.measurements && s;
    }, { what: "the drive step" });
    const d = Math.hypot(b.true.x - a.true.x, b.true.y - a.true.y);
    // One W press = one step of max_step_distance (0.1 m in the default scenario) along the yaw.
    if (b.counts.bumps === a.counts.bumps) {
      near(d, 0.1, 1e-4, "distance driven");
      near(Math.atan2(b.true.y - a.true.y, b.true.x - a.true.x) * 180 / Math.PI, a.true.yaw_deg, 0.01, "direction");
    }
  });

  await t.test("typing a world file into its field; a bad one shows the error and keeps the world", async () => {
    const before = await state();
    const f = await h.widgetCentre(server.url, "World file");
    await page.mouse.click(f.x, f.y);
    await page.keyboard.press("Control+KeyA");
    await page.keyboard.press("Backspace");
    await page.keyboard.type("/nonexistent/world.yaml");
    await page.keyboard.press("Enter");
    const l = await h.widgetCentre(server.url, "Load world");
    await page.mouse.click(l.x, l.y);
    const s = await h.until(async () => { const s = await state(); return s.status_is_error && s; },
                            { what: "an error status" });
    // A served UI takes world names only (docs/reliability.md): the path is refused unread.
    assert.match(s.status, /takes a world name, not a path/);
    assert.equal(s.world, before.world);
  });

  await t.test("API: drive, turn, measure, reset, load_world, files", async () => {
    const a = await state();
    const turned = await h.postJson(`${server.url}/api/command`, { turn: 30 });
    assert.equal(turned.status, 200);
    near(wrapDeg(turned.body.true.yaw_deg - a.true.yaw_deg), 30, 1e-6, "turn");
    const driven = await h.postJson(`${server.url}/api/command`, { drive: 0.25 });
    assert.equal(driven.status, 200);
    const t0 = turned.body.true, t1 = driven.body.true;
    if (driven.body.counts.bumps === turned.body.counts.bumps) near(Math.hypot(t1.x - t0.x, t1.y - t0.y), 0.25, 1e-4, "drive");
    const measured = await h.postJson(`${server.url}/api/command`, { measure: true });
    assert.equal(measured.body.counts.measurements, driven.body.counts.measurements + 1);
    assert.ok(measured.body.timings_ms.render > 0);

    const pfm = Buffer.from(await (await h.fetchOrSay(`${server.url}/api/range.pfm`)).arrayBuffer());
    const header = pfm.subarray(0, 20).toString("latin1");
    const m = /^Pf\n(\d+) (\d+)\n-1/.exec(header);
    assert.ok(m, `PFM header ${JSON.stringify(header)}`);
    const png = Buffer.from(await (await h.fetchOrSay(`${server.url}/api/range.png`)).arrayBuffer());
    assert.equal(png.subarray(1, 4).toString(), "PNG");
    assert.equal(png.readUInt32BE(16), +m[1]);  // IHDR width
    assert.equal(png[24], 16, "bit depth");
    const ply = Buffer.from(await (await h.fetchOrSay(`${server.url}/api/map.ply`)).arrayBuffer());
    const vertices = +/element vertex (\d+)/.exec(ply.toString("latin1", 0, 400))[1];
    assert.equal(vertices, measured.body.counts.map_points);

    const cleared = await h.postJson(`${server.url}/api/command`, { reset: "map" });
    assert.equal(cleared.body.counts.map_points, 0);
    const home = await h.postJson(`${server.url}/api/command`, { reset: "robot" });
    assert.equal(home.status, 200);
    const bad = await h.postJson(`${server.url}/api/command`, { load_world: "/nonexistent.yaml" });
    assert.equal(bad.status, 403);
    assert.match(bad.body.error, /takes a world name, not a path/);
    const good = await h.postJson(`${server.url}/api/command`, { load_world: "default" });
    assert.equal(good.status, 200, JSON.stringify(good.body));
  });

  await t.test("API: malformed commands get 400 with a message", async () => {
    for (const body of ["", "{", "[]", "{\"drive\": \"far\"}", "{\"turn\": 1e400}", "{\"fly\": 1}",
                        "{\"drive\": 1, \"turn\": 2}", "{\"measure\": false}", "{\"reset\": \"world\"}",
                        "{\"drive\": 1000}", "{\"drive\": 1,}"]) {
      const r = await h.postJson(`${server.url}/api/command`, body);
      assert.equal(r.status, 400, `${body} -> ${r.status}`);
      assert.ok(typeof r.body.error === "string" && r.body.error.length > 5, body);
    }
    assert.equal((await h.getJson(`${server.url}/api/state`)).status, 200);
  });

  await t.test("a camera slider drag reaches the page as deltas; a viewer that joins sees the same picture", async () => {
    // Settled: the page's picture unchanged for 500 ms (API calls are avoided meanwhile: each
    // one renders a few frames, and the statistics panel then changes).
    const settled = pages => h.until(async () => {
      const a = await Promise.all(pages.map(p => p.evaluate(() => window.ceilsim.sequence)));
      await new Promise(r => setTimeout(r, 500));
      const b = await Promise.all(pages.map(p => p.evaluate(() => window.ceilsim.sequence)));
      return a.every((v, i) => v === b[i] && v === b[0]);
    }, { what: "the picture to settle", timeoutMs: 30000 });
    const before = (await state()).server, drawn = await page.evaluate(() => window.ceilsim.deltas);
    const s = await h.widgetCentre(server.url, "camera.hfov");
    await page.mouse.move(s.rect[0] + 4, s.y);
    await page.mouse.down();
    for (let i = 1; i <= 20; i++) {
      await page.mouse.move(s.rect[0] + 4 + i * (s.rect[2] - s.rect[0] - 8) / 20, s.y);
      await new Promise(r => setTimeout(r, h.scaled(40)));
    }
    await page.mouse.up();
    await settled([page]);
    const after = (await state()).server;
    assert.ok(after.delta_frames - before.delta_frames >= 5, `${after.delta_frames - before.delta_frames} deltas`);
    assert.ok(await page.evaluate(n => window.ceilsim.deltas >= n + 5, drawn), "the page drew deltas");
    // The newcomer gets the last whole frame and the newest delta over it: the same pixels.
    const second = await h.openViewer(browser, server.url, { width: 1280, height: 800 });
    await settled([page, second]);
    // Whole canvases, hashed in the page (4 MB of pixels are slow to bring over).
    const digest = p => p.evaluate(() => {
      const c = document.getElementById("screen"), d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let a = 2166136261;
      for (let i = 0; i < d.length; i++) a = Math.imul(a ^ d[i], 16777619);
      return `${c.width}x${c.height} ${a >>> 0}`;
    });
    assert.equal(await digest(second), await digest(page), "the two canvases differ");
    await second.context().close();
  });
});
