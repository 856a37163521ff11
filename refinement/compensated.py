"""Energy- and load-factor-compensated glide-ratio estimator (the default).

The paper's estimator (``refinement.estimator``, ``method = "paper"``) reads
altitude alone, so a speed change, a pull-up or a turn is read as a better or
worse glide and every such sample has to be gated away. This one measures what
``g0`` means in the aircraft model (``aircraft.energy``): air distance per energy
height lost, wings level, at best glide.

Per sample interval ``i`` (raw sensor values: the Kalman filter's manoeuvre lag
biased estimates by -19 to +28 % on noise-free 1549 flights, against -9 to 0 %
without it):

- air distance ``D_i``: true airspeed integrated (trapezoid), so wind does not enter;
- energy lost ``dE_i``: the drop of ``A_p + V_tas^2 / 2g``, or of the energy height
  the caller gives (``energy_ft``: the loop's ``refinement.air_energy``, immune to wind
  shear, which works on ``V_tas^2 / 2g``);
- its factor ``f_i``: the aircraft's glide ratio at the sample's lift coefficient over the
  level one at best glide (:func:`polar_factor`). Drag is a function of the lift
  coefficient, ``D / W = n / E(C_L)``, ``C_L = n W / (q S)``: the normal load factor ``n``
  at dynamic pressure ``q`` flies the lift coefficient of ``n q_bg / q`` at the best-glide
  ``q_bg``, so the model's measured curve at best glide (``GlideModel.load_factor_factor``:
  ``1 / n`` times the measured turn penalty, its parabolic continuation below 1 g; without
  a model, the paper's cos), read at that argument and times ``q_bg / q``, covers turns,
  pull-ups, push-overs and speed changes in one formula (``q / q_bg = (CAS / best-glide
  CAS)^2``, given ``cas_kt`` and ``best_glide_kcas``). The load factor is the lift's
  (:func:`lift_load_factor`): the accelerometer's body-axis ``N_z`` less the drag's share
  ``D sin a``, over ``cos a``, the angle of attack ``a`` from the attitude and the down
  speed (``refinement.wind.angle_of_attack_deg``; given ``pitch_deg`` and ``v_down_fps``).
  Why: on noise-free JSBSim flights (1549 t+0..t+40, the damaged A320G, the c172p, three
  steady winds; every window of the first 120 s) the bank-free factor of ``N_z`` alone
  left windows -0.8 to +2.3 % off (the speed band's 200-230 KCAS moves the A320G's level
  ratio by 2 %, and ``N_z`` reads a 2 g turn's lift 1 % low at its 12.8 deg angle of
  attack); this one -0.6 to +0.6 %. The A320G's drag is the parabolic polar
  ``CD = 0.0215 + 0.039 C_L^2`` (its JSBSim file), whose measured curve this is; the
  per-second drag of those flights matched it to a median 1.000. Given ``reference_g0``
  (the clean aircraft's, on which the curve was measured), the extra drag of a damaged
  aircraft is parasite: ``1 / f = r / f_c + (1 - r) q / q_bg``, ``r = g0 / reference_g0``
  (JSBSim, A320G with extra CD 0.016: the turn's drag increase is 0.72 of the clean one
  at 30, 45 and 55 deg, g0 12.29 / 17.23 = 0.71); the fit iterates once on its own
  ``g0``. Times the sideslip's factor (:func:`slip_factor`, the profile's measured
  ``slip_penalty``: the c172p loses 6.6 % at 2 deg, 9.6 % at 3; its roll-outs leave
  1-3.5 deg for seconds).

In the model the energy lost over an interval is its air distance over ``g0 f_i``
(times the configuration's ``delta``): the energy height falls along the
level-equivalent distance ``u = sum D_i / f_i``. The estimate is the generalised
least-squares fit of the measured energy heights against ``u`` over the window (all
samples since the last restart, up to ``span_s`` seconds), slope ``-1 / g0``, with the
energy's own noise covariance: the altitude's and the airspeed's through ``V dV / g``,
the airspeed's 1-sigma per sample (``tas_sd_kt``: the air data's 1.5 kt by default, or
what the caller passes). Why the energy and not the corrected energy ``sum f_i dE_i``
against the air distance (the fit before): the measurement errors are the energy's, and
a turn's factor scales them too (``f`` = 0.35 in a 2.1 g turn) where the noise model
charged them unscaled, so a steep turn's wind error counted three times its size
(1549 t+4, 20 s into a 56 deg turn: the wind's share of the standard error 4.8 %,
2.8 % in energy).

The compensation is itself uncertain: ``1 / f - 1``, the extra drag of a load factor or a
speed off best glide, is charged a relative 1-sigma common to the window,
``turn_comp_rel_sd`` where it is positive (turns, pull-ups) and ``pushover_comp_rel_sd``
where negative (push-overs, speeds above best glide), each a shared error of the energy
along ``sum D_i (1 / f_i - 1) / g0``. The figures are the measured residual: on the
noise-free windows above, the window's error over its compensated share of the distance
was at most 4.2 % (99th percentile 3.8 %, median 0.5 %; 728 windows with more than 5 %
compensated), and over its push-over share at most 11 % (median 1.5 %, 136 windows with
more than 3 %, the turn's share in them counted as the push-over's): 2 % and 5 %. (With
the load factor alone they had to be 5 and 15 %.) The readings the factor is made of are
noisy too: the CAS (``cas_sd_kt``) and the load factor (``load_factor_sd_g``) move each
point's factor and so the distance after it, charged as such.

With a wind estimator attached (:meth:`CompensatedEstimator.attach_wind`, the loop's),
each window's air velocity is the GNSS velocity less the wind **smoothed over the
window** (``WindEstimator.smoothed``), and the energy is the one the drag dissipates,
``h + V0^2 / 2g + sum v_a . dv_g / g`` (``refinement.air_energy``'s identity: a shear's
work on the air-relative energy does not enter): white GNSS noise plus a wind error
that drifts slowly and is shared between samples, entering as ``-sum dw . dv_g / g``,
its covariance between every two samples in the fit. Why: in a turn the kinetic energy in the air depends on the wind (a 1 ft/s
wind error swings it by ``2 V dw / g`` = 23 ft over 180 deg at 215 KCAS); treated as
independent per sample (the filter's estimate at each sample) that error let 6 of 18
noisy 1549 flights (t+4, t+12, t+40 x 6 seeds) accept estimates up to 5.5 % off (5 of
18, up to 6.8 %, when the airspeed waited for 20 wind measurements); smoothed, with the
shared error, 1 of 18 (3.7 %). The same error moves the airspeed, ``-v_a . dw / |v_a|``,
and so the air distance: in a straight glide at constant speed it cancels in the energy
(``dv_g`` = 0) but not there (1.5 ft/s along 363 ft/s: 0.4 % of ``g0``), and it is in
the shared covariance too.

What the wind costs, measured (``CompensatedEstimator.se_budget``; ``python -m
sim.bench_estimator --budget`` prints it). 1549 from t+0 to t+20 turns at 40-51 deg for its
first 30 s, and the first estimate waits 47-59 s (t+0 48, t+4 47, t+8 49, t+12 52, t+16 53,
t+20 59; then t+24 33, t+28 47, t+32 35, t+36 27, t+40 22). The speed band does not hold it
back: t+16 to t+28 start at 185 KCAS and their windows 7 s later, but with the band widened
to 35 kt their first estimates come within 1 s of the same times. 25 s after the start of
t+4 (t+12) the standard error is 3.7 % (3.7 %) against the gate's 1.5 %: the wind through
the energy 3.5 (3.4), the GNSS velocity's white noise 0.8 (0.9), the altitude's 0.6 (0.6),
the compensation 0.8 (1.0), the factor readings 0.2 (0.2), the wind through the air distance
0.2 and its cross term -0.4 (+0.3). A perfectly known wind would leave 1.3-1.5 %: at 25 s
the gate has no room for the wind. With perfect sensors (the wind filter's noise figures and
allowances kept) 3.1 %, the wind 2.9: the allowances, not the noise drawn. They are the wind
filter's prior of a steady heading/sideslip bias (``WindParams.heading_bias_sd_deg`` 0.5
deg: a bias ``b`` turns the air velocity by ``b``, and in a turn the drag work ``v_a .
dv_g`` picks up ``b V a_c``, a share ``b tan(phi) g0 f`` of the drag, 4 % per 0.2 deg at 45
deg, constant in a steady turn and so collinear with the distance flown) and its random walk
(0.3 ft/s per sqrt(s): 1.5 ft/s in 25 s). Replayed on ten noisy t+4 flights (seeds 1-9 and
1549), the errors 25 s after the start: RMS 2.3 %, largest 3.6 %, standard error about 3.2 %
(first estimate 42-47 s, all accepted within 2.3 %); without the bias prior the same RMS 2.3
% with a standard error of 1.8 %, the first estimate at 33-40 s and one accepted 3.5 % off;
with a near-constant wind (walk 0.03) and no bias prior RMS 1.7 %, largest 3.2 %, standard
error 1.7 %, first at 28-34 s and one accepted 3.2 % off. So the air data's noise (1.5 kt,
heading and sideslip 0.3 deg) leaves the wind of a 45 deg turn too uncertain for 3 % in 25 s
under any of these wind models, and the allowance is what keeps the accepted estimates
within 3 %. (A navigation system already converged at the failure, wind 1 kt and bias 0.1
deg: 2.4 % at 25 s, the random walk's share.) The walk is what a shear needs: the layered
wind (270/10 to 320/25 at the surface) replayed with it cut to 0.03 accepts an estimate 4.0
% off (0.1: 2.7 %; as flown -0.5 to +1.3 %). Nor is a smoother wind model the lever: with
the wind's rate a state (an integrated random walk, which follows a shear with a rate
instead of a wandering wind; a prototype, not kept, replayed on the same ten flights, rate
prior 0.05-0.1 ft/s^2 and its walk 0.005-0.01 ft/s^2 per sqrt(s)) the first estimate comes
at 41-48 s: the rate's uncertainty costs what the walk did. The simulator's sensors have no
bias, so here the accepted estimates are closer to the truth than their standard errors say;
an estimator that dropped the allowance for that reason would accept estimates 3.5 % off on
the same flights, and with a heading reference biased by 0.5 deg (the same flights replayed,
the wind filter's heading offset) 12 % off (errors at 25 s RMS 13 % against a standard error
of 2.0 %), where with the allowance the first estimate still comes at 42-47 s and all
accepted are within 2.5 %. The gate itself, replayed: at 2 % the first estimate comes at
38-43 s with one accepted 3.3 % off, at 3 % at 25-30 s with one 4.2 % off (and 5 of 13
flights, t+0, t+12 and t+20 with them, accepting one outside 3 %): the 25 s target and the 3
% one cannot both be met on these data. ``python -m sim.bench_estimator --replay 9`` prints
these replays.

The pitot energy ``h + V^2 / 2g`` as a second measurement does not help: it has no heading
in it, but its noise is the air data's 1.5 kt per sample (29 ft; alone 3.1 % at t+4 and 4.0
% at t+12 25 s after the start, the same airspeed noise driving both fits' errors: -3.6 and
-3.3 % at t+4), and with its true covariance it adds nothing: given the GNSS velocity the
pitot airspeed is a measurement of the wind only, which the smoothed wind's posterior (the
filter takes the same airspeed) already holds, so this fit with the smoothed wind's full
covariance is the joint fit with the wind marginalised. Taken as independent (which
overstates the gain) the two would give 2.3 % at t+4 25 s, still above the gate.

Its standard error comes from the fit's residuals, never below what the noise model
gives. An estimate is offered once the window is ``eta + omega`` seconds long (the
paper's first estimate comes then too) and **accepted** when its relative standard
error is at most ``max_rel_se``.

Restarts (the window is emptied): a configuration change (``delta``), a gap of more
than ``max_gap_s`` (dropouts shorter than that are bridged: the distance over them
is the trapezoid of the two speeds), ``reset()``.
"""
from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aircraft.model import load_factor_factor as aircraft_load_factor_factor
from core.units import FPS_PER_KT, G_FPS2, KT_PER_FPS
from refinement.air_energy import drag_work_ft
from refinement.estimator import COMPENSATED, Estimate, Sample, Status
from refinement.wind import angle_of_attack_deg


def slip_factor(sideslip_deg: float, slip_penalty: tuple[tuple[float, float], ...] = ()) -> float:
    """Glide ratio at this sideslip over the coordinated one: ``1 + p``, ``p`` the profile's
    measured points ``(|sideslip| deg, fraction)`` interpolated linearly in ``|sideslip|``
    through ``p(0) = 0``, held beyond the last (1 without points)."""
    pts = [(0.0, 0.0)] + [(float(b), float(p)) for b, p in slip_penalty]
    if any(not (b1 > b0) for (b0, _), (b1, _) in zip(pts, pts[1:])) or any(not -0.9 < p <= 0.0 for _, p in pts):
        raise ValueError(f"slip_penalty must be (sideslip_deg, fraction) points, sideslips increasing from > 0, "
                         f"fractions in (-0.9, 0]; got {slip_penalty!r}")
    b = abs(float(sideslip_deg))
    if len(pts) == 1:
        return 1.0
    if b >= pts[-1][0]:
        return 1.0 + pts[-1][1]
    i = next(k for k in range(1, len(pts)) if b <= pts[k][0])
    (b0, p0), (b1, p1) = pts[i - 1], pts[i]
    return 1.0 + p0 + (p1 - p0) * (b - b0) / (b1 - b0)


def polar_factor(load_factor_factor: Callable[[float], float], load_factor: float, q_ratio: float = 1.0) -> float:
    """Glide ratio at normal load factor ``n`` and dynamic pressure ``q`` over the level one at
    the best-glide ``q_bg`` (``q_ratio = q / q_bg``), from the aircraft's level-speed curve
    ``load_factor_factor`` (its ratio at ``n`` and ``q_bg``, ``D(1, q_bg) / D(n, q_bg)``).

    Drag is a function of the lift coefficient: ``D / W = n / E(C_L)``, ``C_L = n W / (q S)``,
    so a load factor ``n`` at ``q`` flies the lift coefficient of ``c = n / q_ratio`` at
    ``q_bg``, and ``D(n, q) / D(1, q_bg) = q_ratio D(c, q_bg) / D(1, q_bg)``. One formula for
    turns, pull-ups, push-overs and speed changes (the parabolic polar ``D / W = a q + b n^2 / q``
    is the special case whose ``load_factor_factor`` is ``1 / (1 + s (n^2 - 1))``); the weight
    is the reference's (the curve's ``C_L`` at 1 g)."""
    if not (math.isfinite(q_ratio) and q_ratio > 0.0):
        raise ValueError(f"q_ratio must be a finite number > 0, got {q_ratio!r}")
    c = min(max(load_factor / q_ratio, 0.0), 5.0)
    return load_factor_factor(c) / q_ratio


def lift_load_factor(normal_load_factor: float, alpha_deg: float, drag_over_weight: float) -> float:
    """Lift over weight from the body-axis normal load factor (the accelerometer's ``N_z``):
    ``N_z = (L cos a + D sin a) / W`` (no thrust), so ``L / W = (N_z - (D / W) sin a) / cos a``.
    Why: the aircraft's drag curve is indexed by lift, and ``N_z`` reads it low where the angle
    of attack is large (the A320G in a 2 g turn at 215 KCAS flies 12.8 deg: ``N_z`` 1.98 for
    2.00, the induced drag 2 % low; uncorrected, noise-free 1549 windows came out 0.5-0.8 %
    low, corrected within 0.4 %)."""
    a = math.radians(alpha_deg)
    return max((normal_load_factor - drag_over_weight * math.sin(a)) / math.cos(a), 0.0)


def _scaled_factor(factor, q_ratio, r):
    """The clean aircraft's :func:`polar_factor` ``factor`` carried to one whose glide ratio at
    best glide is ``r`` times the clean one (``r = g0 / g0_ref``), the extra drag parasite:
    ``1 / f = r / f_c + (1 - r) x``, ``x = q_ratio``: the induced drag is the clean aircraft's,
    the extra parasite drag grows with ``q``."""
    return 1.0 / (r / factor + (1.0 - r) * q_ratio)


def _cumulative(rate, dt) -> np.ndarray:
    """Trapezoid integral of ``rate`` from the first sample to each (0 at the first)."""
    return np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt)))


def _trapezoid_weights(dt) -> np.ndarray:
    """(n, n): the trapezoid's weight of sample k in the integral to sample i (:func:`_cumulative`),
    each row the last one plus the new interval's two half-weights (summed down the rows)."""
    n = len(dt) + 1
    inc = np.zeros((n, n))
    i = np.arange(1, n)
    half = 0.5 * np.asarray(dt, dtype=float)
    inc[i, i - 1] = half
    inc[i, i] = half
    return np.cumsum(inc, axis=0)


def _cumulative_jacobian(rate_jac, dt, weights=None) -> np.ndarray:
    """``d / d x_k`` of :func:`_cumulative` of a rate whose sample ``k`` moves by
    ``rate_jac[k] . dx_k`` (``rate_jac`` (n, m)): (n, n m), sample-major like the wind's
    covariance. ``weights``: :func:`_trapezoid_weights` of ``dt`` when already computed."""
    n, m = rate_jac.shape
    w = _trapezoid_weights(dt) if weights is None else weights
    return (w[:, :, None] * rate_jac[None, :, :]).reshape(n, n * m)


@dataclass(frozen=True)
class CompensatedParams:
    """``min_span_s``: window length before the first estimate (the paper's eta + omega);
    ``span_s``: longest window; ``max_rel_se``: largest relative standard error accepted;
    ``max_gap_s``: longest dropout bridged; ``alt_sd_ft``, ``tas_sd_kt``: the sensor noise
    model (1 sigma), the standard error's floor; ``sideslip_sd_deg``: the sideslip's noise;
    ``turn_comp_rel_sd``, ``pushover_comp_rel_sd``: the load-factor compensation's relative
    1-sigma, above and below 1 g (see the module docstring)."""

    min_span_s: float = 14.0
    span_s: float = 60.0
    max_rel_se: float = 0.015
    max_gap_s: float = 3.0
    alt_sd_ft: float = 0.0
    tas_sd_kt: float = 0.0
    sideslip_sd_deg: float = 0.0
    cas_sd_kt: float = 0.0
    load_factor_sd_g: float = 0.0
    turn_comp_rel_sd: float = 0.02
    pushover_comp_rel_sd: float = 0.05

    def __post_init__(self) -> None:
        for name in ("min_span_s", "span_s", "max_rel_se", "max_gap_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if self.span_s < self.min_span_s:
            raise ValueError(f"span_s ({self.span_s}) must be at least min_span_s ({self.min_span_s})")
        for name in ("alt_sd_ft", "tas_sd_kt", "sideslip_sd_deg", "cas_sd_kt", "load_factor_sd_g", "turn_comp_rel_sd",
                     "pushover_comp_rel_sd"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0.0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")


class CompensatedEstimator:
    """Streaming estimator of ``g0``; see the module docstring. Same ``update`` as
    :class:`refinement.estimator.GlideRatioEstimator` (``load_factor`` in g)."""

    def __init__(self, params: CompensatedParams | None = None,
                 load_factor_factor: Callable[[float], float] | None = None, *,
                 reference_g0: float | None = None, wind=None,
                 slip_penalty: tuple[tuple[float, float], ...] = (),
                 best_glide_kcas: float | None = None) -> None:
        self.params = params if params is not None else CompensatedParams()
        if not isinstance(self.params, CompensatedParams):
            raise ValueError(f"params must be a CompensatedParams, got {params!r}")
        if reference_g0 is not None and not (isinstance(reference_g0, (int, float)) and math.isfinite(reference_g0)
                                             and reference_g0 > 0.0):
            raise ValueError(f"reference_g0 must be None or a finite number > 0, got {reference_g0!r}")
        if best_glide_kcas is not None and not (isinstance(best_glide_kcas, (int, float))
                                                and math.isfinite(best_glide_kcas) and best_glide_kcas > 0.0):
            raise ValueError(f"best_glide_kcas must be None or a finite number > 0, got {best_glide_kcas!r}")
        self._n_factor = load_factor_factor or aircraft_load_factor_factor
        self._best_glide_kcas = None if best_glide_kcas is None else float(best_glide_kcas)
        self._reference_g0 = None if reference_g0 is None else float(reference_g0)
        slip_factor(0.0, slip_penalty)  # checks the points
        self._slip_penalty = tuple(slip_penalty)
        self._wind = None
        if wind is not None:
            self.attach_wind(wind)
        self._latest_estimate: Estimate | None = None
        self._latest_g_hat: float | None = None
        self._last_t_s: float | None = None
        self._budget: dict[str, float] = {}
        self._restart()

    def _restart(self) -> None:
        self._points: deque[tuple[float, ...]] = deque()  # t, tas, alt, clean factor, |bank|, tas sd, energy or NaN, slip factor,
        # q / q_bg, the factor's noise: d(1/f), d(q/q_bg) per CAS sd, d(1/f) per load-factor sd
        self._delta: float | None = None

    def reset(self) -> None:
        """Forget the window (the last estimate is kept)."""
        self._restart()

    def attach_wind(self, wind) -> None:
        """Take each window's airspeeds from ``wind`` (a :class:`refinement.wind.WindEstimator`
        fed the same samples): GNSS velocity less the wind smoothed over the window, each
        with its uncertainty, in place of the airspeeds given to :meth:`update`."""
        if not (callable(getattr(wind, "smoothed", None)) and hasattr(wind, "params")):
            raise ValueError(f"wind must be a refinement.wind.WindEstimator, got {wind!r}")
        self._wind = wind

    @property
    def latest_estimate(self) -> Estimate | None:
        return self._latest_estimate

    @property
    def latest_g_hat(self) -> float | None:
        return self._latest_g_hat

    @property
    def se_budget(self) -> dict[str, float]:
        """The last fit's relative standard error by source (1-sigma, fractions of ``g0``;
        their squares add up to the total's, a cross term signed): the altitude's and the
        airspeed's white noise, the wind estimate's error through the energy and the air
        distance, the load-factor compensation's. Empty before a fit."""
        return dict(self._budget)

    def update(self, t_s: float, tas_kt: float, pressure_alt_ft: float, bank_deg: float,
               delta: float = 1.0, load_factor: float | None = None, tas_sd_kt: float | None = None,
               energy_ft: float | None = None, sideslip_deg: float | None = None,
               cas_kt: float | None = None, pitch_deg: float | None = None,
               v_down_fps: float | None = None) -> Sample:
        """Feed one sample; NaN in airspeed or altitude is a dropout (bridged when short).
        ``tas_sd_kt``: this airspeed's 1-sigma when it is not the air data's (``params``);
        ``energy_ft``: the sample's energy height when measured otherwise than
        ``pressure_alt_ft + V_tas^2 / 2g`` (``refinement.air_energy``; None: that);
        ``cas_kt``: the dynamic pressure's reading (with ``best_glide_kcas``; None: best glide
        assumed); ``pitch_deg`` and ``v_down_fps`` (GNSS): the angle of attack that turns the
        normal load factor into lift (None: ``load_factor`` taken as lift)."""
        t_s = float(t_s)
        if not math.isfinite(t_s) or (self._last_t_s is not None and t_s <= self._last_t_s):
            raise ValueError(f"t_s must be finite and later than the previous sample ({self._last_t_s}), got {t_s!r}")
        if not (math.isfinite(delta) and delta > 0.0):
            raise ValueError(f"delta must be a finite number > 0, got {delta!r}")
        self._last_t_s = t_s
        tas_kt, alt_ft, bank_deg = float(tas_kt), float(pressure_alt_ft), float(bank_deg)
        if math.isnan(tas_kt) or math.isnan(alt_ft) or math.isnan(bank_deg):
            return Sample(t_s, None, None, Status.DROPOUT)
        if not (math.isfinite(tas_kt) and tas_kt >= 0.0):
            raise ValueError(f"tas_kt must be finite and >= 0 (or NaN), got {tas_kt!r}")
        if not math.isfinite(alt_ft):
            raise ValueError(f"pressure_alt_ft must be finite (or NaN), got {alt_ft!r}")
        if not abs(bank_deg) < 90.0:
            raise ValueError(f"bank_deg must be in (-90, 90) (or NaN), got {bank_deg!r}")
        cas = float(cas_kt) if cas_kt is not None and math.isfinite(cas_kt) and cas_kt > 0.0 else math.nan
        q_on = self._best_glide_kcas is not None and math.isfinite(cas)
        if load_factor is not None and math.isfinite(load_factor):
            nz = float(load_factor)
            alpha_deg = math.nan if pitch_deg is None or v_down_fps is None else \
                angle_of_attack_deg(tas_kt, pitch_deg, bank_deg, v_down_fps,
                                    0.0 if sideslip_deg is None else sideslip_deg)
        else:
            nz, alpha_deg = 1.0 / math.cos(math.radians(bank_deg)), math.nan
        g_level = self._latest_g_hat or self._reference_g0

        def inv_factor(cas_kt_: float, nz_: float) -> tuple[float, float]:
            """``1 / f`` (the clean drag over the level one) and ``q / q_bg`` at these readings."""
            x = (cas_kt_ / self._best_glide_kcas) ** 2 if q_on else 1.0
            n = nz_
            if math.isfinite(alpha_deg):
                drag = 0.0 if g_level is None else 1.0 / (g_level * polar_factor(self._n_factor, nz_, x))
                n = lift_load_factor(nz_, alpha_deg, drag)
            return 1.0 / polar_factor(self._n_factor, n, x), x

        inv_f, q_ratio = inv_factor(cas, nz)
        factor = 1.0 / inv_f
        # the readings' noise through the factor (1-sigma changes of 1 / f and of q / q_bg)
        d_cas = d_q = d_nz = 0.0
        p_ = self.params
        if q_on and p_.cas_sd_kt > 0.0:
            up, x_up = inv_factor(cas + p_.cas_sd_kt, nz)
            d_cas, d_q = up - inv_f, x_up - q_ratio
        if p_.load_factor_sd_g > 0.0 and load_factor is not None and math.isfinite(load_factor):
            d_nz = inv_factor(cas, nz + p_.load_factor_sd_g)[0] - inv_f
        status: Status | None = None
        if self._delta is not None and delta != self._delta:
            self._restart()
            status = Status.CONFIG
        elif self._points and t_s - self._points[-1][0] > self.params.max_gap_s:
            self._restart()
            status = Status.GAP
        self._delta = delta
        sd = self.params.tas_sd_kt if tas_sd_kt is None or not math.isfinite(tas_sd_kt) else float(tas_sd_kt)
        energy = math.nan if energy_ft is None or not math.isfinite(energy_ft) else float(energy_ft)
        beta = 0.0 if sideslip_deg is None or not math.isfinite(sideslip_deg) else float(sideslip_deg)
        # the penalty is V-shaped in |sideslip|: noise alone would read as sideslip (0.3 deg sd:
        # 0.24 deg on average, 0.8 % of the c172p's glide); sqrt(b^2 - sd^2) takes most of it out
        beta = math.sqrt(max(beta * beta - self.params.sideslip_sd_deg ** 2, 0.0))
        self._points.append((t_s, tas_kt, alt_ft, factor, abs(bank_deg), sd, energy,
                             slip_factor(beta, self._slip_penalty), q_ratio, d_cas, d_q, d_nz))
        while t_s - self._points[0][0] > self.params.span_s + 1e-9:
            self._points.popleft()
        if status is not None:
            return Sample(t_s, None, None, status)
        return self._fit(t_s, delta)

    def _fit(self, t_s: float, delta: float) -> Sample:
        p = self.params
        pts = np.array(self._points)
        n = len(pts)
        if n < 4 or t_s - pts[0, 0] < p.min_span_s - 1e-9:
            return Sample(t_s, None, None, Status.WARMUP)
        factor = pts[:, 3]
        v_fps, energy, sd_ft, wind = self._air_energy(pts)
        dt = np.diff(pts[:, 0])
        weights = _trapezoid_weights(dt)  # the air distance's Jacobians share them
        # generalised least squares: each point's energy noise (1 ft where the model has none)
        # and, with a smoothed wind, its slowly drifting error shared between samples
        sd_ft = np.maximum(sd_ft, 1.0)
        comp_sd = (p.turn_comp_rel_sd, p.pushover_comp_rel_sd)
        g_ref = self._reference_g0
        g_now = self._latest_g_hat if self._latest_g_hat is not None else g_ref
        # the induced share follows the g0 found, and so do the charges that scale with it
        needs_g = any(comp_sd) or wind is not None
        passes = 1 + (g_ref is not None or needs_g) + (g_now is None and needs_g)
        # the parts that do not follow g0, made once for every pass
        fixed = {"altitude": np.diag(np.minimum(np.full(n, p.alt_sd_ft ** 2), sd_ft ** 2)),
                 "airspeed": np.diag(sd_ft ** 2 - np.minimum(p.alt_sd_ft ** 2, sd_ft ** 2))}
        if wind is not None:
            # the wind error enters the energy and, through the airspeed, the distance u:
            # the residual E - c + u / g0 moves by dE + du / g0
            jac, wind_cov, wind_along = wind
            jac_wind = jac @ wind_cov
            fixed["wind, energy"] = jac_wind @ jac.T
        for _ in range(passes):
            f = factor if g_ref is None else _scaled_factor(factor, pts[:, 8], g_now / g_ref)
            f = f * pts[:, 7]  # the sideslip's drag
            u = _cumulative(v_fps / f / delta, dt)  # level-equivalent air distance
            parts = dict(fixed)
            if wind is not None and g_now is not None:
                jac_u = _cumulative_jacobian(wind_along / (f * delta)[:, None], dt, weights) / g_now
                parts["wind, air distance"] = jac_u @ wind_cov @ jac_u.T
                cross = jac_wind @ jac_u.T
                parts["wind, cross"] = cross + cross.T
            if g_now is not None and (pts[:, 9:12] != 0.0).any():
                # the airspeed's and the load factor's noise move each point's factor, and so
                # the level-equivalent distance after it: du / g0 in the residual
                r = 1.0 if g_ref is None else g_now / g_ref
                jac_f = [_cumulative_jacobian((v_fps * d / (pts[:, 7] * delta))[:, None], dt, weights) / g_now
                         for d in (r * pts[:, 9] + (1.0 - r) * pts[:, 10], r * pts[:, 11])]
                parts["factor readings"] = sum(j @ j.T for j in jac_f)
            if g_now is not None:
                extra = v_fps * (1.0 / f - 1.0) / delta
                comp = np.zeros((n, n))
                for sd_c, part in zip(comp_sd, (np.maximum(extra, 0.0), np.minimum(extra, 0.0))):
                    if sd_c > 0.0 and part.any():
                        along = _cumulative(part, dt) * (sd_c / g_now)
                        comp = comp + np.outer(along, along)
                parts["compensation"] = comp
            cov = sum(parts.values())
            try:
                chol = np.linalg.cholesky(cov)
            except np.linalg.LinAlgError:
                return Sample(t_s, None, None, Status.UNDEFINED)
            design = np.linalg.solve(chol, np.column_stack((np.ones(n), -u)))  # whitened
            y = np.linalg.solve(chol, energy)
            coef, _, rank, _ = np.linalg.lstsq(design, y, rcond=None)
            if rank < 2:
                return Sample(t_s, None, None, Status.UNDEFINED)
            slope = float(coef[1])  # energy lost per level-equivalent air distance: 1 / g0
            if slope <= 0.0:
                return Sample(t_s, None, None, Status.CLIMB)
            g_now = 1.0 / slope
        res = y - design @ coef
        # the residuals' spread relative to the noise model, never below it (chi^2 per degree >= 1)
        chi2 = float(res @ res) / (n - 2)
        scale = max(chi2, 1.0) if (sd_ft > 1.0).any() else chi2
        sd = math.sqrt(scale) * float(np.sqrt(np.mean(sd_ft**2)))
        g0 = 1.0 / slope
        info = np.linalg.inv(design.T @ design)
        se = math.sqrt(scale * float(info[1, 1])) / slope**2
        # the slope is a linear function of the energies: w . E; each part's share w C_k w
        w = np.linalg.solve(chol.T, design @ info[1])
        self._budget = {k: math.copysign(math.sqrt(abs(v)), v) for k, v in
                        ((k, scale * float(w @ c @ w) / slope ** 4 / g0 ** 2) for k, c in parts.items())}
        self._latest_g_hat = g0
        if se > p.max_rel_se * g0:
            return Sample(t_s, g0, None, Status.NOISY)
        est = Estimate(t_s, g0, g0, sd, float(pts[:, 4].mean()), delta, se, COMPENSATED)
        self._latest_estimate = est
        return Sample(t_s, g0, est, Status.STABLE)

    def _air_energy(self, pts):
        """The window's airspeeds (ft/s, for the air distance), energy heights (ft), their
        white noise (ft) and, with a smoothed wind, how its error enters (or None): the
        energies' Jacobian in the wind (n, 2n; ft per ft/s), the wind errors' covariance
        (2n, 2n) and each airspeed's derivative in its sample's wind (n, 2).

        With a wind attached and smoothed over every point: the energy the drag dissipates,
        ``h + V0^2 / 2g + sum v_a . dv_g / g`` (``refinement.air_energy``; immune to shear),
        with the air velocity ``v_a`` the GNSS velocity less the smoothed wind: GNSS noise
        white, the wind error ``dw`` entering as ``-sum dw . dv_g / g``, shared. Otherwise
        the caller's energy heights (all points) or ``h + V_tas^2 / 2g``, noise white."""
        tas_fps, alt = pts[:, 1] * FPS_PER_KT, pts[:, 2]
        smoothed = None if self._wind is None else self._wind.smoothed(float(pts[0, 0]))
        rows = None
        if smoothed is not None:
            index = smoothed.index()
            rows = [index.get(float(t)) for t in pts[:, 0]]
            if any(i is None for i in rows) or not np.isfinite(smoothed.gnss_fps[rows]).all():
                rows = None
        if rows is None:
            energy = alt + tas_fps * tas_fps / (2.0 * G_FPS2)
            if np.isfinite(pts[:, 6]).all():  # the caller's energy height (a window mixing the two would jump)
                energy = pts[:, 6]
            return tas_fps, energy, self._noise_floor_ft(tas_fps, pts[:, 5]), None
        rows = np.array(rows)
        ground = smoothed.gnss_fps[rows]
        air = smoothed.air_velocity_fps()[rows]
        v_fps = np.sqrt(np.sum(air * air, axis=1))
        dv = np.diff(ground, axis=0)
        energy = alt + v_fps[0] ** 2 / (2.0 * G_FPS2) + drag_work_ft(air, ground)
        white = self._noise_floor_ft(v_fps, self._wind.params.ground_velocity_sd_fps * KT_PER_FPS)
        # d E_i / d w_k = -(dv_k-1 [1 <= k <= i] + dv_k [k < i]) / 2g (horizontal), E_0's share a constant
        n = len(rows)
        k, i = np.arange(n)[None, :], np.arange(n)[:, None]
        du = np.vstack((dv[:, :2], np.zeros((1, 2))))
        du_prev = np.vstack((np.zeros((1, 2)), dv[:, :2]))
        jac = -((k < i)[:, :, None] * du[None] + ((k >= 1) & (k <= i))[:, :, None] * du_prev[None]) / (2.0 * G_FPS2)
        jac = jac.reshape(n, 2 * n)
        full = smoothed.horizontal_cov_fps2()
        every = n == len(smoothed.t_s) and bool((rows == np.arange(n)).all())  # the window is the smoothed stretch
        sel = None if every else np.repeat(2 * rows, 2) + np.tile([0, 1], n)
        # the airspeed's share: d |v_a,k| / d w_k = -(horizontal v_a,k) / |v_a,k|
        along = -air[:, :2] / np.maximum(v_fps, 1e-9)[:, None]
        return v_fps, energy, white, (jac, full if sel is None else full[np.ix_(sel, sel)], along)

    def _noise_floor_ft(self, v_fps, tas_sd_kt):
        """What the sensor noise model alone puts on a point's energy height: the altitude's
        noise and the airspeed's through ``V dV / g`` (1.5 kt at 370 ft/s: 29 ft); arrays too."""
        return np.hypot(self.params.alt_sd_ft, v_fps / G_FPS2 * tas_sd_kt * FPS_PER_KT)
