"""The sweep on a Dask LocalCluster of single-threaded worker processes, or on this
process's threads: the Python side of the README's timing against `diffusion-guidance sweep`.

    python examples/python/sweep_cluster.py --workers 2 --xi0 0.1:0.9:0.1 --aic2 1,10 --out s.csv
    python examples/python/sweep_cluster.py --threads ...    # no Dask: a thread pool

The scenario is the paper's example unless --scenario names a JSON file.

Each point is one long call into the library, so the cluster runs with what such tasks need
of Dask (LEAN): no statistical profiler sampling each worker every 10 ms, and the event loops'
tick and system monitors at 1 s and 5 s instead of 20 ms and 0.5 s. An idle two-worker
LocalCluster then takes 0.03 of a core instead of 0.1 (on a two-core machine, a tenth of the
sweep's CPU); --dask-defaults keeps Dask's settings.
"""

import argparse
import time

import diffusion_guidance as dg

LEAN = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", help="a scenario JSON file (default: the paper's example)")
    ap.add_argument("--xi0", help="START:STOP:STEP or a list, as the CLI's --xi0")
    ap.add_argument("--aic2", help="a list, as the CLI's --aic2")
    ap.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--threads", action="store_true", help="a thread pool instead of Dask")
    ap.add_argument("--out", help="the CSV to write (resumed if it exists)")
    ap.add_argument("--dask-defaults", action="store_true",
                    help="Dask's own settings instead of LEAN")
    a = ap.parse_args()
    scenario = open(a.scenario).read() if a.scenario else None
    t0 = time.perf_counter()
    if a.threads:
        t1, c1 = time.perf_counter(), cpu()
        table = dg.sweep(scenario, xi0=a.xi0, aic2=a.aic2, workers=a.workers, out=a.out,
                         bar=False)
        t2, c2 = time.perf_counter(), cpu()
    else:
        import dask
        from distributed import Client, LocalCluster

        settings = dask.config.set({} if a.dask_defaults else LEAN)
        with settings, LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                    dashboard_address=None) as cluster, Client(cluster) as client:
            client.wait_for_workers(a.workers)
            t1, c1 = time.perf_counter(), cpu()
            table = dg.sweep(scenario, xi0=a.xi0, aic2=a.aic2, client=client, out=a.out,
                             bar=False)
            t2, c2 = time.perf_counter(), cpu()
    # The sweep's own time (the cluster up: its throughput) and the whole, start-up included.
    # CPU seconds of every process of the sweep (this one, the scheduler in it, the nannies and
    # workers) over the sweep alone: on a shared machine a steadier measure than wall time.
    print(f"{len(table)} points in {t2 - t1:.2f} s ({len(table) / (t2 - t1):.3f} points/s; "
          f"{time.perf_counter() - t0:.2f} s with the cluster's start and stop), "
          f"{c2 - c1:.2f} CPU s over the sweep, their own times adding up to "
          f"{table.seconds.sum():.1f} s")


def cpu():
    """User + system CPU seconds of this process and all its descendants so far (NaN without
    psutil, which dask.distributed depends on)."""
    try:
        import psutil
    except ImportError:
        return float("nan")
    me = psutil.Process()
    total = 0.0
    for p in [me, *me.children(recursive=True)]:
        try:
            t = p.cpu_times()
            total += t.user + t.system
        except psutil.NoSuchProcess:
            pass
    return total


if __name__ == "__main__":
    main()
