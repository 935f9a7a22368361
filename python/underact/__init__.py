"""underact: inverse dynamics and computed-torque control of under-actuated multibody systems
modelled by natural coordinates (Zelei, Kovacs & Stepan 2011, the ACROBOTER platform).

The compiled core is ``underact._underact``; this package adds the run results as numpy arrays
with column names (a pandas DataFrame when pandas is installed).

    import underact
    sc = underact.load_scenario("examples/acroboter_planar.yaml")
    run = underact.simulate(sc)          # the closed loop of `underact simulate`
    run.summary["cable_tension_min"]     # the figures of summary.json (SI units)
    run["q:x1"]                          # one column as a numpy array
    run.frame()                          # every column as a pandas DataFrame

Errors in files are raised as ``underact.Error`` (a ValueError) with ``file``, ``line`` and
``field``.
"""

import numpy as _np

from ._underact import (  # noqa: F401  (the public names of the core)
    Controller,
    ControllerState,
    Error,
    Model,
    ModelBuilder,
    Plant,
    Scenario,
    budget,
    check,
    design_gains,
    equilibrium,
    load_model,
    load_model_text,
    load_scenario,
    load_scenario_text,
    set_budget,
    stability,
    start,
    sweep_run,
    sweep_samples,
)
from . import _underact

__all__ = [
    "ClosedFormStudy", "Controller", "ControllerState", "Error", "Model", "ModelBuilder", "Plant",
    "Run", "Scenario", "Sweep", "budget", "check", "closed_form", "design_gains", "equilibrium", "inverse",
    "load_model", "load_model_text", "load_scenario", "load_scenario_text", "set_budget", "simulate",
    "simulate_open", "stability", "start", "sweep", "sweep_run", "sweep_samples",
]


class Run:
    """A run's table and summary.

    ``columns``: the column names (as in the CLI's timeseries.csv: ``t``, ``q:<coordinate>``,
    ``u:<input>`` ...); ``data``: a float array, one row per sampling instant; ``status``: the
    status of each row ('ok' ...); ``summary``: the figures of the CLI's summary.json.
    """

    def __init__(self, raw, summary=None):
        table = raw["table"] if summary is None else raw
        self.columns = list(table["columns"])
        self.data = _np.asarray(table["data"])
        self.status = list(table["status"])
        self.summary = dict(raw["summary"] if summary is None else summary)
        self._index = {c: i for i, c in enumerate(self.columns)}

    @property
    def ok(self):
        """True when the run reached its end."""
        return self.summary.get("status") == "ok"

    def __getitem__(self, column):
        """One column by name, as a numpy array."""
        try:
            return self.data[:, self._index[column]]
        except KeyError:
            raise KeyError(f"no column '{column}' (columns: {', '.join(self.columns)})") from None

    def __len__(self):
        return self.data.shape[0]

    def frame(self):
        """The table as a pandas DataFrame with a ``status`` column (needs pandas)."""
        import pandas as pd

        df = pd.DataFrame(self.data, columns=self.columns)
        df["status"] = self.status
        return df

    def __repr__(self):
        return (f"<underact.Run {len(self)} rows x {len(self.columns)} columns, "
                f"status {self.summary.get('status')!r}>")


def _scenario(s):
    return load_scenario(s) if isinstance(s, str) else s


def inverse(scenario, dt=None, t_end=None, discretisation=None, servo_constraints=None):
    """The feedforward (``underact inverse``): the controller stepped with the measurement equal
    to its desired state. ``scenario``: a Scenario or a file name; ``dt``, ``t_end`` (s),
    ``discretisation`` ('backward_euler', 'bdf2', 'bdf3') and ``servo_constraints`` ('position',
    'minimal_extension'; the full formulation) override the scenario's, as the CLI's options
    do (a new ``dt`` designs ``gains: lqr`` again for it)."""
    return Run(_underact._inverse(_scenario(scenario), dt, t_end, discretisation,
                                  servo_constraints))


def simulate(scenario, dt=None, t_end=None, discretisation=None, servo_constraints=None):
    """The closed loop of controller and plant (``underact simulate``), with the overrides of
    ``inverse``."""
    return Run(_underact._simulate(_scenario(scenario), dt, t_end, discretisation,
                                   servo_constraints))


def simulate_open(model, t, u, q0=None, v0=None, integrator="rk4", substeps=10, alpha=10.0,
                  beta=10.0, rtol=1e-9, atol=1e-12):
    """The plant under the input series ``u`` (rows: the sample times ``t``, columns: the
    model's inputs), zero-order hold (``underact simulate-open``, with its options:
    ``integrator`` rk4 or dopri45, ``substeps``, the Baumgarte ``alpha`` and ``beta`` in 1/s,
    dopri45's ``rtol`` and ``atol``)."""
    if isinstance(model, str):
        model = load_model(model)
    return Run(_underact._simulate_open(model, list(map(float, t)), _np.asarray(u, float), q0, v0,
                                        integrator, substeps, alpha, beta, rtol, atol))


class ClosedFormStudy:
    """A closed-form scenario's study (``underact closed-form``): ``summary``, the figures of
    its summary.json; ``tables``, each table (``closed_form``, ``open_loop_<model>``, with the
    path's shape in the name where it has several) as a Run whose summary is the study's."""

    def __init__(self, raw):
        self.summary = dict(raw["summary"])
        self.tables = {name: Run(t, self.summary) for name, t in raw["tables"].items()}

    @property
    def ok(self):
        return self.summary.get("status") == "ok"


def closed_form(scenario_file):
    """The single and double pendulum closed forms along a closed-form scenario's path, and
    the open-loop runs of the plant they drive where it asks for them."""
    return ClosedFormStudy(_underact._closed_form(scenario_file))


class Sweep:
    """A robustness sweep (``underact sweep``): ``summary``, the figures of its summary.json;
    ``tables``, each gain set's runs (as runs_<label>.csv) as a Run."""

    def __init__(self, raw):
        self.summary = dict(raw["summary"])
        self.tables = {name: Run(t, self.summary) for name, t in raw["tables"].items()}


def sweep(scenario, runs=None, threads=None, gains=None):
    """The scenario's sweep: section for its own gains and for each of ``gains``, a mapping
    label -> (K_P, K_D) or label -> the dict design_gains() returns, on the same draws."""
    other = {}
    for label, g in (gains or {}).items():
        other[label] = (g["K_P"], g["K_D"]) if isinstance(g, dict) else tuple(g)
    return Sweep(_underact._sweep(_scenario(scenario), runs, threads, other))
