// The plots beside the 3-D view: each output's error (or, for an inverse-dynamics run, the
// desired output) and each input against time, the inputs' limits dashed, and a cursor at the
// page's time. A click in a plot moves the page's time there. Drawn with uPlot: a small, fast
// library for time series on canvas, which draws the 1200 x 20 points of a run at once.
import uPlot from "uplot";
import css from "uplot/dist/uPlot.min.css";

const PALETTE = ["#2563eb", "#dc2626", "#16a34a", "#9333ea", "#ea580c", "#0891b2", "#be185d",
                 "#4d7c0f", "#a16207", "#475569"];

export function installStyle(doc) {
  const s = doc.createElement("style");
  s.textContent = css + ".u-title { font-size: 13px; font-weight: 600; } .u-legend { font-size: 11px; }";
  doc.head.appendChild(s);
}

// A tick label that keeps small values readable (an error of 2e-4 m is not "0").
export function tick(v) {
  if (v === 0) return "0";
  const a = Math.abs(v);
  return a >= 1e-2 && a < 1e4 ? String(Number(v.toPrecision(3))) : v.toExponential(1);
}

function chart(target, title, t, series, width, onSeek) {
  const opts = {
    title,
    width,
    height: 210,
    cursor: { drag: { x: false, y: false } },
    scales: { x: { time: false } },
    axes: [{ label: "t, s" }, { size: 62, values: (u, splits) => splits.map(tick) }],
    series: [{ label: "t, s" }, ...series.map((s) => s.opts)],
    legend: { live: true },
  };
  const u = new uPlot(opts, [t, ...series.map((s) => s.data)], target);
  const line = document.createElement("div");
  line.className = "ua-cursor";
  u.over.appendChild(line);
  u.over.addEventListener("click", (e) => onSeek(u.posToVal(e.offsetX, "x")));
  return { u, line };
}

export class Charts {
  constructor(target, scene, run, onSeek) {
    this.charts = [];
    const c = run.columns;
    const width = Math.max(300, target.clientWidth - 10);
    const outputs = scene.outputs ?? [];
    const errors = outputs.filter((o) => c["h:" + o] && c["p:" + o]);
    if (errors.length) {
      const series = errors.map((o, k) => ({
        opts: { label: o, stroke: PALETTE[k % PALETTE.length], width: 1.2 },
        data: Array.from(c["h:" + o], (h, r) => h - c["p:" + o][r]),
      }));
      this.charts.push(chart(target, "output errors h - p (m; direction cosines: 1)", run.t, series, width, onSeek));
    } else {
      const desired = outputs.filter((o) => c["p:" + o]);
      if (desired.length) {
        const series = desired.map((o, k) => ({
          opts: { label: o, stroke: PALETTE[k % PALETTE.length], width: 1.2 },
          data: Array.from(c["p:" + o]),
        }));
        this.charts.push(chart(target, "desired outputs p (m; direction cosines: 1)", run.t, series, width, onSeek));
      }
    }
    const inputs = (scene.inputs ?? []).filter((n) => c["u:" + n]);
    if (inputs.length) {
      const torques = new Set((scene.arrows ?? []).filter((a) => a.torque).map((a) => a.input));
      const series = [];
      inputs.forEach((n, k) => {
        const colour = PALETTE[k % PALETTE.length];
        series.push({ opts: { label: `${n}, ${torques.has(n) ? "N m" : "N"}`, stroke: colour, width: 1.2 },
                      data: Array.from(c["u:" + n]) });
        const lim = (scene.limits ?? []).find((l) => l.input === n);
        if (lim)
          for (const [side, v] of [["min", lim.lower], ["max", lim.upper]])
            if (v !== null && Number.isFinite(v))
              series.push({ opts: { label: `${n} ${side}`, stroke: colour, dash: [6, 4], width: 1 },
                            data: new Array(run.rows).fill(v) });
      });
      this.charts.push(chart(target, "inputs (limits dashed)", run.t, series, width, onSeek));
    }
  }

  /** Moves every plot's cursor line to time t. */
  setTime(t) {
    for (const { u, line } of this.charts) line.style.left = `${u.valToPos(t, "x")}px`;
  }
}
