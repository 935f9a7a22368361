// Bundles the replay page's script (src/view.js with three.js, its orbit controls and uPlot)
// into one minified IIFE that `underact` inlines into every view.html.
// Usage: node build.mjs [OUTFILE]   (default dist/view.js)
import { build } from "esbuild";

const outfile = process.argv[2] ?? "dist/view.js";
await build({
  entryPoints: [new URL("src/view.js", import.meta.url).pathname],
  bundle: true,
  format: "iife",
  minify: true,
  target: "es2020",
  legalComments: "none",
  loader: { ".css": "text" },  // uPlot's stylesheet, as a string the page puts in a <style>
  outfile,
  logLevel: "warning",
});
