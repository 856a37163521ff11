"""The A320-class model flown to touchdown in JSBSim: the paper's twelve
hypothetical LaGuardia starts (planned once), US Airways 1549 closed loop, and
the damaged aircraft with and without refinement (the DDDAS effect).

Each run takes one to three seconds of wall time; the whole file well under a
minute."""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from scenarios.hudson_1549 import scenario_data  # noqa: E402
from scenarios.lga_hypothetical import ALTITUDES_FT, RUNWAYS, scenario_for  # noqa: E402
from sim.loop import run_scenario  # noqa: E402
from sim.scenario import load_scenario, parse_scenario  # noqa: E402
from sim.truth import true_g0  # noqa: E402

TOL = {"cross_ft": 40.0, "along_max_ft": 3000.0, "sink_fps": 8.0}


def assert_on_runway(s, airport: str | None = None) -> None:
    td = s.touchdown
    assert s.outcome == "landed", (s.outcome, s.reason, td)
    assert abs(td.cross_ft) <= TOL["cross_ft"], td
    assert 0.0 <= td.along_ft <= TOL["along_max_ft"], td
    assert td.sink_fps <= TOL["sink_fps"] and not td.airframe_contact, td
    assert s.within_tolerance is True
    if airport is not None:
        assert s.airport == airport


@pytest.fixture(scope="module")
def lga_g0():
    """The A320G's own measured g0 (one JSBSim measurement per start altitude)."""
    return {alt: scenario_for(alt, RUNWAYS[0]).g0_prior for alt in ALTITUDES_FT}


@pytest.mark.parametrize("alt_ft", ALTITUDES_FT)
@pytest.mark.parametrize("runway", RUNWAYS)
def test_lga_hypothetical_reachable_plans_touch_down_on_the_runway(alt_ft, runway, lga_g0):
    s = run_scenario(scenario_for(alt_ft, runway, lga_g0[alt_ft]))
    first = [text for t, kind, text in s.events if kind == "replan" and text.startswith("first plan:")]
    assert len(first) == 1  # the one plan, from the start state
    if "(unreachable)" in first[0]:
        assert s.first_no_reachable_s == 0.0  # said at once
        pytest.skip(f"KLGA {runway} is out of reach from {alt_ft} ft (the planner says so at t = 0)")
    assert s.replans == 1  # planned once, flown open loop
    assert_on_runway(s, "KLGA")
    assert s.runway.lstrip("0") == runway


def test_hudson_1549_lands_at_laguardia_with_refinement():
    """``make run``'s scenario (recorder time t+4 s): KLGA 22 within tolerance."""
    s = run_scenario(parse_scenario(scenario_data(4.0, None, True, 1549), source="test"))
    assert_on_runway(s, "KLGA")


def test_hudson_1549_from_the_bird_strike_estimates_g0_within_3_percent():
    """From t+0 with the default banks (the exact plan turns at 45-55 deg most of the way):
    the compensated estimator accepts estimates in the turns, each within 3 % of the
    truth (the aerodynamic ratio). Until 2026-12 the paper's gated estimator accepted
    nothing here, and only a plan at 30 deg gave it a steady stretch."""
    scenario = parse_scenario(scenario_data(0.0, None, True, 1549), source="test")
    s = run_scenario(scenario)
    assert_on_runway(s, "KLGA")
    truth = true_g0(scenario)
    assert s.estimator == "compensated" and len(s.g0_estimates) >= 5
    assert all(abs(g - truth) / truth < 0.03 for _, g in s.g0_estimates)
    assert len(s.g0_standard_errors) == len(s.g0_estimates)
    assert all(0.0 < se < 0.03 * truth for _, se in s.g0_standard_errors)
    # the first estimate waits for the turn's wind to be known well enough (48 s; issue 12's
    # 25 s is beyond what the air data give in a 45 deg turn: refinement.compensated's docstring)
    assert s.g0_estimates[0][0] <= 55.0


def test_hudson_1549_late_start_accepts_no_biased_estimate():
    """From t+28 (no runway in reach) the paper's estimator accepted 15.61-16.08 against
    a truth of 18.24 (12 % low); the compensated one accepts none outside 3 %."""
    scenario = parse_scenario(scenario_data(28.0, None, True, 1549), source="test")
    s = run_scenario(scenario)
    truth = true_g0(scenario)
    assert s.g0_estimates
    assert all(abs(g - truth) / truth < 0.03 for _, g in s.g0_estimates)


def test_steady_wind_lands_within_tolerance():
    """15 kt from 310 true over 1549's t+4 state (crosswind on KLGA 22)."""
    s = run_scenario(load_scenario(ROOT / "scenarios" / "steady_wind.toml"))
    assert_on_runway(s)


def test_damaged_aircraft_static_prior_misses_refined_knows_early():
    base = load_scenario(ROOT / "scenarios" / "damaged_a320.toml")
    static = run_scenario(base.with_changes(refine=False, name="damaged_static"))
    refined = run_scenario(base.with_changes(refine=True, name="damaged_refined"))
    # the static prior starts on a plan it calls reachable ...
    first = next(e for e in static.events if e[1] == "replan")  # after the wind measured at t = 0
    assert first[0] == 0.0 and "(reachable" in first[2]
    # ... and does not land on that runway
    assert not (static.outcome == "landed" and static.within_tolerance)
    # refinement learns a g0 near the truth, far below the prior ...
    est = [g for _, g in refined.g0_estimates]
    truth = true_g0(base)
    assert truth < 14.0 and est and all(abs(g - truth) / truth < 0.03 for g in est)
    # ... and lands, or says nothing is reachable before the static run does
    if not (refined.outcome == "landed" and refined.within_tolerance):
        assert refined.first_no_reachable_s is not None
        assert static.first_no_reachable_s is None or refined.first_no_reachable_s < static.first_no_reachable_s


def _klga22_case(name: str, az_from_threshold_deg: float, dist_ft: float, alt_ft: float, heading_deg: float,
                 kcas: float = 215.0):
    """An A320G engine-out start ``dist_ft`` from the KLGA 22 threshold along true
    azimuth ``az_from_threshold_deg`` (sensor noise on, still air)."""
    from core.geo import WGS84
    from planner.runways import find_runway

    t = find_runway("KLGA", "22")
    lon, lat, _ = WGS84.fwd(t.lon_deg, t.lat_deg, az_from_threshold_deg, dist_ft * 0.3048)
    return parse_scenario({
        "name": name, "aircraft": "A320G",
        "start": {"lat_deg": lat, "lon_deg": lon, "alt_ft": alt_ft, "heading_deg": heading_deg % 360.0, "kcas": kcas},
        "sensors": {"noise": True, "seed": 7}, "sites": {"airports": ["KLGA"]},
    }, source=name)


@pytest.mark.parametrize("name, az, dist_ft, alt_ft, heading", [
    ("over_the_threshold_at_3000_ft", 0.0, 0.0, 3013.0, 212.17),
    ("heading_away_at_7000_ft_8_nm_out", 32.17, 8 * 6076.0, 7000.0, 32.17),
    ("at_30000_ft_20_nm_out", 30.0, 20 * 6076.0, 30000.0, 90.0),
])
def test_starts_off_the_tuned_ones_land_within_tolerance(name, az, dist_ft, alt_ft, heading):
    """Every plan flown is exact now: over the threshold high, heading away, and far
    above (a start that once switched runways 21 times and flew past the end)."""
    s = run_scenario(_klga22_case(name, az, dist_ft, alt_ft, heading))
    assert_on_runway(s, "KLGA")
    assert s.plan_switches <= 6


def test_lined_up_on_the_final_at_500_ft_lands_straight_ahead():
    """1 nm out at 500 ft and 160 KCAS on the KLGA 22 final: the final is flown from
    where the aircraft is (450 ft and 160 -> 140 KCAS to lose over 6,076 ft: a ratio of
    8.1, inside the A320G's 7.68-11.21), within tolerance. Until 2026-12 the planner's
    shortest final (bleeding best-glide speed, about 2 nm) lay behind the aircraft and
    it turned 45 deg at 500 ft toward KLGA 13 and crashed."""
    s = run_scenario(_klga22_case("lined_up_500_ft_160_kcas", 32.17, 6076.0, 513.0, 212.17, kcas=160.0))
    assert_on_runway(s, "KLGA")
    assert s.runway == "22" and s.plan_switches == 0


def test_lined_up_too_fast_for_the_steepest_final_says_so_and_goes_straight_ahead():
    """The same at 180 KCAS: 1,021 ft of energy height over 6,076 ft needs 5.95:1, the
    A320G's steepest final is 7.68:1 (aircraft/figures.md). The planner says it
    arrives high (about 270 ft of energy to spare) and flies it straight ahead, the
    closest miss, rather than turn at 500 ft; the summary reports where it touched
    down and whether it stopped on the runway, never a landing within tolerance."""
    s = run_scenario(_klga22_case("lined_up_500_ft_180_kcas", 32.17, 6076.0, 513.0, 212.17, kcas=180.0))
    said = [text for _, kind, text in s.events if kind == "no_reachable_site"]
    assert said and "KLGA 22" in said[0] and "ft high" in said[0]
    assert s.runway == "22" and s.plan_switches == 0 and s.touchdown is not None
    assert s.touchdown.on_runway and abs(s.touchdown.cross_ft) < 40.0 and s.touchdown.along_ft > 3000.0
    assert s.within_tolerance is False and s.outcome in ("landed", "overran")


def test_the_papers_estimator_still_flies_and_says_so():
    """``[estimator] method = "paper"``: the same 1549 flight with the paper's estimator
    behind its steadiness gate (it accepts nothing from t+4: the plan turns all the way)."""
    data = scenario_data(4.0, None, True, 1549)
    data.setdefault("estimator", {})["method"] = "paper"
    s = run_scenario(parse_scenario(data, source="test"))
    assert s.estimator == "paper"
    assert_on_runway(s, "KLGA")
    assert all(se >= 0.0 for _, se in s.g0_standard_errors)
