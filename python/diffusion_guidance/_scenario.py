"""What the package accepts as a scenario, as the JSON text the library reads."""

import json


def _plain(value):
    """NumPy arrays and scalars as lists and numbers, for json.dumps."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a JSON value")


def _text(scenario):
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


def assignments(edits):
    """``set=`` as the CLI's ``--set PATH=VALUE`` list: a dict ``{path: value}`` (the value
    any JSON value, NumPy arrays too), or ``"PATH=VALUE"`` texts (one, or a list)."""
    if edits is None:
        return []
    if isinstance(edits, str):
        return [edits]
    if isinstance(edits, dict):
        return [f"{path}={json.dumps(value, default=_plain)}" for path, value in edits.items()]
    return [str(e) for e in edits]


def scenario_text(scenario, edits=None):
    """JSON text of a scenario: None (the paper's example, ``{}``), JSON text, a dict, or a
    result (its file's text, whose scenario the library reads); with ``edits`` (``set=``,
    see :func:`assignments`) each field set in turn by the library's ``--set``."""
    from . import _core

    text = _text(scenario)
    edits = assignments(edits)
    return _core.edit(text, edits) if edits else text
