"""Aircraft profiles: the planning figures of each aircraft the project flies."""
from __future__ import annotations

from dataclasses import dataclass

from aircraft.model import GlideModel


@dataclass(frozen=True)
class AircraftProfile:
    """Planning figures for one aircraft type.

    ``g0`` and ``dirty_g`` are the prior glide ratios the planner starts from;
    ``best_glide_kt`` is the calibrated airspeed flown in clean glide and
    ``approach_kt`` the one flown on the dirty final. ``jsbsim_model`` names the
    JSBSim aircraft that flies it (``None``: planning only).
    """

    name: str
    g0: float
    dirty_g: float
    best_glide_kt: float
    approach_kt: float
    jsbsim_model: str | None = None
    description: str = ""

    def glide_model(self, g0: float | None = None) -> GlideModel:
        return GlideModel.with_dirty_ratio(self.g0 if g0 is None else g0, self.dirty_g)


PROFILES: dict[str, AircraftProfile] = {
    "a320": AircraftProfile(
        name="a320",
        g0=17.25,
        dirty_g=9.0,
        best_glide_kt=215.0,
        approach_kt=140.0,
        jsbsim_model="A320G",
        description="A320-class airliner (paper's prior g0 = 17.25, dirty 9:1)",
    ),
    "c172": AircraftProfile(
        name="c172",
        g0=9.0,
        dirty_g=6.0,
        best_glide_kt=65.0,
        approach_kt=60.0,
        jsbsim_model="c172p",
        description="Cessna 172 (paper's g0 = 9 at 65 kt); flown by JSBSim's c172p",
    ),
}


def get_profile(name: str) -> AircraftProfile:
    try:
        return PROFILES[name.lower()]
    except KeyError:
        raise ValueError(f"unknown aircraft {name!r}; known: {', '.join(sorted(PROFILES))}") from None
