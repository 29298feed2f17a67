// Writes the static site: dist/ holds the page, its modules, the wasm package and a service
// worker that caches exactly these files, and nothing that needs a server (the
// Content-Security-Policy is index.html's meta element, every path is relative), so dist/ can
// be put on any static host, under any sub-path.
//
//   node scripts/dist.mjs [OUT]     (OUT defaults to dist/; `npm run build` runs it after
//                                    building www/pkg)
//
// The service worker's cache is named by a hash of every file's bytes, so a new deployment
// (any changed byte) installs a new cache and deletes the old one; index.html carries the same
// hash in <html data-build>, which is also what tells main.js to register the worker (the
// development server, scripts/serve.mjs, serves www/ without it).

import { createHash } from 'node:crypto';
import { mkdirSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ROOT = fileURLToPath(new URL('../', import.meta.url));
const WWW = join(ROOT, 'www');
// The development files that are not part of the site.
const SKIP = new Set(['pkg/.gitignore', 'pkg/package.json', 'pkg/README.md', 'sw.js']);

function files(dir, base = dir) {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    return statSync(path).isDirectory() ? files(path, base) : [relative(base, path).split('\\').join('/')];
  });
}

/**
 * Builds the site into `out` from www/ (which must hold pkg/). `stamp` is mixed into the
 * version (tests use it to stand for a new deployment). Returns {version, assets}.
 */
export function buildSite(out = join(ROOT, 'dist'), { stamp = '' } = {}) {
  const assets = files(WWW).filter((f) => !SKIP.has(f)).sort();
  if (!assets.includes('pkg/diffusion_guidance_bg.wasm')) throw new Error('www/pkg is missing: run `bash scripts/build.sh` first');
  const hash = createHash('sha256').update(stamp);
  for (const f of assets) hash.update(f).update('\0').update(readFileSync(join(WWW, f)));
  const version = hash.digest('hex').slice(0, 16);
  rmSync(out, { recursive: true, force: true });
  for (const f of assets) {
    let bytes = readFileSync(join(WWW, f));
    if (f === 'index.html') bytes = Buffer.from(bytes.toString('utf8').replace('<html lang="en">', `<html lang="en" data-build="${version}">`));
    mkdirSync(dirname(join(out, f)), { recursive: true });
    writeFileSync(join(out, f), bytes);
  }
  // The page's own address ('./') stands for index.html, so a visit to the directory URL works offline.
  const cached = ['./', ...assets.filter((f) => f !== 'index.html')];
  const sw = readFileSync(join(WWW, 'sw.js'), 'utf8')
    .replace("'__VERSION__'", JSON.stringify(version))
    .replace("['__ASSETS__']", JSON.stringify(cached));
  writeFileSync(join(out, 'sw.js'), sw);
  return { version, assets: [...assets, 'sw.js'] };
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  const out = resolve(process.argv[2] ?? join(ROOT, 'dist'));
  const { version, assets } = buildSite(out);
  console.log(`[dist] ${assets.length} files in ${relative(ROOT, out) || out}/ (version ${version})`);
}
