"""robopack.distributed on a real 2-worker dask.distributed LocalCluster."""

import json
import os

import pytest

distributed = pytest.importorskip("dask.distributed", reason="Dask is Debian's python3-distributed")

import robopack  # noqa: E402
import robopack.distributed as rd  # noqa: E402
from conftest import BAD_ORDERS, PAPER_ORDER, without_times  # noqa: E402


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        c.wait_for_workers(2)
        yield c


def orders_with_a_bad_one():
    bad = json.loads((BAD_ORDERS / "negative-size.json").read_text())
    return [robopack.generate(items=10, seed=1), PAPER_ORDER, bad, robopack.generate(items=14, seed=2).to_dict(),
            str(BAD_ORDERS / "unknown-type.json"), robopack.generate(items=10, seed=1)]


def test_plan_many_equals_serial_calls(client):
    assert len(client.scheduler_info()["workers"]) == 2
    orders = orders_with_a_bad_one()
    results = rd.plan_many(orders, client=client, seed=4, clearance="1mm")
    assert len(results) == len(orders)
    for k, (order, got) in enumerate(zip(orders, results)):
        if k == 2:
            assert isinstance(got, robopack.OrderError)
            assert "items[3].size[1]: must be > 0 (got -70)" in str(got)
        elif k == 4:
            assert isinstance(got, robopack.OrderError)
            assert "unknown-type.json: items[2].types[0]: unknown type 'squishy'" in str(got)
        else:
            expected = robopack.plan(robopack.Order(order), seed=4, clearance="1mm")
            assert isinstance(got, robopack.Plan), got
            assert without_times(got.to_dict()) == without_times(expected.to_dict())
    # Equal orders are two tasks, two results.
    assert results[0] is not results[5]


def test_errors_raise_and_options_checked_before_any_task(client):
    with pytest.raises(robopack.OrderError, match="must be > 0"):
        rd.plan_many(orders_with_a_bad_one(), client=client, errors="raise")
    with pytest.raises(TypeError):
        rd.plan_many([PAPER_ORDER], client=client, clearence="1mm")
    with pytest.raises(ValueError, match="clearance"):
        rd.plan_many([PAPER_ORDER], client=client, clearance="wide")
    assert rd.plan_many([], client=client) == []


def test_plan_many_starts_its_own_local_cluster():
    results = rd.plan_many([PAPER_ORDER, "{not json"], n_workers=2)
    assert isinstance(results[0], robopack.Plan) and results[0].metrics.items_total == 11
    assert isinstance(results[1], robopack.OrderError) and "malformed JSON" in str(results[1])


def test_local_client_starts_workers_without_dasks_malloc_trim_threshold(client):
    # The module's `client` fixture is a plain LocalCluster: its nanny has set
    # MALLOC_TRIM_THRESHOLD_=65536 for its workers and in this process (pack ~30 % slower).
    assert set(client.run(lambda: os.environ.get("MALLOC_TRIM_THRESHOLD_")).values()) == {"65536"}
    with rd.local_client(n_workers=1) as own:
        own.wait_for_workers(1)
        assert list(own.run(lambda: os.environ.get("MALLOC_TRIM_THRESHOLD_")).values()) == [None]
        cluster = own.cluster
    assert cluster.status.name == "closed"  # closing the client stopped its cluster


def test_pack_many_equals_serial_calls(client, tmp_path):
    quick = {"execute": False, "candidates": 1, "report": False}
    bad = json.loads((BAD_ORDERS / "zero-mass.json").read_text())
    orders = [PAPER_ORDER, bad, robopack.generate(items=6, seed=3)]
    results = rd.pack_many(orders, client=client, out_dir=tmp_path / "runs", **quick)
    assert isinstance(results[1], robopack.OrderError) and "items[0].mass: must be > 0" in str(results[1])
    for k in (0, 2):
        expected = robopack.pack(orders[k], **quick)
        got = results[k]
        assert isinstance(got, robopack.PackResult), got
        assert got.status == expected.status and got.summary == expected.summary
        assert without_times(got.plan.to_dict()) == without_times(expected.plan.to_dict())
        assert without_times(got.verify) == without_times(expected.verify)
        run = tmp_path / "runs" / f"{k + 1:04d}"
        assert without_times(json.loads((run / "pack.json").read_text())) == without_times(got.to_dict())
        with pytest.raises(ValueError, match="another process"):
            got.write(tmp_path / "again")
    assert not (tmp_path / "runs" / "0002").exists()
    with pytest.raises(TypeError):
        rd.pack_many([PAPER_ORDER], client=client, no_execute=True)
