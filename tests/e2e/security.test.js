// --token, --viewers, a taken port, bad options.
"use strict";
const test = require("node:test");
const assert = require("node:assert/strict");
const { spawnSync } = require("node:child_process");
const h = require("./lib/harness");

const TOKEN = "s3cret-token_42";

test("token", async t => {
  const server = await h.startServer(["--ui", "probe", "--token", TOKEN]);
  t.after(() => server.stop());

  await t.test("every route without the token gets 401", async () => {
    for (const [method, path] of [["GET", "/"], ["GET", "/stream"], ["POST", "/input"], ["GET", "/api/state"],
                                  ["POST", "/api/command"], ["GET", "/api/range.png"], ["GET", "/nope"]]) {
      const r = await h.fetchOrSay(server.url + path, { method, body: method === "POST" ? "[]" : undefined });
      assert.equal(r.status, 401, `${method} ${path}`);
      await r.text();
    }
    const wrong = await h.fetchOrSay(`${server.url}/api/state`, { headers: { Authorization: `Bearer ${TOKEN}x` } });
    assert.equal(wrong.status, 401);
    const wrong2 = await h.fetchOrSay(`${server.url}/api/state?token=${TOKEN.slice(0, -1)}`);
    assert.equal(wrong2.status, 401);
  });

  await t.test("Bearer header and ?token= are accepted", async () => {
    const a = await h.getJson(`${server.url}/api/state`, { headers: { Authorization: `Bearer ${TOKEN}` } });
    assert.equal(a.status, 200);
    assert.equal(a.body.ui, "probe");
    const b = await h.getJson(`${server.url}/api/state?token=${TOKEN}`);
    assert.equal(b.status, 200);
  });

  await t.test("the page keeps the token in a cookie for its own requests", async () => {
    const browser = await h.launchBrowser();
    t.after(() => browser.close());
    const page = await h.openViewer(browser, `${server.url}/?token=${TOKEN}`, { width: 640, height: 480 });
    assert.equal(new URL(page.url()).search, "", "token left in the address bar");
    const b = await h.widgetCentre(`${server.url}`, "Click me").catch(() => null);
    assert.equal(b, null, "widgets answered without a token");
    const w = await h.getJson(`${server.url}/api/widgets?token=${TOKEN}`);
    const r = w.body["Click me"];
    await page.mouse.click((r[0] + r[2]) / 2, (r[1] + r[3]) / 2);
    await h.until(async () => (await h.getJson(`${server.url}/api/state?token=${TOKEN}`)).body.clicks === 1,
                  { what: "a click through the cookie-authorised /input" });
  });
});

test("--viewers caps the viewers with a clear page", async t => {
  const server = await h.startServer(["--ui", "probe", "--viewers", "1"]);
  const browser = await h.launchBrowser();
  t.after(async () => { await browser.close(); await server.stop(); });
  await h.openViewer(browser, server.url, { width: 640, height: 480 });
  const ctx = await browser.newContext({ viewport: { width: 640, height: 480 } });
  const extra = await ctx.newPage();
  const res = await extra.goto(server.url);
  assert.equal(res.status(), 503);
  assert.match(await extra.textContent("body"), /already has 1 viewer/);
  assert.match(await extra.textContent("body"), /--viewers 1/);
  const stream = await h.fetchOrSay(`${server.url}/stream`);
  assert.equal(stream.status, 503);
  assert.match((await stream.json()).error, /--viewers/);
});

test("a second serve on the same port fails with a clear message", async t => {
  const first = await h.startServer(["--ui", "probe"]);
  t.after(() => first.stop());
  const r = spawnSync(h.BINARY, ["serve", "--ui", "probe", "--port", String(first.port)], { encoding: "utf8", timeout: h.scaled(20000) });
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, new RegExp(`127\\.0\\.0\\.1:${first.port}.*already in use`));
  assert.equal((await h.getJson(`${first.url}/api/state`)).status, 200, "the first server still answers");
});

test("bad options exit with 2 and name the option", () => {
  for (const [args, re] of [[["--port", "70000"], /--port/], [["--viewers", "0"], /--viewers/],
                            [["--token", "short"], /--token/], [["--ui", "tv"], /--ui/]]) {
    const r = spawnSync(h.BINARY, ["serve", ...args], { encoding: "utf8", timeout: h.scaled(20000) });
    assert.equal(r.status, 2, `${args}: ${r.stderr}`);
    assert.match(r.stderr, re);
  }
});

test('another host warns; without a token it makes one, and open needs --no-token', async () => {
  const r = await h.startServer(["--ui", "probe", "--host", "0.0.0.0"]);
  const code = await r.stop();
  assert.equal(code.code, 0);
  assert.match(r.stderr, /warning: listening on 0\.0\.0\.0/);
  assert.match(r.stdout, /\?token=[0-9a-f]{32}/);
  const open = await h.startServer(['--ui', 'probe', '--host', '0.0.0.0', '--no-token']);
  await open.stop();
  assert.match(open.stderr, /warning: --no-token: anyone on the network/);
});
