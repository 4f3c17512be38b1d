#!/usr/bin/env python3
"""Items packed at the product's defaults (issue 28's figures), on two order sets.

    PYTHONPATH=build/python /usr/bin/python3 bench/packing_bench.py [--generated 200]
        [--external ../shared/data/orders-external] [--cli build/robopack] [--threads 2]

Plans, with robopack.plan at the CLI's defaults (2 mm clearance, the 3 m/s^2 tipping check,
the 40 mm cup filter), the generated orders s = 1..N (`robopack generate --items 5 + 7 s mod
21 --seed s`) and the external orders of a folder (neutral format, converted by `robopack
import-order`), and prints per set: items packed, orders fully packed, orders fully packed at
a fill (items' volume / box volume) of 60 % or more, soft-rule pairs per order, plans valid
(no overlap, nothing outside), the unpacked items by reason, and the planning CPU time. The
planner's budgets count work, so the figures do not depend on the machine's load. A
benchmark that prints figures, not a test.
"""

import argparse
import collections
import os
import platform
import time
from concurrent.futures import ThreadPoolExecutor

import bench_orders
import robopack


def fill(order):
    """The items' volume over the box's (both in the order file's units)."""
    d = order.to_dict()
    box = d["container"]["size"]
    vol = sum(it.get("quantity", 1) * it["size"][0] * it["size"][1] * it["size"][2] for it in d["items"])
    return vol / (box[0] * box[1] * box[2]) if box[0] * box[1] * box[2] > 0 else 0.0


def measure(name, orders, threads):
    def one(order):
        t = time.process_time()
        p = robopack.plan(order)
        return p, time.process_time() - t

    with ThreadPoolExecutor(max_workers=threads) as pool:
        results = list(pool.map(one, orders))
    t = collections.Counter()
    reasons = collections.Counter()
    cpu = []
    for order, (plan, c) in zip(orders, results):
        m = plan.metrics.to_dict()
        f = fill(order)
        t["orders"] += 1
        t["items"] += m["items_total"]
        t["packed"] += m["items_packed"]
        full = m["items_packed"] == m["items_total"]
        t["full"] += full
        if f >= 0.6:
            t["dense"] += 1
            t["dense_full"] += full
        t["pairs"] += m["rule_violations"]
        t["valid"] += m["overlap_volume_m3"] <= 1e-12 and m["outside_volume_m3"] <= 1e-12
        for it in plan.to_dict()["items"]:
            if not it.get("packed", True):
                reasons[it.get("reason", "?").split(":")[0][:80]] += 1
        cpu.append(c)
    cpu.sort()
    n = max(1, t["orders"])
    print(f"\n{name}: {t['orders']} orders, {t['items']} items")
    print(f"  items packed {100.0 * t['packed'] / max(1, t['items']):.2f} %, orders fully packed "
          f"{100.0 * t['full'] / n:.1f} %, at fill >= 60 % {100.0 * t['dense_full'] / max(1, t['dense']):.1f} % "
          f"({t['dense']} orders), soft-rule pairs per order {t['pairs'] / n:.2f}, plans valid "
          f"{100.0 * t['valid'] / n:.1f} %")
    print(f"  planning CPU per order: median {1e3 * cpu[len(cpu) // 2]:.0f} ms, p90 "
          f"{1e3 * cpu[min(len(cpu) - 1, int(0.9 * len(cpu)))]:.0f} ms, max {1e3 * cpu[-1]:.0f} ms")
    for r, k in reasons.most_common():
        print(f"  unpacked {k:4d}: {r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--generated", type=int, default=200)
    ap.add_argument("--external", default=None, help="folder of external orders (order_*.json)")
    ap.add_argument("--cli", default="build/robopack", help="the robopack binary (for import-order)")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    print(f"# {platform.node()} {platform.machine()}, {os.cpu_count()} cores, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; robopack.plan at the CLI's defaults")
    if a.generated:
        measure(f"generated 1-{a.generated}", bench_orders.generated(a.generated), a.threads)
    if a.external:
        ext = bench_orders.external(a.external, a.cli)
        measure(f"external ({len(ext)})", ext, a.threads)

if __name__ == "__main__":
    main()
