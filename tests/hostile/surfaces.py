"""Hostile-input cases of the later surfaces (docs/reliability.md): models without inputs, the
gain design, the sweep, the discretisations, the spatial vocabulary, model variants and the
work budget. Appended to cases.CASES, with the helpers of cases.py; the Python module's cases
are python/tests/test_hostile.py.
"""
import json
import os
import re

from cases import (ACRO, FIG3, MUJOCO, MUJOCO_XML, SPATIAL, SPATIAL6, TINY, absent, case, edit, example,
                   file_check, mujoco_case, mujoco_edited)

RECT_EXP = example("rectangle_experiment.yaml")
INPUTS = "t,F_L,F1,F2,F3\n0,0,53.955,27.42,27.42\n0.01,0,53.955,27.42,27.42\n"
# a scenario on a model with one free point mass: no inputs, no constraints
TINY_SCENARIO = TINY + ("outputs:\n  xa: x\ntask:\n  outputs:\n    xa: 0\ncontroller:\n"
                        "  formulation: full\n  dt: 0.01\n  gains: lqr\nrun:\n  t_end: 1\n")
LONG = "x" * 100000


def fifo(name):
    def setup(work):
        os.mkfifo(os.path.join(work, name))
    return setup


def summary_says(file, expected):
    """The summary `file` holds each key (a.b.c) with the value given (None: JSON null)."""
    def problem(p):
        with open(p) as f:
            s = json.load(f)
        for key, want in expected.items():
            node = s
            for part in key.split("."):
                if not isinstance(node, dict) or part not in node:
                    return f"{file} has no {key}"
                node = node[part]
            if node != want:
                return f"{file}: {key} is {node!r}, expected {want!r}"
        return None
    return file_check(file, problem)


# ---------------------------------------------------------------- crash: degenerate models
K = "crash: models without inputs or constraints"
case("equilibrium_without_inputs", K, ["equilibrium", "m.yaml"], {"m.yaml": TINY}, rc=1,
     words="no static equilibrium.*residual force of 9.81 N")
for cmd in ["design-gains", "stability", "inverse", "simulate", "sweep"]:
    case(f"{cmd.replace('-', '_')}_without_inputs", K, [cmd, "s.yaml", "-o", "out"],
         {"s.yaml": TINY_SCENARIO}, where=("s.yaml", 8, "task.outputs"),
         words="the model has no inputs", check=absent("out"))

# ---------------------------------------------------------------- hang: special files, work
K = "hang: special files, work"
case("fifo_as_model", K, ["check", "f"], setup=fifo("f"), where=("f", None, None),
     words="FIFO \\(named pipe\\), not a regular file")
case("fifo_as_variant_file", K, ["check", "s.yaml"],
     {"s.yaml": edit(SPATIAL6, "  file: acroboter_spatial.yaml", "  file: f")}, setup=fifo("f"),
     where=("s.yaml", "  file: f", "model"), words="the model file 'f': is a FIFO")
case("fifo_as_inputs", K, ["simulate-open", "m.yaml", "--inputs", "f", "-o", "out"],
     {"m.yaml": ACRO}, setup=fifo("f"), where=("f", None, None), words="FIFO",
     check=absent("out"))
case("fifo_as_gains_file", K, ["simulate", "s.yaml", "-o", "out"],
     {"s.yaml": edit(SPATIAL6, "  gains: lqr ", "  gains: {file: f} "),
      "acroboter_spatial.yaml": SPATIAL}, setup=fifo("f"),
     where=("s.yaml", "gains: {file: f}", "controller.gains.file"), words="the gains file 'f': is a FIFO")
case("fifo_as_sweep_gains", K, ["sweep", "s.yaml", "--runs", "2", "--gains", "f", "-o", "out"],
     {"s.yaml": ACRO}, setup=fifo("f"), where=("f", None, None), words="FIFO")
case("fifo_as_output", K, ["inverse", "s.yaml", "-o", "f"], {"s.yaml": ACRO}, setup=fifo("f"),
     rc=3, words="not a directory")
case("device_as_model", K, ["check", "/dev/zero"], where=("/dev/zero", None, None),
     words="character device, not a regular file")
case("sweep_a_million_runs", K, ["sweep", "s.yaml", "--runs", "1000000", "-o", "out"],
     {"s.yaml": ACRO}, field="--runs", words="work units.*--max-work", check=absent("out"))
case("closed_form_substeps_10000", K, ["closed-form", "s.yaml", "-o", "out"],
     {"s.yaml": edit(RECT_EXP, "    substeps: 10  ", "    substeps: 10000  ")},
     where=("s.yaml", "substeps: 10000", "closed_form.open_loop.substeps"),
     words="work units", check=absent("out/closed_form_sixth_degree.csv"))
case("design_runs_iterations_budget", K,
     ["--max-work", "1e6", "design-gains", "s.yaml", "--method", "runs", "-o", "out"],
     {"s.yaml": ACRO}, words="work units", check=absent("out"))
case("max_work_raised_lets_a_sweep_run", K,
     ["--max-work", "1e12", "sweep", "s.yaml", "--runs", "2", "-o", "out"], {"s.yaml": ACRO},
     rc=0, check=summary_says("out/summary.json", {"runs": 2}))

# ---------------------------------------------------------------- huge: output budget
K = "huge: tables beyond the budget"
case("closed_form_grid_of_a_million_rows", K, ["closed-form", "s.yaml", "-o", "out"],
     {"s.yaml": edit(FIG3, "time: {start: 0, end: 4, step: 0.01}",
                     "time: {start: 0, end: 9999.99, step: 0.01}")},
     where=("s.yaml", "  time: {", "closed_form.time.end"), words="values.*--max-values",
     check=absent("out/closed_form.csv"))
case("max_values_lowered", K, ["--max-values", "100", "inverse", "s.yaml", "-o", "out"],
     {"s.yaml": ACRO}, where=("s.yaml", "  t_end: 12", "run.t_end"), words="the budget allows 100 values",
     check=absent("out/timeseries.csv"))
case("equilibrium_series_too_long", K,
     ["equilibrium", "m.yaml", "-o", "u.csv", "--t-end", "1e9", "--dt", "1e-3"], {"m.yaml": ACRO},
     field="--t-end", words="rows", check=absent("u.csv"))

# ---------------------------------------------------------------- silently wrong
K = "silently wrong: options, grids, statistics, equilibria, inputs"
for opt in ["--input-weight", "--spectral-radius", "--noise-weight"]:
    case(f"design_option_nan{opt.replace('-', '_')}", K,
         ["design-gains", "s.yaml", opt, "nan", "-o", "out"], {"s.yaml": ACRO}, field=opt,
         words="finite number", check=absent("out"))
for opt in ["--discretisation", "--servo-constraints"]:
    case(f"inverse_option_empty{opt.replace('-', '_')}", K,
         ["inverse", "s.yaml", opt, "", "-o", "out"], {"s.yaml": ACRO}, field=opt,
         words="must not be empty", check=absent("out"))
case("sweep_runs_over_max_rows", K, ["--max-rows", "2", "sweep", "s.yaml", "--runs", "5", "-o", "out"],
     {"s.yaml": ACRO}, field="--runs", words="5 rows; the budget allows 2", check=absent("out"))
case("run_near_1e12_seconds", K, ["inverse", "s.yaml", "--dt", "1e-4", "-o", "out"],
     {"s.yaml": edit(ACRO, "  t_start: 0\n  t_end: 12", "  t_start: 999999999999\n  t_end: 1000000000000")},
     field="--dt", words="not resolved at times of 1e\\+12 s", check=absent("out"))
case("run_near_1e12_seconds_scenario_step", K, ["inverse", "s.yaml", "-o", "out"],
     {"s.yaml": edit(ACRO, "  t_start: 0\n  t_end: 12", "  t_start: 999999999999\n  t_end: 1000000000000")},
     where=("s.yaml", "  dt: 0.01", "controller.dt"), words="not resolved", check=absent("out"))
case("closed_form_path_not_a_number", K, ["closed-form", "s.yaml", "-o", "out"],
     {"s.yaml": edit(FIG3, "    h_cc: 0.35",
                     "    h_cc: {kind: double_pendulum_climber, component: x, x: 0.0, y: 0.0, "
                     "z: 0.0, h_cc: 0.0, m_su: 5, m_cc: 0.5}")},
     rc=1, words="not defined at t = 0 s",
     check=summary_says("out/summary.json", {"status": "non_finite", "path": None}))
case("inverse_small_steps_not_vouched_for", K,
     ["inverse", "s.yaml", "--discretisation", "bdf2", "--dt", "1e-4", "--t-end", "0.5", "-o", "out"],
     {"s.yaml": ACRO}, rc=1, words="not vouched for by the error estimate",
     check=summary_says("out/summary.json", {"status": "inaccurate"}))
case("inverse_error_tolerance_zero", K, ["inverse", "s.yaml", "-o", "out"],
     {"s.yaml": edit(ACRO, "  t_end: 12", "  t_end: 12\n  error_tolerance: 0")},
     where=("s.yaml", "error_tolerance: 0", "run.error_tolerance"), words="must be positive",
     check=absent("out"))
case("stability_along_path_every_zero", K,
     ["stability", "s.yaml", "--along-path", "--every", "0", "-o", "out"], {"s.yaml": ACRO},
     field="--every", words="not in range", check=absent("out"))
case("stability_along_path_beyond_the_budget", K,
     ["--max-work", "1000", "stability", "s.yaml", "--along-path", "-o", "out"], {"s.yaml": ACRO},
     field="--every", words="work units", check=absent("out"))
case("sweep_statistics_of_an_empty_window", K, ["sweep", "s.yaml", "--runs", "2", "-o", "out"],
     {"s.yaml": edit(ACRO, "  runs: 500\n", "  runs: 500\n  settle_time: 1000\n")}, rc=0,
     check=summary_says("out/summary.json", {"gains.scenario.output_error_peak.x.median": None}))
case("equilibrium_needs_a_cable_to_push", K, ["equilibrium", "m.yaml", "-o", "u.csv"],
     {"m.yaml": edit(ACRO, "gravity: 9.81", "gravity: -9.81")}, rc=1,
     words="cable 'F1' would have to push", check=absent("u.csv"))
case("equilibrium_leaves_a_residual", K, ["equilibrium", "s.yaml"],
     {"s.yaml": "name: v\nmodel:\n  file: acroboter_planar.yaml\n  without: [F2, F3]\n",
      "acroboter_planar.yaml": ACRO}, rc=1, words="residual force of [0-9.]+ N")
case("joint_torque_reacting_on_its_own_link", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "link: [J, E], reaction: [A, J]", "link: [J, E], reaction: [J, E]")},
     where=("m.yaml", "name: tau2", "elements[5]"), words="acts on no coordinate")
case("link_force_between_two_anchors", K, ["check", "m.yaml"],
     {"m.yaml": edit(edit(SPATIAL, "{kind: link_force, name: F3, points: [J, E]}",
                          "{kind: link_force, name: F3, points: [A, A2]}"),
                     "  - {kind: anchor, name: A, position: [-0.6, 0, 0]}\n",
                     "  - {kind: anchor, name: A, position: [-0.6, 0, 0]}\n"
                     "  - {kind: anchor, name: A2, position: [0.6, 0, 0]}\n")},
     where=("m.yaml", "name: F3", "elements[7]"), words="acts on no coordinate")
case("constraint_between_anchors", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "  - {kind: distance, name: L1, points: [A, J], length: L1}\n",
                     "  - {kind: distance, name: L1, points: [A, J], length: L1}\n"
                     "  - {kind: anchor, name: A2, position: [-0.2, 0, 0]}\n"
                     "  - {kind: distance, name: L0, points: [A, A2], length: 0.4}\n")},
     where=("m.yaml", "name: L0", None), words="")

# ---------------------------------------------------------------- misleading messages
K = "unclear: messages in the user's terms"
case("rtol_named_as_typed", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "--rtol", "-1", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": INPUTS}, field="--rtol", words="must be finite and >= 1e-14",
     check=lambda w, out: "plant.rtol" in out and "the message names plant.rtol" or None)
case("unknown_output_weight_is_not_an_input", K, ["design-gains", "s.yaml", "-o", "out"],
     {"s.yaml": edit(ACRO, "output_weights: {x: 1.0e8}", "output_weights: {w: 1.0e8}")},
     where=("s.yaml", "output_weights: {w", "design.lqr.output_weights.w"),
     words="not a servo output of the model",
     check=lambda w, out: "not an input" in out and "called an input" or None)
case("unknown_input_weight", K, ["design-gains", "s.yaml", "-o", "out"],
     {"s.yaml": edit(ACRO, "input_weights: {F_L: 100,", "input_weights: {F_X: 100,")},
     where=("s.yaml", "input_weights: {F_X", "design.lqr.input_weights.F_X"),
     words="not an input of the model.*F_L")
case("body_without_inertia_blamed_on_the_body", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "inertia: [0.129, 0.129, 0.225]", "inertia: [0, 0, 0]")},
     where=("m.yaml", "  - kind: rigid_body_3d", "elements[13]"), words="the body 'SU' moves",
     check=lambda w, out: "massless point" in out and "blamed on a massless point" or None)
case("mass_zero_printed_as_typed", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "    mass: m_SU\n", "    mass: 0\n")},
     where=("m.yaml", "    mass: 0", "elements[13].mass"), words="must be positive \\(got 0\\)")
case("closed_form_mass_path_not_doubled", K, ["closed-form", "s.yaml", "-o", "out"],
     {"s.yaml": edit(FIG3, "  m_su: 5.0 ", "  m_su: -5.0 ")},
     where=("s.yaml", "  m_su: -5.0", "closed_form.m_su"),
     check=lambda w, out: "m_su.m_su" in out and "the field path is doubled" or None)
case("option_value_of_100000_characters", K, ["inverse", "s.yaml", "--discretisation", LONG, "-o", "out"],
     {"s.yaml": ACRO}, field="--discretisation", words="\\(100000 characters\\)", max_stderr=600,
     check=lambda w, out: "(64 characters)" in out and "the value is cut twice" or None)
case("file_name_of_100000_characters", K, ["check", LONG + ".yaml"],
     words="[.][.][.] \\(10000[0-9] characters\\) cannot open", max_stderr=600)
case("budget_option_not_located_in_the_file", K,
     ["--max-rows", "2", "sweep", "s.yaml", "--runs", "5", "-o", "out"], {"s.yaml": ACRO},
     field="--runs", check=lambda w, out: "s.yaml:" in out and "an option located in the file" or None)
DEEP_DIR = "d" * 200
case("deep_path_named_whole", K, ["check", DEEP_DIR + "/m.yaml"],
     {DEEP_DIR + "/m.yaml": edit(SPATIAL, "    mass: m_SU\n", "    mass: 0\n")},
     where=(DEEP_DIR + "/m.yaml", "    mass: 0", "elements[13].mass"))


# ---------------------------------------------------------------- hang: what MuJoCo reads besides its XML
K = "hang: special files, work"
HEAD = '<mujoco model="acroboter_planar">'
for tag, xml, where_file, words in [
        ("include_fifo", edit(MUJOCO_XML, HEAD, HEAD + '\n  <include file="parts.xml"/>'), "parts.xml",
         "includes 'parts.xml', which is a FIFO"),
        ("include_dev_zero", edit(MUJOCO_XML, HEAD, HEAD + '\n  <include file="/dev/zero"/>'), None,
         "includes '/dev/zero', which is a character device"),
        ("asset_fifo", edit(MUJOCO_XML, HEAD, HEAD + '\n  <asset><mesh name="m" file="m.stl"/></asset>'),
         "m.stl", 'names a FIFO'),
        ("asset_in_meshdir_fifo",
         edit(MUJOCO_XML, HEAD, HEAD + '\n  <compiler meshdir="meshes"/>\n  <asset><mesh name="m" file="m.stl"/></asset>'),
         "meshes/m.stl", 'names a FIFO')]:
    def setup(work, name=where_file):
        if name:
            os.makedirs(os.path.dirname(os.path.join(work, "mujoco", name)), exist_ok=True)
            os.mkfifo(os.path.join(work, "mujoco", name))
    mujoco_case(f"mujoco_{tag}", K, ["simulate", "m.yaml", "-o", "out"],
                mujoco_edited("P4: P4}", "P4: P4}", xml=xml), setup=setup,
                where=("m.yaml", "    file: mujoco/", "plant.mujoco.file"), words=words,
                check=absent("out"))
# a file name with a NUL byte names another file to the system: refused, not cut
mujoco_case("mujoco_file_name_nul", K, ["simulate", "m.yaml", "-o", "out"],
            {"m.yaml": edit(MUJOCO, "file: mujoco/acroboter_planar.xml",
                            'file: "mujoco/acroboter_planar.xml\\0.evil"'),
             "mujoco/acroboter_planar.xml": MUJOCO_XML},
            where=("m.yaml", "    file: ", "plant.mujoco.file"), words="NUL byte")


# ---------------------------------------------------------------- wrong: a reference that names one thing twice
K = "silently wrong: options, grids, statistics, equilibria, inputs"
REF = "  closed_form: {climber: [xE, yE], x: x, y: y, z: z, h_cc: h_cc, m_su: 5.0, m_cc: 0.5}"
case("reference_climber_twice", K, ["inverse", "s.yaml", "-o", "out"],
     {"s.yaml": edit(SPATIAL6, REF, REF.replace("[xE, yE]", "[xE, xE]")),
      "acroboter_spatial.yaml": SPATIAL},
     where=("s.yaml", "  closed_form:", "reference.closed_form.climber[1]"),
     words="the climber's x and y are the same coordinate 'xE'", check=absent("out"))
case("reference_output_twice", K, ["inverse", "s.yaml", "-o", "out"],
     {"s.yaml": edit(SPATIAL6, REF, REF.replace("y: y,", "y: x,")),
      "acroboter_spatial.yaml": SPATIAL},
     where=("s.yaml", "  closed_form:", "reference.closed_form.y"),
     words="the same servo output as x", check=absent("out"))

# two inputs on one actuator: the second's command overwrote the first's every period
mujoco_case("mujoco_two_inputs_one_actuator", K, ["simulate", "m.yaml", "-o", "out"],
            mujoco_edited("F3: F3}", "F3: F2}"),
            where=("m.yaml", "    inputs: {F_L", "plant.mujoco.inputs.F3"),
            words="actuator 'F2' already drives input 'F2'", check=absent("out"))

# ---------------------------------------------------------------- wrong: check does less than the runs
K = "silently wrong: check vouches for what the runs refuse"
from cases import ROBUST, FAST, RECT3  # noqa: E402
case("check_robust_design_fails", K, ["check", "s.yaml"],
     {"s.yaml": edit(ROBUST, "  spectral_radius: 0.99", "  spectral_radius: 0.5")},
     where=("s.yaml", "  robust:", "design.robust"), words="no feedback found")
case("check_within_the_runs_budget", K, ["--max-values", "100", "check", "s.yaml"],
     {"s.yaml": ACRO}, where=("s.yaml", "  t_end:", "run.t_end"),
     words="the budget allows 100 values")
case("check_builds_the_governor_within_the_budget", K, ["--max-work", "1e4", "check", "s.yaml"],
     {"s.yaml": FAST}, where=("s.yaml", "  governor: true", "controller.governor"),
     words="the governor's table")
case("inverse_loads_within_the_budget", K, ["--max-work", "1e4", "inverse", "s.yaml", "-o", "out"],
     {"s.yaml": FAST}, where=("s.yaml", "  governor: true", "controller.governor"),
     words="the governor's table", check=absent("out"))

# ---------------------------------------------------------------- wrong: saturation fools the feedforward
K = "silently wrong: saturation fools feasibility and the feedforward"
SATURATED_RECT = edit(RECT3, "controller:\n", "controller:\n  saturate: true\n")
case("feasibility_saturated_is_not_feasible", K,
     ["feasibility", "s.yaml", "--speed", "3", "-o", "out"],
     {"s.yaml": SATURATED_RECT, "acroboter_spatial.yaml": SPATIAL}, rc=1,
     words="NOT feasible")


def inputs_beyond(file, name, bound):
    """The summary's largest |u| of `name` is beyond `bound`: the rows hold what the task needs."""
    def problem(p):
        with open(p) as f:
            peak = json.load(f)["input_abs_max"][name]
        return None if peak > bound else f"|{name}| peaks at {peak} <= {bound}: held, not needed"
    return file_check(file, problem)


case("inverse_saturated_holds_no_row", K, ["inverse", "s.yaml", "-o", "out"],
     {"s.yaml": edit(edit(FAST, "  governor: true", "  saturate: true"), "  t_end: 12",
                     "  t_end: 12\n  error_estimate: false")},
     rc=0, words="input 'F_L' exceeded its limit 20", check=inputs_beyond("out/summary.json", "F_L", 20))

# ---------------------------------------------------------------- wrong: round-off verdicts
K = "silently wrong: verdicts from round-off"
case("equilibrium_free_flying_round_off_zeros", K, ["equilibrium", "m.yaml"],
     {"m.yaml": example("quadrotor_slung_load.yaml")}, rc=0,
     words=r"12 of them zero within round-off.*largest real part \S+ apart from those\n",
     check=lambda work, out: "called unstable" if "(unstable)" in out else None)

# ---------------------------------------------------------------- wrong: the MuJoCo mapping of the bodies
K = "silently wrong: the MuJoCo mapping accepted when it cannot be right"
BODIES = "bodies: {CU: [CU], CC: [P2], SU: [P3, P4]}"
for tag, bodies, body, words in [
        ("bodies_swapped", "bodies: {CU: [CU], CC: [P3, P4], SU: [P2]}", "CC",
         "point 'P3' is on MuJoCo body 'SU'"),
        ("bodies_half", "bodies: {CU: [CU], CC: [P2], SU: [P3]}", "SU",
         "carries the site of point 'P4' too"),
        ("bodies_point_twice", "bodies: {CU: [CU], CC: [P2], SU: [P3, P4, P2]}", "SU",
         "point 'P2' is on MuJoCo body 'CC'")]:
    mujoco_case(f"mujoco_{tag}", K, ["simulate", "m.yaml", "-o", "out"],
                mujoco_edited(BODIES, bodies),
                where=("m.yaml", "    bodies:", f"plant.mujoco.bodies.{body}"), words=words,
                check=absent("out"))
# without bodies: the XML's masses in every draw, while the table listed the drawn factors
mujoco_case("mujoco_sweep_without_bodies", K, ["sweep", "m.yaml", "-o", "out"],
            mujoco_edited("    " + BODIES + "      # MuJoCo body: the points carrying its mass\n", ""),
            where=("m.yaml", "parameters: {m_SU: 0.2, m_CC: 0.5}", "sweep.parameters.m_SU"),
            words="the plant does not follow it", check=absent("out"))
# the design's runs on MuJoCo vary the masses it follows and say which parameter they keep
mujoco_case("mujoco_design_runs_keep_the_geometry", K,
            ["design-gains", "m.yaml", "--method", "runs", "--iterations", "1", "-o", "g.yaml"],
            mujoco_edited(BODIES, BODIES), rc=0,
            words="the design's runs keep 'L34' at the plant's own value")

# ---------------------------------------------------------------- wrong: budget and limits everywhere
K = "silently wrong: the budget and the limits not applied everywhere"
case("sweep_table_values_budget", K, ["--max-values", "100", "sweep", "s.yaml", "--runs", "50",
                                      "-o", "out"],
     {"s.yaml": ROBUST}, field="--runs", words="the sweep's table of runs would hold",
     check=absent("out"))


def sweep_limits_reported(work, out):
    with open(os.path.join(work, "out", "runs_scenario.csv")) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    k = header.index("limit_steps_over")
    over = sum(float(r[k]) > 0 for r in rows)
    if over == 0:
        return "no run left its limits"
    if not re.search(rf"runs with an input outside its limits\s+{over} of {len(rows)}", out):
        return f"the table does not report {over} of {len(rows)} runs outside their limits"
    return None


# the robust runs all reach the end; F_L bounded at 2 N, which the start from the offset exceeds
case("sweep_checks_the_limits", K, ["sweep", "s.yaml", "--runs", "4", "-o", "out"],
     {"s.yaml": edit(ROBUST, "  t_end: 12", "  t_end: 4") + "limits:\n  F_L: 2\n"}, rc=0,
     words=r"runs to the end \(success rate\)\s+4 ", check=sweep_limits_reported)
case("stability_along_path_with_integral_action", K,
     ["stability", "s.yaml", "--along-path", "--every", "100", "-o", "out"], {"s.yaml": ROBUST},
     rc=0, words="stable along the path")

# ---------------------------------------------------------------- unclear: errors after parsing placed at the element
K = "unclear: the message blames the wrong thing"
case("dependent_body_constraint_at_its_element", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  - {kind: cable, name: F3, points: [P2, P4]}",
                     "  - {kind: cable, name: F3, points: [P2, P4]}\n"
                     "  - {kind: distance, name: D2, points: [P3, P4], length: L34}")},
     where=("m.yaml", "name: D2", "elements[9]"), words="'L34' and 'D2' are dependent")

# an include whose name the system refuses (longer than a file name may be): std::filesystem
# threw past the reader (found by fuzz_mujoco_files); now a file that is not there
mujoco_case("mujoco_include_name_too_long", "hang: special files, work",
            ["simulate", "m.yaml", "-o", "out"],
            mujoco_edited("P4: P4}", "P4: P4}",
                          xml=edit(MUJOCO_XML, HEAD, HEAD + '\n  <include file="' + "a" * 5000 + '"/>')),
            where=("m.yaml", "    file: mujoco/", "plant.mujoco.file"), check=absent("out"))
