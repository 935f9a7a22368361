// The run a page carries: the scene description (the model as a picture) and the CSV rows,
// both inlined by `underact` in <script> elements of their own (see docs/replay.md).

// "<" cannot appear freely inside a <script> element; the writer escapes it as \u003c (which
// JSON reads as "<" by itself).
const unescape = (text) => text.replaceAll("\\u003c", "<");

/** The CSV text as columns of numbers (an empty field is NaN). */
export function parseCsv(text) {
  const lines = text.split("\n").filter((l) => l.length > 0);
  if (lines.length < 2) throw new Error("the run's CSV has no rows");
  const names = lines[0].split(",");
  const rows = lines.length - 1;
  const columns = {};
  for (const n of names) columns[n] = new Float64Array(rows);
  for (let r = 0; r < rows; ++r) {
    const fields = lines[r + 1].split(",");
    if (fields.length !== names.length)
      throw new Error(`CSV row ${r + 2} has ${fields.length} fields, the header ${names.length}`);
    for (let i = 0; i < names.length; ++i) {
      const f = fields[i];
      columns[names[i]][r] = f === "" ? NaN : Number(f);
    }
  }
  if (!columns.t) throw new Error("the run's CSV has no column t");
  return { names, columns, rows, t: columns.t };
}

/** The scene and the run from the page's own elements. */
export function readPage(doc) {
  const scene = JSON.parse(unescape(doc.getElementById("underact-scene").textContent));
  // a list the model has no element of is absent from the description
  for (const k of ["coordinates", "points", "bodies", "lines", "arrows", "output_points", "outputs", "inputs", "limits"])
    scene[k] ??= [];
  const run = parseCsv(unescape(doc.getElementById("underact-csv").textContent));
  return { scene, run };
}

/**
 * The column that holds each coordinate: the plant's (q:) in a simulation, else the controller's
 * desired motion (qd:, an inverse-dynamics run). Null where the run has neither.
 */
export function coordinateColumns(scene, run) {
  const out = {};
  for (const c of scene.coordinates) out[c] = run.columns["q:" + c] ?? run.columns["qd:" + c] ?? null;
  return out;
}

/** A point map (offset + sum of direction * coordinate) at row r, as x, y, z (planar: y = 0). */
export function evalMap(map, cols, r, dim) {
  const p = [0, 0, 0];
  const put = (v, s) => {
    if (dim === 2) {
      p[0] += s * v[0];
      p[2] += s * v[1];
    } else {
      p[0] += s * v[0];
      p[1] += s * v[1];
      p[2] += s * v[2];
    }
  };
  put(map.offset, 1);
  map.coordinates.forEach((c, k) => {
    const col = cols[c];
    put(map.directions[k], col ? col[r] : 0);
  });
  return p;
}

/** The last row whose time is at most t (the first row before the start). */
export function rowAt(tcol, t) {
  let lo = 0, hi = tcol.length - 1;
  if (t <= tcol[0]) return 0;
  if (t >= tcol[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (tcol[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}
