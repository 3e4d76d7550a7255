"""wheelrail.distributed: sweeps, maps and basins on a Dask cluster equal the single-process
runs bit for bit, also when a worker is killed mid-run."""

from __future__ import annotations

import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import wheelrail as wr

distributed = pytest.importorskip("dask.distributed")
wd = pytest.importorskip("wheelrail.distributed")

# Small runs: the CI time stays small.
MAP = dict(x="omega:1.13:1.15:4", y="mu_k22:900:1091:3", transient=150, record=20)
BASINS = dict(x="x1:-1:1:3", y="v1:-1:1:3", transient=300, record=20)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def cli_run(cli: pathlib.Path, args: list, cwd: pathlib.Path) -> None:
    subprocess.run([str(cli), *args], cwd=cwd, check=True, capture_output=True)


def record(path: pathlib.Path) -> dict:
    r = json.loads(path.read_text())
    r.pop("execution")
    return r


def map_args(out: str) -> list:
    return ["map", "--x", MAP["x"], "--y", MAP["y"], "--transient", "150", "--record", "20",
            "--out", out]


def test_map_equals_the_cli_bit_for_bit(client, cli, tmp_path):
    cli_run(cli, map_args("cli"), tmp_path)
    run = wd.map(out=str(tmp_path / "dask"), client=client, progress=False, **MAP)
    assert (tmp_path / "dask/map.csv").read_bytes() == (tmp_path / "cli/map.csv").read_bytes()
    assert record(tmp_path / "dask/run.json") == record(tmp_path / "cli/run.json")
    assert run.record["execution"]["engine"] == "dask"
    assert len(run.table()["class"]) == 12
    # The Dask run's chunks are a CLI journal: --resume reuses all of them.
    out = subprocess.run([str(cli), *map_args("dask"), "--resume"], cwd=tmp_path,
                         check=True, capture_output=True, text=True)
    assert "reused 3 of 3 chunks" in out.stderr, out.stderr
    assert (tmp_path / "dask/map.csv").read_bytes() == (tmp_path / "cli/map.csv").read_bytes()


def test_basins_equal_the_cli_bit_for_bit(client, cli, tmp_path):
    cli_run(cli, ["basins", "--x", BASINS["x"], "--y", BASINS["y"], "--transient", "300",
                  "--record", "20", "--out", "cli"], tmp_path)
    run = wd.basins(out=str(tmp_path / "dask"), client=client, progress=False, **BASINS)
    for f in ["basins.csv"]:
        assert (tmp_path / "dask" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes()
    assert record(tmp_path / "dask/attractors.json") == record(tmp_path / "cli/attractors.json")
    assert run.record["attractors"], run.record


def test_sweep_equals_the_single_process_sweep(client, tmp_path):
    opts = dict(transient=100, record=10, method="dop853")
    for follow in (None, "down"):
        single = wr.sweep("omega", 1.15, 1.13, 5, follow=follow, blocks=2, **opts)
        dask = wd.sweep("omega", 1.15, 1.13, 5, follow=follow, blocks=2, client=client,
                        cache=str(tmp_path / f"cache-{follow}"), progress=False, **opts)
        np.testing.assert_array_equal(dask.values, single.values)
        np.testing.assert_array_equal(np.asarray(dask.points), np.asarray(single.points))
        np.testing.assert_array_equal(np.asarray(dask.summary), np.asarray(single.summary))
        np.testing.assert_array_equal(dask.final_state, single.final_state)
        assert dask.q.tolist() == single.q.tolist()


def test_a_killed_worker_loses_nothing(cli, tmp_path):
    """One of two worker processes is killed (SIGKILL) while the map runs: the scheduler
    reruns its tasks on the other, the run completes, and the map is the CLI's bit for
    bit. Then the run is repeated on the same folder: every chunk comes from the cache."""
    slow = dict(MAP, transient=3000)
    cli_run(cli, ["map", "--x", slow["x"], "--y", slow["y"], "--transient", "3000",
                  "--record", "20", "--out", "cli"], tmp_path)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    killed = []

    def kill_one() -> None:
        # Wait until the run is under way (a task is executing), then kill a worker.
        deadline = time.time() + 60
        while time.time() < deadline and not killed:
            busy = [a for a, n in c.processing().items() if n]
            if busy:
                pid = c.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.05)

    try:
        t = threading.Thread(target=kill_one)
        t.start()
        wd.map(out=str(tmp_path / "dask"), client=c, progress=False, **slow)
        t.join()
    finally:
        c.close()
        cluster.close()
    assert killed, "no worker was killed"
    assert (tmp_path / "dask/map.csv").read_bytes() == (tmp_path / "cli/map.csv").read_bytes()
    again = wd.map(out=str(tmp_path / "dask"), progress=False, client=None, **slow)
    assert again.record["execution"]["chunks_reused"] == 3
