"""The aircraft's true ``g0`` for a scenario, measured in JSBSim (still air).

What the estimator sees is distance over *geometric* height lost while the
calibrated airspeed is held, so the truth it is compared with is the same
quantity (``glide_ratio_const_cas`` of :func:`aircraft.calibrate.measure_glide`)
at the scenario's best-glide speed, weight, extra drag and starting altitude.
"""
from __future__ import annotations

from functools import lru_cache

from aircraft.calibrate import measure_glide
from sim.scenario import Scenario


@lru_cache(maxsize=64)
def _measure(model: str, kcas: float, extra_cd: float, alt_ft: float) -> float:
    return float(measure_glide(model, kcas, extra_cd=extra_cd, h_sl_ft=alt_ft)["glide_ratio_const_cas"])


def true_g0(scenario: Scenario) -> float:
    """Still-air clean glide ratio at the flown speed, held CAS, near the start altitude."""
    profile = scenario.profile
    alt_ft = max(round(scenario.alt_ft, -2), 1500.0)
    return _measure(profile.jsbsim_model, float(profile.best_glide_kt), float(scenario.extra_drag_cd), alt_ft)
