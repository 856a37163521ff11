"""A final below the least final height in wind: called reachable only where it is (issue 11).

1549 in the day's wind (290 deg at 8 kt), runways only: KTEB 24 was called reachable with
its final 104-111 ft above the threshold (the floor: 100 ft) and missed 8-18 s later.
Measured: the first plan was made in still air (the wind estimate came a cycle later),
the wind estimate's 1.9 kt uncertainty (21 ft of final height) was not spared, and a straight-in final 93 ft above the threshold (below the
floor: the guidance flares there) was called reachable and floated 9,400 ft short.
"""
import math
from dataclasses import replace

import pytest

from aircraft.model import GlideModel
from core.units import FPS_PER_KT
from planner.path import Pose
from planner.trajectory import FINAL_RATIO, STRAIGHT_IN, plan_paths

MODEL = replace(GlideModel.with_dirty_ratio(17.25, 9.0, steep_g=7.68, shallow_g=11.21), held_cas_factor=1.0602424639726735)
START = Pose(-1749.7475356241448, 1189.3274446237476, 2204.7854124233127, 295.32747692432486)
KTEB_24 = Pose(-46472.42544779062, -6641.81691619152, 8.0, 228.2798990459413)
FINAL_ENERGY_FT = 1179.4951788251062  # 215 KCAS to 140 KCAS at sea level
WIND_KT, FROM_DEG = 8.0, 290.0  # the day's (grid ~ true here)
WIND_XY = (-WIND_KT * FPS_PER_KT * math.sin(math.radians(FROM_DEG)),
           -WIND_KT * FPS_PER_KT * math.cos(math.radians(FROM_DEG)))
SPEEDS = dict(path_tas_kt=222.0, final_tas_kt=180.0)


def _low(z_ft, wind_xy=WIND_XY, **kw):
    return plan_paths(Pose(START.x_ft, START.y_ft, z_ft, START.heading_deg), (KTEB_24,), MODEL, 30.0, 221.9,
                      final_energy_ft=FINAL_ENERGY_FT, min_final_height_ft=300.0, final_floor_ft=100.0,
                      wind_xy_fps=wind_xy, **SPEEDS, **kw)[0]


def _start_for_final_ft(d_ft: float) -> float:
    """The start height whose low final starts ``d_ft`` above the threshold (the path kept:
    the final's start moves 1:1 with the start's height)."""
    z = START.z_ft
    for _ in range(3):
        p = _low(z)
        assert p.reachable and p.low_final_ft > 0.0
        z += d_ft - p.final_height_ft
    return z


def test_a_low_final_spares_the_wind_uncertainty_and_that_is_what_a_wind_error_costs():
    """10 ft above the floor: reachable in the wind as estimated; with the estimate 1.9 kt
    uncertain (1549's at t = 0) not, short by the spread less those 10 ft, and flown as the
    same path. The spread is what replanning in the wind off by 1 sigma along it moves the
    final's start by (within 25 %)."""
    z = _start_for_final_ft(110.0)
    sure = _low(z)
    assert sure.reachable and sure.family == FINAL_RATIO and sure.final_height_ft == pytest.approx(110.0, abs=0.5)
    sd_fps = 1.9 * FPS_PER_KT
    unsure = _low(z, wind_sd_fps=sd_fps)
    assert not unsure.reachable and unsure.low_final_ft == 0.0
    spread_ft = unsure.deficit_ft + sure.final_height_ft - 100.0  # the floor binds, not the final's ratio
    assert 10.0 < spread_ft < 40.0
    assert (unsure.trajectory.points == sure.trajectory.points).all()  # the plan flown does not change
    w = math.hypot(*WIND_XY)
    moved = [abs(_low(z, wind_xy=(WIND_XY[0] * (1 + k * sd_fps / w), WIND_XY[1] * (1 + k * sd_fps / w)))
                 .final_height_ft - sure.final_height_ft) for k in (-1.0, 1.0)]
    assert 0.75 * spread_ft <= max(moved) <= 1.25 * spread_ft
    # higher by the deficit it is reachable with the uncertainty spared
    assert _low(z + unsure.deficit_ft + 0.5, wind_sd_fps=sd_fps).reachable
    with pytest.raises(ValueError, match="wind_sd_fps"):
        _low(z, wind_sd_fps=-1.0)


def test_a_straight_in_final_starts_at_least_at_the_floor():
    """Lined up 13,857 ft out at 214 KCAS (1549 t+40's last turn's end): from 93 ft above the
    threshold the energy would do (r = 10.8 in the final's range), but the guidance flares
    below the floor; from 150 ft it is a straight-in."""
    thr = Pose(0.0, 0.0, 0.0, 0.0)
    kw = dict(final_energy_ft=FINAL_ENERGY_FT, start_energy_ft=3.0, families=(STRAIGHT_IN,))
    for z_ft, floor_ft, ok in ((93.0, 0.0, True), (93.0, 100.0, False), (150.0, 100.0, True)):
        p = plan_paths(Pose(0.0, -13857.0, z_ft, 0.0), (thr,), MODEL, 30.0, 221.9, final_floor_ft=floor_ft, **kw)[0]
        assert (p.reachable and p.family == STRAIGHT_IN) == ok, (z_ft, floor_ft)


def test_the_first_plan_is_made_in_the_wind_measured_at_the_start():
    """The loop's first plan (t = 0) uses the navigation system's wind, not still air."""
    from scenarios.hudson_1549 import DAY_WIND, scenario_data
    from sim.loop import ClosedLoop
    from sim.scenario import parse_scenario

    loop = ClosedLoop(parse_scenario(scenario_data(40.0, None, True, 1549, wind=DAY_WIND), source="t40"))
    w = loop.planning_wind
    assert w is not None and w.t_s < 0.1 and w.updates == 1 and abs(w.speed_kt - 8.0) < 3.0
    assert math.hypot(*loop.current.path.wind_xy_fps) > 5.0
    assert loop.log.replans == 1 and loop.log.events[0].kind == "wind"


@pytest.mark.xfail(strict=True, reason=(
    "since the speed capture keeps the wing loaded (88bb300) the flight keeps ~40 ft more energy and at "
    "t = 101 s KTEB 24 is reachable with a final 96 ft (wheels) above the threshold; it lands on the runway "
    "but at 9.8 ft/s: flaps frozen at 27 % (the final starts below config_freeze_agl_ft, 400 ft), 11.7 deg "
    "of alpha at 138 KCAS against the 9 deg touchdown pitch (9.7 ft/s at 00547ed; full flaps for a final "
    "begun below the freeze height instead: 4,199 ft short at 163 KCAS; open: the approach speed of the "
    "flaps flown, for the guidance and the planner's final-energy budget)"))
def test_1549_from_t40_in_the_day_wind_is_never_called_reachable():
    """Flown, runways only: no site reachable from the first plan on, and never called so
    after (it was at t = 0 and again at the last turn's end, 93 ft above KTEB 24)."""
    from scenarios.hudson_1549 import DAY_WIND, scenario_data
    from sim.loop import run_scenario
    from sim.scenario import parse_scenario

    s = run_scenario(parse_scenario(scenario_data(40.0, None, True, 1549, wind=DAY_WIND), source="t40"))
    assert s.first_no_reachable_s == 0.0 and s.reachability_changes == ()
    assert not s.within_tolerance
