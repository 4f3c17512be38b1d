"""examples/python: the analyst's CSV-in / CSV-out script on its sample order lines."""

import csv
import subprocess
import sys

from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "examples" / "python" / "pack_orders.py"
LINES = SOURCE_DIR / "examples" / "python" / "order-lines.csv"


def test_pack_orders_csv(tmp_path):
    out = tmp_path / "summary.csv"
    r = subprocess.run([sys.executable, SCRIPT, LINES, "-o", out], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr  # one order cannot be packed: its box is too small
    rows = list(csv.DictReader(out.open()))
    assert [row["order_id"] for row in rows] == ["A-1001", "A-1002", "A-1003", "A-1004"]
    a = rows[0]
    assert a["status"] in ("ok", "partial") and a["items"] == "6" and int(a["packed"]) <= 6
    assert 0 < float(a["fill_pct"]) < 100 and float(a["cog_height_mm"]) > 0
    bad = rows[3]
    assert bad["status"] == "error" and "order A-1004: items[0]: item 'wide-board'" in bad["error"]
    assert "4 orders" in r.stdout


def test_pack_orders_refuses_to_overwrite_its_input(tmp_path):
    lines = tmp_path / "lines.csv"
    lines.write_text(LINES.read_text())
    r = subprocess.run([sys.executable, SCRIPT, lines, "-o", lines], capture_output=True, text=True)
    assert r.returncode != 0 and lines.read_text() == LINES.read_text()
