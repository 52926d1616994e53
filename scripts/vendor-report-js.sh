#!/usr/bin/env bash
# Rebuild the vendored JavaScript of `wec report` (crates/wec-cli/assets/report/vendor, see its
# README.md) from the npm registry at pinned versions. Needs node and npm. Not part of the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=crates/wec-cli/assets/report/vendor
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(
  cd "$tmp"
  npm pack --silent uplot@1.6.32 >/dev/null
  tar xzf uplot-1.6.32.tgz
  npm init -y >/dev/null
  npm install --silent --no-audit --no-fund --save-exact three@0.187.0 esbuild@0.25.12
)
cp "$tmp/package/dist/uPlot.iife.min.js" "$tmp/package/dist/uPlot.min.css" "$dest/"
cp "$tmp/package/LICENSE" "$dest/LICENSE-uplot.txt"
cp "$tmp/node_modules/three/LICENSE" "$dest/LICENSE-three.txt"
cp "$dest/three-entry.js" "$tmp/"
(
  cd "$tmp"
  node_modules/.bin/esbuild three-entry.js --bundle --minify --format=iife \
    --global-name=WecThree --legal-comments=inline --target=es2020 \
    --outfile=three-bundle.min.js --log-level=warning
)
cp "$tmp/three-bundle.min.js" "$dest/"
echo "vendored into $dest"
