// Browser test of `wec report` (issue 15): writes the report of a shipped example, opens it in
// headless Chromium with every network request refused, waits for the plots and the 3-D canvas
// and fails on any console error or page error, on a blank 3-D canvas, on a request that is not
// the page itself (the report must be self-contained), or when a plot does not show the
// expected number of traces. Saves a full-page screenshot in the output folder.
//
// Usage: node tests/browser/report.test.mjs   (run by scripts/test-all.sh)
// Environment: WEC_BIN (the wec binary, required), CHROMIUM (default /usr/bin/chromium),
// BROWSER_TEST_OUT (output folder, default target/browser-test).
import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const wec = process.env.WEC_BIN;
const browser = process.env.CHROMIUM || "/usr/bin/chromium";
const out = path.resolve(process.env.BROWSER_TEST_OUT || path.join(repo, "target", "browser-test"));

function fail(msg) {
  console.error(`browser test: FAILED: ${msg}`);
  process.exitCode = 1;
  throw new Error(msg);
}
if (!wec || !existsSync(wec)) fail(`WEC_BIN = '${wec ?? ""}' is not the wec binary`);
if (!existsSync(browser)) fail(`no Chromium at ${browser} (Debian: apt-get install -y chromium; or set CHROMIUM)`);
mkdirSync(out, { recursive: true });

// Shipped examples, with the traces each plot must show (the CLI's count is checked too).
const cases = [
  {
    name: "rm3-irregular",
    file: "examples/rm3-irregular.toml",
    // η + two heave displacements; S(ω), η, two heaves; |Γ| of two DOFs; A: 2 diagonal + 1
    // coupling + 2 A(∞).
    expect: { motion: 3, velocity: 2, force: 4, power: 2, spectra: 4, added_mass0: 5, damping0: 3, excitation0: 2 },
    bodies: 2,
  },
  {
    // A frequency-domain case whose body the case meshes and solves itself (wec-bem): the
    // coefficient plots and a static 3-D view of the solved mesh.
    name: "hemisphere-bem",
    file: "examples/hemisphere-bem.toml",
    expect: { added_mass0: 2, damping0: 1, excitation0: 1 },
    bodies: 1,
  },
];

async function check(c) {
  const html = path.join(out, `${c.name}.html`);
  const json = JSON.parse(
    execFileSync(wec, ["--json", "report", path.join(repo, c.file), "--out", html], { encoding: "utf8" }),
  );
  const profile = mkdtempSync(path.join(tmpdir(), "wec-chromium-"));
  const ctx = await chromium.launchPersistentContext(profile, {
    executablePath: browser,
    headless: true,
    viewport: { width: 1200, height: 900 },
    args: [
      "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
    ],
  });
  const problems = [];
  try {
    const page = ctx.pages()[0] ?? (await ctx.newPage());
    const pageUrl = pathToFileURL(html).href;
    await ctx.route("**/*", (route) => {
      const u = route.request().url();
      if (u === pageUrl) return route.continue();
      problems.push(`request to ${u} (the report must not load anything)`);
      return route.abort();
    });
    page.on("console", (m) => {
      if (m.type() === "error") problems.push(`console error: ${m.text()}`);
    });
    page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
    const t0 = Date.now();
    await page.goto(pageUrl, { waitUntil: "load" });
    await page.waitForFunction(() => window.wecReport && window.wecReport.ready && window.wecReport.frames >= 5, null, { timeout: 30000 });
    const state = await page.evaluate(() => {
      const r = window.wecReport;
      const gl = document.querySelector("#scene canvas");
      const c2 = document.createElement("canvas");
      c2.width = gl.width;
      c2.height = gl.height;
      const ctx2 = c2.getContext("2d");
      ctx2.drawImage(gl, 0, 0);
      const px = ctx2.getImageData(0, 0, c2.width, c2.height).data;
      // Pixels that differ from the background (0xeef3f8) and the number of distinct colours.
      let differ = 0;
      const colours = new Set();
      for (let i = 0; i < px.length; i += 16) {
        const [r0, g0, b0] = [px[i], px[i + 1], px[i + 2]];
        if (Math.abs(r0 - 0xee) + Math.abs(g0 - 0xf3) + Math.abs(b0 - 0xf8) > 24) differ++;
        colours.add((r0 >> 3) * 1024 + (g0 >> 3) * 32 + (b0 >> 3));
      }
      return {
        traces: r.traces, charts: r.charts, errors: r.errors, frames: r.frames,
        sampled: px.length / 16, differ, colours: colours.size,
        plots: document.querySelectorAll(".uplot").length,
      };
    });
    const ms = Date.now() - t0;
    for (const [id, n] of Object.entries(c.expect)) {
      if (state.traces[id] !== n) problems.push(`plot '${id}' shows ${state.traces[id]} traces, expected ${n}`);
    }
    for (const [id, n] of Object.entries(json.charts)) {
      if (state.traces[id] !== n) problems.push(`plot '${id}': the page shows ${state.traces[id]} traces, wec report wrote ${n}`);
    }
    if (state.plots !== Object.keys(json.charts).length) problems.push(`${state.plots} plots on the page, wec report wrote ${Object.keys(json.charts).length}`);
    if (json.bodies.length !== c.bodies) problems.push(`${json.bodies.length} bodies, expected ${c.bodies}`);
    if (state.errors.length) problems.push(`page recorded errors: ${state.errors.join("; ")}`);
    // Not blank: the water and the bodies cover a good part of the view, in many shades.
    if (state.differ < 0.2 * state.sampled) problems.push(`3-D canvas nearly blank: ${state.differ} of ${state.sampled} sampled pixels differ from the background`);
    if (state.colours < 20) problems.push(`3-D canvas has only ${state.colours} distinct colours`);
    const shot = path.join(out, `${c.name}.png`);
    await page.screenshot({ path: shot, fullPage: true });
    console.log(
      `browser test: ${c.name}: ${state.plots} plots, traces ${JSON.stringify(state.traces)}, ` +
      `3-D canvas ${(100 * state.differ / state.sampled).toFixed(0)} % drawn in ${state.colours} colours, ` +
      `${state.frames} frames; ready in ${ms} ms; ${(json.bytes / 1e3).toFixed(0)} kB; screenshot ${shot}`,
    );
  } finally {
    await ctx.close();
    rmSync(profile, { recursive: true, force: true });
  }
  if (problems.length) fail(`${c.name}:\n  ${problems.join("\n  ")}`);
}

for (const c of cases) await check(c);
if (!process.exitCode) console.log("browser test: ok");
