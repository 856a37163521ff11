"""Issue 11, flown: the A320G closed loop in JSBSim with a steady wind, 8 nm north-west of
LaGuardia at 4,000 ft, planning in the wind estimated from its sensors. A headwind
landing, a tailwind runway rejected for one within the limits, and a crosswind landing,
each touching down within tolerance (the wind-blind planner overruns or lands short in
the same cases: the closing note of issue 11 has the sweep)."""
import pytest

from planner.ranking import wind_components_kt
from planner.runways import airport_runways
from sim.bench_wind_planning import sweep_scenario
from sim.loop import ClosedLoop

RUNWAYS = {s.runway: s for s in airport_runways("KLGA")}


def _fly(heading_deg: float, wind_from_deg: float, wind_kt: float):
    sc = sweep_scenario("A320G", 4000.0, heading_deg, wind_from_deg, wind_kt, True)
    loop = ClosedLoop(sc)
    summary = loop.run()
    north, east = sc.wind_ned_fps[:2]
    head, cross = wind_components_kt((east, north), RUNWAYS[summary.runway].heading_deg)
    return loop, summary, head, cross


def test_headwind_landing_within_tolerance():
    """25 kt from 135: KLGA 13 straight into it; the still-air plan would land 1,900 ft short."""
    _, s, head, _ = _fly(0.0, 135.0, 25.0)
    assert s.wind_planned is not None and s.wind_aware
    assert s.outcome == "landed" and s.within_tolerance, s.outcome
    assert head >= 20.0


def test_tailwind_runway_rejected_and_crosswind_landing_within_tolerance():
    """25 kt from 315: KLGA 13 is a 25 kt tailwind (the A320's limit is 10; planned in still
    air it was the first plan); planned from the start in the wind the navigation system
    measures, the loop never flies it and lands on a runway within the limits, here with
    20+ kt across."""
    loop, s, head, cross = _fly(180.0, 315.0, 25.0)
    assert all(site != "KLGA 13" for _, site, _, _ in loop.log.chosen)
    assert s.events[0][:2] == (0.0, "wind")
    assert s.runway != "13" and head >= -10.0
    assert s.outcome == "landed" and s.within_tolerance, s.outcome
    assert abs(cross) >= 20.0


@pytest.mark.parametrize("aware", [True, False])
def test_wind_blind_comparison_flies_the_same_scenario(aware):
    """planning.wind_aware = false flies the same scenario with the wind-blind planner
    (still-air plans; the summary says so), for the comparison."""
    sc = sweep_scenario("A320G", 4000.0, 0.0, 135.0, 25.0, aware, max_time_s=20.0)
    loop = ClosedLoop(sc)
    for _ in range(5):
        loop.cycle()
    c = loop.current
    assert (c.path.wind_xy_fps != (0.0, 0.0)) == aware
    assert (loop.planning_wind is not None) == aware
