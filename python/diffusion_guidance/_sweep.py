"""Figure 1's sweep: V(AP), V(P1) and the parked cost over a grid of starts and a_IC², or over
any fields of the scenario, one point at a time on this machine's cores or as one Dask task a
point.

Each point's row is the library's (``SweepRow::solve`` or ``GridRow::solve``, on one thread),
so the table is the one ``diffusion-guidance sweep`` (or ``sweep --grid``) writes, column for
column and value for value (but for the ``seconds`` column, each point's own wall time).
"""

import json
import os
import time
from concurrent.futures import ThreadPoolExecutor
from concurrent.futures import as_completed as _as_completed

from . import _core
from ._progress import Bar
from ._scenario import _plain, scenario_text


def solve_point(scenario, point):
    """One point's row: a pure function of the base scenario (JSON text) and the point
    (``{xi0, yi0?, aic2}``), which a Dask worker runs as a task."""
    return _core.sweep_point(scenario, point)


def solve_field_point(scenario, grids, values):
    """One point of a sweep over fields: a pure function of the base scenario (JSON text),
    the grids (``PATH=SPEC`` texts) and the point's values, which a Dask worker runs as a
    task. Its row is ``{values, v_ap, v_p1, v_stationary, iterations, seconds}``."""
    return _core.field_point(scenario, grids, values)


def _cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


class _Starts:
    """A sweep over ξ0 (and y0 on the square) and a_IC²: its points, rows and CSV."""

    def __init__(self, base, xi0, aic2, grid):
        if grid is None:
            self.points = _core.sweep_grid(base, xi0, aic2)
        else:
            points = []
            for p in grid:
                if isinstance(p, dict):
                    points.append(p)
                elif len(p) == 2:
                    points.append({"xi0": p[0], "aic2": p[1]})
                else:
                    points.append({"xi0": p[0], "yi0": p[1], "aic2": p[2]})
            self.points = _core.sweep_check(base, points)
        two = any(p.get("yi0") is not None for p in self.points)
        self.columns = _core.sweep_header(2 if two else 1)
        self.base = base

    def header(self):
        return ",".join(self.columns)

    def axes(self):
        names = [c for c in ("xi0", "yi0", "aic2") if c in self.columns]
        return [(n, list(dict.fromkeys(float(p[n]) for p in self.points))) for n in names]

    @staticmethod
    def key(row):
        return (row["xi0"], row.get("yi0"), row["aic2"])

    def task(self):
        return solve_point, lambda p: (self.base, p)

    def csv(self, rows):
        return _core.sweep_csv(rows)

    def parse(self, text):
        return _core.parse_sweep(text)

    def record(self, row):
        return row


class _Fields:
    """A sweep over fields (the CLI's ``--grid``): its points, rows and CSV."""

    def __init__(self, base, fields):
        self.grids = _grid_texts(fields)
        self.paths, self.columns, values = _core.field_sweep(base, self.grids)
        self.points = [{"values": v} for v in values]
        self.base = base

    def header(self):
        return _core.field_csv(self.paths, []).strip()

    def axes(self):
        return [(path, list(dict.fromkeys(p["values"][i] for p in self.points)))
                for i, path in enumerate(self.paths)]

    @staticmethod
    def key(row):
        return tuple(row["values"])

    def task(self):
        return solve_field_point, lambda p: (self.base, self.grids, p["values"])

    def csv(self, rows):
        return _core.field_csv(self.paths, rows)

    def parse(self, text):
        return _core.parse_field_sweep(self.paths, text)

    def record(self, row):
        out = dict(zip(self.paths, row["values"]))
        out.update({k: v for k, v in row.items() if k != "values"})
        return out


def _grid_texts(fields):
    """``fields`` as the CLI's ``--grid PATH=SPEC`` texts: a dict ``{path: spec}`` (spec a
    ``"START:STOP:STEP"`` or ``"a,b,c"`` text, a number or a list of numbers), or texts."""
    if isinstance(fields, str):
        return [fields]
    if not isinstance(fields, dict):
        return [str(f) for f in fields]
    out = []
    for path, spec in fields.items():
        if not isinstance(spec, str):
            values = _plain(spec) if hasattr(spec, "tolist") else spec
            values = values if isinstance(values, (list, tuple)) else [values]
            spec = ",".join(json.dumps(float(v)) for v in values)
        out.append(f"{path}={spec}")
    return out


class _Out:
    """The CSV file `out`: the rows it holds, and each new row appended at once (a killed
    sweep keeps every row it finished; an unfinished last line is dropped)."""

    def __init__(self, path, kind):
        self.path = os.fspath(path)
        self.kind = kind
        self.header = kind.header()
        self.rows = []
        text = ""
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                text = f.read()
        if text and not text.endswith("\n"):
            text = text[: text.rfind("\n") + 1]
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        if text.strip():
            if text.splitlines()[0].strip() != self.header:
                raise _file_error(f"{path}: its header is not {self.header}", "out")
            self.rows = kind.parse(text)
        self.file = open(path, "a", encoding="utf-8")
        if not text.strip():
            self.file.write(self.header + "\n")
            self.file.flush()

    def append(self, row):
        self.file.write(self.kind.csv([row]).splitlines()[1] + "\n")
        self.file.flush()

    def close(self):
        self.file.close()

    def finish(self, rows, provenance):
        """Rewrites the file with `rows` in the grid's order (then the rows it held of other
        points): the CLI's file; and beside it the provenance file the CLI writes."""
        self.close()
        key = self.kind.key
        ordered = {key(r) for r in rows}
        rest = [r for r in self.rows if key(r) not in ordered]
        tmp = self.path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(self.kind.csv(rows + rest) if rows + rest else self.header + "\n")
        os.replace(tmp, self.path)
        text, side = provenance(len(rows + rest), self.path)
        with open(side, "w", encoding="utf-8") as f:
            f.write(text)


def _file_error(message, path):
    from ._errors import ScenarioError

    return ScenarioError(message, path=path)


def _local(kind, points, workers):
    """The rows of `points` as they finish, on a pool of `workers` threads (the core
    releases the GIL)."""
    fn, args = kind.task()
    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(fn, *args(p)) for p in points]
        for f in _as_completed(futures):
            yield f.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask(kind, points, client):
    """The rows of `points` as they finish, one Dask task a point. A task whose worker dies
    is rerun elsewhere by the scheduler, so no point is lost."""
    from distributed import as_completed

    fn, args = kind.task()
    columns = list(zip(*[args(p) for p in points]))
    futures = client.map(fn, *columns)
    try:
        for f in as_completed(futures):
            yield f.result()
    finally:
        for f in futures:
            f.release()


def sweep(scenario=None, xi0=None, aic2=None, grid=None, client=None, out=None, *,
          fields=None, set=None, workers=None, progress=None, bar=True):
    """Figure 1's sweep as a pandas DataFrame with the columns of ``diffusion-guidance
    sweep``: ``xi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds`` (``yi0`` after ``xi0`` on
    the square, whose starts are xi0 × xi0), in the CLI's row order (a_IC² outer).

    - ``xi0``, ``aic2``: text as the CLI's ``--xi0``/``--aic2`` take it (``"0.1:0.9:0.05"``,
      ``"1,10"``) or lists of numbers; None: the library's defaults. ``grid`` instead gives
      the points: dicts ``{xi0, yi0?, aic2}`` or tuples ``(xi0, aic2)``/``(xi0, yi0, aic2)``.
    - ``fields``: instead, a sweep over any fields, as the CLI's ``sweep --grid``: a dict
      ``{path: spec}`` (``{"actuators[1].start": "0.5:0.9:0.1", "ic_norm_squared": [1, 10]}``,
      the first outermost; any team, and ``actuators[0].start[1]`` on the square) or
      ``PATH=SPEC`` texts. The table has a column per path, then the result columns.
    - ``set``: fields of the base scenario to set first (the CLI's ``--set``).
    - ``client``: a ``dask.distributed.Client``; each point is one task. Without one, the
      points run on ``workers`` threads (default: this machine's cores).
    - ``out``: a CSV path. Each finished row is appended at once; a second call with the same
      ``out`` solves only the points it lacks; at the end the file is the CLI's, in grid
      order, with the CLI's provenance file beside it (``F.provenance.json`` for ``F.csv``).
    - ``progress``: called with ``{fraction, done, points, row}`` after each point; ``bar``
      draws a tqdm bar when tqdm is installed.

    The DataFrame's ``attrs["provenance"]`` is the provenance file's content.
    """
    import pandas as pd

    t0 = time.perf_counter()
    base = scenario_text(scenario, set)
    if fields is not None:
        if xi0 is not None or aic2 is not None or grid is not None:
            raise _file_error("fields: not with xi0, aic2 or grid (a sweep is over one or "
                              "the other)", "fields")
        kind = _Fields(base, fields)
    else:
        kind = _Starts(base, xi0, aic2, grid)
    points, key = kind.points, kind.key
    store = _Out(out, kind) if out is not None else None
    try:
        done = {}
        if store is not None:
            wanted = {key(p) for p in points}
            done = {key(r): r for r in store.rows if key(r) in wanted}
        todo = [p for p in points if key(p) not in done]
        if todo:
            rows = _dask(kind, todo, client) if client is not None else _local(
                kind, todo, workers or min(_cores(), len(todo)))
            with Bar(progress, bar, "sweep") as report:
                for row in rows:
                    done[key(row)] = row
                    if store is not None:
                        store.append(row)
                    if report is not None:
                        report({"fraction": len(done) / len(points), "done": len(done),
                                "points": len(points), "row": kind.record(row)})
        table = [done[key(p)] for p in points]
    except BaseException:
        if store is not None:
            store.close()
        raise

    def provenance(rows, path):
        return _core.sweep_provenance(base, kind.axes(), kind.columns, rows,
                                      time.perf_counter() - t0, path)

    if store is not None:
        store.finish(table, provenance)
    frame = pd.DataFrame([kind.record(r) for r in table], columns=kind.columns)
    frame.attrs["provenance"] = json.loads(provenance(len(table), os.fspath(out or "sweep.csv"))[0])
    return frame


def sweep_csv(table):
    """A sweep's table (a DataFrame of :func:`sweep`, or its rows as dicts) as the CSV text
    ``diffusion-guidance sweep`` writes."""
    if hasattr(table, "to_dict"):
        table = table.to_dict("records")
    rows = [{k: (v.item() if hasattr(v, "item") else v) for k, v in r.items()} for r in table]
    return _core.sweep_csv(rows)
