"""A plan whose final is out of reach ends in a forced landing ahead, on the wheels.

Until 2026-12 a flight that learnt no site was reachable kept gliding clean at best-glide
speed along the plan of the closest miss, gear up, and flared only at the lowest flare
height: 105 of the 500 refined flights of the damage campaign (d2872b5) struck the ground
with the airframe at 21-37 ft/s and 214 KCAS, in a turn, where the same flights without
refinement (the final flown, believing it reachable) touched down short at 9 ft/s.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from flight_fixtures import FlatFrame  # noqa: E402
from planner.path import FINAL, STRAIGHT, Trajectory  # noqa: E402
from scenarios.hudson_1549 import scenario_data  # noqa: E402
from sim.autopilot_settings import settings_for  # noqa: E402
from sim.control_law import FINAL_APPROACH, FLARE, FORCED, GLIDE, ControlLaw, final_out_of_reach  # noqa: E402
from sim.loop import run_scenario  # noqa: E402
from sim.path_following import Centreline, GuidedPath, PathFollower  # noqa: E402
from sim.scenario import parse_scenario  # noqa: E402
from test_control_law import A320, state  # noqa: E402

FRAME = FlatFrame(40.0, -73.0)
SETTINGS = settings_for("A320G")


def glide_path(final_height_ft: float) -> GuidedPath:
    """North along x = 0 at 1:10 for 30,000 ft to a runway at elevation 0 whose final
    (the last 5,000 ft) starts ``final_height_ft`` above it (below zero: the glide meets
    the ground first, the plan of a site out of reach)."""
    y = np.arange(0.0, 30001.0, 100.0)
    z = final_height_ft + (25000.0 - y) / 10.0
    z[y > 25000.0] = final_height_ft * (30000.0 - y[y > 25000.0]) / 5000.0
    pts = np.column_stack([np.zeros_like(y), y, z, np.zeros_like(y)])
    kinds = np.where(y > 25000.0, FINAL, STRAIGHT)
    return GuidedPath(Trajectory(pts, kinds), Centreline(0.0, 30000.0, 0.0, 0.0))


def fly_to(path: GuidedPath, y_ft: float, h_ft: float, **kw):
    law = ControlLaw(SETTINGS, A320, 0.05, math.radians(-2.0), 215.0, -38.0)
    fol = PathFollower(FRAME, SETTINGS.gains)
    st = state(y_ft, h_ft=h_ft, wheel_ft=h_ft, **kw)
    fol.set_path(path, st.t_s, st.lat_deg, st.lon_deg, st.v_north_fps, st.v_east_fps)
    cmd = law.update(st, fol.track(st), path)
    return law, fol, cmd


@pytest.mark.parametrize("final_height_ft, out", [(-140.0, True), (10.0, True), (30.0, False), (100.0, False)])
def test_a_final_out_of_reach_is_one_that_starts_below_the_lowest_flare_height(final_height_ft, out):
    assert SETTINGS.flare_min_ft == 25.0
    assert final_out_of_reach(glide_path(final_height_ft), SETTINGS.flare_min_ft) is out


def test_out_of_reach_high_up_the_glide_goes_on_clean():
    """Above the gear-commit height the plan is flown as it is: a site can come back in reach."""
    law, _, cmd = fly_to(glide_path(-140.0), 10000.0, SETTINGS.gear_commit_agl_ft + 50.0)
    assert law.mode == GLIDE and cmd.gear is None and cmd.flap == 0.0


def test_out_of_reach_below_the_gear_commit_height_lands_ahead_configured():
    path = glide_path(-140.0)
    law, fol, cmd = fly_to(path, 20000.0, SETTINGS.gear_commit_agl_ft - 50.0)
    assert law.mode == FORCED and cmd.gear == 1.0 and cmd.flap == SETTINGS.full_flap_cmd_norm
    assert law.forced_at_ft == pytest.approx(SETTINGS.gear_commit_agl_ft - 50.0)
    assert law.forced_final_height_ft == pytest.approx(-140.0, abs=1e-6)
    # the speed command slews from best glide toward the approach speed
    v0 = law.speed_cmd_kt
    st = state(20100.0, t=10.05, h_ft=900.0, wheel_ft=900.0)
    law.update(st, fol.track(st), path)
    assert A320.approach_kt < law.speed_cmd_kt < v0 < A320.best_glide_kt


def test_a_forced_landing_near_the_ground_keeps_the_wings_almost_level_and_flares():
    path = glide_path(-140.0)
    law, fol, _ = fly_to(path, 20000.0, 900.0)
    limit = SETTINGS.gains.min_bank_limit_deg
    for i, h in enumerate((800.0, 300.0, SETTINGS.flare_min_ft)):
        st = state(20000.0, t=10.05 * (i + 1), h_ft=h, wheel_ft=h)
        st.lat_deg, st.lon_deg, _ = FRAME.to_geodetic(-3000.0, 20000.0, 0.0)  # far off the path: a hard turn asked
        law.update(st, fol.track(st), path)
        assert law.mode == (FLARE if h == SETTINGS.flare_min_ft else FORCED)
        assert 0.5 * limit < law.bank_cmd_deg <= limit + 1e-9


@pytest.mark.parametrize("final_height_ft", [30.0, 100.0, 1000.0])
def test_a_final_in_reach_is_flown_as_planned(final_height_ft):
    """A low final (the planner's floor is the flare's highest height, 100 ft for the A320G)
    is reached clean: flown down the plan's glide below the gear-commit height, no forced
    landing before the final, the final at its start."""
    path = glide_path(final_height_ft)
    law, fol, _ = fly_to(path, 20000.0, final_height_ft + 500.0)
    modes = []
    for i, y in enumerate(np.arange(20100.0, 25300.0, 100.0)):
        h = final_height_ft + (25000.0 - y) / 10.0 if y <= 25000.0 else final_height_ft * (30000.0 - y) / 5000.0
        st = state(y, t=10.0 + 0.05 * (i + 1), h_ft=h, wheel_ft=h)
        cmd = law.update(st, fol.track(st), path)
        modes.append(law.mode)
        if y < 25000.0:
            assert law.mode == GLIDE and cmd.gear is None, (y, law.mode)
    assert modes[-1] in (FINAL_APPROACH, FLARE) and FORCED not in modes


def test_flown_the_damaged_1549_out_of_reach_lands_ahead_on_its_wheels():
    """1549 from t+4 with extra drag 0.018 (true g0 about 12): refinement learns KLGA 22 is
    out of reach at about 48 s. The flight lands ahead, configured and slowed, and the
    summary says where: off the runway, short, never a landing (at d2872b5 it struck the
    ground gear up at 35 ft/s and 215 KCAS, 'crashed')."""
    data = scenario_data(4.0, None, True, 1416566242)
    data["damage"] = {"extra_drag_cd": 0.018}
    s = run_scenario(parse_scenario(data, source="test"))
    kinds = [kind for _, kind, _ in s.events]
    assert "no_reachable_site" in kinds and "forced_landing" in kinds
    t_forced = next(t for t, kind, _ in s.events if kind == "forced_landing")
    assert t_forced > next(t for t, kind, _ in s.events if kind == "no_reachable_site")
    assert s.outcome == "off_runway" and s.within_tolerance is False
    td = s.touchdown
    assert td is not None and not td.on_runway and td.along_ft < 0.0
    assert td.sink_fps < 6.0 and td.airspeed_kt < 150.0  # on the wheels, slowed to about the approach speed
