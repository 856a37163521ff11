"""Autopilot that flies a planned :class:`planner.path.Trajectory` to a stop.

Runs at the guidance rate (``SessionConfig.guidance_hz``, 20-50 Hz), physics in
between. One :meth:`Guidance.update` reads a handful of cached JSBSim property
nodes, computes in plain ``math`` (no numpy, no pyproj per tick) and writes the
control surfaces.

Lateral
    The plan's 2D polyline (local grid frame) is tracked by an L1-type law on the
    path's local tangent: the aim is the point one L1 distance ahead on the
    tangent line, ``a = 2 V^2 / L1 sin(eta)`` (L1 = ``period * damping * V / pi``,
    sized to ground speed), added to the feed-forward bank of the plan at a short
    preview ahead of the current point: ``phi = atan(tan(phi_plan) + a / g)``. The
    bank command is limited to ``max(|phi_plan| + margin, min_limit)``. Rudder
    holds sideslip at zero (PI on beta plus a yaw-rate damper about the
    coordinated-turn yaw rate); a commanded sideslip is the forward slip.
    Progress along the path is an index that only moves forward, chosen as the
    closest segment inside a window ahead of the current one (about 2 L1): a
    path that crosses itself (spirals, loops) is never short-cut.
Longitudinal
    Pitch attitude inner loop (elevator PID with pitch-rate damping about the
    turn's pitch rate) under a speed-on-pitch outer loop (PID on KCAS):
    best-glide KCAS clean, approach KCAS dirty.
Final (kind FINAL)
    ``flap_lead_s`` before its start (at the ground speed; not when low or on a
    plan that arrives short) the flaps start out to ``flap_lead_norm``, so that
    slow flaps give the final its drag from the start.
    At its start: gear down, full flaps, approach speed (slewed at
    ``speed_ramp_kt_s``). Energy: the total-energy height error (height minus the
    plan's z at the current along-track point, plus the speed above the
    commanded one as height, ``(V^2 - V_cmd^2) / 2g``) sets a drag demand ``D``
    (0 clean, 1 gear + full flaps, up to 2 = + forward slip and speedbrake):
    ``D = D_i + (e + energy_td_s * de/dt) / energy_range_ft`` (``e`` past a
    deadband, ``de/dt`` filtered over ``energy_rate_tau_s``), the integral
    ``D_i`` (time ``energy_ti_s``) held while the flaps lag their command by
    more than ``energy_hold_flap_lag`` in the direction it would push (no
    wind-up against a slow actuator); ``D`` slewed at
    ``drag_rate_per_s``; low -> flaps come (back) up and speed goes
    back toward best glide, high -> slip and/or speedbrake. Flaps and
    retractable gear freeze below ``config_freeze_agl_ft``; the slip is taken out
    below ``slip_off_agl_ft``. A plan without a FINAL leg keeps the aircraft
    clean (gear down at ``clean_final_gear_agl_ft``).
Flare
    From a main-wheel height of ``max(flare_min_ft, min(flare_tau_s * sink,
    flare_max_ft))`` (``gear/unit[i]/AGL-ft`` of the main gear), vertical speed
    follows ``-(h_wheel / tau + touchdown_sink_fps)``: pitch = entry pitch +
    ``flare_ff`` x (path-angle change asked) + PI on the vertical-speed error -
    damping on vertical acceleration, never below the entry pitch (a balloon is
    held, not dived out of), at most ``max_touchdown_pitch_deg``; below
    ``hold_off_ft`` a pitch floor creeps up toward ``touchdown_pitch_deg``. Below
    ``decrab_ft`` the rudder aligns the nose with the runway (de-crab), bank
    limited to ``min_bank_limit_deg`` (half of it near the ground).
Rollout
    At the first main-wheel contact: nose lowered over 2 s (touchdown attitude
    held after a bounce), speedbrake (ground spoilers) out, brakes
    ``brake_delay_s`` after nose-wheel contact (tapered below
    ``brake_taper_fps``), nose-wheel steering and rudder on the centreline
    (heading error plus ``atan(cross / L_ground)``, yaw-rate damped), wings level;
    stopped below ``stop_speed_fps``.

Sign conventions (JSBSim standard, checked on the c172p): elevator + = nose
down, aileron + = roll right, rudder + = nose left, steer + = turn right.

Per-aircraft settings are an :class:`AircraftSettings`; :data:`AIRCRAFT_SETTINGS`
holds the c172p (tuned and tested) and the A320G (tuned on straight-in
approaches; contact units named explicitly because the model declares its
airframe points as BOGEY units).
"""
from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field, fields

import numpy as np

from aircraft.model import G_KN2_PER_FT
from planner.path import FINAL, Trajectory
from sim.atmosphere import calibrated_kt, planning_tas_kt  # noqa: F401  (re-exported)
from sim.session import discover_contacts

G_FPS2 = 32.174
KT_TO_FPS = 1.6878098571
FPS_PER_KT = 6076.115_49 / 3600.0
_D2R = math.pi / 180.0
_R2D = 180.0 / math.pi

#: Guidance modes, in the order they are normally flown.
GLIDE, FINAL_APPROACH, FLARE, ROLLOUT, STOPPED = "glide", "final", "flare", "rollout", "stopped"


@dataclass(frozen=True)
class Gains:
    """Control gains. Angles in the formulas are radians unless a name says _deg."""

    # lateral path following
    l1_period_s: float = 12.0
    l1_damping: float = 0.75
    l1_min_ft: float = 200.0
    bank_lead_s: float = 1.0  # feed-forward bank previewed this far ahead
    bank_margin_deg: float = 5.0
    min_bank_limit_deg: float = 10.0
    max_bank_deg: float = 50.0
    # roll: aileron = kp * (phi_cmd - phi) - kd * p + ki * integral
    roll_kp: float = 3.0
    roll_kd: float = 0.3
    roll_ki: float = 1.0
    # yaw: rudder = -kp * (beta - beta_cmd) + kr * (r - r_turn) + ki * integral
    beta_kp: float = 2.0
    beta_ki: float = 3.0
    yaw_kr: float = 0.6
    aileron_rudder_ff: float = 0.6  # rudder += -ff * aileron (adverse-yaw interconnect)
    # pitch attitude: elevator = -kp * (theta_cmd - theta) + kq * (q - q_turn) - ki * integral
    pitch_kp: float = 8.0
    pitch_kq: float = 1.5
    pitch_ki: float = 4.0
    # speed on pitch: theta_cmd = integral + kp * (V - V_cmd) + kd * dV/dt  (deg, kt, kt/s)
    speed_kp_deg_per_kt: float = 0.7
    speed_ki_deg_per_kt_s: float = 0.2
    speed_kd_deg_per_kt_s: float = 1.2
    speed_rate_tau_s: float = 0.5
    # flare: theta_cmd = theta_flare + kp * (vs_cmd - vs) + ki * integral (deg, fps)
    flare_kp_deg_per_fps: float = 1.5
    flare_ki_deg_per_fps_s: float = 1.5
    flare_kd_deg_per_fps2: float = 0.3  # vertical-acceleration damping (balloon)
    flare_ff: float = 1.0  # pitch feed-forward = flare_ff * (path-angle command - path angle at flare entry)
    # ground: steer = kp * (heading error - atan(cross / L_ground)) (norm per rad)
    ground_steer_kp: float = 1.5
    ground_steer_kr: float = 0.5
    ground_l_ft: float = 150.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f"gains.{name} must be a finite number >= 0, got {value!r}")
        if self.l1_period_s <= 0 or self.l1_damping <= 0 or self.ground_l_ft <= 0 or self.speed_rate_tau_s <= 0:
            raise ValueError("gains.l1_period_s, l1_damping, ground_l_ft and speed_rate_tau_s must be > 0")


@dataclass(frozen=True)
class AircraftSettings:
    """Per-aircraft autopilot settings (speeds come from the AircraftProfile)."""

    model: str
    gains: Gains = field(default_factory=Gains)
    full_flap_cmd_norm: float = 1.0
    has_speedbrake: bool = False
    max_slip_deg: float = 10.0
    energy_deadband_ft: float = 15.0
    energy_range_ft: float = 30.0  # energy-height error that moves the drag demand by 1
    drag_rate_per_s: float = 0.25
    energy_ti_s: float = 0.0  # > 0: integral time of the drag demand (finds the drag a plan needs)
    energy_td_s: float = 0.0  # derivative time: the energy error's rate (filtered) counts this many seconds ahead
    energy_rate_tau_s: float = 2.0  # filter time constant of that rate
    #: the integral holds while the flaps lag their command by more than this (norm; 0: never holds)
    energy_hold_flap_lag: float = 0.0
    #: low on energy with the flaps coming up: speed back toward best glide (True), or hold
    #: the plan's speed (False: where that speed gap is worth a lot of height, an airliner's)
    stretch_to_best_glide: bool = True
    speed_ramp_kt_s: float = 1.0  # speed command slew when configuring
    config_freeze_agl_ft: float = 150.0
    slip_off_agl_ft: float = 40.0
    gear_commit_agl_ft: float = 500.0  # retractable gear always down below this
    clean_final_gear_agl_ft: float = 600.0  # plan without FINAL: gear down here
    min_final_ft: float = 0.0  # no FINAL in the plan: final mode this far from the threshold
    threshold_crossing_ft: float = 0.0  # the final is flown to cross the threshold this high (aim point past it)
    #: flaps start out to ``flap_lead_norm`` this long (at the ground speed) before the planned final,
    #: so that slow flaps give the final its drag from its start (0: configure at the final)
    flap_lead_s: float = 0.0
    flap_lead_norm: float = 0.5
    flare_min_ft: float = 8.0
    flare_max_ft: float = 40.0
    flare_tau_s: float = 2.5
    decrab_ft: float = 15.0  # main-wheel height below which the rudder aligns the nose with the runway
    touchdown_sink_fps: float = 1.5
    pitch_min_deg: float = -15.0
    pitch_max_deg: float = 15.0
    max_touchdown_pitch_deg: float = 9.0
    touchdown_pitch_deg: float = 7.0  # hold-off: pitch floor creeps up to this near the ground
    hold_off_ft: float = 3.0
    hold_off_rate_deg_s: float = 1.5
    rollout_elevator_norm: float = 0.0  # elevator held on the nose wheel (negative = aft)
    ground_pitch_deg: float = 0.0
    brake_norm: float = 0.8
    brake_delay_s: float = 1.0
    brake_taper_fps: float = 15.0
    stop_speed_fps: float = 1.5
    elevator_trim_norm: float = 0.0  # initial elevator integrator (glide trim guess)
    gain_schedule_kcas: float = 0.0  # > 0: inner-loop gains (not roll ki) scaled by (this / KCAS)^2, 0.3..1.5
    steer_property: str | None = "fcs/steer-cmd-norm"
    main_gear_units: tuple[int, ...] | None = None  # None: read from the model
    nose_gear_units: tuple[int, ...] | None = None  # with main_gear_units: all other units are airframe

    def __post_init__(self) -> None:
        if not isinstance(self.gains, Gains):
            raise ValueError(f"gains must be a Gains value, got {self.gains!r}")
        for name, value in self.__dict__.items():
            if name in ("model", "gains", "has_speedbrake", "stretch_to_best_glide", "steer_property", "main_gear_units", "nose_gear_units",
                        "elevator_trim_norm", "pitch_min_deg", "ground_pitch_deg",
                        "rollout_elevator_norm"):
                continue
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f"settings.{name} must be a finite number >= 0, got {value!r}")
        if not 0.0 < self.full_flap_cmd_norm <= 1.0:
            raise ValueError(f"full_flap_cmd_norm must be in (0, 1], got {self.full_flap_cmd_norm!r}")
        if not self.pitch_min_deg < self.ground_pitch_deg < self.pitch_max_deg:
            raise ValueError("pitch_min_deg < ground_pitch_deg < pitch_max_deg required")


AIRCRAFT_SETTINGS: dict[str, AircraftSettings] = {
    "c172p": AircraftSettings(model="c172p", elevator_trim_norm=-0.15, config_freeze_agl_ft=60.0),
    # The project's A320-class model: larger L1 and ground length, stiffer pitch
    # loops, faster speed slew, speedbrake instead of a slip, a high flare with
    # path-angle feed-forward, tail-strike pitch limit, higher configuration heights.
    "A320G": AircraftSettings(
        model="A320G",
        gains=Gains(
            l1_period_s=18.0, l1_min_ft=600.0, bank_lead_s=2.0, max_bank_deg=50.0,
            roll_kp=5.0, roll_kd=1.0, roll_ki=0.2,
            beta_kp=2.0, beta_ki=0.5, yaw_kr=1.0, aileron_rudder_ff=0.05,
            pitch_kp=8.0, pitch_kq=6.0, pitch_ki=4.0,
            speed_kp_deg_per_kt=0.8, speed_ki_deg_per_kt_s=0.15, speed_kd_deg_per_kt_s=3.0,
            flare_kp_deg_per_fps=0.6, flare_ki_deg_per_fps_s=0.2, flare_kd_deg_per_fps2=0.5, flare_ff=1.0,
            ground_steer_kp=2.0, ground_l_ft=400.0,
        ),
        has_speedbrake=True,
        max_slip_deg=0.0,  # airliner: speedbrake, no forward slip
        energy_deadband_ft=30.0,
        energy_range_ft=250.0,
        drag_rate_per_s=0.15,
        energy_ti_s=25.0,
        energy_td_s=20.0,
        energy_hold_flap_lag=0.1,
        stretch_to_best_glide=False,
        speed_ramp_kt_s=3.0,
        gain_schedule_kcas=145.0,  # inner loops tuned at approach speed, softened at best glide
        config_freeze_agl_ft=400.0,
        slip_off_agl_ft=150.0,
        gear_commit_agl_ft=1000.0,
        clean_final_gear_agl_ft=1500.0,
        min_final_ft=0.0,
        threshold_crossing_ft=50.0,  # the airliner's usual 50 ft: touchdown 500-1000 ft past the threshold
        flap_lead_s=15.0,  # its flaps take 24 s to full, most of the drag in the last 10 s
        flare_min_ft=25.0,
        flare_max_ft=100.0,
        flare_tau_s=4.0,
        decrab_ft=25.0,
        touchdown_pitch_deg=5.5,
        hold_off_ft=8.0,
        touchdown_sink_fps=2.0,
        pitch_min_deg=-10.0,
        pitch_max_deg=15.0,
        max_touchdown_pitch_deg=9.0,
        ground_pitch_deg=0.0,
        brake_norm=0.6,
        brake_delay_s=2.0,
        main_gear_units=(1, 2),
        nose_gear_units=(0,),  # units 3-8 (tail, nacelles, wingtips, forward fuselage) are airframe points
    ),
}


def settings_for(model: str) -> AircraftSettings:
    try:
        return AIRCRAFT_SETTINGS[model]
    except KeyError:
        raise ValueError(f"no autopilot settings for model {model!r}; known: {', '.join(sorted(AIRCRAFT_SETTINGS))}"
                         " (pass an AircraftSettings)") from None


@dataclass(frozen=True)
class Centreline:
    """Runway centreline in the local grid frame: threshold, grid heading, length."""

    x_ft: float
    y_ft: float
    heading_grid_deg: float
    elevation_ft: float
    length_ft: float = 5000.0

    @classmethod
    def from_runway(cls, runway, frame) -> "Centreline":
        """From any runway with lat_deg, lon_deg (threshold), elevation_ft, heading_deg (true), length_ft."""
        x, y, _ = frame.to_local(float(runway.lat_deg), float(runway.lon_deg), float(runway.elevation_ft))
        hdg = frame.true_to_grid_deg(float(runway.lat_deg), float(runway.lon_deg), float(runway.heading_deg))
        return cls(float(x), float(y), float(hdg), float(runway.elevation_ft), float(runway.length_ft))


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


class GuidedPath:
    """The plan's polyline plus the runway centreline beyond its end, as lists.

    ``n_plan`` points come from the trajectory (zero-length legs dropped); the
    last of them is the threshold. Extension points follow the centreline to
    the runway end plus 1000 ft at runway elevation. The final leg is
    re-referenced to cross the threshold ``threshold_crossing_ft`` above the
    runway (the difference from the plan's threshold height is taken out of
    it linearly in distance): a plan that does not quite close still ends on
    the runway, and a crossing height moves the touchdown past the threshold.
    """

    def __init__(self, trajectory: Trajectory, centreline: Centreline | None = None, spacing_ft: float = 100.0,
                 threshold_crossing_ft: float = 0.0):
        pts = np.asarray(getattr(trajectory, "points", None), dtype=float)
        kinds = np.asarray(getattr(trajectory, "kinds", None))
        if pts.ndim != 2 or pts.shape[1] != 4 or pts.shape[0] < 2:
            raise ValueError(f"trajectory.points must be an (N >= 2, 4) array x, y, z, bank; got shape {pts.shape}")
        if kinds.shape != (pts.shape[0],):
            raise ValueError(f"trajectory.kinds must have shape ({pts.shape[0]},), got {kinds.shape}")
        if not np.all(np.isfinite(pts)):
            raise ValueError("trajectory.points must be finite")
        keep = np.ones(len(pts), bool)
        keep[1:] = np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1])) > 1e-6
        pts, kinds = pts[keep], kinds[keep].astype(int)
        if len(pts) < 2:
            raise ValueError("trajectory must contain at least two distinct xy points")
        if centreline is None:
            d = pts[-1, :2] - pts[-2, :2]
            centreline = Centreline(float(pts[-1, 0]), float(pts[-1, 1]),
                                    math.degrees(math.atan2(d[0], d[1])) % 360.0, float(pts[-1, 2]))
        self.centreline = centreline
        self.n_plan = len(pts)
        h = math.radians(centreline.heading_grid_deg)
        ux, uy = math.sin(h), math.cos(h)
        # extension starts at the plan's end, continues along the runway
        end_x, end_y = float(pts[-1, 0]), float(pts[-1, 1])
        along_end = (end_x - centreline.x_ft) * ux + (end_y - centreline.y_ft) * uy
        ext_len = centreline.length_ft + 1000.0 - along_end
        n_ext = max(2, int(math.ceil(max(ext_len, 2 * spacing_ft) / spacing_ft)))
        a = along_end + spacing_ft * np.arange(1, n_ext + 1)
        ext = np.column_stack([centreline.x_ft + a * ux, centreline.y_ft + a * uy,
                               np.full(n_ext, centreline.elevation_ft), np.zeros(n_ext)])
        allp = np.vstack([pts, ext])
        allk = np.concatenate([kinds, np.full(n_ext, FINAL)])
        seg = np.diff(allp[:, :2], axis=0)
        seglen = np.hypot(seg[:, 0], seg[:, 1])
        seglen[seglen < 1e-9] = 1e-9
        u = seg / seglen[:, None]
        tang = np.empty((len(allp), 2))
        tang[0], tang[-1] = u[0], u[-1]
        mid = u[:-1] + u[1:]
        norm = np.hypot(mid[:, 0], mid[:, 1])
        bad = norm < 1e-6
        mid[bad] = u[1:][bad]
        norm[bad] = 1.0
        tang[1:-1] = mid / norm[:, None]
        s = np.concatenate([[0.0], np.cumsum(seglen)])
        self.x, self.y, self.z, self.bank_deg = (allp[:, i].tolist() for i in range(4))
        self.kinds = allk.tolist()
        self.ux, self.uy, self.seglen = u[:, 0].tolist(), u[:, 1].tolist(), seglen.tolist()
        self.tx, self.ty = tang[:, 0].tolist(), tang[:, 1].tolist()
        self.s = s.tolist()
        self.n_seg = len(allp) - 1
        #: (x, y, ux, uy, length) of each segment, for project's scan
        self._segments = list(zip(self.x, self.y, self.ux, self.uy, self.seglen))
        self._bounds_key: tuple[int, int] | None = None  # (k, m) of project's bounds below
        self._bounds: list[float] = []
        finals = [i for i in range(1, self.n_plan) if allk[i] == FINAL]
        #: index of the point where the planned extended final starts (None: no FINAL leg)
        self.final_start = (finals[0] - 1) if finals else None
        self.s_threshold = self.s[self.n_plan - 1]
        self.s_final_start = self.s[self.final_start] if self.final_start is not None else None
        #: kinetic energy height the plan bleeds off on its final (0: flown at approach speed)
        self.final_energy_ft = float(getattr(trajectory, "final_energy_ft", 0.0) or 0.0)
        #: height the plan arrives above the runway + threshold_crossing_ft at the threshold (a plan
        #: that does not quite close); taken out of the final's heights linearly
        self.arrival_error_ft = self.z[self.n_plan - 1] - centreline.elevation_ft - threshold_crossing_ft
        if self.final_start is not None and abs(self.arrival_error_ft) > 1.0:
            span = max(self.s_threshold - self.s_final_start, 1.0)
            for i in range(self.final_start + 1, self.n_plan):
                self.z[i] -= self.arrival_error_ft * (self.s[i] - self.s_final_start) / span

    def project(self, k: int, x: float, y: float, window_ft: float) -> tuple[int, float, float]:
        """Closest segment j in [k, k + window]: (j, a_ft along it, cross-track e_ft + right).

        The scan stops where no later segment of the window can be closer: segment j
        lies within its length of its start, so it is at least |X_j - X_k| - L_j -
        |P - X_k| from the aircraft P; the suffix minima of |X_j - X_k| - L_j are kept
        while k and the window stay the same (the result is that of the full scan).
        """
        S = self.s
        # segments k.. whose start lies within the window (s is non-decreasing)
        m = bisect_right(S, S[k] + window_ft, k, self.n_seg)
        segments = self._segments[k:m]
        if self._bounds_key != (k, m):
            xk, yk = self.x[k], self.y[k]
            low = [math.hypot(xj - xk, yj - yk) - lj for xj, yj, _, _, lj in segments]
            for i in range(len(low) - 2, -1, -1):
                if low[i + 1] < low[i]:
                    low[i] = low[i + 1]
            self._bounds_key, self._bounds = (k, m), low
        bounds = self._bounds
        stop = math.hypot(x - self.x[k], y - self.y[k]) + 1e-6  # + the closest distance so far: none nearer
        best_j, best_a, best_d2, best_d = k, 0.0, math.inf, math.inf
        j = k
        for xj, yj, ux, uy, lj in segments:
            if bounds[j - k] > stop + best_d:
                break
            dx = x - xj
            dy = y - yj
            a = dx * ux + dy * uy
            if a < 0.0:
                a = 0.0
            elif a > lj:
                a = lj
            ex = dx - a * ux
            ey = dy - a * uy
            d2 = ex * ex + ey * ey
            if d2 < best_d2:
                best_j, best_a, best_d2, best_d = j, a, d2, math.sqrt(d2)
            j += 1
        dx, dy = x - self.x[best_j], y - self.y[best_j]
        e = dx * self.uy[best_j] - dy * self.ux[best_j]
        return best_j, best_a, e

    def segment_at(self, j: int, s_ft: float) -> int:
        """First segment index >= j whose end lies beyond along-path distance s_ft."""
        # the first end at or beyond s_ft among segments j..n-2 (s is non-decreasing), else the last
        return max(j, bisect_left(self.s, s_ft, j + 1, self.n_seg) - 1)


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
        node = session.node
        self._n_t = node("simulation/sim-time-sec")
        self._n_lat = node("position/lat-geod-deg")
        self._n_lon = node("position/long-gc-deg")
        self._n_h = node("position/h-sl-ft")
        self._n_hagl = node("position/h-agl-ft")
        self._n_vn = node("velocities/v-north-fps")
        self._n_ve = node("velocities/v-east-fps")
        self._n_vd = node("velocities/v-down-fps")
        self._n_vc = node("velocities/vc-kts")
        self._n_vt = node("velocities/vt-fps")
        self._n_phi = node("attitude/phi-rad")
        self._n_theta = node("attitude/theta-rad")
        self._n_psi = node("attitude/psi-rad")
        self._n_p = node("velocities/p-rad_sec")
        self._n_q = node("velocities/q-rad_sec")
        self._n_r = node("velocities/r-rad_sec")
        self._n_beta = node("aero/beta-rad")
        self._n_elev = node("fcs/elevator-cmd-norm")
        self._n_ail = node("fcs/aileron-cmd-norm")
        self._n_rud = node("fcs/rudder-cmd-norm")
        self._n_flap = node("fcs/flap-cmd-norm")
        self._n_flap_pos = node("fcs/flap-pos-norm") if session.has_property("fcs/flap-pos-norm") else None
        self._n_gear = node("gear/gear-cmd-norm")
        self._n_sb = node("fcs/speedbrake-cmd-norm")
        self._n_lbrake = node("fcs/left-brake-cmd-norm")
        self._n_rbrake = node("fcs/right-brake-cmd-norm")
        st = self.settings.steer_property
        self._n_steer = node(st) if st and session.has_property(st) else None
        contacts = session.contacts
        mg, ng = self.settings.main_gear_units, self.settings.nose_gear_units
        if (mg is not None and tuple(mg) != contacts.main) or (ng is not None and tuple(ng) != contacts.nose):
            contacts = discover_contacts(session.fdm, mg, ng)
        self.contacts = contacts
        self._n_main_agl = [node(contacts.agl_property(i)) for i in contacts.main]
        self._n_main_wow = [node(contacts.wow_property(i)) for i in contacts.main]
        self._n_nose_wow = [node(contacts.wow_property(i)) for i in contacts.nose]
        # controller state
        g = self.settings
        self.mode = GLIDE
        self._i_roll = 0.0
        self._i_yaw = 0.0
        self._i_elev = g.elevator_trim_norm
        self._theta_int_deg = self._n_theta.get_double_value() * _R2D
        self._v_prev = self._n_vc.get_double_value()
        self._vdot = 0.0
        self._speed_cmd = float(profile.best_glide_kt)
        self._vcmd_prev = self._speed_cmd
        self._vcmd_rate = 0.0
        self._vs_prev = -self._n_vd.get_double_value()
        self._vs_dot = 0.0
        self._drag = 0.0
        self._drag_nominal = 0.0
        self._e_prev: float | None = None
        self._e_rate = 0.0
        self._planned_final = False
        self._flap_frozen: float | None = None
        self._gear_cmd = 0.0
        self._flare_theta0 = 0.0
        self._flare_gamma0_deg = 0.0
        self._floor_deg: float | None = None
        self._td_theta_deg = 0.0
        self._i_flare = 0.0
        self._t_touchdown: float | None = None
        self._t_nose: float | None = None
        self.final_height_error_ft: float | None = None
        self.status: GuidanceStatus | None = None
        self._lin_next_t = -math.inf
        self.set_trajectory(trajectory, centreline)

    # -- trajectory -----------------------------------------------------------------
    def set_trajectory(self, trajectory: Trajectory, centreline: Centreline | None = None,
                       search_ft: float | None = None) -> None:
        """Swap the plan; progress restarts at the nearest segment within ``search_ft`` of its start.

        Without a ``centreline`` the current runway is kept (a replan to the same runway).

        Controller integrators and the current mode carry over, so the swap is smooth.
        """
        if centreline is None and getattr(self, "path", None) is not None:
            centreline = self.path.centreline  # same runway: keep its elevation and length
        path = GuidedPath(trajectory, centreline, threshold_crossing_ft=self.settings.threshold_crossing_ft)
        self.path = path
        self._k = 0
        lat, lon = self._n_lat.get_double_value(), self._n_lon.get_double_value()
        self._relinearise(lat, lon, self._n_t.get_double_value())
        x, y = self._xy(lat, lon)
        v = math.hypot(self._n_vn.get_double_value(), self._n_ve.get_double_value())
        window = search_ft if search_ft is not None else max(4.0 * self._l1_ft(v), 2000.0)
        self._k, _, _ = path.project(0, x, y, window)
        if self.mode == FINAL_APPROACH and path.final_start is not None and self._k < path.final_start:
            self.mode = GLIDE  # new plan has its final leg still ahead
            self._speed_cmd = max(self._speed_cmd, float(self.profile.best_glide_kt))

    # -- geometry helpers (cheap linearisation of frame.to_local, refreshed each second)
    def _relinearise(self, lat: float, lon: float, t: float) -> None:
        f = self.frame
        d = 1e-4
        x0, y0, _ = f.to_local(lat, lon, 0.0)
        x1, y1, _ = f.to_local(lat + d, lon, 0.0)
        x2, y2, _ = f.to_local(lat, lon + d, 0.0)
        self._lat0, self._lon0, self._x0, self._y0 = lat, lon, float(x0), float(y0)
        self._jxa, self._jya = (float(x1) - x0) / d, (float(y1) - y0) / d
        self._jxo, self._jyo = (float(x2) - x0) / d, (float(y2) - y0) / d
        conv = f.true_to_grid_deg(lat, lon, 0.0)  # grid heading of true north
        conv = ((conv + 180.0) % 360.0 - 180.0) * _D2R
        self._conv = conv
        self._cos_c, self._sin_c = math.cos(conv), math.sin(conv)
        self._lin_next_t = t + 1.0

    def _xy(self, lat: float, lon: float) -> tuple[float, float]:
        dlat, dlon = lat - self._lat0, lon - self._lon0
        return self._x0 + self._jxa * dlat + self._jxo * dlon, self._y0 + self._jya * dlat + self._jyo * dlon

    def _l1_ft(self, v_fps: float) -> float:
        gn = self.settings.gains
        return max(gn.l1_min_ft, gn.l1_period_s * gn.l1_damping * v_fps / math.pi)

    # -- the loop ---------------------------------------------------------------------
    def wheel_agl_ft(self) -> float:
        return min([n.get_double_value() for n in self._n_main_agl])

    def main_wow(self) -> bool:
        for n in self._n_main_wow:
            if n.get_double_value() > 0.5:
                return True
        return False

    def update(self) -> GuidanceStatus:
        s = self.settings
        gn = s.gains
        dt = self.dt_s
        t = self._n_t.get_double_value()
        lat, lon = self._n_lat.get_double_value(), self._n_lon.get_double_value()
        if t >= self._lin_next_t:
            self._relinearise(lat, lon, t)
        dlat, dlon = lat - self._lat0, lon - self._lon0  # self._xy(lat, lon), inline
        x = self._x0 + self._jxa * dlat + self._jxo * dlon
        y = self._y0 + self._jya * dlat + self._jyo * dlon
        h = self._n_h.get_double_value()
        vn, ve = self._n_vn.get_double_value(), self._n_ve.get_double_value()
        c, sn = self._cos_c, self._sin_c
        vx, vy = ve * c + vn * sn, -ve * sn + vn * c
        gs = math.hypot(vx, vy)
        vs = -self._n_vd.get_double_value()
        vc = self._n_vc.get_double_value()
        vt = max(self._n_vt.get_double_value(), 30.0)
        phi, theta = self._n_phi.get_double_value(), self._n_theta.get_double_value()
        p, q, r = self._n_p.get_double_value(), self._n_q.get_double_value(), self._n_r.get_double_value()
        beta = self._n_beta.get_double_value()
        h_wheel = self.wheel_agl_ft()
        path = self.path
        cl = path.centreline
        elev_rw = cl.elevation_ft

        # progress and cross-track
        v_ref = max(gs, 30.0)
        l1 = max(gn.l1_min_ft, gn.l1_period_s * gn.l1_damping * v_ref / math.pi)  # self._l1_ft(v_ref)
        j, a, e = path.project(self._k, x, y, max(2.0 * l1, 300.0))
        self._k = j
        L = path.seglen[j]
        w = a / L
        tx = path.tx[j] + w * (path.tx[j + 1] - path.tx[j])
        ty = path.ty[j] + w * (path.ty[j + 1] - path.ty[j])
        chi_p = math.atan2(tx, ty)
        s_along = path.s[j] + a
        z_plan = path.z[j] + w * (path.z[j + 1] - path.z[j])
        jb = path.segment_at(j, s_along + gn.bank_lead_s * v_ref)
        phi_plan = path.bank_deg[jb + 1] * _D2R if jb + 1 < path.n_plan else 0.0
        h_err = h - z_plan

        # mode transitions
        mode = self.mode
        if mode in (GLIDE, FINAL_APPROACH, FLARE) and self.main_wow():
            mode = self._enter_rollout(t, theta)
        if mode == GLIDE:
            at_final = path.final_start is not None and j >= path.final_start
            near_end = s.min_final_ft > 0 and path.s_threshold - s_along <= s.min_final_ft
            if at_final or near_end or j >= path.n_plan - 1:
                mode = self._enter_final(h_err, at_final)
        if mode in (GLIDE, FINAL_APPROACH) and h_wheel <= _clamp(s.flare_tau_s * max(-vs, 0.0),
                                                                  s.flare_min_ft, s.flare_max_ft):
            mode = self._enter_flare(theta, math.atan2(vs, max(gs, 1.0)) * _R2D)
        self.mode = mode

        airborne = mode in (GLIDE, FINAL_APPROACH, FLARE)
        h_agl_rw = h - elev_rw
        beta_cmd = 0.0
        if mode == FINAL_APPROACH:
            # total-energy height error: speed above the commanded one is height to lose too
            v_cmd_tas = vt * self._speed_cmd / max(vc, 1.0)
            e_err = h_err + (vt * vt - v_cmd_tas * v_cmd_tas) / (2.0 * G_FPS2)
            beta_cmd = self._energy(e_err, h_agl_rw, dt, self._approach_kcas(s_along, vc, vt))
        elif mode == GLIDE:
            self._speed_cmd = float(self.profile.best_glide_kt)
            if s.flap_lead_s > 0.0:
                to_final = (path.s_final_start - s_along) if path.final_start is not None else math.inf
                # not when low, or on a plan that arrives short: the lead's drag costs height
                lead = (0.0 <= to_final <= s.flap_lead_s * v_ref and h_err >= -s.energy_deadband_ft
                        and path.arrival_error_ft >= -s.energy_deadband_ft)
                self._n_flap.set_double_value(s.flap_lead_norm * s.full_flap_cmd_norm if lead else 0.0)

        if airborne:
            # lateral: L1 on the local tangent + plan bank feed-forward
            chi = math.atan2(vx, vy)
            ratio = _clamp(e / l1, -1.0, 1.0)
            eta = _clamp(_wrap_pi(chi_p - math.asin(ratio) - chi), -0.5 * math.pi, 0.5 * math.pi)
            a_lat = 2.0 * v_ref * v_ref / l1 * math.sin(eta)
            phi_cmd = math.atan(math.tan(phi_plan) + a_lat / G_FPS2)
            lim = max(abs(phi_plan) + gn.bank_margin_deg * _D2R, gn.min_bank_limit_deg * _D2R)
            decrab = mode == FLARE and h_wheel <= s.decrab_ft
            if decrab:
                lim = gn.min_bank_limit_deg * _D2R * _clamp(h_wheel / max(s.flare_min_ft, 1.0), 0.5, 1.0)
            lim = min(lim, gn.max_bank_deg * _D2R)
            phi_cmd = _clamp(phi_cmd, -lim, lim)
            err = phi_cmd - phi
            ref = s.gain_schedule_kcas  # k = self._gain_scale(vc), inline
            k = 1.0 if ref <= 0.0 else _clamp((ref / max(vc, 1.0)) ** 2, 0.3, 1.5)
            self._i_roll = _clamp(self._i_roll + gn.roll_ki * err * dt, -0.3, 0.3)  # ki not scheduled
            ail = _clamp(k * (gn.roll_kp * err - gn.roll_kd * p) + self._i_roll, -1.0, 1.0)
            # yaw
            r_turn = G_FPS2 / vt * math.sin(phi) * math.cos(theta)
            if decrab:
                psi_grid = self._n_psi.get_double_value() + self._conv
                psi_err = _wrap_pi(cl.heading_grid_deg * _D2R - psi_grid)
                b_err = psi_err  # as if beta_cmd = beta - psi_err: rudder aligns the nose (de-crab)
                r_turn = 0.0
            else:
                b_err = beta - beta_cmd
            self._i_yaw = _clamp(self._i_yaw - k * gn.beta_ki * b_err * dt, -0.5, 0.5)
            rud = _clamp(k * (-gn.beta_kp * b_err + gn.yaw_kr * (r - r_turn)) + self._i_yaw
                         - gn.aileron_rudder_ff * ail, -1.0, 1.0)
            # longitudinal
            alpha_f = dt / (gn.speed_rate_tau_s + dt)
            self._vdot += (((vc - self._v_prev) / dt) - self._vdot) * alpha_f
            self._v_prev = vc
            # rate of the speed command (a ramp is followed, not damped against)
            self._vcmd_rate += (((self._speed_cmd - self._vcmd_prev) / dt) - self._vcmd_rate) * alpha_f
            self._vcmd_prev = self._speed_cmd
            self._vs_dot += (((vs - self._vs_prev) / dt) - self._vs_dot) * alpha_f
            self._vs_prev = vs
            if mode == FLARE:
                vs_cmd = -(max(h_wheel, 0.0) / s.flare_tau_s + s.touchdown_sink_fps)
                ev = vs_cmd - vs
                if ev < 0.0 and self._i_flare < 0.0:
                    ev_i = 0.0  # no negative wind-up (it would dive once the balloon is over)
                else:
                    ev_i = ev
                self._i_flare = _clamp(self._i_flare + gn.flare_ki_deg_per_fps_s * ev_i * dt, -15.0, 15.0)
                # feed-forward: at constant alpha the pitch change is the path-angle change
                gamma_cmd_deg = math.atan2(vs_cmd, max(gs, 1.0)) * _R2D
                law = self._flare_theta0 + gn.flare_ff * (gamma_cmd_deg - self._flare_gamma0_deg) \
                    + gn.flare_kp_deg_per_fps * ev + self._i_flare - gn.flare_kd_deg_per_fps2 * self._vs_dot
                if h_wheel <= s.hold_off_ft:
                    # hold-off: a pitch floor that creeps up (not while climbing) toward touchdown pitch
                    if self._floor_deg is None:
                        self._floor_deg = theta * _R2D
                    if vs < 0.0 and self._floor_deg < s.touchdown_pitch_deg:
                        self._floor_deg = min(self._floor_deg + s.hold_off_rate_deg_s * dt, s.touchdown_pitch_deg)
                    if self._floor_deg > law:
                        self._i_flare -= gn.flare_ki_deg_per_fps_s * ev * dt  # no wind-up under the floor
                        law = self._floor_deg
                # never below the entry attitude: a balloon is held, not dived out of
                theta_cmd_deg = _clamp(law, max(s.pitch_min_deg, min(self._flare_theta0, s.touchdown_pitch_deg)),
                                       s.max_touchdown_pitch_deg)
            else:
                ev = vc - self._speed_cmd
                lo, hi = s.pitch_min_deg, s.pitch_max_deg
                self._theta_int_deg = _clamp(self._theta_int_deg + gn.speed_ki_deg_per_kt_s * ev * dt, lo, hi)
                theta_cmd_deg = _clamp(self._theta_int_deg + gn.speed_kp_deg_per_kt * ev
                                       + gn.speed_kd_deg_per_kt_s * (self._vdot - self._vcmd_rate), lo, hi)
            elev = self._pitch_loop(theta_cmd_deg, theta, q, phi, vt, dt, k)
            self._n_ail.set_double_value(ail)
            self._n_rud.set_double_value(rud)
            self._n_elev.set_double_value(elev)
            bank_cmd_deg = phi_cmd * _R2D
        else:
            theta_cmd_deg = self._ground(t, e, gs, theta, q, phi, p, dt, vt)
            bank_cmd_deg = 0.0

        self.status = status = _new_status(GuidanceStatus)  # a GuidanceStatus(...) without the frozen __init__
        status.__dict__.update(zip(_STATUS_FIELDS, (
            t, mode, x, y, h, vc, phi * _R2D, e, s_along, z_plan, h_err, h_wheel,
            bank_cmd_deg, theta_cmd_deg, self._speed_cmd, self._drag,
        )))
        return status

    # -- pieces -----------------------------------------------------------------------
    def _gain_scale(self, kcas: float) -> float:
        """Control-power schedule ``(ref / KCAS)^2`` (1 when ``gain_schedule_kcas`` is 0)."""
        ref = self.settings.gain_schedule_kcas
        if ref <= 0.0:
            return 1.0
        return _clamp((ref / max(kcas, 1.0)) ** 2, 0.3, 1.5)

    def _pitch_loop(self, theta_cmd_deg: float, theta: float, q: float, phi: float, vt: float, dt: float,
                    k: float = 1.0) -> float:
        gn = self.settings.gains
        q_turn = G_FPS2 / vt * math.sin(phi) * math.tan(phi) * math.cos(theta)
        eth = theta_cmd_deg * _D2R - theta
        raw = k * (-gn.pitch_kp * eth + gn.pitch_kq * (q - q_turn)) + self._i_elev
        if -1.0 < raw < 1.0 or (raw >= 1.0 and eth > 0) or (raw <= -1.0 and eth < 0):
            self._i_elev = _clamp(self._i_elev - k * gn.pitch_ki * eth * dt, -1.0, 1.0)
        return _clamp(raw, -1.0, 1.0)

    def _enter_final(self, h_err: float, planned_final: bool) -> str:
        self.final_height_error_ft = h_err
        self._planned_final = planned_final
        self._drag_nominal = 1.0 if planned_final else 0.0
        self._drag = self._drag_nominal
        self._e_prev, self._e_rate = None, 0.0
        if planned_final:
            self._gear_cmd = 1.0
            self._n_gear.set_double_value(1.0)
        return FINAL_APPROACH

    def _approach_kcas(self, s_along: float, vc: float, vt_fps: float) -> float:
        """Dirty-configuration speed at ``s_along``: approach speed, or on a plan that
        budgets the final's kinetic energy, the speed of that plan (kinetic energy
        falling linearly from the final's start to the approach speed at the threshold)."""
        va = float(self.profile.approach_kt)
        path = self.path
        if path.final_energy_ft <= 0.0 or path.s_final_start is None:
            return va
        span = max(path.s_threshold - path.s_final_start, 1.0)
        frac = _clamp((path.s_threshold - s_along) / span, 0.0, 1.0)
        ratio = max(vc, 1.0) / (vt_fps / KT_TO_FPS)  # CAS / TAS here
        va_tas = va / ratio
        v_tas = math.sqrt(va_tas * va_tas + 2.0 * G_KN2_PER_FT * path.final_energy_ft * frac)
        return min(v_tas * ratio, float(self.profile.best_glide_kt))

    def _energy(self, h_err: float, h_agl_rw: float, dt: float, va: float) -> float:
        """Drag demand from the energy-height error; sets flaps, gear, speedbrake and the
        speed (``va`` is the dirty speed here); returns beta_cmd (rad)."""
        s = self.settings
        # rate of the energy error (first-order filtered difference), for the derivative term
        if self._e_prev is None:
            self._e_prev = h_err
        self._e_rate += ((h_err - self._e_prev) / dt - self._e_rate) * dt / (s.energy_rate_tau_s + dt)
        self._e_prev = h_err
        over = h_err - s.energy_deadband_ft if h_err > s.energy_deadband_ft else (
            h_err + s.energy_deadband_ft if h_err < -s.energy_deadband_ft else 0.0)
        hold = False
        if s.energy_hold_flap_lag > 0.0 and self._n_flap_pos is not None:
            lag = self._n_flap.get_double_value() / s.full_flap_cmd_norm - self._n_flap_pos.get_double_value()
            hold = (lag > s.energy_hold_flap_lag and over > 0.0) or (lag < -s.energy_hold_flap_lag and over < 0.0)
        if s.energy_ti_s > 0.0 and not hold:
            self._drag_nominal = _clamp(self._drag_nominal + over / s.energy_range_ft * dt / s.energy_ti_s,
                                        0.0, 2.0)
        target = _clamp(self._drag_nominal + (over + s.energy_td_s * self._e_rate) / s.energy_range_ft, 0.0, 2.0)
        step = s.drag_rate_per_s * dt
        self._drag += _clamp(target - self._drag, -step, step)
        d = self._drag
        flap_frac = _clamp(d, 0.0, 1.0)
        if h_agl_rw < s.config_freeze_agl_ft:
            if self._flap_frozen is None:
                self._flap_frozen = flap_frac
            flap_frac = self._flap_frozen
        self._n_flap.set_double_value(flap_frac * s.full_flap_cmd_norm)
        gear = self._gear_cmd
        if d > 0.05 or h_agl_rw < s.gear_commit_agl_ft or (not self._planned_final and h_agl_rw < s.clean_final_gear_agl_ft):
            gear = 1.0
        elif d <= 0.0 and h_agl_rw > s.gear_commit_agl_ft:
            gear = 0.0
        if gear != self._gear_cmd:
            self._gear_cmd = gear
            self._n_gear.set_double_value(gear)
        extra = _clamp(d - 1.0, 0.0, 1.0)
        if s.has_speedbrake:
            self._n_sb.set_double_value(extra)
        vb = float(self.profile.best_glide_kt)
        if s.stretch_to_best_glide:
            target_v = vb + (va - vb) * flap_frac
        else:
            target_v = va  # the plan's speed: trading height for speed when low only digs deeper
        ramp = s.speed_ramp_kt_s * dt
        self._speed_cmd += _clamp(target_v - self._speed_cmd, -ramp, ramp)
        slip_scale = _clamp((h_agl_rw - s.slip_off_agl_ft) / max(s.slip_off_agl_ft, 1.0), 0.0, 1.0)
        return extra * s.max_slip_deg * _D2R * slip_scale

    def _enter_flare(self, theta: float, gamma_deg: float) -> str:
        self._flare_theta0 = theta * _R2D
        self._flare_gamma0_deg = gamma_deg
        self._floor_deg = None
        self._i_flare = 0.0
        return FLARE

    def _enter_rollout(self, t: float, theta: float) -> str:
        self._t_touchdown = t
        self._td_theta_deg = theta * _R2D
        if self.settings.has_speedbrake:
            self._n_sb.set_double_value(1.0)
        return ROLLOUT

    def _ground(self, t: float, e: float, gs: float, theta: float, q: float, phi: float, p: float,
                dt: float, vt: float) -> float:
        s = self.settings
        gn = s.gains
        nose_down = any(n.get_double_value() > 0.5 for n in self._n_nose_wow) if self._n_nose_wow else True
        if nose_down and self._t_nose is None:
            self._t_nose = t
        # pitch: lower the nose gently, then neutral elevator once on the nose wheel;
        # after a bounce (no wheel on the ground) hold the touchdown attitude
        airborne = not nose_down and not self.main_wow()
        if airborne and self._t_nose is None:
            theta_cmd_deg = min(self._td_theta_deg, s.max_touchdown_pitch_deg)
            self._n_elev.set_double_value(self._pitch_loop(theta_cmd_deg, theta, q, 0.0, vt, dt))
        elif self._t_nose is None:
            frac = _clamp((t - self._t_touchdown) / 2.0, 0.0, 1.0)
            theta_cmd_deg = self._td_theta_deg + (s.ground_pitch_deg - self._td_theta_deg) * frac
            theta_cmd_deg = min(theta_cmd_deg, s.max_touchdown_pitch_deg)
            elev = self._pitch_loop(theta_cmd_deg, theta, q, 0.0, vt, dt)
            self._n_elev.set_double_value(max(elev, -0.3))
        else:
            theta_cmd_deg = s.ground_pitch_deg
            self._n_elev.set_double_value(s.rollout_elevator_norm)
        # centreline: heading error minus intercept angle
        cl = self.path.centreline
        psi_grid = self._n_psi.get_double_value() + self._conv
        psi_err = _wrap_pi(cl.heading_grid_deg * _D2R - psi_grid)
        r = self._n_r.get_double_value()
        cmd = _clamp(gn.ground_steer_kp * (psi_err - math.atan(e / gn.ground_l_ft)) - gn.ground_steer_kr * r, -1.0, 1.0)
        if self._n_steer is not None:
            self._n_steer.set_double_value(cmd)
        self._n_rud.set_double_value(-cmd)
        self._n_ail.set_double_value(_clamp(-gn.roll_kp * phi - gn.roll_kd * p, -1.0, 1.0))
        # brakes, with a little differential for steering
        if self._t_nose is not None and t - self._t_nose >= s.brake_delay_s:
            # taper the brakes at walking pace: a full-brake stop jerks the model onto its tail
            brake = s.brake_norm * _clamp(gs / s.brake_taper_fps, 0.3, 1.0)
            diff = 0.3 * cmd * brake
            self._n_lbrake.set_double_value(_clamp(brake - diff, 0.0, 1.0))
            self._n_rbrake.set_double_value(_clamp(brake + diff, 0.0, 1.0))
        if gs < s.stop_speed_fps:
            self.mode = STOPPED
        return theta_cmd_deg
