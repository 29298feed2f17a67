// The service worker of the built site (scripts/dist.mjs fills in VERSION and ASSETS): after
// one visit the page opens and solves with no network. Every file of the site is cached under
// a name that holds a hash of all their bytes; a new deployment changes the hash, installs its
// own cache and deletes the old one. Requests are answered from the cache first (the files are
// versioned together, so a cached file is never stale for the cached page), anything else
// goes to the network. The development server serves www/ without this worker.

const VERSION = '__VERSION__';
const ASSETS = ['__ASSETS__'];
const CACHE = `diffusion-guidance-${VERSION}`;

self.addEventListener('install', (event) => {
  event.waitUntil(
    caches
      .open(CACHE)
      .then((cache) => cache.addAll(ASSETS.map((path) => new Request(path, { cache: 'reload' }))))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((names) => Promise.all(names.filter((n) => n.startsWith('diffusion-guidance-') && n !== CACHE).map((n) => caches.delete(n))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || new URL(request.url).origin !== self.location.origin) return;
  // A visit to the page with a hash or a query (a share link) is a visit to the page.
  const key = request.mode === 'navigate' ? new URL('./', self.location.href).href : request;
  // caches.match with a cacheName never creates the cache (an old worker finishing a fetch
  // after its cache was deleted must not bring it back).
  event.respondWith(caches.match(key, { cacheName: CACHE, ignoreSearch: request.mode === 'navigate' }).then((hit) => hit ?? fetch(request)));
});
