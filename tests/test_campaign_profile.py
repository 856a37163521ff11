"""Where a campaign worker's time goes (sim.campaign_profile) and the worker's flight time."""
from __future__ import annotations

import cProfile
import pstats
import time
from types import SimpleNamespace

import pytest

from sim import campaign_profile as cp
from sim.campaign_run import fly_sample


def _busy(seconds: float) -> None:
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        pass


def _outer() -> None:
    _busy(0.03)
    _busy(0.02)


def test_stat_sums_own_and_cumulative_times_of_a_function_by_file():
    prof = cProfile.Profile()
    prof.enable()
    _outer()
    prof.disable()
    stats = pstats.Stats(prof)
    here = "tests/test_campaign_profile.py"
    assert cp._stat(stats, here, "_busy", "cum") == pytest.approx(0.05, rel=0.5)
    assert cp._stat(stats, here, "_outer", "cum") >= cp._stat(stats, here, "_busy", "cum")
    assert cp._stat(stats, here, "_outer", "own") < 0.5 * cp._stat(stats, here, "_outer", "cum")
    assert cp._stat(stats, "sim/elsewhere.py", "_busy", "cum") == 0.0


def test_the_report_states_the_jsbsim_floor_and_the_overheads_as_shares_of_a_flight():
    fig = {"samples": 4, "model": "A320G", "wall_s": 1.0, "cpu_s": 0.8, "profiled_s": 2.0,
           "parts": {"a": 1.5, "b": 0.5}, "steps": 20000, "step_s": 25e-6, "model_load_s": 0.01,
           "worker_start_s": 3.0, "parquet_s": 0.005, "errors": 0}
    text = cp.report(fig)
    assert "1.000 s per flight (3,600 flights/hour on one core)" in text
    assert "CPU time per flight (this process, process_time): 0.800 s (4,500 flights/hour" in text
    assert "a " in text and " 75.0 %" in text and " 25.0 %" in text
    assert "20,000 steps per flight x 25.0 us = 0.500 s (50 % of the plain flight; at most 7,200" in text
    assert "1.00 % of a flight" in text and "0.50 % of a flight" in text


def test_one_step_of_the_a320g_and_its_load_cost_milliseconds_not_seconds():
    assert 1e-7 < cp.step_cost_s("A320G", steps=200) < 5e-3
    assert 0.0 < cp.model_load_s("A320G", repeats=1) < 2.0


def test_a_rows_wall_time_is_the_workers_whole_flight_set_up_included(monkeypatch):
    import sim.loop

    def slow_run(scenario):
        _busy(0.05)  # set-up the loop's own wall time does not count
        return SimpleNamespace(touchdown=None, g0_estimates=(), outcome="landed", within_tolerance=True,
                               reason="", airport="KLGA", runway="22", bank_deg=30.0, g0_prior=17.25,
                               g0_final=17.0, first_no_reachable_s=None, replans=1, plan_switches=0,
                               sim_time_s=100.0, wall_time_s=0.0)

    monkeypatch.setattr(sim.loop, "run_scenario", slow_run)
    row = fly_sample(3, None, {"start_s": 1.0})
    assert row["sample"] == 3 and row["outcome"] == "landed" and row["wall_time_s"] >= 0.05
