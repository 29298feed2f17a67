"""dg.sweep against the CLI's sweep: on threads, on a Dask cluster that loses a worker, and
resumed from its CSV after a kill."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import diffusion_guidance as dg

from conftest import AIC2, SMALL, XI0, without_seconds


def wait_for(condition, timeout, what):
    """Waits until `condition()` holds (polling), failing after `timeout` seconds."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.02)


def test_a_sweep_on_threads_is_the_clis_table(cli_sweep):
    table = dg.sweep(SMALL, xi0=XI0, aic2=AIC2, bar=False)
    assert list(table.columns) == cli_sweep.splitlines()[0].split(",")
    assert len(table) == 6
    assert without_seconds(dg.sweep_csv(table)) == without_seconds(cli_sweep)


def test_grid_values_given_as_lists_are_the_same_points(cli_sweep):
    table = dg.sweep(SMALL, grid=[(0.3, 10), {"xi0": 0.2, "aic2": 1}], bar=False)
    rows = {line.split(",", 2)[0] + "," + line.split(",", 2)[1]: line
            for line in without_seconds(cli_sweep).splitlines()[1:]}
    for line in without_seconds(dg.sweep_csv(table)).splitlines()[1:]:
        xi0, aic2, _ = line.split(",", 2)
        assert line == rows[f"{xi0},{aic2}"]


def test_the_default_grid_is_the_librarys():
    spec = dg.schema()["sweep"]
    points = dg._core.sweep_grid("{}")
    n = round((spec["to"] - spec["from"]) / spec["step"]) + 1
    xi0 = sorted({p["xi0"] for p in points})
    assert len(xi0) == n and xi0[0] == spec["from"] and xi0[-1] == spec["to"]
    assert sorted({p["aic2"] for p in points}) == sorted(spec["aic2"])
    assert len(points) == n * len(spec["aic2"])


def test_a_2d_sweep_adds_yi0_and_is_the_clis(cli, tmp_path):
    square = {"dimension": 2, "modes": 2, "intervals": 4}
    path = tmp_path / "square.json"
    path.write_text(json.dumps(square))
    cli("sweep", path, "--xi0", "0.3,0.5", "--aic2", "1", "--out", tmp_path / "s.csv")
    table = dg.sweep(square, xi0=[0.3, 0.5], aic2=[1], bar=False)
    assert list(table.columns)[:3] == ["xi0", "yi0", "aic2"] and len(table) == 4
    theirs = (tmp_path / "s.csv").read_text()
    assert without_seconds(dg.sweep_csv(table)) == without_seconds(theirs)


def test_a_bad_grid_or_base_raises_scenario_error(cli, small_file):
    with pytest.raises(dg.ScenarioError) as info:
        dg.sweep(SMALL, xi0=XI0, aic2=[0], bar=False)
    assert info.value.path == "aic2"
    p = cli("sweep", small_file, "--aic2", "0", check=False)
    assert p.returncode == 2 and info.value.got in p.stderr
    with pytest.raises(dg.ScenarioError) as info:
        dg.sweep({"actuators": [{"start": 0.2}, {"start": 0.8}]}, bar=False)
    assert info.value.path == "actuators"
    with pytest.raises(dg.ScenarioError) as info:
        dg.sweep(SMALL, xi0=[-5], aic2=[1], bar=False)
    assert info.value.path == "actuators[0].start" and "sweep point" in str(info.value)


KILLED_SWEEP = """
import sys, diffusion_guidance as dg
dg.sweep({small!r}, xi0={xi0!r}, aic2={aic2!r}, out=sys.argv[1], workers=1, bar=False)
"""


def rows_in(path):
    if not path.exists():
        return 0
    return max(0, sum(1 for line in path.read_text().splitlines() if line) - 1)


def test_a_killed_sweep_resumes_from_its_csv_solving_only_the_missing_points(tmp_path, cli_sweep):
    out = tmp_path / "sweep.csv"
    code = KILLED_SWEEP.format(small=SMALL, xi0=XI0, aic2=AIC2)
    p = subprocess.Popen([sys.executable, "-c", code, str(out)])
    try:
        wait_for(lambda: rows_in(out) >= 2 or p.poll() is not None, 120, "two rows in the CSV")
    finally:
        p.kill()
        p.wait()
    kept = rows_in(out)
    assert 2 <= kept < 6, f"the sweep was not killed midway ({kept} rows)"
    # A kill in the middle of a write leaves half a line: it is dropped, its point solved.
    with open(out, "a") as f:
        f.write("0.4,10,3.73")
    solved = []
    table = dg.sweep(SMALL, xi0=XI0, aic2=AIC2, out=str(out), bar=False,
                     progress=lambda r: solved.append(r["row"]))
    assert len(solved) == 6 - kept
    assert without_seconds(dg.sweep_csv(table)) == without_seconds(cli_sweep)
    assert without_seconds(out.read_text()) == without_seconds(cli_sweep)
    again = []
    dg.sweep(SMALL, xi0=XI0, aic2=AIC2, out=str(out), bar=False, progress=again.append)
    assert again == [], "a complete CSV solves nothing"


def test_a_dask_sweep_that_loses_a_worker_midway_loses_no_point(tmp_path, cli_sweep):
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "dask.csv"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(2)
        pids = client.run(os.getpid)
        outcome = {}

        def run():
            try:
                outcome["table"] = dg.sweep(SMALL, xi0=XI0, aic2=AIC2, client=client,
                                            out=str(out), bar=False)
            except BaseException as e:  # reported below
                outcome["error"] = e

        t = threading.Thread(target=run)
        t.start()
        victim = sorted(pids)[0]

        def victim_busy():
            return bool(client.processing().get(victim)) or not t.is_alive()

        wait_for(victim_busy, 120, "a task on the first worker")
        assert t.is_alive() and rows_in(out) < 6, "the sweep ended before the kill"
        os.kill(pids[victim], signal.SIGKILL)
        t.join(300)
        assert not t.is_alive(), "the sweep did not finish after the kill"
        assert "error" not in outcome, outcome.get("error")
        assert victim not in client.scheduler_info()["workers"], "the worker was not killed"
    table = outcome["table"]
    assert len(table) == 6
    assert without_seconds(dg.sweep_csv(table)) == without_seconds(cli_sweep)
    assert without_seconds(out.read_text()) == without_seconds(cli_sweep)


def test_an_out_file_of_another_sweep_is_refused_untouched(tmp_path):
    out = tmp_path / "square.csv"
    text = "xi0,yi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds\n0.3,0.3,1,1,1,1,1,0.1\n"
    out.write_text(text)
    with pytest.raises(dg.ScenarioError) as info:
        dg.sweep(SMALL, xi0=XI0, aic2=AIC2, out=str(out), bar=False)
    assert info.value.path == "out" and "header" in str(info.value)
    assert out.read_text() == text
