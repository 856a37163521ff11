"""The project's c172p: the jsbsim package's model with its alpha-rate terms faded at rest
(aircraft/jsbsim/aircraft/c172p/README.md)."""
from __future__ import annotations

import re

import pytest

from aircraft.fdm import PACKAGE_JSBSIM_ROOT, PROJECT_JSBSIM_ROOT, new_fdm

OURS = PROJECT_JSBSIM_ROOT / "aircraft" / "c172p" / "c172p.xml"
THEIRS = PACKAGE_JSBSIM_ROOT / "aircraft" / "c172p" / "c172p.xml"


def _without_fade(text: str) -> str:
    text = re.sub(r"\n\s*<!-- emergency-glide project.*?-->", "", text, flags=re.S)
    text = re.sub(r'\n\s*<function name="aero/function/alphadot-fade">.*?</function>', "", text, flags=re.S)
    return text.replace("\n                    <property>aero/function/alphadot-fade</property>", "")


def test_only_the_fade_differs_from_the_package_model():
    ours, theirs = OURS.read_text(), THEIRS.read_text()
    assert ours != theirs
    assert ours.count("<property>aero/function/alphadot-fade</property>") == 2
    assert _without_fade(ours) == theirs


@pytest.mark.parametrize("u_fps, fade", [(-5.0, 0.0), (0.0, 0.0), (15.0, 0.5), (30.0, 1.0), (90.0, 1.0)])
def test_fade_is_one_in_flight_and_zero_at_rest(u_fps, fade):
    fdm = new_fdm("c172p")
    fdm["ic/h-sl-ft"] = 3000.0
    fdm["ic/u-fps"] = u_fps
    fdm["ic/v-fps"] = 0.0
    fdm["ic/w-fps"] = 0.0
    assert fdm.run_ic()
    assert fdm["velocities/u-aero-fps"] == pytest.approx(u_fps, abs=1e-6)
    assert fdm["aero/function/alphadot-fade"] == pytest.approx(fade, abs=1e-9)
