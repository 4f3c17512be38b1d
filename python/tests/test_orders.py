"""Every bad order raises robopack.OrderError (a ValueError) naming the file and the JSON path."""

import json

import pytest

import robopack
from conftest import BAD_ORDERS

CASES = json.loads((BAD_ORDERS / "cases.json").read_text())


def test_every_file_is_a_case():
    files = {p.name for p in BAD_ORDERS.glob("*.json")} - {"cases.json"}
    assert files == {c["file"] for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c["file"] for c in CASES])
def test_bad_order_file(case):
    path = BAD_ORDERS / case["file"]
    with pytest.raises(robopack.OrderError) as e:
        robopack.Order.from_path(path)
    assert case["expect"] in str(e.value)
    assert str(path) in str(e.value)
    assert isinstance(e.value, ValueError)
    with pytest.raises(robopack.OrderError):
        robopack.plan(str(path))


def has_duplicate_keys(text):
    """Whether a JSON text names a key twice in one object (a dict cannot hold that)."""
    def check(pairs):
        keys = [k for k, _ in pairs]
        if len(keys) != len(set(keys)):
            raise KeyError("duplicate")
        return dict(pairs)
    try:
        json.loads(text, object_pairs_hook=check)
    except KeyError:
        return True
    return False


@pytest.mark.parametrize("case", [c for c in CASES if c["file"] != "malformed.json"], ids=lambda c: c["file"])
def test_bad_order_as_dict_and_text(case):
    text = (BAD_ORDERS / case["file"]).read_text()
    if case["file"] == "overflowing-number.json":  # Python reads 1e400 as inf
        with pytest.raises(robopack.OrderError, match=r"^order: items\[1\]\.mass: must be a finite number \(got inf\)"):
            robopack.Order(json.loads(text))
    elif not has_duplicate_keys(text):  # as a dict the second value has replaced the first
        with pytest.raises(robopack.OrderError) as e:
            robopack.Order(json.loads(text))
        assert str(e.value).startswith("order: " + case["expect"])
    with pytest.raises(robopack.OrderError) as e:
        robopack.Order.from_json(text, source="wms-export")
    assert str(e.value).startswith("wms-export: " + case["expect"])


def test_values_that_are_not_json(paper_order):
    d = paper_order.to_dict()
    d["items"][1]["types"] = {"rigid"}  # a set
    with pytest.raises(robopack.OrderError, match=r"order: items\[1\]\.types: a set is not a JSON value"):
        robopack.Order(d)
    d = paper_order.to_dict()
    d["items"][0]["size"][2] = float("nan")
    with pytest.raises(robopack.OrderError, match=r"items\[0\]\.size\[2\]: must be a finite number"):
        robopack.Order(d)
    d = paper_order.to_dict()
    d["container"] = {1: 2}
    with pytest.raises(robopack.OrderError, match="container: key 1 is not a string"):
        robopack.Order(d)


def test_missing_file(tmp_path):
    with pytest.raises(robopack.OrderError, match="no-such.json"):
        robopack.Order.from_path(tmp_path / "no-such.json")
