"""The wind smoothed over an estimator window (refinement.wind.WindEstimator.smoothed) and
the compensated estimator's airspeeds from it: GNSS velocity less that wind, its error
shared between samples (a slowly drifting wind error is one error, not many)."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from core.units import FPS_PER_KT, G_FPS2
from refinement.compensated import CompensatedEstimator, CompensatedParams
from refinement.wind import SmoothedWind, WindEstimator
from test_estimator_compensated import A320, G0, stream

WIND_NE_FPS = (-20.0, 15.0)


def turning_filter(seed: int, n: int = 60, rate_deg_s: float = 6.0) -> WindEstimator:
    """A wind filter fed ``n`` noisy 1 Hz samples of a constant wind while turning."""
    rng = np.random.default_rng(seed)
    wf = WindEstimator()
    for k in range(n):
        hdg = (k * rate_deg_s) % 360.0
        v = 360.0
        an, ae = v * math.cos(math.radians(hdg)), v * math.sin(math.radians(hdg))
        wf.update(float(k), v / FPS_PER_KT + 1.5 * rng.standard_normal(), hdg,
                  an + WIND_NE_FPS[0] + 0.5 * rng.standard_normal(), ae + WIND_NE_FPS[1] + 0.5 * rng.standard_normal())
    return wf


def test_smoothed_covariance_is_the_gain_chain_and_ends_at_the_filter():
    wf = turning_filter(1)
    sm = wf.smoothed(0.0)
    n = len(sm.t_s)
    assert n == 60 and sm.gains.shape == (59, 3, 3)
    assert np.allclose(sm.ne_fps[-1], [wf.last.north_fps, wf.last.east_fps])
    assert np.allclose(sm.cov_fps2[-1], wf._kf.P)
    c = sm.horizontal_cov_fps2()
    assert c.shape == (120, 120) and np.allclose(c, c.T)
    assert np.all(np.linalg.eigvalsh(c) > -1e-9)
    for i, j in ((0, 0), (0, 7), (3, 40), (20, 59)):
        chain = np.eye(3)
        for k in range(i, j):
            chain = chain @ sm.gains[k]
        assert np.allclose(c[2 * i: 2 * i + 2, 2 * j: 2 * j + 2], (chain @ sm.cov_fps2[j])[:2, :2], atol=1e-12)
    assert c[0, 10] / math.sqrt(c[0, 0] * c[10, 10]) > 0.5  # neighbours share their error (north, 5 s apart)
    assert np.allclose(sm.air_velocity_fps()[:, :2], sm.gnss_fps[:, :2] - sm.ne_fps)
    assert wf.smoothed(60.0) is None


def test_smoothing_narrows_the_window_start():
    """At a window's first sample the filter has seen one measurement; smoothed, the wind
    there uses all 60: over 12 seeds its error is less than half the filter's."""
    filt, smooth = [], []
    for seed in range(12):
        wf = WindEstimator()
        first = None
        rng = np.random.default_rng(seed)
        for k in range(60):
            hdg = (k * 6.0) % 360.0
            an, ae = 360.0 * math.cos(math.radians(hdg)), 360.0 * math.sin(math.radians(hdg))
            w = wf.update(float(k), 360.0 / FPS_PER_KT + 1.5 * rng.standard_normal(), hdg,
                          an + WIND_NE_FPS[0] + 0.5 * rng.standard_normal(),
                          ae + WIND_NE_FPS[1] + 0.5 * rng.standard_normal())
            if k == 5:
                first = (w.north_fps, w.east_fps)
        filt.append(np.subtract(first, WIND_NE_FPS))
        smooth.append(wf.smoothed(0.0).ne_fps[5] - WIND_NE_FPS)
    rms = lambda e: math.sqrt(np.mean(np.square(e)))  # noqa: E731
    assert rms(smooth) < 0.5 * rms(filt)


class FixedWind:
    """A wind source whose every sample's wind is off by ``error_fps`` (ft/s, north, east):
    fully shared between samples (``gains`` = I) or, for comparison, taken as independent
    from sample to sample (``gains`` = 0)."""

    def __init__(self, samples, wind_fps, error_fps, sd_fps: float, shared: bool = True):
        self.params = SimpleNamespace(ground_velocity_sd_fps=0.5)
        t = np.array([s[0] for s in samples])
        n = len(t)
        self._sm = SmoothedWind(t, np.tile(np.add(wind_fps, error_fps), (n, 1)), ground_velocity(samples, wind_fps),
                                np.tile(np.diag([sd_fps**2, sd_fps**2, 0.0]), (n, 1, 1)),
                                np.tile(np.eye(3) if shared else np.zeros((3, 3)), (n - 1, 1, 1)))

    def smoothed(self, since_s):
        keep = self._sm.t_s >= since_s
        k = int(np.argmax(keep))
        sm = self._sm
        return SmoothedWind(sm.t_s[k:], sm.ne_fps[k:], sm.gnss_fps[k:], sm.cov_fps2[k:], sm.gains[k:][: len(sm.t_s) - k - 1])


def ground_velocity(samples, wind_fps):
    """The GNSS velocity of a synthetic stream flown in a coordinated turn in ``wind_fps``."""
    out, hdg = [], 0.0
    for i, (t, tas, alt, bank, _n) in enumerate(samples):
        v = tas * FPS_PER_KT
        if i:
            hdg += G_FPS2 * math.tan(math.radians(bank)) / v * (t - samples[i - 1][0])
        sink = -(samples[min(i + 1, len(samples) - 1)][2] - samples[max(i - 1, 0)][2]) / 2.0
        h = math.sqrt(v * v - sink * sink)
        out.append((h * math.cos(hdg) + wind_fps[0], h * math.sin(hdg) + wind_fps[1], sink))
    return np.array(out)


def fly(samples, wind):
    # the load-factor compensation taken as exact: these tests weigh the wind's error alone
    est = CompensatedEstimator(CompensatedParams(min_span_s=14.0, alt_sd_ft=4.0, tas_sd_kt=1.5, max_rel_se=1.0,
                                                 turn_comp_rel_sd=0.0, pushover_comp_rel_sd=0.0),
                               load_factor_factor=A320.load_factor_factor, wind=wind)
    out = None
    for t, tas, alt, bank, n in samples:
        r = est.update(t, tas + 3.0, alt, bank, load_factor=n)  # the air data 3 kt off: not used
        out = r.estimate or out
    return out


def test_airspeeds_from_the_attached_wind():
    s = stream(40, lambda t: 215.0, lambda t: 45.0)
    est = fly(s, FixedWind(s, (10.0, -5.0), (0.0, 0.0), 0.05))
    assert est.g0 == pytest.approx(G0, rel=2e-3)


def test_a_shared_wind_error_widens_the_standard_error_to_cover_it():
    """A 45 deg turn through 250 deg with the wind 1.5 ft/s off: the kinetic energy in the
    air swings by up to 2 V dw / g = 34 ft. Taken as independent per sample (3.3 % off)
    the standard error claims under half the error; shared, the fit leans on what the wind
    error cannot explain (0.7 % off) and its standard error covers the rest."""
    s = stream(40, lambda t: 215.0, lambda t: 45.0)
    shared = fly(s, FixedWind(s, (10.0, -5.0), (1.5, 0.0), 1.5, shared=True))
    white = fly(s, FixedWind(s, (10.0, -5.0), (1.5, 0.0), 1.5, shared=False))
    err_shared, err_white = abs(shared.g0 - G0), abs(white.g0 - G0)
    assert err_white > 0.03 * G0  # the error is real
    assert err_white > 2.2 * white.se
    assert err_shared < 0.3 * err_white
    assert err_shared < 0.5 * shared.se
    assert shared.se > 1.5 * white.se


def test_a_wind_error_shared_by_a_straight_glide_enters_through_the_airspeed_only():
    """Wings level at constant airspeed a wind error common to every sample cancels in the
    energy the drag dissipates (``sum v_a . dv_g / g``, ``dv_g`` = 0) but not in the air
    distance: the estimate is off by the airspeed's error along the track alone (1.5 ft/s
    of 363, 0.4 %), and the standard error, charged the wind's error in the airspeed too,
    covers it (it did not: the air distance was taken as exact)."""
    s = stream(40, lambda t: 215.0, lambda t: 0.0)  # heading north
    off = fly(s, FixedWind(s, (10.0, -5.0), (1.5, -1.0), 1.5, shared=True))
    known = fly(s, FixedWind(s, (10.0, -5.0), (0.0, 0.0), 1e-6, shared=True))
    v_fps = 215.0 * FPS_PER_KT
    assert off.g0 / G0 - 1.0 == pytest.approx(-1.5 / v_fps, rel=0.05)
    assert known.g0 == pytest.approx(G0, rel=1e-4)
    assert abs(off.g0 - G0) < 1.5 * off.se
    assert off.se > 1.2 * known.se


def test_attach_wind_refuses_what_is_not_a_wind_estimator():
    with pytest.raises(ValueError):
        CompensatedEstimator().attach_wind(object())
    with pytest.raises(ValueError):
        CompensatedEstimator(reference_g0=-1.0)


def test_extra_drag_shrinks_the_turn_penalty_by_the_induced_share():
    """Extra (parasite) drag leaves the induced drag's growth with load factor as it is, so
    the relative drag increase of a turn scales with g0 over the clean aircraft's. JSBSim,
    A320G at 215 KCAS, clean 17.23 against 12.29 with extra CD 0.016 (ratio 0.713): the
    increase D(n)/D(1) - 1 is 0.150 / 0.108 at 30 deg, 0.456 / 0.329 at 45, 0.953 / 0.689
    at 55 (ratios 0.72). With ``reference_g0`` the estimator counts that; without, a
    damaged aircraft turning at 45 deg reads several percent high."""
    g_damaged = 12.26
    damaged = SimpleNamespace(load_factor_factor=lambda n: 1.0 / (
        1.0 + (1.0 / A320.load_factor_factor(n) - 1.0) * g_damaged / G0))
    s = stream(40, lambda t: 215.0, lambda t: 45.0, g0=g_damaged, model=damaged)

    def last(**kw):
        est = CompensatedEstimator(CompensatedParams(), load_factor_factor=A320.load_factor_factor, **kw)
        out = None
        for t, tas, alt, bank, n in s:
            out = est.update(t, tas, alt, bank, load_factor=n).estimate or out
        return out.g0

    assert last(reference_g0=G0) == pytest.approx(g_damaged, rel=2e-3)
    assert last() > g_damaged * 1.05


class ExactWind:
    """A wind source that knows each sample's wind (a shear) to within ``sd_fps``."""

    def __init__(self, t, winds, ground, sd_fps: float = 0.05):
        n = len(t)
        self.params = SimpleNamespace(ground_velocity_sd_fps=0.5)
        self._sm = SmoothedWind(np.asarray(t, float), np.asarray(winds, float), np.asarray(ground, float),
                                np.tile(np.diag([sd_fps**2, sd_fps**2, 0.0]), (n, 1, 1)), np.zeros((n - 1, 3, 3)))

    def smoothed(self, since_s):
        return self._sm


def test_a_shear_is_no_glide_change():
    """Wings level through a wind turning and growing from 270/10 to 320/25 kt in 40 s:
    the wind does work on the air-relative energy (``-v_a . dw / g``), which
    ``h + V^2 / 2g`` reads as a glide change; the energy the drag dissipates, with the
    smoothed wind's air velocity, does not."""
    from core.geo import wind_ne_fps

    s = stream(40, lambda t: 215.0, lambda t: 0.0)
    t = [x[0] for x in s]
    winds = np.array([wind_ne_fps(270.0 + 50.0 * k / 40.0, 10.0 + 15.0 * k / 40.0) for k in range(len(s))])
    ground, air = ground_velocity(s, (0.0, 0.0)), ground_velocity(s, (0.0, 0.0))
    ground[:, :2] += winds
    work = np.concatenate(([0.0], np.cumsum(np.sum(0.5 * (air[1:, :2] + air[:-1, :2]) * np.diff(winds, axis=0),
                                                   axis=1)))) / G_FPS2
    sheared = [(tt, tas, alt - w, bank, n) for (tt, tas, alt, bank, n), w in zip(s, work)]
    assert np.ptp(work) > 20.0  # the shear's work is real: tens of ft

    def last(wind):
        est = CompensatedEstimator(CompensatedParams(max_rel_se=1.0), load_factor_factor=A320.load_factor_factor,
                                   wind=wind)
        out = None
        for tt, tas, alt, bank, n in sheared:
            out = est.update(tt, tas, alt, bank, load_factor=n).estimate or out
        return out.g0

    assert last(ExactWind(t, winds, ground)) == pytest.approx(G0, rel=2e-3)
    assert abs(last(None) / G0 - 1.0) > 0.02  # h + V^2 / 2g: the shear read as a glide change


def test_smoothing_without_a_heading_bias_prior():
    """``heading_bias_sd_deg = 0`` (none assumed): the bias state has no variance, and the
    smoother gives it no gain instead of failing on a singular inverse."""
    from refinement.wind import WindParams

    rng = np.random.default_rng(3)
    wf = WindEstimator(WindParams(heading_bias_sd_deg=0.0))
    for k in range(30):
        hdg = (k * 6.0) % 360.0
        an, ae = 360.0 * math.cos(math.radians(hdg)), 360.0 * math.sin(math.radians(hdg))
        wf.update(float(k), 360.0 / FPS_PER_KT + 1.5 * rng.standard_normal(), hdg,
                  an + WIND_NE_FPS[0] + 0.5 * rng.standard_normal(), ae + WIND_NE_FPS[1] + 0.5 * rng.standard_normal())
    sm = wf.smoothed(0.0)
    assert np.allclose(sm.gains[:, 2, :], 0.0) and np.allclose(sm.gains[:, :, 2], 0.0)
    assert np.allclose(sm.ne_fps, WIND_NE_FPS, atol=2.0)
    assert np.all(np.linalg.eigvalsh(sm.horizontal_cov_fps2()) > -1e-9)


def test_the_standard_error_budget_adds_up_to_the_standard_error():
    """``se_budget``: the sources' squares (a cross term signed) add up to the estimate's
    variance; a turn with the wind 1.5 ft/s uncertain has a wind share."""
    s = stream(40, lambda t: 215.0, lambda t: 45.0)
    wind = FixedWind(s, (10.0, -5.0), (1.5, 0.0), 1.5, shared=True)
    est = CompensatedEstimator(CompensatedParams(min_span_s=14.0, alt_sd_ft=4.0, tas_sd_kt=1.5, max_rel_se=1.0),
                               load_factor_factor=A320.load_factor_factor, wind=wind, reference_g0=G0)
    out = None
    for t, tas, alt, bank, n in s:
        out = est.update(t, tas, alt, bank, load_factor=n).estimate or out
    budget = est.se_budget
    assert {"altitude", "airspeed", "wind, energy", "compensation"} <= set(budget)
    total = sum(math.copysign(v * v, v) for v in budget.values())
    assert math.sqrt(total) * out.g0 == pytest.approx(out.se, rel=1e-6)
    assert budget["wind, energy"] > 0.1 * math.sqrt(total)


def _smoothed_whole_window(wf: WindEstimator, since_s: float) -> SmoothedWind | None:
    """The smoother as it was computed before each sample's link was kept: every gain and
    predicted covariance of the window recomputed per call, batched (the reference)."""
    hist = [h for h in wf._history if h[0] >= since_s]
    if not hist:
        return None
    n = len(hist)
    q2 = wf.params.wind_walk_fps_per_sqrt_s ** 2
    x = np.array([h[1] for h in hist])
    P = np.array([h[2] for h in hist])
    dt = np.diff([h[0] for h in hist])
    predicted = P[:-1] + np.diag([q2, q2, 0.0]) * dt[:, None, None]
    gains = P[:-1] @ np.linalg.pinv(predicted, hermitian=True)
    xs, Ps = x.copy(), P.copy()
    for k in range(n - 2, -1, -1):
        g = gains[k]
        xs[k] = x[k] + g.dot(xs[k + 1] - x[k])
        Ps[k] = P[k] + g.dot(Ps[k + 1] - predicted[k]).dot(g.T)
    return SmoothedWind(np.array([h[0] for h in hist]), xs[:, :2], np.array([h[3] for h in hist]), Ps, gains)


def _horizontal_cov_by_rows(sm: SmoothedWind) -> np.ndarray:
    """SmoothedWind.horizontal_cov_fps2 as it was written, each row block copied out (the reference)."""
    n = len(sm.t_s)
    out = np.empty((2 * n, 2 * n))
    blocks = np.empty((3, 3 * n))
    for i in range(n - 1, -1, -1):
        if i < n - 1:
            blocks[:, 3 * (i + 1):] = sm.gains[i] @ blocks[:, 3 * (i + 1):]
        blocks[:, 3 * i: 3 * i + 3] = sm.cov_fps2[i]
        row = blocks[:2].reshape(2, n, 3)[:, i:, :2].reshape(2, 2 * (n - i))
        out[2 * i: 2 * i + 2, 2 * i:] = row
        out[2 * i:, 2 * i: 2 * i + 2] = row.T
    return out


@pytest.mark.parametrize("bias_sd_deg", [0.5, 0.0])
def test_smoothed_from_kept_links_is_the_whole_window_computation_bit_for_bit(bias_sd_deg):
    """Each sample's smoother link (predicted covariance, gain) is made once, as it is
    measured; the smoothed wind is the one recomputed over the whole window per call, to
    the last bit: uneven steps, a dropout, a sample replaced at the same time, windows
    starting mid-history and the history's rolling out (more than HISTORY_SAMPLES); and
    the covariance between samples is the one copied out row block by row block."""
    from refinement.wind import HISTORY_SAMPLES, WindParams

    rng = np.random.default_rng(7)
    wf = WindEstimator(WindParams(heading_bias_sd_deg=bias_sd_deg))
    t = 0.0
    for k in range(HISTORY_SAMPLES + 40):
        t += float(rng.choice([0.5, 1.0, 1.0, 2.0]))
        hdg = (k * 4.0) % 360.0
        an, ae = 360.0 * math.cos(math.radians(hdg)), 360.0 * math.sin(math.radians(hdg))
        tas = math.nan if k % 37 == 5 else 360.0 / FPS_PER_KT + 1.5 * rng.standard_normal()
        for _ in range(2 if k % 29 == 3 else 1):  # twice at one time: the sample replaced
            wf.update(t, tas, hdg, an + WIND_NE_FPS[0] + 0.5 * rng.standard_normal(),
                      ae + WIND_NE_FPS[1] + 0.5 * rng.standard_normal(), 1.0, 2.0, 5.0, 0.3)
        if k % 13 == 0:
            for since in (0.0, t - 44.0, t - 3.0, t):
                want, got = _smoothed_whole_window(wf, since), wf.smoothed(since)
                for a, b in zip((want.t_s, want.ne_fps, want.gnss_fps, want.cov_fps2, want.gains),
                                (got.t_s, got.ne_fps, got.gnss_fps, got.cov_fps2, got.gains)):
                    assert a.shape == b.shape and np.array_equal(a, b)
                assert np.array_equal(_horizontal_cov_by_rows(want), got.horizontal_cov_fps2())
    assert wf.smoothed(t + 1.0) is None
