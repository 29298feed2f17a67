"""The CLI's scripting options from Python: ``set=`` on every function, ``solve``'s
``warm_start``, ``converged`` and ``mode_tolerance``, the sweep over any fields, and the
provenance file beside a sweep's CSV — each against the CLI with the same options."""

import json

import pytest

import diffusion_guidance as dg

from conftest import SMALL, without_seconds
from test_solve import drop_seconds


def test_set_is_the_clis_set_on_every_function(cli, small_file, tmp_path):
    cli("solve", small_file, "--set", "modes=4", "--set", "actuators[0].start=0.3",
        "--out", tmp_path / "r.json")
    theirs = (tmp_path / "r.json").read_text()
    for edits in ({"modes": 4, "actuators[0].start": 0.3},
                  ["modes=4", "actuators[0].start=0.3"]):
        r = dg.solve(SMALL, set=edits, bar=False)
        assert r.scenario["modes"] == 4 and r.scenario["actuators"][0]["start"] == 0.3
        assert drop_seconds(r.json()) == drop_seconds(theirs)
    assert dg.validate(SMALL, set={"advection": 0.5})["advection"] == 0.5
    c = dg.compare(SMALL, set={"ic_norm_squared": 2})
    assert c.ap.scenario["ic_norm_squared"] == 2
    parked = dg.stationary(SMALL, set={"actuators[1]": {"start": 0.7}})
    assert parked["positions"].shape == (2,)
    # a bad edit names the field as the CLI does
    with pytest.raises(dg.ScenarioError) as info:
        dg.solve(SMALL, set={"modse": 4}, bar=False)
    p = cli("solve", small_file, "--set", "modse=4", check=False)
    assert p.returncode == 2 and info.value.path == "modse"
    assert str(info.value).split(": ", 1)[1] in p.stderr


def test_a_warm_start_is_the_clis_and_a_misfit_is_refused(cli, small_file, tmp_path):
    first = dg.solve(SMALL, bar=False)
    (tmp_path / "first.json").write_text(first.json())
    cli("solve", small_file, "--warm-start", tmp_path / "first.json", "--out",
        tmp_path / "r.json")
    for given in (first, first.json(), json.loads(first.json())):
        r = dg.solve(SMALL, warm_start=given, bar=False)
        assert "warm start" in [run["start"] for run in json.loads(r.json())["runs"]]
        assert drop_seconds(r.json()) == drop_seconds((tmp_path / "r.json").read_text())
    with pytest.raises(dg.ScenarioError) as info:
        dg.solve(dict(SMALL, intervals=12), warm_start=first, bar=False)
    assert info.value.path == "warm_start" and "K = 10" in str(info.value)
    with pytest.raises(dg.ScenarioError):
        dg.solve(SMALL, warm_start=first, converged=True, bar=False)


def test_converged_doubles_the_modes_as_the_cli_does(cli, tmp_path):
    scenario = {"modes": 3, "intervals": 10}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scenario))
    cli("solve", path, "--converged", "--mode-tolerance", "1e-3", "--out", tmp_path / "r.json")
    seen = []
    r = dg.solve(scenario, converged=True, mode_tolerance=1e-3, bar=False, progress=seen.append)
    assert r.scenario["modes"] > 3
    assert {d["phase"] for d in seen} >= {"solve at N = 3"}
    assert drop_seconds(r.json()) == drop_seconds((tmp_path / "r.json").read_text())
    with pytest.raises(dg.ScenarioError) as info:
        dg.solve(scenario, mode_tolerance=1e-3, bar=False)
    assert info.value.path == "mode_tolerance"


def test_a_sweep_over_fields_is_the_clis_grid_sweep(cli, small_file, tmp_path):
    out = tmp_path / "grid.csv"
    cli("sweep", small_file, "--grid", "actuators[0].start=0.2:0.3:0.1",
        "--grid", "ic_norm_squared=1,10", "--out", out)
    theirs = out.read_text()
    for fields in ({"actuators[0].start": "0.2:0.3:0.1", "ic_norm_squared": [1, 10]},
                   ["actuators[0].start=0.2:0.3:0.1", "ic_norm_squared=1,10"]):
        table = dg.sweep(SMALL, fields=fields, bar=False)
        assert list(table.columns) == theirs.splitlines()[0].split(",")
        assert list(table["ic_norm_squared"]) == [1, 10, 1, 10]
        ours = without_seconds("\n".join(
            [",".join(table.columns)]
            + [",".join(repr(v) if isinstance(v, float) else str(v) for v in row)
               for row in table.itertuples(index=False)]))
        # the values as the CLI prints them (shortest round trip, integers without ".0")
        assert len(ours.splitlines()) == len(theirs.splitlines())
        for a, b in zip(without_seconds(theirs).splitlines()[1:], table.itertuples(index=False)):
            assert [float(x) for x in a.split(",")] == [float(x) for x in list(b)[:-1]]
    # a team: the second actuator's start swept
    team = dg.sweep(SMALL, set={"actuators[1]": {"start": 0.7}},
                    fields={"actuators[1].start": [0.6, 0.8]}, bar=False)
    assert list(team["actuators[1].start"]) == [0.6, 0.8]
    with pytest.raises(dg.ScenarioError) as info:
        dg.sweep(SMALL, fields={"modes": "4,4.5"}, bar=False)
    assert "modes" in info.value.path


def test_a_sweep_over_fields_resumes_from_its_out_file(tmp_path, cli, small_file):
    out = tmp_path / "grid.csv"
    fields = {"ic_norm_squared": [1, 2, 3]}
    first = dg.sweep(SMALL, fields={"ic_norm_squared": [1, 3]}, out=out, bar=False)
    seen = []
    again = dg.sweep(SMALL, fields=fields, out=out, bar=False, progress=seen.append)
    assert [d["row"]["ic_norm_squared"] for d in seen] == [2]
    assert list(again["v_ap"])[0] == list(first["v_ap"])[0]
    cli("sweep", small_file, "--grid", "ic_norm_squared=1,2,3", "--out", tmp_path / "c.csv")
    assert without_seconds(out.read_text()) == without_seconds((tmp_path / "c.csv").read_text())


def test_a_sweep_writes_the_clis_provenance_file_beside_its_csv(tmp_path, cli, small_file):
    cli("sweep", small_file, "--xi0", "0.2,0.3", "--aic2", "1", "--out", tmp_path / "c.csv")
    theirs = json.loads((tmp_path / "c.provenance.json").read_text())
    table = dg.sweep(SMALL, xi0=[0.2, 0.3], aic2=[1], out=tmp_path / "p.csv", bar=False)
    ours = json.loads((tmp_path / "p.provenance.json").read_text())
    for side in (theirs, ours, table.attrs["provenance"]):
        side["provenance"].pop("seconds")
    assert ours == theirs
    assert table.attrs["provenance"] == theirs
    assert ours["rows"] == 2 and ours["axes"][0] == {"path": "xi0", "values": [0.2, 0.3]}
