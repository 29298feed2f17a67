# Publishes the static site (dist/, from `npm run build`) on GitHub Pages at every push to
# main. In the repository's settings, Pages → Source: "GitHub Actions". The site then lives
# under https://<owner>.github.io/<repository>/, a sub-path, which the page supports (every
# path in it is relative). See README.md, "Put it online".
name: pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
        with:
          targets: wasm32-unknown-unknown
      - uses: actions/setup-node@v4
        with:
          node-version: 22
      - uses: Swatinem/rust-cache@v2
      # scripts/setup.sh (run by the build) finds the wasm32 target installed above and
      # installs wasm-bindgen-cli and wasm-pack at the versions Cargo.lock fixes.
      - run: npm ci
      - run: npm run build
      - uses: actions/upload-pages-artifact@v3
        with:
          path: dist
  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
