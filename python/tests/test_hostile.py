"""Hostile input through the Python module (docs/reliability.md): every boundary that takes an
array checks its length, shape and finiteness; only regular files are read; the work budget
bounds every call; the scenario's setters are checked as the reader checks. One test per class
of the command-line suite (tests/hostile/): crash, hang, huge, silently wrong, unclear.

Each call here crashed, hung, wrote gigabytes or answered wrongly before these checks; the test
asserts the error (a ValueError naming the argument) or the honest answer.
"""

import os

import numpy as np
import pytest

import underact

ROOT = os.environ.get("UNDERACT_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
SECTION6 = os.path.join(ROOT, "examples", "acroboter_planar.yaml")
FIG3 = os.path.join(ROOT, "examples", "pendulum_fig3.yaml")
TINY = "name: tiny\ndimension: 2\nelements:\n  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"


@pytest.fixture(scope="module")
def scenario():
    return underact.load_scenario(SECTION6)


@pytest.fixture
def budget():
    """Restores the budget a test changes."""
    saved = underact.budget()
    yield
    underact.set_budget(**saved)


def raises_naming(argument, *words):
    """pytest.raises for an underact.Error whose field is `argument` and whose text holds the
    words."""
    class Check:
        def __enter__(self):
            self.ctx = pytest.raises(underact.Error)
            self.info = self.ctx.__enter__()
            return self.info

        def __exit__(self, *exc):
            handled = self.ctx.__exit__(*exc)
            assert self.info.value.field == argument, str(self.info.value)
            for w in words:
                assert w in str(self.info.value), (w, str(self.info.value))
            return handled
    return Check()


# ------------------------------------------------ crash: arrays of the wrong size, models without inputs

def test_arrays_of_the_wrong_length_are_refused_naming_the_argument(scenario):
    model = scenario.model
    q = model.initial_positions
    v = model.initial_velocities
    ctrl = scenario.controller()
    ctrl.initialise(0.0)
    with raises_naming("q", f"{len(q) - 4}", f"{len(q)}"):
        ctrl.step(q[:-4], v)  # read past its end before: "free(): invalid next size"
    with raises_naming("v"):
        ctrl.step(q, np.zeros(len(q) + 1))
    assert ctrl.step(q, v) == "ok"  # the controller is still usable
    plant = scenario.plant()
    with raises_naming("u", "0", f"{model.l}"):
        plant.advance(np.zeros(0), 0.01)  # segfaulted before
    with raises_naming("q"):
        model.h(np.zeros(0))  # segfaulted before
    with raises_naming("q"):
        model.phi(np.zeros(3))
    with raises_naming("q"):
        plant.reset(np.zeros(2), v)


def test_arrays_that_are_not_numbers_are_refused(scenario):
    model = scenario.model
    q = model.initial_positions.copy()
    q[0] = np.nan
    plant = scenario.plant()
    with raises_naming("q", "finite"):
        plant.reset(q, model.initial_velocities)
    with raises_naming("u", "finite"):
        plant.advance(np.full(model.l, np.inf), 0.01)


def test_a_model_without_inputs_answers_instead_of_crashing():
    model = underact.load_model_text(TINY)
    eq = underact.equilibrium(model)  # segfaulted in the QR before
    assert not eq["holds"]
    assert eq["residual"] == pytest.approx(9.81, rel=1e-12)  # m g of the one point mass
    with pytest.raises(underact.Error, match="no inputs"):
        underact.load_scenario_text(
            TINY + "outputs:\n  xa: x\ntask:\n  outputs:\n    xa: 0\ncontroller:\n"
            "  formulation: full\n  dt: 0.01\n  gains: lqr\nrun:\n  t_end: 1\n")


# ------------------------------------------------ hang: special files, work beyond the budget

def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "f.yaml"
    os.mkfifo(fifo)
    with pytest.raises(underact.Error, match="FIFO"):
        underact.load_scenario(str(fifo))  # blocked in open() before
    with pytest.raises(underact.Error, match="FIFO"):
        underact.load_model(str(fifo))
    with pytest.raises(underact.Error, match="not a regular file"):
        underact.load_model("/dev/zero")


def test_a_sweep_beyond_the_work_budget_is_refused_before_it_starts(scenario):
    with pytest.raises(underact.Error, match="work units"):
        underact.sweep(scenario, runs=1000000)  # some 8 hours before


# ------------------------------------------------ huge: tables beyond the budget

def test_open_loop_and_closed_form_tables_respect_the_budget(scenario, budget, tmp_path):
    model = scenario.model
    t = np.arange(0.0, 100.0, 0.01)
    held = underact.equilibrium(model)["u"]
    u = np.tile([held[name] for name in model.inputs], (len(t), 1))
    underact.set_budget(rows=1000)
    with pytest.raises(underact.Error, match="budget allows 1000 rows"):
        underact.simulate_open(model, t, u)  # no row limit before (1.3 GB)
    underact.set_budget(rows=10**6, values=1000)
    with pytest.raises(underact.Error, match="values"):
        underact.closed_form(FIG3)  # no row limit before (1.1 GB)
    underact.set_budget(rows=10**6, values=5 * 10**6)
    assert underact.closed_form(FIG3).ok  # the shipped study fits the default budget


def test_a_sweeps_table_respects_the_values_budget(scenario, budget):
    underact.set_budget(values=10)
    with pytest.raises(underact.Error, match="the sweep's table of runs.*values"):
        underact.sweep(scenario, runs=50)  # a 50 x 16 table before


def test_loading_a_governed_scenario_respects_the_work_budget(budget):
    underact.set_budget(work=1e4)
    with pytest.raises(underact.Error, match="the governor's table"):
        underact.load_scenario(os.path.join(ROOT, "examples", "acroboter_planar_fast.yaml"))


def test_the_budget_is_validated():
    with pytest.raises(underact.Error):
        underact.set_budget(rows=-1)
    with pytest.raises(underact.Error):
        underact.set_budget(work=float("nan"))


# ------------------------------------------------ silently wrong: setters, steps, plant range

def test_scenario_setters_refuse_what_the_reader_refuses():
    sc = underact.load_scenario(SECTION6)
    with raises_naming("t_end", "after the start time"):
        sc.t_end = -5  # ran with status ok and one row before
    with raises_naming("dt"):
        sc.dt = 1e6
    with raises_naming("dt"):
        sc.dt = float("nan")
    with pytest.raises(underact.Error):
        sc.discretisation = ""
    assert sc.t_end == 12 and sc.dt == 0.01  # unchanged by the refused values
    with raises_naming("dt"):
        underact.inverse(sc, dt=100)  # one row, status ok before


def test_a_plant_driven_out_of_range_says_diverged(scenario):
    plant = scenario.plant()
    model = scenario.model
    plant.reset(model.initial_positions, model.initial_velocities)
    held = underact.equilibrium(model)["u"]
    u = np.array([held[name] for name in model.inputs])
    u[model.inputs.index("F1")] = 1e300  # ok with z2 = 9.7e294 m before
    status = plant.advance(u, 0.01)
    assert status in ("diverged", "non_finite"), status


def test_a_time_that_is_not_a_number_is_refused(scenario):
    plant = scenario.plant()
    model = scenario.model
    with raises_naming("t", "finite"):
        plant.reset(model.initial_positions, model.initial_velocities, t=float("nan"))
    plant.reset(model.initial_positions, model.initial_velocities, t=1.0)
    with raises_naming("t", "after"):
        plant.advance_to(np.zeros(model.l), 0.5)


def test_a_closed_form_that_is_not_a_number_stops_its_table(tmp_path):
    with open(FIG3) as f:
        text = f.read()
    bad = text.replace(
        "    h_cc: 0.35",
        "    h_cc: {kind: double_pendulum_climber, component: x, x: 0.0, y: 0.0, z: 0.0, "
        "h_cc: 0.0, m_su: 5, m_cc: 0.5}")
    assert bad != text
    p = tmp_path / "nan.yaml"
    p.write_text(bad)
    study = underact.closed_form(str(p))
    assert not study.ok  # status ok, F_c1_min 1e+300 before
    assert study.summary["status"] == "non_finite"
    assert "not defined at t = 0 s" in study.summary["reason"]


# ------------------------------------------------ unclear: messages in the caller's terms

def test_messages_name_the_argument_and_its_expected_length(scenario):
    ctrl = scenario.controller()
    ctrl.initialise(0.0)
    n = scenario.model.n
    with pytest.raises(ValueError) as info:  # underact.Error is a ValueError
        ctrl.step(np.zeros(3), np.zeros(n))
    text = str(info.value)
    assert "q" in text and "3" in text and str(n) in text, text
    assert "plant." not in text and "controller." not in text, text  # no YAML paths


# ------------------------------------------------ crash: None, a wrong type, an object outliving its scenario

# The child below calls every public function of the module and every public method of its
# objects with None in each of its first one to three arguments, printing each call before it
# makes it: a call that ends the process with a signal is the last one printed.
_NONE_CHILD = r'''
import sys, underact
skip = set(sys.argv[2:])
sc = underact.load_scenario(sys.argv[1])
objects = {"module": underact, "Scenario": sc, "Model": sc.model, "Controller": sc.controller(False),
           "Plant": sc.plant(), "ModelBuilder": underact.ModelBuilder(2)}
for kind, obj in objects.items():
    names = underact.__all__ if kind == "module" else [m for m in dir(obj) if not m.startswith("_")]
    for name in names:
        f = getattr(obj, name)
        if not callable(f) or isinstance(f, type):
            continue
        for n in (1, 2, 3):
            call = "%s.%s/%d" % (kind, name, n)
            if call in skip:
                continue
            print("call " + call, flush=True)
            try:
                f(*([None] * n))
                print("ended returned", flush=True)
            except (TypeError, ValueError, underact.Error) as e:
                print("ended " + type(e).__name__, flush=True)
            except Exception as e:
                print("ended OTHER %s: %s" % (type(e).__name__, e), flush=True)
'''


def test_none_in_any_argument_raises_and_never_ends_the_process():
    """Every public call given None where it expects a Scenario, Model, Controller, Plant or a
    number: TypeError, ValueError or underact.Error (or an answer where None is a valid default),
    never a signal. Before the fix, inverse, simulate, stability, sweep, sweep_samples and
    design_gains given None ended Python with a segmentation fault."""
    import subprocess
    import sys
    done, crashed, other = [], [], []
    for _ in range(200):  # one child per crash at most
        r = subprocess.run([sys.executable, "-c", _NONE_CHILD, SECTION6, *done],
                           capture_output=True, text=True, timeout=300)
        last = None
        for line in r.stdout.splitlines():
            if line.startswith("call "):
                last = line[5:]
            elif line.startswith("ended"):
                done.append(last)
                if line.startswith("ended OTHER"):
                    other.append((last, line))
                last = None
        if r.returncode == 0:
            break
        assert last is not None, r.stderr[-2000:]
        crashed.append((last, r.returncode))
        done.append(last)
    assert len(done) > 60, done  # the calls were made
    assert crashed == [], crashed
    assert other == [], other


def test_a_wrong_type_raises_type_error():
    for call in (lambda: underact.simulate(5), lambda: underact.stability("not a scenario object"),
                 lambda: underact.check(3.0), lambda: underact.design_gains([1, 2])):
        with pytest.raises((TypeError, underact.Error)):
            call()


def test_a_controller_and_a_plant_outlive_their_scenario():
    """The objects a scenario made keep what they need: the scenario dropped and collected, they
    still step (the model they share is held by each of them)."""
    import gc
    s = underact.load_scenario(SECTION6)
    c, p = s.controller(False), s.plant()
    del s
    gc.collect()
    underact.start(c, p, 0.0, np.zeros(7))
    c.step(p.q, p.v)
    assert np.all(np.isfinite(c.u))


# ------------------------------------------------ silently wrong: Python accepting what the CLI refuses

@pytest.mark.parametrize("argument,value", [("input_weight", 1e13), ("input_weight", 1e-13),
                                            ("noise_weight", -1.0), ("spectral_radius", 2.0),
                                            ("spectral_radius", 0.0), ("iterations", 0)])
def test_design_options_have_the_command_lines_ranges(scenario, argument, value):
    """design_gains' arguments within the ranges of design-gains' options (the library checks
    them for both): input_weight=1e13 was accepted."""
    with raises_naming(argument, "must be"):
        underact.design_gains(scenario, **{argument: value})


def test_a_gain_set_labelled_as_the_scenarios_own_is_refused(scenario):
    """sweep(gains={'scenario': ...}) lost one of the two sets labelled 'scenario'."""
    with raises_naming("gains['scenario']", "labels the scenario's own gains"):
        underact.sweep(scenario, runs=2, gains={"scenario": (scenario.K_P, scenario.K_D)})


MUJOCO = os.path.join(ROOT, "examples", "acroboter_planar_mujoco.yaml")


def test_a_mujoco_scenarios_plant_is_its_mujoco_model():
    """Scenario.plant() of a MuJoCo scenario was the library's simulator: stepped from Python it
    gave other numbers than simulate. Now it is the scenario's MuJoCo plant, and the loop written
    in Python repeats simulate's rows to the last bit."""
    try:
        sc = underact.load_scenario(MUJOCO)
    except underact.Error as e:
        if "MuJoCo" in str(e) and "without" in str(e):
            pytest.skip("a build without libmujoco-dev")
        raise
    plant = sc.plant()
    assert not plant.is_simulator
    with raises_naming("multipliers", "no multipliers"):
        plant.multipliers
    ref = underact.simulate(sc, t_end=sc.t_start + 50 * sc.dt)
    ctrl = sc.controller()
    underact.start(ctrl, plant, sc.t_start, sc.initial_offset)
    q_cols = [ref.columns.index("q:" + c) for c in sc.model.coordinates]
    u_cols = [ref.columns.index("u:" + c) for c in sc.model.inputs]
    u = ctrl.u
    worst = 0.0
    for k in range(1, len(ref)):
        assert plant.advance_to(u, sc.t_start + k * sc.dt) == "ok"
        assert ctrl.step(plant.q, plant.v) == "ok"
        u = ctrl.u
        worst = max(worst, np.max(np.abs(plant.q - ref.data[k, q_cols])),
                    np.max(np.abs(u - ref.data[k, u_cols])))
    assert worst == 0.0
    assert underact.load_scenario(SECTION6).plant().is_simulator


def test_setters_in_another_thread_do_not_reach_a_running_call():
    """stability() ran without the GIL on the scenario itself while another thread set its dt
    (a spurious "coordinate index out of range"); every call that lets go of the GIL works on
    its own copy, so each answer is that of one dt or the other."""
    import threading
    import time
    allowed = set()
    for dt in (0.01, 0.005):
        other = underact.load_scenario(SECTION6)
        other.dt = dt
        allowed.add(underact.stability(other)["spectral_radius"])
    sc = underact.load_scenario(SECTION6)
    errors, answers = [], []
    stop = threading.Event()

    def run():
        while not stop.is_set():
            try:
                answers.append(underact.stability(sc)["spectral_radius"])
            except Exception as e:  # noqa: BLE001 (any error is the failure)
                errors.append(repr(e))
    t = threading.Thread(target=run)
    t.start()
    end, k = time.monotonic() + 1.0, 0
    while time.monotonic() < end:
        sc.dt = 0.005 if k % 2 else 0.01
        k += 1
    stop.set()
    t.join()
    assert errors == []
    assert len(answers) > 3 and k > 100, (len(answers), k)
    assert set(answers) <= allowed, (set(answers), allowed)
