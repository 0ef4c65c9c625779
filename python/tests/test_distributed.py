"""The distributed workspace on a local Dask cluster gives the single-process arrays exactly."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import _cli

import cdpr
from cdpr.distributed import chunk_ranges, workspace

distributed = pytest.importorskip("dask.distributed")


def assert_same(a, b):
    for key in ("positions", "inside_frame", "feasible", "margin", "wrench_closure",
                "min_cable_distance", "interference"):
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert a["volume_m3"] == b["volume_m3"] and a["orientations"] == b["orientations"]


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_chunk_ranges_cover_the_grid_in_order():
    r = chunk_ranges(10, 3)
    assert r == [(0, 4), (4, 7), (7, 10)]
    assert chunk_ranges(2, 5) == [(0, 1), (1, 2)]


def test_two_workers_give_exactly_the_single_process_result(client):
    robot = cdpr.Robot.builtin("seed8")
    one = robot.workspace(resolution=12, tilt_deg=5, tilt_samples=2)
    many = workspace(robot, client, resolution=12, tilt_deg=5, tilt_samples=2, chunks=7,
                     progress=False)
    assert_same(one, many)


def test_a_worker_killed_mid_run_costs_time_not_results(client):
    robot = cdpr.Robot.builtin("ipanema2")
    kwargs = dict(resolution=16, tilt_deg=10, tilt_samples=3)
    one = robot.workspace(**kwargs)
    pids = client.run(os.getpid)
    result, killed = {}, []

    def run():
        result["w"] = workspace(robot, client, chunks=64, progress=False, **kwargs)

    t = threading.Thread(target=run)
    t.start()
    # As soon as a worker holds tasks, kill its process outright (SIGKILL: no goodbye).
    deadline = time.time() + 60
    while not killed and time.time() < deadline and t.is_alive():
        for address, tasks in client.processing().items():
            if tasks and address in pids:
                os.kill(pids[address], signal.SIGKILL)
                killed.append(address)
                break
        time.sleep(0.001)
    t.join(timeout=300)
    assert killed, "no worker was seen processing: the run ended before the kill"
    assert not t.is_alive(), "the distributed run did not finish after a worker was killed"
    assert_same(one, result["w"])


def test_bad_arguments_fail_once_before_any_task(client):
    with pytest.raises(ValueError, match="tilt_deg"):
        workspace(cdpr.Robot.builtin("seed8"), client, resolution=4, tilt_deg=120, progress=False)


def test_chunks_are_the_shards_of_the_command_line(tmp_path):
    """Chunk k of N is `cdpr workspace --shard k+1/N`: the same points, in the same order."""
    import subprocess

    binary = _cli.binary()
    robot = cdpr.Robot.builtin("seed8")
    ranges = chunk_ranges(7 ** 3, 5)
    whole = robot.workspace(resolution=7)
    for k, (start, stop) in enumerate(ranges, 1):
        out = tmp_path / f"part-{k}.csv"
        subprocess.run([binary, "workspace", "--resolution", "7", "--shard", f"{k}/5", "--out",
                        str(out)], capture_output=True, check=True)
        first = out.read_text().splitlines()[0]
        assert f" points {start}..{stop} of 343 " in first, first
        csv = np.genfromtxt(out, delimiter=",", names=True, skip_header=1)
        np.testing.assert_allclose(np.c_[csv["x"], csv["y"], csv["z"]],
                                   whole["positions"][start:stop], atol=1e-6)
        np.testing.assert_array_equal(csv["feasible"] == 1, whole["feasible"][start:stop])
