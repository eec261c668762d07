// Runs the end-to-end tests (`node run.js [file ...]`); CTest calls it once per file. Fails
// loudly when `npm ci` has not been run here.
"use strict";
const fs = require("node:fs");
const path = require("node:path");
const { spawnSync } = require("node:child_process");

if (!fs.existsSync(path.join(__dirname, "node_modules", "playwright-core"))) {
  console.error("tests/e2e: node_modules/playwright-core is missing. Run `npm ci` in tests/e2e " +
                "(tools/test.sh does); the tests use Debian's /usr/bin/chromium, no browser download.");
  process.exit(1);
}
const files = process.argv.slice(2).length ? process.argv.slice(2)
  : fs.readdirSync(__dirname).filter(f => f.endsWith(".test.js"));
const r = spawnSync(process.execPath, ["--test", "--test-concurrency=1", ...files.map(f => path.resolve(__dirname, f))],
                    { stdio: "inherit", cwd: __dirname });
process.exit(r.status === null ? 1 : r.status);
