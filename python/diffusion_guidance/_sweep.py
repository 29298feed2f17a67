"""Figure 1's sweep: V(AP), V(P1) and the parked cost over a grid of starts and a_IC², one
point at a time on this machine's cores or as one Dask task a point.

Each point's row is the library's (``SweepRow::solve``, on one thread), so the table is the
one ``diffusion-guidance sweep`` writes, column for column and value for value (but for the
``seconds`` column, each point's own wall time).
"""

import os
from concurrent.futures import ThreadPoolExecutor
from concurrent.futures import as_completed as _as_completed

from . import _core
from ._progress import Bar
from ._scenario import scenario_text


def solve_point(scenario, point):
    """One point's row: a pure function of the base scenario (JSON text) and the point
    (``{xi0, yi0?, aic2}``), which a Dask worker runs as a task."""
    return _core.sweep_point(scenario, point)


def _key(row):
    return (row["xi0"], row.get("yi0"), row["aic2"])


def _cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _points(base, xi0, aic2, grid):
    if grid is None:
        return _core.sweep_grid(base, xi0, aic2)
    points = []
    for p in grid:
        if isinstance(p, dict):
            points.append(p)
        elif len(p) == 2:
            points.append({"xi0": p[0], "aic2": p[1]})
        else:
            points.append({"xi0": p[0], "yi0": p[1], "aic2": p[2]})
    return _core.sweep_check(base, points)


class _Out:
    """The CSV file `out`: the rows it holds, and each new row appended at once (a killed
    sweep keeps every row it finished; an unfinished last line is dropped)."""

    def __init__(self, path, header):
        self.path = path
        self.header = ",".join(header)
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
            self.rows = _core.parse_sweep(text)
        self.file = open(path, "a", encoding="utf-8")
        if not text.strip():
            self.file.write(self.header + "\n")
            self.file.flush()

    def append(self, row):
        self.file.write(_core.sweep_csv([row]).splitlines()[1] + "\n")
        self.file.flush()

    def close(self):
        self.file.close()

    def finish(self, rows):
        """Rewrites the file with `rows` in the grid's order (then the rows it held of other
        points): the CLI's file."""
        self.close()
        ordered = {_key(r) for r in rows}
        rest = [r for r in self.rows if _key(r) not in ordered]
        tmp = self.path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(_core.sweep_csv(rows + rest) if rows + rest else self.header + "\n")
        os.replace(tmp, self.path)


def _file_error(message, path):
    from ._errors import ScenarioError

    return ScenarioError(message, path=path)


def _local(base, points, workers):
    """The rows of `points` as they finish, on a pool of `workers` threads (the core
    releases the GIL)."""
    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(solve_point, base, p) for p in points]
        for f in _as_completed(futures):
            yield f.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask(base, points, client):
    """The rows of `points` as they finish, one Dask task a point. A task whose worker dies
    is rerun elsewhere by the scheduler, so no point is lost."""
    from distributed import as_completed

    futures = client.map(solve_point, [base] * len(points), points)
    try:
        for f in as_completed(futures):
            yield f.result()
    finally:
        for f in futures:
            f.release()


def sweep(scenario=None, xi0=None, aic2=None, grid=None, client=None, out=None, *,
          workers=None, progress=None, bar=True):
    """Figure 1's sweep as a pandas DataFrame with the columns of ``diffusion-guidance
    sweep``: ``xi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds`` (``yi0`` after ``xi0`` on
    the square, whose starts are xi0 × xi0), in the CLI's row order (a_IC² outer).

    - ``xi0``, ``aic2``: text as the CLI's ``--xi0``/``--aic2`` take it (``"0.1:0.9:0.05"``,
      ``"1,10"``) or lists of numbers; None: the library's defaults. ``grid`` instead gives
      the points: dicts ``{xi0, yi0?, aic2}`` or tuples ``(xi0, aic2)``/``(xi0, yi0, aic2)``.
    - ``client``: a ``dask.distributed.Client``; each point is one task. Without one, the
      points run on ``workers`` threads (default: this machine's cores).
    - ``out``: a CSV path. Each finished row is appended at once; a second call with the same
      ``out`` solves only the points it lacks; at the end the file is the CLI's, in grid order.
    - ``progress``: called with ``{fraction, done, points, row}`` after each point; ``bar``
      draws a tqdm bar when tqdm is installed.
    """
    import pandas as pd

    base = scenario_text(scenario)
    points = _points(base, xi0, aic2, grid)
    dimension = 2 if any(p.get("yi0") is not None for p in points) else 1
    columns = _core.sweep_header(dimension)
    store = _Out(out, columns) if out is not None else None
    try:
        done = {}
        if store is not None:
            wanted = {_key(p) for p in points}
            done = {_key(r): r for r in store.rows if _key(r) in wanted}
        todo = [p for p in points if _key(p) not in done]
        if todo:
            rows = _dask(base, todo, client) if client is not None else _local(
                base, todo, workers or min(_cores(), len(todo)))
            with Bar(progress, bar, "sweep") as report:
                for row in rows:
                    done[_key(row)] = row
                    if store is not None:
                        store.append(row)
                    if report is not None:
                        report({"fraction": len(done) / len(points), "done": len(done),
                                "points": len(points), "row": row})
        table = [done[_key(p)] for p in points]
    except BaseException:
        if store is not None:
            store.close()
        raise
    if store is not None:
        store.finish(table)
    return pd.DataFrame(table, columns=columns)


def sweep_csv(table):
    """A sweep's table (a DataFrame of :func:`sweep`, or its rows as dicts) as the CSV text
    ``diffusion-guidance sweep`` writes."""
    if hasattr(table, "to_dict"):
        table = table.to_dict("records")
    rows = [{k: (v.item() if hasattr(v, "item") else v) for k, v in r.items()} for r in table]
    return _core.sweep_csv(rows)
