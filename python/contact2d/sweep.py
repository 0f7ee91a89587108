"""Parameter sweeps on Dask: :func:`sweep`.

A parameter study (friction, speed, mesh, impact law, time step) is a set
of independent runs. :func:`sweep` ships each run to a Dask worker as a
task and gathers the results in order. The function is sent to the
workers (by cloudpickle), builds its problem there and returns plain data
(numbers, numpy arrays, dicts of them): a ``Simulation`` never leaves its
worker.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = ["sweep"]

_INSTALL_HINT = (
    "contact2d.sweep runs on Dask, which is not installed: "
    "pip install 'contact2d[sweep]' (from a checkout: pip install './python[sweep]'), "
    "or pip install 'dask[distributed]'"
)


def _call(function: Callable[..., Any], point: Mapping[str, Any]) -> Any:
    return function(**point)


def _workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def sweep(
    function: Callable[..., Any],
    points: Iterable[Mapping[str, Any]],
    client: Any = None,
    *,
    progress: bool | None = None,
) -> list[Any]:
    """Call ``function(**point)`` for every dict in ``points`` as Dask tasks
    and return the results in the order of ``points``.

    ``client`` chooses where the tasks run:

    - ``None`` (the default): an embedded ``distributed.LocalCluster`` with
      one single-threaded worker process per core, started for this call
      and closed afterwards. A script that calls it must guard its main
      code with ``if __name__ == "__main__":`` (the workers are new
      processes that import the script).
    - a ``distributed.Client``: its cluster (left open).
    - a scheduler address such as ``"tcp://host:8786"``: a client to that
      scheduler, closed afterwards.

    The same function and points give the same results wherever they run:
    each task is one independent, deterministic run. ``progress`` shows
    Dask's progress bar (default: when standard error is a terminal). An
    exception raised by ``function`` is raised here, with its traceback.
    """
    points = [dict(point) for point in points]
    try:
        import distributed
    except ImportError as error:
        raise ImportError(_INSTALL_HINT) from error
    if progress is None:
        progress = sys.stderr.isatty()
    owned = []
    if client is None:
        cluster = distributed.LocalCluster(
            n_workers=_workers(),
            threads_per_worker=1,
            processes=True,
            dashboard_address="127.0.0.1:0",
        )
        owned.append(cluster)
        client = distributed.Client(cluster)
        owned.append(client)
    elif isinstance(client, str):
        client = distributed.Client(client)
        owned.append(client)
    try:
        futures = [
            client.submit(_call, function, point, pure=False) for point in points
        ]
        if progress:
            distributed.progress(futures)
        return client.gather(futures)
    finally:
        for resource in reversed(owned):
            resource.close()
