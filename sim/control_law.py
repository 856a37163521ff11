"""The autopilot's control law: aircraft state and path track in, commands out.

Pure computation behind a seam: :class:`AircraftState` (what the aircraft's
sensors give, read by ``sim.jsbsim_io``) and a :class:`~sim.path_following.Track`
(where it is on the plan) go in; :class:`Commands` (surface, configuration and
brake demands; ``None`` = leave as is) come out. The mode machine and every
integrator live here.

Lateral
    Bank command from the L1 law (``sim.path_following``), limited to
    ``max(|phi_plan| + margin, min_limit)``, ``phi_plan`` the plan's bank a preview ahead or,
    for a turn inside the preview the aircraft has not yet rolled into (a replan's first turn
    shorter than the preview), that turn's (the plan's bank is the air-relative one its
    trochoids are flown at: beyond it a turn needs only the true airspeed above the planned
    one, ``tan`` scaling as its square, and the cross-track correction). The roll loop's
    integral trims the steady rolling moment of a held bank; it learns only while the bank
    is not closing on the command and the aileron has room (no wind-up in the roll-in).
    Rudder holds sideslip at zero (PI on
    beta plus a yaw-rate damper about the coordinated-turn yaw rate); a commanded
    sideslip is the forward slip.
Longitudinal
    Pitch attitude inner loop (elevator PID with pitch-rate damping about the
    turn's pitch rate) under a speed-on-pitch outer loop (PID on KCAS about a
    speed reference, the derivative on the acceleration error): best-glide KCAS
    clean, approach KCAS dirty. The reference starts at the speed flown and moves
    toward the mode's speed with its acceleration bounded (``speed_ramp_kt_s``) and
    slewed (:meth:`ControlLaw._speed_reference`): with no thrust an acceleration is
    bought with path angle, and a path angle changing asks load factor, so the wing
    keeps the load factor a turn needs (measured, 1549 from t+28 at 187 KCAS: the
    speed error alone asked -10 deg of pitch at once, 0.27-0.45 g for 4 s, the turn
    flown 94-149 ft wide, then a 1.7 g pull). Stall protection (``max_alpha_deg``):
    the pitch command is at most the attitude that puts the wing at that AOA, the
    speed integral held meanwhile (not in the flare).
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
    flare_max_ft))``, vertical speed follows ``-(h_wheel / tau +
    touchdown_sink_fps)``: pitch = entry pitch + ``flare_ff`` x (path-angle
    change asked) + PI on the vertical-speed error - damping on vertical
    acceleration, never below the entry pitch (a balloon is held, not dived out
    of), at most ``max_touchdown_pitch_deg``; below ``hold_off_ft`` a pitch floor
    creeps up toward ``touchdown_pitch_deg``. Below ``decrab_ft`` the rudder
    aligns the nose with the runway (de-crab; no aileron-rudder interconnect then:
    the controls are crossed on purpose), bank limited to ``min_bank_limit_deg``
    (half of it near the ground).
Forced landing (mode ``forced``)
    A plan whose final starts below the lowest flare height (``flare_min_ft``:
    the plan of a site out of reach, its glide meeting the ground before its
    final) is flown clean down to ``gear_commit_agl_ft``, where a site may still
    come back in reach; there the only landing left is ahead: gear down, full
    flaps, the speed slewed to the approach speed, the path still followed but
    at most ``min_bank_limit_deg`` of bank (the flare's too), then the flare as
    from a final, de-crabbed along the ground track (not a runway's heading).
    Gliding on clean struck the ground at best-glide speed, gear up, often in a turn.
Ditching (a water site, :meth:`ControlLaw.set_ditching`)
    The same modes with the gear kept up, the flaps at most ``ditching_flap_norm``
    (the profile's ditching flaps) and a flare whose hold-off floor rises toward
    ``ditching_pitch_deg`` (at most ``ditching_max_pitch_deg``): wings level, nose up,
    least sink. The first contact with the water ends the flight (``sim.fly``).
Rollout
    At the first main-wheel contact: nose lowered over ``nose_lower_s``
    (touchdown attitude held after a bounce), speedbrake (ground spoilers) out,
    brakes ``brake_delay_s`` after nose-wheel contact at ``brake_norm``, rising to
    full as the ground speed decays below ``brake_full_fps`` (:func:`rollout_brake_norm`),
    eased to nothing over ``rollout_brake_ease_deg`` of pitch below the floor
    ``ground_pitch_deg - rollout_pitch_floor_deg`` (the tail rising: the mains
    unloading toward a nose-over); on the nose wheel the elevator is
    ``rollout_elevator_norm`` but never more nose-down than holds the pitch at
    that floor (PD on pitch: up elevator as the nose dives toward it);
    aileron into the wind (``rollout_crosswind_aileron * sin(beta)``) on top of
    the wings-level loop; nose-wheel steering and rudder on the centreline
    (heading error plus ``atan(cross / L_ground)``, yaw-rate damped); at rest
    below ``stop_speed_fps``.

    Why (measured on the c172p, 15 kt across KCDW 28): with neutral elevator and
    0.8 brakes at 80 ft/s the wing still flies the mains light, the pitch went to
    -14 deg on the nose wheel and one main and the downwind wingtip struck (3 of
    12 wind directions); in a quartering tailwind (less air over the elevator,
    more weight on the mains) up elevator alone still let it rock from main to
    main at -15 deg onto a wingtip. The floor with the brakes eased below it
    holds the pitch above -6 deg. Brakes that tapered to 0.24 at walking pace
    let it creep for minutes: where the rolling
    speed equals the wind's component along the body axis (a wind just behind
    the beam) JSBSim's ``alpha = atan2(w, u)`` is ill-conditioned (u, w of the
    air ~0.7, 0.1 ft/s, beta ~90 deg), its alpha rate of 30-45 rad/s puts
    ~700-1000 lb into CLadot and ~15,000 ft lb into Cmadot, and the wind-axis
    force tilted by that alpha pushes ~160-500 lb forward along the body axis
    (engine dead: thrust 0, 0 rpm); full brakes bound the friction at 0.8 x the
    mains' ~1,800 lb. That crossing
    also kicks the pitch (the alpha-rate impulse: the taper's "full-brake stop
    jerks it onto its tail", a tail strike at 0.8 held to the stop; with a
    floor at the ground attitude, no easing and no aileron, 1 of the 12, 15 deg
    behind the beam, still did). The kick is JSBSim's and remains (the model's
    alpha-rate terms, not the control law's). With this law (floor, easing,
    aileron into the wind: the crosswind technique) 20 of 20 directions stop on
    the runway without contact (8 of 8 tried without the aileron too).

Sign conventions (JSBSim standard, checked on the c172p): elevator + = nose
down, aileron + = roll right, rudder + = nose left, steer + = turn right.
"""
from __future__ import annotations

import math

from aircraft.model import G_KN2_PER_FT
from core.units import DEG_PER_RAD, FPS_PER_KT, G_FPS2, RAD_PER_DEG
from sim.autopilot_settings import AircraftSettings
from sim.path_following import MIN_SPEED_FPS, GuidedPath, Track, clamp, l1_bank_rad, wrap_pi

_D2R = RAD_PER_DEG
_R2D = DEG_PER_RAD

#: Guidance modes, in the order they are normally flown; AT_REST ends the flight. FORCED
#: (a forced landing ahead) replaces the final when the plan's final cannot be reached.
GLIDE, FINAL_APPROACH, FLARE, ROLLOUT, AT_REST = "glide", "final", "flare", "rollout", "at_rest"
FORCED = "forced"
AIRBORNE_MODES = (GLIDE, FINAL_APPROACH, FORCED, FLARE)


class AircraftState:
    """What the control law reads each tick (units in the names; angles rad, + right / nose up).

    ``wheel_agl_ft`` is the lowest main wheel's height; ``nose_wow`` is True for a
    model without nose gear; ``flap_pos_norm`` is None where the model has none.
    """

    __slots__ = ("t_s", "lat_deg", "lon_deg", "h_msl_ft", "v_north_fps", "v_east_fps", "v_down_fps", "kcas",
                 "vt_fps", "phi_rad", "theta_rad", "psi_rad", "p_rad_s", "q_rad_s", "r_rad_s", "beta_rad",
                 "wheel_agl_ft", "main_wow", "nose_wow", "flap_cmd_norm", "flap_pos_norm", "alpha_rad")


class Commands:
    """What the control law asks for this tick; ``None`` leaves a control as it is."""

    __slots__ = ("elevator", "aileron", "rudder", "flap", "gear", "speedbrake", "steer", "brake_left",
                 "brake_right")

    def __init__(self) -> None:
        self.elevator = self.aileron = self.rudder = self.flap = self.gear = None
        self.speedbrake = self.steer = self.brake_left = self.brake_right = None


class ControlLaw:
    """Mode machine and loops for one flight; see the module docstring."""

    def __init__(self, settings: AircraftSettings, profile, dt_s: float, theta0_rad: float, kcas0: float,
                 vs0_fps: float) -> None:
        self.settings = settings
        self.profile = profile
        self.dt_s = dt_s
        g = settings
        self.mode = GLIDE
        #: the mode whose laws ran in the last update (``mode`` may have moved on: at rest)
        self.tick_mode = GLIDE
        self._i_roll = 0.0
        self._rolled_turn = -1  # the plan's turn (GuidedPath.turn_id) the aircraft has rolled into
        self._i_yaw = 0.0
        self._i_elev = g.elevator_trim_norm
        self._theta_int_deg = theta0_rad * _R2D
        self._v_prev = kcas0
        self._vdot = 0.0
        #: the speed command: a reference that starts at the speed flown and is slewed toward
        #: the mode's target speed (:meth:`_speed_reference`); its rate is the acceleration asked
        self.speed_cmd_kt = float(kcas0)
        self._speed_target_kt = float(profile.best_glide_kt)
        self._accel_cmd_kt_s = 0.0
        self._target_prev_kt = self._speed_target_kt
        self._target_rate_kt_s = 0.0
        self._vs_prev = vs0_fps
        self._vs_dot = 0.0
        self.drag = 0.0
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
        #: a forced landing: the height above the runway it began at, and how high the plan's
        #: final started (below the lowest flare height: out of reach); None otherwise
        self.forced_at_ft: float | None = None
        self.forced_final_height_ft: float | None = None
        self.bank_cmd_deg = 0.0
        self.pitch_cmd_deg = 0.0
        self.ditching = False

    def set_ditching(self, on: bool) -> None:
        """Fly to a water site (gear up, ditching flaps and flare) or to a runway."""
        self.ditching = bool(on)

    def _ditching_commands(self, cmd: Commands) -> None:
        """On a water site: the gear stays up, the flaps no further than the ditching flaps."""
        s = self.settings
        if cmd.gear is not None or self._gear_cmd != 0.0:
            cmd.gear = 0.0
            self._gear_cmd = 0.0
        if cmd.flap is not None:
            cmd.flap = min(cmd.flap, s.ditching_flap_norm)

    def new_path(self, path: GuidedPath, k: int) -> None:
        """A plan was swapped in with progress at segment ``k``: a final still ahead
        of it takes the aircraft back to the glide."""
        self._rolled_turn = -1
        if self.mode == FINAL_APPROACH and path.final_start is not None and k < path.final_start:
            self.mode = GLIDE  # new plan has its final leg still ahead (the glide's target is best glide)

    def update(self, st: AircraftState, trk: Track, path: GuidedPath) -> Commands:
        s = self.settings
        gn = s.gains
        dt = self.dt_s
        cmd = Commands()
        t = st.t_s
        h = st.h_msl_ft
        gs = trk.gs_fps
        vs = -st.v_down_fps
        vc = st.kcas
        vt = max(st.vt_fps, MIN_SPEED_FPS)
        phi, theta = st.phi_rad, st.theta_rad
        p, q, r = st.p_rad_s, st.q_rad_s, st.r_rad_s
        beta = st.beta_rad
        h_wheel = st.wheel_agl_ft
        cl = path.centreline
        elev_rw = cl.elevation_ft
        j, s_along, v_ref = trk.j, trk.s_along_ft, trk.v_ref_fps
        h_err = h - trk.z_plan_ft
        h_agl_rw = h - elev_rw

        # mode transitions
        mode = self.mode
        if mode in AIRBORNE_MODES and st.main_wow:
            mode = self._enter_rollout(t, theta, cmd)
        if mode == GLIDE:
            at_final = path.final_start is not None and j >= path.final_start
            near_end = s.min_final_ft > 0 and path.s_threshold - s_along <= s.min_final_ft
            if at_final or near_end or j >= path.n_plan - 1:
                mode = self._enter_final(h_err, at_final, cmd, path.final_ratio, vc)
            elif h_agl_rw < s.gear_commit_agl_ft and final_out_of_reach(path, s.flare_min_ft):
                mode = self._enter_forced(h_agl_rw, path, cmd)
        if mode in (GLIDE, FINAL_APPROACH, FORCED) and h_wheel <= clamp(s.flare_tau_s * max(-vs, 0.0),
                                                                         s.flare_min_ft, s.flare_max_ft) and (
                mode != GLIDE or h_wheel <= s.flare_min_ft):
            # from the glide only at the lowest flare height: a plan whose final starts low
            # flies its last turn at about flare_max_ft, and flaring there (1549 t+40: 104 ft,
            # 6,751 ft before KTEB 24) ends the flight short of the final it still had
            mode = self._enter_flare(theta, math.atan2(vs, max(gs, 1.0)) * _R2D)
        self.mode = self.tick_mode = mode

        airborne = mode in AIRBORNE_MODES
        beta_cmd = 0.0
        if mode == FINAL_APPROACH:
            # total-energy height error: speed above the commanded one is height to lose too
            v_cmd_tas = vt * self.speed_cmd_kt / max(vc, 1.0)
            e_err = h_err + (vt * vt - v_cmd_tas * v_cmd_tas) / (2.0 * G_FPS2)
            beta_cmd = self._energy(e_err, h_agl_rw, dt, self._approach_kcas(path, s_along, vc, vt), st, cmd)
        elif mode == FORCED:
            # no energy to manage: slow to the approach speed for the least energy at touchdown
            # (the reference slews there, _speed_reference)
            self._speed_target_kt = float(self.profile.approach_kt)
        elif mode == GLIDE:
            self._speed_target_kt = float(self.profile.best_glide_kt)
            if s.flap_lead_s > 0.0:
                to_final = (path.s_final_start - s_along) if path.final_start is not None else math.inf
                # not when low, or on a plan that arrives short: the lead's drag costs height
                lead = (0.0 <= to_final <= s.flap_lead_s * v_ref and h_err >= -s.energy_deadband_ft
                        and path.arrival_error_ft >= -s.energy_deadband_ft)
                cmd.flap = s.flap_lead_norm * s.full_flap_cmd_norm if lead else 0.0

        if airborne:
            phi_cmd = l1_bank_rad(trk)
            # a turn inside the preview not yet rolled into (a replan's first turn, shorter
            # than the preview) sets the limit: flown, not skipped at the straight's limit;
            # once banked in it the preview's bank does (the roll-out's lead)
            margin = gn.bank_margin_deg * _D2R
            span = trk.phi_span_rad
            if trk.span_turn != self._rolled_turn and phi * span > 0.0 and abs(phi) >= abs(span) - margin:
                self._rolled_turn = trk.span_turn
            planned = abs(span) if trk.span_turn != self._rolled_turn else abs(trk.phi_plan_rad)
            lim = max(planned + margin, gn.min_bank_limit_deg * _D2R)
            decrab = mode == FLARE and h_wheel <= s.decrab_ft
            if decrab:
                lim = gn.min_bank_limit_deg * _D2R * clamp(h_wheel / max(s.flare_min_ft, 1.0), 0.5, 1.0)
            if self.forced_at_ft is not None:
                # landing ahead: wings almost level (a turn toward the path of a site out of reach
                # buys nothing and, low, strikes a wing tip: 1549 damaged, 50 deg at 450 ft)
                lim = min(lim, gn.min_bank_limit_deg * _D2R)
            lim = min(lim, gn.max_bank_deg * _D2R)
            phi_cmd = clamp(phi_cmd, -lim, lim)
            err = phi_cmd - phi
            ref = s.gain_schedule_kcas  # control-power schedule (ref / KCAS)^2, 1 without a reference
            k = 1.0 if ref <= 0.0 else clamp((ref / max(vc, 1.0)) ** 2, 0.3, 1.5)
            pd = k * (gn.roll_kp * err - gn.roll_kd * p)
            # the integral trims the steady rolling moment of a held bank (overbanking in a turn,
            # asymmetry); it learns only while the bank is not already closing on the command
            # and the aileron has room: integrating the roll-in's error (the aileron saturated,
            # the bank still tens of degrees off) wound up as much as a fifth of the aileron,
            # which then rolled the A320G 5-9 deg past a 50 deg limit and held it there
            raw = pd + self._i_roll
            if err * p <= 0.0 and (-1.0 < raw < 1.0 or raw * err < 0.0):
                self._i_roll = clamp(self._i_roll + gn.roll_ki * err * dt, -gn.roll_i_limit, gn.roll_i_limit)
            ail = clamp(pd + self._i_roll, -1.0, 1.0)  # ki not scheduled
            # yaw
            r_turn = G_FPS2 / vt * math.sin(phi) * math.cos(theta)
            if decrab:
                # the nose along the runway, or landing ahead along the way the aircraft goes
                # (the runway's heading there yawed the A320G 20 deg and put a wing tip down)
                along = math.atan2(trk.vx_fps, trk.vy_fps) if self.forced_at_ft is not None else \
                    cl.heading_grid_deg * _D2R
                psi_err = wrap_pi(along - trk.psi_grid_rad)
                b_err = psi_err  # as if beta_cmd = beta - psi_err: rudder aligns the nose (de-crab)
                r_turn = 0.0
            else:
                b_err = beta - beta_cmd
            self._i_yaw = clamp(self._i_yaw - k * gn.beta_ki * b_err * dt, -gn.yaw_i_limit, gn.yaw_i_limit)
            # the de-crab is cross-controlled (wing into the wind, nose along the runway):
            # no adverse-yaw interconnect, which would turn the nose back into the crab
            ff = 0.0 if decrab else gn.aileron_rudder_ff
            rud = clamp(k * (-gn.beta_kp * b_err + gn.yaw_kr * (r - r_turn)) + self._i_yaw
                        - ff * ail, -1.0, 1.0)
            # longitudinal
            alpha_f = dt / (gn.speed_rate_tau_s + dt)
            self._vdot += (((vc - self._v_prev) / dt) - self._vdot) * alpha_f
            self._v_prev = vc
            self._vs_dot += (((vs - self._vs_prev) / dt) - self._vs_dot) * alpha_f
            self._vs_prev = vs
            if mode == FLARE:
                theta_cmd_deg = self._flare_pitch_deg(theta, vs, gs, h_wheel, dt)
            else:
                a_cmd = self._speed_reference(vt, dt, mode == GLIDE,
                                              0.0 if mode == GLIDE else float(self.profile.approach_kt))
                ev = vc - self.speed_cmd_kt
                lo, hi = s.pitch_min_deg, s.pitch_max_deg
                theta_int = self._theta_int_deg
                self._theta_int_deg = clamp(theta_int + gn.speed_ki_deg_per_kt_s * ev * dt, lo, hi)
                # the speed command is a reference whose acceleration is bounded and slewed
                # (_speed_reference): the pitch follows it, error and acceleration error
                theta_cmd_deg = clamp(self._theta_int_deg + gn.speed_kp_deg_per_kt * ev
                                      + gn.speed_kd_deg_per_kt_s * (self._vdot - a_cmd), lo, hi)
                if s.max_alpha_deg > 0.0:
                    # stall protection: the attitude asked for is at most the one that puts the
                    # wing at max_alpha_deg (the attitude loop then holds the AOA); the speed
                    # integral, which would pitch up further, holds meanwhile
                    cap_deg = (theta + (s.max_alpha_deg * _D2R - st.alpha_rad)) * _R2D
                    if theta_cmd_deg > cap_deg:
                        theta_cmd_deg = cap_deg
                        if ev > 0.0:
                            self._theta_int_deg = theta_int
            cmd.elevator = self._pitch_loop(theta_cmd_deg, theta, q, phi, vt, dt, k)
            cmd.aileron = ail
            cmd.rudder = rud
            bank_cmd_deg = phi_cmd * _R2D
        else:
            theta_cmd_deg = self._ground(st, trk, path, gs, theta, q, phi, p, dt, vt, cmd)
            bank_cmd_deg = 0.0
        self.bank_cmd_deg = bank_cmd_deg
        self.pitch_cmd_deg = theta_cmd_deg
        if self.ditching:
            self._ditching_commands(cmd)
        return cmd

    # -- pieces -----------------------------------------------------------------------
    def _speed_reference(self, vt_fps: float, dt: float, pull_limited: bool, floor_kt: float = 0.0) -> float:
        """Slew the speed command toward its target; returns the acceleration asked (kt/s).

        At most ``speed_ramp_kt_s`` either way, following a moving target (the final's
        speeds) at its rate. With no thrust the acceleration is bought with path angle
        (``a / g``), and a path angle changing at ``dgamma/dt`` asks ``V dgamma/dt / g`` of
        normal load factor: the acceleration asked therefore rises at most at the jerk
        ``speed_dn_g g^2 / V``, so neither the start of a speed-up nor the end of a
        slow-down unloads the wing (below the load factor a turn needs; before the flare,
        a push-over into a sink); the arrival is planned for (``a^2 <= 2 j |dV|``).
        Falling (a pull) it is limited alike where ``pull_limited`` (the glide's capture of
        best glide), else not: the final's speeds move with the plan from its start, and
        following them late costs the plan's energy, while a pull keeps the load factor;
        a slow-down eases onto ``floor_kt`` (the lowest the target goes: approach speed) as
        onto a target, so that a target stopping there is not passed."""
        s = self.settings
        j = s.gains.speed_dn_g * G_FPS2 * G_FPS2 / vt_fps / FPS_PER_KT  # kt/s^2
        target = self._speed_target_kt
        rate = self._target_rate_kt_s
        # the target's own rate (a step of it, a mode's new target, counts at most as the ramp)
        moved = clamp((target - self._target_prev_kt) / dt, -s.speed_ramp_kt_s, s.speed_ramp_kt_s)
        self._target_rate_kt_s = rate = rate + (moved - rate) * dt / (s.gains.speed_rate_tau_s + dt)
        self._target_prev_kt = target
        dv = target - self.speed_cmd_kt
        a_des = clamp(rate + math.copysign(min(math.sqrt(2.0 * j * abs(dv)), abs(dv) / s.gains.speed_rate_tau_s), dv),
                      -s.speed_ramp_kt_s, s.speed_ramp_kt_s)
        if floor_kt > 0.0:
            a_des = max(a_des, -math.sqrt(2.0 * j * max(self.speed_cmd_kt - floor_kt, 0.0)))
        a = self._accel_cmd_kt_s
        a = min(a_des, a + j * dt)
        if pull_limited:
            a = max(a, self._accel_cmd_kt_s - j * dt)
        self.speed_cmd_kt += a * dt
        self._accel_cmd_kt_s = a
        return a

    def _flare_pitch_deg(self, theta: float, vs: float, gs: float, h_wheel: float, dt: float) -> float:
        s = self.settings
        gn = s.gains
        td_pitch, max_pitch = ((s.ditching_pitch_deg, s.ditching_max_pitch_deg) if self.ditching
                               else (s.touchdown_pitch_deg, s.max_touchdown_pitch_deg))
        vs_cmd = -(max(h_wheel, 0.0) / s.flare_tau_s + s.touchdown_sink_fps)
        ev = vs_cmd - vs
        if ev < 0.0 and self._i_flare < 0.0:
            ev_i = 0.0  # no negative wind-up (it would dive once the balloon is over)
        else:
            ev_i = ev
        self._i_flare = clamp(self._i_flare + gn.flare_ki_deg_per_fps_s * ev_i * dt,
                              -gn.flare_i_limit_deg, gn.flare_i_limit_deg)
        # feed-forward: at constant alpha the pitch change is the path-angle change
        gamma_cmd_deg = math.atan2(vs_cmd, max(gs, 1.0)) * _R2D
        law = self._flare_theta0 + gn.flare_ff * (gamma_cmd_deg - self._flare_gamma0_deg) \
            + gn.flare_kp_deg_per_fps * ev + self._i_flare - gn.flare_kd_deg_per_fps2 * self._vs_dot
        if h_wheel <= s.hold_off_ft:
            # hold-off: a pitch floor that creeps up (not while climbing) toward touchdown pitch
            if self._floor_deg is None:
                self._floor_deg = theta * _R2D
            if vs < 0.0 and self._floor_deg < td_pitch:
                self._floor_deg = min(self._floor_deg + s.hold_off_rate_deg_s * dt, td_pitch)
            if self._floor_deg > law:
                self._i_flare -= gn.flare_ki_deg_per_fps_s * ev * dt  # no wind-up under the floor
                law = self._floor_deg
        # never below the entry attitude: a balloon is held, not dived out of
        return clamp(law, max(s.pitch_min_deg, min(self._flare_theta0, td_pitch)), max_pitch)

    def _pitch_loop(self, theta_cmd_deg: float, theta: float, q: float, phi: float, vt: float, dt: float,
                    k: float = 1.0) -> float:
        gn = self.settings.gains
        q_turn = G_FPS2 / vt * math.sin(phi) * math.tan(phi) * math.cos(theta)
        eth = theta_cmd_deg * _D2R - theta
        raw = k * (-gn.pitch_kp * eth + gn.pitch_kq * (q - q_turn)) + self._i_elev
        if -1.0 < raw < 1.0 or (raw >= 1.0 and eth > 0) or (raw <= -1.0 and eth < 0):
            self._i_elev = clamp(self._i_elev - k * gn.pitch_ki * eth * dt, -1.0, 1.0)
        return clamp(raw, -1.0, 1.0)

    def _enter_final(self, h_err: float, planned_final: bool, cmd: Commands, final_ratio: float = 0.0,
                     kcas: float | None = None) -> str:
        """The final begins: gear down on a planned final, the drag demand of its planned
        ratio (gear and full flaps for the nominal one). The speed command starts from
        the speed flown when that is slower than the glide's (a straight-in final from a
        slow start must not dive to best glide first)."""
        self.final_height_error_ft = h_err
        if kcas is not None and kcas < self.speed_cmd_kt:
            self.speed_cmd_kt = float(kcas)
            self._accel_cmd_kt_s = min(self._accel_cmd_kt_s, 0.0)
        self._planned_final = planned_final
        if not planned_final:
            self._drag_nominal = 0.0
        else:
            self._drag_nominal = self.settings.drag_for_ratio(final_ratio) if final_ratio > 0.0 else 1.0
        self.drag = self._drag_nominal
        self._e_prev, self._e_rate = None, 0.0
        if planned_final:
            self._gear_cmd = 1.0
            cmd.gear = 1.0
        return FINAL_APPROACH

    def _enter_forced(self, h_agl_rw: float, path: GuidedPath, cmd: Commands) -> str:
        """The plan's final is out of reach (see :func:`final_out_of_reach`): land ahead, gear
        down and full flaps now, so the touchdown is on the wheels at the approach speed."""
        self.forced_at_ft = h_agl_rw
        self.forced_final_height_ft = final_start_height_ft(path)
        self._gear_cmd = 1.0
        cmd.gear = 1.0
        cmd.flap = self.settings.full_flap_cmd_norm
        return FORCED

    def _approach_kcas(self, path: GuidedPath, s_along: float, vc: float, vt_fps: float) -> float:
        """Dirty-configuration speed at ``s_along``: approach speed, or on a plan that
        budgets the final's kinetic energy, the speed of that plan (kinetic energy
        falling linearly from the final's start to the approach speed at the threshold)."""
        va = float(self.profile.approach_kt)
        if path.final_energy_ft <= 0.0 or path.s_final_start is None:
            return va
        span = max(path.s_threshold - path.s_final_start, 1.0)
        frac = clamp((path.s_threshold - s_along) / span, 0.0, 1.0)
        ratio = max(vc, 1.0) / (vt_fps / FPS_PER_KT)  # CAS / TAS here
        va_tas = va / ratio
        v_tas = math.sqrt(va_tas * va_tas + 2.0 * G_KN2_PER_FT * path.final_energy_ft * frac)
        return min(v_tas * ratio, float(self.profile.best_glide_kt))

    def _energy(self, h_err: float, h_agl_rw: float, dt: float, va: float, st: AircraftState,
                cmd: Commands) -> float:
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
        if s.energy_hold_flap_lag > 0.0 and st.flap_pos_norm is not None:
            lag = st.flap_cmd_norm / s.full_flap_cmd_norm - st.flap_pos_norm
            hold = (lag > s.energy_hold_flap_lag and over > 0.0) or (lag < -s.energy_hold_flap_lag and over < 0.0)
        if s.energy_ti_s > 0.0 and not hold:
            self._drag_nominal = clamp(self._drag_nominal + over / s.energy_range_ft * dt / s.energy_ti_s,
                                       0.0, 2.0)
        target = clamp(self._drag_nominal + (over + s.energy_td_s * self._e_rate) / s.energy_range_ft, 0.0, 2.0)
        step = s.drag_rate_per_s * dt
        self.drag += clamp(target - self.drag, -step, step)
        d = self.drag
        flap_frac = clamp(d, 0.0, 1.0)
        if h_agl_rw < s.config_freeze_agl_ft:
            if self._flap_frozen is None:
                self._flap_frozen = flap_frac
            flap_frac = self._flap_frozen
        cmd.flap = flap_frac * s.full_flap_cmd_norm
        gear = self._gear_cmd
        if d > s.gear_drag_demand or h_agl_rw < s.gear_commit_agl_ft or (
                not self._planned_final and h_agl_rw < s.clean_final_gear_agl_ft):
            gear = 1.0
        elif d <= 0.0 and h_agl_rw > s.gear_commit_agl_ft:
            gear = 0.0
        if gear != self._gear_cmd:
            self._gear_cmd = gear
            cmd.gear = gear
        extra = clamp(d - 1.0, 0.0, 1.0)
        if s.has_speedbrake:
            cmd.speedbrake = extra
        vb = float(self.profile.best_glide_kt)
        if s.stretch_to_best_glide:
            target_v = vb + (va - vb) * flap_frac
        else:
            target_v = va  # the plan's speed: trading height for speed when low only digs deeper
        self._speed_target_kt = target_v  # slewed by _speed_reference
        slip_scale = clamp((h_agl_rw - s.slip_off_agl_ft) / max(s.slip_off_agl_ft, 1.0), 0.0, 1.0)
        return extra * s.max_slip_deg * _D2R * slip_scale

    def _enter_flare(self, theta: float, gamma_deg: float) -> str:
        self._flare_theta0 = theta * _R2D
        self._flare_gamma0_deg = gamma_deg
        self._floor_deg = None
        self._i_flare = 0.0
        return FLARE

    def _enter_rollout(self, t: float, theta: float, cmd: Commands) -> str:
        self._t_touchdown = t
        self._td_theta_deg = theta * _R2D
        if self.settings.has_speedbrake:
            cmd.speedbrake = 1.0
        return ROLLOUT

    def _ground(self, st: AircraftState, trk: Track, path: GuidedPath, gs: float, theta: float, q: float,
                phi: float, p: float, dt: float, vt: float, cmd: Commands) -> float:
        s = self.settings
        gn = s.gains
        t = st.t_s
        e = trk.e_ft
        nose_down = st.nose_wow
        if nose_down and self._t_nose is None:
            self._t_nose = t
        # pitch: lower the nose gently, then neutral elevator once on the nose wheel;
        # after a bounce (no wheel on the ground) hold the touchdown attitude
        airborne = not nose_down and not st.main_wow
        if airborne and self._t_nose is None:
            theta_cmd_deg = min(self._td_theta_deg, s.max_touchdown_pitch_deg)
            cmd.elevator = self._pitch_loop(theta_cmd_deg, theta, q, 0.0, vt, dt)
        elif self._t_nose is None:
            frac = clamp((t - self._t_touchdown) / s.nose_lower_s, 0.0, 1.0)
            theta_cmd_deg = self._td_theta_deg + (s.ground_pitch_deg - self._td_theta_deg) * frac
            theta_cmd_deg = min(theta_cmd_deg, s.max_touchdown_pitch_deg)
            elev = self._pitch_loop(theta_cmd_deg, theta, q, 0.0, vt, dt)
            cmd.elevator = max(elev, s.nose_lower_elevator_min)
        else:
            theta_cmd_deg = s.ground_pitch_deg
            elev = s.rollout_elevator_norm
            if s.rollout_pitch_floor_deg is not None:
                # up elevator where the pitch falls below the floor or dives toward it (+ = nose down)
                floor_rad = (s.ground_pitch_deg - s.rollout_pitch_floor_deg) * _D2R
                elev = min(elev, gn.pitch_kp * (theta - floor_rad) + gn.pitch_kq * q)
            cmd.elevator = clamp(elev, -1.0, 1.0)
        # centreline: heading error minus intercept angle
        cl = path.centreline
        psi_err = wrap_pi(cl.heading_grid_deg * _D2R - trk.psi_grid_rad)
        steer = clamp(gn.ground_steer_kp * (psi_err - math.atan(e / gn.ground_l_ft)) - gn.ground_steer_kr * st.r_rad_s,
                      -1.0, 1.0)
        cmd.steer = steer
        cmd.rudder = -steer
        cmd.aileron = clamp(-gn.roll_kp * phi - gn.roll_kd * p + s.rollout_crosswind_aileron * math.sin(st.beta_rad),
                            -1.0, 1.0)
        # brakes, with a little differential for steering
        if self._t_nose is not None and t - self._t_nose >= s.brake_delay_s:
            brake = rollout_brake_norm(gs, s.brake_norm, s.brake_full_fps)
            if s.rollout_pitch_floor_deg is not None and s.rollout_brake_ease_deg > 0.0:
                below_deg = s.ground_pitch_deg - s.rollout_pitch_floor_deg - theta * _R2D
                brake *= clamp(1.0 - below_deg / s.rollout_brake_ease_deg, 0.0, 1.0)
            diff = s.brake_steer_diff * steer * brake
            cmd.brake_left = clamp(brake - diff, 0.0, 1.0)
            cmd.brake_right = clamp(brake + diff, 0.0, 1.0)
        if gs < s.stop_speed_fps:
            self.mode = AT_REST
        return theta_cmd_deg


def final_start_height_ft(path: GuidedPath) -> float | None:
    """How high above the runway the plan's final starts (None: no final leg)."""
    k = path.final_start
    return None if k is None else path.z[k] - path.centreline.elevation_ft


def final_out_of_reach(path: GuidedPath, flare_min_ft: float) -> bool:
    """True when the plan's final starts below the lowest height a flare begins from (the
    plan of a site out of reach: its glide meets the ground before its final): the ground
    comes first, and the only landing left is ahead. A plan without a final is never."""
    h_ft = final_start_height_ft(path)
    return h_ft is not None and h_ft < flare_min_ft


def rollout_brake_norm(gs_fps: float, brake_norm: float, full_fps: float) -> float:
    """The rollout's brake demand at ground speed ``gs_fps``: ``brake_norm`` at speed, rising
    linearly to full (1) as the speed decays below ``full_fps`` (0: ``brake_norm`` throughout)."""
    if full_fps <= 0.0:
        return brake_norm
    return brake_norm + (1.0 - brake_norm) * clamp(1.0 - gs_fps / full_fps, 0.0, 1.0)
