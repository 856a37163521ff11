"""Where a campaign worker's time goes: one flight's parts, and what a campaign adds.

    python -m sim.campaign_profile                  # 8 flights of the bench campaign (1549, start 0..40 s)
    python -m sim.campaign_profile --samples 20 --campaign FILE.toml

Flies the campaign's first samples in this process as a worker does
(:func:`sim.campaign_run.fly_sample`, no recording), after one flight that is
not counted, twice: once plain (the wall time and the CPU time per flight:
the CPU time, ``time.process_time``, is the figure to compare while other jobs
share the cores) and once under cProfile (the split). It prints, per flight:

* the split of a flight: set-up (``ClosedLoop`` up to the first plan, the JSBSim
  model load included), the flight loop and the JSBSim executive's steps (Cython:
  cProfile counts them in ``Flight.advance``'s own time), the autopilot, the
  sensor tap, planning, estimation (g0 and wind), the rest;
* the floor JSBSim alone sets: the steps flown times the cost of one step of the
  model measured here in a bare loop;
* what a campaign adds outside the flight: a worker's start (importing the
  simulator, paid once per worker), the JSBSim model load, the Parquet rewrite
  of the results per flight.

cProfile slows Python code more than the executive's C++; the split is the
profiled run's and the wall time per flight the plain run's.
"""
from __future__ import annotations

import argparse
import cProfile
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from aircraft.fdm import DEFAULT_DT_S
from sim.campaign import Campaign, draw_samples, load_campaign, sample_row, scenarios

#: (label, module file, function, "cum" or "own"): the parts of a flight, in the order printed.
PARTS = (
    ("set-up (ClosedLoop to the first plan, JSBSim load)", "sim/loop.py", "__init__", "cum"),
    ("flight loop + JSBSim executive steps", "sim/fly.py", "advance", "own"),
    ("autopilot (guidance, 20 Hz)", "sim/guidance.py", "update", "cum"),
    ("sensor tap", "sim/sensors.py", "poll", "cum"),
    ("planning (every replan)", "sim/loop.py", "_plan", "cum"),
    ("g0 estimation", "sim/loop.py", "_refine", "cum"),
    ("wind estimation", "sim/loop.py", "_estimate_wind", "cum"),
)


def _stat(stats: pstats.Stats, path: str, func: str, kind: str) -> float:
    """Own or cumulative seconds of ``func`` defined in a file ending in ``path``."""
    total = 0.0
    for (file, _line, name), (_cc, _nc, own, cum, _callers) in stats.stats.items():  # type: ignore[attr-defined]
        if name == func and file.replace("\\", "/").endswith(path):
            total += own if kind == "own" else cum
    return total


def step_cost_s(model: str, steps: int = 5000) -> float:
    """Seconds per JSBSim step of ``model`` in a bare loop (a glide at 3,000 ft)."""
    from aircraft.fdm import new_fdm

    fdm = new_fdm(model)
    fdm["ic/h-sl-ft"] = 3000.0
    fdm["ic/vc-kts"] = 150.0
    fdm["ic/gamma-deg"] = -3.5
    fdm.run_ic()
    run = fdm.run
    t0 = time.perf_counter()
    for _ in range(steps):
        run()
    return (time.perf_counter() - t0) / steps


def model_load_s(model: str, repeats: int = 5) -> float:
    """Seconds to build a JSBSim executive with ``model`` loaded (``aircraft.fdm.new_fdm``)."""
    from aircraft.fdm import new_fdm

    t0 = time.perf_counter()
    for _ in range(repeats):
        new_fdm(model)
    return (time.perf_counter() - t0) / repeats


def worker_start_s() -> float:
    """Seconds for a fresh interpreter to import the simulator (what ``warm_up`` pays per worker)."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import sim.campaign_run, sim.loop"], check=True)
    return time.perf_counter() - t0


def parquet_s_per_flight(campaign: Campaign, rows: list[dict]) -> float:
    """Seconds per flight of rewriting the results file once per flight's row (an upper
    bound: the campaign rewrites it every ``flush_s``, not per row)."""
    from sim.campaign_run import ResultsStore

    with tempfile.TemporaryDirectory() as tmp:
        store = ResultsStore(Path(tmp) / "profile.parquet", campaign, force=True)
        t0 = time.perf_counter()
        for row in rows:
            store.add(row)
            store.flush()
        return (time.perf_counter() - t0) / len(rows)


def profile(campaign: Campaign, samples: int) -> dict:
    """Fly samples 1..``samples`` of ``campaign`` (sample 0 first, uncounted); the figures as a dict."""
    from sim.campaign_run import fly_sample

    columns = draw_samples(campaign, samples + 1)
    flights = scenarios(campaign, columns)
    fly_sample(0, flights[0], sample_row(columns, 0))  # first-use costs (files, caches) out of the figures
    t0, c0 = time.perf_counter(), time.process_time()
    rows = [fly_sample(i, flights[i], sample_row(columns, i)) for i in range(1, samples + 1)]
    wall_s = (time.perf_counter() - t0) / samples
    cpu_s = (time.process_time() - c0) / samples
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    for i in range(1, samples + 1):
        fly_sample(i, flights[i], sample_row(columns, i))
    prof.disable()
    profiled_s = (time.perf_counter() - t0) / samples
    stats = pstats.Stats(prof)
    parts = {label: _stat(stats, path, func, kind) / samples for label, path, func, kind in PARTS}
    parts["the rest (selection, observations, summary)"] = max(profiled_s - sum(parts.values()), 0.0)
    model = flights[0].aircraft
    steps = sum(r["sim_time_s"] or 0.0 for r in rows) / DEFAULT_DT_S / samples  # the session's physics step
    return {"samples": samples, "model": model, "wall_s": wall_s, "cpu_s": cpu_s, "profiled_s": profiled_s, "parts": parts,
            "steps": steps, "step_s": step_cost_s(model), "model_load_s": model_load_s(model),
            "worker_start_s": worker_start_s(), "parquet_s": parquet_s_per_flight(campaign, rows),
            "errors": sum(r["outcome"] == "error" for r in rows)}


def report(fig: dict) -> str:
    wall, prof = fig["wall_s"], fig["profiled_s"]
    floor = fig["steps"] * fig["step_s"]
    cpu = fig["cpu_s"]
    lines = [f"{fig['samples']} flights of {fig['model']}: {wall:.3f} s per flight "
             f"({3600 / wall:,.0f} flights/hour on one core); under cProfile {prof:.3f} s",
             f"CPU time per flight (this process, process_time): {cpu:.3f} s ({3600 / cpu:,.0f} flights/hour per "
             f"core busy flying; the figure to compare on a loaded machine)",
             "split of a flight (profiled):"]
    for label, s in fig["parts"].items():
        lines.append(f"  {label:<55} {s:7.3f} s  {100 * s / prof:5.1f} %")
    lines += [f"JSBSim alone: {fig['steps']:,.0f} steps per flight x {1e6 * fig['step_s']:.1f} us = {floor:.3f} s "
              f"({100 * floor / wall:.0f} % of the plain flight; at most {3600 / floor:,.0f} flights/hour per core)",
              "outside the flight:",
              f"  worker start (import the simulator, once per worker)   {fig['worker_start_s']:7.3f} s",
              f"  JSBSim model load (per flight)                          {fig['model_load_s']:7.4f} s  "
              f"{100 * fig['model_load_s'] / wall:5.2f} % of a flight",
              f"  Parquet rewrite per row (upper bound)                   {fig['parquet_s']:7.4f} s  "
              f"{100 * fig['parquet_s'] / wall:5.2f} % of a flight"]
    if fig["errors"]:
        lines.append(f"note: {fig['errors']} flight(s) raised")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m sim.campaign_profile", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--campaign", type=Path, help="a campaign file (default: the bench's, 1549 from t+0..40 s)")
    p.add_argument("--samples", type=int, default=8, help="flights counted (default 8)")
    args = p.parse_args(argv)
    if not 1 <= args.samples <= 1000:
        p.error("--samples must be in [1, 1000]")
    from sim.campaign_bench import default_campaign

    campaign = load_campaign(args.campaign) if args.campaign else default_campaign(args.samples + 1)
    if campaign.samples < args.samples + 1:
        p.error(f"--samples: the campaign has {campaign.samples} samples; at most {campaign.samples - 1} can be counted")
    print(report(profile(campaign, args.samples)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
