// The README's screenshot of a `wec report` page (docs/report.png): the 3-D view paused at 84 %
// of the run and the first time-series plot, 960 px wide.
// Usage: node tests/browser/screenshot.mjs REPORT.html OUT.png   (CHROMIUM: default /usr/bin/chromium)
import path from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const [html, png] = process.argv.slice(2);
if (!html || !png) {
  console.error("usage: node tests/browser/screenshot.mjs REPORT.html OUT.png");
  process.exit(2);
}
const b = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
});
const p = await b.newPage({ viewport: { width: 960, height: 900 }, deviceScaleFactor: 1 });
await p.goto(pathToFileURL(path.resolve(html)).href);
await p.waitForFunction(() => window.wecReport && window.wecReport.ready && window.wecReport.frames > 5);
await p.click("#play");
await p.evaluate(() => {
  const s = document.getElementById("scrub");
  s.value = "840";
  s.dispatchEvent(new Event("input"));
});
await p.waitForTimeout(400);
const box = await p.evaluate(() => {
  const top = document.getElementById("view3d").getBoundingClientRect().top + window.scrollY;
  const bottom = document.getElementById("chart-motion").getBoundingClientRect().bottom + window.scrollY;
  return { top, bottom };
});
await p.screenshot({ path: png, fullPage: true, clip: { x: 0, y: box.top - 6, width: 960, height: box.bottom - box.top + 12 } });
await b.close();
