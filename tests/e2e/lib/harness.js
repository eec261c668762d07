// Shared pieces of the end-to-end tests: start `ceilsim serve` on a free port, open Debian's
// chromium through playwright-core (never a downloaded browser), and small HTTP helpers.
"use strict";
const { spawn } = require("node:child_process");
const path = require("node:path");
const fs = require("node:fs");

let playwright;
try {
  playwright = require("playwright-core");
} catch (e) {
  throw new Error("tests/e2e/node_modules is missing: run `npm ci` in tests/e2e (tools/test.sh does)");
}

const BINARY = process.env.CEILSIM_BINARY || path.join(__dirname, "..", "..", "..", "build", "bin", "ceilsim");
const CHROMIUM = process.env.CEILSIM_CHROMIUM || "/usr/bin/chromium";

// How much slower than an optimised build the server is allowed to be: 1 in the normal build,
// where every time bound of the tests is the promise itself (docs/reliability.md); a sanitizer's
// build sets more (tests/e2e/CMakeLists.txt: CEILSIM_TIME_FACTOR). Every wait, deadline and
// latency bound of the tests goes through scaled(); the server's own limits (header and body
// deadlines, eviction age) never do: they are its options, and the tests that time them pass
// them explicitly.
const TIME_FACTOR = (() => {
  const text = process.env.CEILSIM_TIME_FACTOR;
  if (text === undefined || text === "") return 1;
  const f = Number(text);
  if (!Number.isFinite(f) || f < 1 || f > 100)
    throw new Error(`CEILSIM_TIME_FACTOR must be a number from 1 to 100, not "${text}"`);
  return f;
})();
const scaled = ms => ms * TIME_FACTOR;

// Starts `ceilsim serve --port 0 ...`; resolves once it printed its address.
function startServer(args = [], { timeoutMs = scaled(30000) } = {}) {
  if (!fs.existsSync(BINARY)) throw new Error(`ceilsim binary not found at ${BINARY} (set CEILSIM_BINARY)`);
  const child = spawn(BINARY, ["serve", "--port", "0", ...args], { stdio: ["ignore", "pipe", "pipe"] });
  let stdout = "", stderr = "";
  child.stdout.on("data", d => (stdout += d));
  child.stderr.on("data", d => (stderr += d));
  let stopping = false;
  const exited = new Promise(resolve => child.on("exit", (code, signal) => {
    // A server that ends on its own (a crash, a sanitizer's report: TSan exits 66) is said at
    // once, with what it wrote; stop() then fails the test.
    if (!stopping)
      console.error(`# ceilsim serve (pid ${child.pid}) exited on its own: code ${code}, signal ${signal}\n` +
                    `# its stderr:\n${stderr.replace(/^/gm, "#   ")}`);
    resolve({ code, signal, unexpected: !stopping });
  }));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      child.kill("SIGKILL");
      reject(new Error(`ceilsim serve did not print its address within ${timeoutMs} ms\nstderr: ${stderr}`));
    }, timeoutMs);
    const check = () => {
      const m = /http:\/\/([^\s/]+):(\d+)\//.exec(stdout);
      if (m) {
        clearTimeout(timer);
        const server = {
          child, port: +m[2], url: `http://127.0.0.1:${m[2]}`,
          get stdout() { return stdout; }, get stderr() { return stderr; }, exited,
          // SIGTERM and wait; resolves with the exit status.
          // A server that had ended on its own, or that SIGTERM did not end with 0, is an error.
          async stop() {
            if (child.exitCode === null && child.signalCode === null) {
              stopping = true;
              child.kill("SIGTERM");
            }
            const t = setTimeout(() => child.kill("SIGKILL"), scaled(10000));
            const r = await exited;
            clearTimeout(t);
            if (r.unexpected || r.code !== 0)
              throw new Error(`ceilsim serve ${r.unexpected ? "had exited on its own" : "did not stop cleanly"}: ` +
                              `code ${r.code}, signal ${r.signal}\nstderr: ${stderr}`);
            return r;
          },
        };
        resolve(server);
      }
    };
    child.stdout.on("data", check);
    exited.then(({ code }) => {
      clearTimeout(timer);
      reject(new Error(`ceilsim serve exited (${code}) before listening\nstderr: ${stderr}`));
    });
  });
}

async function launchBrowser() {
  return playwright.chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run"],
  });
}

// Opens the page at the given viewport and waits for the first frame of that size.
async function openViewer(browser, url, { width = 1280, height = 800, dpr = 1 } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: dpr });
  context.setDefaultTimeout(scaled(30000));
  const page = await context.newPage();
  await page.goto(url);
  await page.waitForFunction(([w, h]) => window.ceilsim && window.ceilsim.width === w && window.ceilsim.height === h,
                             [Math.round(width * dpr), Math.round(height * dpr)], { timeout: scaled(30000) });
  return page;
}

// fetch() with the reason of a failure in its message (undici says only "fetch failed").
async function fetchOrSay(url, options = {}) {
  try {
    return await fetch(url, options);
  } catch (e) {
    const c = e.cause;
    throw new Error(`${options.method || "GET"} ${url}: ${e.message}` +
                    (c ? ` (${c.code || c.name || ""}: ${c.message})` : ""), { cause: e });
  }
}

async function getJson(url, options = {}) {
  const res = await fetchOrSay(url, options);
  const text = await res.text();
  let body = null;
  try { body = JSON.parse(text); } catch (e) { body = text; }
  return { status: res.status, body, headers: res.headers };
}

async function postJson(url, value, headers = {}) {
  return getJson(url, { method: "POST", body: typeof value === "string" ? value : JSON.stringify(value),
                        headers: { "Content-Type": "application/json", ...headers } });
}

// Polls fn() until it returns a truthy value or the timeout (scaled by the time factor) passes.
async function until(fn, { timeoutMs = 15000, intervalMs = 50, what = "condition" } = {}) {
  const end = Date.now() + scaled(timeoutMs);
  let last;
  while (Date.now() < end) {
    last = await fn();
    if (last) return last;
    await new Promise(r => setTimeout(r, intervalMs));
  }
  throw new Error(`timed out waiting for ${what} after ${scaled(timeoutMs)} ms (last: ${JSON.stringify(last)})`);
}

// Centre of a named widget from /api/widgets, in framebuffer pixels.
async function widgetCentre(url, name) {
  const { body } = await getJson(`${url}/api/widgets`);
  const r = body[name];
  if (!r) throw new Error(`no widget "${name}" in /api/widgets: ${Object.keys(body).join(", ")}`);
  return { x: (r[0] + r[2]) / 2, y: (r[1] + r[3]) / 2, rect: r };
}

// Pixels of the page's canvas (what the viewer sees) as {width, height, data: RGBA array}.
async function canvasPixels(page, rect) {
  return page.evaluate(r => {
    const c = document.getElementById("screen");
    const g = c.getContext("2d");
    const [x, y, w, h] = r || [0, 0, c.width, c.height];
    const d = g.getImageData(x, y, w, h);
    return { width: d.width, height: d.height, data: Array.from(d.data) };
  }, rect);
}

module.exports = { BINARY, TIME_FACTOR, scaled, fetchOrSay, startServer, launchBrowser, openViewer, getJson, postJson, until, widgetCentre, canvasPixels };
