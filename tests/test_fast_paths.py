"""Fast paths equal the slow ones they replace, to the last bit: a hot path made cheaper
must not move a flight (the determinism tests compare whole flights; these say where)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from core.geo import LocalFrame
from refinement.compensated import _cumulative, _cumulative_jacobian, _trapezoid_weights
from sim.session import EngineOutSession, SessionConfig, Wind, _air_track_true_deg


def _jacobian_by_rows(rate_jac, dt):
    """The trapezoid weights built row by row (the original loop)."""
    n, m = rate_jac.shape
    w = np.zeros((n, n))
    for i in range(1, n):
        w[i] = w[i - 1]
        w[i, i - 1] += 0.5 * dt[i - 1]
        w[i, i] += 0.5 * dt[i - 1]
    return (w[:, :, None] * rate_jac[None, :, :]).reshape(n, n * m)


@pytest.mark.parametrize("n, m", [(2, 1), (5, 2), (61, 1), (61, 2)])
def test_trapezoid_weights_by_cumulative_sum_are_the_row_loops(n, m):
    rng = np.random.default_rng(n * 10 + m)
    dt = rng.uniform(0.5, 1.5, n - 1)
    rate_jac = rng.normal(size=(n, m))
    slow = _jacobian_by_rows(rate_jac, dt)
    assert np.array_equal(_cumulative_jacobian(rate_jac, dt), slow)
    assert np.array_equal(_cumulative_jacobian(rate_jac, dt, _trapezoid_weights(dt)), slow)


def test_trapezoid_weights_integrate_as_the_cumulative_trapezoid():
    """The Jacobian of the integral is the integral's own weights: w @ rate = _cumulative(rate)."""
    rng = np.random.default_rng(3)
    dt = rng.uniform(0.5, 1.5, 30)
    rate = rng.normal(size=31)
    assert np.allclose(_trapezoid_weights(dt) @ rate, _cumulative(rate, dt), rtol=1e-12, atol=1e-12)


def test_session_state_by_cached_nodes_is_the_string_lookup():
    """state() reads every property through a cached node: the values fdm[name] gives, exactly."""
    s = EngineOutSession(SessionConfig("A320G", 40.85, -73.87, 3152.0, 347.4, 207.0,
                                       wind=Wind.from_direction(290.0, 12.0)))
    s.step(250)
    f = s.fdm
    st = s.state()
    heading = f["attitude/psi-deg"] % 360.0
    expected = dict(
        t_s=f["simulation/sim-time-sec"], lat_deg=f["position/lat-geod-deg"], lon_deg=f["position/long-gc-deg"],
        h_msl_ft=f["position/h-sl-ft"], h_agl_ft=f["position/h-agl-ft"],
        pressure_alt_ft=f["atmosphere/pressure-altitude"], kcas=f["velocities/vc-kts"],
        ktas=f["velocities/vtrue-kts"], gs_fps=f["velocities/vg-fps"], heading_true_deg=heading,
        track_true_deg=math.degrees(f["flight-path/psi-gt-rad"]) % 360.0, bank_deg=f["attitude/phi-deg"],
        pitch_deg=f["attitude/theta-deg"], sideslip_deg=f["aero/beta-deg"], vs_fps=-f["velocities/v-down-fps"],
        gear_pos=f["gear/gear-pos-norm"], flap_pos_deg=f["fcs/flap-pos-deg"], load_factor=f["accelerations/Nz"],
        v_north_fps=f["velocities/v-north-fps"], v_east_fps=f["velocities/v-east-fps"],
        v_down_fps=f["velocities/v-down-fps"],
        air_track_true_deg=_air_track_true_deg(f["velocities/v-north-fps"], f["velocities/v-east-fps"],
                                               f["atmosphere/total-wind-north-fps"],
                                               f["atmosphere/total-wind-east-fps"], heading))
    for name, value in expected.items():
        assert getattr(st, name) == value, name
    assert st.kcas > 150.0 and st.h_msl_ft < 3152.0  # a real glide, not zeros read from nowhere


def test_scalar_heading_conversion_is_the_array_one():
    """The scalar Jacobian check (math) and the array one (numpy) give the same headings."""
    frame = LocalFrame(40.78, -73.87)
    lats = np.array([40.70, 40.85, 41.30, 39.90])
    lons = np.array([-74.10, -73.60, -72.90, -75.00])
    heads = np.array([0.0, 47.5, 181.0, 359.9])
    arr = frame.true_to_grid_deg(lats, lons, heads)
    for i in range(len(lats)):
        assert frame.true_to_grid_deg(float(lats[i]), float(lons[i]), float(heads[i])) == pytest.approx(arr[i], abs=1e-12)
    with pytest.raises(ValueError, match="antipode"):
        frame.true_to_grid_deg(-40.78, 106.13, 0.0)


def test_planned_path_without_init_is_the_dataclass_one():
    """planner.trajectory._planned_path (PlannedPath without the frozen __init__) makes the
    instance PlannedPath(**fields) makes, given every field; _build gives every field."""
    from dataclasses import fields as dc_fields

    from aircraft.model import GlideModel
    from planner.path import Pose
    from planner.trajectory import PlannedPath, _planned_path, plan_paths

    model = GlideModel.with_dirty_ratio(17.25, 9.0, steep_g=5.0)
    thresholds = [Pose(0, 0, 20, 44), Pose(9000, -4000, 10, 220), Pose(-60000, 2000, 0, 310)]
    paths = plan_paths(Pose(-20000, 30000, 6000, 180), thresholds, model, 30, 210, final_energy_ft=1179.4,
                       wind_xy_fps=(25.0, -18.0), path_tas_kt=230.0, final_tas_kt=190.0)
    names = {f.name for f in dc_fields(PlannedPath)}
    for p in paths:
        kw = {n: p.__dict__[n] for n in names}
        assert set(p.__dict__) >= names
        assert PlannedPath(**kw).__dict__ == _planned_path(**kw).__dict__


def test_an_unreachable_plans_ground_miss_is_integrated_on_first_use():
    """In wind an unreachable plan's ground miss is integrated when asked, the same doubles
    as at the build; a reachable plan's at the build (it decides the plan)."""
    from aircraft.model import GlideModel
    from planner.path import Pose
    from planner.trajectory import _air_mass, _ground_end_miss_ft, plan_paths

    model = GlideModel.with_dirty_ratio(17.25, 9.0, steep_g=5.0)
    start = Pose(-20000, 30000, 6000, 180)
    thresholds = [Pose(0, 0, 20, 44), Pose(-150000, 2000, 0, 310)]  # the second out of reach
    reach, far = plan_paths(start, thresholds, model, 30, 210, final_energy_ft=1179.4, wind_xy_fps=(25.0, -18.0),
                            path_tas_kt=230.0, final_tas_kt=190.0)
    assert reach.reachable and isinstance(reach._ground_miss, float) and reach.ground_miss_ft == reach._ground_miss
    assert not far.reachable and isinstance(far._ground_miss, tuple)
    wind = _air_mass((25.0, -18.0), 210, 230.0, 190.0)
    s, t, legs, w = far._ground_miss
    assert (s, t) == (start, thresholds[1]) and w == wind
    assert far.ground_miss_ft == float(_ground_end_miss_ft(start, thresholds[1], legs, wind))
    still = plan_paths(start, thresholds, model, 30, 210, final_energy_ft=1179.4)
    assert [p.ground_miss_ft for p in still] == [0.0, 0.0]
