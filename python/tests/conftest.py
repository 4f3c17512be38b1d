"""Shared fixtures of the Python tests (run by CTest: python/tests/pytest.cmake sets the paths)."""

import os
import pathlib
import shutil
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("ROBOPACK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PAPER_ORDER = SOURCE_DIR / "examples" / "paper" / "order.json"
BAD_ORDERS = SOURCE_DIR / "tests" / "data" / "bad-orders"


def without_times(value):
    """`value` with every wall-clock figure (keys time_s, *wall_time_s, *planning_time_s) removed;
    simulated times stay."""
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items()
                if not (k == "time_s" or k.endswith("wall_time_s") or k.endswith("planning_time_s"))}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


@pytest.fixture(scope="session")
def cli():
    """The robopack executable of this build (ROBOPACK_CLI), or one on PATH."""
    path = os.environ.get("ROBOPACK_CLI") or shutil.which("robopack")
    if not path:
        pytest.fail("no robopack executable: set ROBOPACK_CLI")
    return path


def run_cli(cli_path, *args):
    """Run the CLI; returns its stdout; fails the test with its stderr when it fails (exit 1 or
    130; 0 ok, 2 partial and 3 failed are results: the command ran and wrote them)."""
    r = subprocess.run([cli_path, *map(str, args)], capture_output=True, text=True)
    assert r.returncode in (0, 2, 3), f"robopack {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}"
    return r.stdout


@pytest.fixture(scope="session")
def paper_order():
    import robopack

    return robopack.Order.from_path(PAPER_ORDER)
