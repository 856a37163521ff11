"""Sensor smoothing ahead of the glide-ratio estimator (filterpy Kalman filters).

Two independent constant-velocity Kalman filters, one sample per ``dt_s``:

- pressure altitude, state (altitude ft, vertical speed ft/s): a steady descent
  is tracked without lag bias, and the estimator's 4 s height loss comes from a
  smoothed vertical-speed estimate rather than from two noisy readings;
- true airspeed, state (airspeed kt, acceleration kt/s).

Measurement variance = noise^2 + quantum^2 / 12 (uniform quantisation error).
Process noise: white acceleration (filterpy ``Q_discrete_white_noise``). The
default vertical 0.3 ft/s^2 trades noise against manoeuvre lag: on the 1 Hz
nominal noise of ``refinement.bench_noise`` a lower value smooths more in a
steady glide but rings for 30 s or more after a 30 deg turn entry (5-7 % g0
error at 0.05-0.1 ft/s^2, about 3-4 % at 0.3 ft/s^2).
A NaN measurement is a dropout: that filter predicts only. A filter starts at
its first finite measurement (rate 0, wide rate uncertainty); until then it
returns NaN.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import KalmanFilter


@dataclass(frozen=True)
class FilterParams:
    """Noise model of the 1 Hz sensor tap and of the filters' process noise."""

    dt_s: float = 1.0
    alt_noise_ft: float = 8.0  # 1-sigma altitude noise before quantisation
    alt_quantum_ft: float = 20.0  # altitude quantisation step (0: none)
    tas_noise_kt: float = 1.5  # 1-sigma airspeed noise
    tas_quantum_kt: float = 0.0  # airspeed quantisation step (0: none)
    alt_accel_sd_ft_s2: float = 0.3  # vertical-acceleration process noise
    tas_accel_sd_kt_s2: float = 0.2  # airspeed-rate process noise
    init_vs_sd_ft_s: float = 40.0  # initial vertical-speed uncertainty
    init_tas_rate_sd_kt_s: float = 2.0  # initial airspeed-rate uncertainty

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            positive = f.name in ("dt_s", "init_vs_sd_ft_s", "init_tas_rate_sd_kt_s")
            ok = math.isfinite(value) and (value > 0.0 if positive else value >= 0.0)
            if not ok:
                bound = "> 0" if positive else ">= 0"
                raise ValueError(f"{f.name} must be a finite number {bound}, got {value!r}")
        if self.alt_noise_ft == 0.0 and self.alt_quantum_ft == 0.0:
            raise ValueError("alt_noise_ft or alt_quantum_ft must be > 0")
        if self.tas_noise_kt == 0.0 and self.tas_quantum_kt == 0.0:
            raise ValueError("tas_noise_kt or tas_quantum_kt must be > 0")


class _ConstantVelocity:
    """One 2-state (value, rate) Kalman filter that starts at its first measurement."""

    def __init__(self, dt_s: float, meas_var: float, accel_var: float, init_rate_sd: float):
        self._kf = KalmanFilter(dim_x=2, dim_z=1)
        self._kf.F = np.array([[1.0, dt_s], [0.0, 1.0]])
        self._kf.H = np.array([[1.0, 0.0]])
        self._kf.R = np.array([[meas_var]])
        self._kf.Q = Q_discrete_white_noise(dim=2, dt=dt_s, var=accel_var)
        self._meas_var = meas_var
        self._init_rate_var = init_rate_sd**2
        self.started = False

    def reset(self) -> None:
        self.started = False

    def step(self, z: float) -> tuple[float, float]:
        """Predict one step, then correct with ``z`` unless it is NaN; (value, rate)."""
        kf = self._kf
        if self.started:
            kf.predict()
            if not math.isnan(z):
                kf.update(z)
        elif not math.isnan(z):
            kf.x = np.array([[z], [0.0]])
            kf.P = np.diag([self._meas_var, self._init_rate_var])
            self.started = True
        if not self.started:
            return math.nan, math.nan
        return float(kf.x[0, 0]), float(kf.x[1, 0])


def _measurement(name: str, value: float, minimum: float | None = None) -> float:
    value = float(value)
    if math.isnan(value):
        return value
    if not math.isfinite(value) or (minimum is not None and value < minimum):
        allowed = "finite" if minimum is None else f"finite and >= {minimum}"
        raise ValueError(f"{name} must be {allowed} (or NaN for a dropout), got {value!r}")
    return value


class AltitudeAirspeedFilter:
    """Kalman smoothing of (true airspeed, pressure altitude) at a fixed rate.

    ``AltitudeAirspeedFilter(FilterParams(...))`` or, equivalently,
    ``AltitudeAirspeedFilter(alt_noise_ft=..., ...)`` (fields of ``FilterParams``).
    Call ``update`` once per ``dt_s``; pass NaN for a missing reading.
    """

    def __init__(self, params: FilterParams | None = None, /, **overrides: float) -> None:
        if params is not None and not isinstance(params, FilterParams):
            raise ValueError(f"params must be a FilterParams, got {params!r}")
        known = {f.name for f in fields(FilterParams)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise ValueError(f"unknown filter parameters {unknown}; known: {sorted(known)}")
        self.params = replace(params if params is not None else FilterParams(), **overrides)
        p = self.params
        self._alt = _ConstantVelocity(
            p.dt_s,
            p.alt_noise_ft**2 + p.alt_quantum_ft**2 / 12.0,
            p.alt_accel_sd_ft_s2**2,
            p.init_vs_sd_ft_s,
        )
        self._tas = _ConstantVelocity(
            p.dt_s,
            p.tas_noise_kt**2 + p.tas_quantum_kt**2 / 12.0,
            p.tas_accel_sd_kt_s2**2,
            p.init_tas_rate_sd_kt_s,
        )
        self._vs_ft_s = math.nan

    def reset(self) -> None:
        """Forget the state; both filters restart at their next measurement."""
        self._alt.reset()
        self._tas.reset()
        self._vs_ft_s = math.nan

    @property
    def vertical_speed_ft_s(self) -> float:
        """Filtered vertical speed (+ up), NaN before the first altitude."""
        return self._vs_ft_s

    def update(self, tas_kt: float, pressure_alt_ft: float) -> tuple[float, float]:
        """One sample in, ``(tas_kt_filtered, alt_ft_filtered)`` out (NaN until started)."""
        tas_kt = _measurement("tas_kt", tas_kt, minimum=0.0)
        pressure_alt_ft = _measurement("pressure_alt_ft", pressure_alt_ft)
        tas_f, _ = self._tas.step(tas_kt)
        alt_f, self._vs_ft_s = self._alt.step(pressure_alt_ft)
        return tas_f, alt_f
