"""Many orders across processes or machines, on Dask (dask.distributed).

    import robopack.distributed as rd
    plans = rd.plan_many(orders)                    # a LocalCluster on this machine
    plans = rd.plan_many(orders, client=client)     # an existing dask.distributed.Client

One task per order; the results come back in the orders' order, one per order. An order that
cannot be read or planned gives its exception (robopack.OrderError, ValueError) in its slot
instead of a result (errors="raise" raises the first instead), and the rest goes on. A worker
that dies or is lost mid-task has its tasks run again by Dask's scheduler (up to its
`distributed.scheduler.allowed-failures`, default 3, then dask's KilledWorker in that slot);
every slot holds the result of exactly one run of its own task.

On a real cluster, connect a Client to its scheduler (`Client("tcp://scheduler:8786")`, or
one of dask's deployment tools: dask-ssh, dask-jobqueue, dask-kubernetes) and pass it as
`client`; every worker needs the same robopack package importable. Orders given as paths are
read here and sent as text, so the workers need not see this machine's files. docs/python.md.

Scripts that start a LocalCluster (client=None) must guard their top level with
`if __name__ == "__main__":`, as Dask's worker processes import the main module again.
"""

from __future__ import annotations

import os
from typing import Any, Iterable, List, Optional

from . import _robopack

__all__ = ["plan_many", "pack_many", "local_client"]


class _Failed:
    """An order's own error, returned by a task as a value (so Dask does not retry it)."""

    __slots__ = ("error",)

    def __init__(self, error: BaseException):
        self.error = error

    def __reduce__(self):
        return (_Failed, (self.error,))


def _spec(order: Any) -> Any:
    """What is sent to a worker for one order: an Order, a dict, or JSON text (paths read here)."""
    if isinstance(order, (_robopack.Order, dict)):
        return order
    if isinstance(order, str) and order.lstrip().startswith("{"):
        return order
    if isinstance(order, (str, os.PathLike)):
        path = os.fspath(order)
        try:
            with open(path, encoding="utf-8") as f:
                return ("path", path, f.read())
        except OSError as e:  # The task reports it, in its slot.
            return ("unreadable", path, str(e))
    return order  # The task raises TypeError for it, in its slot.


def _order_of(spec: Any) -> "_robopack.Order":
    if isinstance(spec, tuple) and len(spec) == 3 and spec[0] == "path":
        return _robopack.Order.from_json(spec[2], source=spec[1])
    if isinstance(spec, tuple) and len(spec) == 3 and spec[0] == "unreadable":
        raise _robopack.OrderError(f"{spec[1]}: cannot read: {spec[2]}")
    return _robopack.Order(spec)


def _plan_task(spec: Any, options: dict) -> Any:
    """One order's task on a worker: its Plan, or _Failed with the order's own error."""
    try:
        return _robopack.plan(_order_of(spec), **options)
    except (ValueError, TypeError) as e:  # OrderError is a ValueError
        return _Failed(e)


def _pack_task(spec: Any, out_dir: Optional[str], options: dict) -> Any:
    """One order's whole job on a worker: its PackResult, or _Failed with the order's own error."""
    try:
        return _robopack.pack(_order_of(spec), out_dir, **options)
    except (ValueError, TypeError) as e:
        return _Failed(e)


# Dask's nanny starts its worker processes with MALLOC_TRIM_THRESHOLD_=65536 (its config
# distributed.nanny.pre-spawn-environ) and sets it in this process's environment too. Any such
# variable fixes glibc's mmap threshold at 128 KiB, and robopack.pack runs about 30 % slower
# (docs/python.md). The LocalCluster below starts its workers without it, unless it was set
# before this module was imported.
_USER_TRIM_THRESHOLD = os.environ.get("MALLOC_TRIM_THRESHOLD_")


def _worker_environ() -> dict:
    import dask

    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", default={}))
    if _USER_TRIM_THRESHOLD is None:
        env.pop("MALLOC_TRIM_THRESHOLD_", None)
        os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)  # left by an earlier cluster's nanny
    return env


def local_client(n_workers: Optional[int] = None, threads_per_worker: int = 1):
    """A dask.distributed Client on a new LocalCluster of `n_workers` processes (default: one
    per core), no dashboard. Closing the client (it is a context manager) stops the cluster."""
    import dask
    from dask.distributed import Client

    with dask.config.set({"distributed.nanny.pre-spawn-environ": _worker_environ()}):
        # Given the cluster's arguments, the Client starts the LocalCluster itself and so
        # closes it with itself.
        return Client(
            n_workers=n_workers or os.cpu_count() or 1,
            threads_per_worker=threads_per_worker,
            processes=True,
            dashboard_address=":0",  # a free port: never collides with another cluster
        )


def _run_many(task, specs: List[Any], extra: List[Any], options: dict, client, n_workers, retries: int,
              errors: str) -> List[Any]:
    if errors not in ("return", "raise"):
        raise ValueError(f"errors: must be 'return' or 'raise', got {errors!r}")
    if not specs:
        return []
    own = client is None
    if own:
        client = local_client(n_workers)
    try:
        # pure=False: one task per order, even for equal orders; retries for failures of the
        # task itself other than the order's own errors (which come back as values).
        futures = client.map(task, specs, *extra, options=options, pure=False, retries=retries)
        from dask.distributed import wait

        wait(futures)
        results: List[Any] = []
        for f in futures:
            if f.status == "error":
                value: Any = f.exception()
            else:
                value = f.result()
                if isinstance(value, _Failed):
                    value = value.error
            if errors == "raise" and isinstance(value, BaseException):
                raise value
            results.append(value)
        return results
    finally:
        if own:
            client.close()  # local_client's cluster belongs to its client: this stops it too


def plan_many(
    orders: Iterable[Any],
    client=None,
    *,
    n_workers: Optional[int] = None,
    retries: int = 1,
    errors: str = "return",
    **options: Any,
) -> List[Any]:
    """robopack.plan() of every order, one Dask task each; a list with one Plan (or, for an
    order that cannot be read or planned, its exception) per order, in order.

    orders: robopack.Order objects, dicts, JSON strings or paths (read here, sent as text).
    client: a dask.distributed.Client; None: a LocalCluster of `n_workers` processes (default
    one per core) is started and stopped around the call.
    retries: how often Dask runs a task again that failed for a reason other than its order
    (a lost worker is rescheduled by Dask regardless).
    errors: "return" (default): errors in their slots; "raise": raise the first.
    options: robopack.plan()'s keywords (seed, clearance, ...), checked before any task starts:
    an unknown one raises TypeError, a bad value ValueError.
    """
    _robopack._check_plan_options(**options)
    return _run_many(_plan_task, [_spec(o) for o in orders], [], options, client, n_workers, retries, errors)


def pack_many(
    orders: Iterable[Any],
    client=None,
    *,
    out_dir: Optional[Any] = None,
    n_workers: Optional[int] = None,
    retries: int = 1,
    errors: str = "return",
    **options: Any,
) -> List[Any]:
    """robopack.pack() of every order, one Dask task each; a list with one PackResult (or, for
    an order that cannot be read or packed, its exception) per order, in order.

    out_dir: None: nothing is written (each PackResult holds its files' JSON and report);
    else a folder in which each order's run folder is written by the worker that packs it, as
    out_dir/NNNN (0001 for the first order, ...): on a real cluster it must be a folder every
    worker sees at the same path (a shared file system).
    The other arguments as plan_many(); options are robopack.pack()'s keywords (seed, execute,
    candidates, ...), checked before any task starts.
    """
    _robopack._check_pack_options(**options)
    specs = [_spec(o) for o in orders]
    dirs = [None if out_dir is None else os.path.join(os.fspath(out_dir), f"{k + 1:04d}") for k in range(len(specs))]
    return _run_many(_pack_task, specs, [dirs], options, client, n_workers, retries, errors)
