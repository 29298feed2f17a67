"""What the package accepts as a scenario, as the JSON text the library reads."""

import json


def _plain(value):
    """NumPy arrays and scalars as lists and numbers, for json.dumps."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a JSON value")


def scenario_text(scenario):
    """JSON text of a scenario: None (the paper's example, ``{}``), JSON text, a dict, or a
    result (its file's text, whose scenario the library reads)."""
    from ._core import Comparison, Result

    if scenario is None:
        return "{}"
    if isinstance(scenario, str):
        return scenario
    if isinstance(scenario, bytes):
        return scenario.decode("utf-8")
    if isinstance(scenario, Result):
        return scenario.json()
    if isinstance(scenario, Comparison):
        return scenario.ap.json()
    return json.dumps(scenario, default=_plain)
