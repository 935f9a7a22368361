"""The Python module against the command-line tool and the library's own loop.

Run by ctest (python.pytest) with PYTHONPATH at the built package, UNDERACT_CLI the built
`underact` and UNDERACT_ROOT the source tree.
"""

import csv
import json
import math
import os
import subprocess

import numpy as np
import pytest

import underact

ROOT = os.environ.get("UNDERACT_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("UNDERACT_CLI", os.path.join(ROOT, "build", "dev", "underact"))
SECTION6 = os.path.join(ROOT, "examples", "acroboter_planar.yaml")


def run_cli(tmp_path, *args):
    env = dict(os.environ, UNDERACT_NO_PLOTS="1")
    out = tmp_path / "out"
    p = subprocess.run([CLI, *args, "-o", str(out)], env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same(a, b, what):
    """Equal to round-off: both sides run the same library code on the same machine, and the
    CLI writes 17 significant digits, so they should agree to the last bit; 4 ulp of slack
    allows for nothing but the decimal round trip."""
    if a is None or b is None:
        assert a is None and b is None, what
        return
    assert math.isclose(a, b, rel_tol=4 * np.finfo(float).eps, abs_tol=1e-300), (what, a, b)


def same_figures(py, cli, keys):
    for k in keys:
        if isinstance(cli[k], dict):
            assert set(py[k]) == set(cli[k]), k
            for name in cli[k]:
                same(py[k][name], cli[k][name], f"{k}.{name}")
        else:
            same(py[k], cli[k], k)


def test_section6_closed_loop_gives_the_cli_summary_and_table(tmp_path):
    run = underact.simulate(SECTION6)
    assert run.ok
    out = run_cli(tmp_path, "simulate", SECTION6)
    cli = json.load(open(out / "summary.json"))
    assert run.summary["steps"] == cli["steps"] == 1200
    same_figures(run.summary, cli, [
        "t_end", "constraint_violation_max_after_1s", "cable_tension_min", "input_abs_max",
        "output_error_abs_max", "output_error_abs_max_last_1s", "newton_iterations_median",
        "newton_iterations_max", "newton_matrices_per_step"])
    # every value of every row, but the wall-clock step times
    header, rows = read_csv(out / "timeseries.csv")
    assert header[:-1] == run.columns and header[-1] == "status"
    assert [r[-1] for r in rows] == run.status
    table = np.array([[float(x) for x in r[:-1]] for r in rows])
    keep = [i for i, c in enumerate(run.columns) if c != "step_time_us"]
    np.testing.assert_array_equal(table[:, keep], run.data[:, keep])
    # the paper's Section 6 figures, as the README quotes them
    assert run.summary["constraint_violation_max_after_1s"] < 1e-12
    assert run.summary["cable_tension_min"] > 26.0


def test_section6_feedforward_gives_the_cli_summary(tmp_path):
    run = underact.inverse(SECTION6)
    out = run_cli(tmp_path, "inverse", SECTION6)
    cli = json.load(open(out / "summary.json"))
    same_figures(run.summary, cli, [
        "t_end", "steps", "cable_tension_min", "input_abs_max",
        "climber_vs_single_pendulum_closed_form_abs_max",
        "climber_vs_double_pendulum_closed_form_abs_max", "newton_condition_estimate_max"])
    assert len(run) == 1201 and run.columns[0] == "t"


def test_the_feedforward_estimates_its_error_as_the_cli_does(tmp_path):
    # At 10 ms every row is vouched for; at 0.1 ms with BDF2 the round-off of the
    # differenced climber leaves almost none that can be: status inaccurate on the rows and on
    # the run, as the CLI's (exit 1).
    run = underact.inverse(SECTION6)
    cli = json.load(open(run_cli(tmp_path, "inverse", SECTION6) / "summary.json"))
    e, c = run.summary["error_estimate"], cli["error_estimate"]
    assert e["rows"] == c["rows"] == 1201 and e["rows_over"] == c["rows_over"] == 0
    same(e["worst_ratio"], c["worst_ratio"], "worst_ratio")
    for name in c["input_max"]:
        same(e["input_max"][name], c["input_max"][name], name)
    assert "uerr:F_L" in run.columns and run.ok
    fine = underact.inverse(SECTION6, dt=1e-4, t_end=0.3, discretisation="bdf2")
    assert fine.summary["status"] == "inaccurate" and not fine.ok
    assert fine.summary["error_estimate"]["rows_over"] > 0
    assert "inaccurate" in fine.status


def test_the_runs_take_the_cli_overrides(tmp_path):
    # simulate and inverse with --dt, --discretisation (and --servo-constraints, full
    # formulation only) give the CLI's figures; a wrong name is refused with the argument named.
    py = underact.simulate(SECTION6, dt=0.005, t_end=2.0, discretisation="bdf2")
    env = dict(os.environ, UNDERACT_NO_PLOTS="1")
    out = tmp_path / "o"
    p = subprocess.run([CLI, "simulate", SECTION6, "--dt", "0.005", "--t-end", "2",
                        "--discretisation", "bdf2", "-o", str(out)], env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    cli = json.load(open(out / "summary.json"))
    assert py.summary["dt"] == cli["dt"] == 0.005 and py.summary["discretisation"] == "bdf2"
    assert py.summary["steps"] == cli["steps"] == 400
    same_figures(py.summary, cli, ["output_error_abs_max", "input_abs_max", "cable_tension_min"])
    ff = underact.inverse(SECTION6, discretisation="bdf3", t_end=1.0)
    assert ff.summary["discretisation"] == "bdf3"
    with pytest.raises(ValueError, match="discretisation"):
        underact.simulate(SECTION6, discretisation="bdf4")
    with pytest.raises(ValueError, match="servo_constraints"):
        underact.inverse(SECTION6, servo_constraints="minimal_extension")


def test_stability_gives_the_cli_spectral_radius(tmp_path):
    py = underact.stability(underact.load_scenario(SECTION6))
    out = run_cli(tmp_path, "stability", SECTION6)
    cli = json.load(open(out / "stability.json"))
    same(py["spectral_radius"], cli["spectral_radius"], "spectral_radius")
    assert py["stable"] and py == cli  # every figure, under the same names


def test_controller_stepped_from_python_matches_simulate():
    """The loop of closed_loop.cpp written in Python: hold the input over a period, measure,
    step. Same operations in the same order, so the same numbers to the last bit."""
    sc = underact.load_scenario(SECTION6)
    ref = underact.simulate(sc)
    ctrl, plant = sc.controller(), sc.plant()
    underact.start(ctrl, plant, sc.t_start, sc.initial_offset)
    q_cols = [ref.columns.index("q:" + c) for c in sc.model.coordinates]
    u_cols = [ref.columns.index("u:" + c) for c in sc.model.inputs]
    np.testing.assert_array_equal(plant.q, ref.data[0, q_cols])
    u = ctrl.u
    steps = round((sc.t_end - sc.t_start) / sc.dt)
    worst = 0.0
    for k in range(1, steps + 1):
        assert plant.advance_to(u, sc.t_start + k * sc.dt) == "ok"  # simulate's grid
        assert ctrl.step(plant.q, plant.v) == "ok"
        u = ctrl.u
        worst = max(worst, np.max(np.abs(plant.q - ref.data[k, q_cols])),
                    np.max(np.abs(u - ref.data[k, u_cols])))
    assert steps == len(ref) - 1
    assert worst == 0.0


def test_a_bad_file_raises_with_file_line_and_field(tmp_path):
    bad = os.path.join(ROOT, "tests", "data", "bad", "negative_mass.yaml")
    with pytest.raises(underact.Error) as e:
        underact.load_model(bad)
    assert e.value.file == bad and e.value.line == 6
    assert e.value.field == "elements[0].mass" and "negative" in e.value.description
    assert f"{bad}:6:" in str(e.value)
    assert isinstance(e.value, ValueError)
    # a scenario: the line of the offending field in the scenario's own text
    text = open(SECTION6).read().replace("dt: 0.01", "dt: -0.01", 1)
    assert "dt: -0.01" in text
    path = tmp_path / "bad_dt.yaml"
    path.write_text(text)
    with pytest.raises(underact.Error) as e:
        underact.load_scenario(str(path))
    line = 1 + text.splitlines().index(next(l for l in text.splitlines() if "dt: -0.01" in l))
    assert e.value.file == str(path) and e.value.line == line and e.value.field == "controller.dt"
    with pytest.raises(underact.Error) as e:
        underact.load_scenario_text(text, str(path))
    assert e.value.line == line


def test_model_built_in_code_runs_open_loop():
    """A pendulum of 1 kg on a 1 m rod, built in code, released at rest from 0.6 rad: energy
    is conserved to RK4's error, and the rod keeps its length (Baumgarte)."""
    b = underact.ModelBuilder(2, "pendulum")
    b.add_anchor("O", [0, 0]).add_point("P", ["x", "z"], 1.0).add_distance("rod", "O", "P", 1.0)
    b.add_point_force("F", "P", [1, 0]).add_output("x", "x")
    b.set_initial_position("x", math.sin(0.6)).set_initial_position("z", -math.cos(0.6))
    m = b.build()
    info = underact.check(m)
    assert (info["n"], info["m"], info["l"], info["dof"], info["underactuation"]) == (2, 1, 1, 1, 0)
    t = np.linspace(0, 2, 201)
    run = underact.simulate_open(m, t, np.zeros((len(t), 1)), substeps=10)
    assert run.ok and len(run) == 201
    x, z, vx, vz = run["q:x"], run["q:z"], run["v:x"], run["v:z"]
    energy = 0.5 * (vx**2 + vz**2) + 9.81 * z
    assert np.max(np.abs(energy - energy[0])) < 1e-6
    assert np.max(np.abs(np.hypot(x, z) - 1.0)) < 1e-9
    assert run.summary["constraint_violation_max"] < 1e-9


def test_a_slack_cable_stops_the_open_loop_and_keeps_the_rows():
    m = underact.load_model(SECTION6)
    eq = underact.equilibrium(m)
    u = np.array([[eq["u"][k] for k in m.inputs]] * 50)
    u[20:, m.inputs.index("F2")] = -1.0
    run = underact.simulate_open(m, np.arange(50) * 0.01, u)
    assert not run.ok and run.summary["status"] == "slack_cable"
    assert "cable 'F2'" in run.summary["reason"] and len(run) == 21


def test_closed_form_tables(tmp_path):
    path = os.path.join(ROOT, "examples", "pendulum_fig3.yaml")
    study = underact.closed_form(path)
    out = run_cli(tmp_path, "closed-form", path)
    cli = json.load(open(out / "summary.json"))
    header, rows = read_csv(out / "closed_form.csv")
    table = study.tables["closed_form"]
    assert header == table.columns
    np.testing.assert_array_equal(np.array(rows, float), table.data)
    assert study.ok and study.summary == cli  # every figure, under the same names
    assert study.summary["path"]["path_continuity_at_corners"] == 2


def test_sweep_draw_runs_like_the_cli(tmp_path):
    sc = underact.load_scenario(SECTION6)
    draws = underact.sweep_samples(sc, 3)
    out = run_cli(tmp_path, "sweep", SECTION6, "--runs", "3", "--threads", "1")
    header, rows = read_csv(out / "runs_scenario.csv")
    for d, row in zip(draws, rows):
        r = underact.sweep_run(sc, d["factors"], d["noise_seed"], d["delay"])
        cli = dict(zip(header, row))
        assert r["ok"] == (cli["ok"] == "1")
        for name, v in r["output_error_peak"].items():
            same(v, float(cli["error_peak:" + name]), name)


def test_sweep_and_gain_design_give_the_cli_figures(tmp_path):
    """underact.sweep and underact.design_gains present the library's figures as the CLI
    writes them: the same summaries, every value."""
    sc = underact.load_scenario(SECTION6)
    sw = underact.sweep(sc, runs=4, threads=1)
    out = run_cli(tmp_path, "sweep", SECTION6, "--runs", "4", "--threads", "1")
    assert sw.summary == json.load(open(out / "summary.json"))
    header, rows = read_csv(out / "runs_scenario.csv")
    assert header[:-1] == sw.tables["scenario"].columns
    np.testing.assert_array_equal(np.array([r[:-1] for r in rows], float),
                                  sw.tables["scenario"].data)
    design = underact.design_gains(sc)
    (tmp_path / "d").mkdir()
    gains_file = run_cli(tmp_path / "d", "design-gains", SECTION6)  # writes d/out and d/out.json
    cli = json.load(open(tmp_path / "d" / "out.json"))
    report = dict(design["report"])
    assert report.pop("seconds") is None and cli.pop("seconds") > 0  # wall clock
    assert report == cli
    # the designed gains compared with the scenario's on the same draws
    both = underact.sweep(sc, runs=2, threads=1, gains={"lqr": design})
    assert set(both.summary["gains"]) == {"scenario", "lqr"}


def test_dask_example_runs_the_sweep_on_a_local_cluster():
    """examples/python/dask_sweep.py's code on a LocalCluster of 2 workers: the same runs, in
    the draws' order, as in this process (each run is deterministic in its draw)."""
    import importlib.util

    from dask.distributed import Client, LocalCluster

    spec = importlib.util.spec_from_file_location(
        "dask_sweep", os.path.join(ROOT, "examples", "python", "dask_sweep.py"))
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    text = open(SECTION6).read()
    draws = underact.sweep_samples(underact.load_scenario_text(text, SECTION6), 6)
    serial = example.run_chunk(text, SECTION6, draws)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        runs, seconds = example.sweep_on(client, text, SECTION6, draws, chunk=2)
    assert runs == serial and seconds > 0
    assert example.statistics(runs)["runs"] == 6


def test_equilibrium_of_a_free_flying_body_has_no_growth_from_round_off():
    # the hovering quadrotor's tilt chains are split by round-off (docs/model.md)
    m = underact.load_model(os.path.join(ROOT, "examples", "quadrotor_slung_load.yaml"))
    eq = underact.equilibrium(m)
    assert eq["max_real_part"] > 1e-5
    assert eq["round_off_zeros"] == len(eq["eigenvalues"]) - 4
    assert eq["growth_rate"] <= 1e-12


def test_internal_dynamics_classify_the_outputs_and_choose_the_inverse():
    # the cart's position of the inverted cart-pole: +-sqrt(g/L), non-minimum phase
    s = underact.load_scenario(os.path.join(ROOT, "examples", "cart_pole_cart_output.yaml"))
    d = s.internal_dynamics(samples=3)
    assert d["kind"] == "non-minimum phase" and d["kinds"] == ["non-minimum phase"] * 3
    assert d["free_motions"] == 1 and len(d["t"]) == 3
    rate = (9.81 / 0.5) ** 0.5
    assert abs(d["growth_rate"] - rate) < 1e-9 * rate
    assert sorted(e.real for e in d["eigenvalues"][0]) == pytest.approx([-rate, rate], rel=1e-9)
    assert s.inverse == "bounded"
    # its rows start before the task, the robot at rest there
    run = underact.inverse(s)
    assert run.ok
    b = run.summary["bounded_inverse"]
    assert b["pre_actuation"] > 0.3 and run["t"][0] < 0.0
    # the Section 6 outputs are flat and keep the causal inverse
    flat = underact.load_scenario(SECTION6)
    assert flat.internal_dynamics()["kind"] == "flat" and flat.inverse == "causal"
    with pytest.raises(underact.Error, match="samples"):
        s.internal_dynamics(samples=0)


def test_trajectories_users_have_with_their_exact_derivatives():
    # the figure-eight: at hover before 1 s and after 21 s, a 1 m by 0.5 m loop between; the
    # derivatives are the task's exact ones (checked here against differences of the values)
    s = underact.load_scenario(os.path.join(ROOT, "examples", "quadrotor_figure_eight.yaml"))
    t = np.linspace(0.0, 23.0, 2301)
    p = s.task(t)
    assert p.shape == (2301, 4)
    assert np.max(np.abs(p[t <= 1.0, :2])) == 0.0 and np.max(np.abs(p[t >= 21.0, :2])) < 1e-12
    assert 0.99 < np.max(np.abs(p[:, 0])) <= 1.0 and 0.49 < np.max(np.abs(p[:, 1])) <= 0.5
    h = 1e-4
    for k in (1, 2, 3):
        d = s.task([8.3], derivative=k)[0]
        fd = (s.task([8.3 + h], derivative=k - 1)[0] - s.task([8.3 - h], derivative=k - 1)[0]) / (2 * h)
        assert d == pytest.approx(fd, rel=1e-6, abs=1e-9)
    assert s.task_fits == []
    with pytest.raises(underact.Error, match="derivative"):
        s.task([1.0], derivative=7)
    # the spatial waypoints: splines through their points, reported
    w = underact.load_scenario(os.path.join(ROOT, "examples", "acroboter_spatial_waypoints.yaml"))
    fits = {f["output"]: f for f in w.task_fits}
    assert set(fits) == {"x", "y"} and fits["x"]["samples"] == 5 and fits["x"]["degree"] == 7
    assert w.task([6.0])[0][0] == pytest.approx(0.25, abs=1e-12)
    assert fits["x"]["max_residual"] < 1e-12


def test_lqr_along_the_path_is_what_check_reports(tmp_path):
    """gains: lqr on the tower crane: the gains along the path, their instants every 50 ms
    over the run, the design in the words check prints, and the gains changing along the slew
    (a rest's gains would be one matrix)."""
    sc = underact.load_scenario(os.path.join(ROOT, "examples", "tower_crane.yaml"))
    assert sc.gains_designed
    path = sc.gain_path
    times = np.asarray(path["times"])
    assert len(times) == 141 and times[0] == 0.0 and abs(times[-1] - 7.0) < 1e-12
    assert np.allclose(np.diff(times), 0.05)
    A0, Amid = path["A"][0], path["A"][60]
    assert A0.shape == (3, 13)
    assert np.linalg.norm(Amid - A0) > 0.1 * np.linalg.norm(A0)
    assert sc.gains_design.startswith("LQR along the path: 141 instants")
    env = dict(os.environ, UNDERACT_NO_PLOTS="1")
    p = subprocess.run([CLI, "check", os.path.join(ROOT, "examples", "tower_crane.yaml")],
                       env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert sc.gains_design in p.stdout
