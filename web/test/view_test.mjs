// The browser test of a replay page (docs/replay.md): opens RUN_DIR/view.html in headless
// Chromium, offline, and checks that
//  - it loads with no console error and no uncaught exception, and fetches nothing;
//  - the scene holds the model's bodies and lines (the names given with --bodies, --lines) and a
//    mesh for every point of scene.json;
//  - scrubbing to a time puts every point where the run's CSV says: the page's mesh positions
//    against the point maps of scene.json evaluated here, independently, on RUN_DIR/timeseries.csv
//    (rows times, and times between rows, which show the row before);
//  - a screenshot of the 3-D view is not blank;
// and measures the load time and the frames per second while playing.
// Usage: node view_test.mjs RUN_DIR [--bodies A,B] [--lines C,D] [--screenshot PNG (the 3-D view)]
//        [--page-screenshot PNG (the whole page)] [--page FILE (default RUN_DIR/view.html)]
//        [--size WIDTHxHEIGHT (the window, default 1280x800)]
// Exits 1 with the reasons when a check fails. CHROMIUM names the browser (/usr/bin/chromium).
import { readFileSync, writeFileSync } from "node:fs";
import { resolve } from "node:path";
import puppeteer from "puppeteer-core";

const args = process.argv.slice(2);
const opt = (name, fallback = null) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const runDir = args[0];
if (!runDir || runDir.startsWith("--")) {
  console.error("usage: node view_test.mjs RUN_DIR [--bodies A,B] [--lines C,D] [--screenshot PNG] [--page FILE]");
  process.exit(2);
}
const pagePath = resolve(opt("--page", `${runDir}/view.html`));
const list = (name) => (opt(name) ? opt(name).split(",") : []);
const failures = [];
const fail = (msg) => failures.push(msg);

// the run as the CSV file has it, read here without the page's reader
function readCsv(path) {
  const lines = readFileSync(path, "utf8").split("\n").filter((l) => l);
  const names = lines[0].split(",");
  const cols = Object.fromEntries(names.map((n) => [n, []]));
  for (const l of lines.slice(1)) l.split(",").forEach((f, i) => cols[names[i]].push(f === "" ? NaN : parseFloat(f)));
  return cols;
}
const csv = readCsv(`${runDir}/timeseries.csv`);
const scene = JSON.parse(readFileSync(`${runDir}/scene.json`, "utf8"));
scene.points ??= [];
const t = csv.t;
const coord = (c, r) => (csv["q:" + c] ?? csv["qd:" + c] ?? [])[r] ?? 0;
function expected(point, r) {
  const p = [0, 0, 0];
  const axes = scene.dimension === 2 ? [0, 2] : [0, 1, 2];
  axes.forEach((a, k) => (p[a] += point.offset[k]));
  point.coordinates.forEach((c, j) => axes.forEach((a, k) => (p[a] += point.directions[j][k] * coord(c, r))));
  return p;
}

const [width, height] = opt("--size", "1280x800").split("x").map(Number);
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader", `--window-size=${width},${height}`],
  defaultViewport: { width, height },
});
const result = { page: pagePath };
try {
  const page = await browser.newPage();
  page.on("console", (m) => { if (m.type() === "error") fail(`console error: ${m.text()}`); });
  page.on("pageerror", (e) => fail(`uncaught exception: ${e.message}`));
  await page.setRequestInterception(true);
  const pageUrl = "file://" + pagePath;
  page.on("request", (req) => {
    if (req.url() === pageUrl || req.url().startsWith("data:")) return req.continue();
    fail(`fetched ${req.url()} (the page must be self-contained)`);
    return req.abort();
  });
  const t0 = Date.now();
  await page.goto(pageUrl, { waitUntil: "load", timeout: 60000 });
  // ready, or stopped by an error (which would otherwise leave us waiting out the minute)
  for (let waited = 0; ; waited += 100) {
    if (await page.evaluate(() => !!(window.underact && window.underact.ready))) break;
    if (failures.length || waited > 60000) {
      fail("the page never became ready (window.underact.ready)");
      break;
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  result.load_ms = Date.now() - t0;
  result.startup_ms = await page.evaluate(() => window.underact?.startup_ms ?? null);
  if (failures.length) throw new Error("stopped");

  // the model's elements in the scene
  const drawn = await page.evaluate(() => window.underact.drawn());
  for (const b of list("--bodies")) if (!(drawn.body ?? []).includes(b)) fail(`body ${b} not drawn (drawn: ${drawn.body})`);
  for (const l of list("--lines")) if (!(drawn.line ?? []).includes(l)) fail(`line ${l} not drawn (drawn: ${drawn.line})`);
  const points = scene.points.map((p) => p.name);
  for (const p of points) if (!(drawn.point ?? []).includes(p)) fail(`point ${p} not drawn`);
  result.drawn = Object.fromEntries(Object.entries(drawn).map(([k, v]) => [k, v.length]));

  // scrubbing: rows spread over the run, at their times and between rows
  const n = t.length;
  const rows = [...new Set([0, 1, Math.floor(n / 5), Math.floor(n / 2), Math.floor((3 * n) / 4), n - 2, n - 1])];
  let worst = 0, checked = 0;
  for (const r of rows)
    for (const between of [false, true]) {
      if (between && r === n - 1) continue;
      const time = between ? t[r] + 0.4 * (t[r + 1] - t[r]) : t[r];
      const shown = await page.evaluate((x) => window.underact.seek(x), time);
      if (shown !== r) fail(`seek(${time}) showed row ${shown}, the CSV's row for that time is ${r}`);
      const at = await page.evaluate((names) => names.map((p) => window.underact.pointPosition(p)), points);
      scene.points.forEach((p, k) => {
        const e = expected(p, r);
        for (let a = 0; a < 3; ++a) {
          const d = Math.abs(at[k][a] - e[a]);
          worst = Math.max(worst, d);
          // the page computes the same sums in double precision: agreement to round-off
          if (!(d <= 1e-9 * Math.max(1, Math.abs(e[a]))))
            fail(`at t = ${time} s point ${p.name} drawn at ${at[k]}, the CSV says ${e}`);
        }
        checked += 1;
      });
    }
  result.scrub = { positions_checked: checked, worst_difference_m: worst };

  // a screenshot of the 3-D view: not one colour
  await page.evaluate(() => window.underact.seek(window.underact.times().at(-1) * 0.6));
  await new Promise((r) => setTimeout(r, 300));
  const canvas = await page.$("#ua-view canvas");
  const png = await canvas.screenshot({ type: "png" });
  if (opt("--screenshot")) writeFileSync(opt("--screenshot"), png);
  if (opt("--page-screenshot")) writeFileSync(opt("--page-screenshot"), await page.screenshot({ type: "png" }));
  const stats = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
      counts.set(k, (counts.get(k) ?? 0) + 1);
    }
    const top = Math.max(...counts.values());
    return { colours: counts.size, not_background: 1 - top / (d.length / 4), width: c.width, height: c.height };
  }, Buffer.from(png).toString("base64"));
  result.screenshot = stats;
  if (stats.colours < 16 || stats.not_background < 0.01)
    fail(`the 3-D view looks blank: ${stats.colours} colours, ${(100 * stats.not_background).toFixed(2)}% not background`);

  // playing: frames drawn per second of wall time
  const f0 = await page.evaluate(() => { window.underact.seek(0); window.underact.play(); return window.underact.frames(); });
  const w0 = Date.now();
  await new Promise((r) => setTimeout(r, 3000));
  const f1 = await page.evaluate(() => window.underact.frames());
  result.fps = (1000 * (f1 - f0)) / (Date.now() - w0);
  if (!(f1 > f0)) fail("no frame drawn while playing");
} catch (e) {
  if (e.message !== "stopped") fail(`test error: ${e.message}`);
} finally {
  await browser.close();
}
result.failures = failures;
console.log(JSON.stringify(result));
if (failures.length) {
  for (const f of failures.slice(0, 20)) console.error("FAIL: " + f);
  process.exit(1);
}
