// The replay page of an underact run (docs/replay.md): the model in 3-D moved along the run's
// rows, a timeline, and the plots of the outputs' errors and the inputs, all at one time.
// window.underact is the page's interface for the browser test and for a user's console.
import { PerspectiveCamera, Vector3, WebGLRenderer } from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { Charts, installStyle } from "./charts.js";
import { readPage, rowAt } from "./data.js";
import { ModelScene } from "./scene3d.js";

const STYLE = `
html, body { margin: 0; height: 100%; font: 13px system-ui, sans-serif; color: #1f2937; }
#ua { display: grid; grid-template-columns: minmax(0, 1fr) 460px; grid-template-rows: auto minmax(0, 1fr) auto; height: 100vh; }
#ua-head { grid-column: 1 / 3; padding: 6px 10px; background: #1f2937; color: #f9fafb; }
#ua-view { position: relative; min-height: 300px; overflow: hidden; }
#ua-view canvas { display: block; position: absolute; inset: 0; }
#ua-views { position: absolute; top: 8px; left: 8px; display: flex; gap: 4px; }
#ua-legend { position: absolute; bottom: 8px; left: 8px; background: #ffffffcc; padding: 4px 8px; border-radius: 4px; font-size: 12px; }
#ua-plots { overflow-y: auto; border-left: 1px solid #d1d5db; padding: 4px; }
#ua-time { grid-column: 1 / 3; display: flex; gap: 8px; align-items: center; padding: 6px 10px; border-top: 1px solid #d1d5db; }
#ua-slider { flex: 1; }
button, select { font: inherit; }
.ua-cursor { position: absolute; top: 0; bottom: 0; width: 0; border-left: 1.5px solid #111827; pointer-events: none; }
.sw { display: inline-block; width: 18px; height: 3px; vertical-align: middle; margin: 0 4px 0 10px; }
`;

function element(tag, attrs = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function layout(scene, run) {
  const style = element("style");
  style.textContent = STYLE;
  document.head.appendChild(style);
  installStyle(document);
  const root = element("div", { id: "ua" });
  const t = run.t;
  const head = element("div", { id: "ua-head" },
    `underact replay: ${scene.model} (${scene.dimension === 2 ? "planar" : "spatial"}), ` +
    `${run.rows} rows, t = ${t[0]} to ${t[run.rows - 1]} s` + (scene.source ? ` from ${scene.source}` : ""));
  const view = element("div", { id: "ua-view" });
  const views = element("div", { id: "ua-views" });
  const legend = element("div", { id: "ua-legend" });
  legend.innerHTML =
    '<span class="sw" style="background:#111827"></span>desired path' +
    '<span class="sw" style="background:#0891b2"></span>actual' +
    '<span class="sw" style="background:linear-gradient(90deg,#1d4ed8,#facc15,#dc2626)"></span>tension 0 to peak' +
    '<span class="sw" style="background:#d946ef"></span>slack' +
    '<span class="sw" style="background:#ea580c"></span>force' +
    '<span class="sw" style="background:#7c3aed"></span>torque';
  view.append(views, legend);
  const plots = element("div", { id: "ua-plots" });
  const time = element("div", { id: "ua-time" });
  root.append(head, view, plots, time);
  document.body.appendChild(root);
  return { view, views, plots, time };
}

function main() {
  const { scene, run } = readPage(document);
  const ui = layout(scene, run);
  const model = new ModelScene(scene, run);
  if (model.missing.length)
    console.warn(`underact: the run has no column for ${model.missing.join(", ")}; drawn at 0`);

  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
  ui.view.prepend(renderer.domElement);
  const camera = new PerspectiveCamera(40, 1, model.size / 1000, model.size * 100);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);

  // a view along an axis (or the oblique one), the whole model in sight
  const aim = (dir) => {
    const d = new Vector3(...dir).normalize();
    camera.position.copy(model.centre).addScaledVector(d, -1.5 * model.size);
    camera.up.set(0, 0, Math.abs(d.z) > 0.99 ? 0 : 1);
    if (Math.abs(d.z) > 0.99) camera.up.set(0, 1, 0);
    controls.target.copy(model.centre);
    controls.update();
  };
  const VIEWS = { "along x": [1, 0, 0], "along y": [0, 1, 0], "from above": [0, 0, -1], oblique: [-1, 1.4, -0.8] };
  for (const [label, dir] of Object.entries(VIEWS)) {
    const b = element("button", {}, label);
    b.addEventListener("click", () => aim(dir));
    ui.views.appendChild(b);
  }
  aim(scene.dimension === 2 ? VIEWS["along y"] : VIEWS.oblique);

  const resize = () => {
    const w = ui.view.clientWidth, h = ui.view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  };
  new ResizeObserver(resize).observe(ui.view);

  // the timeline
  const t = run.t, t0 = t[0], t1 = t[run.rows - 1];
  const state = { row: 0, time: t0, playing: false, speed: 1, frames: 0 };
  const play = element("button", {}, "play");
  const speed = element("select");
  for (const s of [0.1, 0.25, 0.5, 1, 2, 4]) speed.appendChild(element("option", s === 1 ? { value: s, selected: "" } : { value: s }, `${s}x`));
  const slider = element("input", { id: "ua-slider", type: "range", min: 0, max: run.rows - 1, step: 1, value: 0 });
  const label = element("span", {}, "");
  ui.time.append(play, speed, slider, label);

  let charts = null;
  const show = (time) => {
    state.time = Math.min(t1, Math.max(t0, time));
    state.row = rowAt(t, state.time);
    slider.value = state.row;
    label.textContent = `t = ${state.time.toFixed(3)} s (row ${state.row + 1} of ${run.rows})`;
    model.update(state.row);
    if (charts) charts.setTime(t[state.row]);
  };
  charts = new Charts(ui.plots, scene, run, (time) => show(time));
  const setPlaying = (on) => {
    state.playing = on;
    play.textContent = on ? "pause" : "play";
  };
  play.addEventListener("click", () => {
    if (!state.playing && state.time >= t1) show(t0);
    setPlaying(!state.playing);
  });
  speed.addEventListener("change", () => (state.speed = Number(speed.value)));
  slider.addEventListener("input", () => {
    setPlaying(false);
    show(t[Number(slider.value)]);
  });
  show(t0);
  resize();  // the timeline and the plots are in place: the view's size is final

  let last = performance.now();
  const frame = (now) => {
    const dt = (now - last) / 1000;
    last = now;
    if (state.playing) {
      show(state.time + dt * state.speed);
      if (state.time >= t1) setPlaying(false);
    }
    controls.update();
    renderer.render(model.root, camera);
    state.frames += 1;
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);

  window.underact = {
    ready: true,
    /** ms from the start of navigation to the page ready (parsing the CSV, building the scene) */
    startup_ms: performance.now(),
    scene,
    rows: run.rows,
    times: () => Array.from(t),
    /** Shows time t (the last row at or before it); returns the row shown. */
    seek: (time) => {
      setPlaying(false);
      show(time);
      return state.row;
    },
    row: () => state.row,
    /** Where the page drew point `name` at the time shown: [x, y, z] in m (planar: y = 0). */
    pointPosition: (name) => model.drawnPosition(name),
    /** The names of the objects drawn, by kind: point, body, line, arrow, desired, actual, rail. */
    drawn: () => {
      const out = {};
      model.root.traverse((o) => {
        const m = /^([a-z]+):(.*)$/.exec(o.name || "");
        if (m) (out[m[1]] ??= []).push(m[2]);
      });
      return out;
    },
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    frames: () => state.frames,
    view: (label) => aim(VIEWS[label]),
  };
}

main();
