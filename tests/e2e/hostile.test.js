// `ceilsim serve` against hostile clients on loopback (docs/reliability.md): slow and idle
// connections, file names in requests, a server reachable beyond loopback without a token.
// Clients from 127.0.0.2.. stand for other machines (all of 127/8 is loopback on Linux).
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const net = require('node:net');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const {spawnSync} = require('node:child_process');
const h = require('./lib/harness');

const TOKEN = 'hostile-test-token';
const sleep = ms => new Promise(r => setTimeout(r, ms));

// A TCP connection from `from` that sends `first` (maybe nothing) and then, if `trickle`, one
// more header byte every `trickle` ms; records when the server closed it.
function slowClient(port, from, first, trickle) {
  return new Promise(resolve => {
    const c = {closedAt: null, socket: null, timer: null};
    const s = net.connect({host: '127.0.0.1', port, localAddress: from}, () => {
      if (first) s.write(first);
      if (trickle)
        c.timer = setInterval(() => {
          if (!s.destroyed) s.write('a');
        }, trickle);
      resolve(c);
    });
    c.socket = s;
    s.on('error', () => {});
    s.on('data', () => {});
    s.on('close', () => {
      c.closedAt = Date.now();
      if (c.timer) clearInterval(c.timer);
    });
  });
}

test(
    '256 idle and trickling connections neither delay a request with the token nor stop a viewer\'s stream',
    async t => {
      const server = await h.startServer(['--ui', 'probe', '--token', TOKEN]);
      const clients = [];
      t.after(async () => {
        for (const c of clients) c.socket.destroy();
        await server.stop();
      });
      // A viewer's stream, read throughout.
      const ctl = new AbortController();
      const stream = await h.fetchOrSay(
          `${server.url}/stream`,
          {headers: {Authorization: `Bearer ${TOKEN}`}, signal: ctl.signal});
      assert.equal(stream.status, 200);
      const arrivals = [];
      const reading = (async () => {
        try {
          for await (const chunk of stream.body) arrivals.push(Date.now()), chunk;
        } catch (e) {
        }
      })();
      t.after(() => ctl.abort());

      // 8 other addresses x 24 and 64 from our own: half idle, half with a header trickling in.
      const start = Date.now();
      for (let a = 2; a <= 9; ++a)
        for (let i = 0; i < 24; ++i)
          clients.push(await slowClient(
              server.port, `127.0.0.${a}`, i % 2 ? 'GET / HTTP/1.1\r\nX-A: ' : '',
              i % 2 ? 1000 : 0));
      for (let i = 0; i < 64; ++i)
        clients.push(await slowClient(
            server.port, '127.0.0.1', i % 2 ? 'GET /api/state HTTP/1.1\r\n' : '',
            i % 2 ? 1000 : 0));
      assert.equal(clients.length, 256);
      // The server admits connections after the kernel accepted them, in order: ours come last.
      // Of our 64, 16 may wait for their header; each one beyond closes one (refused with 503,
      // or the longest-waiting evicted), so 48 closed means all 64 admitted. An optimised build
      // has done so by now; under TSan a new thread costs milliseconds and admitting 256 takes
      // seconds. 400 ms later the 16 waiting are older than the eviction age (250 ms): the good
      // request's connection makes room by evicting one.
      const ours = clients.slice(192);
      await h.until(
          () => ours.filter(c => c.closedAt !== null).length >= 48,
          {timeoutMs: 2000, what: 'the server to admit our 64 slow connections'});
      await sleep(400);

      const times = [];
      for (let k = 0; k < 6; ++k) {
        const t0 = Date.now();
        const r = await h.getJson(
            `${server.url}/api/state`, {headers: {Authorization: `Bearer ${TOKEN}`}});
        times.push(Date.now() - t0);
        assert.equal(r.status, 200);
        assert.equal(r.body.ui, 'probe');
        await sleep(300);
      }
      // The target of docs/reliability.md: 1 s (at time factor 1, the normal build).
      assert.ok(
          Math.max(...times) <= h.scaled(1000),
          `answer times ${times.join(', ')} ms (time factor ${h.TIME_FACTOR})`);

      // The header deadline (4 s, the server's own: not scaled) ends every slow connection, idle
      // or trickling, and the stream went on meanwhile (a part at least every 2 s: frames or
      // keep-alive pings). The 2.5 s beyond the deadline are the time to connect and admit 256
      // clients (scaled).
      await h.until(
          () => clients.every(c => c.closedAt !== null),
          {timeoutMs: 8000, what: 'all slow clients closed'});
      const latest = Math.max(...clients.map(c => c.closedAt - start));
      assert.ok(
          latest <= 4000 + h.scaled(2500), `the last slow client was closed after ${latest} ms`);
      const during = arrivals.filter(a => a >= start);
      assert.ok(during.length >= 2, `stream parts during the attack: ${during.length}`);
      for (let i = 1; i < during.length; ++i)
        assert.ok(
            during[i] - during[i - 1] <= h.scaled(3000),
            `the stream paused for ${during[i] - during[i - 1]} ms`);
      assert.ok(Date.now() - arrivals[arrivals.length - 1] <= h.scaled(3000), 'the stream stopped');
    });

test(
    'the token is checked before a body is read; over the cap a client is refused at once',
    async t => {
      const server =
          await h.startServer(['--ui', 'probe', '--token', TOKEN, '--client-connections', '8']);
      t.after(() => server.stop());
      // A POST announcing 200 kB and sending none of it is answered 401 at once.
      const reply = await new Promise(resolve => {
        const t0 = Date.now();
        let got = '';
        const s = net.connect(
            {host: '127.0.0.1', port: server.port},
            () =>
                s.write('POST /api/command HTTP/1.1\r\nHost: x\r\nContent-Length: 200000\r\n\r\n'));
        s.on('data', d => {
          got += d;
          if (got.includes('\r\n\r\n')) {
            s.destroy();
            resolve({got, ms: Date.now() - t0});
          }
        });
        s.on('error', () => {});
      });
      assert.match(reply.got, /^HTTP\/1\.1 401/);
      assert.ok(reply.ms < h.scaled(1000), `${reply.ms} ms`);

      // 2 of 8 may wait for their header: the third fresh one is refused with 503 at once.
      const idle = [
        await slowClient(server.port, '127.0.0.3', '', 0),
        await slowClient(server.port, '127.0.0.3', '', 0)
      ];
      t.after(() => idle.forEach(c => c.socket.destroy()));
      // Both admitted, and younger than the eviction age (250 ms) when the third comes: it finds
      // no room (not scaled: a longer wait would let it evict one).
      await sleep(50);
      const refused = await new Promise(resolve => {
        const t0 = Date.now();
        let got = '';
        const s = net.connect({host: '127.0.0.1', port: server.port, localAddress: '127.0.0.3'});
        s.on('data', d => (got += d));
        s.on('close', () => resolve({got, ms: Date.now() - t0}));
        s.on('error', () => {});
      });
      assert.match(refused.got, /^HTTP\/1\.1 503/);
      assert.match(refused.got, /too many connections from your address/);
      assert.ok(refused.ms < h.scaled(500), `${refused.ms} ms`);
      // Another address is served as before.
      assert.equal((await h.getJson(`${server.url}/api/state?token=${TOKEN}`)).status, 200);
    });

// A 5 x 4 m box: 100 x 80 pixels at 5 cm, walls one pixel thick (PGM, which stb reads).
function writeBoxWorld(dir) {
  const w = 100, hgt = 80;
  const px = Buffer.alloc(w * hgt);
  for (let y = 0; y < hgt; ++y)
    for (let x = 0; x < w; ++x)
      px[y * w + x] = (x === 0 || y === 0 || x === w - 1 || y === hgt - 1) ? 255 : 0;
  fs.writeFileSync(
      path.join(dir, 'box.pgm'), Buffer.concat([Buffer.from(`P5\n${w} ${hgt}\n255\n`), px]));
  fs.writeFileSync(
      path.join(dir, 'box.yaml'), 'walls: box.pgm\nscale: 0.05\nfloor: 0.0\nceiling: 2.5\n');
}

test('a browser names worlds and scenarios, never paths; nothing quotes a file', async t => {
  const root = fs.mkdtempSync(path.join(os.tmpdir(), 'ceilsim-hostile-'));
  const worlds = path.join(root, 'worlds'), scenarios = path.join(root, 'scenarios');
  fs.mkdirSync(worlds);
  fs.mkdirSync(scenarios);
  writeBoxWorld(worlds);
  fs.writeFileSync(
      path.join(root, 'secret.yaml'), 'walls: box.pgm\nscale: 0.05\n# the secret line\n');
  fs.symlinkSync(path.join(root, 'secret.yaml'), path.join(worlds, 'escape.yaml'));
  const server =
      await h.startServer(['--worlds', worlds, '--scenarios', scenarios, '--size', '640x480']);
  t.after(async () => {
    await server.stop();
    fs.rmSync(root, {recursive: true, force: true});
  });
  const cmd = value => h.postJson(`${server.url}/api/command`, value);

  for (const bad
           of ['/etc/passwd', '../secret.yaml', '../../etc/passwd', 'worlds/box', 'escape',
               'nosuch', '.hidden']) {
    const r = await cmd({load_world: bad});
    assert.equal(r.status, 403, `${bad}: ${JSON.stringify(r.body)}`);
    assert.doesNotMatch(r.body.error, /root:|secret line/, bad);
  }
  assert.match(
      (await cmd({load_world: '/etc/passwd'})).body.error, /takes a world name, not a path/);
  assert.match(
      (await cmd({load_world: 'nosuch'})).body.error, /this server offers: default, box\b/);
  const box = await cmd({load_world: 'box'});
  assert.equal(box.status, 200, JSON.stringify(box.body));
  assert.ok(box.body.world.endsWith(path.join('worlds', 'box.yaml')), box.body.world);
  assert.equal((await cmd({load_world: 'default'})).status, 200);
  assert.equal(fs.readdirSync(scenarios).length, 0);
});

test(
    'beyond loopback without --token a random token guards the server; --no-token opens it explicitly',
    async t => {
      const guarded = await h.startServer(['--ui', 'probe', '--host', '0.0.0.0']);
      t.after(() => guarded.stop());
      const m = /\?token=([0-9a-f]{32})\b/.exec(guarded.stdout);
      assert.ok(m, `no token in the printed address: ${guarded.stdout}`);
      assert.equal((await h.fetchOrSay(`${guarded.url}/api/state`)).status, 401);
      assert.equal((await h.getJson(`${guarded.url}/api/state?token=${m[1]}`)).status, 200);
      const other = await h.startServer(['--ui', 'probe', '--host', '0.0.0.0']);
      const m2 = /\?token=([0-9a-f]{32})\b/.exec(other.stdout);
      await other.stop();
      assert.notEqual(m2[1], m[1], 'two servers made the same token');

      const open = await h.startServer(['--ui', 'probe', '--host', '0.0.0.0', '--no-token']);
      t.after(() => open.stop());
      assert.equal((await h.getJson(`${open.url}/api/state`)).status, 200);
      assert.match(open.stderr, /--no-token: anyone on the network/);

      const both = spawnSync(
          h.BINARY, ['serve', '--port', '0', '--token', TOKEN, '--no-token'], {encoding: 'utf8'});
      assert.equal(both.status, 2);
      assert.match(both.stderr, /--token and --no-token/);
      const loop = await h.startServer(['--ui', 'probe']);  // loopback: open as before
      t.after(() => loop.stop());
      assert.equal((await h.getJson(`${loop.url}/api/state`)).status, 200);
    });
