"""Autopilot settings: control gains and per-aircraft tuning tables.

Per-aircraft settings are an :class:`AircraftSettings`, keyed by the aircraft's
one name (its JSBSim model): :data:`AIRCRAFT_SETTINGS` holds the c172p (tuned
and tested) and the A320G (tuned on straight-in approaches; contact units named
explicitly because the model declares its airframe points as BOGEY units). What
each setting does is told in ``sim.control_law``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field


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
    #: the speed command's acceleration changes at most at the jerk that asks this much normal
    #: load factor (g) of the path-angle change buying it (sim.control_law._speed_reference)
    speed_dn_g: float = 0.1
    # flare: theta_cmd = theta_flare + kp * (vs_cmd - vs) + ki * integral (deg, fps)
    flare_kp_deg_per_fps: float = 1.5
    flare_ki_deg_per_fps_s: float = 1.5
    flare_kd_deg_per_fps2: float = 0.3  # vertical-acceleration damping (balloon)
    flare_ff: float = 1.0  # pitch feed-forward = flare_ff * (path-angle command - path angle at flare entry)
    # ground: steer = kp * (heading error - atan(cross / L_ground)) (norm per rad)
    ground_steer_kp: float = 1.5
    ground_steer_kr: float = 0.5
    ground_l_ft: float = 150.0
    # integrator clamps (aileron, rudder: surface fraction; flare: deg of pitch)
    roll_i_limit: float = 0.3
    yaw_i_limit: float = 0.5
    flare_i_limit_deg: float = 15.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f"gains.{name} must be a finite number >= 0, got {value!r}")
        if (self.l1_period_s <= 0 or self.l1_damping <= 0 or self.ground_l_ft <= 0 or self.speed_rate_tau_s <= 0
                or self.speed_dn_g <= 0):
            raise ValueError("gains.l1_period_s, l1_damping, ground_l_ft, speed_rate_tau_s and speed_dn_g must be > 0")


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
    speed_ramp_kt_s: float = 1.0  # the speed command's acceleration limit (kt/s), in the glide and the final
    config_freeze_agl_ft: float = 150.0
    slip_off_agl_ft: float = 40.0
    gear_commit_agl_ft: float = 500.0  # retractable gear always down below this
    gear_drag_demand: float = 0.05  # on the final, a drag demand above this puts the gear down
    clean_final_gear_agl_ft: float = 600.0  # plan without FINAL: gear down here
    min_final_ft: float = 0.0  # no FINAL in the plan: final mode this far from the threshold
    threshold_crossing_ft: float = 0.0  # the final is flown to cross the threshold this high (aim point past it)
    #: (drag demand, energy glide ratio) at approach speed, drag demand rising: guidance
    #: starts a final planned at another than the nominal ratio at the demand that flies
    #: it (measured: ``python -m aircraft.calibrate --final-range``, aircraft/figures.md)
    final_drag_map: tuple[tuple[float, float], ...] = ()
    #: flaps start out to ``flap_lead_norm`` this long (at the ground speed) before the planned final,
    #: so that slow flaps give the final its drag from its start (0: configure at the final)
    flap_lead_s: float = 0.0
    flap_lead_norm: float = 0.5
    flare_min_ft: float = 8.0
    flare_max_ft: float = 40.0
    flare_tau_s: float = 2.5
    decrab_ft: float = 15.0  # main-wheel height below which the rudder aligns the nose with the runway
    touchdown_sink_fps: float = 1.5
    #: stall protection in the glide and the final (not the flare): the pitch command is
    #: capped where the AOA would pass this (0: off); a margin below the model's CLmax AOA
    max_alpha_deg: float = 0.0
    pitch_min_deg: float = -15.0
    pitch_max_deg: float = 15.0
    max_touchdown_pitch_deg: float = 9.0
    touchdown_pitch_deg: float = 7.0  # hold-off: pitch floor creeps up to this near the ground
    hold_off_ft: float = 3.0
    hold_off_rate_deg_s: float = 1.5
    rollout_elevator_norm: float = 0.0  # elevator held on the nose wheel (negative = aft)
    nose_lower_s: float = 2.0  # after main-wheel contact the pitch is lowered to ground_pitch_deg over this
    nose_lower_elevator_min: float = -0.3  # ... with at most this much up elevator (negative = aft)
    ground_pitch_deg: float = 0.0
    brake_norm: float = 0.8  # brakes at high speed (after brake_delay_s on the nose wheel)
    brake_delay_s: float = 1.0
    #: below this ground speed the brakes rise linearly from brake_norm to full at rest
    brake_full_fps: float = 30.0
    #: the ground attitude's floor on the rollout: up elevator (pitch_kp, pitch_kq) keeps the
    #: pitch from falling more than this below ground_pitch_deg (the nose wheel carries, the
    #: mains keep their load under braking); None: the fixed rollout_elevator_norm, no easing
    rollout_pitch_floor_deg: float | None = 2.0
    #: ... and the brakes eased to nothing over this much pitch below that floor (the mains
    #: unloading: the nose-over a pilot feels in the tail rising); 0: not eased
    rollout_brake_ease_deg: float = 5.0
    #: aileron into the wind on the ground: this times sin(sideslip) (full at a beam wind)
    rollout_crosswind_aileron: float = 1.0
    brake_steer_diff: float = 0.3  # differential brake per unit of steering command
    stop_speed_fps: float = 1.5
    elevator_trim_norm: float = 0.0  # initial elevator integrator (glide trim guess)
    gain_schedule_kcas: float = 0.0  # > 0: inner-loop gains (not roll ki) scaled by (this / KCAS)^2, 0.3..1.5
    steer_property: str | None = "fcs/steer-cmd-norm"
    main_gear_units: tuple[int, ...] | None = None  # None: read from the model
    nose_gear_units: tuple[int, ...] | None = None  # with main_gear_units: all other units are airframe
    #: ditching on a water site: gear up, flaps at most this (command norm), the flare's
    #: hold-off floor toward ``ditching_pitch_deg``, the pitch at most ``ditching_max_pitch_deg``
    ditching_flap_norm: float = 1.0
    ditching_pitch_deg: float = 10.0
    ditching_max_pitch_deg: float = 11.0

    def __post_init__(self) -> None:
        if not isinstance(self.gains, Gains):
            raise ValueError(f"gains must be a Gains value, got {self.gains!r}")
        for name, value in self.__dict__.items():
            if name in ("model", "gains", "has_speedbrake", "stretch_to_best_glide", "steer_property", "main_gear_units", "nose_gear_units",
                        "elevator_trim_norm", "pitch_min_deg", "ground_pitch_deg",
                        "rollout_elevator_norm", "nose_lower_elevator_min", "final_drag_map",
                        "rollout_pitch_floor_deg"):
                continue
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f"settings.{name} must be a finite number >= 0, got {value!r}")
        if self.speed_ramp_kt_s <= 0.0:
            raise ValueError(f"speed_ramp_kt_s must be > 0 (the speed command's acceleration), got {self.speed_ramp_kt_s!r}")
        if not 0.0 < self.full_flap_cmd_norm <= 1.0:
            raise ValueError(f"full_flap_cmd_norm must be in (0, 1], got {self.full_flap_cmd_norm!r}")
        if not self.pitch_min_deg < self.ground_pitch_deg < self.pitch_max_deg:
            raise ValueError("pitch_min_deg < ground_pitch_deg < pitch_max_deg required")
        m = self.final_drag_map
        if m and not (all(0.0 <= d <= 2.0 and r > 0.0 for d, r in m)
                      and all(d1 < d2 and r1 > r2 for (d1, r1), (d2, r2) in zip(m, m[1:]))):
            raise ValueError("final_drag_map: (drag demand in [0, 2], glide ratio > 0) pairs, demand rising "
                             f"and ratio falling, got {m!r}")

    def drag_for_ratio(self, ratio: float) -> float:
        """The drag demand that flies the final at glide ratio ``ratio`` (linear in
        :attr:`final_drag_map`, held at its ends); 1.0 (gear and full flaps) without a map."""
        m = self.final_drag_map
        if not m:
            return 1.0
        if ratio >= m[0][1]:
            return m[0][0]
        for (d1, r1), (d2, r2) in zip(m, m[1:]):
            if ratio >= r2:
                return d1 + (d2 - d1) * (r1 - ratio) / (r1 - r2)
        return m[-1][0]


AIRCRAFT_SETTINGS: dict[str, AircraftSettings] = {
    "c172p": AircraftSettings(
        model="c172p", elevator_trim_norm=-0.15, config_freeze_agl_ft=60.0,
        max_alpha_deg=14.0,  # CLmax at 16 deg (c172p.xml, CLwbh)
        final_drag_map=((0.0, 8.35), (0.25, 7.97), (0.5, 7.52), (0.75, 7.36), (1.0, 7.13), (1.25, 6.74),
                        (1.5, 6.38), (1.75, 6.06), (2.0, 5.77)),  # 60 KCAS; above 1: the forward slip
    ),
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
        final_drag_map=((0.25, 11.21), (0.5, 10.55), (0.75, 9.69), (1.0, 8.97), (1.25, 8.61), (1.5, 8.28),
                        (1.75, 7.97), (2.0, 7.68)),  # 140 KCAS; above 1: the speedbrake
        flap_lead_s=15.0,  # its flaps take 24 s to full, most of the drag in the last 10 s
        flare_min_ft=25.0,
        flare_max_ft=100.0,
        flare_tau_s=4.0,
        decrab_ft=15.0,  # lower de-crabs drift less: 20 kt across, touchdown cross -4.7 ft (25 ft: -11.5)
        touchdown_pitch_deg=5.5,
        hold_off_ft=8.0,
        touchdown_sink_fps=2.0,
        max_alpha_deg=14.0,  # clean CLmax 1.55 at 16 deg, slats 19.5 deg (A320G.xml, aero/cl-total)
        pitch_min_deg=-10.0,
        pitch_max_deg=15.0,
        max_touchdown_pitch_deg=9.0,
        ground_pitch_deg=0.0,
        brake_norm=0.6,
        brake_delay_s=2.0,
        main_gear_units=(1, 2),
        ditching_flap_norm=0.375,  # flaps 2 (15 of 40 deg), as 1549 had
        nose_gear_units=(0,),  # units 3-8 (tail, nacelles, wingtips, forward fuselage) are airframe points
    ),
}


def settings_for(model: str) -> AircraftSettings:
    try:
        return AIRCRAFT_SETTINGS[model]
    except KeyError:
        raise ValueError(f"no autopilot settings for model {model!r}; known: {', '.join(sorted(AIRCRAFT_SETTINGS))}"
                         " (pass an AircraftSettings)") from None
