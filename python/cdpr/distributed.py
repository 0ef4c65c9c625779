"""Workspace studies spread over a Dask cluster, with the same answer as one machine.

:func:`workspace` splits the grid (positions × orientations are evaluated point by point, the
orientations inside each point) into contiguous ranges of flat grid indices, submits one task per
range to a ``dask.distributed.Client``, and concatenates the results in grid order. Each point is
evaluated by the same Rust code as :meth:`cdpr.Robot.workspace`, independently of its neighbours,
so the merged arrays equal the single-process ones bit for bit. The chunks are the shards of
``cdpr workspace --shard K/N`` (:func:`chunk_ranges`): ``chunks=N`` runs the same N ranges that a
Slurm array of N shard jobs would. The robot travels to the workers
as its model dict (pickled as JSON). A task whose worker dies is re-run by Dask on another worker
(``retries``), so a lost worker costs time, not results; Dask's progress bar shows the run.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

from . import Robot, _core, _finish_workspace, _read_obstacles

__all__ = ["workspace", "chunk_ranges"]


def chunk_ranges(total: int, chunks: int):
    """``chunks`` contiguous ranges ``(start, stop)`` covering ``0..total``, sizes differing by ≤ 1.

    Chunk ``k`` (0-based) is exactly the range of ``cdpr workspace --shard {k+1}/{chunks}``
    (``core::workspace::shard_range``): the first ``total % chunks`` are one point longer. More
    chunks than points are cut down to one per point.
    """
    chunks = max(1, min(int(chunks), max(total, 1)))
    if total == 0:
        return [(0, 0)]
    return [_core.shard_range(total, k, chunks) for k in range(1, chunks + 1)]


def _run_range(robot: Robot, args: tuple, start: int, stop: int) -> Dict[str, Any]:
    return robot._workspace_range(args[0], start, stop, *args[1:])


def workspace(
    robot: Robot,
    client: Any,
    resolution: int = 32,
    rpy_deg: Sequence[float] = (0.0, 0.0, 0.0),
    tilt_deg: Optional[float] = None,
    tilt_samples: int = 3,
    wrench: Optional[Sequence[float]] = None,
    gravity: Optional[bool] = None,
    feasibility_only: bool = False,
    cable_diameter: float = 0.01,
    obstacles: Optional[str] = None,
    chunks: Optional[int] = None,
    retries: int = 3,
    progress: bool = True,
) -> Dict[str, Any]:
    """:meth:`cdpr.Robot.workspace` on a Dask cluster: the same keys and the same numbers.

    ``client`` is a ``dask.distributed.Client``. ``chunks`` defaults to four tasks per worker
    thread (at least one). ``retries`` is how often Dask re-runs a task whose worker failed.
    """
    from dask.distributed import progress as dask_progress

    lo, hi, counts = robot._r.workspace_grid(int(resolution))
    total = counts[0] * counts[1] * counts[2]
    if chunks is None:
        threads = sum(client.nthreads().values()) or 1
        chunks = 4 * threads
    args = (
        int(resolution), rpy_deg, tilt_deg, tilt_samples, wrench, gravity, feasibility_only,
        cable_diameter, _read_obstacles(obstacles),
    )
    # Check the arguments once here, so that bad input is one ValueError, not a failed task.
    robot._workspace_range(args[0], 0, 0, *args[1:])
    # The robot goes with every task (a few kB as JSON): no scattered data that a dying worker
    # could take with it.
    futures = [
        client.submit(_run_range, robot, args, start, stop, retries=retries, pure=False)
        for start, stop in chunk_ranges(total, chunks)
    ]
    if progress:
        dask_progress(futures)
    parts = client.gather(futures)
    return _finish_workspace(parts, lo, hi, counts)
