"""The hostile-input cases (docs/reliability.md): malformed, oversized, self-referring and
malicious model, scenario, trajectory and input files and command lines, made from the shipped
examples. Each case states the exit code it must give and, where the input has one, the file,
line and field its message must name.

A case's files are written into a fresh directory, the working directory of the command. Lines
are given as a marker: the first line of the file containing that text. Every edit of an
example checks that the text it replaces is there, so that a case cannot silently turn into a
no-op when an example changes.
"""
import os
from dataclasses import dataclass, field as dfield
from typing import Callable, Optional

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")


def example(name):
    with open(os.path.join(EXAMPLES, name)) as f:
        return f.read()


def edit(text, old, new):
    if old not in text:
        raise AssertionError(f"case error: {old!r} is not in the example")
    return text.replace(old, new, 1)


ACRO = example("acroboter_planar.yaml")
CRANE = example("overhead_crane.yaml")
SPATIAL = example("acroboter_spatial.yaml")
SPATIAL6 = example("acroboter_spatial_section6.yaml")
RECT3 = example("acroboter_spatial_rectangle.yaml")
FIG3 = example("pendulum_fig3.yaml")
SHORT = edit(ACRO, "  t_end: 12\n", "  t_end: 0.3\n")  # a short closed-loop run
TINY = "name: tiny\ndimension: 2\nelements:\n  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
INPUTS_OK = "t,F_L,F1,F2,F3\n0,0,53.955,27.42,27.42\n0.01,0,53.955,27.42,27.42\n"


@dataclass
class Case:
    name: str
    klass: str                 # the class of bad input (the headings)
    args: list
    files: dict = dfield(default_factory=dict)
    rc: int = 2
    where: Optional[tuple] = None      # (file, line marker | int | "*" any | None, field | None)
    field: Optional[str] = None        # a field named without a file (command-line options)
    words: str = ""                    # a regular expression the output must match
    check: Optional[Callable] = None   # (workdir, output) -> a problem, or None
    setup: Optional[Callable] = None   # (workdir) -> None, after the files are written
    plots: bool = False                # draw plots (a child process) or not
    max_stderr: int = 4000             # a message longer than this is a flood


CASES = []


def case(*a, **k):
    CASES.append(Case(*a, **k))


def absent(name):
    def check(work, out):
        return f"{name} was created" if os.path.exists(os.path.join(work, name)) else None
    return check


def file_check(path, problem):
    """A check that `path` was written and that problem(full path) finds nothing wrong in it."""
    def check(work, out):
        p = os.path.join(work, path)
        return problem(p) if os.path.exists(p) else f"{path} was not kept"
    return check


def rows_kept(path, at_least):
    def problem(p):
        n = sum(1 for _ in open(p)) - 1
        return None if n >= at_least else f"{path} holds {n} rows, expected >= {at_least}"
    return file_check(path, problem)


def symlink(target, name):
    def setup(work):
        os.makedirs(os.path.join(work, os.path.dirname(name)), exist_ok=True)
        os.symlink(target, os.path.join(work, name))
    return setup


DEEP = "(" * 50000 + "1" + ")" * 50000
MINUS = "-" * 200000 + "1"
POWERS = "^".join(["2"] * 50000)

# ---------------------------------------------------------------- crashes: deep recursion
K = "crash: deep recursion"
case("expr_parens_in_parameter", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", f'  L34: "{DEEP}" ')},
     where=("m.yaml", "  L34: ", "parameters.L34"), words="longer than 4096 characters")
case("expr_minus_in_parameter", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  m_SU: 5.0 ", f'  m_SU: "{MINUS}" ')},
     where=("m.yaml", "  m_SU: ", "parameters.m_SU"), words="nested deeper|longer than")
case("expr_powers_in_parameter", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", f'  L34: "{POWERS}" ')},
     where=("m.yaml", "  L34: ", "parameters.L34"), words="longer than|nested deeper")
case("expr_nested_under_length_limit", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", '  L34: "' + "(" * 1000 + "0.5" + ")" * 1000 + '" ')},
     where=("m.yaml", "  L34: ", "parameters.L34"), words="nested deeper than 200 levels")
case("expr_parens_in_output", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  tilt: z3 - z4", '  tilt: "' + "(" * 2000 + "z3" + ")" * 2000 + ' - z4"')},
     where=("m.yaml", "  tilt: \"(", "outputs.tilt"), words="nested deeper than 200 levels")
case("expr_minus_in_output", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  tilt: z3 - z4", f'  tilt: "{MINUS}"')},
     where=("m.yaml", "  tilt: \"-", "outputs.tilt"), words="longer than 4096")
case("expr_parens_in_controlled", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    z2: z + h_cc", '    z2: "' + "(" * 3000 + "z" + ")" * 3000 + ' + h_cc"')},
     where=("m.yaml", "    z2: ", "task.controlled.z2"), words="longer than 4096 characters")
case("expr_parens_in_task_output", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    h_cc: 0.5 ", f'    h_cc: "{DEEP}" ')},
     where=("m.yaml", "    h_cc: \"(", "task.outputs.h_cc"), words="longer than 4096 characters")
case("expr_parens_in_gains", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    P: [0.25, 10, 10, 10]", f'    P: ["{DEEP}", 10, 10, 10]')},
     where=("m.yaml", "    P: [", "controller.gains.P[0]"), words="longer than 4096 characters")
case("model_refers_to_itself", K, ["check", "s.yaml"],
     {"s.yaml": "name: s\nmodel: s.yaml\n"},
     where=("s.yaml", "model: s.yaml", "model"), words="cycle")
case("models_refer_to_each_other", K, ["simulate", "a.yaml", "-o", "out"],
     {"a.yaml": "name: a\nmodel: b.yaml\n", "b.yaml": "name: b\nmodel: a.yaml\n"},
     where=("b.yaml", "model: a.yaml", "model"), words="a.yaml -> b.yaml -> a.yaml")
case("model_chain_too_long", K, ["check", "f0.yaml"],
     {f"f{i}.yaml": f"model: f{i + 1}.yaml\n" for i in range(20)},
     where=("f15.yaml", "model:", "model"), words="more than 16 files")
case("yaml_nested_100000", K, ["check", "m.yaml"],
     {"m.yaml": "dimension: 2\nelements: " + "[" * 100000 + "]" * 100000 + "\n"},
     where=("m.yaml", 2, None), words="nested deeper than")
case("yaml_nested_100", K, ["check", "m.yaml"],
     {"m.yaml": "dimension: 2\nelements: " + "[" * 100 + "]" * 100 + "\n"},
     where=("m.yaml", 2, None), words="nested deeper than 64 levels")
case("yaml_alias_bomb", K, ["check", "m.yaml"],
     {"m.yaml": "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
         f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]\n" for i in range(1, 9)) +
      "dimension: 2\nelements: []\n"},
     where=("m.yaml", "*", None), words="more than 1000000 YAML nodes")
case("trajectory_sum_nested", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    h_cc: 0.5 ",
                     "    h_cc: " + "{kind: sum, terms: [" * 40 + "0.5" + "]}" * 40 + "\n")},
     where=("m.yaml", "h_cc: {kind: sum", None), words="nested deeper than 64 levels")

# ---------------------------------------------------------------- hangs and runaway resources
K = "hang: runaway steps, rows, reads"
case("controller_dt_1e-12", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  dt: 0.01 ", "  dt: 1e-12 ")},
     where=("m.yaml", "  dt: 1e-12", "controller.dt"), words="would write 1.2e\\+13 rows.*--max-rows",
     check=absent("out/timeseries.csv"))
case("run_t_end_1e9", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  t_end: 12\n", "  t_end: 1e9\n")},
     where=("m.yaml", "  t_end: 1e9", "run.t_end"), words="would write 1e\\+11 rows")
case("inverse_t_end_1e9", K, ["inverse", "m.yaml", "-o", "out", "--t-end", "1e9"],
     {"m.yaml": ACRO}, field="--t-end", words="would write 1e\\+11 rows")
case("inverse_dt_1e-9", K, ["inverse", "m.yaml", "-o", "out", "--dt", "1e-9"],
     {"m.yaml": ACRO}, field="--dt", words="would write 1.2e\\+10 rows")
case("check_dt_1e-9", K, ["check", "m.yaml", "--dt", "1e-9"],
     {"m.yaml": ACRO}, field="--dt", words="would write 1.2e\\+10 rows")
case("check_beyond_the_budget", K, ["--max-rows", "100", "check", "m.yaml"],
     {"m.yaml": ACRO}, where=("m.yaml", "  t_end: 12", "run.t_end"), words="budget allows 100 rows")
case("gain_schedule_unknown", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  dt: 0.01 ", "  gain_schedule: sometimes\n  dt: 0.01 ")},
     where=("m.yaml", "  gain_schedule: sometimes", "controller.gain_schedule"),
     words="must be fixed or desired \\(got 'sometimes'\\)")
def spatial6_edited(old, new):
    """The spatial Section 6 scenario with one edit, beside the model file it names."""
    return {"m.yaml": edit(SPATIAL6, old, new), "acroboter_spatial.yaml": SPATIAL}


case("gain_schedule_desired_with_K_P", K, ["simulate", "m.yaml", "-o", "out"],
     spatial6_edited("  gains: lqr ", "  gains: {K_P: [[1]], K_D: [[1]]}\n  #"),
     where=("m.yaml", "  gains: {K_P", "controller.gains"), words="gain_schedule: desired needs the gains' structure")
case("full_extension_sparse", K, ["simulate", "m.yaml", "-o", "out"],
     spatial6_edited("  dt: 0.01\n", "  dt: 0.01\n  newton: {linear_solver: sparse}\n"),
     where=("m.yaml", "  newton: {linear_solver", "controller.newton.linear_solver"),
     words="full_extension works with the dense linear solver only")
case("max_rows_lowered", K, ["--max-rows", "100", "inverse", "m.yaml", "-o", "out"],
     {"m.yaml": ACRO}, where=("m.yaml", "  t_end: 12", "run.t_end"), words="1.2e\\+03 rows.*budget allows 100 rows")
case("max_rows_raised", K, ["inverse", "m.yaml", "-o", "out", "--t-end", "2", "--max-rows", "1e6"],
     {"m.yaml": ACRO}, rc=0, check=rows_kept("out/timeseries.csv", 200))
case("plant_substeps_1e9", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  substeps: 10 ", "  substeps: 1e9 ")},
     where=("m.yaml", "  substeps: 1e9", "plant.substeps"), words="must be in \\[1, 10000\\]")
case("closed_form_step_1e-12", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "step: 0.01}", "step: 1e-12}")},
     where=("f.yaml", "step: 1e-12", "closed_form.time.step"), words="would write 4e\\+12 rows")
case("equilibrium_rows", K, ["equilibrium", "m.yaml", "-o", "u.csv", "--t-end", "1e7", "--dt", "0.001"],
     {"m.yaml": ACRO}, field="--t-end", words="would write 1e\\+10 rows")
case("duplicate_shapes", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(edit(FIG3, "  time:", "  shapes: [c4, c6, c4]\n  time:"),
                     "shape: sixth_degree, ", "")},
     where=("f.yaml", "shapes:", "closed_form.shapes[2]"), words="listed twice")
case("dev_zero_as_model", K, ["check", "/dev/zero"], where=("/dev/zero", None, None),
     words="a character device, not a regular file")
case("dev_zero_as_model_reference", K, ["check", "s.yaml"], {"s.yaml": "model: /dev/zero\n"},
     where=("s.yaml", "model:", "model"), words="not a regular file")
case("dev_zero_as_inputs", K, ["simulate-open", "m.yaml", "--inputs", "/dev/zero", "-o", "out"],
     {"m.yaml": ACRO}, where=("/dev/zero", None, None), words="not a regular file")
case("dev_zero_as_plant_model", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  integrator: rk4", "  model: /dev/zero\n  integrator: rk4")},
     where=("m.yaml", "  model: /dev/zero", "plant.model"), words="not a regular file")
case("check_1000_extra_points", K, ["check", "m.yaml"],  # the model alone (no task: no servo check)
     {"m.yaml": ACRO[:ACRO.index("\ntask:")].replace("outputs:", "".join(
         f"  - {{kind: point, name: E{i}, coordinates: [ex{i}, ez{i}], mass: 1}}\n"
         for i in range(1000)) + "outputs:", 1)},
     rc=0, words="n \\(coordinates\\) +2007")
case("check_3000_extra_points", K, ["check", "m.yaml"],
     {"m.yaml": ACRO.replace("outputs:", "".join(
         f"  - {{kind: point, name: E{i}, coordinates: [ex{i}, ez{i}], mass: 1}}\n"
         for i in range(3000)) + "outputs:", 1)},
     where=("m.yaml", "name: E1996,", "elements[2005].coordinates"), words="more than 4000 coordinates")
case("too_many_elements", K, ["check", "m.yaml"],
     {"m.yaml": "dimension: 2\nelements:\n" + "  - {kind: anchor, name: a, position: [0, 0]}\n" * 10001},
     where=("m.yaml", 3, "elements"), words="more than the limit of 10000")
case("polynomial_too_long", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    h_cc: 0.5 ", "    h_cc: {kind: polynomial, coefficients: [" +
                     ", ".join(["0.5"] + ["0"] * 99) + "]}\n")},
     where=("m.yaml", "kind: polynomial", "task.outputs.h_cc.coefficients"), words="at most 64")

# ---------------------------------------------------------------- security
K = "security: shell, paths"
for tag, odir in [("dollar", "out/x$(touch PWNED)"), ("backtick", "out/x`touch PWNED`"),
                  ("semicolon", "out/x\"; touch PWNED; echo \""), ("quote", "out/x'$(touch PWNED)'")]:
    case(f"output_dir_shell_closed_form_{tag}", K, ["closed-form", "f.yaml", "-o", odir],
         {"f.yaml": edit(FIG3, "end: 4,", "end: 0.5,")}, rc=0, plots=True, check=absent("PWNED"))
case("output_dir_shell_simulate", K, ["simulate", "m.yaml", "-o", "out/x$(touch PWNED)"],
     {"m.yaml": SHORT}, rc=0, plots=True, check=absent("PWNED"))
case("output_dir_shell_simulate_open", K,
     ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "o;touch PWNED"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK}, rc=0, plots=True, check=absent("PWNED"))

# ---------------------------------------------------------------- silently wrong
K = "silently wrong: results, overrides, meanings"
case("output_dev_full", K, ["simulate", "m.yaml", "-o", "/dev/full"], {"m.yaml": SHORT}, rc=3,
     where=("/dev/full", None, None), words="not a directory")
case("csv_link_to_dev_full", K, ["simulate", "m.yaml", "-o", "out"], {"m.yaml": SHORT}, rc=3,
     setup=symlink("/dev/full", "out/timeseries.csv"), where=("out/timeseries.csv", None, None),
     words="No space left on device")
case("summary_link_to_dev_full", K, ["inverse", "m.yaml", "-o", "out", "--t-end", "0.2"],
     {"m.yaml": ACRO}, rc=3, setup=symlink("/dev/full", "out/summary.json"),
     where=("out/summary.json", None, None), words="No space left on device")
case("closed_form_csv_link_to_dev_full", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": FIG3}, rc=3, setup=symlink("/dev/full", "out/closed_form.csv"),
     where=("out/closed_form.csv", None, None), words="No space left on device")
case("equilibrium_csv_dev_full", K, ["equilibrium", "m.yaml", "-o", "/dev/full"], {"m.yaml": ACRO},
     rc=3, where=("/dev/full", None, None), words="No space left on device")
case("stability_json_dev_full", K, ["stability", "m.yaml", "-o", "out"], {"m.yaml": ACRO}, rc=3,
     setup=symlink("/dev/full", "out/stability.json"), words="No space left on device")
case("output_dir_is_a_file", K, ["closed-form", "f.yaml", "-o", "f.yaml"], {"f.yaml": FIG3}, rc=3,
     where=("f.yaml", None, None), words="exists and is not a directory")
for opt, val, words in [("--dt", "0", "in \\[1e-09"), ("--dt", "nan", "finite number"),
                        ("--dt", "-0.01", "in \\[1e-09"), ("--t-end", "-5", "after"),
                        ("--t-end", "nan", "finite"), ("--t-end", "inf", "finite"),
                        ("--t-end", "0", "after")]:
    case(f"inverse_{opt[2:].replace('-', '_')}_{val.replace('-', 'minus_')}", K,
         ["inverse", "m.yaml", "-o", "out", opt, val], {"m.yaml": ACRO}, field=opt, words=words,
         check=absent("out/timeseries.csv"))
case("equilibrium_t_end_inf", K, ["equilibrium", "m.yaml", "-o", "u.csv", "--t-end", "inf"],
     {"m.yaml": ACRO}, field="--t-end", words="finite", check=absent("u.csv"))
case("equilibrium_dt_0", K, ["equilibrium", "m.yaml", "-o", "u.csv", "--dt", "0"],
     {"m.yaml": ACRO}, field="--dt", words="positive")
case("perturb_trailing_text", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out",
                                  "--perturb", "x3=0.1abc"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK}, field="--perturb x3", words="not a finite number: '0.1abc'")
case("perturb_unknown_coordinate", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out",
                                       "--perturb", "q9=0.1"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK}, field="--perturb", words="COORDINATE=DELTA")
case("perturb_huge", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out",
                         "--perturb", "x3=1e300"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK}, field="--perturb x3", words="beyond 1e6")
case("output_constant", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  tilt: z3 - z4", "  tilt: 5")},
     where=("m.yaml", "  tilt: 5", "outputs.tilt"), words="does not depend on the coordinates")
case("output_equal_to_another", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  tilt: z3 - z4", "  tilt: (z3 + z4)/2")},
     where=("m.yaml", "  tilt: (z3", "outputs.tilt"), words="fixed by the constraints and the outputs")
case("output_fixed_by_constraint", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  tilt: z3 - z4", "  tilt: x4 - x3")},
     where=("m.yaml", "  tilt: x4 - x3", "outputs.tilt"), words="fixed by the constraints")
case("output_equal_in_crane", K, ["inverse", "c.yaml", "-o", "out"],
     {"c.yaml": edit(CRANE, "  z_load: z_L\n", "  z_load: 2*x_L + 1\n")},
     where=("c.yaml", "  z_load: 2*x_L", "outputs.z_load"), words="fixed by the constraints and the outputs")
case("controlled_map_wrong_at_start", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    x3: x - L34/2", "    x3: x - L34")},
     where=("m.yaml", "  controlled:", "task.controlled"), words="do not meet servo output 'x'.*-0.125")
case("controlled_map_wrong_later", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(edit(SHORT, "    tilt: 0\n", "    tilt: {kind: ramp, value: 0, slope: 0.01}\n"),
                     "    z3: z + tilt/2", "    z3: z + tilt")},
     rc=1, words="do not meet servo output '[a-z_]+' at t = 0.01 s",
     check=rows_kept("out/timeseries.csv", 1))
case("controlled_map_wrong_inverse", K, ["inverse", "m.yaml", "-o", "out", "--t-end", "1"],
     {"m.yaml": edit(edit(ACRO, "    tilt: 0\n", "    tilt: {kind: ramp, value: 0, slope: 0.01}\n"),
                     "    z3: z + tilt/2", "    z3: z + tilt")},
     rc=1, words="do not meet servo output", check=rows_kept("out/timeseries.csv", 1))
case("model_reference_with_own_elements", K, ["check", "s.yaml"],
     {"s.yaml": "model: m.yaml\nelements: []\n", "m.yaml": ACRO},
     where=("s.yaml", "elements:", "elements"), words="given together with 'model:'")
case("model_reference_with_own_dimension", K, ["simulate", "s.yaml", "-o", "out"],
     {"s.yaml": "model: m.yaml\ndimension: 3\n", "m.yaml": ACRO},
     where=("s.yaml", "dimension:", "dimension"), words="given together with 'model:'")
case("model_reference_redefines_parameter", K, ["simulate", "s.yaml", "-o", "out"],
     {"s.yaml": edit(example("acroboter_planar_paper_gains.yaml"), "model: acroboter_planar.yaml",
                     "model: acroboter_planar.yaml\nparameters: {m_SU: 7}"), "acroboter_planar.yaml": ACRO},
     where=("s.yaml", "parameters:", "parameters.m_SU"), words="defined already")
case("inline_model_scenario_keys", K, ["check", "s.yaml"],
     {"s.yaml": "model:\n  dimension: 2\n  elements: []\n  task: {}\n"},
     where=("s.yaml", "task:", "model.task"), words="unknown field")
case("duplicate_top_level_key", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": ACRO + "controller: {dt: 0.5}\n"},
     where=("m.yaml", "controller: {dt: 0.5}", "controller"), words="given twice.*first on line")
case("duplicate_element_key", K, ["check", "m.yaml"],
     {"m.yaml": TINY.replace("mass: 1}", "mass: 1, mass: 2}")},
     where=("m.yaml", "mass: 2", "elements[0].mass"), words="given twice")
case("duplicate_parameter", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", "  L34: 0.5\n  L34: 0.6 ")},
     where=("m.yaml", "  L34: 0.6", "parameters.L34"), words="given twice")
case("parameter_named_pi", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", "  pi: 3\n  L34: 0.5 ")},
     where=("m.yaml", "  pi: 3", "parameters.pi"), words="reserved")
case("parameter_named_sqrt", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", "  sqrt: 3\n  L34: 0.5 ")},
     where=("m.yaml", "  sqrt: 3", "parameters.sqrt"), words="reserved")
case("parameter_name_with_space", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", "  m SU: 3\n  L34: 0.5 ")},
     where=("m.yaml", "  m SU: 3", "parameters.m SU"), words="a parameter name is a letter")
case("parameter_named_like_output", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", "  tilt: 0.1\n  L34: 0.5 ")},
     where=("m.yaml", "  tilt: 0.1", "parameters.tilt"), words="names the servo output")
case("gains_configuration_unknown_word", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "configuration: initial ", "configuration: final ")},
     where=("m.yaml", "configuration: final", "controller.gains.configuration"), words="expected 'initial'")
case("gains_configuration_unknown_coordinate", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "configuration: initial ", "configuration: {q7: 0} ")},
     where=("m.yaml", "configuration: {q7", "controller.gains.configuration.q7"),
     words="not a coordinate")
case("gains_file_beside_k_p", K, ["inverse", "c.yaml", "-o", "out"],
     {"c.yaml": edit(CRANE, "  gains:  ", "  gains:\n    file: g.yaml\n  ")},
     where=("c.yaml", "    K_P:", "controller.gains.K_P"), words="not both")
case("gains_file_beside_p", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    configuration: initial ", "    file: nowhere.yaml\n    configuration: initial ")},
     where=("m.yaml", "    P: [0.25", "controller.gains.P"), words="not both")
case("gains_file_missing", K, ["inverse", "c.yaml", "-o", "out"],
     {"c.yaml": edit(edit(CRANE, "    K_P: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]\n", "    file: nowhere.yaml\n"),
                     "    K_D: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]\n", "")},
     where=("c.yaml", "file: nowhere", "controller.gains.file"), words="nowhere.yaml': cannot open file")
case("gains_file_bad_matrix", K, ["inverse", "c.yaml", "-o", "out"],
     {"c.yaml": edit(edit(CRANE, "    K_P: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]\n", "    file: g.yaml\n"),
                     "    K_D: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]\n", ""),
      "g.yaml": "K_P: [[1, 2], [3, 4]]\nK_D: [[0]]\n"},
     where=("g.yaml", 1, "K_P"), words="expected 4 rows of 4")
case("sweep_unknown_parameter", K, ["sweep", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "parameters: {m_SU: 0.2,", "parameters: {m_XX: 0.2,")},
     where=("m.yaml", "m_XX: 0.2", "sweep.parameters.m_XX"), words="not a parameter of the model")
case("sweep_error_of_100_percent", K, ["sweep", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "m_CC: 0.5, L34: 0.05}", "m_CC: 1.0, L34: 0.05}")},
     where=("m.yaml", "m_CC: 1.0", "sweep.parameters.m_CC"), words=r"in \[0, 1\)")
case("sweep_delay_2", K, ["sweep", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "delay_samples: [0, 1]", "delay_samples: [0, 2]")},
     where=("m.yaml", "delay_samples: [0, 2]", "sweep.delay_samples[1]"), words="[0, 1]")
case("sweep_runs_zero_on_the_command_line", K, ["sweep", "m.yaml", "--runs", "0", "-o", "out"],
     {"m.yaml": ACRO}, field="--runs", words="Value 0 not in range")
case("design_unknown_key", K, ["design-gains", "m.yaml"],
     {"m.yaml": edit(ACRO, "  spectral_radius: 0.99 ", "  noise: {seed: 3}\n  spectral_radius: 0.99 ")},
     where=("m.yaml", "seed: 3", "design.noise.seed"), words="unknown field")
case("design_start_missing", K, ["design-gains", "m.yaml", "--start", "nowhere.yaml"],
     {"m.yaml": ACRO}, words="nowhere.yaml: cannot open file")
case("design_start_bad_matrix", K, ["design-gains", "m.yaml", "--start", "g.yaml"],
     {"m.yaml": ACRO, "g.yaml": "K_P: [[1, 2], [3, 4]]\nK_D: [[0]]\n"},
     where=("g.yaml", 1, "K_P"), words="expected 7 rows of 7")
case("reference_negative_mass", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "m_su: m_SU, m_cc: m_CC}", "m_su: -1, m_cc: m_CC}")},
     where=("m.yaml", "m_su: -1", "reference.closed_form.m_su"), words="must be positive")
case("initial_position_1e300", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "positions: {x1: 0,", "positions: {x1: 1e300,")},
     where=("m.yaml", "x1: 1e300", "initial.positions.x1"), words="beyond the range")
case("initial_position_1e9", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "positions: {x1: 0,", "positions: {x1: 1e9,")},
     where=("m.yaml", "x1: 1e9", "initial.positions.x1"), words="beyond 1e6")
case("initial_offset_1e300", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "initial_offset: {x3: 0.01,", "initial_offset: {x3: 1e300,")},
     where=("m.yaml", "x3: 1e300", "plant.initial_offset.x3"), words="beyond the range")
case("anchor_far_away", K, ["check", "m.yaml"],
     {"m.yaml": TINY + "  - {kind: anchor, name: O, position: [1e8, 0]}\n"},
     where=("m.yaml", "kind: anchor", "elements[1].position"), words="beyond 1e6")
case("dt_longer_than_run", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  dt: 0.01 ", "  dt: 20 ")},
     where=("m.yaml", "  dt: 20", "controller.dt"), words="longer than the run")
case("closed_form_step_longer_than_span", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "step: 0.01}", "step: 10}")},
     where=("f.yaml", "step: 10", "closed_form.time.step"), words="longer than the time span")
case("second_yaml_document", K, ["check", "m.yaml"], {"m.yaml": ACRO + "---\nname: other\n"},
     where=("m.yaml", "name: other", None), words="a second YAML document")
case("unknown_key_beside_model_reference", K, ["simulate", "s.yaml", "-o", "out"],
     {"s.yaml": edit(example("acroboter_planar_paper_gains.yaml"), "controller:", "gainz: 1\ncontroller:"),
      "acroboter_planar.yaml": ACRO},
     where=("s.yaml", "gainz:", "gainz"), words="unknown field")
case("huge_number_not_echoed", K, ["check", "m.yaml"],
     {"m.yaml": edit(ACRO, "  L34: 0.5 ", "  L34: " + "9" * 10_000_000 + " ")},
     where=("m.yaml", "  L34: 99", "parameters.L34"), words="characters\\)", max_stderr=600)

# ---------------------------------------------------------------- unclear messages
K = "unclear: exit codes, files, lines"
case("cli_unknown_subcommand", K, ["frobnicate"], words="subcommand is required")
case("cli_missing_argument", K, ["inverse"], words="SCENARIO is required")
case("cli_unknown_option", K, ["simulate", "m.yaml", "--bogus", "1"], {"m.yaml": ACRO}, words="--bogus")
case("cli_not_a_number", K, ["inverse", "m.yaml", "--dt", "abc"], {"m.yaml": ACRO}, words="abc")
case("cli_max_rows_negative", K, ["--max-rows", "-3", "check", "m.yaml"], {"m.yaml": ACRO},
     words="max-rows")
case("cli_help", K, ["--help"], rc=0, words="Subcommands")
case("initialisation_fails_located", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(edit(ACRO, "    tilt: 0\n", "    tilt: 5\n"), "    x4: x + L34/2", "")},
     where=("m.yaml", "task:", "task"), words="consistent initialisation did not converge")
case("controlled_one_too_many", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    x4: x + L34/2", "    x4: x + L34/2\n    x2: x")},
     where=("m.yaml", "  controlled:", "task.controlled"),
     words="as many controlled coordinates as inputs \\(4\\) plus the geometric constraints they fix "
           "on their own \\(1\\): 5, got 6")
case("controlled_map_breaks_a_constraint", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    tilt: 0\n", "    tilt: 0.1\n")},
     where=("m.yaml", "  controlled:", "task.controlled"),
     words="do not satisfy geometric constraint 'L34' at t = 0.0+ s, which they fix on their own")


# Baumgarte gains of 1e12 1/s make the plant stiff: the adaptive integrator spends its step budget
# on the first period
def stiff(text):
    text = edit(text, "  integrator: rk4", "  integrator: dopri45")
    return edit(edit(text, "  alpha: 10 ", "  alpha: 1e12 "), "  beta: 10\n", "  beta: 1e12\n")


case("stability_plant_fails_located", K, ["stability", "m.yaml"],
     {"m.yaml": stiff(ACRO)},
     where=("m.yaml", "plant:", "plant"),
     words="the plant's integration failed \\(step_size_too_small\\)")
case("simulate_plant_fails_keeps_rows", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": stiff(SHORT)},
     rc=1, words="plant integration failed \\(step_size_too_small\\) at t = 0 s",
     check=rows_kept("out/timeseries.csv", 0))
case("plant_tolerance_below_round_off", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  integrator: rk4", "  integrator: dopri45\n  rtol: 1e-300")},
     where=("m.yaml", "  rtol: 1e-300", "plant.rtol"), words="must be finite and >= 1e-14")
case("massless_point_located", K, ["check", "m.yaml"],
     {"m.yaml": TINY + "  - {kind: point, name: B, coordinates: [u, w]}\n"},
     where=("m.yaml", "name: B", "elements[1]"), words="'u' and 'w'.*carries no inertia")
case("massless_point_on_rod", K, ["check", "m.yaml"],
     {"m.yaml": "dimension: 3\nelements:\n  - {kind: point, name: A, coordinates: [x, y, z], mass: 1}\n"
      "  - {kind: point, name: B, coordinates: [u, v, w]}\n"
      "  - {kind: distance, name: rod, points: [A, B], length: 1}\n"
      "initial: {positions: {w: -1}}\n"},
     where=("m.yaml", "name: B", "elements[1]"), words="'u' and 'v'.*carries no inertia")
case("dependent_constraints_named", K, ["check", "m.yaml"],
     {"m.yaml": TINY + "  - {kind: anchor, name: O, position: [0, 0]}\n"
      "  - {kind: distance, name: rod_a, points: [O, A], length: 1}\n"
      "  - {kind: distance, name: rod_b, points: [O, A], length: 1}\n"
      "initial: {positions: {z: -1}}\n"},
     where=("m.yaml", "name: rod_b", "elements[3]"), words="'rod_a' and 'rod_b' are dependent")
case("negative_noise_located", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  alpha: 10 ", "  measurement_noise: {position: -1, velocity: 0}\n  alpha: 10 ")},
     where=("m.yaml", "position: -1", "plant.measurement_noise.position"), words="not negative")
case("bad_delay_located", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  alpha: 10 ", "  delay_samples: 2\n  alpha: 10 ")},
     where=("m.yaml", "delay_samples: 2", "plant.delay_samples"), words="must be 0 or 1")
case("t_end_before_t_start_located", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  t_start: 0\n  t_end: 12", "  t_start: 5\n  t_end: 3")},
     where=("m.yaml", "  t_end: 3", "run.t_end"), words="must be after t_start")
case("missing_model_reference_located", K, ["simulate", "s.yaml", "-o", "out"],
     {"s.yaml": "name: s\nmodel: nowhere.yaml\n"},
     where=("s.yaml", "model: nowhere", "model"), words="nowhere.yaml': cannot open file \\(No such file")
case("missing_plant_model_located", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  integrator: rk4", "  model: nowhere.yaml\n  integrator: rk4")},
     where=("m.yaml", "  model: nowhere", "plant.model"), words="cannot open file")
case("plant_model_other_coordinates", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  integrator: rk4", "  model: t.yaml\n  integrator: rk4"), "t.yaml": TINY},
     where=("m.yaml", "  model: t.yaml", "plant.model"), words="has no coordinate 'x1' of the controller's model")
case("missing_file_named", K, ["check", "nowhere.yaml"], where=("nowhere.yaml", None, None),
     words="cannot open file \\(No such file or directory\\)")
case("directory_as_model", K, ["check", "d"], setup=lambda w: os.mkdir(os.path.join(w, "d")),
     where=("d", None, None), words="is a directory")
case("deep_yaml_located", K, ["check", "m.yaml"],
     {"m.yaml": "dimension: 2\nelements:\n  - " + "{a: " * 70 + "1" + "}" * 70 + "\n"},
     where=("m.yaml", 3, None), words="nested deeper than 64 levels")
case("closed_form_h_cc_zero", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "    h_cc: 0.35", "    h_cc: 0")}, rc=1,
     words="impossible geometry at t = 0 s: the cable connector is not above the swinging unit",
     check=lambda w, o: None if "slack" not in o else "reported as a slack cable")
case("closed_form_above_ceiling", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "    z: -1.5", "    z: 0.2")}, rc=1,
     words="single pendulum: an impossible geometry.*not below the ceiling \\(z = 0.2")
case("closed_form_connector_above_ceiling", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "    z: -1.5", "    z: -0.2")}, rc=1,
     words="double pendulum: an impossible geometry.*connector is not below the ceiling")
case("closed_form_slack_kept", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "    z: -1.5", "    z: {kind: polynomial, coefficients: [-1.5, 0, 0, -4]}")},
     rc=1, words="a cable would go slack at t = 0.41", check=rows_kept("out/closed_form.csv", 40))

# ---------------------------------------------------------------- file types: CSV, trajectory
K = "malformed: CSV inputs"
for tag, row, words in [("inf", "0.01,inf,53.955,27.42,27.42", "'inf'"),
                        ("nan", "0.01,0,nan,27.42,27.42", "'nan'"),
                        ("overflow", "0.01,0,1e400,27.42,27.42", "'1e400'"),
                        ("text", "0.01,0,53.955,abc,27.42", "'abc'"),
                        ("hex", "0.01,0,53.955,27.42,0x1p4", None)]:
    if words is None:
        continue
    case(f"csv_{tag}", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
         {"m.yaml": ACRO, "u.csv": "t,F_L,F1,F2,F3\n0,0,53.955,27.42,27.42\n" + row + "\n"},
         where=("u.csv", 3, None), words="not a finite number: " + words)
case("csv_time_not_increasing", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK + "0.01,0,53.955,27.42,27.42\n"},
     where=("u.csv", 4, "t"), words="increase strictly")
case("csv_missing_column", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": "t,F_L,F1,F2\n0,0,1,1\n1,0,1,1\n"},
     where=("u.csv", 1, "F3"), words="missing input column")
case("csv_column_twice", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": "t,F_L,F1,F2,F3,F1\n0,0,1,1,1,1\n1,0,1,1,1,1\n"},
     where=("u.csv", 1, "F1"), words="appears twice")
case("csv_short_row", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK + "0.02,0,1\n"}, where=("u.csv", 4, None),
     words="expected 5 fields, got 3")
case("csv_empty", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": ""}, where=("u.csv", None, None), words="empty file")
case("csv_header_only", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": "t,F_L,F1,F2,F3\n"}, where=("u.csv", 1, None), words="at least two rows")
case("csv_huge_field_not_echoed", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK + "0.02,0,53.955,27.42," + "7" * 5_000_000 + "x\n"},
     where=("u.csv", 4, "F3"), words="characters\\)", max_stderr=600)
case("csv_binary", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": b"t,F_L\x00,F1\n"}, where=("u.csv", 1, None), words="not a text file")
case("csv_slack_keeps_rows", K, ["simulate-open", "m.yaml", "--inputs", "u.csv", "-o", "out"],
     {"m.yaml": ACRO, "u.csv": INPUTS_OK + "0.02,0,53.955,-1,27.42\n0.03,0,53.955,27.42,27.42\n"},
     rc=1, words="cable 'F2' is given tension -1", check=rows_kept("out/timeseries.csv", 3))

K = "malformed: trajectories"
case("trajectory_unknown_kind", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    h_cc: 0.5 ", "    h_cc: {kind: spline}\n")},
     where=("m.yaml", "kind: spline", "task.outputs.h_cc.kind"), words="unknown trajectory kind 'spline'")
case("trajectory_as_list", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "    h_cc: 0.5 ", "    h_cc: [0.5, 1]\n")},
     where=("m.yaml", "h_cc: [0.5", "task.outputs.h_cc"), words="expected a number or a mapping")
case("trajectory_end_before_start", K, ["inverse", "c.yaml", "-o", "out"],
     {"c.yaml": edit(CRANE, "t0: 0.5, t1: 4.5,", "t0: 4.5, t1: 0.5,")},
     where=("c.yaml", "t0: 4.5", "task.outputs.x_load.t1"), words="end time must be after")
case("trajectory_moves_overlap", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "    x: {kind: rest_to_rest, shape: sixth_degree, t0: 0.5, t1: 3.5, from: 0.0, to: 0.4,\n        crosses: [[0, 0], [0.5, 0.5], [1, 1]]}",
                     "    x: {kind: moves, from: 0, moves: [[0.5, 2, 0.1], [1.5, 3, 0.2]]}")},
     where=("f.yaml", "kind: moves", "closed_form.path.x.moves[1]"), words="must not overlap")
case("trajectory_unknown_shape", K, ["closed-form", "f.yaml", "-o", "out"],
     {"f.yaml": edit(FIG3, "shape: sixth_degree,", "shape: c9,")},
     where=("f.yaml", "shape: c9", "closed_form.path.x.shape"), words="unknown shape 'c9'")
case("trajectory_missing_field", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "amplitude: 0.25, ", "")},
     where=("m.yaml", "kind: atan_step", "task.outputs.x.amplitude"), words="missing required field")

K = "malformed: model and scenario files"
FUZZ = os.path.join(HERE, "..", "data", "fuzz")
with open(os.path.join(FUZZ, "yaml_endless_documents.yaml"), "rb") as f:
    ENDLESS = f.read()  # found by fuzz_model: yaml-cpp's LoadAll never returned on it
case("fuzz_endless_documents_model", K, ["check", "m.yaml"], {"m.yaml": ENDLESS},
     where=("m.yaml", 1, None), words="expected a mapping")
case("fuzz_endless_documents_scenario", K, ["simulate", "m.yaml", "-o", "out"], {"m.yaml": ENDLESS},
     where=("m.yaml", 1, None), words="expected a mapping")
case("nul_byte_in_model", K, ["check", "m.yaml"], {"m.yaml": b"dimension: 2\nelements: []\x00\n"},
     where=("m.yaml", 2, None), words="not a text file")
case("empty_model", K, ["check", "m.yaml"], {"m.yaml": ""}, where=("m.yaml", None, None),
     words="expected a mapping")
case("scalar_model", K, ["check", "m.yaml"], {"m.yaml": "42\n"}, where=("m.yaml", 1, None),
     words="expected a mapping")
case("garbage_model", K, ["check", "m.yaml"], {"m.yaml": b"\xff\xfe{[}]: :\n\t- - ::\n"},
     where=("m.yaml", "*", None), words="malformed YAML|expected a mapping")
case("elements_not_a_list", K, ["check", "m.yaml"], {"m.yaml": "dimension: 2\nelements: 3\n"},
     where=("m.yaml", 2, "elements"), words="expected a list of elements")
case("key_is_a_list", K, ["check", "m.yaml"], {"m.yaml": "dimension: 2\n? [a, b]\n: 1\nelements: []\n"},
     where=("m.yaml", 2, None), words="a key must be a plain name")
case("substeps_not_whole", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  substeps: 10 ", "  substeps: 2.5 ")},
     where=("m.yaml", "substeps: 2.5", "plant.substeps"), words="whole number")
case("newton_iterations_zero", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "max_iterations: 20,", "max_iterations: 0,")},
     where=("m.yaml", "max_iterations: 0", "controller.newton.max_iterations"), words="must be in \\[1, 1000\\]")
case("newton_contraction_out_of_range", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "tolerance: 1.0e-10}", "tolerance: 1.0e-10, reuse_contraction: 1.5}")},
     where=("m.yaml", "reuse_contraction: 1.5", "controller.newton.reuse_contraction"), words="in \\(0, 1\\)")
case("newton_refresh_spread_two_steps", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "tolerance: 1.0e-10}", "tolerance: 1.0e-10, refresh_spread: 2}")},
     where=("m.yaml", "refresh_spread: 2", "controller.newton.refresh_spread"),
     words="must be 0 \\(a refresh at once\\) or from 3 to 16 steps")
case("newton_refresh_spread_too_many", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "tolerance: 1.0e-10}", "tolerance: 1.0e-10, refresh_spread: 17}")},
     where=("m.yaml", "refresh_spread: 17", "controller.newton.refresh_spread"), words="must be in \\[0, 16\\]")
case("newton_tolerance_negative", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "tolerance: 1.0e-10}", "tolerance: -1}")},
     where=("m.yaml", "tolerance: -1", "controller.newton.tolerance"), words="must be positive")
case("noise_seed_negative", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  alpha: 10 ", "  measurement_noise: {position: 0.001, seed: -4}\n  alpha: 10 ")},
     where=("m.yaml", "seed: -4", "plant.measurement_noise.seed"), words="must be in \\[0, 2147483647\\]")
case("rigid_body_3d_coplanar_points", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "      - [0, 0, -d]\n", "      - [0.1, 0.1, 0]\n")},
     where=("m.yaml", "      - [R, 0, 0]", "elements[13].positions"), words="coplanar")
case("rigid_body_3d_impossible_inertia", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "inertia: [0.129, 0.129, 0.225]", "inertia: [0.1, 0.1, 0.3]")},
     where=("m.yaml", "inertia: [0.1, 0.1, 0.3]", "elements[13].inertia"), words="triangle inequality")
case("rigid_body_3d_asymmetric_inertia", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "inertia: [0.129, 0.129, 0.225]", "inertia: [[0.129, 0.01, 0], [0, 0.129, 0], [0, 0, 0.225]]")},
     where=("m.yaml", "inertia: [[0.129", "elements[13].inertia"), words="symmetric")
case("rigid_body_3d_three_positions", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "      - [0, 0, -d]\n", "")},
     where=("m.yaml", "      - [R, 0, 0]", "elements[13].positions"), words="list of 4 rows of 3")
case("rigid_body_3d_in_a_planar_model", K, ["check", "m.yaml"],
     {"m.yaml": "dimension: 2\nelements:\n  - {kind: rigid_body_3d, name: B, points: [a, b, c, d], positions: [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], mass: 1, cg: [0,0,0], inertia: [1,1,1]}\n"},
     where=("m.yaml", 3, "elements[0].kind"), words="needs a spatial")
case("body_vector_four_components", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "name: n, body: SU, direction: [0, 0, 1]", "name: n, body: SU, direction: [0, 0, 1, 4]")},
     where=("m.yaml", "direction: [0, 0, 1, 4]", "elements[15].direction"), words="expected 2 numbers .* or 3 .*, got 4")
case("body_force_unknown_body", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "name: F_xi, body: SU,", "name: F_xi, body: SV,")},
     where=("m.yaml", "name: F_xi, body: SV", "elements[20].body"), words="unknown spatial rigid body 'SV'")
case("joint_torque_axis_zero", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "name: tau1, link: [A, J], axis: [0, 0, 1]", "name: tau1, link: [A, J], axis: [0, 0, 0]")},
     where=("m.yaml", "name: tau1", "elements[4].axis"), words="axis must not be zero")
case("plane_point_parallel_directions", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL, "directions: [[1, 0, 0], [0, 1, 0]]}", "directions: [[1, 0, 0], [2, 0, 0]]}")},
     where=("m.yaml", "directions: [[1, 0, 0], [2, 0, 0]]", "elements[1].directions"), words="parallel")
case("variant_leaves_out_unknown_element", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL6, "without: [F_xi, F_eta]", "without: [F_xi, F_zz]"),
      "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "without: [F_xi, F_zz]", "model.without"), words="no element named 'F_zz'")
case("variant_output_unknown_point", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL6, "    yaw: e1.y ", "    yaw: e9.y "),
      "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "    yaw: e9.y", "model.outputs.yaw"), words="e9")
case("variant_key_unknown", K, ["check", "m.yaml"],
     {"m.yaml": edit(SPATIAL6, "  without: [F_xi, F_eta]", "  withot: [F_xi, F_eta]"),
      "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "withot", "model.withot"), words="unknown")
case("gains_scalar_not_none", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(SPATIAL6, "  gains: lqr ", "  gains: off "), "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "gains: off", "controller.gains"), words="expected 'none'")
case("input_limit_unknown_input", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(RECT3, "input_limits: {F_xi: 2,", "input_limits: {F_xx: 2,"),
      "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "input_limits: {F_xx", "run.input_limits.F_xx"), words="not an input")
case("input_limit_negative", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(RECT3, "input_limits: {F_xi: 2,", "input_limits: {F_xi: -2,"),
      "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "input_limits: {F_xi: -2", "run.input_limits.F_xi"), words="must be positive")
case("climber_closed_form_bad_component", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(RECT3, "component: y,", "component: z,"), "acroboter_spatial.yaml": SPATIAL},
     where=("m.yaml", "component: z", "task.outputs.yE.component"), words="must be x or y")
case("gains_wrong_shape", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "      - [0, 0, 0, 0, 0, 0, 10]\n", "")},
     where=("m.yaml", "      - [120, -30", "controller.gains.K_tilde"), words="expected 4 rows of 7")
case("formulation_unknown", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  formulation: partitioned ", "  formulation: magic ")},
     where=("m.yaml", "formulation: magic", "controller.formulation"), words="must be partitioned or full")
case("discretisation_unknown", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  formulation: partitioned ", "  formulation: partitioned\n  discretisation: bdf4\n ")},
     where=("m.yaml", "discretisation: bdf4", "controller.discretisation"), words="must be backward_euler, bdf2 or bdf3")
case("servo_constraints_on_partitioned", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  formulation: partitioned ", "  formulation: partitioned\n  servo_constraints: minimal_extension\n ")},
     where=("m.yaml", "servo_constraints: minimal_extension", "controller.servo_constraints"), words="applies to formulation: full")
case("stability_unknown_output", K, ["stability", "m.yaml"],
     {"m.yaml": edit(ACRO, "  outputs: {x: 0, z: -1.5,", "  outputs: {w: 0, z: -1.5,")},
     where=("m.yaml", "outputs: {w: 0", "stability.outputs.w"), words="not a servo output")
case("equilibrium_of_directory", K, ["equilibrium", "d"], setup=lambda w: os.mkdir(os.path.join(w, "d")),
     where=("d", None, None), words="is a directory")
case("unknown_element_kind_long", K, ["check", "m.yaml"],
     {"m.yaml": TINY + "  - {kind: " + "s" * 100000 + "}\n"},
     where=("m.yaml", "kind: sss", "elements[1].kind"), words="characters\\)", max_stderr=800)

# the robust controller's keys, the MuJoCo plant and the corners of a sweep
ROBUST = example("acroboter_planar_robust.yaml")
MUJOCO = example("acroboter_planar_mujoco.yaml")
MUJOCO_XML = example("mujoco/acroboter_planar.xml")


# the MuJoCo cases where the build has the adapter (CMake says so; by hand: set
# UNDERACT_HOSTILE_MUJOCO=0 for a build without libmujoco-dev)
HAVE_MUJOCO = os.environ.get("UNDERACT_HOSTILE_MUJOCO", "1") == "1"


def mujoco_case(*a, **k):
    if HAVE_MUJOCO:
        case(*a, **k)


def mujoco_edited(old, new, xml=MUJOCO_XML):
    """The MuJoCo scenario with one edit, beside its MuJoCo model."""
    return {"m.yaml": edit(MUJOCO, old, new), "mujoco/acroboter_planar.xml": xml}


case("integral_limit_negative", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "  integral_limit: 0.05 ", "  integral_limit: -0.05 ")},
     where=("m.yaml", "  integral_limit: -0.05", "controller.integral_limit"),
     words="must be a positive bound")
case("integral_limit_unknown_output", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "  integral_limit: 0.05 ", "  integral_limit: {zz: 0.05} ")},
     where=("m.yaml", "  integral_limit: {zz", "controller.integral_limit.zz"),
     words="not a servo output")
case("integral_time_nan", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "    integral_time: 1.0 ", "    integral_time: .nan ")},
     where=("m.yaml", "    integral_time: .nan", "design.lqr.integral_time"))
case("path_spacing_negative", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "    integral_time: 1.0 ", "    path_spacing: -0.01\n    integral_time: 1.0 ")},
     where=("m.yaml", "    path_spacing: -0.01", "design.lqr.path_spacing"), words="must be in .0, 1000. s")
case("along_path_not_a_boolean", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "    integral_time: 1.0 ", "    along_path: sometimes\n    integral_time: 1.0 ")},
     where=("m.yaml", "    along_path: sometimes", "design.lqr.along_path"))
case("output_tolerance_zero", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "\ndesign:", "\ndesign:\n  output_tolerance: 0  #")},
     where=("m.yaml", "  output_tolerance: 0", "design.output_tolerance"), words="must be positive")
case("integral_gain_wrong_shape_in_file", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(edit(ROBUST, "  gains: lqr ", "  gains: {file: g.yaml}\n  #"),
                     "  integral_limit: 0.05 ", "  #"),
      "g.yaml": "A: " + str([[0.0] * 7] * 4) + "\nB: " + str([[0.0] * 7] * 4) +
                "\nK_I: [[1, 2], [3, 4]]\n"},
     where=("g.yaml", "K_I:", "K_I"), words="expected 4 rows of 4")
case("sweep_corners_with_runs", K, ["sweep", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "  runs: 500\n", "  runs: 500\n  corners: true\n")},
     where=("m.yaml", "  runs: 500", "sweep.runs"), words="leave runs out")
mujoco_case("mujoco_site_missing", K, ["simulate", "m.yaml", "-o", "out"],
     mujoco_edited("P4: P4}", "P4: P9}"),
     where=("m.yaml", "    points: {CU", "plant.mujoco.points.P4"), words="no site 'P9'")
mujoco_case("mujoco_actuator_missing", K, ["simulate", "m.yaml", "-o", "out"],
     mujoco_edited("F3: F3}", "F3: F9}"),
     where=("m.yaml", "    inputs: {F_L", "plant.mujoco.inputs.F3"), words="no actuator 'F9'")
mujoco_case("mujoco_input_unmapped", K, ["simulate", "m.yaml", "-o", "out"],
     mujoco_edited(", F3: F3}", "}"),
     where=("m.yaml", "    inputs: {F_L", "plant.mujoco.inputs"), words="input 'F3' has no MuJoCo actuator")
mujoco_case("mujoco_xml_missing", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": MUJOCO},
     where=("m.yaml", "    file: mujoco/", "plant.mujoco.file"), words="cannot open file")
mujoco_case("mujoco_xml_malformed", K, ["simulate", "m.yaml", "-o", "out"],
     mujoco_edited("P4: P4}", "P4: P4}", xml="<mujoco><worldbody><body></mujoco>"),
     where=("m.yaml", "    file: mujoco/", "plant.mujoco.file"), words="could not read")
mujoco_case("mujoco_geometry_differs", K, ["simulate", "m.yaml", "-o", "out"],
     mujoco_edited("P4: P4}", "P4: P4}",
                   xml=edit(MUJOCO_XML, '<site name="P4" pos="0.25 0 0"/>',
                            '<site name="P4" pos="0.3 0 0"/>')),
     where=("m.yaml", "    points: {CU", "plant.mujoco.points"), words="geometry is not the model's")
case("sweep_vary_unknown_parameter", K, ["sweep", "m.yaml", "-o", "out", "--vary", "m_XX=0.2"],
     {"m.yaml": ROBUST}, field="--vary", words="'m_XX' is not a parameter of the model")
case("sweep_vary_out_of_range", K, ["sweep", "m.yaml", "-o", "out", "--vary", "m_SU=1.5"],
     {"m.yaml": ROBUST}, field="--vary", words="must be a number in \\[0, 1\\)")
case("sweep_vary_malformed", K, ["sweep", "m.yaml", "-o", "out", "--vary", "m_SU"],
     {"m.yaml": ROBUST}, field="--vary", words="expected NAME=W")
mujoco_case("mujoco_xml_is_dev_zero", K, ["simulate", "m.yaml", "-o", "out"],
            {"m.yaml": edit(MUJOCO, "file: mujoco/acroboter_planar.xml", "file: /dev/zero")},
            where=("m.yaml", "    file: /dev/zero", "plant.mujoco.file"), words="not a regular file")
# the robust LQR's family (design.family) and a bound no gain meets on every plant
FAMILY = "    parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}\n"
case("family_unknown_parameter", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, FAMILY, "    parameters: {m_XX: 0.2}\n")},
     where=("m.yaml", "    parameters: {m_XX", "design.family.parameters.m_XX"))
case("family_relative_error_too_large", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, FAMILY, "    parameters: {m_SU: 1.5}\n")},
     where=("m.yaml", "    parameters: {m_SU: 1.5", "design.family.parameters.m_SU"),
     words="must be in \\[0, 1\\)")
case("family_delay_two", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "    delay_samples: [0, 1] ", "    delay_samples: [0, 2] ")},
     where=("m.yaml", "    delay_samples: [0, 2]", "design.family.delay_samples[1]"))
case("family_not_a_map", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(edit(edit(ROBUST, FAMILY, ""), "  family: ", "  family: 3 "),
                     "    delay_samples: [0, 1] ", "  # ")},
     where=("m.yaml", "  family: 3", "design.family"))
case("family_without_parameters", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, FAMILY, "    parameters: {}\n")},
     where=("m.yaml", "    parameters: {}", "design.family.parameters"),
     words="names at least one parameter")
case("family_unknown_key", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "    delay_samples: [0, 1] ", "    delays: [0, 1] ")},
     where=("m.yaml", "    delays: [0, 1]", "design.family.delays"))
case("family_bound_unreachable", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ROBUST, "  spectral_radius: 0.99 ", "  spectral_radius: 0.9 ")},
     where=("m.yaml", "  robust: true", "design.robust"), words="no feedback found")
# the inputs' bounds (limits:) and the feasibility check
FAST = example("acroboter_planar_fast.yaml")
case("limits_unknown_input", K, ["feasibility", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, "  F_L: 20 ", "  F_X: 20 ")},
     where=("m.yaml", "  F_X: 20", "limits.F_X"), words="not an input of the model")
case("limits_reversed", K, ["feasibility", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, "  F_L: 20 ", "  F_L: [20, -20] ")},
     where=("m.yaml", "  F_L: [20, -20]", "limits.F_L"), words="lower bound must be below")
case("limits_nan", K, ["feasibility", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, "  F_L: 20 ", "  F_L: [.nan, 20] ")},
     where=("m.yaml", "  F_L: [.nan", "limits.F_L[0]"))
case("limits_twice", K, ["feasibility", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, "  divergence_limit: 0.5 ", "  input_limits: {F_L: 30}\n  divergence_limit: 0.5 ")},
     where=("m.yaml", "  F_L: 20", "limits.F_L"), words="bounded twice")
case("limits_cables_without_cables", K, ["feasibility", "m.yaml", "-o", "out"],
     {"m.yaml": example("overhead_crane.yaml") + "limits:\n  cables: {min: 5}\n"},
     where=("m.yaml", "  cables: {min: 5}", "limits.cables"), words="has no cable")
case("feasibility_speed_zero", K, ["feasibility", "m.yaml", "-o", "out", "--speed", "0"],
     {"m.yaml": FAST}, field="--speed")
case("feasibility_without_limits", K, ["feasibility", "m.yaml", "-o", "out"],
     {"m.yaml": example("acroboter_planar.yaml")}, where=("m.yaml", "name: acroboter_planar", "limits"),
     words="bounds no input", check=absent("out"))
# the governed path (controller.governor)
GOVERNED = "  governor: true "
case("governor_without_limits", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(example("acroboter_planar.yaml"), "  formulation: partitioned ",
                     "  governor: true\n  formulation: partitioned ")},
     where=("m.yaml", "  governor: true", "controller.governor"), words="bounds no input")
case("governor_bandwidth_negative", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, GOVERNED, "  governor: {bandwidth: -1} ")},
     where=("m.yaml", "  governor: {bandwidth: -1}", "controller.governor.bandwidth"),
     words="positive")
case("governor_min_rate_zero", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, GOVERNED, "  governor: {min_rate: 0} ")},
     where=("m.yaml", "  governor: {min_rate: 0}", "controller.governor.min_rate"),
     words="[1/64, 1]")
case("governor_unknown_key", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, GOVERNED, "  governor: {rate: 2} ")},
     where=("m.yaml", "  governor: {rate: 2}", "controller.governor.rate"))
case("governor_path_out_of_reach", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, GOVERNED, "  governor: {min_rate: 0.9} ")},
     where=("m.yaml", "  governor: {min_rate: 0.9}", "controller.governor.min_rate"),
     words="cannot be followed within the limits", check=absent("out"))
case("governor_table_beyond_its_limit", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(edit(FAST, GOVERNED, "  governor: {min_rate: 0.02} "),
                     "  dt: 0.01 ", "  dt: 0.0001 ")},
     where=("m.yaml", "  governor: {min_rate: 0.02}", "controller.governor.min_rate"),
     words="feedforward steps, more than")
case("governor_with_reference", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": FAST + "reference:\n  closed_form: {climber: x1, x: x, z: z, h_cc: h_cc, m_su: m_SU, m_cc: m_CC}\n"},
     where=("m.yaml", "  governor: true", "controller.governor"), words="closed-form reference")
# a governed path in a scenario without run: (every run setting at its default) loads and runs
# (a crash found by the scenario fuzzer: the governor looked up run.error_estimate in a map that
# is not there)
FAST_NO_RUN = FAST[:FAST.index("run:\n")] + FAST[FAST.index("limits:", FAST.index("run:\n")):]
case("governor_without_run_section", K, ["simulate", "m.yaml", "-o", "out", "--t-end", "0.3"],
     {"m.yaml": FAST_NO_RUN}, rc=0, check=rows_kept("out/timeseries.csv", 30))
case("saturate_without_limits", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(example("acroboter_planar.yaml"), "  formulation: partitioned ",
                     "  saturate: true\n  formulation: partitioned ")},
     where=("m.yaml", "  saturate: true", "controller.saturate"), words="bounds none")

K = "malformed: force elements, joints and the projected servo constraints"
CHAIN = example("mass_spring_chain.yaml")
TOWER = example("tower_crane.yaml")
case("spring_negative_stiffness", K, ["check", "m.yaml"],
     {"m.yaml": edit(CHAIN, "points: [M1, M2], stiffness: k,", "points: [M1, M2], stiffness: -k,")},
     where=("m.yaml", "name: k12", "elements[3].stiffness"), words="must not be negative")
case("spring_rest_length_missing", K, ["check", "m.yaml"],
     {"m.yaml": edit(CHAIN, "points: [M1, M2], stiffness: k, rest_length: L0}", "points: [M1, M2], stiffness: k}")},
     where=("m.yaml", "name: k12", "elements[3].rest_length"), words="missing required field")
case("friction_without_speed", K, ["check", "m.yaml"],
     {"m.yaml": edit(CHAIN, "  - {kind: force, name: F, coordinate: x1}",
                     "  - {kind: friction, name: f, coordinate: x1, coulomb: 0.5}\n  - {kind: force, name: F, coordinate: x1}")},
     where=("m.yaml", "name: f,", "elements[5].speed"), words="regularisation speed must be positive")
case("elastic_cable_on_a_coordinate_not_a_drum", K, ["check", "m.yaml"],
     {"m.yaml": edit(CHAIN, "  - {kind: force, name: F, coordinate: x1}",
                     "  - {kind: elastic_cable, name: c, points: [M1, M3], stiffness: 10, drum: x2, radius: 0.1}\n  - {kind: force, name: F, coordinate: x1}")},
     where=("m.yaml", "name: c,", "elements[5].drum"), words="is not a drum")
case("jib_vector_unknown", K, ["check", "m.yaml"],
     {"m.yaml": edit(TOWER, "vectors: [[0, 0, 1], u, w]", "vectors: [[0, 0, 1], u, v]")},
     where=("m.yaml", "vectors: [[0, 0, 1], u, v]", "elements[3].vectors[2]"), words="unknown vector 'v'")
case("jib_vectors_coplanar", K, ["check", "m.yaml"],
     {"m.yaml": edit(TOWER, "directions: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]", "directions: [[0, 0, 1], [1, 0, 0], [1, 0, 1]]")},
     where=("m.yaml", "directions: [[0, 0, 1], [1, 0, 0], [1, 0, 1]]", "elements[3].directions"), words="do not span space")
case("rail_on_a_planar_line_field", K, ["check", "m.yaml"],
     {"m.yaml": edit(TOWER, "point: T, body: jib, origin: [0, 0, 0], direction: [1, 0, 0]}", "point: T, line: [O, L]}")},
     where=("m.yaml", "name: rail", "elements[5].line"), words="takes 'origin' and 'direction'")
case("prescribed_unknown_coordinate", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(TOWER, "  servo_constraints: projected ",
                     "  servo_constraints: full_extension\n  prescribed: [ux, uy, uz, wx, wy, nope, xT, yT, zT, theta, xL] ")},
     where=("m.yaml", "  prescribed: [ux", "controller.prescribed[5]"), words="not a coordinate of the model: 'nope'")
case("prescribed_with_projected", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(TOWER, "  servo_constraints: projected ", "  prescribed: [xL, yL, zL]\n  servo_constraints: projected ")},
     where=("m.yaml", "  prescribed: [xL, yL, zL]", "controller.prescribed"), words="minimal or full extension's")
case("prescribed_wrong_count", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(TOWER, "  servo_constraints: projected ", "  servo_constraints: minimal_extension\n  prescribed: [xL, yL] ")},
     where=("m.yaml", "  prescribed: [xL, yL]", "controller.prescribed"), words="prescribes 3 coordinates")
case("projected_sparse", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(TOWER, "  servo_constraints: projected ", "  servo_constraints: projected\n  newton: {linear_solver: sparse}\n ")},
     where=("m.yaml", "linear_solver: sparse", "controller.newton.linear_solver"), words="projected works with the dense linear solver only")

# how the outputs are inverted (controller.inverse)
K = "malformed: model and scenario files"
CART_OUTPUT = example("cart_pole_cart_output.yaml")
case("inverse_method_unknown", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(CART_OUTPUT, "  dt: 0.01\n", "  dt: 0.01\n  inverse: backwards\n")},
     where=("m.yaml", "  inverse: backwards", "controller.inverse"),
     words="must be auto, causal or bounded \\(got 'backwards'\\)")
case("inverse_bounded_with_governor", K, ["simulate", "m.yaml", "-o", "out"],
     {"m.yaml": edit(FAST, GOVERNED, "  inverse: bounded\n  governor: true ")},
     where=("m.yaml", "  inverse: bounded", "controller.inverse"), words="not a governed path")
# the bob's position leaves no internal motion with mass: nothing for the boundary conditions
case("inverse_bounded_without_internal_mass", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(example("cart_pole_inverted.yaml"), "  dt: 0.01\n",
                     "  dt: 0.01\n  inverse: bounded\n")},
     where=("m.yaml", "  inverse: bounded", "controller.inverse"),
     words="algebraic parts .* the bounded inverse needs 2 x 1 modes", check=absent("out/timeseries.csv"))
# each input's error judged against a size the scenario gives (run.error_scale)
case("error_scale_unknown_input", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  t_end: 12", "  t_end: 12\n  error_scale: {F_nowhere: 1}")},
     where=("m.yaml", "F_nowhere", "run.error_scale.F_nowhere"), words="not an input of the model")
case("error_scale_negative", K, ["inverse", "m.yaml", "-o", "out"],
     {"m.yaml": edit(ACRO, "  t_end: 12", "  t_end: 12\n  error_scale: {F_L: -1}")},
     where=("m.yaml", "F_L: -1", "run.error_scale.F_L"), words="must be a positive number")

# the trajectories users have: periodic motions, waypoints, sampled references
K = "malformed: trajectories"
X_LOAD = "    x_load: {kind: rest_to_rest, t0: 0.5, t1: 4.5, from: 0, to: 1.0, shape: c6}"
PLAN = "t,x_load\n0,0\n0.5,0.1\n1,0.3\n1.5,0.6\n2,0.8\n2.5,0.9\n3,1\n"

def x_load_case(name, spec, where, words, csv=None):
    """The crane's load x given the trajectory `spec`; `where` is the field under
    task.outputs.x_load on its line in c.yaml, or a whole (file, line, field); a CSV of samples
    `csv` is written as plan.csv."""
    files = {"c.yaml": edit(CRANE, X_LOAD, "    x_load: " + spec)}
    if csv is not None:
        files["plan.csv"] = csv
    if isinstance(where, str):
        kind = spec.split("kind: ")[1].split(",")[0].rstrip("}")
        where = ("c.yaml", "kind: " + kind, "task.outputs.x_load." + where)
    case(name, K, ["inverse", "c.yaml", "-o", "out"], files, where=where, words=words)


x_load_case("sine_end_without_blend", "{kind: sine, amplitude: 0.2, frequency: 0.5, t0: 1, t1: 4}", "t1", "an end needs a blend")
x_load_case("sine_blends_overlap", "{kind: sine, amplitude: 0.2, frequency: 0.5, t0: 1, t1: 4, blend: 2}", "blend", "overlap")
x_load_case("sine_zero_frequency", "{kind: sine, amplitude: 0.2, frequency: 0}", "frequency", "must be positive")
x_load_case("fourier_without_harmonics", "{kind: fourier, frequency: 0.5}", "sin", "give the harmonics")
x_load_case("waypoints_times_and_speed", "{kind: waypoints, times: [0, 2], values: [0, 1], speed: 1}", "times", "either 'times'")
x_load_case("waypoints_odd_continuity", "{kind: waypoints, times: [0, 2, 3], values: [0, 1, 0.5], continuity: 5}", "continuity", "must be even")
x_load_case("waypoints_times_not_increasing", "{kind: waypoints, times: [0, 2, 1], values: [0, 1, 0.5]}", "knots", "increase strictly")
x_load_case("waypoints_count_mismatch", "{kind: waypoints, times: [0, 2, 3], values: [0, 1]}", "values", "as many values")
x_load_case("waypoints_speed_repeated_value", "{kind: waypoints, values: [0, 1, 1], speed: 0.5, t0: 0.5}", "values", "are equal")
x_load_case("sampled_missing_file", "{kind: sampled, file: nowhere.csv, column: x_load}", "file", "nowhere.csv")
x_load_case("sampled_unknown_column", "{kind: sampled, file: plan.csv, column: x}", ("plan.csv", 1, "x"), "no column 'x'", csv=PLAN)
x_load_case("sampled_not_a_number", "{kind: sampled, file: plan.csv, column: x_load, knot_spacing: 1}", ("plan.csv", "O.6", "x_load"), "not a finite number", csv=PLAN.replace("1.5,0.6", "1.5,O.6"))
x_load_case("sampled_time_not_increasing", "{kind: sampled, file: plan.csv, column: x_load, knot_spacing: 1}", ("plan.csv", "1.2,0.8", "t"), "time must increase strictly", csv=PLAN.replace("2,0.8", "1.2,0.8"))
x_load_case("sampled_too_few_samples", "{kind: sampled, file: plan.csv, column: x_load, knot_spacing: 0.5}", "knot_spacing", "undetermined", csv=PLAN)
x_load_case("sampled_bad_ends", "{kind: sampled, file: plan.csv, column: x_load, ends: clamped}", "ends", "must be free or rest", csv=PLAN)
