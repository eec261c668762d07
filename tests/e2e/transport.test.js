// The page, the frame stream and the input path, against the probe UI (`--ui probe`), which
// counts clicks and echoes keys and text: nothing here depends on the simulator.
"use strict";
const test = require("node:test");
const assert = require("node:assert/strict");
const h = require("./lib/harness");

test("probe UI in the browser", async t => {
  const server = await h.startServer(["--ui", "probe"]);
  const browser = await h.launchBrowser();
  t.after(async () => { await browser.close(); await server.stop(); });
  const page = await h.openViewer(browser, server.url, { width: 1280, height: 800 });

  await t.test("the page shows the UI at the window's size", async () => {
    const state = (await h.getJson(`${server.url}/api/state`)).body;
    assert.deepEqual(state.frame, { width: 1280, height: 800 });
    // The probe window's title bar and button are drawn: many distinct colours in its area,
    // the bare background (0.10, 0.10, 0.11) outside it.
    const win = await h.canvasPixels(page, [10, 10, 420, 300]);
    const colours = new Set();
    for (let i = 0; i < win.data.length; i += 4) colours.add(win.data[i] << 16 | win.data[i + 1] << 8 | win.data[i + 2]);
    assert.ok(colours.size > 20, `only ${colours.size} colours in the probe window`);
    const bg = await h.canvasPixels(page, [900, 600, 1, 1]);
    assert.ok(Math.abs(bg.data[0] - 26) <= 3 && Math.abs(bg.data[2] - 28) <= 3, `background ${bg.data.slice(0, 3)}`);
  });

  await t.test("clicks are not lost, even press and release in one batch", async () => {
    await h.postJson(`${server.url}/api/command`, { reset: "clicks" });
    const b = await h.widgetCentre(server.url, "Click me");
    for (let i = 0; i < 5; i++) await page.mouse.click(b.x, b.y);  // through the page
    // The page's clicks first: its requests may still be on their way when page.mouse.click
    // returns, and a script's press landing between the page's press and release would make
    // two sources share one mouse button (two presses, one click).
    await h.until(async () => (await h.getJson(`${server.url}/api/state`)).body.clicks === 5,
                  { what: "5 clicks from the page", timeoutMs: 10000 });
    // Three complete clicks in one request: the feeder spreads them over frames.
    const click = [{ t: "button", button: 0, down: true }, { t: "button", button: 0, down: false }];
    const r = await h.postJson(`${server.url}/input`, [{ t: "move", x: b.x, y: b.y }, ...click, ...click, ...click]);
    assert.equal(r.status, 204);
    await h.until(async () => (await h.getJson(`${server.url}/api/state`)).body.clicks === 8,
                  { what: "8 clicks", timeoutMs: 10000 });
    await new Promise(r => setTimeout(r, h.scaled(300)));  // and no ninth
    assert.equal((await h.getJson(`${server.url}/api/state`)).body.clicks, 8);
  });

  await t.test("typing into a text field", async () => {
    const f = await h.widgetCentre(server.url, "Text");
    await page.mouse.click(f.x, f.y);
    await page.keyboard.type("3.25 m/s");
    await page.keyboard.press("Backspace");
    await page.keyboard.press("Shift+KeyA");  // shift reaches the UI as a modifier: "A"
    await h.until(async () => (await h.getJson(`${server.url}/api/state`)).body.text === "3.25 m/A",
                  { what: "the typed text" });
  });

  await t.test("keys arrive with their modifiers", async () => {
    await page.mouse.click(900, 600);  // leave the text field
    const before = (await h.getJson(`${server.url}/api/state`)).body.key_presses;
    await page.keyboard.press("KeyW");
    await h.until(async () => {
      const s = (await h.getJson(`${server.url}/api/state`)).body;
      return s.key_presses > before && s.last_key === "W";
    }, { what: "W pressed" });
  });

  await t.test("frames are sent only when something changed", async () => {
    // Let the last input settle: nothing published for 500 ms (under load the settling frames
    // and the whole frame sent on going idle can take longer than a fixed pause).
    let a = (await h.getJson(`${server.url}/api/state`)).body.server;
    await h.until(async () => {
      await new Promise(r => setTimeout(r, 500));
      const now = (await h.getJson(`${server.url}/api/state`)).body.server;
      const still = now.frames_published === a.frames_published;
      a = now;
      return still;
    }, { what: "the picture to settle", timeoutMs: 20000 });
    const seen = await page.evaluate(() => window.ceilsim.frames);
    await new Promise(r => setTimeout(r, 1500));
    const b = (await h.getJson(`${server.url}/api/state`)).body.server;
    assert.equal(b.frames_published, a.frames_published, "frames published while idle");
    assert.ok(b.frames_rendered - a.frames_rendered <= 3, `${b.frames_rendered - a.frames_rendered} frames rendered idle`);
    assert.equal(await page.evaluate(() => window.ceilsim.frames), seen);
    // And a change is sent: the mouse moves over the button (hover colour).
    const b2 = await h.widgetCentre(server.url, "Click me");
    await page.mouse.move(b2.x, b2.y);
    await h.until(() => page.evaluate(n => window.ceilsim.frames > n, seen), { what: "a frame after a hover" });
  });

  await t.test("resizing the page resizes the frames", async () => {
    await page.setViewportSize({ width: 900, height: 600 });
    await h.until(() => page.evaluate(() => window.ceilsim.width === 900 && window.ceilsim.height === 600),
                  { what: "900x600 frames" });
    const state = (await h.getJson(`${server.url}/api/state`)).body;
    assert.deepEqual(state.frame, { width: 900, height: 600 });
  });

  await t.test("device pixel ratio 2: frames at twice the CSS size, clicks land", async () => {
    const hi = await h.openViewer(browser, server.url, { width: 500, height: 400, dpr: 2 });
    assert.deepEqual((await h.getJson(`${server.url}/api/state`)).body.frame, { width: 1000, height: 800 });
    await h.postJson(`${server.url}/api/command`, { reset: "clicks" });
    const b = await h.widgetCentre(server.url, "Click me");
    await hi.mouse.click(b.x / 2, b.y / 2);  // CSS pixels
    await h.until(async () => (await h.getJson(`${server.url}/api/state`)).body.clicks === 1, { what: "1 click" });
    await hi.context().close();
  });

  await t.test("a second viewer sees the same picture", async () => {
    const second = await h.openViewer(browser, server.url, { width: 900, height: 600 });
    await h.postJson(`${server.url}/api/command`, { reset: "clicks" });
    const b = await h.widgetCentre(server.url, "Click me");
    await page.mouse.click(b.x, b.y);
    await h.until(async () => (await h.getJson(`${server.url}/api/state`)).body.clicks === 1, { what: "1 click" });
    // Both pages on the same newest frame, unchanged for 500 ms (no API calls meanwhile: each
    // renders a few frames).
    await h.until(async () => {
      const a = [await page.evaluate(() => window.ceilsim.sequence), await second.evaluate(() => window.ceilsim.sequence)];
      await new Promise(r => setTimeout(r, 500));
      const b = [await page.evaluate(() => window.ceilsim.sequence), await second.evaluate(() => window.ceilsim.sequence)];
      return a[0] === b[0] && a[1] === b[1] && b[0] === b[1];
    }, { what: "both viewers to show the newest frame", timeoutMs: 20000 });
    const p1 = await h.canvasPixels(page, [10, 10, 420, 300]);
    const p2 = await h.canvasPixels(second, [10, 10, 420, 300]);
    let diff = 0;
    for (let i = 0; i < p1.data.length; i++) diff = Math.max(diff, Math.abs(p1.data[i] - p2.data[i]));
    assert.equal(diff, 0, "the two canvases differ");
    await second.context().close();
  });

  await t.test("a viewer that stops reading does not hold up the others", async () => {
    const net = require("node:net");
    const stuck = net.connect({ host: "127.0.0.1", port: server.port });
    await new Promise(r => stuck.once("connect", r));
    stuck.setRecvBufferSize?.(4096);
    stuck.write(`GET /stream HTTP/1.1\r\nHost: 127.0.0.1:${server.port}\r\n\r\n`);
    stuck.pause();  // never reads: its socket buffers fill after a few frames
    try {
      // Make many different frames (hover on and off the button) and check the page gets them.
      // Each move waits for its frame (up to 2 s): moves sent faster than the server draws fold
      // into one frame's input, and on then off the button draws nothing new.
      const b = await h.widgetCentre(server.url, "Click me");
      const frames = () => page.evaluate(() => window.ceilsim.frames);
      const before = await frames();
      const end = Date.now() + h.scaled(20000);
      for (let i = 0; i < 20 && (await frames()) < before + 10 && Date.now() < end; i++) {
        for (const [x, y] of [[b.x, b.y], [600, 500]]) {
          const n = await frames();
          await page.mouse.move(x, y);
          const wait = Date.now() + h.scaled(2000);
          while ((await frames()) <= n && Date.now() < wait) await new Promise(r => setTimeout(r, 20));
        }
      }
      const got = (await frames()) - before;
      assert.ok(got >= 10, `${got} frames while a viewer is stuck`);
      const t0 = Date.now();
      assert.equal((await h.getJson(`${server.url}/api/state`)).status, 200);
      assert.ok(Date.now() - t0 < h.scaled(5000), "the API answered slowly");
    } finally {
      stuck.destroy();
    }
  });

  await t.test("a malformed input batch gets 400 and the server keeps serving", async () => {
    const bad = ["{", "[{\"t\":\"move\",\"x\":1}]", "[{\"t\":\"warp\"}]", "{\"t\":\"move\"}",
                 "[{\"t\":\"button\",\"button\":7,\"down\":true}]", "[{\"t\":\"resize\",\"width\":1e9,\"height\":5}]",
                 "[{\"t\":\"move\",\"x\":1,\"y\":2},]", "\u0000\u0001", "[" + "[".repeat(100) + "]".repeat(101),
                 JSON.stringify([{ t: "text", text: "x".repeat(300) }]), "x".repeat(70000)];
    for (const body of bad) {
      const r = await h.postJson(`${server.url}/input`, body);
      assert.ok(r.status === 400 || r.status === 413, `status ${r.status} for ${body.slice(0, 40)}`);
      if (r.status === 400) assert.match(r.body.error, /input/);
    }
    const before = await page.evaluate(() => window.ceilsim.frames);
    assert.equal((await h.getJson(`${server.url}/api/state`)).status, 200);
    await page.mouse.move(20, 20);
    await page.mouse.move(300, 200);
    await h.until(() => page.evaluate(n => window.ceilsim.frames > n, before), { what: "frames after bad input" });
  });

  await t.test("SIGTERM stops the server cleanly", async () => {
    const r = await server.stop();
    assert.equal(r.code, 0, server.stderr);
    assert.match(server.stderr, /stopped/);
  });
});
