"""The DDDAS loop, on one screen:

    observe (sim.fly.Flight.step) -> gate (refinement.gate) -> estimate (refinement)
    -> model (aircraft.model) -> plan (planner.plan) -> select (planner.selection)
    -> retarget (Flight.retarget) -> step

Each cycle (``replan_period_s`` of simulated time): the flight advances, the
sensor samples taken meanwhile are filtered and, where the steadiness gate lets
them through, fed to the stable-window estimator; an accepted ``g0`` updates the
glide model (when refinement is on); the planner replans from the current state
to every site and bank and ranks; the selector keeps or switches the plan and
guidance follows it. With no site reachable the loop says so at once and flies
the closest miss (energy to spare before a deficit, ``planner.plan.miss_key``); a plan
reachable only with its final below the least final height (``planner.trajectory``,
"The least final height"; the floor is the guidance's highest flare height) is announced
once (``low_final``). Once the aircraft is on its dirty
final (or flaring, rolling out) the plan is frozen: the planner's clean-glide
model no longer describes what is flown.
"""
from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from threadpoolctl import threadpool_limits

from core.geo import LocalFrame
from core.units import FPS_PER_KT
from planner.path import Pose
from planner.plan import PlanSet, low_final_text, plan_from_pose, site_pose
from planner.selection import Decision, PlanSelector, Progress, SelectionSettings
from planner.trajectory import final_energy_ft
from planner.uncertainty import RANK_SUCCESS, rank_by_success
from planner.suitability import exclusion_note, unsuitable_reason
from refinement import AltitudeAirspeedFilter
from refinement.estimator import PAPER
from refinement.gate import SpeedBandGate, SteadinessGate
from refinement.air_energy import AirEnergy
from refinement.wind import WindEstimate, WindEstimator, nav_airspeed_kt
from aircraft.energy import kinetic_height_ft
from core.atmosphere import planning_tas_kt
from sim.autopilot_settings import settings_for
from sim.fly import Flight, Observation, runway_of
from sim.guidance import AIRBORNE_MODES, FORCED, GLIDE
from sim.outcomes import CRASHED, DITCHED, INTERRUPTED, LANDED, NO_REACHABLE_SITE, STOPPED, TOUCHED_DOWN
from sim.off_airport import OffAirportDecision
from sim.outputs import DeferSigint
from sim.recording import FlightRecorder
from sim.scenario import Scenario
from sim.setup import make_estimator, screen_sites, sensor_filter, sensor_tap, session_config, wind_params
from sim.summary import DitchingSummary, RunSummary, TouchdownSummary, wind_flown

#: Seconds of simulated time between progress lines.
PROGRESS_PERIOD_S = 30.0
#: A g0_update event when the model's g0 moved this fraction from the last one announced
#: (the model follows every accepted estimate; the events say when it changed).
G0_EVENT_FRACTION = 0.005


@dataclass(frozen=True)
class LoopEvent:
    t_s: float
    kind: str
    text: str


@dataclass
class LoopLog:
    """What a run did, cycle by cycle (plain data, for the summary and tests)."""

    g0_estimates: list[tuple[float, float]] = field(default_factory=list)
    g0_standard_errors: list[tuple[float, float]] = field(default_factory=list)
    g_hat: list[tuple[float, float]] = field(default_factory=list)
    events: list[LoopEvent] = field(default_factory=list)
    replans: int = 0
    plan_switches: int = 0
    chosen: list[tuple[float, str, float, bool]] = field(default_factory=list)  # t, site, bank, reachable
    first_no_reachable_s: float | None = None
    #: the closest miss announced then: its height deficit and where its path meets the runway's elevation
    no_reachable_deficit_ft: float | None = None
    no_reachable_shortfall_ft: float | None = None
    #: (t, reachable) each time the plan being flown changed from reachable to not or back
    reachability: list[tuple[float, bool]] = field(default_factory=list)
    #: the first plan flown that is reachable only with its final below the least final
    #: height: when, and how high above the threshold its final starts
    low_final_s: float | None = None
    low_final_height_ft: float | None = None


class ClosedLoop:
    """One closed-loop run of a scenario; :meth:`run` flies it to the end."""

    def __init__(self, scenario: Scenario, *, recorder: FlightRecorder | None = None,
                 progress: Callable[[str], None] | None = None) -> None:
        self.scenario = scenario
        self.profile = scenario.profile
        self.sites, self.excluded = screen_sites(scenario)
        self.frame = LocalFrame(scenario.lat_deg, scenario.lon_deg, 0.0)
        self.targets = [(s, site_pose(self.frame, s)) for s in self.sites]
        self._mean_elevation_ft = sum(s.elevation_ft for s in self.sites) / len(self.sites)
        self._final_energy_ft = self._final_energy(scenario)
        # a final cannot start below the height the flare begins from (the guidance's, at most)
        self._flare_ft = settings_for(session_config(scenario, self.sites[0].elevation_ft).model).flare_max_ft
        prior = scenario.g0_prior or self.profile.g0
        dirty = scenario.dirty_g or self.profile.dirty_g
        self.prior_model = self.profile.glide_model(prior, dirty)
        self.model = self.prior_model
        self._announced_g0 = self.prior_model.g0  # the g0 the last g0_update event said
        self._g0_sd = scenario.g0_prior_sd or self.profile.g0_sd  # the model's g0 uncertainty (rank_by success)
        self.recorder = recorder
        self.progress = progress or (lambda _msg: None)
        self.log = LoopLog()
        self.estimator = make_estimator(scenario, self.prior_model)
        self._raw = scenario.estimator != PAPER  # the compensated estimator reads raw sensors
        self.filter = AltitudeAirspeedFilter(sensor_filter(scenario.sensors)) \
            if scenario.filter and not self._raw else None
        if not self._raw:
            self.gate = SteadinessGate(scenario.gate, self.profile.best_glide_kt, scenario.eta_s + scenario.omega_s,
                                       scenario.sensors.rate_hz)
        else:
            self.gate = SpeedBandGate(self.profile.best_glide_kt, self.profile.glide_band_kt)
        # first plan, from the start state, picks the runway and the terrain elevation
        start = Pose(*self.frame.to_local(scenario.lat_deg, scenario.lon_deg, scenario.alt_ft)[:2], scenario.alt_ft,
                     self.frame.true_to_grid_deg(scenario.lat_deg, scenario.lon_deg, scenario.heading_deg))
        self.off_airport = OffAirportDecision()
        self.wind = WindEstimator(wind_params(scenario.sensors))  # wind from the navigation sensors
        if self._raw:
            self.estimator.attach_wind(self.wind)  # the energy's air velocity: GNSS less the smoothed wind
        self.air_energy = AirEnergy()  # the energy height the drag dissipates, shear included
        self._energy_ft: dict[float, float] = {}  # this cycle's samples: t_s -> air energy height
        self.planning_wind: WindEstimate | None = None  # the wind estimate the planner last used
        start_tas = planning_tas_kt(scenario.kcas, min(max(scenario.alt_ft, 0.0), 40000.0))
        # the session exists once a flight does: built on a still-air plan (it picks the terrain
        # elevation); when the navigation system's reading at the start gives a wind to plan in,
        # the first plan is made again in it and flown in the still-air one's place
        plans = self._plan(start, 0.0, start_tas)
        first = plans.best or plans.closest_miss
        self._gnss_sd_fps = scenario.sensors.gnss_velocity_sd_fps if scenario.sensors.noise else 0.0
        self.flight = Flight(session_config(scenario, first.site.elevation_ft), first.path.trajectory,
                             self.frame, runway_of(first.site), self.profile, sensor_tap=sensor_tap(scenario),
                             timeout_s=self._time_limit_s(scenario))
        provisional = first
        start_wind = self._start_wind()
        if self._wind_for_planning(0.0, start.z_ft, start_wind):  # else the same still-air plan again
            plans = self._plan(start, 0.0, start_tas, count=False, wind=start_wind)
        plans = self._review_off_airport(0.0, plans)
        first = plans.best or plans.closest_miss
        if first.path is not provisional.path:
            self.flight.retarget(first.path.trajectory, first.site if first.site != provisional.site else None)
        self.selector = PlanSelector(SelectionSettings(switch_margin=scenario.switch_margin), first)
        self._frozen = False
        self.last: Observation | None = None  # the last observation
        if recorder is not None:
            recorder.log_runways(self.targets)
        if self.excluded:
            self._event(0.0, "sites_excluded", exclusion_note(self.excluded, self.profile,
                                                              "set sites.include_short = true"))
        marked = [f"{s.label} ({unsuitable_reason(s, self.profile)})" for s in self.sites
                  if unsuitable_reason(s, self.profile)]
        if marked:
            self._event(0.0, "sites_unsuitable", f"planned to, though unsuitable for {self.profile.name} "
                                                 f"(sites.include_short): {'; '.join(marked)}")
        self._after_replan(0.0, plans, Decision(first, True, True))

    @property
    def current(self):
        """The candidate being flown."""
        return self.selector.current

    @property
    def t_s(self) -> float:
        """Simulated time now."""
        return self.flight.t_s

    # ------------------------------------------------------------------ the loop
    def cycle(self) -> None:
        """One cycle: observe, gate, estimate, model, plan, select, retarget."""
        obs = self.flight.step(self.scenario.replan_period_s)
        nav_airspeed = self._estimate_wind(obs)
        if not self._frozen:
            self._refine(obs.samples, nav_airspeed)
        self._energy_ft.clear()
        self._record_track(obs)
        self.last = obs
        if obs.outcome is not None:
            return
        if obs.status.mode != GLIDE:
            if not self._frozen:
                self._frozen = True
                config = "gear up, ditching flaps" if self.flight.runway.water else "gear down, flaps"
                law = self.flight.guidance.law
                if obs.status.mode == FORCED:
                    self._event(obs.t_s, "forced_landing",
                                f"forced landing ahead at {law.forced_at_ft:,.0f} ft above the runway: the final to "
                                f"{self.current.site.label} would start {abs(law.forced_final_height_ft):,.0f} ft "
                                f"{'above' if law.forced_final_height_ft >= 0 else 'below'} it, under the lowest "
                                f"flare height; {config}, approach speed; plan frozen")
                else:
                    self._event(obs.t_s, "config",
                                f"final approach to {self.current.site.label}: {config}; plan frozen")
            return
        if not self.scenario.replan:
            return
        plans = self._plan(self._pose(obs), obs.t_s, obs.state.ktas)
        plans = self._review_off_airport(obs.t_s, plans)
        st = obs.status
        previous = self.current
        decision = self.selector.select(plans, Progress(st.along_path_ft, st.cross_track_ft, st.height_error_ft))
        if decision.retarget:
            if decision.switched:
                self.log.plan_switches += 1 if obs.t_s > 0 else 0
            chosen = decision.candidate
            self.flight.retarget(chosen.path.trajectory, chosen.site if chosen.site != previous.site else None)
        self._after_replan(obs.t_s, plans, decision)

    def run(self) -> RunSummary:
        """Fly to the end and summarise. Ctrl-C (KeyboardInterrupt) stops the flight
        where it is: an ``interrupted`` event, the recorder closed, and the summary so
        far with outcome ``interrupted``."""
        t_wall = time.perf_counter()
        try:
            # one BLAS thread: OpenBLAS splits a product's sums by its thread count, so the
            # estimator's fits (and the flight after them) differed in the last bits between
            # a process with 2 threads and one limited to 1 (a Dask worker, a library that
            # set the limit); the flight is then the same in every process
            with threadpool_limits(limits=1, user_api="blas"):
                self._fly()
        except KeyboardInterrupt:
            with DeferSigint():  # a second Ctrl-C must not cut the recording short
                t = self.flight.t_s
                self._event(t, "interrupted", f"run interrupted (SIGINT) at t = {t:.1f} s; the recording ends here")
                if self.recorder is not None:
                    self.recorder.close()
                s = self.summary(self.flight.result(), time.perf_counter() - t_wall)
                return s.with_changes(outcome=str(INTERRUPTED), reason=f"interrupted (SIGINT) at t = {t:.1f} s",
                                      within_tolerance=False)
        result = self.flight.result()
        td = result.touchdown
        if td is not None and result.outcome in TOUCHED_DOWN:
            self._event(td.t_s, "touchdown",
                        f"{self.current.site.label}: along {td.along_ft:.0f} ft, cross {td.cross_ft:+.1f} ft, "
                        f"sink {td.sink_fps:.1f} ft/s" + ("" if result.outcome == LANDED else
                                                          f"; {result.outcome}: {result.reason}"))
        if result.outcome == DITCHED:
            self._event(td.t_s, "ditched", f"{self.current.site.label}: {result.reason}")
        if self.recorder is not None:
            self.recorder.close()
        wall = time.perf_counter() - t_wall  # the recording finished included
        return self.summary(result, wall)

    def _fly(self) -> None:
        """Cycle to the end of the flight, a progress line every PROGRESS_PERIOD_S."""
        next_report = PROGRESS_PERIOD_S
        while not self.flight.done:
            self.cycle()
            obs = self.last
            if obs.t_s >= next_report:
                st = obs.state
                self.progress(f"t = {obs.t_s:5.0f} s  alt {st.h_msl_ft:6.0f} ft  {st.kcas:5.1f} KCAS  "
                              f"g0 {self.model.g0:5.2f}  plan {self.current.site.label} {self.current.bank_deg:g} deg  "
                              f"mode {obs.status.mode if obs.status is not None else '-'}")
                next_report += PROGRESS_PERIOD_S

    # ------------------------------------------------------------------ pieces
    def _time_limit_s(self, scenario) -> float:
        """The scenario's ``max_time_s``, or twice the time a straight glide at the prior
        g0 would stay aloft down to the lowest site, plus 180 s (a start at 30,000 ft
        glides for 20 minutes; a fixed limit cut it short)."""
        if scenario.max_time_s is not None:
            return scenario.max_time_s
        h_ft = max(scenario.alt_ft - min(s.elevation_ft for s in self.sites), 0.0)
        tas_fps = planning_tas_kt(self.profile.best_glide_kt, min(max(scenario.alt_ft, 0.0), 40000.0)) * FPS_PER_KT
        return 2.0 * h_ft * self.prior_model.g0 / tas_fps + 180.0

    def _final_energy(self, scenario) -> float:
        """Kinetic energy height bled off on the final, best glide to approach speed
        (true airspeeds at the mean candidate elevation); 0 with ``final_energy = false``."""
        if not scenario.final_energy:
            return 0.0
        elev = max(self._mean_elevation_ft, 0.0)
        return final_energy_ft(planning_tas_kt(self.profile.best_glide_kt, elev),
                               planning_tas_kt(self.profile.approach_kt, elev))

    def _pose(self, obs: Observation) -> Pose:
        """The aircraft's pose in the planning frame, headed along its velocity through the air
        (the direction the planned path leaves in): not the nose's heading, which in a turn
        points about AOA x sin(bank) inside it (8 deg at 10 deg AOA and 50 deg bank; each
        replan's path then started 8 deg inside the track flown and guidance sat at its bank
        limit chasing it)."""
        st = obs.state
        x, y, _ = self.frame.to_local(st.lat_deg, st.lon_deg, st.h_msl_ft)
        return Pose(x, y, st.h_msl_ft, self.frame.true_to_grid_deg(st.lat_deg, st.lon_deg, st.air_track_true_deg))

    def _plan(self, start: Pose, t_s: float, tas_kt: float | None = None, count: bool = True,
              wind: WindEstimator | None = None) -> PlanSet:
        """Plan from ``start`` flown at true airspeed ``tas_kt`` (default best glide's);
        ``count``: a replan of the log (False: the first plan made again in the start's wind);
        ``wind``: the wind estimator to plan with (default the loop's)."""
        airspeed = planning_tas_kt(self.profile.best_glide_kt, max(start.z_ft, 0.0))
        self.log.replans += 1 if count else 0
        model = self.model.at_held_cas(self.profile.best_glide_kt, start.z_ft, self._mean_elevation_ft)
        start_energy = 0.0 if tas_kt is None or not self.scenario.final_energy else \
            kinetic_height_ft(tas_kt) - kinetic_height_ft(airspeed)
        options = dict(final_energy_ft=self._final_energy_ft, min_final_height_ft=self.scenario.min_final_agl_ft,
                       final_floor_ft=min(self._flare_ft, self.scenario.min_final_agl_ft),
                       start_energy_ft=start_energy, **self._wind_for_planning(t_s, start.z_ft, wind))
        plans = plan_from_pose(self.frame, start, self.targets, model, self.scenario.banks_deg, airspeed, **options)
        if self.scenario.rank_by == RANK_SUCCESS:  # expected utility, g0 as uncertain as the estimate says
            plans = rank_by_success(plans, model, self._g0_sd, airspeed, **options).plans
        return plans

    def _wind_for_planning(self, t_s: float, alt_ft: float, wind: WindEstimator | None = None) -> dict:
        """The planner's wind arguments: the wind estimated from the sensors once its speed
        uncertainty is at most ``planning.wind_sd_kt`` (still air before, and with
        ``planning.wind_aware = false``; the last estimate so trusted while it is above),
        the mean true airspeeds that time the path (best glide's halfway down to the
        sites) and the final (best glide's to the approach speed's, the speed bled
        linearly in kinetic energy: the mean of the two), and the profile's tailwind and
        crosswind limits, and the wind's uncertainty (a final below the least final height
        must have it to spare, ``planner.trajectory``)."""
        wind = self.wind if wind is None else wind
        w = wind.last if wind.updates else None
        if not self.scenario.wind_aware:
            return {}
        if w is None or w.speed_sd_kt > self.scenario.wind_sd_kt:
            w = self.planning_wind  # the last estimate trusted, while the filter is unsure (None: still air)
            if w is None:
                return {}
        elif self.planning_wind is None:
            self._event(t_s, "wind", f"planning in the wind estimated: from {w.from_deg:03.0f} deg at "
                                     f"{w.speed_kt:.1f} kt (+- {w.speed_sd_kt:.1f} kt)")
        self.planning_wind = w
        elev = self._mean_elevation_ft
        glide_kt = self.profile.best_glide_kt
        path_tas = planning_tas_kt(glide_kt, max(0.5 * (alt_ft + elev), 0.0))
        final_tas = planning_tas_kt(glide_kt, max(elev, 0.0))
        if self.scenario.final_energy:
            final_tas = 0.5 * (final_tas + planning_tas_kt(self.profile.approach_kt, max(elev, 0.0)))
        return dict(wind_ne_fps=(w.north_fps, w.east_fps), path_tas_kt=path_tas, final_tas_kt=final_tas,
                    max_tailwind_kt=self.profile.max_tailwind_kt, max_crosswind_kt=self.profile.max_crosswind_kt,
                    wind_sd_fps=w.largest_sd_fps())

    def _review_off_airport(self, t_s: float, plans: PlanSet) -> PlanSet:
        """Runways or an off-airport site (``sim.off_airport``); the switch is an event."""
        plans, text = self.off_airport.review(t_s, plans)
        if text is not None:
            self._event(t_s, "off_airport" if self.off_airport.active else "runway_again", text)
        return plans

    def _refine(self, samples, nav_airspeed: dict[float, tuple[float, float]]) -> None:
        """Gate -> estimate -> model: feed the estimator what the gate lets through; an
        accepted estimate becomes the glide model's g0 when refinement is on.
        ``nav_airspeed``: t_s -> (airspeed kt, 1-sigma kt) of this cycle's samples from the
        navigation system (:meth:`_estimate_wind`), for the compensated estimator."""
        for s in samples:
            tas, alt = s.tas_kt, s.pressure_alt_ft
            if self.filter is not None:
                tas, alt = self.filter.update(tas, alt)
            if not s.valid:
                if self.filter is None:
                    continue  # the estimator restarts on the gap itself
                verdict = self.gate.hold()
            else:
                verdict = self.gate.check(s.t_s, s.cas_kt, s.bank_deg)
                if not verdict.steady:
                    self.estimator.reset()
                    continue
            tas_sd = None  # the air data's (the estimator's parameters)
            nav = nav_airspeed.get(s.t_s)
            if self._raw and s.valid and nav is not None:
                tas, tas_sd = nav  # the energy's airspeed from GNSS less the wind: a fifth of the noise
            kw = {}
            if self._raw:  # the compensated estimator: the drag's energy height (refinement.air_energy)
                kw["energy_ft"] = self._energy_ft.get(s.t_s) if s.valid else None
                kw["sideslip_deg"] = s.sideslip_deg  # its drag (the profile's slip_penalty)
                # the drag curve's argument: lift (load factor, angle of attack) and dynamic pressure
                kw.update(cas_kt=s.cas_kt, pitch_deg=s.pitch_deg, v_down_fps=s.gnss_vd_fps)
            out = self.estimator.update(s.t_s, tas, alt, verdict.bank_deg, load_factor=s.load_factor,
                                        tas_sd_kt=tas_sd, **kw)
            if out.g_hat is not None:
                self.log.g_hat.append((s.t_s, out.g_hat))
            if out.estimate is not None:
                g0 = out.estimate.g0
                self.log.g0_estimates.append((s.t_s, g0))
                self.log.g0_standard_errors.append((s.t_s, out.estimate.se))
                if self.scenario.refine and math.isfinite(g0) and g0 > self.model.dirty_g:
                    if abs(g0 - self._announced_g0) > G0_EVENT_FRACTION * self._announced_g0:
                        self._event(s.t_s, "g0_update", f"g0 {self._announced_g0:.2f} -> {g0:.2f} "
                                                        f"(+- {out.estimate.se:.2f}, {out.estimate.method})")
                        self._announced_g0 = g0
                    self.model = self.prior_model.with_g0(g0)
                    self._g0_sd = out.estimate.se if 0 < out.estimate.se < math.inf else self._g0_sd
            if self.recorder is not None and out.g_hat is not None:
                se = self.log.g0_standard_errors[-1][1] if self.log.g0_standard_errors else math.nan
                self.recorder.add_samples(s.t_s, math.nan, math.nan, math.nan, math.nan, math.nan,
                                          g_hat=out.g_hat, g0_se=se,
                                          g0=out.estimate.g0 if out.estimate is not None else math.nan)

    def _start_wind(self) -> WindEstimator | None:
        """The navigation system's wind at the start, for the first plan: its reading at t = 0
        fed to a copy of the wind estimator (None without one). Planned in still air until the
        first cycle's estimate, 1549 from t+40 in 8 kt was called reachable at t = 0 with its
        final 123 ft above the threshold; every plan in the wind from t = 1 s missed by 11-53
        ft. Read on copies, the sensors' stream (schedule, noise draws) and the estimator's
        samples are the flight's as before: the reading's noise is its first sample's."""
        tap = self.flight.tap
        if tap is None or not tap.due(self.flight.t_s):
            return None
        s = copy.deepcopy(tap).poll(self.flight.session)
        if s is None or not s.valid:
            return None
        wind = copy.deepcopy(self.wind)
        wind.update(s.t_s, s.tas_kt, s.heading_true_deg, s.gnss_vn_fps, s.gnss_ve_fps, s.gnss_vd_fps,
                    s.pitch_deg, s.bank_deg, s.sideslip_deg)
        return wind

    def _estimate_wind(self, obs: Observation) -> dict[float, tuple[float, float]]:
        """Every sample of an airborne cycle feeds the wind estimator (a dropout predicts
        only; on the ground the air velocity is no longer along the heading); returns the
        navigation airspeed of the samples it has (``refinement.wind.nav_airspeed_kt``)."""
        nav: dict[float, tuple[float, float]] = {}
        if obs.status is None or obs.status.mode not in AIRBORNE_MODES:
            return nav
        for s in obs.samples:
            w = self.wind.update(s.t_s, s.tas_kt, s.heading_true_deg, s.gnss_vn_fps, s.gnss_ve_fps, s.gnss_vd_fps,
                                 s.pitch_deg, s.bank_deg, s.sideslip_deg)
            energy = self.air_energy.update(s.pressure_alt_ft, s.tas_kt, s.heading_true_deg, s.pitch_deg,
                                            s.bank_deg, s.sideslip_deg, s.gnss_vn_fps, s.gnss_ve_fps, s.gnss_vd_fps)
            if energy is not None:
                self._energy_ft[s.t_s] = energy
            air = nav_airspeed_kt(s, w, self._gnss_sd_fps)
            if air is not None:
                nav[s.t_s] = air
            if self.recorder is not None and w.updates:
                self.recorder.add_samples(s.t_s, math.nan, math.nan, math.nan, math.nan, math.nan,
                                          wind_speed_kt=w.speed_kt, wind_from_deg=w.from_deg)
        return nav

    def _record_track(self, obs: Observation) -> None:
        if self.recorder is not None and len(obs.track):
            a = obs.track
            self.recorder.add_samples(a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 3], a[:, 4], cross_track_ft=a[:, 6],
                                      bank_deg=a[:, 5], g0_model=self.model.g0)

    def _event(self, t_s: float, kind: str, text: str) -> None:
        self.log.events.append(LoopEvent(t_s, kind, text))
        if self.recorder is not None:
            self.recorder.log_event(t_s, kind, text)

    def _after_replan(self, t_s: float, plans: PlanSet, decision: Decision) -> None:
        c = self.current
        log = self.log
        if log.chosen and log.chosen[-1][3] != c.reachable:
            log.reachability.append((t_s, c.reachable))
            if c.reachable:
                self._event(t_s, "reachable_again", f"{c.site.label} at {c.bank_deg:g} deg bank is reachable again")
            else:
                self._event(t_s, "plan_unreachable",
                            f"the plan flown ({c.site.label} at {c.bank_deg:g} deg bank) is no longer reachable "
                            f"({c.miss_text})")
        log.chosen.append((t_s, c.site.label, c.bank_deg, c.reachable))
        if c.reachable and c.path.low_final_ft > 0.0 and log.low_final_s is None:
            log.low_final_s, log.low_final_height_ft = t_s, c.path.final_height_ft
            self._event(t_s, "low_final", f"{c.site.label} at {c.bank_deg:g} deg bank is {low_final_text(c.path)} "
                                          f"({self.scenario.min_final_agl_ft:g} ft)")
        if self.recorder is not None:
            self.recorder.log_replan(t_s, plans, c)
        # a replan from a turn's end can find only a loop while the plan flown stays reachable
        # (planner.selection keeps flying it): that is no "no site reachable"
        if plans.best is None and not c.reachable and self.log.first_no_reachable_s is None:
            self.log.first_no_reachable_s = t_s
            miss = plans.closest_miss
            self.log.no_reachable_deficit_ft = miss.path.deficit_ft
            self.log.no_reachable_shortfall_ft = miss.path.shortfall_ft
            self._event(t_s, "no_reachable_site",
                        f"no site reachable with g0 = {self.model.g0:.2f}; the closest, {miss.site.label} at "
                        f"{miss.bank_deg:g} deg bank, {miss.miss_text}; flying toward {c.site.label}")
        if decision.retarget and decision.switched:
            self._event(t_s, "plan_switch" if t_s > 0 else "replan",
                        f"{'switch to' if t_s > 0 else 'first plan:'} {c.site.label} at {c.bank_deg:g} deg bank "
                        f"({'reachable, utility %.3f' % c.utility if c.reachable else 'unreachable'})")

    def summary(self, result, wall_s: float) -> RunSummary:
        td = result.touchdown
        if result.outcome in (CRASHED, DITCHED) or result.outcome in TOUCHED_DOWN:
            outcome = result.outcome  # what physically happened, whatever the plan said
        elif self.log.first_no_reachable_s is not None and not self.current.reachable:
            outcome = NO_REACHABLE_SITE
        else:
            outcome = STOPPED
        return RunSummary(
            scenario=self.scenario.name,
            outcome=str(outcome),
            reason=result.reason,
            airport=self.current.site.airport,
            runway=self.current.site.runway,
            bank_deg=self.current.bank_deg,
            touchdown=None if td is None else TouchdownSummary(
                along_ft=td.along_ft, cross_ft=td.cross_ft, sink_fps=td.sink_fps, airspeed_kt=td.kcas,
                pitch_deg=td.pitch_deg, peak_load_factor=td.peak_nz, airframe_contact=td.airframe_contact,
                on_runway=td.on_runway, left_runway=td.left_runway, stopped=td.stopped,
                stop_along_ft=td.stop_along_ft, stop_cross_ft=td.stop_cross_ft),
            within_tolerance=bool(outcome in (LANDED, DITCHED) and result.within_tolerance(self.scenario.tolerance)),
            ditching=None if result.ditching is None else DitchingSummary.of(result.ditching),
            off_airport_s=self.off_airport.since_s,
            refine=self.scenario.refine,
            g0_prior=self.prior_model.g0,
            g0_truth=None,
            g0_final=self.model.g0,
            g0_estimates=tuple(self.log.g0_estimates),
            replans=self.log.replans,
            plan_switches=self.log.plan_switches,
            first_no_reachable_s=self.log.first_no_reachable_s,
            no_reachable_deficit_ft=self.log.no_reachable_deficit_ft,
            no_reachable_shortfall_ft=self.log.no_reachable_shortfall_ft,
            reachability_changes=tuple(self.log.reachability),
            low_final_s=self.log.low_final_s,
            low_final_height_ft=self.log.low_final_height_ft,
            events=tuple((e.t_s, e.kind, e.text) for e in self.log.events),
            cross_track_rms_ft=result.xte_rms_ft,
            cross_track_max_ft=result.xte_max_ft,
            final_height_error_ft=result.final_height_error_ft,
            sim_time_s=result.t_end_s,
            wall_time_s=wall_s,
            gate=self.scenario.gate,
            estimator=self.scenario.estimator,
            g0_standard_errors=tuple(self.log.g0_standard_errors),
            **wind_flown(self.scenario),
            wind_estimate=self.wind.last if self.wind.updates else None,
            wind_aware=self.scenario.wind_aware,
            wind_planned=self.planning_wind,
        )


def run_scenario(scenario: Scenario, *, rrd_path: Path | None = None, overwrite: bool = False,
                 progress: Callable[[str], None] | None = None) -> RunSummary:
    """Fly a scenario closed loop; write the recording when ``rrd_path`` is given."""
    frame = LocalFrame(scenario.lat_deg, scenario.lon_deg, 0.0)
    recorder = FlightRecorder(rrd_path, frame, overwrite=overwrite) if rrd_path is not None else None
    try:
        return ClosedLoop(scenario, recorder=recorder, progress=progress).run()
    finally:
        if recorder is not None:
            recorder.close()
