"""The speed capture from a start off best glide (sim.control_law._speed_reference), flown in JSBSim.

Measured on 1549 from t+28 (187 KCAS, best glide 215): the speed-on-pitch law asked
0.8 deg of pitch per kt of error, -10 deg (its floor) at once, and the wing unloaded to
0.27-0.45 g for 4 s; at that load factor the planned turn could not be flown (94-149 ft
wide), then a 1.4-1.8 g pull at 35 deg bank paid for it (energy lost beyond the model).
In a glide the acceleration is bought with path angle (a / g) and changing the path angle
asks V dgamma/dt / g of load factor, so the acceleration asked is slewed (a jerk of
speed_dn_g g^2 / V): the load factor stays near 1 (the turn's need stays available).
"""
from __future__ import annotations

import pytest

import math

from aircraft.profiles import get_profile
from flight_fixtures import RUNWAY, FlatFrame, straight_in
from sim.autopilot_settings import settings_for
from sim.fly import Flight
from sim.session import SessionConfig

#: the session's start (alpha 0, JSBSim's initial condition at the glide's path angle) unloads
#: the wing for the first seconds whatever the law asks (0.3-0.6 g); judged after it
SETTLE_S = 3.5


def _capture(model: str, profile_name: str, start_fraction: float, seconds: float):
    """Fly a straight clean glide from ``start_fraction`` x best glide; (t, nz, kcas) rows."""
    profile = get_profile(profile_name)
    frame = FlatFrame(RUNWAY.lat_deg, RUNWAY.lon_deg, RUNWAY.elevation_ft)
    g = 17.0 if model == "A320G" else 9.3
    traj, (lat, lon, alt) = straight_in(RUNWAY, frame, h0_agl_ft=3000.0, g_clean=g, g_dirty=g / 2.0,
                                        final_ft=8000.0 if model == "A320G" else 2000.0)
    cfg = SessionConfig(model, lat, lon, alt, RUNWAY.heading_deg, start_fraction * profile.best_glide_kt,
                        terrain_elevation_ft=RUNWAY.elevation_ft)
    flight = Flight(cfg, traj, frame, RUNWAY, profile)
    nz = flight.session.node("accelerations/Nz").get_double_value
    rows = []
    while flight.t_s < seconds and not flight.done:
        obs = flight.step(0.25)
        rows.append((obs.t_s, nz(), obs.status.kcas, obs.status.mode))
    return rows, profile, settings_for(model)


@pytest.mark.parametrize("model,profile_name,fraction", [("A320G", "a320", 0.87), ("A320G", "a320", 1.1),
                                                         ("c172p", "c172", 0.8), ("c172p", "c172", 1.2)],
                         ids=["a320-slow", "a320-fast", "c172p-slow", "c172p-fast"])
def test_the_speed_capture_keeps_the_load_factor_a_turn_needs(model, profile_name, fraction):
    rows, profile, settings = _capture(model, profile_name, fraction, 45.0)
    assert all(mode == "glide" for *_, mode in rows)  # the final is still ahead
    settled = [(t, n, v) for t, n, v, _ in rows if t >= SETTLE_S]
    dn = settings.gains.speed_dn_g
    # the load factor stays within the capture's dn and as much again for the speed loop's own
    # terms (d028e80, a320-slow: 0.59..1.46 g; now 0.90..1.10)
    assert min(n for _, n, _ in settled) >= 1.0 - 2.0 * dn
    assert max(n for _, n, _ in settled) <= 1.0 + 2.0 * dn
    # and the speed is captured all the same: within 3 kt of best glide by the end
    assert abs(settled[-1][2] - profile.best_glide_kt) <= 3.0


def _law(model: str, kcas0: float):
    from sim.control_law import ControlLaw

    settings = settings_for(model)
    profile = get_profile("a320" if model == "A320G" else "c172")
    return ControlLaw(settings, profile, 0.05, math.radians(-3.0), kcas0, -20.0), settings, profile


@pytest.mark.parametrize("model", ["A320G", "c172p"])
def test_the_speed_reference_starts_at_the_speed_flown_and_slews_its_acceleration(model):
    """Glide: from the speed flown to best glide, the acceleration asked rising and falling at
    most at the jerk speed_dn_g g^2 / V, at most speed_ramp_kt_s, reaching it without passing it."""
    vb = float(get_profile("a320" if model == "A320G" else "c172").best_glide_kt)
    for start in (0.85 * vb, 1.15 * vb):
        law, settings, profile = _law(model, start)
        assert law.speed_cmd_kt == pytest.approx(start)
        vt_fps = 1.3 * vb * 1.6878
        j = settings.gains.speed_dn_g * 32.174 ** 2 / vt_fps / 1.6878
        law._speed_target_kt = vb
        prev_a, cmds = 0.0, []
        for _ in range(int(120 / 0.05)):
            a = law._speed_reference(vt_fps, 0.05, True)
            assert abs(a - prev_a) <= j * 0.05 + 1e-9 and abs(a) <= settings.speed_ramp_kt_s + 1e-9
            prev_a = a
            cmds.append(law.speed_cmd_kt)
        assert cmds[-1] == pytest.approx(vb, abs=0.05)
        assert max(cmds) <= vb + 0.5 if start < vb else min(cmds) >= vb - 0.5


def test_the_end_of_the_finals_slow_down_asks_no_push_over():
    """Final (pull not limited): a slow-down follows its target from the start, and its end
    (the approach speed reached just above the flare) eases the acceleration back to zero at
    the jerk instead of at once (d028e80: a step of ~1.6 kt/s, 5 deg of pitch down at 50 ft)."""
    law, settings, profile = _law("A320G", 160.0)
    vt_fps = 240.0
    j = settings.gains.speed_dn_g * 32.174 ** 2 / vt_fps / 1.6878
    target = 160.0
    law._speed_target_kt = target
    for _ in range(20):
        law._speed_reference(vt_fps, 0.05, False)  # the glide's steady state: on its target
    prev_a = 0.0
    for i in range(int(60 / 0.05)):
        target = max(140.0, target - 1.6 * 0.05)  # the plan's speeds: down at 1.6 kt/s to 140
        law._speed_target_kt = target
        a = law._speed_reference(vt_fps, 0.05, False, 140.0)
        if i == 100:  # 5 s in: on the target, at its rate (it starts at once: not lagging by a^2 / 2j)
            assert law.speed_cmd_kt == pytest.approx(target, abs=1.0) and a == pytest.approx(-1.6, abs=0.3)
        assert a - prev_a <= j * 0.05 + 1e-9  # rising (toward a push) at most at the jerk
        assert law.speed_cmd_kt >= 140.0 - 0.5  # eased onto the approach speed, not past it
        prev_a = a
    assert law.speed_cmd_kt == pytest.approx(140.0, abs=0.5) and abs(prev_a) < 0.05


def test_1549_from_t28_in_the_day_wind_stays_reachable_and_lands_within_tolerance():
    """Flown, runways only (d028e80: KTEB 24 reachable at 3-18 s, lost, again at 47 s; landed at
    10.4 ft/s): with the wing kept loaded through the speed capture the energy the plan counts
    on is there, so the plan called reachable stays so, and its landing is within tolerance."""
    from scenarios.hudson_1549 import DAY_WIND, scenario_data
    from sim.loop import run_scenario
    from sim.scenario import parse_scenario

    s = run_scenario(parse_scenario(scenario_data(28.0, None, True, 1549, wind=DAY_WIND), source="t28"))
    assert s.airport == "KTEB" and s.runway == "24"
    assert [r for _, r in s.reachability_changes] == [True]  # once reachable, never lost again
    assert s.reachability_changes[0][0] < 10.0
    assert s.within_tolerance, s.touchdown
