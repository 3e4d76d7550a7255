"""The overhead of wheelrail.distributed per Dask task, against the CLI on the same map.

Two maps, each run by `wheelrail map` (rayon, all cores) and by `wheelrail.distributed.map`
on a LocalCluster of one single-threaded worker process per core:
- `empty`: 400 chunks of one point each that cost almost nothing (1 transient period, 2
  recorded), so the Dask time is its overhead;
- `real`: a 20 × 20 map of the paper preset at the defaults, one row per chunk.
The overhead per task is (Dask wall time − CLI wall time) / tasks. The cluster's start is
timed apart. Needs the package with its distributed extra and the release CLI:

    pip install "./python[distributed]" && cargo build --release -p wheelrail-cli
    python scripts/bench_dask.py
"""

import os
import pathlib
import subprocess
import tempfile
import time

from dask.distributed import Client, LocalCluster

import wheelrail.distributed as wd

CLI = pathlib.Path(__file__).resolve().parents[1] / "target" / "release" / "wheelrail"
CASES = {
    "empty": dict(x="omega:1.1:1.15:20", y="mu_k22:900:1091:20", transient=1, record=2, chunk=1),
    "real": dict(x="omega:1.08:1.15:20", y="mu_k22:100:1400:20", transient=500, record=100,
                 chunk=0),
}


def main() -> None:
    cores = os.cpu_count() or 1
    t = time.perf_counter()
    cluster = LocalCluster(n_workers=cores, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    client = Client(cluster)
    print(f"LocalCluster of {cores} workers started in {time.perf_counter() - t:.2f} s")
    with tempfile.TemporaryDirectory() as d:
        for name, case in CASES.items():
            args = ["map", "--x", case["x"], "--y", case["y"], "--transient",
                    str(case["transient"]), "--record", str(case["record"])]
            if case["chunk"]:
                args += ["--chunk", str(case["chunk"])]
            t = time.perf_counter()
            subprocess.run([str(CLI), *args, "--out", f"{d}/{name}-cli"], check=True,
                           capture_output=True)
            cli = time.perf_counter() - t
            t = time.perf_counter()
            run = wd.map(case["x"], case["y"], out=f"{d}/{name}-dask", client=client,
                         progress=False, transient=case["transient"], record=case["record"],
                         chunk=case["chunk"])
            dask = time.perf_counter() - t
            tasks = run.record["execution"]["chunks_reused"] + len(
                list(pathlib.Path(f"{d}/{name}-dask/chunks").glob("0*.json")))
            same = (pathlib.Path(f"{d}/{name}-cli/map.csv").read_bytes()
                    == pathlib.Path(f"{d}/{name}-dask/map.csv").read_bytes())
            print(f"{name}: {tasks} tasks, CLI {cli:.2f} s, Dask {dask:.2f} s, overhead "
                  f"{1e3 * (dask - cli) / tasks:.1f} ms per task; map.csv identical: {same}")
    client.close()
    cluster.close()


if __name__ == "__main__":
    main()
