// Soak of `ceilsim serve` (docs/reliability.md): N viewers in headless chromium plus a stream of
// input batches and API calls for a while; samples the server's resident memory and open files
// every 10 s and fails when either grows after the first minute's settling. The map is reset
// every minute (it grows with each measure by design).
//   node tests/e2e/soak.js [--minutes 10] [--viewers 4]
// Not a CTest test (it runs for minutes): tools/soak.sh runs it.
'use strict';
const fs = require('node:fs');
const h = require('./lib/harness');

const args = process.argv.slice(2);
const opt = (name, d) => {
  const i = args.indexOf(name);
  return i >= 0 ? +args[i + 1] : d;
};
const minutes = opt('--minutes', 10), viewers = opt('--viewers', 4);

function sample(pid) {
  const status = fs.readFileSync(`/proc/${pid}/status`, 'utf8');
  const rss = +/VmRSS:\s+(\d+)/.exec(status)[1];
  const threads = +/Threads:\s+(\d+)/.exec(status)[1];
  return {rss_mb: rss / 1024, fds: fs.readdirSync(`/proc/${pid}/fd`).length, threads};
}

(async () => {
  const server = await h.startServer(['--size', '800x600', '--viewers', String(viewers)]);
  const browser = await h.launchBrowser();
  const pages = [];
  for (let i = 0; i < viewers; ++i)
    pages.push(await h.openViewer(browser, server.url, {width: 800, height: 600}));
  const end = Date.now() + minutes * 60000;
  const samples = [];
  let inputs = 0, commands = 0;
  const t0 = Date.now();
  let next = t0, nextReset = t0 + 60000, resets = 0;
  while (Date.now() < end) {
    // Input: hovers and wheel over the 3D view from every page, a drive / turn now and then.
    for (const p of pages) {
      await p.mouse.move(200 + Math.random() * 400, 150 + Math.random() * 300);
      ++inputs;
    }
    if (Math.random() < 0.1) {
      const r = await h.postJson(
          `${server.url}/api/command`, Math.random() < 0.5 ? {turn: 15} : {measure: true});
      if (r.status !== 200) throw new Error(`command answered ${r.status}`);
      ++commands;
    }
    if (Date.now() >= nextReset) {
      // The map grows with every measure by design: reset it each minute, so what is left
      // growing is the server's own (a leak), not the robot's map.
      const r = await h.postJson(`${server.url}/api/command`, {reset: 'map'});
      if (r.status !== 200) throw new Error(`reset answered ${r.status}`);
      ++resets;
      nextReset += 60000;
    }
    if (Date.now() >= next) {
      const st = await h.getJson(`${server.url}/api/state`);
      const s = {
        t_s: Math.round((Date.now() - t0) / 1000),
        ...sample(server.child.pid),
        map_points: st.body && st.body.counts && st.body.counts.map_points
      };
      samples.push(s);
      console.log(JSON.stringify(s));
      next += 10000;
    }
    await new Promise(r => setTimeout(r, 100));
  }
  await browser.close();
  const code = await server.stop();
  // After the first minute: memory within 10 % (and 20 MB) of its settled level, files flat.
  const settled = samples.filter(s => s.t_s >= 60);
  const first = settled[0] || samples[0], last = samples[samples.length - 1];
  const grew = last.rss_mb - first.rss_mb;
  const fdGrew = Math.max(...settled.map(s => s.fds)) - first.fds;
  console.log(JSON.stringify({
    minutes,
    viewers,
    inputs,
    commands,
    resets,
    rss_first_mb: first.rss_mb,
    rss_last_mb: last.rss_mb,
    rss_max_mb: Math.max(...samples.map(s => s.rss_mb)),
    fds_first: first.fds,
    fds_max: Math.max(...samples.map(s => s.fds)),
    exit: code
  }));
  if (grew > Math.max(20, 0.1 * first.rss_mb) || fdGrew > 4 || code.code !== 0) {
    console.error(`soak: FAILED (memory grew ${grew.toFixed(1)} MB, open files grew ${
        fdGrew}, exit ${JSON.stringify(code)})`);
    process.exit(1);
  }
  console.log('soak: memory and open files flat');
})().catch(e => {
  console.error(e);
  process.exit(1);
});
