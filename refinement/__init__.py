"""Model refinement: in-flight estimate of the baseline glide ratio ``g0``."""
from refinement.estimator import (
    FT_PER_S_PER_KT,
    Estimate,
    EstimatorParams,
    GlideRatioEstimator,
    Sample,
    Status,
)
from refinement.filtering import AltitudeAirspeedFilter, FilterParams

__all__ = [
    "FT_PER_S_PER_KT",
    "AltitudeAirspeedFilter",
    "Estimate",
    "EstimatorParams",
    "FilterParams",
    "GlideRatioEstimator",
    "Sample",
    "Status",
]
