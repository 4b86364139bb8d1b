// The real-browser check of capsim's HTML report (tests/browser/run.sh runs it).
// Loads the page from file:// in Debian's chromium (never a downloaded browser)
// and fails unless: no console errors, screenshots at two animation times
// differ where the pendulum is drawn, the time readout advances while playing,
// the plots' cursors follow the time, and the page makes no network request.
import { chromium } from "playwright-core";
import { mkdtempSync, mkdirSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const [reportArg, outArg] = process.argv.slice(2);
if (!reportArg || !outArg) {
  console.error("usage: node check.mjs REPORT.html OUT_DIR");
  process.exit(2);
}
const report = resolve(reportArg);
const out = resolve(outArg);
mkdirSync(out, { recursive: true });

const failures = [];
const fail = (msg) => { failures.push(msg); console.error("FAIL: " + msg); };

const userDataDir = mkdtempSync(join(tmpdir(), "capsim-chromium-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1000, height: 1400 },
  args: [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
  ],
});
try {
  const network = [];
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith("file://")) return route.continue();
    network.push(url);
    return route.abort();
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const consoleErrors = [];
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  page.on("requestfailed", (r) => { if (!r.url().startsWith("file://")) network.push(r.url()); });

  await page.goto(pathToFileURL(report).href, { waitUntil: "load" });
  await page.waitForFunction(() => window.capsim !== undefined, null, { timeout: 10000 });

  // The time readout advances while playing.
  const readT = async () => {
    const text = await page.locator("#time").textContent();
    const m = /t = (-?[0-9.]+) s/.exec(text ?? "");
    return m ? Number(m[1]) : NaN;
  };
  const before = await readT();
  await page.click("#play");
  await page.waitForTimeout(1500);
  const after = await readT();
  await page.click("#play"); // pause
  console.log(`readout: t = ${before} s before play, t = ${after} s 1.5 s after`);
  if (!(after > before)) fail(`the time readout did not advance (${before} -> ${after})`);

  // Two times where the pendulum is far apart: run 0's largest and smallest θ.
  const [tA, tB] = await page.evaluate(() => {
    const d = JSON.parse(document.getElementById("capsim-data").textContent);
    const r = d.runs[0];
    let iMax = 0, iMin = 0;
    r.th.forEach((v, i) => { if (v > r.th[iMax]) iMax = i; if (v < r.th[iMin]) iMin = i; });
    return [r.t0 + iMax / d.fps, r.t0 + iMin / d.fps];
  });
  const canvasBox = await page.locator("#robot").boundingBox();
  const shot = async (t, name) => {
    await page.evaluate((time) => window.capsim.seek(time), t);
    const b = await page.evaluate(() => window.capsim.pendulumBox());
    const clip = { x: canvasBox.x + b.x, y: canvasBox.y + b.y, width: b.width, height: b.height };
    const png = await page.screenshot({ clip });
    writeFileSync(join(out, name), png);
    await page.screenshot({ path: join(out, name.replace(".png", "-page.png")), fullPage: false });
    return png;
  };
  // The plots' cursors follow the animation.
  const cursorAt = async (t) => {
    await page.evaluate((time) => window.capsim.seek(time), t);
    return page.evaluate(() => Array.from(document.querySelectorAll("svg.plot .cursor"), (c) => +c.getAttribute("x1")));
  };
  const [c1, c2] = [await cursorAt(tA), await cursorAt(tB)];
  console.log(`plot cursors: ${c1.length} plots, x = ${c1[0]?.toFixed(1)} at t = ${tA.toFixed(3)} s, ${c2[0]?.toFixed(1)} at t = ${tB.toFixed(3)} s`);
  if (!(c1.length > 0 && c1.every((x, i) => (tB > tA) === (c2[i] > x))))
    fail("the plots' cursors do not follow the animation time");

  const a = await shot(tA, "pendulum-a.png");
  const b = await shot(tB, "pendulum-b.png");
  const diff = await page.evaluate(async ([pa, pb]) => {
    const pixels = async (bytes) => {
      const bmp = await createImageBitmap(new Blob([new Uint8Array(bytes)], { type: "image/png" }));
      const c = new OffscreenCanvas(bmp.width, bmp.height);
      const g = c.getContext("2d");
      g.drawImage(bmp, 0, 0);
      return g.getImageData(0, 0, bmp.width, bmp.height).data;
    };
    const [x, y] = [await pixels(pa), await pixels(pb)];
    let n = 0;
    for (let i = 0; i < Math.min(x.length, y.length); i += 4) {
      if (Math.abs(x[i] - y[i]) + Math.abs(x[i + 1] - y[i + 1]) + Math.abs(x[i + 2] - y[i + 2]) > 48) n++;
    }
    return { changed: n, total: x.length / 4 };
  }, [Array.from(a), Array.from(b)]);
  const frac = diff.changed / diff.total;
  console.log(`pendulum region at t = ${tA.toFixed(3)} s and t = ${tB.toFixed(3)} s: ${diff.changed} of ${diff.total} pixels differ (${(100 * frac).toFixed(2)} %)`);
  // A rod and ball at angles about a radian apart repaint well over 1 % of the box.
  if (!(frac > 0.01)) fail(`screenshots at two times barely differ where the pendulum is drawn (${(100 * frac).toFixed(3)} %)`);

  await page.screenshot({ path: join(out, "report-full.png"), fullPage: true });
  if (consoleErrors.length) fail(`console errors: ${consoleErrors.join(" | ")}`);
  if (network.length) fail(`network requests: ${[...new Set(network)].join(", ")}`);
} finally {
  await context.close();
}
if (failures.length) {
  console.error(`browser check: ${failures.length} failure(s)`);
  process.exit(1);
}
console.log("browser check: 5 passed, 0 failed");
