#!/usr/bin/env python3
"""Pack every order of a CSV of order lines (a WMS export) and write a CSV summary.

    python3 examples/python/pack_orders.py examples/python/order-lines.csv -o summary.csv

Input, one line per order line (columns by name, any order; see order-lines.csv):
    order_id, sku, name, width_mm, depth_mm, height_mm, mass_g,
    types (rigid / deformable / breakable / other, ';'-separated, may be empty),
    quantity (default 1), this_side_up (yes/no, default no),
    box_mm (the order's box as W x D x H in mm, e.g. 320x270x360; on any one of its lines,
    else --box).
Output, one line per order in input order: status (ok / partial / failed / error), items,
packed, fill_pct, cog_height_mm, cog_offset_mm, unstable_items, rule_violations, not_packed
(the item ids left out), error (why an order could not be packed: a bad line, an item larger
than its box). An order that fails never stops the others.

--stage plan (default) plans each order; --workers N plans on N Dask worker processes of a
LocalCluster instead of in this process (robopack.distributed.plan_many), or on a running
cluster with --scheduler tcp://HOST:8786.
"""

import argparse
import csv
import os
import sys
import tempfile
from collections import OrderedDict

import robopack

COLUMNS = ["order_id", "status", "items", "packed", "fill_pct", "cog_height_mm", "cog_offset_mm",
           "unstable_items", "rule_violations", "not_packed", "error"]


class LineError(ValueError):
    pass


def number(row, key, line):
    text = (row.get(key) or "").strip()
    try:
        return float(text)
    except ValueError:
        raise LineError(f"line {line}: {key}: {text!r} is not a number") from None


def box_size(text, where):
    parts = text.lower().replace("mm", "").split("x")
    try:
        size = [float(p) for p in parts]
    except ValueError:
        size = []
    if len(size) != 3:
        raise LineError(f"{where}: box {text!r} is not W x D x H in mm (e.g. 320x270x360)")
    return size


def read_orders(path, default_box):
    """OrderedDict order_id -> an order dict in robopack's format, or a LineError."""
    lines = OrderedDict()
    with open(path, newline="", encoding="utf-8") as f:
        for line, row in enumerate(csv.DictReader(f), start=2):
            lines.setdefault(row["order_id"].strip(), []).append((line, row))
    orders = OrderedDict()
    for order_id, rows in lines.items():
        try:
            items, box = [], None
            for line, row in rows:
                if (row.get("box_mm") or "").strip():
                    box = box_size(row["box_mm"].strip(), f"line {line}")
                types = [t.strip() for t in (row.get("types") or "").split(";") if t.strip()]
                item = {"id": row["sku"].strip(), "name": (row.get("name") or "").strip(),
                        "size": [number(row, k, line) for k in ("width_mm", "depth_mm", "height_mm")],
                        "mass": number(row, "mass_g", line), "types": types,
                        "quantity": int(number(row, "quantity", line)) if (row.get("quantity") or "").strip() else 1}
                if (row.get("this_side_up") or "").strip().lower() in ("yes", "y", "true", "1"):
                    item["this_side_up"] = True
                items.append(item)
            if box is None:
                box = default_box
            orders[order_id] = {"format": "robopack.order/1", "name": order_id, "units": "mm", "mass_units": "g",
                                "container": {"size": box}, "items": items}
        except LineError as e:
            orders[order_id] = e
    return orders


def summary_row(order_id, result):
    if isinstance(result, BaseException):
        return {"order_id": order_id, "status": "error", "error": str(result)}
    m = result.metrics
    return {"order_id": order_id, "status": result.status, "items": m.items_total, "packed": m.items_packed,
            "fill_pct": f"{100 * m.utilization:.1f}", "cog_height_mm": f"{1000 * m.cog_height:.1f}",
            "cog_offset_mm": f"{1000 * m.cog_offset:.1f}", "unstable_items": m.unstable_items,
            "rule_violations": m.rule_violations,
            "not_packed": ";".join(p.id for p in result.items if not p.packed), "error": ""}


def plan_all(orders, args):
    """order_id -> a robopack.Plan, or the exception that says why the order has none."""
    options = {"seed": args.seed, "clearance": args.clearance}
    results = OrderedDict()
    for order_id, o in orders.items():
        try:  # A bad order (an item larger than its box, ...) is reported in its row.
            results[order_id] = o if isinstance(o, BaseException) else robopack.Order.from_dict(o, source=f"order {order_id}")
        except robopack.OrderError as e:
            results[order_id] = e
    todo = [k for k, o in results.items() if isinstance(o, robopack.Order)]
    if args.workers or args.scheduler:
        import robopack.distributed as rd

        client = None
        if args.scheduler:
            from dask.distributed import Client

            client = Client(args.scheduler)
        plans = rd.plan_many([results[k] for k in todo], client=client, n_workers=args.workers, **options)
        if client is not None:
            client.close()
    else:
        plans = [robopack.plan(results[k], **options) for k in todo]
    results.update(zip(todo, plans))
    return results


def write_csv(path, rows):
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".summary-", suffix=".csv", dir=folder)
    with os.fdopen(fd, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)  # Complete or not at all.


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("lines", help="CSV of order lines")
    ap.add_argument("-o", "--output", required=True, help="CSV summary to write")
    ap.add_argument("--box", default="320x270x360", help="box for orders without box_mm [mm] (default 320x270x360)")
    ap.add_argument("--seed", type=int, default=1, help="planner seed (default 1)")
    ap.add_argument("--clearance", default="2mm", help="gap per side (default 2mm)")
    ap.add_argument("--workers", type=int, default=0, help="plan on N Dask worker processes (LocalCluster)")
    ap.add_argument("--scheduler", help="plan on a running Dask cluster: its scheduler address")
    args = ap.parse_args()
    if os.path.abspath(args.output) == os.path.abspath(args.lines):
        sys.exit("pack_orders: the output would overwrite the input")
    try:
        orders = read_orders(args.lines, box_size(args.box, "--box"))
    except (OSError, KeyError, LineError) as e:
        sys.exit(f"pack_orders: {args.lines}: {e}")
    results = plan_all(orders, args)
    rows = [summary_row(k, r) for k, r in results.items()]
    write_csv(args.output, rows)
    counts = {}
    for r in rows:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    print(f"{len(rows)} orders: " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items())) + f"; wrote {args.output}")
    return 0 if counts.get("error", 0) == 0 and counts.get("failed", 0) == 0 else 2


if __name__ == "__main__":
    sys.exit(main())
