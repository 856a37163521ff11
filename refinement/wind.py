"""Wind from the navigation sensors: a filterpy Kalman filter on ground velocity minus air velocity.

The wind is what the ground velocity (GNSS) has that the air velocity has not:
``w = v_ground - v_air``. The air velocity comes from the true airspeed, the true
heading, the attitude and the sideslip (:func:`air_velocity_ne_fps`: pitch and bank
give the angle of attack's share of the direction; no vertical wind, so the
air-relative vertical speed is the GNSS one). The sideslip matters: a final flown
in a 6 deg slip (the c172p's drag device) reads as 6 kt of wind at 60 kt if taken
as zero.

State ``[wind north ft/s, wind east ft/s, heading bias rad]``: the wind a random
walk (``wind_walk_fps_per_sqrt_s``, so it follows a wind changing with altitude),
the heading bias (measured minus true heading, plus any steady sideslip) a
constant with a prior of ``heading_bias_sd_deg``. Linearised in the small bias,
the measurement is exact and linear with a heading-dependent row:

    v_ground - v_air(measured heading) = w + b * (v_air_east, -v_air_north)

so in straight flight a bias is an unresolved crosswind (its prior enters the
uncertainty), and in a turn the changing heading separates the two. The
measurement covariance follows the geometry each sample: GNSS noise on both axes,
airspeed noise along the air velocity, heading and sideslip noise across it.

:meth:`WindEstimator.smoothed` gives the wind at every recent sample smoothed with all
the measurements since (Rauch-Tung-Striebel), with the errors' covariance between
samples: what the compensated g0 estimator takes its airspeeds from.

A sample with any input NaN (a dropout) predicts only. Directions are true,
clockwise from north, and a wind's direction is where it blows FROM.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, fields

import numpy as np
from filterpy.kalman import KalmanFilter

from core.geo import wind_from_deg_kt
from core.units import FPS_PER_KT, KT_PER_FPS, RAD_PER_DEG


@dataclass(frozen=True)
class WindParams:
    """Noise of the inputs (1 sigma) and of the wind's drift; the figures of ``sim.scenario.SensorSettings``."""

    ground_velocity_sd_fps: float = 0.5  # GNSS, per axis
    tas_sd_kt: float = 1.5
    heading_sd_deg: float = 0.3
    sideslip_sd_deg: float = 0.3
    wind_walk_fps_per_sqrt_s: float = 0.3  # wind drift: 0.3 ft/s per sqrt(s) follows 0.1 kt/s with ~1 kt lag
    heading_bias_sd_deg: float = 0.5  # prior of a steady heading/sideslip bias (0: none assumed)
    init_wind_sd_kt: float = 60.0  # prior of each wind component (the prior mean is calm)

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"wind.{f.name} must be a finite number >= 0, got {v!r}")
        if not self.init_wind_sd_kt > 0:
            raise ValueError(f"wind.init_wind_sd_kt must be > 0, got {self.init_wind_sd_kt!r}")
        if not (self.ground_velocity_sd_fps > 0 or self.tas_sd_kt > 0 or self.heading_sd_deg > 0):
            raise ValueError("wind: at least one of ground_velocity_sd_fps, tas_sd_kt, heading_sd_deg must be > 0 "
                             "(the measurement needs a noise)")


@dataclass(frozen=True)
class WindEstimate:
    """The wind at ``t_s``: components (air moving north/east, ft/s), from-direction
    (deg true, where it blows FROM) and speed (kt), with their 1-sigma uncertainties."""

    t_s: float
    north_fps: float
    east_fps: float
    from_deg: float
    speed_kt: float
    speed_sd_kt: float
    from_sd_deg: float  # 180 when the speed is within its uncertainty of calm
    heading_bias_deg: float
    updates: int  # measurements used so far
    #: the wind components' covariance (ft/s squared): north, east variances and their
    #: covariance (None: not known, as in a summary written before they were)
    north_var_fps2: float | None = None
    east_var_fps2: float | None = None
    north_east_cov_fps2: float | None = None

    def largest_sd_fps(self) -> float:
        """1-sigma uncertainty of the wind's component in its worst-known direction (ft/s):
        the square root of the covariance's larger eigenvalue; the speed's uncertainty
        where no covariance is carried."""
        nv, ev, c = self.north_var_fps2, self.east_var_fps2, self.north_east_cov_fps2
        if nv is None or ev is None or c is None:
            return self.speed_sd_kt * FPS_PER_KT
        return math.sqrt(max(0.5 * (nv + ev) + math.hypot(0.5 * (nv - ev), c), 0.0))

    def var_along_fps2(self, north: float, east: float) -> float:
        """Variance of the wind's component along the horizontal direction (north, east)."""
        if self.north_var_fps2 is None or self.east_var_fps2 is None or self.north_east_cov_fps2 is None:
            raise ValueError("this wind estimate carries no covariance")
        norm = math.hypot(north, east)
        if not norm > 0.0:
            raise ValueError(f"direction must be a non-zero horizontal vector, got ({north!r}, {east!r})")
        un, ue = north / norm, east / norm
        return un * un * self.north_var_fps2 + ue * ue * self.east_var_fps2 + 2.0 * un * ue * self.north_east_cov_fps2


def air_velocity_ne_fps(tas_kt: float, heading_deg: float, pitch_deg: float = 0.0, bank_deg: float = 0.0,
                        v_down_fps: float = 0.0, sideslip_deg: float = 0.0) -> tuple[float, float]:
    """Horizontal air velocity (north, east) ft/s from TAS, true heading, attitude, sideslip
    (+ air from the right of the nose) and the air-relative down speed (the GNSS one).

    In body axes the air velocity is ``V (cos a cos b, sin b, sin a cos b)``; the angle of
    attack ``a`` is solved from its down component. Wings level without sideslip this is
    ``V cos(gamma)`` along the heading; banked, the nose points ``a sin(bank)`` into the
    turn from the air velocity. NaN pitch, bank or sideslip count as 0.
    """
    v = tas_kt * FPS_PER_KT
    th, ph, be = (0.0 if math.isnan(x) else x * RAD_PER_DEG for x in (pitch_deg, bank_deg, sideslip_deg))
    ps = heading_deg * RAD_PER_DEG
    cth, sth, cph, sph, cps, sps = math.cos(th), math.sin(th), math.cos(ph), math.sin(ph), math.cos(ps), math.sin(ps)
    cb, sb = math.cos(be), math.sin(be)
    x_b = (cth * cps, cth * sps, -sth)
    y_b = (sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth)
    z_b = (cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth)
    alpha = _alpha_rad(v, cth, sth, cph, sph, cb, sb, v_down_fps)
    cx, cz = math.cos(alpha) * cb, math.sin(alpha) * cb
    north = v * (cx * x_b[0] + sb * y_b[0] + cz * z_b[0])
    east = v * (cx * x_b[1] + sb * y_b[1] + cz * z_b[1])
    return north, east


def _alpha_rad(v_fps, cth, sth, cph, sph, cb, sb, v_down_fps) -> float:
    """The angle of attack that puts the air velocity's down component at ``v_down_fps``:
    ``v (cos b (-sin th cos a + cos th cos ph sin a) + sin b sin ph cos th) = v_down``."""
    a_, b_ = cth * cph, -sth
    rhs = 0.0 if v_fps <= 0.0 else (v_down_fps / v_fps - sb * sph * cth) / cb
    return math.asin(max(-1.0, min(1.0, rhs / math.hypot(a_, b_)))) - math.atan2(b_, a_)


def angle_of_attack_deg(tas_kt: float, pitch_deg: float, bank_deg: float, v_down_fps: float,
                        sideslip_deg: float = 0.0) -> float:
    """Angle of attack (deg) from the attitude, the true airspeed and the air-relative down
    speed (the GNSS one: no vertical wind), as :func:`air_velocity_ne_fps` solves it; NaN
    where an input is missing."""
    if not all(math.isfinite(x) for x in (tas_kt, pitch_deg, bank_deg, v_down_fps)):
        return math.nan
    th, ph = pitch_deg * RAD_PER_DEG, bank_deg * RAD_PER_DEG
    be = 0.0 if not math.isfinite(sideslip_deg) else sideslip_deg * RAD_PER_DEG
    return math.degrees(_alpha_rad(tas_kt * FPS_PER_KT, math.cos(th), math.sin(th), math.cos(ph), math.sin(ph),
                                   math.cos(be), math.sin(be), v_down_fps))


#: Samples the filter keeps for :meth:`WindEstimator.smoothed` (longer than any estimator window).
HISTORY_SAMPLES = 240


@dataclass(frozen=True)
class SmoothedWind:
    """The wind over a stretch of samples, smoothed with every measurement up to now:
    sample times ``t_s`` (n), wind ``ne_fps`` (n, 2: north, east), the GNSS velocity
    ``gnss_fps`` (n, 3: north, east, down), the smoothed state covariance ``cov_fps2``
    (n, 3, 3: wind north, east, heading bias) and the smoother gains ``gains`` (n - 1, 3, 3)
    that link neighbouring samples' errors: a smoothed wind's error drifts slowly, so the
    errors of nearby samples are nearly the same, not independent."""

    t_s: np.ndarray
    ne_fps: np.ndarray
    gnss_fps: np.ndarray
    cov_fps2: np.ndarray
    gains: np.ndarray

    def index(self) -> dict[float, int]:
        return {float(t): i for i, t in enumerate(self.t_s)}

    def air_velocity_fps(self) -> np.ndarray:
        """Air velocity per sample (n, 3: north, east, down; ft/s): the GNSS velocity less
        the wind (no vertical wind)."""
        air = self.gnss_fps.copy()
        air[:, :2] -= self.ne_fps
        return air

    def horizontal_cov_fps2(self) -> np.ndarray:
        """The wind errors' covariance between every two samples, (2n, 2n), sample-major
        (north, east of sample 0, then of sample 1, ...): ``cov(x_i, x_j) = C_i ... C_j-1 P_j``
        for ``i < j``, ``C`` the smoother gains."""
        n = len(self.t_s)
        out = np.empty((2 * n, 2 * n))
        by_sample = out.reshape(n, 2, n, 2)  # a view: [i, a, j, b] is out[2 i + a, 2 j + b]
        blocks = np.empty((3, 3 * n))  # block j: cov(x_i, x_j) for the current i <= j
        per_block = blocks.reshape(3, n, 3)  # a view: [a, j, b] is blocks[a, 3 j + b]
        for i in range(n - 1, -1, -1):
            if i < n - 1:
                blocks[:, 3 * (i + 1):] = self.gains[i] @ blocks[:, 3 * (i + 1):]
            blocks[:, 3 * i: 3 * i + 3] = self.cov_fps2[i]
            row = per_block[:2, i:, :2]  # [a, j - i, b]: cov(x_i[a], x_j[b]), horizontal
            by_sample[i, :, i:, :] = row
            by_sample[i:, :, i, :] = row.transpose(1, 2, 0)
        return out


class WindEstimator:
    """Kalman filter of the wind (see the module docstring); one :meth:`update` per sample."""

    def __init__(self, params: WindParams | None = None) -> None:
        if params is not None and not isinstance(params, WindParams):
            raise ValueError(f"params must be a WindParams, got {params!r}")
        self.params = params or WindParams()
        p = self.params
        kf = KalmanFilter(dim_x=3, dim_z=2)
        kf.x = np.zeros((3, 1))
        w0 = (p.init_wind_sd_kt * FPS_PER_KT) ** 2
        kf.P = np.diag([w0, w0, (p.heading_bias_sd_deg * RAD_PER_DEG) ** 2])
        kf.F = np.eye(3)
        self._kf = kf
        self._t: float | None = None
        self.updates = 0
        self.last: WindEstimate | None = None
        #: every measured sample: t, filtered state, covariance, GNSS velocity (the smoother's
        #: input) and its link to the sample before (:func:`_smoother_link`; None for the first)
        self._history: deque[tuple[float, np.ndarray, np.ndarray, tuple[float, float, float],
                                   tuple[np.ndarray, np.ndarray] | None]] = deque(maxlen=HISTORY_SAMPLES)

    def update(self, t_s: float, tas_kt: float, heading_deg: float, gnss_vn_fps: float, gnss_ve_fps: float,
               gnss_vd_fps: float = 0.0, pitch_deg: float = 0.0, bank_deg: float = 0.0,
               sideslip_deg: float = 0.0) -> WindEstimate:
        """Predict to ``t_s`` and, unless an input is NaN, correct with this sample; the estimate."""
        if not math.isfinite(t_s) or (self._t is not None and t_s < self._t):
            raise ValueError(f"t_s must be finite and not before the previous sample ({self._t}), got {t_s!r}")
        kf, p = self._kf, self.params
        if self._t is not None and t_s > self._t:
            q = p.wind_walk_fps_per_sqrt_s ** 2 * (t_s - self._t)
            kf.predict(Q=np.diag([q, q, 0.0]))
        self._t = t_s
        vd = 0.0 if math.isnan(gnss_vd_fps) else gnss_vd_fps
        inputs = (tas_kt, heading_deg, gnss_vn_fps, gnss_ve_fps)
        if all(math.isfinite(x) for x in inputs):
            an, ae = air_velocity_ne_fps(tas_kt, heading_deg, pitch_deg, bank_deg, vd, sideslip_deg)
            va = math.hypot(an, ae)
            z = np.array([[gnss_vn_fps - an], [gnss_ve_fps - ae]])
            H = np.array([[1.0, 0.0, ae], [0.0, 1.0, -an]])
            along = np.array([an, ae]) / va if va > 0 else np.array([1.0, 0.0])
            across = np.array([-along[1], along[0]])
            R = (p.ground_velocity_sd_fps ** 2 * np.eye(2)
                 + (p.tas_sd_kt * FPS_PER_KT) ** 2 * np.outer(along, along)
                 + va ** 2 * (p.heading_sd_deg ** 2 + p.sideslip_sd_deg ** 2) * RAD_PER_DEG ** 2
                 * np.outer(across, across))
            kf.update(z, R=R, H=H)
            self.updates += 1
            if self._history and self._history[-1][0] == t_s:
                self._history.pop()
            P = kf.P.copy()
            link = None
            if self._history:
                t_prev, _, p_prev = self._history[-1][:3]
                link = _smoother_link(p_prev, t_s - t_prev, p.wind_walk_fps_per_sqrt_s ** 2)
            self._history.append((t_s, kf.x[:, 0].copy(), P, (gnss_vn_fps, gnss_ve_fps, vd), link))
        self.last = self._estimate(t_s)
        return self.last

    def smoothed(self, since_s: float) -> SmoothedWind | None:
        """The wind at every measured sample from ``since_s`` on, smoothed with all the
        measurements up to now (Rauch-Tung-Striebel over the filter's random walk), with
        the errors' covariance between samples; None without a measurement since then.
        Why: the filter's estimate at a sample knows only the past, so in a window's first
        seconds it still carries most of the air data's noise; smoothed, every sample's
        wind uses the whole window."""
        hist = [h for h in self._history if h[0] >= since_s]
        if not hist:
            return None
        n = len(hist)
        # each sample's link to the one before was made once, as it was measured (the
        # filtered covariances do not change after): only the backward pass is per call
        predicted = [h[4][0] for h in hist[1:]]
        gains = [h[4][1] for h in hist[1:]]
        x = [h[1] for h in hist]
        P = [h[2] for h in hist]
        xs, Ps = list(x), list(P)
        for k in range(n - 2, -1, -1):
            g = gains[k]
            xs[k] = x[k] + g.dot(xs[k + 1] - x[k])
            Ps[k] = P[k] + g.dot(Ps[k + 1] - predicted[k]).dot(g.T)
        gains_array = np.array(gains) if gains else np.empty((0, 3, 3))
        return SmoothedWind(np.array([h[0] for h in hist]), np.array(xs)[:, :2], np.array([h[3] for h in hist]),
                            np.array(Ps), gains_array)

    def _estimate(self, t_s: float) -> WindEstimate:
        x, P = self._kf.x[:, 0], self._kf.P
        n, e = float(x[0]), float(x[1])
        from_deg, speed_kt = wind_from_deg_kt(n, e)
        s_fps = math.hypot(n, e)
        if s_fps > 0:
            u = np.array([n, e]) / s_fps
            c = np.array([-u[1], u[0]])
            speed_sd = math.sqrt(max(float(u @ P[:2, :2] @ u), 0.0)) * KT_PER_FPS
            cross_sd_fps = math.sqrt(max(float(c @ P[:2, :2] @ c), 0.0))
            from_sd = 180.0 if cross_sd_fps >= s_fps else math.degrees(math.asin(cross_sd_fps / s_fps))
        else:
            speed_sd = math.sqrt(max(float(np.trace(P[:2, :2])) / 2.0, 0.0)) * KT_PER_FPS
            from_sd = 180.0
        return WindEstimate(t_s, n, e, from_deg, speed_kt, speed_sd, from_sd, math.degrees(float(x[2])), self.updates,
                            float(P[0, 0]), float(P[1, 1]), float(P[0, 1]))


def _smoother_link(p_prev: np.ndarray, dt_s: float, q2: float) -> tuple[np.ndarray, np.ndarray]:
    """The Rauch-Tung-Striebel link from a sample (filtered covariance ``p_prev``) to the
    next, ``dt_s`` later, of a random walk of ``q2`` (ft/s)^2 per s: the predicted covariance
    and the smoother gain. F = I: the prediction is the filtered state; pinv: a state with no
    uncertainty (a heading-bias prior of 0, "none assumed") gets no smoother gain, not a
    singular inverse."""
    predicted = p_prev + np.diag([q2, q2, 0.0]) * dt_s
    return predicted, p_prev @ np.linalg.pinv(predicted, hermitian=True)


#: Navigation airspeed from the wind filter's first measurement on: its covariance says
#: how good the wind is, and the estimator weighs each sample by it.
NAV_AIRSPEED_MIN_UPDATES = 1


def nav_airspeed_kt(sample, wind: WindEstimate, gnss_sd_fps: float) -> tuple[float, float] | None:
    """True airspeed from the navigation system: the GNSS ground velocity less the wind
    estimate (no vertical wind), and its 1-sigma in kt: the GNSS velocity's and the wind
    estimate's along this air velocity (the filter's covariance projected on it); None
    before the wind filter's first measurement or when a value is missing.

    Why: the energy estimator's noise is the airspeed's, ``V dV / g``: 29 ft per sample
    for the air data's 1.5 kt at 215 KCAS, against about 6 ft for 0.5 ft/s of GNSS
    velocity once the wind is known. The wind's uncertainty is what is left of the air
    data's noise; along the air velocity it is the part that enters the airspeed (across
    it, to first order, none). Before, the airspeed waited for 20 measurements and carried
    the wind speed's 1-sigma whatever the direction flown: the first 19 samples of every
    window kept the air data's 29 ft and the first estimate came 3-9 s later."""
    vn, ve, vd = sample.gnss_vn_fps, sample.gnss_ve_fps, sample.gnss_vd_fps
    if wind.updates < NAV_AIRSPEED_MIN_UPDATES or not (math.isfinite(vn) and math.isfinite(ve)):
        return None
    vd = vd if math.isfinite(vd) else 0.0
    an, ae = vn - wind.north_fps, ve - wind.east_fps
    v_fps = math.sqrt(an * an + ae * ae + vd * vd)
    if wind.north_var_fps2 is not None and math.hypot(an, ae) > 0.0:
        wind_var = max(wind.var_along_fps2(an, ae), 0.0)
    else:  # an estimate without its covariance (read back from an older summary)
        wind_var = (wind.speed_sd_kt * FPS_PER_KT) ** 2
    return v_fps * KT_PER_FPS, math.sqrt(gnss_sd_fps * gnss_sd_fps + wind_var) * KT_PER_FPS
