"""The two order sets the Python benchmarks measure on (bench/packing_bench.py,
bench/complete_bench.py): robopack's generated orders and a folder of external orders in the
neutral format, converted by `robopack import-order`."""

import os
import pathlib
import subprocess
import tempfile

import robopack


def generated(n):
    """Generated orders s = 1..n, as scripts/execute-study makes them (5 + 7 s mod 21 items)."""
    return [robopack.generate(items=5 + (7 * s) % 21, seed=s) for s in range(1, n + 1)]


def external(folder, cli, limit=None):
    """The orders of folder/order_*.json in name order (the first `limit` of them)."""
    files = sorted(f for f in os.listdir(folder) if f.startswith("order_") and f.endswith(".json"))[:limit]
    orders = []
    with tempfile.TemporaryDirectory() as tmp:
        for f in files:
            out = pathlib.Path(tmp) / f
            subprocess.run([cli, "import-order", os.path.join(folder, f), "-o", str(out)], check=True,
                           stdout=subprocess.DEVNULL)
            orders.append(robopack.Order.from_path(str(out)))
    return orders
