"""JSBSim-in-the-loop tests of sim/: session, sensors, guidance, touchdown, fly.

Everything flies the jsbsim package's c172p (engine out). A tiny equirectangular
frame stands in for planner.geo.LocalFrame so these tests do not depend on it.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from aircraft.profiles import get_profile
from planner.path import FINAL, STRAIGHT, TURN, Trajectory
from sim.atmosphere import calibrated_kt, planning_tas_kt
from sim.fly import LANDED, SAMPLE_COLUMNS, fly_trajectory
from sim.guidance import GuidedPath, Guidance
from sim.sensors import NoiseModel, SensorSample, SensorTap, apply_noise
from sim.session import EngineOutSession, Engines, SessionConfig, Turbulence, Wind
from sim.touchdown import Runway, Touchdown

_A_M, _E2, _FT = 6_378_137.0, 6.694_379_990_14e-3, 1 / 0.3048


class FlatFrame:
    """Test stand-in for planner.geo.LocalFrame: equirectangular about the origin, grid = true."""

    def __init__(self, lat0_deg: float, lon0_deg: float, h0_ft: float = 0.0) -> None:
        self.lat0_deg, self.lon0_deg, self.h0_ft = lat0_deg, lon0_deg, h0_ft
        lat = math.radians(lat0_deg)
        w = 1 - _E2 * math.sin(lat) ** 2
        self._fy = _A_M * (1 - _E2) / w**1.5 * _FT * math.pi / 180
        self._fx = _A_M / math.sqrt(w) * math.cos(lat) * _FT * math.pi / 180

    def to_local(self, lat, lon, h):
        return (lon - self.lon0_deg) * self._fx, (lat - self.lat0_deg) * self._fy, h

    def to_geodetic(self, x, y, z):
        return self.lat0_deg + y / self._fy, self.lon0_deg + x / self._fx, z

    def true_to_grid_deg(self, lat, lon, hdg):
        return hdg % 360.0

    def grid_to_true_deg(self, lat, lon, hdg):
        return hdg % 360.0


PROFILE = get_profile("c172")
RUNWAY = Runway(lat_deg=42.05, lon_deg=-73.02, elevation_ft=500.0, heading_deg=10.0, length_ft=5000.0, width_ft=100.0)


def straight_in(runway: Runway, frame, h0_agl_ft: float = 1000.0, g_clean: float = 9.3, g_dirty: float = 7.0,
                final_ft: float = 2100.0) -> tuple[Trajectory, tuple[float, float, float]]:
    """Straight clean glide then an extended final (kind FINAL) ending at the threshold.

    Follows the planner's convention: kinds[i] / bank[i] describe the leg ending at point i.
    Returns the trajectory and the start (lat, lon, alt MSL).
    """
    tx, ty, _ = frame.to_local(runway.lat_deg, runway.lon_deg, runway.elevation_ft)
    h = math.radians(frame.true_to_grid_deg(runway.lat_deg, runway.lon_deg, runway.heading_deg))
    ux, uy = math.sin(h), math.cos(h)
    z_final = runway.elevation_ft + final_ft / g_dirty
    total = final_ft + (h0_agl_ft - final_ft / g_dirty) * g_clean
    d = np.linspace(total, 0.0, int(math.ceil(total / 100.0)) + 1)
    z = np.where(d > final_ft, z_final + (d - final_ft) / g_clean, runway.elevation_ft + d / g_dirty)
    pts = np.column_stack([tx - d * ux, ty - d * uy, z, np.zeros_like(d)])
    kinds = np.where(d >= final_ft - 1e-6, STRAIGHT, FINAL)
    lat, lon, _ = frame.to_geodetic(float(pts[0, 0]), float(pts[0, 1]), 0.0)
    return Trajectory(pts, kinds), (lat, lon, float(pts[0, 2]))


def straight_turn_path(alt_ft: float, bank_deg: float, g: float = 9.0) -> tuple[Trajectory, float]:
    """East 4000 ft, a 270-degree right turn at bank_deg (TAS-sized radius), north 4000 ft."""
    tas = planning_tas_kt(PROFILE.best_glide_kt, alt_ft - 300.0)
    r = tas**2 / (11.29 * math.tan(math.radians(bank_deg)))
    pts, kinds = [], []
    for x in np.arange(0.0, 4001.0, 100.0):
        pts.append((x, 0.0, alt_ft - x / g, 0.0)); kinds.append(STRAIGHT)
    z0 = pts[-1][2]
    n = int(math.ceil(1.5 * math.pi * r / 80.0))
    for i in range(1, n + 1):
        a = 1.5 * math.pi * i / n
        pts.append((4000.0 + r * math.sin(a), -r + r * math.cos(a),
                    z0 - r * a / (g * math.cos(math.radians(bank_deg))), bank_deg))
        kinds.append(TURN)
    lx, ly, lz, _ = pts[-1]
    for dist in np.arange(100.0, 4001.0, 100.0):
        pts.append((lx, ly + dist, lz - dist / g, 0.0)); kinds.append(STRAIGHT)
    return Trajectory(np.array(pts), np.array(kinds)), r


# -- atmosphere ------------------------------------------------------------------------
def test_planning_tas_matches_jsbsim_and_inverts():
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 10000.0, 90.0, 65.0))
    assert planning_tas_kt(65.0, s.state().h_msl_ft) == pytest.approx(s.state().ktas, rel=2e-3)
    assert calibrated_kt(planning_tas_kt(200.0, 10000.0), 10000.0) == pytest.approx(200.0, abs=1e-6)
    assert planning_tas_kt(100.0, 0.0) == pytest.approx(100.0, abs=1e-6)
    with pytest.raises(ValueError, match="kcas"):
        planning_tas_kt(-5.0, 1000.0)
    with pytest.raises(ValueError, match="alt_ft"):
        planning_tas_kt(65.0, 1e6)


# -- session ------------------------------------------------------------------------------
def test_session_starts_engine_out_and_gliding():
    cfg = SessionConfig("c172p", 42.0, -73.0, 3000.0, 270.0, 65.0, wind=Wind(north_fps=5.0, east_fps=-3.0))
    s = EngineOutSession(cfg)
    assert s.contacts.nose == (0,) and s.contacts.main == (1, 2) and s.contacts.structure == (3, 4, 5, 6)
    assert s.fdm["atmosphere/wind-north-fps"] == pytest.approx(5.0)
    assert s.fdm["atmosphere/wind-east-fps"] == pytest.approx(-3.0)
    st = s.state()
    assert st.heading_true_deg == pytest.approx(270.0, abs=0.1)
    assert st.kcas == pytest.approx(65.0, abs=0.5)
    assert st.vs_fps < 0 and st.gear_pos == 0.0 and st.flap_pos_deg == 0.0
    assert len(st.wow) == 7 and not any(st.wow)
    s.step(3 * 120)
    assert s.t_s == pytest.approx(3.0 + 1 / 120, abs=1e-6)
    assert abs(s.fdm["propulsion/engine[0]/thrust-lbs"]) < 1.0
    assert s.state().h_msl_ft < 3000.0


def test_session_one_engine_left_running():
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 3000.0, 90.0, 65.0,
                                       engines=Engines.one_running(0, 0.6)))
    s.step(3 * 120)
    assert s.fdm["propulsion/engine[0]/thrust-lbs"] > 50.0


def test_session_turbulence_and_extra_properties():
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 3000.0, 90.0, 65.0,
                                       turbulence=Turbulence(windspeed_20ft_fps=15.0, severity=3),
                                       extra_properties={"fcs/speedbrake-cmd-norm": 0.25}))
    assert s.fdm["atmosphere/turb-type"] == 3
    assert s.fdm["fcs/speedbrake-cmd-norm"] == pytest.approx(0.25)


def test_a320g_session_contacts_from_settings():
    from aircraft.fdm import project_models
    from sim.guidance import settings_for
    if "A320G" not in project_models():
        pytest.skip("A320G model not present")
    st = settings_for("A320G")
    s = EngineOutSession(SessionConfig("A320G", 40.8, -73.9, 5000.0, 0.0, 215.0),
                         main_gear=st.main_gear_units, nose_gear=st.nose_gear_units)
    assert s.contacts.nose == (0,) and s.contacts.main == (1, 2)
    assert s.contacts.structure == tuple(range(3, int(s.fdm["gear/num-units"])))
    assert s.contacts.wow_property(5) == "gear/unit[5]/WOW"  # airframe point declared as a BOGEY
    s.step(240)
    assert all(abs(s.fdm[f"propulsion/engine[{i}]/thrust-lbs"]) < 1.0 for i in range(s.num_engines))


@pytest.mark.parametrize("kwargs, field", [
    (dict(alt_ft=100.0, terrain_elevation_ft=500.0), "alt_ft"),
    (dict(heading_deg=400.0), "heading_deg"),
    (dict(kcas=-1.0), "kcas"),
    (dict(guidance_hz=500.0), "guidance_hz"),
    (dict(extra_properties={"x": "y"}), "extra_properties"),
])
def test_session_config_rejects_bad_input(kwargs, field):
    base = dict(model="c172p", lat_deg=42.0, lon_deg=-73.0, alt_ft=3000.0, heading_deg=90.0, kcas=65.0)
    with pytest.raises(ValueError, match=field):
        SessionConfig(**{**base, **kwargs})
    with pytest.raises(ValueError, match="throttle"):
        Engines.one_running(0, 1.5)


# -- sensors ---------------------------------------------------------------------------------
def test_sensor_tap_rate():
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 3000.0, 90.0, 65.0))
    one, two = SensorTap(1.0), SensorTap(2.0)
    for _ in range(10 * 20):  # 10 s polled at 20 Hz
        s.step(6)
        one.poll(s)
        two.poll(s)
    t1 = np.array([x.t_s for x in one.samples])
    assert len(one.samples) == 10 and len(two.samples) == 20
    assert np.allclose(np.diff(t1), 1.0, atol=0.06)
    first = one.samples[0]
    assert first.valid and first.cas_kt == pytest.approx(65.0, abs=2.0) and first.tas_kt > first.cas_kt
    assert first.pressure_alt_ft == pytest.approx(3000.0, abs=50.0)


def _truth(t: float) -> SensorSample:
    return SensorSample(t, True, 68.0, 65.0, 3000.0 - 10 * t, 42.0, -73.0, 3010.0 - 10 * t, 90.0, 91.0, 0.0, 0.0, 0.0)


def _stream(noise: NoiseModel, n: int) -> list[SensorSample]:
    rng = noise.generator()
    return [apply_noise(_truth(float(i)), noise, rng) for i in range(n)]


def test_noise_seed_reproducible_and_dropout_fraction():
    noise = NoiseModel(seed=7, airspeed_sd_kt=1.5, alt_sd_ft=20.0, alt_quantum_ft=4.0, dropout_prob=0.2)
    a, b = _stream(noise, 4000), _stream(noise, 4000)
    c = _stream(NoiseModel(seed=8, airspeed_sd_kt=1.5, alt_sd_ft=20.0, alt_quantum_ft=4.0, dropout_prob=0.2), 4000)
    key = lambda ss: [(x.valid, x.cas_kt, x.pressure_alt_ft) for x in ss]  # noqa: E731
    assert key(a) == key(b)
    assert key(a) != key(c)
    valid = [x for x in a if x.valid]
    dropped = [x for x in a if not x.valid]
    assert len(dropped) / len(a) == pytest.approx(0.2, abs=0.025)
    assert all(math.isnan(x.cas_kt) and math.isnan(x.gps_lat_deg) for x in dropped)
    assert all(x.pressure_alt_ft % 4.0 == 0.0 for x in valid)
    err = np.array([x.cas_kt - 65.0 for x in valid])
    assert np.std(err) == pytest.approx(1.5, rel=0.1)
    with pytest.raises(ValueError, match="dropout_prob"):
        NoiseModel(seed=1, dropout_prob=1.5)


def test_sensor_tap_with_noise_same_seed_same_stream():
    def run(seed):
        s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 3000.0, 90.0, 65.0))
        tap = SensorTap(1.0, NoiseModel(seed, airspeed_sd_kt=1.0, alt_sd_ft=10.0, dropout_prob=0.1))
        for _ in range(8 * 20):
            s.step(6)
            tap.poll(s)
        return [(x.valid, x.cas_kt) for x in tap.samples]
    assert run(3) == run(3)
    assert run(3) != run(4)


# -- guidance --------------------------------------------------------------------------------
def test_progress_never_shortcuts_a_self_crossing_path():
    # two full circles over the same ground (a spiral), then a straight exit north
    r, n = 700.0, 90
    a = np.linspace(0, 4 * math.pi, 2 * n + 1)
    pts = np.column_stack([r * np.sin(a), r * np.cos(a) - r, 5000 - 50 * a, np.full(a.shape, 30.0)])
    exit_ = np.column_stack([np.zeros(20), np.arange(1, 21) * 100.0, np.full(20, 4300.0), np.zeros(20)])
    traj = Trajectory(np.vstack([pts, exit_]), np.array([2] * len(pts) + [1] * 20))
    path = GuidedPath(traj)
    k = 0
    for ang in np.linspace(0, 4 * math.pi, 400):  # fly the circles twice
        k_new, _, e = path.project(k, r * math.sin(ang) + 3.0, r * math.cos(ang) - r, 600.0)
        assert k_new >= k
        assert abs(e) < 10.0
        k = k_new
        s_here = path.s[k]
        assert s_here == pytest.approx(r * ang, abs=150.0)  # never jumped a loop ahead


def _project_full_scan(path, k, x, y, window_ft):
    """GuidedPath.project without its early stop: every segment of the window."""
    from bisect import bisect_right

    m = bisect_right(path.s, path.s[k] + window_ft, k, path.n_seg)
    best = (math.inf, k, 0.0)
    for j in range(k, m):
        dx, dy = x - path.x[j], y - path.y[j]
        a = min(max(dx * path.ux[j] + dy * path.uy[j], 0.0), path.seglen[j])
        ex, ey = dx - a * path.ux[j], dy - a * path.uy[j]
        if ex * ex + ey * ey < best[0]:
            best = (ex * ex + ey * ey, j, a)
    _, j, a = best
    return j, a, (x - path.x[j]) * path.uy[j] - (y - path.y[j]) * path.ux[j]


@pytest.mark.parametrize("seed", range(6))
def test_project_stops_early_with_the_full_scans_answer(seed):
    """Random wiggly paths and tight loops that come back past themselves, aircraft
    on and far off the path: the early stop never changes the closest segment."""
    rng = np.random.default_rng(seed)
    heading = np.cumsum(rng.normal(0.0, 0.6 if seed % 2 else 0.1, 300))
    step = rng.uniform(20.0, 150.0, 300)
    xy = np.cumsum(np.column_stack([step * np.sin(heading), step * np.cos(heading)]), axis=0)
    pts = np.column_stack([xy, np.linspace(5000, 100, 300), np.zeros(300)])
    path = GuidedPath(Trajectory(pts, np.full(300, TURN)))
    for _ in range(400):
        k = int(rng.integers(0, path.n_plan - 2))
        x, y = path.x[k] + rng.normal(0, 400.0), path.y[k] + rng.normal(0, 400.0)
        window = float(rng.uniform(100.0, 5000.0))
        for _ in range(3):  # the same k and window again: the kept bounds
            assert path.project(k, x, y, window) == _project_full_scan(path, k, x, y, window)
            x, y = x + rng.normal(0, 30.0), y + rng.normal(0, 30.0)


def test_guidance_follows_straight_and_turn():
    traj, _ = straight_turn_path(4000.0, 30.0)
    frame = FlatFrame(42.0, -73.0)
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 4000.0, 90.0, 65.0))
    g = Guidance(s, traj, frame, PROFILE)
    n = s.config.steps_per_guidance
    xte, kcas, beta = [], [], []
    while s.t_s < 110.0:
        s.step(n)
        st = g.update()
        if st.t_s > 15.0:
            xte.append(st.cross_track_ft)
            kcas.append(st.kcas)
            beta.append(s.fdm["aero/beta-deg"])
    xte = np.abs(xte)
    assert math.sqrt(np.mean(xte**2)) < 8.0
    assert xte.max() < 25.0
    assert min(kcas) > 62.0 and max(kcas) < 68.0
    assert np.sqrt(np.mean(np.square(beta))) < 1.5
    assert g.path.s[g._k] > 9000.0  # got round the turn and well up the exit leg


def test_guidance_flies_a_two_turn_spiral():
    bank, turns, alt = 30.0, 2, 5000.0
    r = planning_tas_kt(PROFILE.best_glide_kt, alt - 800.0) ** 2 / (11.29 * math.tan(math.radians(bank)))
    pts = [(0.0, y, alt - y / 9.3, 0.0) for y in np.arange(0.0, 1001.0, 100.0)]
    n = int(math.ceil(2 * math.pi * r * turns / 90.0))
    for i in range(1, n + 1):
        a = 2 * math.pi * turns * i / n
        pts.append((r - r * math.cos(a), 1000.0 + r * math.sin(a), pts[10][2] - r * a / 8.0, bank))
    traj = Trajectory(np.array(pts), np.array([STRAIGHT] * 11 + [2] * n))
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, alt, 0.0, 65.0))
    g = Guidance(s, traj, FlatFrame(42.0, -73.0), PROFILE)
    xte = []
    while g.path.s[g._k] < g.path.s_threshold - 200.0 and s.t_s < 200.0:
        s.step(s.config.steps_per_guidance)
        st = g.update()
        if st.t_s > 12.0:
            xte.append(abs(st.cross_track_ft))
    assert g.path.s[g._k] > 1000.0 + 2 * math.pi * r * turns - 300.0  # went round both loops
    assert max(xte) < 20.0 and math.sqrt(np.mean(np.square(xte))) < 6.0


def test_set_trajectory_restarts_at_nearest_point_ahead():
    traj, _ = straight_turn_path(4000.0, 30.0)
    s = EngineOutSession(SessionConfig("c172p", 42.0, -73.0, 4000.0, 90.0, 65.0))
    g = Guidance(s, traj, FlatFrame(42.0, -73.0), PROFILE)
    n = s.config.steps_per_guidance
    while s.t_s < 20.0:
        s.step(n)
        g.update()
    x = g.status.x_ft
    # new plan: the same ground track, but starting 1000 ft behind the aircraft
    shifted = Trajectory(np.vstack([[x - 1000.0, 0.0, 4000.0, 0.0], traj.points[traj.points[:, 0] > x - 900.0]]),
                         np.concatenate([[STRAIGHT], traj.kinds[traj.points[:, 0] > x - 900.0]]))
    g.set_trajectory(shifted)
    assert g.path.s[g._k] == pytest.approx(1000.0, abs=110.0)
    s.step(n)
    assert abs(g.update().cross_track_ft) < 5.0


# -- touchdown --------------------------------------------------------------------------------
def test_runway_along_cross_signs():
    frame = FlatFrame(RUNWAY.lat_deg, RUNWAY.lon_deg)
    h = math.radians(RUNWAY.heading_deg)
    x, y = 1000.0 * math.sin(h) + 50.0 * math.cos(h), 1000.0 * math.cos(h) - 50.0 * math.sin(h)
    lat, lon, _ = frame.to_geodetic(x, y, 0.0)
    along, cross = RUNWAY.along_cross_ft(lat, lon)
    assert along == pytest.approx(1000.0, abs=0.5) and cross == pytest.approx(50.0, abs=0.5)
    assert RUNWAY.contains(along, cross) is False and RUNWAY.contains(along, 20.0)
    with pytest.raises(ValueError, match="runway.width_ft"):
        Runway(42.0, -73.0, 0.0, 10.0, 5000.0, -1.0)


def test_within_tolerance():
    base = dict(t_s=1.0, lat_deg=0.0, lon_deg=0.0, along_ft=500.0, cross_ft=5.0, sink_fps=3.0, kcas=50.0,
                pitch_deg=5.0, bank_deg=0.0, heading_error_deg=0.0, peak_nz=1.5, main_gear_first=True,
                nose_first=False, airframe_contact=False, airframe_units=(), bounced=False, stopped=True,
                stop_t_s=20.0, stop_along_ft=1500.0, stop_cross_ft=2.0, stop_on_runway=True)
    assert Touchdown(**base).within_tolerance()
    for change in (dict(cross_ft=-41.0), dict(along_ft=-1.0), dict(along_ft=3001.0), dict(sink_fps=8.5),
                   dict(airframe_contact=True, airframe_units=(5,))):
        assert not Touchdown(**{**base, **change}).within_tolerance()


# -- whole flights -------------------------------------------------------------------------------
@pytest.mark.parametrize("wind", [Wind(), Wind.from_direction(100.0, 10.0)], ids=["calm", "crosswind10kt"])
def test_c172p_engine_out_straight_in_landing(wind):
    frame = FlatFrame(RUNWAY.lat_deg, RUNWAY.lon_deg, RUNWAY.elevation_ft)
    traj, (lat, lon, alt) = straight_in(RUNWAY, frame)
    cfg = SessionConfig("c172p", lat, lon, alt, RUNWAY.heading_deg, PROFILE.best_glide_kt,
                        terrain_elevation_ft=RUNWAY.elevation_ft, wind=wind)
    res = fly_trajectory(cfg, traj, frame, RUNWAY, PROFILE, sensor_tap=SensorTap(1.0))
    td = res.touchdown
    assert res.outcome == LANDED, res.reason
    assert res.within_tolerance(), td
    assert td.main_gear_first and not td.airframe_contact and not td.bounced
    assert td.sink_fps <= 5.0
    assert td.stopped and td.stop_on_runway
    assert abs(res.final_height_error_ft) < 30.0
    assert res.xte_rms_ft < 5.0 and res.xte_max_ft < 15.0
    assert res.samples.shape[1] == len(SAMPLE_COLUMNS)
    dt = np.diff(res.samples[:, 0])
    assert np.allclose(dt, 0.25, atol=0.01)
    assert len(res.sensor_samples) == pytest.approx(res.t_end_s, abs=2)
