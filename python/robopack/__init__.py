"""robopack from Python: plan how to pack an order into a box, measure it, and pack it.

    import robopack
    order = robopack.Order.from_path("examples/paper/order.json")
    plan = robopack.plan(order, seed=1, clearance="2mm")
    print(plan.metrics)            # the table `robopack evaluate` prints
    plan.to_dict()                 # exactly the JSON `robopack plan` writes
    job = robopack.pack(order, "out/paper", execute=False)   # the whole job, as `robopack pack`
    job.status, job.summary, job.to_dict()                   # pack.json

Orders come from a dict, a JSON string or a path (robopack.Order); options are keyword
arguments with the CLI's names, defaults and units (lengths in metres, or strings with a unit
suffix such as "2mm"). Bad input raises robopack.OrderError (a ValueError) naming the JSON
path; unknown keywords raise TypeError. The GIL is released while planning, checking and
packing, so Python threads work in parallel; Ctrl-C stops a long pack (KeyboardInterrupt). Many orders across processes or machines: robopack.distributed (Dask).
Reference: docs/python.md.
"""

from ._robopack import (  # noqa: F401  (re-exported)
    BoxesResult,
    Metrics,
    Order,
    OrderError,
    PackResult,
    Placement,
    Plan,
    VerifyResult,
    complete,
    evaluate,
    generate,
    pack,
    pack_boxes,
    plan,
    report,
    verify,
)

__version__ = "0.1.0"

__all__ = [
    "BoxesResult",
    "Metrics",
    "Order",
    "OrderError",
    "PackResult",
    "Placement",
    "Plan",
    "VerifyResult",
    "complete",
    "evaluate",
    "generate",
    "pack",
    "pack_boxes",
    "plan",
    "report",
    "verify",
]

# Shown as robopack.X (help(), repr, tracebacks); pickle finds them here too.
for _name in __all__:
    try:
        globals()[_name].__module__ = __name__
    except (AttributeError, TypeError):
        pass
del _name


def __getattr__(name):
    # robopack.distributed imports Dask, which only Debian's python3 has: load it on first use.
    if name == "distributed":
        import importlib

        return importlib.import_module(".distributed", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
