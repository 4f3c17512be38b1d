#!/usr/bin/env python3
"""Orders per second from Python: a loop, threads, `robopack batch`, Dask with 1 and 2 workers.

    PYTHONPATH=build/python nice -n 10 /usr/bin/python3 bench/python_bench.py --cli build/robopack

Plans N generated orders (default 200, `robopack generate --items 10 --seed 1..N`) with the
CLI's default options in (a) a Python loop over robopack.plan, (b) a ThreadPoolExecutor,
(c) `robopack batch` (one process, its threads, file I/O and start-up included), (d)
robopack.distributed.plan_many on a LocalCluster of 1 and of 2 worker processes (cluster
start-up timed apart, not in the rate). Then the same for the first --pack-orders M orders
(default 10: each takes seconds) with robopack.pack(execute=False), `robopack pack
--no-execute` run once per order, and pack_many (--pack-modes to choose), with the spread of
the orders' own times: one long order bounds what 2 workers can gain on few orders. Then the binding's overhead
per call on the paper order: the wall time of robopack.plan() against the planner's own time
in the same call (plan.time_s, the time `robopack plan` reports), the median over --repeat calls.
Prints figures, not pass/fail: a benchmark, not a test. Every mode's plans are checked equal.
"""

import argparse
import json
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import robopack

HERE = pathlib.Path(__file__).resolve().parent


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def canonical(d):
    """A plan dict without wall-clock figures, for comparing modes."""
    if isinstance(d, dict):
        return {k: canonical(v) for k, v in d.items() if k != "time_s"}
    if isinstance(d, list):
        return [canonical(v) for v in d]
    return d


def bench_plan(orders, cli, threads):
    rows, ref = [], None
    n = len(orders)

    t, plans = timed(lambda: [robopack.plan(o) for o in orders])
    ref = [canonical(p.to_dict()) for p in plans]
    rows.append(("python loop", t))

    with ThreadPoolExecutor(max_workers=threads) as pool:
        t, plans = timed(lambda: list(pool.map(robopack.plan, orders)))
    assert [canonical(p.to_dict()) for p in plans] == ref, "threads: plans differ"
    rows.append((f"python threads ({threads})", t))

    with tempfile.TemporaryDirectory() as tmp:
        src, out = pathlib.Path(tmp) / "orders.jsonl", pathlib.Path(tmp) / "plans.jsonl"
        src.write_text("".join(o.to_json(indent=None) + "\n" for o in orders))
        t, _ = timed(lambda: subprocess.run([cli, "batch", str(src), "-o", str(out), "-j", str(threads)],
                                            check=True, capture_output=True))
        got = [canonical(json.loads(line)) for line in out.read_text().splitlines()]
    assert got == ref, "robopack batch: plans differ"
    rows.append((f"robopack batch -j {threads}", t))

    import robopack.distributed as rd

    for workers in (1, 2):
        t_start, client = timed(lambda: rd.local_client(n_workers=workers))
        try:
            client.wait_for_workers(workers)
            t, plans = timed(lambda: rd.plan_many(orders, client=client))
        finally:
            client.close()
        assert [canonical(p.to_dict()) for p in plans] == ref, f"plan_many ({workers}): plans differ"
        rows.append((f"plan_many, {workers} worker{'s' if workers > 1 else ''} (start-up {t_start:.1f} s)", t))

    print(f"\nplan: {n} generated orders of 10 items, CLI defaults")
    print(f"  {'mode':52s} {'time [s]':>9s} {'orders/s':>9s} {'vs loop':>8s}")
    base = rows[0][1]
    for name, t in rows:
        print(f"  {name:52s} {t:9.2f} {n / t:9.1f} {base / t:8.2f}x")
    d1, d2 = rows[3][1], rows[4][1]
    print(f"  plan_many 2 workers / 1 worker: {d1 / d2:.2f}x;  threads / loop: {base / rows[1][1]:.2f}x;  "
          f"batch / loop: {base / rows[2][1]:.2f}x")


def bench_pack(orders, cli, threads, modes):
    """pack with execute off (as `robopack pack --no-execute`), in memory (no run folder)."""
    import robopack.distributed as rd

    n = len(orders)
    opts = {"execute": False}
    rows = {}
    ref = None
    per_order = None  # each order's own time in the loop (or in pack_many with 1 worker)

    def check(name, plans):
        nonlocal ref
        got = [canonical(p) for p in plans]
        if ref is None:
            ref = got
        assert got == ref, f"pack ({name}): plans differ"

    robopack.pack(orders[0], **opts)  # warm: the reachability map's cache file is made once
    if "loop" in modes:
        times = []

        def one(o):
            t, r = timed(lambda: robopack.pack(o, **opts))
            times.append(t)
            return r

        t, results = timed(lambda: [one(o) for o in orders])
        check("loop", [r.plan.to_dict() for r in results])
        rows["loop"] = ("python loop", t)
        per_order = times
    if "threads" in modes:
        with ThreadPoolExecutor(max_workers=threads) as pool:
            t, results = timed(lambda: list(pool.map(lambda o: robopack.pack(o, **opts), orders)))
        check("threads", [r.plan.to_dict() for r in results])
        rows["threads"] = (f"python threads ({threads})", t)
    if "cli" in modes:
        with tempfile.TemporaryDirectory() as tmp:
            paths = []
            for k, o in enumerate(orders):
                paths.append(pathlib.Path(tmp) / f"o{k}.json")
                paths[-1].write_text(o.to_json())

            def cli_loop():
                for k, p in enumerate(paths):
                    subprocess.run([cli, "pack", str(p), "-o", str(pathlib.Path(tmp) / f"run{k}"), "-q", "--no-execute"],
                                   capture_output=True)

            t, _ = timed(cli_loop)
            check("robopack pack", [json.loads((pathlib.Path(tmp) / f"run{k}" / "plan.json").read_text()) for k in range(n)])
        rows["cli"] = ("robopack pack --no-execute, one process per order", t)
    if "many" in modes:
        for workers in (1, 2):
            t_start, client = timed(lambda: rd.local_client(n_workers=workers))
            try:
                client.wait_for_workers(workers)
                t, results = timed(lambda: rd.pack_many(orders, client=client, **opts))
            finally:
                client.close()
            check(f"pack_many {workers}", [r.plan.to_dict() for r in results])
            rows[f"many{workers}"] = (f"pack_many, {workers} worker{'s' if workers > 1 else ''} (start-up {t_start:.1f} s)", t)
    print(f"\npack (execute off): {n} generated orders of 10 items, CLI defaults otherwise")
    print(f"  {'mode':52s} {'time [s]':>9s} {'orders/s':>9s} {'vs first':>8s}")
    base = next(iter(rows.values()))[1]
    for name, t in rows.values():
        print(f"  {name:52s} {t:9.2f} {n / t:9.2f} {base / t:8.2f}x")
    if "many1" in rows:
        print(f"  pack_many 2 workers / 1 worker: {rows['many1'][1] / rows['many2'][1]:.2f}x", end="")
    if "loop" in rows and "threads" in rows:
        print(f";  threads / loop: {rows['loop'][1] / rows['threads'][1]:.2f}x", end="")
    print()
    if per_order:
        # The best 2 workers can do: no faster than the longest order, nor than half of all.
        total, longest = sum(per_order), max(per_order)
        print(f"  per order (loop): median {statistics.median(per_order):.2f} s, longest {longest:.2f} s "
              f"({100 * longest / total:.0f} % of all {total:.1f} s); with 2 workers at best "
              f"{total / max(longest, total / 2):.2f}x")


def bench_overhead(repeat):
    order = robopack.Order.from_path(HERE.parent / "examples" / "paper" / "order.json")
    robopack.plan(order)  # warm
    walls, inner = [], []
    for _ in range(repeat):
        t, p = timed(lambda: robopack.plan(order))
        walls.append(t)
        inner.append(p.time_s)
    w, i = statistics.median(walls), statistics.median(inner)
    t_parse = statistics.median(timed(lambda: robopack.Order.from_path(
        HERE.parent / "examples" / "paper" / "order.json"))[0] for _ in range(repeat))
    print(f"\nper-call overhead on the paper order (median of {repeat} calls)")
    print(f"  robopack.plan() wall {1e3 * w:.2f} ms; planner's own time (plan.time_s) {1e3 * i:.2f} ms")
    print(f"  overhead {1e3 * (w - i):.3f} ms per call = {100 * (w - i) / i:.2f} % of the planning time "
          f"(cup filter, evaluate, conversions; Order.from_path {1e3 * t_parse:.3f} ms, not in the call)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cli", default="build/robopack", help="the robopack executable (for batch)")
    ap.add_argument("--orders", type=int, default=200)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--repeat", type=int, default=30, help="calls for the overhead figure")
    ap.add_argument("--no-plan", action="store_true", help="skip the plan figures (the pack and overhead ones only)")
    ap.add_argument("--pack-orders", type=int, default=10,
                    help="orders for the pack figures (each a few seconds; 0: skip)")
    ap.add_argument("--pack-modes", default="loop,threads,cli,many",
                    help="which pack modes to time, comma-separated (loop, threads, cli, many)")
    args = ap.parse_args()
    print(f"robopack {robopack.__version__} from {pathlib.Path(robopack.__file__).parent}; Python "
          f"{platform.python_version()}; {os.cpu_count()} cores; load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    orders = [robopack.generate(items=10, seed=s) for s in range(1, args.orders + 1)]
    if not args.no_plan:
        bench_plan(orders, args.cli, args.threads)
    if args.pack_orders > 0:
        bench_pack(orders[: args.pack_orders], args.cli, args.threads, set(args.pack_modes.split(",")))
    bench_overhead(args.repeat)
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
