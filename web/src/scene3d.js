// The model in 3-D: every element of the scene description as a three.js object, moved to a
// row of the run by update(). World axes are the model's (z up; a planar model's x, z plane is
// the world's y = 0 plane).
import {
  AmbientLight, ArrowHelper, BoxGeometry, BufferAttribute, BufferGeometry, Color, CylinderGeometry,
  DirectionalLight, GridHelper, Group, Line, LineBasicMaterial, LineDashedMaterial, Mesh,
  MeshLambertMaterial, Quaternion, Scene, SphereGeometry, Vector3,
} from "three";
import { coordinateColumns, evalMap } from "./data.js";

const UP = new Vector3(0, 1, 0);

// Blue (no force) through yellow to red (the run's largest), for a cable's tension.
export function tensionColour(fraction) {
  const f = Math.min(1, Math.max(0, fraction));
  const c = new Color();
  c.setHSL(0.66 * (1 - f), 0.9, 0.5);
  return c;
}

function maxAbs(col) {
  let m = 0;
  if (col) for (const v of col) if (Number.isFinite(v)) m = Math.max(m, Math.abs(v));
  return m;
}

function lineObject(points, material) {
  const g = new BufferGeometry();
  g.setAttribute("position", new BufferAttribute(new Float32Array(points.length * 3), 3));
  const line = new Line(g, material);
  setLine(line, points);
  return line;
}

function setLine(line, points) {
  const a = line.geometry.attributes.position;
  points.forEach((p, k) => a.setXYZ(k, p[0], p[1], p[2]));
  a.needsUpdate = true;
  line.geometry.computeBoundingSphere();
  if (line.material.isLineDashedMaterial) line.computeLineDistances();
}

export class ModelScene {
  constructor(scene, run) {
    this.desc = scene;
    this.run = run;
    this.dim = scene.dimension;
    this.cols = coordinateColumns(scene, run);
    this.missing = scene.coordinates.filter((c) => !this.cols[c]);
    this.root = new Scene();
    this.root.background = new Color(0xf4f5f7);
    this.root.add(new AmbientLight(0xffffff, 1.6));
    const sun = new DirectionalLight(0xffffff, 1.8);
    sun.position.set(1, -2, 3);
    this.root.add(sun);
    this.pointsByName = new Map(scene.points.map((p) => [p.name, p]));
    this.measure();
    this.buildPoints();
    this.buildBodies();
    this.buildLines();
    this.buildArrows();
    this.buildPaths();
    this.buildGround();
  }

  at(name, r) {
    return evalMap(this.pointsByName.get(name), this.cols, r, this.dim);
  }

  // The box that every point visits over the run: the scale of everything drawn.
  measure() {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    const step = Math.max(1, Math.floor(this.run.rows / 200));
    for (let r = 0; r < this.run.rows; r += step)
      for (const p of this.desc.points) {
        const x = evalMap(p, this.cols, r, this.dim);
        for (let k = 0; k < 3; ++k)
          if (Number.isFinite(x[k])) {
            lo[k] = Math.min(lo[k], x[k]);
            hi[k] = Math.max(hi[k], x[k]);
          }
      }
    for (let k = 0; k < 3; ++k) if (!(lo[k] <= hi[k])) lo[k] = hi[k] = 0;
    this.lo = lo;
    this.hi = hi;
    this.centre = new Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    this.size = Math.max(0.2, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
  }

  buildPoints() {
    const r0 = 0.012 * this.size;
    const masses = this.desc.points.map((p) => p.mass);
    const mmax = Math.max(1e-12, ...masses);
    this.pointMeshes = new Map();
    const free = new MeshLambertMaterial({ color: 0x4a5568 });
    const massive = new MeshLambertMaterial({ color: 0x1f2937 });
    const anchor = new MeshLambertMaterial({ color: 0x92400e });
    const cg = new MeshLambertMaterial({ color: 0xb45309 });
    const group = new Group();
    group.name = "points";
    for (const p of this.desc.points) {
      let mesh;
      if (p.coordinates.length === 0) {
        mesh = new Mesh(new BoxGeometry(2 * r0, 2 * r0, 2 * r0), anchor);
      } else if (p.mass > 0) {
        mesh = new Mesh(new SphereGeometry(r0 * (1.2 + 1.3 * Math.cbrt(p.mass / mmax)), 20, 14), massive);
      } else {
        mesh = new Mesh(new SphereGeometry(r0 * (p.name.endsWith(".cg") ? 0.9 : 0.7), 14, 10),
                        p.name.endsWith(".cg") ? cg : free);
      }
      mesh.name = "point:" + p.name;
      this.pointMeshes.set(p.name, mesh);
      group.add(mesh);
    }
    this.root.add(group);
  }

  // A rigid body: rods between its points (all pairs up to four points, else a closed loop), and
  // a spatial body's axes at its CG; a body with one point is drawn as a cross of arms.
  buildBodies() {
    this.bodies = [];
    const rod = new MeshLambertMaterial({ color: 0x2563eb });
    const axisColours = [0xdc2626, 0x16a34a, 0x2563eb];
    for (const b of this.desc.bodies) {
      const g = new Group();
      g.name = "body:" + b.name;
      const pairs = [];
      const n = b.points.length;
      if (n <= 4) {
        for (let i = 0; i < n; ++i) for (let j = i + 1; j < n; ++j) pairs.push([i, j]);
      } else {
        for (let i = 0; i < n; ++i) pairs.push([i, (i + 1) % n]);
      }
      const rods = pairs.map(() => {
        const m = new Mesh(new CylinderGeometry(1, 1, 1, 10), rod);
        g.add(m);
        return m;
      });
      const axes = (b.frame ?? []).slice(1).map((_, k) => {
        const l = lineObject([[0, 0, 0], [0, 0, 0]], new LineBasicMaterial({ color: axisColours[k] }));
        g.add(l);
        return l;
      });
      const arms = n === 1 && b.frame ? [0, 1].map(() => {
        const m = new Mesh(new CylinderGeometry(1, 1, 1, 10), rod);
        g.add(m);
        return m;
      }) : [];
      this.root.add(g);
      this.bodies.push({ desc: b, group: g, pairs, rods, axes, arms });
    }
  }

  placeRod(mesh, a, b, radius) {
    const va = new Vector3(...a), vb = new Vector3(...b);
    const d = vb.clone().sub(va);
    const len = d.length();
    mesh.visible = len > 1e-12;
    if (!mesh.visible) return;
    mesh.position.copy(va).add(vb).multiplyScalar(0.5);
    mesh.quaternion.copy(new Quaternion().setFromUnitVectors(UP, d.normalize()));
    mesh.scale.set(radius, len, radius);
  }

  // Cables and ropes coloured by tension (magenta and dashed when slack), springs as zig-zags,
  // fixed distances and drives as grey lines.
  buildLines() {
    this.lines = [];
    const group = new Group();
    group.name = "lines";
    for (const l of this.desc.lines) {
      const col = l.column ? this.run.columns[l.column] ?? null : null;
      const spring = l.kind === "spring" || l.kind === "elastic_cable";
      const vertices = spring ? 26 : 2;
      const pts = Array.from({ length: vertices }, () => [0, 0, 0]);
      const solid = new LineBasicMaterial({ color: l.kind === "rope" ? 0x5b3a1a : 0x6b7280 });
      const slack = new LineDashedMaterial({ color: 0xd946ef, dashSize: 0.02 * this.size, gapSize: 0.015 * this.size });
      const line = lineObject(pts, solid);
      line.name = "line:" + l.name;
      group.add(line);
      this.lines.push({ desc: l, line, col, max: maxAbs(col), solid, slack, spring, vertices, slackNow: false });
    }
    this.root.add(group);
  }

  buildArrows() {
    this.arrows = [];
    // one scale per kind of quantity: the run's largest force (N), torque (N m) is 1/4 the scene
    const biggest = { force: 0, torque: 0 };
    for (const a of this.desc.arrows) {
      const k = a.torque ? "torque" : "force";
      biggest[k] = Math.max(biggest[k], maxAbs(this.run.columns[a.column]));
    }
    for (const a of this.desc.arrows) {
      const k = a.torque ? "torque" : "force";
      const scale = biggest[k] > 0 ? (0.25 * this.size) / biggest[k] : 0;
      const helper = new ArrowHelper(new Vector3(0, 0, 1), new Vector3(), 1, a.torque ? 0x7c3aed : 0xea580c);
      helper.name = "arrow:" + a.input;
      this.root.add(helper);
      this.arrows.push({ desc: a, helper, col: this.run.columns[a.column] ?? null, scale });
    }
  }

  // The desired (dashed) and actual path of each output point, the rails the carriages run on,
  // and the trace of the points that move in a plane (the climber on its ceiling).
  buildPaths() {
    this.markers = [];
    const rows = this.run.rows;
    const c = this.run.columns;
    const path = (names, prefix) => {
      const cols = names.map((n) => c[prefix + n]);
      if (cols.some((x) => !x)) return null;
      const pts = [];
      for (let r = 0; r < rows; ++r) {
        const v = cols.map((x) => x[r]);
        if (v.every(Number.isFinite)) pts.push(this.dim === 2 ? [v[0], 0, v[1]] : v);
      }
      return pts.length > 1 ? pts : null;
    };
    this.outputPaths = [];
    for (const op of this.desc.output_points ?? []) {
      const desired = path(op.outputs, "p:");
      const actual = path(op.outputs, "h:");
      if (desired) {
        const l = lineObject(desired, new LineDashedMaterial({ color: 0x111827, dashSize: 0.015 * this.size, gapSize: 0.01 * this.size }));
        l.name = "desired:" + op.name;
        this.root.add(l);
        const m = new Mesh(new SphereGeometry(0.008 * this.size, 10, 8), new MeshLambertMaterial({ color: 0x111827 }));
        m.name = "target:" + op.name;
        this.root.add(m);
        this.markers.push({ mesh: m, cols: op.outputs.map((n) => c["p:" + n]) });
      }
      if (actual) {
        const l = lineObject(actual, new LineBasicMaterial({ color: 0x0891b2 }));
        l.name = "actual:" + op.name;
        this.root.add(l);
      }
      this.outputPaths.push({ name: op.name, desired: !!desired, actual: !!actual });
    }
    for (const p of this.desc.points) {
      if (p.coordinates.length === 0 || p.coordinates.length >= this.dim) continue;
      const trace = [];
      const step = Math.max(1, Math.floor(rows / 600));
      for (let r = 0; r < rows; r += step) trace.push(evalMap(p, this.cols, r, this.dim));
      if (p.coordinates.length === 1) {
        // a rail: the carriage's direction over the span it runs, and a tenth of the scene more
        const d = new Vector3(...(this.dim === 2 ? [p.directions[0][0], 0, p.directions[0][1]] : p.directions[0])).normalize();
        const o = new Vector3(...evalMap({ ...p, coordinates: [] }, this.cols, 0, this.dim));
        let lo = Infinity, hi = -Infinity;
        for (const x of trace) {
          const s = new Vector3(...x).sub(o).dot(d);
          lo = Math.min(lo, s);
          hi = Math.max(hi, s);
        }
        const m = 0.1 * this.size;
        const ends = [o.clone().addScaledVector(d, lo - m), o.clone().addScaledVector(d, hi + m)].map((v) => v.toArray());
        const l = lineObject(ends, new LineBasicMaterial({ color: 0x92400e }));
        l.name = "rail:" + p.name;
        this.root.add(l);
      } else {
        const l = lineObject(trace, new LineBasicMaterial({ color: 0xa16207, transparent: true, opacity: 0.6 }));
        l.name = "trace:" + p.name;
        this.root.add(l);
      }
    }
  }

  buildGround() {
    const n = 10;
    const span = Math.max(this.hi[0] - this.lo[0], this.hi[1] - this.lo[1], 0.5 * this.size) * 1.6;
    const grid = new GridHelper(span, n, 0xb0b7c3, 0xd5dae1);
    grid.rotation.x = Math.PI / 2;  // three's grid lies in x-z; ours is the horizontal x-y plane
    grid.position.set(this.centre.x, this.dim === 2 ? 0 : this.centre.y, this.lo[2] - 0.05 * this.size);
    grid.name = "ground";
    this.root.add(grid);
  }

  /** Moves everything to row r of the run. */
  update(r) {
    for (const p of this.desc.points) this.pointMeshes.get(p.name).position.set(...this.at(p.name, r));
    const rodRadius = 0.006 * this.size;
    for (const b of this.bodies) {
      const x = b.desc.points.map((n) => this.at(n, r));
      b.pairs.forEach(([i, j], k) => this.placeRod(b.rods[k], x[i], x[j], rodRadius));
      if (b.desc.frame && b.desc.frame.length === 4) {
        const cg = evalMap(b.desc.frame[0], this.cols, r, this.dim);
        const arm = b.arms.length ? 0.08 * this.size : 0.05 * this.size;
        b.desc.frame.slice(1).forEach((f, k) => {
          const v = evalMap(f, this.cols, r, this.dim);
          setLine(b.axes[k], [cg, cg.map((c, i) => c + 1.5 * arm * v[i])]);
          if (k < 2 && b.arms[k])
            this.placeRod(b.arms[k], cg.map((c, i) => c - arm * v[i]), cg.map((c, i) => c + arm * v[i]), rodRadius);
        });
      }
    }
    for (const l of this.lines) {
      const a = this.at(l.desc.points[0], r), b = this.at(l.desc.points[1], r);
      const value = l.col ? l.col[r] : NaN;
      const slack = l.desc.tension_only && l.col && !(value > 0);
      let pts;
      if (l.spring) {
        pts = this.zigzag(a, b, l.vertices);
      } else {
        pts = [a, b];
      }
      if (slack !== l.slackNow) {
        l.line.material = slack ? l.slack : l.solid;
        l.slackNow = slack;
      }
      setLine(l.line, pts);
      if (!slack && l.col && l.max > 0) l.solid.color.copy(tensionColour(Math.abs(value) / l.max));
    }
    for (const a of this.arrows) {
      const u = a.col ? a.col[r] : NaN;
      const at = evalMap(a.desc.at, this.cols, r, this.dim);
      const d = new Vector3(...evalMap(a.desc.along, this.cols, r, this.dim));
      const len = Math.abs(u) * a.scale;
      a.helper.visible = Number.isFinite(u) && len > 1e-6 * this.size && d.length() > 0;
      if (!a.helper.visible) continue;
      d.normalize();
      if (u < 0) d.negate();
      a.helper.position.set(...at);
      a.helper.setDirection(d);
      a.helper.setLength(len, Math.min(0.3 * len, 0.03 * this.size), Math.min(0.15 * len, 0.015 * this.size));
    }
    for (const m of this.markers) {
      const v = m.cols.map((c) => c[r]);
      m.mesh.visible = v.every(Number.isFinite);
      if (m.mesh.visible) m.mesh.position.set(...(this.dim === 2 ? [v[0], 0, v[1]] : v));
    }
  }

  // A spring between a and b: a zig-zag of n vertices, its amplitude a fiftieth of the scene.
  zigzag(a, b, n) {
    const va = new Vector3(...a), vb = new Vector3(...b);
    const d = vb.clone().sub(va);
    let side = new Vector3(0, 0, 1).cross(d);
    if (side.lengthSq() < 1e-12 * d.lengthSq()) side = new Vector3(1, 0, 0).cross(d);
    if (this.dim === 2) side = new Vector3(-d.z, 0, d.x);
    side.normalize().multiplyScalar(0.02 * this.size);
    const pts = [];
    for (let k = 0; k < n; ++k) {
      const s = k / (n - 1);
      const p = va.clone().addScaledVector(d, s);
      if (k > 1 && k < n - 2) p.addScaledVector(side, k % 2 ? 1 : -1);
      pts.push(p.toArray());
    }
    return pts;
  }

  /** Where the page drew point `name`: its mesh's position (x, y, z; planar: y = 0). */
  drawnPosition(name) {
    const m = this.pointMeshes.get(name);
    return m ? m.position.toArray() : null;
  }
}
