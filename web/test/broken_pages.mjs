// The browser test must fail on a broken page. From the good page of RUN_DIR it writes three
// broken ones and runs view_test.mjs on each, which must exit 1 for the reason expected:
//  - script_cut: the page's script cut in half (a syntax error: the page never starts);
//  - row_dropped: one row of the carried CSV dropped (every later row drawn a step early);
//  - fetches: a script fetched from the network (the page is no longer self-contained).
// Usage: node broken_pages.mjs RUN_DIR. Exits 0 when each broken page failed as expected.
import { spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const run = process.argv[2];
const good = readFileSync(join(run, "view.html"), "utf8");
const dir = mkdtempSync(join(tmpdir(), "underact-broken-"));
const SCRIPT = "<script>\n";
const CSV = '<script type="text/csv" id="underact-csv">\n';

function cutScript(page) {
  const at = page.lastIndexOf(SCRIPT) + SCRIPT.length;
  const end = page.indexOf("</script>", at);
  return page.slice(0, at) + page.slice(at, at + Math.floor((end - at) / 2)) + page.slice(end);
}
function dropRow(page) {
  const at = page.indexOf(CSV) + CSV.length;
  const end = page.indexOf("</script>", at);
  const lines = page.slice(at, end).split("\n");
  const k = Math.floor(lines.length / 3);
  lines.splice(k, 1);
  return page.slice(0, at) + lines.join("\n") + page.slice(end);
}
function fetches(page) {
  return page.replace("<head>", '<head>\n<script src="https://cdn.example.org/three.min.js"></script>');
}

const cases = [
  ["script_cut", cutScript, /uncaught exception|never became ready/],
  ["row_dropped", dropRow, /drawn at|showed row/],
  ["fetches", fetches, /fetched https:\/\/cdn\.example\.org/],
];
let bad = 0;
for (const [name, breakIt, reason] of cases) {
  const page = join(dir, `${name}.html`);
  writeFileSync(page, breakIt(good));
  const r = spawnSync(process.execPath, [new URL("view_test.mjs", import.meta.url).pathname, run, "--page", page],
                      { encoding: "utf8", timeout: 240000 });
  const said = (r.stderr ?? "").split("\n").filter((l) => l.startsWith("FAIL"));
  const ok = r.status === 1 && said.some((l) => reason.test(l));
  console.log(`${name}: ${ok ? "failed as it must" : "NOT CAUGHT"} (exit ${r.status}): ${said[0] ?? "no failure reported"}`);
  if (!ok) bad += 1;
}
process.exit(bad ? 1 : 0);
