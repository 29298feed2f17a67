// The built site offline: after one visit to dist/ (scripts/dist.mjs), served by a plain
// static host under a sub-path, the page opens and solves with the network cut, a share link
// included; a new deployment replaces the cached files and deletes the old cache.
//
//   node --test tests/e2e/offline.test.mjs     (needs www/pkg; builds its own site)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { buildSite } from '../../scripts/dist.mjs';
import { ROOT, SITE_PATH, STATIC_HOST, openPage, solved, total, useBrowser } from './harness.mjs';

const SITE = `${ROOT}target/offline-site`;
let first = null;
const { url } = useBrowser({
  prepare: async () => {
    first = buildSite(SITE);
    return SITE;
  },
  staticHost: true,
});

// The page is controlled by the service worker once it has installed its cache.
const controlled = (page) => page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 60_000 });
const cacheNames = (page) => page.evaluate(() => caches.keys());
const build = (page) => page.evaluate(() => document.documentElement.dataset.build);

test('after one visit the page opens and solves offline, links included; a new deployment replaces the cache', async () => {
  const { page, context, problems } = await openPage();
  try {
    assert.ok(page.url().includes(SITE_PATH), page.url());
    await solved(page);
    const online = await total(page);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await controlled(page);
    assert.deepEqual(await cacheNames(page), [`diffusion-guidance-${first.version}`]);

    await context.setOffline(true);
    await page.reload();
    await solved(page);
    assert.equal(await total(page), online, 'the same cost offline');
    assert.equal(await build(page), first.version);
    // A share link (a hash and a query) opens from the cache too.
    await page.goto(`${url()}?workers=1#z=q1YqSy0qzszPU7Iy1FFKTC4pTSzJLypWsoquViouSSwqUbIy0DOuja0FAA`);
    await solved(page);
    assert.equal(await page.inputValue('#f-actuators-0-start'), '0.3');

    // A new deployment: every file rewritten with a new version. The open page asks for an
    // update (as a browser does on a visit); the new worker installs its cache, deletes the
    // old one and takes over, and the next visit is served by it.
    await context.setOffline(false);
    const second = buildSite(`${STATIC_HOST}${SITE_PATH}`, { stamp: 'second deployment' });
    assert.notEqual(second.version, first.version);
    // The controller changes as the new worker becomes active; it is 'activated' once its
    // activate handler (which deletes the old cache) has finished.
    await page.evaluate(async () => {
      await new Promise((resolve, reject) => {
        navigator.serviceWorker.addEventListener('controllerchange', resolve, { once: true });
        navigator.serviceWorker.getRegistration().then((r) => r.update(), reject);
      });
      const sw = navigator.serviceWorker.controller;
      while (sw.state !== 'activated') await new Promise((resolve) => sw.addEventListener('statechange', resolve, { once: true }));
    });
    assert.deepEqual(await cacheNames(page), [`diffusion-guidance-${second.version}`]);
    await page.goto(url());
    assert.equal(await build(page), second.version);
    await solved(page);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
