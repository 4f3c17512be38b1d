#!/usr/bin/env python3
"""How many orders `robopack pack --max-boxes N` packs whole, against one box (issue 28, lever 5).

For each order, the arrangement stage of `robopack pack` at the CLI's defaults (the cell's cup,
2 mm clearance, the tipping check; no motion, physics or report, one candidate) in one box, and
with --max-boxes N: the orders fully packed, the orders split and into how many boxes, the items
packed. The budgets count work, so the figures do not depend on the machine.

    PYTHONPATH=build/python python3 bench/boxes_bench.py --generated 200 --external ../shared/data/orders-external
"""

import argparse
import collections
import json
import os
import pathlib
import subprocess
import sys
import tempfile

import bench_orders


def pack(cli, order_file, out, max_boxes):
    args = [cli, "pack", str(order_file), "-o", str(out), "-q", "--json", "--no-motion", "--no-verify", "--no-report",
            "--candidates", "1", "--max-boxes", str(max_boxes)]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode not in (0, 2):
        sys.exit(f"{order_file}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def packed(doc, n):
    """Items packed of a pack --json document of an order of n items (one job, or robopack.boxes/1)."""
    if doc["format"] == "robopack.boxes/1":
        return n - len(doc["unpacked"])
    return int(doc["summary"].split(": ", 1)[1].split(" of ")[0])


def measure(name, orders, cli, max_boxes, tmp):
    one = collections.Counter()
    many = collections.Counter()
    boxes_used = collections.Counter()
    for k, order in enumerate(orders):
        f = pathlib.Path(tmp) / f"{name}-{k}.json"
        f.write_text(order.to_json())
        single = pack(cli, f, pathlib.Path(tmp) / "run1", 1)
        split = pack(cli, f, pathlib.Path(tmp) / "runN", max_boxes)
        n = len(order)
        p1, pn = packed(single, n), packed(split, n)
        one["items"] += p1
        one["orders_full"] += p1 == n
        many["items"] += pn
        many["orders_full"] += pn == n
        boxes = len(split["boxes"]) if split["format"] == "robopack.boxes/1" else 1
        boxes_used[boxes] += 1
        one["total"] += n
    n_orders = len(orders)
    print(f"{name}: {n_orders} orders, {one['total']} items")
    print(f"  one box:        {100 * one['items'] / one['total']:.2f} % items packed, "
          f"{one['orders_full']} orders fully packed ({100 * one['orders_full'] / n_orders:.1f} %)")
    print(f"  --max-boxes {max_boxes}:  {100 * many['items'] / one['total']:.2f} % items packed, "
          f"{many['orders_full']} orders fully packed ({100 * many['orders_full'] / n_orders:.1f} %); "
          "boxes per order: " + ", ".join(f"{b}: {c}" for b, c in sorted(boxes_used.items())))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--generated", type=int, default=200, help="generated orders 1..N (0: none)")
    ap.add_argument("--external", help="a folder of neutral-format orders (../shared/data/orders-external)")
    ap.add_argument("--max-boxes", type=int, default=3)
    ap.add_argument("--cli", default=os.environ.get("ROBOPACK_CLI", "build/robopack"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if a.generated:
            measure("generated", bench_orders.generated(a.generated), a.cli, a.max_boxes, tmp)
        if a.external:
            measure("external", bench_orders.external(a.external, a.cli), a.cli, a.max_boxes, tmp)


if __name__ == "__main__":
    main()
