"""Type stubs of robopack.distributed."""

from typing import Any, Iterable, List, Optional, Union

from . import OrderLike, PackResult, Plan

def local_client(n_workers: Optional[int] = None, threads_per_worker: int = 1) -> Any: ...
def plan_many(
    orders: Iterable[OrderLike],
    client: Any = None,
    *,
    n_workers: Optional[int] = None,
    retries: int = 1,
    errors: str = "return",
    **options: Any,
) -> List[Union[Plan, BaseException]]: ...
def pack_many(
    orders: Iterable[OrderLike],
    client: Any = None,
    *,
    out_dir: Any = None,
    n_workers: Optional[int] = None,
    retries: int = 1,
    errors: str = "return",
    **options: Any,
) -> List[Union[PackResult, BaseException]]: ...
