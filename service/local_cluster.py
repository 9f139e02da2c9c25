"""The in-process Dask cluster the job runner starts when no scheduler is named: private, quiet, on 127.0.0.1.

Dask starts an HTTP server in its scheduler and in each worker whatever it is told (`dashboard_address=None` only
moves the scheduler's to port 8787 on every interface), and each answers at least `/sitemap.json`, the scheduler
`/status` too. So the servers are bound to 127.0.0.1 and stopped as soon as the cluster is up: nothing of Dask
answers HTTP unless the operator names an address for its dashboard (`ORBEQ_DASK_DASHBOARD`), which then serves
Dask's own routes there.
"""

from __future__ import annotations

from typing import Any

PRIVATE_DASK: dict[str, Any] = {"distributed.scheduler.http.routes": [], "distributed.worker.http.routes": []}
"""No HTTP routes in the in-process cluster (no dashboard, no call stacks, no logs) while its servers still run."""

QUIET_DASK: dict[str, Any] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
}
"""Dask's bookkeeping turned down where points are counted: by default a worker samples its task thread's stack every
10 ms (the statistical profiler a dashboard shows), and its event loop wakes every 20 ms to time itself and every 0.5 s
to sample the machine, each time taking the interpreter from the solve. About 10 % of a 50 x 50 atlas (bench/atlas.py,
whose cluster takes the same settings; workers of a scheduler at ORBEQ_DASK_SCHEDULER take them from their own
environment, e.g. DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False)."""

LOOPBACK_ANY_PORT = "127.0.0.1:0"


def start_local_cluster(threads: int, dashboard: str | None = None):
    """One in-process worker of `threads` threads; no Dask HTTP server left listening but the `dashboard` asked for."""
    import dask
    from distributed import LocalCluster

    settings = dict(QUIET_DASK) if dashboard else {**PRIVATE_DASK, **QUIET_DASK}
    with dask.config.set(settings):
        cluster = LocalCluster(
            n_workers=1,
            threads_per_worker=max(threads, 1),
            processes=False,
            dashboard_address=dashboard or LOOPBACK_ANY_PORT,
            worker_dashboard_address=LOOPBACK_ANY_PORT,  # None would listen on every interface
            scheduler_kwargs={"dashboard": bool(dashboard)},
            memory_limit=0,
        )
    cluster.sync(_stop_http, cluster, bool(dashboard))
    return cluster


async def _stop_http(cluster, keep_scheduler: bool) -> None:
    """On the cluster's event loop: stop the HTTP servers of its workers, and of its scheduler unless kept."""
    servers = (
        [*cluster.workers.values()] if keep_scheduler else [cluster.scheduler, *cluster.workers.values()]
    )
    for server in servers:
        http = getattr(server, "http_server", None)
        if http is not None:
            http.stop()
