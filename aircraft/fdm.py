"""Create JSBSim executives for the aircraft the project flies.

The project's own aircraft definitions live in ``aircraft/jsbsim/aircraft`` (the
A320G, and ``c172p``: the jsbsim package's Cessna with its alpha-rate terms faded at
rest, see its README); engines and systems come from the jsbsim package's own folders.
Other models that ship with the jsbsim package are found there.
"""
from __future__ import annotations

from pathlib import Path

import jsbsim

PROJECT_JSBSIM_ROOT = Path(__file__).resolve().parent / "jsbsim"
PACKAGE_JSBSIM_ROOT = Path(jsbsim.get_default_root_dir())

DEFAULT_DT_S = 1.0 / 120.0

# Silence the start-up banner and per-model chatter of every executive.
jsbsim.FGJSBBase().debug_lvl = 0


def project_models() -> list[str]:
    folder = PROJECT_JSBSIM_ROOT / "aircraft"
    return sorted(p.name for p in folder.iterdir() if (p / f"{p.name}.xml").is_file()) if folder.is_dir() else []


def package_models() -> list[str]:
    folder = PACKAGE_JSBSIM_ROOT / "aircraft"
    return sorted(p.name for p in folder.iterdir() if (p / f"{p.name}.xml").is_file())


def new_fdm(model: str, dt_s: float = DEFAULT_DT_S) -> jsbsim.FGFDMExec:
    """A JSBSim executive with ``model`` loaded (not yet initialised), output off."""
    if model in project_models():
        fdm = jsbsim.FGFDMExec(str(PROJECT_JSBSIM_ROOT))
        fdm.set_engine_path(str(PACKAGE_JSBSIM_ROOT / "engine"))
        fdm.set_systems_path(str(PACKAGE_JSBSIM_ROOT / "systems"))
    elif model in package_models():
        fdm = jsbsim.FGFDMExec(str(PACKAGE_JSBSIM_ROOT))
    else:
        raise ValueError(
            f"unknown JSBSim model {model!r}; project models: {project_models()}, "
            f"or one of the jsbsim package's models"
        )
    fdm.set_debug_level(0)
    fdm.disable_output()
    if not fdm.load_model(model):
        raise RuntimeError(f"JSBSim failed to load model {model!r}")
    fdm.set_dt(dt_s)
    return fdm
