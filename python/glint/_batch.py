"""glint.batch: a manifest's items rendered here, or on a Dask cluster."""

from __future__ import annotations

import json
import os
import time
from typing import Any, Mapping

from . import _glint
from . import InputError


def _run_items(items: list[str], defaults: str, force: bool) -> list[dict]:
    """A group of items on a Dask worker (the worker's meshes are kept between its tasks)."""
    return [_glint.run_item(item, defaults, force) for item in items]


def batch(manifest: str | os.PathLike, outdir: str | os.PathLike, client: Any = None, *,
          shard: str | None = None, force: bool = False, threads: int | None = None,
          options: Mapping[str, Any] | None = None, group: int | None = None) -> dict:
    """Renders a manifest's items into `outdir`, as `glint batch` does; returns the report.

    The manifest is JSON lines ({"input": ..., "output": ..., "options":
    {...}, "overrides": {...}}) or lines of files and globs (docs/scale.md).
    `options` (width, height, model, shading, color, up, view, crease,
    samples, maxMemory) apply where an item's own leave a value unset;
    `shard` "K/N" takes shard K of N; `force` renders up-to-date outputs too.

    Without `client`, the items run in this process on `threads` threads
    (None: one per core). With a distributed.Client, the items are tasks on
    the cluster, `group` items each (None: enough groups for four per worker
    thread, at most 16 items a group, since a task costs milliseconds of its
    own); a worker runs as many at once as it has threads. A worker lost in
    the middle loses no item: Dask runs its tasks again.

    One bad item never stops the batch: the report (a dict, also written to
    OUTDIR/batch-report.json, or batch-report-K-of-N.json for a shard) gives
    each item's status ("ok", "skipped", "failed", "not run"), time and
    error. A manifest that cannot be read raises glint.InputError.
    """
    defaults = json.dumps(dict(options or {}))
    _glint.options_check(defaults)
    plan = _glint.plan(os.fspath(manifest), os.fspath(outdir), shard)
    if client is None:
        return json.loads(_glint.run_plan(plan, defaults, force, threads or 0))
    start = time.monotonic()
    items = plan.items
    # Up-to-date outputs are found here, once: a task Dask runs again (its
    # worker lost) renders its item again rather than finding it done.
    results: list = [None] * len(items)
    todo = []
    for i, item in enumerate(items):
        if not force and _glint.up_to_date(item):
            results[i] = {"status": "skipped", "ms": 0.0, "error": "", "warnings": []}
        else:
            todo.append(i)
    if group is None:
        slots = max(1, sum(client.nthreads().values()))
        group = min(16, max(1, len(todo) // (4 * slots)))
    if group < 1:
        raise InputError(f"group: expected 1 or more items a task, found {group}")
    groups = [todo[k:k + group] for k in range(0, len(todo), group)]
    futures = client.map(_run_items, [[items[i] for i in g] for g in groups], defaults=defaults, force=True,
                         pure=False)
    for g, rs in zip(groups, client.gather(futures)):
        for i, r in zip(g, rs):
            results[i] = r
    return json.loads(plan.finish(results, time.monotonic() - start))
