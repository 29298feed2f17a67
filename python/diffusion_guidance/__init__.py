"""Optimal guidance of mobile actuators controlling a diffusion PDE, from Python.

A thin layer over the diffusion-guidance Rust library (the compiled core is
``diffusion_guidance._core``): every number, default and allowed range is the library's,
and :func:`solve`'s ``json()`` is the text ``diffusion-guidance solve --out`` writes.

    >>> import diffusion_guidance as dg
    >>> r = dg.solve({"modes": 6, "intervals": 10})
    >>> r.cost["total"], r.guidance.shape
    (..., (10, 1))

A scenario is a dict, JSON text, a result (whose scenario is used) or None (the paper's
example, ``{}``). A bad one raises :class:`ScenarioError`, a ``ValueError`` carrying the
library's field path, problem and allowed range.
"""

import json

from . import _core
from ._core import Comparison, Result
from ._errors import ScenarioError, SolveError
from ._progress import Bar
from ._scenario import scenario_text
from ._sweep import solve_point, sweep, sweep_csv

__all__ = [
    "Comparison",
    "Result",
    "ScenarioError",
    "SolveError",
    "compare",
    "schema",
    "simulate",
    "solve",
    "solve_point",
    "stationary",
    "sweep",
    "sweep_csv",
    "validate",
]

__version__ = _core.version()


def schema():
    """The scenario format's description (fields, defaults, ranges, limits, the sweep's
    default grid): the JSON that ``diffusion-guidance schema`` prints, as a dict."""
    return json.loads(_core.schema())


def validate(scenario=None, *, set=None):
    """The complete scenario (every default filled in) as a dict; raises ScenarioError.
    ``set``: fields to set first, as the CLI's ``--set`` (``{"modes": 6}``, or
    ``["actuators[1].start=0.7"]``); every function that takes a scenario takes it."""
    return json.loads(_core.validate(scenario_text(scenario, set)))


def _result_text(result):
    if isinstance(result, (str, bytes)):
        return result.decode("utf-8") if isinstance(result, bytes) else result
    return scenario_text(result)


def solve(scenario=None, known_ic=False, *, set=None, every_start=False, tolerance=None,
          max_iterations=None, warm_start=None, converged=False, mode_tolerance=None,
          progress=None, bar=True):
    """Solves AP (the worst case over initial conditions of norm a_IC), or P1 with
    ``known_ic`` (the scenario's ``initial_condition``), from every default start, with the
    cost's error bars: what ``diffusion-guidance solve`` computes (``set``, ``every_start``,
    ``tolerance``, ``max_iterations``, ``warm_start``, ``converged`` and ``mode_tolerance``
    are its ``--set``, ``--every-start``, ``--tolerance``, ``--max-iterations``,
    ``--warm-start``, ``--converged`` and ``--mode-tolerance``; None: the library's
    defaults). ``warm_start``: a :class:`Result` (or a result file's dict or text) of the same
    problem and shape, whose guidance is one more start.

    The GIL is released while solving and Ctrl-C stops it. ``progress``, if given, is called
    about ten times a second with a dict ``{phase, fraction, finished, starts, best_cost}``;
    with ``bar`` a tqdm bar is drawn when tqdm is installed. Returns a :class:`Result`.
    """
    with Bar(progress, bar, "solve", unit="start") as report:
        warm = None if warm_start is None else _result_text(warm_start)
        return _core.solve(scenario_text(scenario, set), known_ic, every_start, tolerance,
                           max_iterations, report, warm, converged, mode_tolerance)


def compare(scenario=None, *, set=None):
    """The paper's experiment (``diffusion-guidance compare``): AP, then P1 at AP's
    worst-case initial condition a_IC·v. Returns a :class:`Comparison` with ``ap``, ``p1``,
    ``v_ap``, ``v_p1``, ``gap`` and ``relative_gap``."""
    return _core.compare(scenario_text(scenario, set))


def stationary(scenario=None, known_ic=False, *, set=None):
    """The best stationary placement (actuators parked, p ≡ 0) for AP, or for P1 with
    ``known_ic``: ``{positions, total, pde, lambda_max}``, ``positions`` of shape (m,) on the
    interval and (m, 2) on the square."""
    return _core.stationary(scenario_text(scenario, set), known_ic)


def simulate(result_or_scenario, guidance=None, z0=None, *, which="ap", grid_points=None,
             set=None):
    """The closed loop, as a dict of NumPy arrays: ``times`` (T,), ``norms`` (T,), ``states``
    (T, N), ``controls`` (T, m), ``positions`` (T, m) or (T, m, 2), ``grid`` (G,),
    ``field_times`` (F,), ``field`` (F, G) or (F, G, G) (rows by y), ``cost`` and
    ``predicted_cost``.

    - a :class:`Result` (or a result file's dict or text): under its guidance, from the
      initial condition it was solved for (``which`` picks the half of a comparison);
    - a scenario and ``guidance`` ((K, m), (K, m, 2) or flat): from ``z0`` (N coefficients),
      by default the scenario's ``initial_condition``.

    ``grid_points``: the field's points per axis (default: the explorer's sampling).
    ``set``: fields of the scenario (of a result: of its scenario) to set first.
    """
    if isinstance(result_or_scenario, Comparison):
        result_or_scenario = getattr(result_or_scenario, which.lower())
    if guidance is None:
        if isinstance(result_or_scenario, Result) and set is None:
            return result_or_scenario.simulate(grid_points)
        return _core.simulate_result(scenario_text(result_or_scenario, set), which, grid_points)
    flat = [float(x) for x in _flatten(guidance)]
    z0 = None if z0 is None else [float(x) for x in _flatten(z0)]
    return _core.simulate(scenario_text(result_or_scenario, set), flat, z0, grid_points)


def _flatten(values):
    try:
        import numpy as np

        return np.asarray(values, dtype=float).ravel().tolist()
    except ImportError:  # pragma: no cover - numpy is a dependency
        return list(values)
