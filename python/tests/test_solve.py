"""dg.solve and the analyses against the CLI: the same text, the same numbers."""

import json
import re
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import diffusion_guidance as dg

from conftest import SMALL

SMALL_2D = {"dimension": 2, "modes": 2, "intervals": 4}
# Two actuators: a solve of a few seconds, long enough to interrupt.
LONG = {"intervals": 100, "actuators": [{"start": 0.3}, {"start": 0.7}]}


def drop_seconds(text):
    """The text without its wall times (the result's and its provenance's)."""
    return re.sub(r'^ +"seconds": [^\n]*\n', "", text, flags=re.M)


@pytest.mark.parametrize("scenario", [SMALL, SMALL_2D], ids=["1d", "2d"])
def test_json_is_the_text_solve_out_writes_but_for_seconds(cli, tmp_path, scenario):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scenario))
    cli("solve", path, "--out", tmp_path / "r.json")
    theirs = (tmp_path / "r.json").read_text()
    ours = dg.solve(scenario, bar=False).json()
    assert '"seconds"' in ours
    assert drop_seconds(ours) == drop_seconds(theirs)


def test_the_stopping_options_are_the_clis_and_the_librarys_to_check(cli, small_file, tmp_path):
    cli("solve", small_file, "--tolerance", "1e-6", "--max-iterations", 30, "--every-start",
        "--out", tmp_path / "r.json")
    r = dg.solve(SMALL, tolerance=1e-6, max_iterations=30, every_start=True, bar=False)
    assert r.provenance["tolerances"]["cost_change"] == 1e-6
    assert drop_seconds(r.json()) == drop_seconds((tmp_path / "r.json").read_text())
    with pytest.raises(dg.ScenarioError) as info:
        dg.solve(SMALL, tolerance=2.0, bar=False)
    assert info.value.path == "tolerance" and info.value.allowed


def test_p1_json_is_the_text_solve_known_ic_writes(cli, tmp_path):
    scenario = dict(SMALL, initial_condition={"coefficients": [1, 0.5, 0, 0, 0, 0]})
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scenario))
    cli("solve", path, "--known-ic", "--out", tmp_path / "r.json")
    r = dg.solve(scenario, known_ic=True, bar=False)
    assert r.problem == "P1" and r.certificate is None
    assert drop_seconds(r.json()) == drop_seconds((tmp_path / "r.json").read_text())


def test_arrays_have_the_documented_shapes_and_the_files_values_in_1d():
    r = dg.solve(SMALL, bar=False)
    d = json.loads(r.json())
    k, m = SMALL["intervals"], 1
    assert r.guidance.shape == (k, m) and r.trajectory.shape == (k + 1, m)
    assert np.array_equal(r.guidance, np.array(d["guidance"]))
    assert np.array_equal(r.trajectory, np.array(d["trajectory"]))
    assert r.cost == d["cost"] and r.lambda_max == d["lambda_max"]
    assert r.certificate == d["certificate"] and r.error_estimate == d["error_estimate"]
    assert r.worst_case_ic.shape == (SMALL["modes"],)
    spectrum = r.spectrum()
    assert spectrum.shape == (SMALL["modes"],)
    assert np.all(np.diff(spectrum) <= 0)
    assert spectrum[0] == pytest.approx(r.lambda_max, rel=1e-12)


def test_arrays_have_an_x_y_axis_on_the_square():
    r = dg.solve(SMALL_2D, bar=False)
    d = json.loads(r.json())
    k = SMALL_2D["intervals"]
    assert r.guidance.shape == (k, 1, 2) and r.trajectory.shape == (k + 1, 1, 2)
    assert np.array_equal(r.guidance.reshape(k, 2), np.array(d["guidance"]))
    n = SMALL_2D["modes"] ** 2
    assert r.worst_case_ic.shape == (n,) and r.spectrum().shape == (n,)
    sim = r.simulate(grid_points=7)
    assert sim["positions"].shape == (len(sim["times"]), 1, 2)
    assert sim["field"].shape == (k + 1, 7, 7)


def test_the_closed_loop_is_the_clis_and_costs_what_the_riccati_sweep_predicts(cli, tmp_path):
    r = dg.solve(SMALL, bar=False)
    (tmp_path / "r.json").write_text(r.json())
    cli("simulate", tmp_path / "r.json", "--grid", 51, "--out", tmp_path / "loop.csv")
    header, *rows = (tmp_path / "loop.csv").read_text().splitlines()
    table = np.array([[float(v) for v in row.split(",")] for row in rows])
    sim = r.simulate(grid_points=51)
    assert header.split(",")[:4] == ["t", "norm", "u1", "xi1"]
    assert np.array_equal(sim["times"], table[:, 0])
    assert np.array_equal(sim["norms"], table[:, 1])
    assert np.array_equal(sim["controls"][:, 0], table[:, 2])
    assert sim["field"].shape == (SMALL["intervals"] + 1, 51)
    assert sim["cost"] == pytest.approx(sim["predicted_cost"], rel=1e-4)
    # The same loop from the result file's text and from the scenario with the guidance.
    from_file = dg.simulate(r.json(), grid_points=51)
    given = dg.simulate(SMALL, r.guidance, z0=r.worst_case_ic, grid_points=51)
    for other in (from_file, given):
        assert np.array_equal(other["norms"], sim["norms"])


def test_compare_is_the_clis_experiment(cli, small_file, tmp_path):
    cli("compare", small_file, "--out", tmp_path / "c.json")
    theirs = json.loads((tmp_path / "c.json").read_text())
    c = dg.compare(SMALL)
    assert (c.v_ap, c.v_p1) == (theirs["v_ap"], theirs["v_p1"])
    assert json.loads(c.ap.json()) == theirs["ap"]
    assert json.loads(c.p1.json()) == theirs["p1"]
    assert c.gap == theirs["gap"] and c.gap >= 0


def test_the_best_parked_placement_is_no_worse_than_parking_at_any_swept_start(cli_sweep):
    best = dg.stationary(SMALL)
    assert best["positions"].shape == (1,)
    assert 0 <= best["positions"][0] <= 1
    parked = [float(line.split(",")[4]) for line in cli_sweep.splitlines()[1:]
              if line.split(",")[1] == "1"]
    assert len(parked) == 3 and best["total"] <= min(parked)


def test_schema_is_what_the_cli_prints(cli):
    assert dg.schema() == json.loads(cli("schema").stdout)


def scenario_error(scenario, **kw):
    with pytest.raises(dg.ScenarioError) as info:
        dg.solve(scenario, bar=False, **kw)
    return info.value


@pytest.mark.parametrize("scenario, path", [
    ({"modes": 0}, "modes"),
    ({"actuators": [{"half_width": -1}]}, "actuators[0].half_width"),
    ({"interval": 10}, "interval"),
])
def test_a_bad_scenario_raises_scenario_error_with_the_clis_message(cli, tmp_path, scenario, path):
    e = scenario_error(scenario)
    assert isinstance(e, ValueError)
    assert e.path == path and e.got and e.allowed
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(scenario))
    p = cli("solve", bad, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"diffusion-guidance: {bad}: {e}"


def test_an_out_of_range_field_reports_the_range_the_schema_gives():
    e = scenario_error({"modes": 0})
    modes = next(f for f in dg.schema()["top"] if f["key"] == "modes")
    assert e.got == "got 0"
    bounds = modes["range"]
    assert f"[{bounds['min']:g}, {bounds['max']:g}]" in e.allowed
    assert str(e).endswith(e.allowed)


def test_p1_without_an_initial_condition_names_the_missing_field():
    e = scenario_error(SMALL, known_ic=True)
    assert e.path == "initial_condition" and "missing" in e.got


def test_progress_reports_every_start_finished_last():
    reports = []
    dg.solve(SMALL, progress=reports.append, bar=False)
    assert reports, "the callback was never called"
    fractions = [r["fraction"] for r in reports]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert reports[-1]["finished"] == reports[-1]["starts"] > 1


def test_the_gil_is_released_while_solving():
    started, outcome = threading.Event(), {}

    def first_report(_report):
        started.set()

    def run():
        outcome["result"] = dg.solve(LONG, progress=first_report, bar=False)

    t = threading.Thread(target=run)
    t.start()
    assert started.wait(60), "the solve never reported"
    # Pure Python work on this thread: it can only run while the solve has let go of the GIL.
    total = sum(i * i for i in range(200_000))
    assert total > 0 and t.is_alive(), "this thread ran only after the solve had returned"
    t.join()
    assert outcome["result"].cost["total"] > 0


CTRL_C = """
import sys, time, diffusion_guidance as dg
scenario = {scenario!r}
t0 = time.perf_counter(); dg.solve(scenario, bar=False); full = time.perf_counter() - t0
said = []
def started(report):
    if not said:
        said.append(1)
        print("started", flush=True)
t0 = time.perf_counter()
try:
    dg.solve(scenario, progress=started, bar=False)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", full, time.perf_counter() - t0, flush=True)
"""


def test_ctrl_c_stops_a_solve_well_before_its_end():
    p = subprocess.Popen([sys.executable, "-c", CTRL_C.format(scenario=LONG)],
                         stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    word, full, stopped = out.split()
    assert word == "interrupted"
    assert float(stopped) < float(full) / 2, f"stopped after {stopped} s of a {full} s solve"
