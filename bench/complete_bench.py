#!/usr/bin/env python3
"""How long re-planning the rest of a partly packed box takes (robopack.complete).

    PYTHONPATH=build/python /usr/bin/python3 bench/complete_bench.py [--external DIR] [--orders N]

For each order (generated `--items 5 + 7 s mod 21 --seed s`, s = 1..N, and the first N
external orders of DIR in the neutral format, converted by `robopack import-order`), plans it
at the CLI's defaults, then, after each of its placements k = 1 .. packed - 1, plans the rest
with the first k items of the sequence kept and moved 3 mm along x and y as if seen off their
plan (margin 1 mm), as a closed-loop cell would. Prints per order set the CPU time per
re-plan (median, p90, max) and how many of the items not yet placed the re-plan still packs
against the plan's own. A benchmark that prints figures, not a test.
"""

import argparse
import json
import os
import platform
import time

import bench_orders
import robopack


def seen_off(plan_dict, k, off=0.003):
    """The plan with only its first k sequenced items, each moved `off` along x and y, kept
    inside the box by the planner's slack."""
    d = json.loads(json.dumps(plan_dict))
    kept = d["sequence"][:k]
    box = d["container"]["size"]
    for it in d["items"]:
        if it["id"] not in kept:
            d_it = {"id": it["id"], "packed": False}
            it.clear()
            it.update(d_it)
            continue
        for a in (0, 1):
            half = it["size"][a] / 2
            it["position"][a] = min(box[a] - half, it["position"][a] + off)
            it["position"][a] = max(half, it["position"][a])
    d["sequence"] = kept
    d.pop("metrics", None)
    return d


def run_set(name, orders):
    cpu, kept_share = [], []
    for order in orders:
        plan = robopack.plan(order)
        d = plan.to_dict()
        packed = len(d["sequence"])
        for k in range(1, packed):
            partial = seen_off(d, k)
            t = time.process_time()
            rest = robopack.complete(order, partial, margin=0.001)
            cpu.append(time.process_time() - t)
            kept_share.append((rest.metrics.items_packed - k, packed - k))
    cpu.sort()
    n = len(cpu)
    packed = sum(a for a, _ in kept_share)
    wanted = sum(b for _, b in kept_share)
    print(f"{name}: {len(orders)} orders, {n} re-plans: CPU per re-plan median {1e3 * cpu[n // 2]:.1f} ms, "
          f"p90 {1e3 * cpu[min(n - 1, int(0.9 * n))]:.1f} ms, max {1e3 * cpu[-1]:.1f} ms; beyond the kept items the "
          f"re-plans packed {packed} items where the plan packed {wanted} ({100.0 * packed / max(1, wanted):.1f} %)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--orders", type=int, default=30)
    ap.add_argument("--external", default=None, help="folder of external orders (order_*.json)")
    ap.add_argument("--cli", default="build/robopack", help="the robopack binary (for import-order)")
    a = ap.parse_args()
    print(f"# {platform.node()} {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    run_set("generated", bench_orders.generated(a.orders))
    if a.external:
        run_set("external", bench_orders.external(a.external, a.cli, a.orders))


if __name__ == "__main__":
    main()
