"""Part of bench/batch.sh: its items through glint.batch, in this process and
on a Dask LocalCluster of one worker process per core (one thread each).
Usage: batch_dask.py WORK_DIR SIZE CORES (WORK_DIR/list.txt is the manifest)."""

import sys
import time

import glint
from distributed import Client, LocalCluster


def main():
    work, size, cores = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    options = {"width": size, "height": size}
    t = time.monotonic()
    r = glint.batch(f"{work}/list.txt", f"{work}/py", options=options)
    serial = time.monotonic() - t
    with LocalCluster(n_workers=cores, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as client:
        t = time.monotonic()
        d = glint.batch(f"{work}/list.txt", f"{work}/dask", client, options=options)
        dask = time.monotonic() - t
    n = r["counts"]["items"]
    print(f"glint.batch in Python: {serial:.2f} s ({n / serial:.0f} items/s); on Dask ({cores} workers, "
          f"started before timing): {dask:.2f} s ({n / dask:.0f} items/s), {d['counts']['ok']} ok", flush=True)


if __name__ == "__main__":
    main()
