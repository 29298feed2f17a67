"""Fixtures: the CLI (`diffusion-guidance`, the reference every Python result is checked
against) and the small scenario the tests solve."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# Small enough that a sweep point takes a second or two on one thread.
SMALL = {"modes": 6, "intervals": 10}
# The sweep grid of the tests: 3 starts × 2 values of a_IC².
XI0, AIC2 = "0.2:0.4:0.1", "1,10"


def cli_path():
    given = os.environ.get("DG_CLI")
    if given:
        return Path(given)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "diffusion-guidance"


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with arguments; returns the completed process (text, not checked)."""
    path = cli_path()
    if not path.exists():
        pytest.fail(f"no CLI at {path}: build it (cargo build --release) or set DG_CLI")

    def run(*args, check=True):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True,
                           cwd=ROOT)
        if check and p.returncode != 0:
            raise AssertionError(f"diffusion-guidance {' '.join(map(str, args))}: {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def small_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "small.json"
    path.write_text(json.dumps(SMALL))
    return path


@pytest.fixture(scope="session")
def cli_sweep(cli, small_file, tmp_path_factory):
    """The CLI's sweep CSV of the small scenario on the test grid."""
    out = tmp_path_factory.mktemp("cli-sweep") / "sweep.csv"
    cli("sweep", small_file, "--xi0", XI0, "--aic2", AIC2, "--out", out)
    return out.read_text()


def without_seconds(csv_text):
    """A sweep CSV without its last column (each point's wall time)."""
    return "\n".join(line.rsplit(",", 1)[0] for line in csv_text.splitlines())
