"""Autopilot that flies a planned :class:`planner.path.Trajectory` to a stop.

Runs at the guidance rate (``SessionConfig.guidance_hz``, 20-50 Hz), physics in
between. One :meth:`Guidance.update` is one pass through the seam:

    state = io.read()                    # sim.jsbsim_io: every property read here
    track = follower.track(state)        # sim.path_following: progress, L1 geometry
    commands = law.update(state, track)  # sim.control_law: modes and loops
    io.write(commands)

in plain ``math`` (no numpy, no pyproj per tick). Settings per aircraft:
``sim.autopilot_settings``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

from core.units import DEG_PER_RAD
from planner.path import Trajectory
from sim.autopilot_settings import AircraftSettings, settings_for
from sim.control_law import AIRBORNE_MODES, AT_REST, FINAL_APPROACH, FLARE, FORCED, GLIDE, ROLLOUT, ControlLaw  # noqa: F401
from sim.jsbsim_io import AutopilotIO
from sim.path_following import Centreline, GuidedPath, PathFollower

_R2D = DEG_PER_RAD


@dataclass(frozen=True)
class GuidanceStatus:
    """What the last guidance update saw and commanded (for recording)."""

    t_s: float
    mode: str
    x_ft: float
    y_ft: float
    h_msl_ft: float
    kcas: float
    bank_deg: float
    cross_track_ft: float
    along_path_ft: float
    plan_z_ft: float
    height_error_ft: float
    wheel_agl_ft: float
    bank_cmd_deg: float
    pitch_cmd_deg: float
    speed_cmd_kt: float
    drag_demand: float


#: GuidanceStatus field names in order; the guidance loop fills a new status's __dict__
#: with them directly (a frozen dataclass's __init__ costs 2.5 us per call, 20-50 times a second)
_STATUS_FIELDS = tuple(f.name for f in fields(GuidanceStatus))
_new_status = object.__new__


class Guidance:
    """Autopilot for one session; see the module docstring. Call :meth:`update` at the guidance rate."""

    def __init__(self, session, trajectory: Trajectory, frame, profile, settings: AircraftSettings | None = None,
                 centreline: Centreline | None = None) -> None:
        self.session = session
        self.frame = frame
        self.profile = profile
        self.settings = settings if settings is not None else settings_for(session.config.model)
        if not isinstance(self.settings, AircraftSettings):
            raise ValueError(f"settings must be an AircraftSettings, got {self.settings!r}")
        for name in ("best_glide_kt", "approach_kt"):
            v = getattr(profile, name, None)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"profile.{name} must be a positive airspeed in kt, got {v!r}")
        self.dt_s = session.config.steps_per_guidance * session.config.dt_s
        self.io = AutopilotIO(session, self.settings)
        self.contacts = self.io.contacts
        st = self.io.read()
        self.law = ControlLaw(self.settings, profile, self.dt_s, st.theta_rad, st.kcas, -st.v_down_fps)
        self.follower = PathFollower(frame, self.settings.gains)
        self.path: GuidedPath | None = None
        self.status: GuidanceStatus | None = None
        self.set_trajectory(trajectory, centreline)

    @property
    def mode(self) -> str:
        return self.law.mode

    @property
    def final_height_error_ft(self) -> float | None:
        """Height minus the plan's z where the final mode began (None before)."""
        return self.law.final_height_error_ft

    @property
    def progress_ft(self) -> float:
        """Along-path distance of the segment being followed (ft from the plan's start)."""
        return self.path.s[self.follower.k]

    @property
    def at_plan_end(self) -> bool:
        """Progress has reached the last segment (past the runway's end)."""
        return self.follower.at_plan_end

    def set_trajectory(self, trajectory: Trajectory, centreline: Centreline | None = None,
                       search_ft: float | None = None) -> None:
        """Swap the plan; progress restarts at the nearest segment within ``search_ft`` of its start.

        Without a ``centreline`` the current runway is kept (a replan to the same runway).
        Controller integrators and the current mode carry over, so the swap is smooth.
        """
        if centreline is None and self.path is not None:
            centreline = self.path.centreline  # same runway: keep its elevation and length
        path = GuidedPath(trajectory, centreline, threshold_crossing_ft=self.settings.threshold_crossing_ft)
        self.path = path
        st = self.io.read()
        self.follower.set_path(path, st.t_s, st.lat_deg, st.lon_deg, st.v_north_fps, st.v_east_fps, search_ft)
        self.law.new_path(path, self.follower.k)

    def update(self) -> GuidanceStatus:
        st = self.io.read()
        trk = self.follower.track(st)
        law = self.law
        self.io.write(law.update(st, trk, self.path))
        self.status = status = _new_status(GuidanceStatus)  # a GuidanceStatus(...) without the frozen __init__
        status.__dict__.update(zip(_STATUS_FIELDS, (
            st.t_s, law.tick_mode, trk.x_ft, trk.y_ft, st.h_msl_ft, st.kcas, st.phi_rad * _R2D, trk.e_ft,
            trk.s_along_ft, trk.z_plan_ft, st.h_msl_ft - trk.z_plan_ft, st.wheel_agl_ft,
            law.bank_cmd_deg, law.pitch_cmd_deg, law.speed_cmd_kt, law.drag,
        )))
        return status
