"""robopack.pack (the whole job, execute off to keep it short) and robopack.verify, against the CLI."""

import json
import os
import pickle
import signal
import subprocess
import sys
import textwrap

import pytest

import robopack
from conftest import PAPER_ORDER, run_cli, without_times

# One candidate, no execution: the stages arrange, motion, verify and report, in seconds.
QUICK = {"execute": False, "candidates": 1}


@pytest.fixture(scope="module")
def cli_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    r = subprocess.run([cli, "pack", str(PAPER_ORDER), "-o", str(out), "-q", "--no-execute", "--candidates", "1"],
                       capture_output=True, text=True)
    assert r.returncode in (0, 2), r.stderr
    return out


@pytest.fixture(scope="module")
def py_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("py") / "run"
    return robopack.pack(robopack.Order.from_path(PAPER_ORDER), out, **QUICK), out


def load(path):
    return json.loads(path.read_text())


def comparable(doc):
    """A run folder's JSON without times."""
    return without_times(doc)


def test_pack_result(py_run):
    result, out = py_run
    assert result.status in ("ok", "partial")
    assert list(result.stages) == ["arrange", "motion", "verify", "report"]
    assert result.plan.metrics.items_total == 11 and result.metrics.items_total == 11
    assert result.execution is None and result.verify is not None and result.trajectories is not None
    assert result.report_html and "robopack-data" in result.report_html
    assert set(result.files) >= {"plan.json", "pack.json", "verify.json", "trajectories.json", "report.html"}
    assert result.to_dict() == load(out / "pack.json")
    assert result.plan.to_dict() == load(out / "plan.json")
    no_pictures = lambda d: {k: v for k, v in d.items() if k != "pictures"}  # noqa: E731
    assert no_pictures(result.verify) == no_pictures(load(out / "verify.json"))
    assert result.summary.startswith(result.status)


def test_pack_files_are_the_cli_files(py_run, cli_run):
    result, out = py_run
    def read(folder, name):  # the run folder's own path (in pictures' paths) as RUN
        return json.loads((folder / name).read_text().replace(str(folder), "RUN"))

    for name in ("plan.json", "metrics.json", "verify.json", "trajectories.json", "pack.json"):
        assert comparable(read(out, name)) == comparable(read(cli_run, name)), name


def test_pack_in_memory_and_write(py_run, tmp_path):
    result, out = py_run
    again = robopack.pack(str(PAPER_ORDER), **QUICK)
    assert again.files == []
    assert without_times(again.plan.to_dict()) == without_times(result.plan.to_dict())
    files = again.write(tmp_path / "later")
    assert "pack.json" in files and (tmp_path / "later" / "plan.json").exists()


def test_pack_chooses_the_box_as_the_cli_does(cli, tmp_path):
    # Largest first; the 400 x 300 x 250 mm box is the smallest that takes the paper order.
    boxes = [("600mm", "400mm", "400mm"), (0.25, 0.25, 0.25), (0.4, "30cm", 0.25)]
    stages = {"motion": False, "verify": False, "report": False}
    result = robopack.pack(PAPER_ORDER, tmp_path / "py", boxes=boxes, **stages)
    assert result.box["chosen"] == 2 and result.box["size_m"] == [0.4, 0.3, 0.25]
    assert "order.json" in result.files
    assert load(tmp_path / "py" / "order.json")["container"]["size"] == [0.4, 0.3, 0.25]
    again = pickle.loads(pickle.dumps(result))
    assert again.box == result.box and again.plan.to_dict() == result.plan.to_dict()
    r = subprocess.run([cli, "pack", str(PAPER_ORDER), "-o", str(tmp_path / "cli"), "-q", "--no-motion", "--no-verify",
                        "--no-report", "--boxes", "600x400x400mm,0.25x0.25x0.25,400x300x250mm"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "the smallest that takes every item" in r.stdout
    for name in ("plan.json", "order.json"):
        assert without_times(load(tmp_path / "py" / name)) == without_times(load(tmp_path / "cli" / name)), name
    with pytest.raises(TypeError, match=r"boxes\[0\]"):
        robopack.pack(PAPER_ORDER, boxes=[(0.4, 0.3)], **stages)
    with pytest.raises(ValueError, match=r"boxes\[0\]"):
        robopack.pack(PAPER_ORDER, boxes=[(0.4, 0.3, 30.0)], **stages)


def test_pack_boxes_shares_an_order_out_as_the_cli_does(cli, tmp_path):
    stages = {"motion": False, "verify": False, "report": False}
    result = robopack.pack_boxes(PAPER_ORDER, tmp_path / "py", max_boxes=3, boxes=[(0.25, 0.25, 0.25)], **stages)
    assert result.split and len(result.boxes) == 2 and result.unpacked == []
    assert result.status == "ok" and result.summary == "ok: 11 of 11 items packed in 2 boxes"
    assert sum(b.metrics.items_packed for b in result.boxes) == 11
    assert result.to_dict() == load(tmp_path / "py" / "pack.json")
    assert result.boxes[1].plan.to_dict() == load(tmp_path / "py" / "box-2" / "plan.json")
    assert "box-1/order.json" in result.files and "order.json" in result.boxes[0].files
    again = pickle.loads(pickle.dumps(result))
    assert again.summary == result.summary and again.boxes[0].plan.to_dict() == result.boxes[0].plan.to_dict()
    r = subprocess.run([cli, "pack", str(PAPER_ORDER), "-o", str(tmp_path / "cli"), "-q", "--no-motion", "--no-verify",
                        "--no-report", "--boxes", "250x250x250mm", "--max-boxes", "3"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("box-1/plan.json", "box-2/plan.json", "box-2/order.json"):
        assert without_times(load(tmp_path / "py" / name)) == without_times(load(tmp_path / "cli" / name)), name
    # One box enough: the one job, not split.
    one = robopack.pack_boxes(PAPER_ORDER, max_boxes=3, **stages)
    assert not one.split and len(one.boxes) == 1 and one.boxes[0].metrics.items_packed == 11
    with pytest.raises(TypeError, match="max_boxes"):
        robopack.pack_boxes(PAPER_ORDER, **stages)
    with pytest.raises(ValueError, match="max_boxes"):
        robopack.pack_boxes(PAPER_ORDER, max_boxes=0, **stages)
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_boxes'"):
        robopack.pack(PAPER_ORDER, max_boxes=2, **stages)


def test_pack_options_are_checked():
    with pytest.raises(TypeError, match="unexpected keyword argument 'no_execute'"):
        robopack.pack(PAPER_ORDER, no_execute=True)
    with pytest.raises(ValueError, match="clearance"):
        robopack.pack(PAPER_ORDER, clearance="1 inch")
    with pytest.raises(ValueError, match="candidates"):
        robopack.pack(PAPER_ORDER, candidates=0)
    with pytest.raises(TypeError, match="progress"):
        robopack.pack(PAPER_ORDER, progress=3)
    with pytest.raises(robopack.OrderError):
        robopack.pack({"units": "mm"})


def test_progress_and_its_exception(tmp_path):
    events = []

    def progress(e):
        events.append(e)
        if e["stage"] == "motion":
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        robopack.pack(PAPER_ORDER, tmp_path / "run", progress=progress, **QUICK)
    assert events[0]["stage"] == "arrange" and events[0]["started"]
    assert not (tmp_path / "run").exists()  # nothing written


def test_ctrl_c_interrupts_pack(tmp_path):
    child = tmp_path / "child.py"
    child.write_text(textwrap.dedent(f"""
        import sys, robopack
        def progress(e):
            print(e["stage"], flush=True)
        try:
            robopack.pack({str(PAPER_ORDER)!r}, {str(tmp_path / 'run')!r}, progress=progress)
        except KeyboardInterrupt:
            print("KeyboardInterrupt", flush=True)
            sys.exit(130)
        print("finished", flush=True)
    """))
    p = subprocess.Popen([sys.executable, str(child)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = p.stdout.readline()
    assert first.strip() == "arrange", p.stderr.read()
    p.send_signal(signal.SIGINT)
    rest, err = p.communicate(timeout=600)
    assert p.returncode == 130, (rest, err)
    assert rest.strip().endswith("KeyboardInterrupt")
    assert not (tmp_path / "run").exists()


def test_verify_matches_cli(cli, tmp_path, paper_order):
    plan = robopack.plan(paper_order)
    plan_file = tmp_path / "plan.json"
    plan_file.write_text(plan.to_json())
    expected = json.loads(run_cli(cli, "verify", PAPER_ORDER, plan_file, "--json", "-q"))
    got = robopack.verify(paper_order, plan)
    assert got.status in ("ok", "partial")
    assert without_times(got.to_dict()) == without_times(expected)
    with pytest.raises(TypeError):
        robopack.verify(paper_order, plan, frction=0.5)
