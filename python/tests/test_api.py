"""robopack's Python API on the paper order, against the CLI's own output."""

import json
import pathlib
import pickle

import pytest

import robopack
from conftest import PAPER_ORDER, run_cli, without_times


def test_plan_evaluate_paper_order(paper_order):
    plan = robopack.plan(paper_order)
    m = plan.metrics
    assert m.items_total == 11
    assert 0 < m.items_packed <= 11
    assert plan.planner == "robopack" and plan.seed == 1
    assert len(plan.items) == 11 and [p.id for p in plan.items] == paper_order.item_ids
    assert set(plan.sequence) == {p.id for p in plan.items if p.packed}
    assert plan.status in ("ok", "partial")
    packed = [p for p in plan.items if p.packed]
    assert all(len(p.position) == 3 and p.orientation for p in packed)
    again = robopack.evaluate(paper_order, plan)
    assert again.to_dict() == m.to_dict()
    assert "utilization" in m.to_dict() and m.to_dict()["items_total"] == 11
    assert "11" in repr(m) and str(m) != repr(m)


@pytest.mark.parametrize(
    "kwargs,flags",
    [({"seed": 1}, []), ({"seed": 7, "clearance": "1mm"}, ["--seed", "7", "--clearance", "1mm"]),
     ({"clearance": 0.003, "tip_acceleration": 0, "min_support": 0.6},
      ["--clearance", "3mm", "--tip-acceleration", "0", "--min-support", "0.6"])])
def test_to_dict_is_the_cli_json(cli, tmp_path, paper_order, kwargs, flags):
    out = tmp_path / "plan.json"
    run_cli(cli, "plan", PAPER_ORDER, "-o", out, "-q", *flags)
    expected = json.loads(out.read_text())
    got = robopack.plan(paper_order, **kwargs).to_dict()
    assert without_times(got) == without_times(expected)
    assert set(got["summary"]) == set(expected["summary"])
    # to_json(indent=2) is the file's text except the time.
    assert json.loads(robopack.plan(paper_order, **kwargs).to_json())["format"] == "robopack.plan/1"


def test_plan_round_trips(paper_order):
    plan = robopack.plan(paper_order, seed=3)
    d = plan.to_dict()
    assert robopack.Plan.from_dict(d, paper_order).to_dict() == d
    assert robopack.Plan.from_json(plan.to_json(), paper_order).to_dict() == d
    assert robopack.Plan.from_json(plan.to_json(indent=None), PAPER_ORDER).to_dict() == d
    back = pickle.loads(pickle.dumps(plan))
    assert back.to_dict() == d and back.order.to_dict() == paper_order.to_dict()


def test_plan_from_a_file(tmp_path, paper_order):
    path = tmp_path / "p.json"
    plan = robopack.plan(paper_order)
    path.write_text(plan.to_json())
    assert robopack.Plan.from_path(path, paper_order).to_dict() == plan.to_dict()


def test_bad_plan_raises_order_error(paper_order):
    d = robopack.plan(paper_order).to_dict()
    d["items"][2]["id"] = "no-such-item"
    with pytest.raises(robopack.OrderError, match=r"plan: items\[2\]\.id: no item 'no-such-item'"):
        robopack.Plan.from_dict(d, paper_order)
    with pytest.raises(robopack.OrderError, match="malformed JSON"):
        robopack.Plan.from_json("{", paper_order)
    with pytest.raises(TypeError):
        robopack.evaluate(paper_order, 42)


def test_order_sources_agree(paper_order):
    text = PAPER_ORDER.read_text()
    as_dict = json.loads(text)
    for o in (robopack.Order(as_dict), robopack.Order(text), robopack.Order(str(PAPER_ORDER)),
              robopack.Order(PAPER_ORDER), robopack.Order.from_dict(as_dict), robopack.Order.from_json(text),
              robopack.Order(paper_order.to_dict()), pickle.loads(pickle.dumps(paper_order))):
        assert o.to_dict() == paper_order.to_dict()
    assert len(paper_order) == 11 and paper_order.container_size == pytest.approx((0.32, 0.27, 0.36))
    # The SI form plans as the original does.
    si = robopack.Order(paper_order.to_dict())
    assert without_times(robopack.plan(si).to_dict()) == without_times(robopack.plan(paper_order).to_dict())
    # plan() takes what Order() takes.
    assert without_times(robopack.plan(str(PAPER_ORDER)).to_dict()) == without_times(
        robopack.plan(paper_order).to_dict())


def test_options_are_checked(paper_order):
    with pytest.raises(TypeError):
        robopack.plan(paper_order, clearence="2mm")  # misspelt
    with pytest.raises(TypeError):
        robopack.plan(paper_order, 1, "robopack")  # options are keywords
    with pytest.raises(TypeError, match="clearance"):
        robopack.plan(paper_order, clearance=[2])
    with pytest.raises(ValueError, match="clearance: 'abc' is not a length"):
        robopack.plan(paper_order, clearance="abc")
    with pytest.raises(ValueError, match="clearance"):
        robopack.plan(paper_order, clearance="0.2m")  # must be below 0.1 m
    with pytest.raises(ValueError, match="min_support"):
        robopack.plan(paper_order, min_support=1.5)
    with pytest.raises(ValueError, match="max_suction_load"):
        robopack.plan(paper_order, max_suction_load=0)
    with pytest.raises(ValueError, match="planner"):
        robopack.plan(paper_order, planner="greedy")
    with pytest.raises(TypeError):
        robopack.Order(42)
    # Same option in metres and with a unit: same plan.
    a = robopack.plan(paper_order, clearance="1mm").to_dict()
    b = robopack.plan(paper_order, clearance=0.001).to_dict()
    assert without_times(a) == without_times(b)


def test_pso_planner_matches_cli(cli, tmp_path, paper_order):
    out = tmp_path / "pso.json"
    run_cli(cli, "plan", PAPER_ORDER, "-o", out, "-q", "--planner", "pso", "--iterations", "20", "--particles", "10")
    got = robopack.plan(paper_order, planner="pso", iterations=20, particles=10).to_dict()
    assert without_times(got) == without_times(json.loads(out.read_text()))


def test_generate_matches_cli(cli, tmp_path):
    out = tmp_path / "gen.json"
    run_cli(cli, "generate", "--items", 8, "--seed", 5, "-o", out)
    assert robopack.generate(items=8, seed=5).to_dict() == robopack.Order.from_path(out).to_dict()
    with pytest.raises(ValueError, match="items"):
        robopack.generate(items=0)


def test_report(cli, tmp_path, paper_order):
    plan = robopack.plan(paper_order)
    path = tmp_path / "sub" / "report.html"
    try:
        robopack.report(paper_order, plan, path)
    except ValueError as e:  # built without the viewer (no npm): refused, nothing written
        assert "viewer" in str(e) and not path.exists()
        return
    html = path.read_text()
    assert "robopack-data" in html and paper_order.item_ids[0] in html


def test_docstrings():
    for f in (robopack.plan, robopack.evaluate, robopack.generate, robopack.report, robopack.Order,
              robopack.Plan, robopack.Metrics):
        assert f.__doc__ and len(f.__doc__) > 40, f
    assert "clearance" in robopack.plan.__doc__ and "TypeError" in robopack.plan.__doc__
    stubs = pathlib.Path(robopack.__file__).with_name("__init__.pyi")
    assert stubs.exists() and "def plan(" in stubs.read_text()


def test_complete_keeps_the_partial_plan(cli, tmp_path, paper_order):
    full = robopack.plan(paper_order)
    d = full.to_dict()
    kept = d["sequence"][:4]
    for it in d["items"]:
        if it["id"] not in kept:
            for k in list(it):
                if k != "id":
                    del it[k]
            it["packed"] = False
    d["sequence"] = kept
    del d["metrics"]
    done = robopack.complete(paper_order, d, margin=0.001)
    assert done.metrics.items_packed == 11 and done.status == "ok"
    assert done.sequence[:4] == kept
    by_id = {p.id: p for p in done.items}
    for it in d["items"]:
        if it.get("packed", True):
            assert list(by_id[it["id"]].position) == it["position"]
    # The same as the CLI's plan --keep (without a margin).
    partial = tmp_path / "partial.json"
    partial.write_text(json.dumps(d))
    out = tmp_path / "rest.json"
    run_cli(cli, "plan", PAPER_ORDER, "--keep", partial, "-o", out, "-q")
    assert without_times(json.loads(out.read_text())) == without_times(robopack.complete(paper_order, d).to_dict())
    with pytest.raises(ValueError, match="margin"):
        robopack.complete(paper_order, d, margin=0.5)
    with pytest.raises(ValueError, match="robopack's planner"):
        robopack.complete(paper_order, d, planner="pso")
