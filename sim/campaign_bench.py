"""Campaign throughput: the same campaign flown on 1 and on 2 embedded workers, side by side.

    python -m sim.campaign_bench                     # 12 flights of 1549 from t+0..40 s, 1 and 2 workers
    python -m sim.campaign_bench --samples 40 --rounds 2

Each round flies the campaign from scratch on a LocalCluster of each size (the
order alternates between rounds); the rate counts from the workers being ready
(simulator imported) to the last result, so cluster start-up is left out.
Prints flights per minute and per hour for each size and the 2-to-1 ratio
(medians over the rounds), and what the ratio is made of (the cluster is the
embedded one, ``sim.campaign_run.embedded_cluster``, started by the bench and
joined as ``--scheduler`` would, so that its workers' CPU can be read):

* ``busy``: the workers' share of the run spent flying (the flights' own wall
  times summed, over workers x the run's wall time); the rest is scheduling,
  result transfer and the tail (a worker idle while the other flies the last
  flight);
* ``s/flight``: the mean wall time of one flight on a worker. Longer with 2
  workers than with 1 means the flights competed for the cores (with each
  other, the scheduler's process or other jobs on the machine), not overhead;
* ``CPU``: the workers' CPU time per flight (``time.process_time`` in each
  worker, summed) and this process's (scheduler, client, nannies, results file)
  per flight: the figures that hold on a loaded machine. ``CPU-bound`` is the
  rate the workers' CPU alone allows, ``3600 x workers x busy / CPU per flight``
  (each worker a core to itself, this process's share aside), and its ratio
  the 2-worker scaling those figures predict.

So ``ratio = 2 x (busy at 2 / busy at 1) x (s/flight at 1 / s/flight at 2)``, up to
the medians. The load average (``os.getloadavg``, 1 min) before each run says how
busy the machine already was.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from contextlib import ExitStack
from pathlib import Path

from sim.campaign import Campaign, load_campaign, parse_campaign
from sim.campaign_run import RunOptions, embedded_cluster, read_results, run_campaign, warm_up


def default_campaign(samples: int) -> Campaign:
    return parse_campaign({"name": "bench", "base": "hudson_1549", "samples": samples, "seed": 1,
                           "inputs": {"start_s": {"dist": "uniform", "low": 0, "high": 40},
                                      "sensor_seed": {"dist": "uniform", "low": 0, "high": 10**6}}},
                          source="campaign_bench")


def flights_per_minute(campaign: Campaign, workers: int, folder: Path) -> tuple[float, float, float, float, float]:
    """One run: flights per minute, the mean wall time of a flight on a worker (s), the
    workers' busy share, the workers' and this process's CPU time per flight (s) (module doc)."""
    from dask.distributed import Client

    out = folder / f"bench_{workers}.parquet"
    with ExitStack() as stack:
        cluster = embedded_cluster(stack, workers)
        client = stack.enter_context(Client(cluster))
        client.run(warm_up)  # the workers' imports out of their CPU figure
        before, c0 = client.run(time.process_time), time.process_time()
        result = run_campaign(campaign, RunOptions(out=out, scheduler=cluster.scheduler_address, force=True,
                                                   progress=None))
        after, c1 = client.run(time.process_time), time.process_time()
    walls = [w for w in read_results(out)[0].column("wall_time_s").to_pylist() if w is not None]
    flight_s = sum(walls) / len(walls)
    busy = sum(walls) / (result.workers * result.wall_s)
    worker_cpu = sum(after[w] - before[w] for w in before) / result.flown
    return 60.0 * result.flown / result.wall_s, flight_s, busy, worker_cpu, (c1 - c0) / result.flown


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m sim.campaign_bench", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--campaign", type=Path, help="a campaign file (default: 1549 from a uniform start time)")
    p.add_argument("--samples", type=int, default=12, help="flights per run of the default campaign (default 12)")
    p.add_argument("--rounds", type=int, default=1, help="rounds of (1 worker, 2 workers) (default 1)")
    args = p.parse_args(argv)
    if not 2 <= args.samples <= 100_000 or not 1 <= args.rounds <= 20:
        p.error("--samples must be in [2, 100000] and --rounds in [1, 20]")
    campaign = load_campaign(args.campaign) if args.campaign else default_campaign(args.samples)
    figures: dict[int, list[tuple[float, ...]]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for workers in ((1, 2) if r % 2 == 0 else (2, 1)):
                load = os.getloadavg()[0]
                fig = flights_per_minute(campaign, workers, Path(tmp))
                figures[workers].append(fig)
                rate, flight_s, busy, cpu_s, own_s = fig
                print(f"round {r + 1}: {workers} worker(s): {rate:6.1f} flights/min, {flight_s:.2f} s/flight, "
                      f"busy {100 * busy:.0f} %, CPU {cpu_s:.3f} s/flight on the workers + {own_s:.3f} here "
                      f"(load average before: {load:.2f})", file=sys.stderr, flush=True)
    med = {w: [statistics.median(f[k] for f in figures[w]) for k in range(5)] for w in (1, 2)}
    print(f"campaign {campaign.name}: {campaign.samples} flights per run, {args.rounds} round(s), medians")
    bound = {w: 3600.0 * w * med[w][2] / med[w][3] for w in (1, 2)}
    for w in (1, 2):
        rate, flight_s, busy, cpu_s, own_s = med[w]
        print(f"  {w} worker{'s' if w > 1 else ' '}: {rate:7.1f} flights/min  {60 * rate:8.0f} flights/hour  "
              f"{flight_s:.2f} s/flight  busy {100 * busy:.0f} %  CPU {cpu_s:.3f} s/flight (+ {own_s:.3f} s in "
              f"the scheduling process)  CPU-bound {bound[w]:8.0f} flights/hour")
    print(f"  2 workers / 1 worker: {med[2][0] / med[1][0]:.2f}x (busy {med[2][2] / med[1][2]:.2f}, "
          f"flight time {med[1][1] / med[2][1]:.2f}); CPU-bound {bound[2] / bound[1]:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
