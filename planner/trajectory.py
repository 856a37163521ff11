"""3D glide trajectories (method.md section 3): Dubins part, spirals, extended runway.

Altitude is assigned along a 2D Dubins path: turns lose height at ``1/g(phi)``
per ft, straights at ``1/g0``. Excess height is lost with whole 360-degree turns
at the end of the Dubins part (either direction), and what remains with an
extended final of length ``e`` flown at the dirty ratio. ``e`` is solved so the
path arrives at the threshold at runway elevation (``search="exact"``: bracket and
Brent's method to 0.001 ft); ``search="linear"`` is the paper's reference, ``e``
in 50 ft steps until the arrival is within 50 ft.

Energy budget of the final (an extension of the paper, off by default): an
aircraft that glides at best-glide speed and lands at approach speed releases
``final_energy_ft = (v_glide^2 - v_approach^2) / 2g`` of kinetic energy height on
the final. The dirty configuration dissipates total energy at ``1/g_dirty`` per
ft, so the final is ``g_dirty * final_energy_ft`` longer than its height alone
needs and is flown at a shallower geometric slope while the speed bleeds off
(kinetic energy linear in distance). ``e`` is then at least
``g_dirty * final_energy_ft``: the speed is never traded for height.

A least final-start height (``min_final_height_ft``, off by default) keeps the
last turn from ending just above the ground: the final must lose at least that
much height, so it is at least ``g_dirty * min_final_height_ft`` longer still.

The least final height is a margin, not the energy's limit. Where no plan meets it,
the plan arriving low keeps its path and its final (as long as the margin made it)
and starts that final lower, ``D = margin - deficit`` above the threshold, flown at
``r = e / (D + final_energy_ft)``: reachable where ``r`` is within the final's range
(configured late) and ``D`` at least ``final_floor_ft`` (the least height a final can
start at: the loop passes the height the guidance's flare begins from at most),
with ``low_final_ft`` saying how far below the margin it starts; such a plan ranks
after every plan that meets the margin (``planner.plan``). Otherwise the plan is
short by ``deficit_ft``, the height missing for the final to start at that floor (or
to reach at the shallowest ratio). Counting the 300 ft margin as missing height, the
loop announced 1549's t+24..t+40 starts 111-144 ft short of KTEB 24; all five turned
onto the final below the margin (from t+36: 226 ft above the threshold, the final
flown at 10.3:1) and landed.

Below the margin nothing is left for the wind being other than estimated, so such a
final must have its effect to spare (``wind_sd_fps``, the estimate's 1-sigma per
component, ``s``): the path to the final's start is fixed over the ground, so a wind off
by ``s`` along it changes the air distance by ``s T`` (``T`` its time), the fraction ``s /
v`` of the path, and the height it loses by as much; the final's air length by ``s / v_f``
of it. ``D`` must be at least the floor (and the shallowest ratio's need) plus that
spread; a plan short of only the spread is flown as planned but not called reachable.
1549 from t+28 in the day's 8 kt (1.9 kt uncertain at the start: 21 ft) was called
reachable 11 ft above the floor.

The start's speed: the path before the final is flown at best glide's CAS, so a start
faster than it (``start_energy_ft`` > 0, its kinetic energy height above best
glide's) spends that energy like height, and a slower one pays for its speed in
height: the path is planned from ``z + start_energy_ft`` (the trajectory's heights
are the energy-equivalent ones). Left out, 1549 from t+36 (200 KCAS at the start,
222 KCAS 12 s later) saw its deficit swing from 109 to 268 ft and back in 15 s.

Reachable means exact (issue 10): a plan is reachable only when it arrives at
the threshold within ``EXACT_TOLERANCE_FT`` with the final's budget honoured. A
plan flown high overflies the runway, so one that can only arrive high is not
reachable; it reports ``excess_ft`` (``deficit_ft`` for one arriving low) and is
never ranked. The paper's construction (shortest Dubins path, whole spirals at
the planned bank, the final at the nominal dirty ratio) is kept wherever it is
exact, bit for bit. Where it is not (the shortest Dubins length jumps as the
final lengthens, by a word ceasing to exist, and skips the root; a start lined
up on the final or high near the runway with less than a turn to lose), these
families are tried in order (``families``; ``()`` is the paper alone):

1. ``final_ratio``: the crew controls the final's descent between the clean ratio
   (configured late) and the steepest (gear, full flaps, speedbrake:
   ``GlideModel.with_dirty_ratio(..., steep_g=...)``; without it there is no
   range and this family is off). The final ``e`` long from a start ``D`` above
   the threshold dissipates ``D + final_energy_ft`` of total energy height, so it
   is flown at ``r = e / (D + final_energy_ft)``, ``r`` in ``[steep, clean]``;
   of the exact ``(e, r)``, the one with ``r`` closest to nominal. Heights and
   kinetic energy still fall linearly along the final (``final_ratio`` on the
   plan and the trajectory says at what ratio). It also lets a start too low for
   the nominal final reach by configuring late. First because it is what crews
   do and keeps the lateral path the shortest one.
2. ``spiral_bank``: whole turns at a bank below the planned one. A turn at bank
   ``phi`` costs ``2 pi v^2 / (G g0 sin phi)`` of height, continuous and growing
   as the bank falls, so ``n`` turns between the planned bank and
   ``SPIRAL_BANK_MIN_DEG`` burn any excess between ``n`` planned-bank turns and
   ``n sin(phi) / sin(10 deg)`` of them. 10 deg is the shallowest: it still
   closes the gap between one and two turns for planned banks from 20 deg
   (``sin 20 / sin 10 = 1.97``), while a shallower "turn" has a radius beyond 5 nm
   at best glide, a 360 taking over 6 minutes, and a bank an autopilot's
   turbulence excursions of a few degrees would swamp.
3. ``dubins_word``: a Dubins word other than the shortest. Each word's length is
   continuous in ``e`` where the word exists, so its height left crosses zero
   where the shortest one jumps over it; of those roots, the shortest path.

4. ``straight_in``: a start already on the final (the threshold's bearing within
   0.5 deg of the runway heading, the aircraft's heading within 10 deg of it) closer
   than the shortest final the others build (which bleeds best-glide speed to the
   approach speed): the final flown from where the aircraft is, its energy the height
   above the threshold plus the kinetic energy from the speed flown now
   (``start_energy_ft``, the start's above best glide's) down to the approach speed,
   at ``r = distance / energy`` in the final's range. Arriving high (more energy than
   the steepest final dissipates) it is still the closest miss: flown straight ahead
   it lands long, where a turn toward another runway falls short. Like every final it
   starts at least ``final_floor_ft`` above the threshold (below, the guidance flares).

What no family closes (a start with less than one turn's worth of excess over
the shortest path, in front of a jump, and no steeper final) stays unreachable
with its excess: it needs S-turns or a wider pattern, not a Dubins airplane path.

Wind (issue 11; ``wind_xy_fps``, steady): a path flown at constant airspeed is a
Dubins path in the air mass, and height is lost per air distance, so the glide model
is unchanged; over the ground the path is carried by the wind for the time flown
(its turns trochoids). The final is fixed over the ground (the extended centreline
ending on the threshold) and flown crabbed: at its mean true airspeed ``vf`` its
ground speed is ``Vg = W_along + sqrt(vf^2 - W_cross^2)``, each air ft of it covers
``Vg / vf`` ground ft, and its air heading is that of ``Vg u - W``. Its start, fixed
over the ground, moves with minus the wind in the air frame (McGee, Spry and Hedrick,
AIAA GNC 2005; Techy and Woolsey, JGCD 2009): the Dubins part ends there at the time
it takes, its length ``l`` a fixed point of ``l = D(goal(l))`` (:func:`_intercept`),
whole turns after it adding their time. ``e`` is the final's air length, so the
height bookkeeping and every family above are unchanged; the time is counted at
``path_tas_kt`` before the final and ``final_tas_kt`` on it. In still air (no wind
given) the construction is the one above, bit for bit.
"""
from __future__ import annotations

import bisect
import math
from collections import Counter
from dataclasses import dataclass, field, replace
from functools import cached_property, partial

import numpy as np

from aircraft.model import CLEAN, DIRTY, G_KN2_PER_FT, GlideModel, check_bank_deg, turn_radius_ft
from core.geo import angle_diff_deg
from core.units import FPS_PER_KT, FT_PER_NM
from planner import dubins
from planner.path import FINAL, SPIRAL, STRAIGHT, TURN, Pose, Trajectory, thin_step

#: Largest spacing between trajectory points (ft).
MAX_STEP_FT = 100.0
#: Linear reference search: step of ``e`` and accepted arrival error (ft).
LINEAR_STEP_FT = 50.0
LINEAR_TOLERANCE_FT = 50.0
#: Exact search: arrival error we insist on (ft).
EXACT_TOLERANCE_FT = 1.0
#: Never extend the final beyond this (ft): 100 nm.
MAX_EXTENSION_FT = 100.0 * FT_PER_NM

SEARCHES = ("exact", "linear")
SPIRAL_DIRECTIONS = ("auto", "left", "right")

#: ``PlannedPath.family`` of a plan of the paper's construction
NOMINAL = "nominal"
#: the constructions tried, in this order, where the paper's arrives inexactly (module doc)
FINAL_RATIO, SPIRAL_BANK, DUBINS_WORD = "final_ratio", "spiral_bank", "dubins_word"
#: a start already on the final: the final flown from where the aircraft is (module doc), tried last
STRAIGHT_IN = "straight_in"
FAMILIES = (FINAL_RATIO, SPIRAL_BANK, DUBINS_WORD, STRAIGHT_IN)
#: straight-in: the threshold's bearing within this of the runway heading (the plan's
#: arrival heading error) and the aircraft's heading within ``STRAIGHT_IN_HEADING_DEG`` of it
STRAIGHT_IN_ALIGN_DEG = 0.5
STRAIGHT_IN_HEADING_DEG = 10.0
#: Shallowest bank of the spiral-bank family's whole turns (deg), see the module doc.
SPIRAL_BANK_MIN_DEG = 10.0
#: Points of the grids the families scan.
FAMILY_GRID = 33


@dataclass(frozen=True, eq=False)
class PlannedPath:
    """One trajectory to one landing site at one bank angle, with its summary."""

    reachable: bool
    arrival_error_ft: float  # arrival height above the threshold (0 when exact)
    #: height missing at the threshold (0 when reachable or arriving high): flown with the
    #: shortest final and no spiral, the final starting at the least final height or, where
    #: no plan meets that, at the threshold's (module doc, "The least final height")
    deficit_ft: float
    length_ft: float
    turns: int  # Dubins turning segments + whole spiral turns
    spiral_turns: int
    spiral_direction: str  # "L", "R" or "" when there is no spiral
    extension_ft: float
    bank_deg: float
    radius_ft: float
    dubins: dubins.DubinsPath
    evaluations: int  # Dubins solves spent on the search
    #: what :attr:`trajectory` is sampled from: start x, y, z, heading, legs, final energy
    _legs: tuple = field(repr=False)
    #: height the best plan found would arrive above the threshold when it can only
    #: arrive high (not reachable); 0 otherwise
    excess_ft: float = 0.0
    #: glide ratio the final is planned at (the model's dirty ratio in the paper's
    #: construction; anywhere in ``GlideModel.final_ratio_range``); 0.0 with no final
    final_ratio: float = 0.0
    #: how the plan was made exact: one of ``FAMILIES`` (module doc), "" when not exact
    family: str = NOMINAL
    #: bank of the spiral's whole turns (``bank_deg``, or shallower for the spiral-bank
    #: family) and their radius; 0.0 with no spiral
    spiral_bank_deg: float = 0.0
    spiral_radius_ft: float = 0.0
    #: the steady wind the plan was made in (x east, y north of the frame, ft/s toward);
    #: lengths are in the air mass, the trajectory is the ground track (module doc, "Wind")
    wind_xy_fps: tuple[float, float] = (0.0, 0.0)
    #: in wind, how far from the threshold the ground track ends (ft; 0 in still air), or
    #: what :attr:`ground_miss_ft` integrates it from on first use (an unreachable plan's)
    _ground_miss: object = field(default=0.0, repr=False)
    #: a plan reachable only with its final starting below the least final height: by how
    #: much (ft, > 0); 0 for every other plan (module doc, "The least final height")
    low_final_ft: float = 0.0

    @cached_property
    def ground_miss_ft(self) -> float:
        """In wind, how far from the threshold the ground track ends (ft; 0 in still air):
        what decides a plan called reachable, integrated on first use for the others
        (most of a replan's candidates, never asked)."""
        miss = self._ground_miss
        return miss if isinstance(miss, float) else float(_ground_end_miss_ft(*miss))

    @property
    def final_height_ft(self) -> float:
        """Height above the threshold at which the final starts, as planned (0 with no final)."""
        legs = self._legs[4]
        if not legs or legs[-1][2] != FINAL:
            return 0.0
        return float(legs[-1][1] * legs[-1][3])

    @cached_property
    def trajectory(self) -> Trajectory:
        """The discretised path, sampled on first use (most candidates of a replan
        are never looked at point by point) and kept."""
        x, y, z, heading, legs, energy, drift = self._legs
        return sample_legs(x, y, z, heading, legs, self.radius_ft, self.bank_deg, energy, self.final_ratio, drift)

    @cached_property
    def shortfall_ft(self) -> float:
        """For a plan arriving low: how far before the threshold, along the path, its
        height reaches the threshold's elevation (where a flight of it meets the ground
        if the terrain is the runway's height); 0 for every other plan."""
        if self.reachable or self.deficit_ft <= 0.0:
            return 0.0
        pts = self.trajectory.points
        ground = pts[-1, 2] - self.arrival_error_ft
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts[:, :2], axis=0).T))])
        above = np.nonzero(pts[:, 2] >= ground)[0]
        if not len(above):
            return float(s[-1])
        i = int(above[-1])
        if i + 1 >= len(pts):
            return 0.0
        z0, z1 = pts[i, 2], pts[i + 1, 2]
        cross = s[i] + (s[i + 1] - s[i]) * ((z0 - ground) / (z0 - z1) if z0 > z1 else 0.0)
        return float(s[-1] - cross)

    def thinned_points(self, max_points: int) -> np.ndarray:
        """``(n, 3)`` x, y, z of every k-th trajectory point, at most ``max_points``
        (last kept): ``planner.record.thin_points(trajectory.points[:, :3], max_points)``,
        computed for those points only when the trajectory is not sampled yet."""
        points, _ = thinned_polylines([self], max_points)
        return points


def _height_loss_ft(path: dubins.DubinsPath, g_turn: float, g_straight: float) -> float:
    return path.turn_length_ft / g_turn + path.straight_length_ft / g_straight


def plan_path(
    start: Pose,
    threshold: Pose,
    model: GlideModel,
    bank_deg: float,
    airspeed_kt: float,
    *,
    search: str = "exact",
    spiral: str = "auto",
    final_energy_ft: float = 0.0,
    min_final_height_ft: float = 0.0,
    families: tuple[str, ...] = FAMILIES,
    wind_xy_fps: tuple[float, float] = (0.0, 0.0),
    path_tas_kt: float | None = None,
    final_tas_kt: float | None = None,
    final_floor_ft: float = 0.0,
    wind_sd_fps: float = 0.0,
) -> PlannedPath:
    """Plan from ``start`` to a landing ``threshold`` (its z is the runway elevation).

    ``airspeed_kt`` is the true airspeed flown in the turns (it sets the radius);
    ``final_energy_ft`` the kinetic energy height released on the final (module doc);
    ``min_final_height_ft`` the least height above the threshold at which the final
    may start (0: the paper; a plan that can only turn onto it lower is reachable below
    it, down to ``final_floor_ft``, the least height a final can start at: module doc,
    "The least final height");
    ``families`` the constructions tried, in order, where the paper's is not exact
    (module doc; ``()``: the paper's construction alone); ``wind_xy_fps`` the steady
    wind (x east, y north of the plan's frame, ft/s, the air moving toward), with
    ``path_tas_kt`` and ``final_tas_kt`` the mean true airspeeds that time the path
    before the final and the final (module doc, "Wind"); ``wind_sd_fps`` the wind's
    1-sigma uncertainty (ft/s, per component), which a final below the least final
    height must have to spare (module doc, "The least final height").
    """
    return plan_paths(start, (threshold,), model, bank_deg, airspeed_kt, search=search, spiral=spiral,
                      final_energy_ft=final_energy_ft, min_final_height_ft=min_final_height_ft,
                      families=families, wind_xy_fps=wind_xy_fps, path_tas_kt=path_tas_kt,
                      final_tas_kt=final_tas_kt, final_floor_ft=final_floor_ft, wind_sd_fps=wind_sd_fps)[0]


def plan_paths(
    start: Pose,
    thresholds,
    model: GlideModel,
    bank_deg: float,
    airspeed_kt: float,
    *,
    search: str = "exact",
    spiral: str = "auto",
    final_energy_ft: float = 0.0,
    min_final_height_ft: float = 0.0,
    families: tuple[str, ...] = FAMILIES,
    start_energy_ft: float = 0.0,
    wind_xy_fps: tuple[float, float] = (0.0, 0.0),
    path_tas_kt: float | None = None,
    final_tas_kt: float | None = None,
    final_floor_ft: float = 0.0,
    wind_sd_fps: float = 0.0,
) -> list[PlannedPath]:
    """:func:`plan_path` from one ``start`` at one bank to each of ``thresholds``, in
    order; the checks, ratios, radius and the start's turning circles are set up once."""
    bank_deg = check_bank_deg(bank_deg)
    families = tuple(families)
    if any(f not in FAMILIES for f in families):
        raise ValueError(f"families must be drawn from {FAMILIES}, got {families!r}")
    final_energy_ft = _check_height_ft("final_energy_ft", final_energy_ft, 20000.0)  # kinetic energy height
    min_final_height_ft = _check_height_ft("min_final_height_ft", min_final_height_ft, 5000.0)
    final_floor_ft = _check_height_ft("final_floor_ft", final_floor_ft, 5000.0)
    if isinstance(wind_sd_fps, bool) or not isinstance(wind_sd_fps, (int, float)) \
            or not (math.isfinite(wind_sd_fps) and 0.0 <= wind_sd_fps <= 300.0):
        raise ValueError(f"wind_sd_fps must be a finite number in [0, 300] ft/s, got {wind_sd_fps!r}")
    if search not in SEARCHES:
        raise ValueError(f"search must be one of {SEARCHES}, got {search!r}")
    if spiral not in SPIRAL_DIRECTIONS:
        raise ValueError(f"spiral must be one of {SPIRAL_DIRECTIONS}, got {spiral!r}")
    radius = turn_radius_ft(bank_deg, airspeed_kt)
    g_dirty = model.glide_ratio(0.0, DIRTY if DIRTY in model.deltas else CLEAN)
    start_t = (float(start.x_ft), float(start.y_ft), float(start.heading_deg))
    lengths_to = dubins.shortest_from((start.x_ft, start.y_ft, start.heading_deg), radius)
    setup = _Setup(
        start=start, start_t=start_t, lengths_to=lengths_to, settle=_settler(start_t, radius, lengths_to),
        settle_step=_settler(start_t, radius, lengths_to, step=True),
        radius_ft=radius, bank_deg=bank_deg, g_turn=model.path_ratio(bank_deg), g0=model.path_ratio(0.0),
        g_dirty=g_dirty, search=search, spiral=spiral, final_energy_ft=final_energy_ft,
        e_min_ft=g_dirty * final_energy_ft,  # final length that only bleeds the speed off
        u_min_ft=g_dirty * min_final_height_ft,  # final length that loses the least final height
        min_final_height_ft=min_final_height_ft, final_floor_ft=final_floor_ft, airspeed_kt=float(airspeed_kt),
        model=model,
        ratio_range=model.final_ratio_range if DIRTY in model.deltas else (g_dirty, g_dirty),
        families=families, start_energy_ft=_check_energy_ft("start_energy_ft", start_energy_ft),
        wind=_air_mass(wind_xy_fps, airspeed_kt, path_tas_kt, final_tas_kt), wind_sd_fps=float(wind_sd_fps),
    )
    return [_plan_to(setup, threshold) for threshold in thresholds]


@dataclass(frozen=True)
class _AirMass:
    """A steady wind and the speeds that time a path through it (module doc, "Wind")."""

    wx_fps: float  # wind toward +x (east of the frame)
    wy_fps: float  # wind toward +y (north)
    v_fps: float  # mean true airspeed before the final (Dubins part and spirals)
    vf_fps: float  # mean true airspeed on the final


def _air_mass(wind_xy_fps, airspeed_kt, path_tas_kt, final_tas_kt) -> _AirMass | None:
    """The checked wind of :func:`plan_paths`; None in still air (the paths of the
    wind-free construction, bit for bit)."""
    try:
        wx, wy = (float(c) for c in wind_xy_fps)
    except (TypeError, ValueError):
        raise ValueError(f"wind_xy_fps must be two numbers (ft/s toward east, north), got {wind_xy_fps!r}") from None
    if not (math.isfinite(wx) and math.isfinite(wy)) or math.hypot(wx, wy) > 300.0:
        raise ValueError(f"wind_xy_fps must be finite with a speed of at most 300 ft/s, got {wind_xy_fps!r}")
    speeds = {}
    for name, v in (("path_tas_kt", path_tas_kt), ("final_tas_kt", final_tas_kt)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
                              or not 0.0 < v < 1000.0):
            raise ValueError(f"{name} must be None or a finite true airspeed in (0, 1000) kt, got {v!r}")
        speeds[name] = v
    if wx == 0.0 and wy == 0.0:
        return None
    v_kt = float(speeds["path_tas_kt"] if speeds["path_tas_kt"] is not None else airspeed_kt)
    vf_kt = float(speeds["final_tas_kt"] if speeds["final_tas_kt"] is not None else v_kt)
    return _AirMass(wx, wy, v_kt * FPS_PER_KT, vf_kt * FPS_PER_KT)


@dataclass(frozen=True)
class _Setup:
    """What :func:`plan_paths` shares between the thresholds of one start and bank."""

    start: Pose
    start_t: tuple[float, float, float]
    lengths_to: object  # dubins.shortest_from(start, radius)
    radius_ft: float
    bank_deg: float
    g_turn: float
    g0: float
    g_dirty: float
    search: str
    spiral: str
    final_energy_ft: float
    e_min_ft: float
    u_min_ft: float
    min_final_height_ft: float
    final_floor_ft: float
    airspeed_kt: float
    model: GlideModel
    ratio_range: tuple[float, float]  # glide ratios the final may be flown at
    families: tuple[str, ...]
    start_energy_ft: float = 0.0  # kinetic energy height of the start above best glide's
    wind: _AirMass | None = None  # None: still air
    settle: object = None  # _settler(start_t, radius_ft, lengths_to): the wind intercept's fixed-point steps
    settle_step: object = None  # _settler(..., step=True): the same from the guess the lengths found predict
    wind_sd_fps: float = 0.0  # the wind's 1-sigma uncertainty per component (a low final's spread)


def _plan_to(setup: _Setup, threshold: Pose) -> PlannedPath:
    """The body of :func:`plan_path` for one threshold: :func:`_plan_at_margin`, and
    where that arrives low with the least final height, :func:`_below_margin`."""
    planned = _plan_at_margin(setup, threshold)
    if planned.reachable or setup.min_final_height_ft <= 0.0 or planned.deficit_ft <= 0.0 \
            or planned.extension_ft <= 0.0 or planned.final_ratio != setup.g_dirty:
        return planned
    return _below_margin(setup, threshold, planned)


def _below_margin(setup: _Setup, threshold: Pose, planned: PlannedPath) -> PlannedPath:
    """A plan arriving low with the least final height (module doc, "The least final
    height"): its path kept, the final ``e`` long starts ``D = final height - deficit``
    above the threshold and has ``D + final_energy`` to dissipate, flown at ``r = e / (D +
    final_energy)``. Reachable where ``D > 0`` and ``r`` is at most the final's shallowest
    ratio (configured late; ``low_final_ft`` says how far below the margin it starts)
    and ``D`` at least ``final_floor_ft``, each with the wind's uncertainty to spare
    (:func:`_wind_spread_ft`); else its deficit is the height missing for all of them
    (one missing only the spare is flown as planned, unreachable)."""
    e_ft, ek = planned.extension_ft, setup.final_energy_ft
    d_ft = planned.final_height_ft - planned.deficit_ft
    hi = setup.ratio_range[1]
    need_ft = max(e_ft / hi - ek, setup.final_floor_ft, 0.0)  # the least D: configured late, above the floor
    spread_ft, e_spread_ft = _wind_spread_ft(setup, threshold, d_ft, e_ft)
    need_spread_ft = max((e_ft + e_spread_ft) / hi - ek, setup.final_floor_ft, 0.0) + spread_ft
    common = dict(evaluations=planned.evaluations, family="", spiral_bank_deg=planned.spiral_bank_deg or None,
                  airspeed_kt=setup.airspeed_kt, model=setup.model, wind=setup.wind)
    if d_ft <= 0.0 or d_ft < need_ft:  # the final flown at its shallowest still arrives low
        return _build(_energy_start(setup), threshold, planned.dubins, planned.spiral_turns, planned.spiral_direction,
                      e_ft, need_ft, setup.g_turn, setup.g0, setup.bank_deg, ek, reachable=False,
                      arrival_error_ft=d_ft - need_spread_ft, deficit_ft=need_spread_ft - d_ft, final_ratio=hi,
                      **common)
    ratio = e_ft / (d_ft + ek)
    if d_ft < need_spread_ft:  # reachable only if the wind estimate is right: flown as planned, not called so
        return _build(_energy_start(setup), threshold, planned.dubins, planned.spiral_turns,
                      planned.spiral_direction, e_ft, d_ft, setup.g_turn, setup.g0, setup.bank_deg, ek,
                      reachable=False, arrival_error_ft=d_ft - need_spread_ft, deficit_ft=need_spread_ft - d_ft,
                      final_ratio=ratio, **common)
    low = _build(_energy_start(setup), threshold, planned.dubins, planned.spiral_turns, planned.spiral_direction, e_ft, d_ft,
                 setup.g_turn, setup.g0, setup.bank_deg, ek, reachable=True, arrival_error_ft=0.0, deficit_ft=0.0,
                 final_ratio=ratio, **{**common, "family": FINAL_RATIO})
    return replace(low, low_final_ft=setup.min_final_height_ft - d_ft) if low.reachable else low


def _wind_spread_ft(setup: _Setup, threshold: Pose, d_ft: float, e_ft: float) -> tuple[float, float]:
    """What one standard deviation of the wind (``wind_sd_fps`` per component) can cost a
    plan whose final starts ``d_ft`` above the threshold: (height at the final's start, ft;
    the final's air length, ft). The path to the final's start, fixed over the ground, is
    flown for ``T = L / v``; a wind off by ``s`` along it changes the air distance by ``s T``,
    the fraction ``s / v`` of the path, and the height lost before the final by as much of
    it; the final's air length by ``s / v_final`` of it. Both 0 with no uncertainty given."""
    sd = setup.wind_sd_fps
    if sd <= 0.0:
        return 0.0, 0.0
    v_fps = setup.wind.v_fps if setup.wind is not None else setup.airspeed_kt * FPS_PER_KT
    vf_fps = setup.wind.vf_fps if setup.wind is not None else v_fps
    lost_ft = max(_energy_start(setup).z_ft - threshold.z_ft - d_ft, 0.0)
    return sd / v_fps * lost_ft, sd / vf_fps * e_ft


def _plan_at_margin(setup: _Setup, threshold: Pose) -> PlannedPath:
    """The construction below, or where it is not exact and the start is on the final,
    the final flown from the start."""
    planned = _construct(setup, threshold)
    if planned.reachable or STRAIGHT_IN not in setup.families:
        return planned
    straight = _straight_in(setup, threshold)
    if straight is not None and (straight.reachable or miss_key(straight) < miss_key(planned)):
        return straight  # exact, or flown straight ahead: energy to spare beats a turn that falls short
    return planned


def miss_key(path: PlannedPath) -> tuple[int, float]:
    """Order of unreachable plans, closest miss first: arriving high by the least
    excess, then arriving low by the least deficit. Energy to spare can still be
    lost (drag, a longer path than the planner builds, a long touchdown); a deficit
    cannot be made up: a lined-up aircraft with energy to spare lands straight
    ahead rather than turn toward a runway it cannot reach."""
    return (0, path.excess_ft) if path.deficit_ft <= 0.0 and path.excess_ft > 0.0 else (1, path.deficit_ft)


def _straight_in(setup: _Setup, threshold: Pose) -> PlannedPath | None:
    """The final flown from the start, where the start is on it (the threshold's bearing
    within ``STRAIGHT_IN_ALIGN_DEG`` of the runway heading, the aircraft heading within
    ``STRAIGHT_IN_HEADING_DEG`` of that bearing), None elsewhere. Its energy is the
    height above the threshold plus the kinetic energy from the speed flown now
    (``final_energy_ft + start_energy_ft``) down to the approach speed; flown at
    ``r = distance / energy``: exact for ``r`` in the final's range, else arriving high
    (``excess_ft``, more energy than the steepest final dissipates) or low."""
    start = setup.start
    dx, dy = threshold.x_ft - start.x_ft, threshold.y_ft - start.y_ft
    ground_ft = math.hypot(dx, dy)
    if ground_ft < 1.0:
        return None
    bearing = math.degrees(math.atan2(dx, dy)) % 360.0
    final_air = _final_air(setup.wind, bearing)  # in wind the track is the bearing, the nose the air heading
    if final_air is None:
        return None
    k_ground, h_air = final_air
    dist_ft = ground_ft / k_ground  # air distance to the threshold along the final
    if setup.wind is None:
        h_air = bearing
    if abs(angle_diff_deg(bearing, threshold.heading_deg)) > STRAIGHT_IN_ALIGN_DEG \
            or abs(angle_diff_deg(start.heading_deg, h_air)) > STRAIGHT_IN_HEADING_DEG:
        return None
    height_ft = start.z_ft - threshold.z_ft
    kinetic_ft = setup.final_energy_ft + setup.start_energy_ft
    if height_ft <= 0.0 or kinetic_ft < 0.0 or height_ft < setup.final_floor_ft:
        # at or below the threshold, slower than the approach speed already, or below the least
        # height a final can start at (the guidance flares there: 1549 from t+40 in 8 kt turned onto
        # KTEB 24's final 93 ft above it at 214 KCAS, 2.6 nm out, was called reachable, flared at
        # once and floated to the ground 9,400 ft short)
        return None
    energy_ft = height_ft + kinetic_ft
    lo, hi = setup.ratio_range
    r = dist_ft / energy_ft
    if r > hi * (1.0 + 1e-12):  # too little energy even configured late
        ratio, error = hi, energy_ft - dist_ft / hi
    elif r < lo * (1.0 - 1e-12):  # more than the steepest final dissipates
        ratio, error = lo, energy_ft - dist_ft / lo
    else:
        ratio, error = r, 0.0
    if error > height_ft:
        return None  # more energy to spare than height: not a final from here (the construction's answer stands)
    ok = abs(error) <= EXACT_TOLERANCE_FT
    path = dubins.DubinsPath("LSL", (0.0, 0.0, 0.0), setup.radius_ft, (start.x_ft, start.y_ft, h_air))
    aligned = Pose(start.x_ft, start.y_ft, start.z_ft, h_air)
    # arriving ``error`` above the threshold at the approach speed (below it when negative)
    return _build(aligned, threshold, path, 0, "", dist_ft, height_ft - error, setup.g_turn, setup.g0,
                  setup.bank_deg, kinetic_ft, reachable=ok, arrival_error_ft=error,
                  deficit_ft=0.0 if ok else max(-error, 0.0), excess_ft=0.0 if ok else max(error, 0.0),
                  evaluations=0, final_ratio=ratio, family=STRAIGHT_IN if ok else "", wind=setup.wind)


def _energy_start(setup: _Setup) -> Pose:
    """The start as the path before the final sees it: its height plus ``start_energy_ft``
    (held at best glide's CAS, the kinetic energy of a start faster than it is flown into
    distance like height; a slower one is paid for in height)."""
    s = setup.start
    return s if setup.start_energy_ft == 0.0 else Pose(s.x_ft, s.y_ft, s.z_ft + setup.start_energy_ft, s.heading_deg)


def _construct(setup: _Setup, threshold: Pose) -> PlannedPath:
    """The paper's construction, made exact by the families where it is not."""
    start, start_t, lengths_to, radius = _energy_start(setup), setup.start_t, setup.lengths_to, setup.radius_ft
    settle, settle_step = setup.settle, setup.settle_step
    g_turn, g0, g_dirty, e_min_ft, u_min_ft = setup.g_turn, setup.g0, setup.g_dirty, setup.e_min_ft, setup.u_min_ft
    spiral_cost_ft = 2.0 * math.pi * radius / g_turn
    ux, uy = math.sin(math.radians(threshold.heading_deg)), math.cos(math.radians(threshold.heading_deg))
    height_ft = start.z_ft - threshold.z_ft
    wind = setup.wind
    final_air = _final_air(wind, threshold.heading_deg)
    if final_air is None:
        return _no_final(setup, threshold)
    k_ground, h_air = final_air  # ground ft per air ft on the final, the final's air heading (crab)
    t_circle_s = 0.0 if wind is None else 2.0 * math.pi * radius / wind.v_fps
    wx, wy, v_fps = (0.0, 0.0, 0.0) if wind is None else (wind.wx_fps, wind.wy_fps, wind.v_fps)
    evaluations = 0
    tables: dict[float, dict] = {}  # spiral time (s) -> {w: solve's answer}; one table in still air
    lengths_at: dict[float, tuple[list[float], list[float]]] = {}  # in wind: spiral time -> sorted w, Dubins length

    def solved_at(n: int = 0, t_sp_s: float | None = None) -> dict:
        key = 0.0 if wind is None else (n * t_circle_s if t_sp_s is None else t_sp_s)
        return tables.setdefault(key, {})

    def solve(w_ft: float, n: int = 0, t_sp_s: float | None = None) -> tuple[float, str, tuple[float, float, float]]:
        """Height left at the threshold with no spiral's height, and the Dubins part, for a
        final ``w`` longer than its shortest, ``e_min + u_min`` (with no energy budget
        and no least final height, ``w`` is ``e``); the Dubins part as word and
        segment lengths (:func:`_path` makes the path of the one kept). In wind the
        Dubins part intercepts the final's start as the air carries it, after ``n``
        whole turns (``t_sp_s`` of them at another bank); in still air ``n`` changes nothing."""
        nonlocal evaluations
        key = 0.0 if wind is None else (n * t_circle_s if t_sp_s is None else t_sp_s)  # solved_at's
        solved = tables.get(key)
        if solved is None:
            solved = tables[key] = {}
        else:
            hit = solved.get(w_ft)
            if hit is not None:  # Brent's root, the grid scan and every spiral count revisit points
                return hit
        u_ft = u_min_ft + w_ft  # final length that loses height
        e_ft = e_min_ft + u_ft
        if wind is None:
            evaluations += 1
            goal = (threshold.x_ft - e_ft * ux, threshold.y_ft - e_ft * uy, threshold.heading_deg)
            word, (a, b, c) = lengths_to(*goal)
        else:
            eg = e_ft * k_ground
            t_sp = key
            found = lengths_at.get(t_sp)
            gx, gy = threshold.x_ft - eg * ux, threshold.y_ft - eg * uy
            if found is None:  # a new spiral time: from the nearest one's lengths (the drift of the turns between them aside)
                ws, ls = lengths_at[t_sp] = ([], [])
                near = min((t for t in lengths_at if lengths_at[t][0]), key=lambda t: abs(t - t_sp), default=None)
                guess = 0.0 if near is None else _predict(*lengths_at[near], w_ft)
                settled = settle(gx, gy, h_air, wx, wy, v_fps, t_sp, guess, INTERCEPT_TOL_FT, INTERCEPT_FAST)
                if settled[0] is not None:
                    ws.append(w_ft)
                    ls.append(settled[1][0] + settled[1][1] + settled[1][2])
            else:  # the guess from the lengths found; w and its length kept where it settles
                ws, ls = found
                settled = settle_step(gx, gy, h_air, wx, wy, v_fps, t_sp, ws, ls, w_ft, INTERCEPT_TOL_FT,
                                      INTERCEPT_FAST)
            if settled[0] is None:
                settled = _intercept_search(start_t, radius, lengths_to, gx, gy, h_air, wind, t_sp, *settled[1:])
                i = bisect.bisect(ws, w_ft)
                ws.insert(i, w_ft)
                ls.insert(i, settled[1][0] + settled[1][1] + settled[1][2])
            word, (a, b, c), count = settled
            evaluations += count
        # _height_loss_ft of the path, the same sums in the same order
        loss = (a + c) / g_turn + b / g0 if word[1] == "S" else (a + b + c) / g_turn + 0 / g0
        out = solved[w_ft] = height_ft - loss - u_ft / g_dirty, word, (a, b, c)
        return out

    grids: dict[tuple[float, int], tuple[list[float], list[float]]] = {}

    def scan(hi_ft: float, n: int = 0) -> tuple[list[float], list[float]]:
        """``w`` on a 33-point grid over ``[0, hi]`` and the height left there with no
        spiral (for every spiral count whose bracket is ``hi``; in wind, per count)."""
        key = (hi_ft, 0 if wind is None else n)
        hit = grids.get(key)
        if hit is None:
            w = _linspace(0.0, hi_ft, 33)
            hit = grids[key] = w, [solve(x, n)[0] for x in w]
        return hit

    def build(path, n_spiral, direction, w_ft, **kw):
        path = dubins.DubinsPath(path[0], path[1], radius, start_t)
        u_ft = u_min_ft + w_ft
        return _build(start, threshold, path, n_spiral, direction, e_min_ft + u_ft, u_ft / g_dirty,
                      g_turn, g0, setup.bank_deg, setup.final_energy_ft, evaluations=evaluations,
                      final_ratio=g_dirty, wind=wind, **kw)

    def family_build(found):
        """The plan of a family's exact solution (see :func:`_final_ratio_family` and the others)."""
        family, word, lengths, n_spiral, spiral_bank, e_ft, drop_ft, ratio, error = found
        path = dubins.DubinsPath(word, lengths, radius, start_t)
        direction = _spiral_direction(word, lengths, setup.spiral) if n_spiral else ""
        return _build(start, threshold, path, n_spiral, direction, e_ft, drop_ft, g_turn, g0, setup.bank_deg,
                      setup.final_energy_ft, evaluations=evaluations, final_ratio=ratio, reachable=True,
                      arrival_error_ft=error, deficit_ft=0.0, family=family, spiral_bank_deg=spiral_bank,
                      airspeed_kt=setup.airspeed_kt, model=setup.model, wind=wind)

    excess0, *path0 = solve(0.0)
    ratio_lo, ratio_hi = setup.ratio_range
    use_ratio = FINAL_RATIO in setup.families and setup.search == "exact" and ratio_lo < ratio_hi
    if excess0 < 0.0:
        if use_ratio:  # a final flown cleaner than nominal may still reach
            found = _final_ratio_family(setup, threshold, solve, solved_at, height_ft, spiral_cost_ft, 1)
            if found is not None:
                return family_build(found)
        return build(path0, 0, "", 0.0, reachable=False, arrival_error_ft=excess0, deficit_ft=-excess0, family="")
    n_spiral = int(excess0 // spiral_cost_ft)

    if setup.search == "linear":
        spiral_ft = n_spiral * spiral_cost_ft
        e_ft, (left, *path) = 0.0, solve(0.0, n_spiral)
        while left - spiral_ft > LINEAR_TOLERANCE_FT and e_ft < MAX_EXTENSION_FT:
            e_ft += LINEAR_STEP_FT
            left, *path = solve(e_ft, n_spiral)
        error = left - spiral_ft
        direction = _spiral_direction(path[0], path[1], setup.spiral) if n_spiral else ""
        ok = -EXACT_TOLERANCE_FT < error <= LINEAR_TOLERANCE_FT  # the paper's tolerance
        return build(path, n_spiral, direction, e_ft, reachable=ok, arrival_error_ft=error,
                     deficit_ft=0.0 if ok or error > 0.0 else -error,
                     excess_ft=0.0 if ok or error < 0.0 else error, family=NOMINAL if ok else "")
    else:
        # Most spirals first; where the Dubins length jumps (the goal slipping
        # behind the aircraft) no root may exist, and one turn fewer has one. In
        # wind a turn's drift moves the final's start: one more count is tried.
        best = None
        for n in range(n_spiral + (wind is not None), -1, -1):
            spiral_ft = n * spiral_cost_ft
            left0, *p0 = solve(0.0, n)
            e_ft, path, error = _solve_extension(lambda w, n=n: solve(w, n), lambda hi, n=n: scan(hi, n),
                                                 left0 - spiral_ft, p0, spiral_ft, spiral_cost_ft * g_dirty)
            if best is None or _preference(error) < _preference(best[3]):
                best = (n, e_ft, path, error)
            if abs(error) <= EXACT_TOLERANCE_FT / 2:
                break
        n_spiral, e_ft, path, error = best
    if abs(error) <= EXACT_TOLERANCE_FT:  # the paper's construction arrives exactly
        direction = _spiral_direction(path[0], path[1], setup.spiral) if n_spiral else ""
        return build(path, n_spiral, direction, e_ft, reachable=True, arrival_error_ft=error, deficit_ft=0.0)
    # No exact root at the nominal ratio with whole turns at the planned bank: the families.
    for family in setup.families:
        if family == FINAL_RATIO:
            found = _final_ratio_family(setup, threshold, solve, solved_at, height_ft, spiral_cost_ft,
                                        n_spiral + 2) if use_ratio else None
        elif family == SPIRAL_BANK:
            found = _spiral_bank_family(setup, solved_at(0), spiral_cost_ft, solve)
        elif family == STRAIGHT_IN:
            continue  # tried after the construction (_plan_to)
        else:
            found = _word_family(setup, threshold, solve, height_ft, spiral_cost_ft, n_spiral, final_air)
        if found is not None:
            return family_build(found)
    direction = _spiral_direction(path[0], path[1], setup.spiral) if n_spiral else ""
    return build(path, n_spiral, direction, e_ft, reachable=False, arrival_error_ft=error,
                 deficit_ft=max(-error, 0.0), excess_ft=max(error, 0.0), family="")


#: The Dubins part's intercept of a final start moving with the air: solved to this (ft of length) ...
INTERCEPT_TOL_FT = 0.01
#: ... in at most this many fixed-point steps before bracketing (a word change between
#: iterates can cycle), and at most this many along one word.
INTERCEPT_FAST = 8
INTERCEPT_ITERATIONS = 40


def _predict(ws: list[float], ls: list[float], w_ft: float) -> float:
    """The Dubins length at ``w`` from those found (``ws`` sorted): linear between or beyond
    the nearest two, the intercept's first guess (0 with none)."""
    if not ws:
        return 0.0
    if len(ws) == 1:
        return ls[0]
    i = min(max(bisect.bisect(ws, w_ft), 1), len(ws) - 1)
    w0, w1 = ws[i - 1], ws[i]
    return ls[i] if w1 == w0 else ls[i - 1] + (ls[i] - ls[i - 1]) * (w_ft - w0) / (w1 - w0)


def _least_air_distance_ft(dx_ft: float, dy_ft: float, wind: _AirMass) -> float:
    """The least air distance that reaches a point ``(dx, dy)`` away over the ground:
    flown straight in the air mass at ``v``, the earliest ``t`` with ``|d - W t| = v t``
    (any path, Dubins or not, takes at least that long)."""
    wx, wy, v = wind.wx_fps, wind.wy_fps, wind.v_fps
    dw, d2, a = dx_ft * wx + dy_ft * wy, dx_ft * dx_ft + dy_ft * dy_ft, v * v - (wx * wx + wy * wy)
    if d2 == 0.0:
        return 0.0
    if a <= 0.0:
        return 0.0  # a wind at least the airspeed: no bound
    return v * (math.sqrt(dw * dw + a * d2) - dw) / a


def _final_air(wind: _AirMass | None, heading_deg: float) -> tuple[float, float] | None:
    """The final over the ground along ``heading_deg`` (grid) flown through ``wind``:
    ``(ground ft per air ft, air heading deg)``; ``(1, heading)`` in still air; None
    where the final's airspeed cannot hold the track (a crosswind at least the airspeed,
    or a headwind that stops it)."""
    if wind is None:
        return 1.0, heading_deg
    ux, uy = math.sin(math.radians(heading_deg)), math.cos(math.radians(heading_deg))
    along = wind.wx_fps * ux + wind.wy_fps * uy  # tailwind +
    cross2 = wind.wx_fps ** 2 + wind.wy_fps ** 2 - along ** 2
    v = wind.vf_fps
    if cross2 >= v * v:
        return None
    vg = along + math.sqrt(v * v - cross2)
    if vg <= 0.05 * v:
        return None
    ax, ay = vg * ux - wind.wx_fps, vg * uy - wind.wy_fps  # air velocity: ground velocity less the wind
    return vg / v, math.degrees(math.atan2(ax, ay)) % 360.0


def _intercept(start_t, radius_ft: float, lengths_to, gx_ft: float, gy_ft: float, h_air_deg: float,
               wind: _AirMass, t_sp_s: float, l0_ft: float, settle=None):
    """The Dubins part (word, lengths, solves spent) to a point fixed over the ground,
    ``(gx, gy)``, reached on air heading ``h_air_deg``, flown in the air mass: the goal in
    the air frame is that point less the wind times the time to get there, ``l / v +
    t_sp`` for a Dubins length ``l`` and ``t_sp`` of whole turns after it (McGee, Spry and
    Hedrick 2005: a target moving with minus the wind). ``l`` is a root of ``phi(l) =
    D(goal(l)) - l``, ``D`` the shortest length (``lengths_to(x, y, h)``).

    ``phi`` is a contraction by about ``W / v`` where the shortest word holds: fixed-point
    steps from ``l0`` (secant steps while the word holds) settle in a few solves
    (:func:`_settle_py`, or ``settle``, the compiled kernel's same steps: ``_settler``).
    Where the shortest word changes between iterates they can cycle: ``phi`` is bracketed from
    ``phi(0) >= 0`` (``D`` is never negative) to where it is negative (it falls as ``(W/v
    - 1) l`` at most) and Brent's method finds its sign change; at a jump of ``D`` (no
    root of the shortest word) the word on the near side, continuous across it, is
    followed to its own root (:func:`_intercept_word`): the earliest interception any
    word makes there."""
    if settle is None:
        settle = partial(_settle_py, lengths_to, start_t, radius_ft)
    settled = settle(gx_ft, gy_ft, h_air_deg, wind.wx_fps, wind.wy_fps, wind.v_fps, t_sp_s, l0_ft, INTERCEPT_TOL_FT,
                     INTERCEPT_FAST)
    if settled[0] is not None:
        return settled
    return _intercept_search(start_t, radius_ft, lengths_to, gx_ft, gy_ft, h_air_deg, wind, t_sp_s, *settled[1:])


def _intercept_search(start_t, radius_ft: float, lengths_to, gx_ft: float, gy_ft: float, h_air_deg: float,
                      wind: _AirMass, t_sp_s: float, alternated: bool, entries):
    """:func:`_intercept` where its fixed-point steps did not settle: ``alternated`` and
    ``entries`` (every ``(l, phi, word, lengths)`` they evaluated) are what ``settle`` returned."""
    wx, wy, inv_v = wind.wx_fps, wind.wy_fps, 1.0 / wind.v_fps
    seen: dict[float, tuple[float, str, tuple[float, float, float]]] = {l: (f, w, ls) for l, f, w, ls in entries}

    def phi(l_ft: float) -> float:
        hit = seen.get(l_ft)
        if hit is None:
            t = l_ft * inv_v + t_sp_s
            word, lengths = lengths_to(gx_ft - wx * t, gy_ft - wy * t, h_air_deg)
            hit = seen[l_ft] = (lengths[0] + lengths[1] + lengths[2] - l_ft, word, lengths)
        return hit[0]

    if alternated:
        # the shortest word alternates between iterates: a jump between them; the word
        # before it (phi > 0) continues past it to its own root
        near = max((x for x, (fx, _, _) in seen.items() if fx > 0.0), default=None)
        found = None if near is None else _continue_word(start_t, radius_ft, gx_ft, gy_ft, h_air_deg, wind,
                                                         t_sp_s, near, seen[near][1], seen[near][2])
        if found is not None:
            return seen[near][1], found, len(seen) + 1
    if abs(phi(0.0)) <= INTERCEPT_TOL_FT:
        return seen[0.0][1], seen[0.0][2], len(seen)
    hi = max(seen) + 1.0
    while phi(hi) >= 0.0 and hi < MAX_EXTENSION_FT:
        hi = min(2.0 * hi + 1000.0, MAX_EXTENSION_FT)
    ls = sorted(seen)  # the first sign change among the points seen (phi(0) >= 0)
    j = next(i for i, x in enumerate(ls) if seen[x][0] < 0.0) if phi(hi) < 0.0 else len(ls) - 1
    lo, hi = ls[max(j - 1, 0)], ls[j]
    x, across = _brent(phi, lo, hi, phi(lo), phi(hi))
    if across is None or abs(phi(x)) <= ROOT_FTOL_FT:
        return seen[x][1], seen[x][2], len(seen)
    near = x if phi(x) > 0.0 else across  # the side before the jump: its word continues past it
    word, lengths = seen[near][1], seen[near][2]
    found = _continue_word(start_t, radius_ft, gx_ft, gy_ft, h_air_deg, wind, t_sp_s, near, word, lengths)
    if found is not None:
        return word, found, len(seen) + 1
    return word, lengths, len(seen)  # not settled: the plan's ground check reports it


def _settle_py(lengths_to, start_t, radius_ft, gx_ft, gy_ft, h_air_deg, wx_fps, wy_fps, v_fps, t_sp_s, l0_ft,
               tol_ft, fast):
    """The intercept's fixed-point steps (:func:`_intercept`): from ``l0`` at most ``fast``
    steps of :func:`_intercept_step` until ``|phi| <= tol_ft``. Settled: ``(word, lengths,
    solves)``; else ``(None, alternated, seen)``, ``alternated`` when the shortest word
    alternated between iterates (a jump between them) and ``seen`` every ``(l, phi, word,
    lengths)`` evaluated, in order. ``planner/_dubins_fast.c``'s ``intercept`` is this,
    operation for operation."""
    inv_v = 1.0 / v_fps
    l_ft = max(l0_ft, 0.0)
    t = l_ft * inv_v + t_sp_s
    word, lengths = lengths_to(gx_ft - wx_fps * t, gy_ft - wy_fps * t, h_air_deg)
    f = lengths[0] + lengths[1] + lengths[2] - l_ft
    if abs(f) <= tol_ft:  # the first guess holds (the search's neighbours predict it)
        return word, lengths, 1
    seen: dict[float, tuple[float, str, tuple[float, float, float]]] = {l_ft: (f, word, lengths)}
    th0 = math.radians(90.0 - start_t[2])
    prev, words, alternated = None, [], False
    for _ in range(fast):
        hit = seen.get(l_ft)
        if hit is None:
            t = l_ft * inv_v + t_sp_s
            word, lengths = lengths_to(gx_ft - wx_fps * t, gy_ft - wy_fps * t, h_air_deg)
            hit = seen[l_ft] = (lengths[0] + lengths[1] + lengths[2] - l_ft, word, lengths)
        f, word, lengths = hit
        if abs(f) <= tol_ft:
            return word, lengths, len(seen)
        step = _intercept_step(l_ft, f, prev[:2] if prev is not None and prev[2] == word else None, word,
                               lengths[0], th0, radius_ft, wx_fps, wy_fps, v_fps)
        if prev is not None and prev[2] != word and len(words) >= 2 and words[-2] == word:
            alternated = True
            break
        words.append(word)
        prev = (l_ft, f, word)
        l_ft = max(l_ft + step, 0.0)
    return None, alternated, [(x, *hit) for x, hit in seen.items()]


def _settle_step_py(settle, gx_ft, gy_ft, h_air_deg, wx_fps, wy_fps, v_fps, t_sp_s, ws, ls, w_ft, tol_ft, fast):
    """``settle`` from the Dubins length the lengths found predict at ``w`` (``ws`` sorted,
    ``ls`` their lengths: :func:`_predict`); where it settles, ``w`` and its length are
    inserted in ``ws`` and ``ls`` (``bisect.bisect``'s place). Returns what ``settle`` does.
    The compiled kernel's ``settle_step`` is this, operation for operation."""
    i = bisect.bisect(ws, w_ft)
    settled = settle(gx_ft, gy_ft, h_air_deg, wx_fps, wy_fps, v_fps, t_sp_s, _predict(ws, ls, w_ft), tol_ft, fast)
    if settled[0] is not None:
        a, b, c = settled[1]
        ws.insert(i, w_ft)
        ls.insert(i, a + b + c)
    return settled


def _settler(start_t, radius_ft: float, lengths_to, step: bool = False):
    """The ``settle`` of :func:`_intercept` from one start (with ``step``, its
    :func:`_settle_step_py`): the compiled kernel's where it is built (``lengths_to`` is
    then its ``shortest``), else the Python ones."""
    compiled = getattr(dubins._fast, "settle_step" if step else "intercept", None)
    if compiled is not None:
        return partial(compiled, *start_t, float(radius_ft))
    settle = partial(_settle_py, lengths_to, start_t, radius_ft)
    return partial(_settle_step_py, settle) if step else settle


def _intercept_step(l_ft: float, f_ft: float, prev, word: str, first_ft: float, th0_rad: float, radius_ft: float,
                    wx_fps: float, wy_fps: float, v_fps: float) -> float:
    """The next change of the Dubins length in the intercept's root search of ``phi(l) =
    D(goal(l)) - l`` (``f = phi(l)``): a secant step from ``prev = (l, phi)`` of the same
    word; else Newton's, ``D`` growing along a straight's direction as the goal moves by
    minus the wind (the first arc ``first_ft`` long from math heading ``th0``); else a
    fixed-point step (three arcs)."""
    if prev is not None and f_ft != prev[1]:
        return -f_ft * (l_ft - prev[0]) / (f_ft - prev[1])
    if word[1] == "S":
        th = th0_rad + (first_ft if word[0] == "L" else -first_ft) / radius_ft
        slope = -1.0 - (wx_fps * math.cos(th) + wy_fps * math.sin(th)) * (1.0 / v_fps)
        return -f_ft / slope if slope < -0.05 else f_ft
    return f_ft


def _continue_word(start_t, radius_ft, gx_ft, gy_ft, h_air_deg, wind, t_sp_s, l_ft, word, lengths):
    """The lengths of ``word`` (the shortest at ``l_ft``, ``lengths`` there) followed to its
    own intercept root (:func:`_intercept_word`), or None."""
    t = l_ft / wind.v_fps + t_sp_s
    goal = (gx_ft - wind.wx_fps * t, gy_ft - wind.wy_fps * t, h_air_deg)
    branch = 0
    if word[1] != "S":  # which of a three-arc word's two branches the shortest one is
        ccc = [lens for w, lens in dubins._word_lengths(start_t, goal, radius_ft) if w == word]
        branch = min(range(len(ccc)), key=lambda i: abs(sum(ccc[i]) - sum(lengths)), default=0)
    found = _intercept_word(start_t, gx_ft, gy_ft, h_air_deg, radius_ft, (word, branch), wind, t_sp_s, l_ft)
    return None if found is None else tuple(map(float, found))


def _no_final(setup: _Setup, threshold: Pose) -> PlannedPath:
    """The plan to a runway whose final the wind makes unflyable: unreachable, short by
    the whole height (it is never chosen and never the closest miss of a flyable one)."""
    height_ft = setup.start.z_ft - threshold.z_ft
    path = dubins.DubinsPath("LSL", (0.0, 0.0, 0.0), setup.radius_ft, setup.start_t)
    deficit = max(height_ft, 0.0) + setup.final_energy_ft + 1.0
    return _build(setup.start, threshold, path, 0, "", 0.0, 0.0, setup.g_turn, setup.g0, setup.bank_deg,
                  setup.final_energy_ft, reachable=False, arrival_error_ft=-deficit, deficit_ft=deficit,
                  evaluations=0, final_ratio=0.0, family="", wind=setup.wind)


def _check_energy_ft(name: str, value: float) -> float:
    """A kinetic energy height difference in ft, finite and within +-20,000 ft."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or abs(value) > 20000.0:
        raise ValueError(f"{name} must be a finite number in [-20000, 20000] ft, got {value!r}")
    return float(value)


def _check_height_ft(name: str, value: float, hi_ft: float) -> float:
    """Validate a height budget in ft, ``0 <= value <= hi_ft``; below a thousandth of a
    foot it is none (0)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not 0.0 <= value <= hi_ft:
        raise ValueError(f"{name} must be a finite number in [0, {hi_ft:g}] ft, got {value!r}")
    return float(value) if value >= 1e-3 else 0.0


def final_energy_ft(glide_tas_kt: float, approach_tas_kt: float) -> float:
    """Kinetic energy height (ft) released slowing from ``glide_tas_kt`` to ``approach_tas_kt``."""
    for name, v in (("glide_tas_kt", glide_tas_kt), ("approach_tas_kt", approach_tas_kt)):
        if not isinstance(v, (int, float)) or not math.isfinite(v) or not 0.0 < v < 1000.0:
            raise ValueError(f"{name} must be a finite true airspeed in (0, 1000) kt, got {v!r}")
    return max(glide_tas_kt ** 2 - approach_tas_kt ** 2, 0.0) / (2.0 * G_KN2_PER_FT)


#: Brent's method stops once the arrival is this close (ft): far inside EXACT_TOLERANCE_FT.
ROOT_FTOL_FT = 1e-3
#: ... or once the bracket is this narrow (ft of e) ...
ROOT_XTOL_FT = 1e-4
#: ... or once it is narrower than this (ft) with the height left changing by more
#: than 1 ft per ft across it: a jump of the Dubins length, not a root.
JUMP_WIDTH_FT = 0.01


def _brent(f, a: float, b: float, fa: float, fb: float) -> tuple[float, float | None]:
    """A root of ``f`` in ``[a, b]`` (``fa``, ``fb`` of opposite signs or zero):
    Brent's method (van Wijngaarden-Dekker-Brent), stopped by ``ROOT_FTOL_FT``,
    ``ROOT_XTOL_FT`` or a jump (``JUMP_WIDTH_FT``). Returns the last point evaluated
    and, at a jump, the point across it (evaluated too), else None."""
    c, fc = b, fb
    d = e = b - a
    while True:
        if (fb > 0.0 and fc > 0.0) or (fb < 0.0 and fc < 0.0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol1 = 4.4e-16 * abs(b) + 0.5 * ROOT_XTOL_FT
        xm = 0.5 * (c - b)
        if abs(xm) <= tol1 or abs(fb) <= ROOT_FTOL_FT:
            return b, None
        if abs(xm) <= 0.5 * JUMP_WIDTH_FT and abs(fc - fb) > 2.0 * abs(xm):
            return b, c  # a jump
        if abs(e) >= tol1 and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * xm * s
                q = 1.0 - s
            else:
                q, r = fa / fc, fb / fc
                p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            p = abs(p)
            if 2.0 * p < min(3.0 * xm * q - abs(tol1 * q), abs(e * q)):
                e, d = d, p / q
            else:
                d = e = xm
        else:
            d = e = xm
        a, fa = b, fb
        b += d if abs(d) > tol1 else (tol1 if xm > 0.0 else -tol1)
        fb = f(b)


def _solve_extension(solve, scan, left0_ft, path0, spiral_ft, first_guess_ft):
    """Smallest-effort root of ``height left(e) = 0``: bracket, then Brent's method.

    The shortest Dubins length can jump where the best word changes; if Brent
    lands on such a jump the bracket is scanned for a root where it is continuous
    (``scan(hi)``: grid and height left with no spiral). Both sides of
    every jump found are candidates (with no root, the least high arrival is
    preferred to a low one: it is what the families start from and, if they find
    nothing, the excess reported).
    """
    if left0_ft <= 1e-6:
        return 0.0, path0, left0_ft

    def residual(e_ft: float) -> float:
        return solve(e_ft)[0] - spiral_ft

    def candidate(e_ft: float):
        left, *path = solve(e_ft)  # evaluated already: a cache hit
        return e_ft, path, left - spiral_ft

    hi = max(first_guess_ft, 1.0)
    while (f_hi := residual(hi)) > 0.0:
        if hi >= MAX_EXTENSION_FT:
            return candidate(hi)
        hi = min(2.0 * hi, MAX_EXTENSION_FT)
    e_ft, across = _brent(residual, 0.0, hi, left0_ft, f_hi)
    best = candidate(e_ft)
    if abs(best[2]) <= EXACT_TOLERANCE_FT / 2:
        return best
    found = [(0.0, path0, left0_ft), best]
    if across is not None:
        found.append(candidate(across))
    best = min(found, key=lambda c: _preference(c[2]))
    grid, left = scan(hi)
    values = [x - spiral_ft for x in left]
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if fa > 0.0 >= fb:  # searched even where it holds a jump found already: a root may lie beside it
            e, across = _brent(residual, a, b, fa, fb)
            for c in (candidate(e),) if across is None else (candidate(e), candidate(across)):
                if _preference(c[2]) < _preference(best[2]):
                    best = c
            if abs(best[2]) <= EXACT_TOLERANCE_FT / 2:
                break
    return best


def _preference(error_ft: float) -> tuple[int, float]:
    """Order of merit of an arrival error the search found: exact, then high (the
    plan reported when no family closes it, with its ``excess_ft``), then low."""
    if abs(error_ft) <= EXACT_TOLERANCE_FT / 2:
        return 0, abs(error_ft)
    return (1, error_ft) if error_ft > 0 else (2, -error_ft)


def _final_ratio_family(setup, threshold, solve, solved_at, height_ft, spiral_cost_ft, n_count):
    """The exact plan with the final flown at the ratio closest to nominal, or None.

    With ``n`` whole turns at the planned bank and the final ``e`` long (the goal of
    the Dubins part ``e`` before the threshold), the final starts ``D(e) = height -
    Dubins loss - n * spiral cost`` above the threshold and has ``D + final_energy``
    of total energy height to dissipate over ``e``: it is flown at ``r = e / (D +
    final_energy)``, which must lie in ``setup.ratio_range``, with ``D`` at least the
    least final height. No ``e`` has ``r`` nominal (that would be the paper's root), so
    the best ``r`` lies where the Dubins length jumps, at a bound of the feasible
    set, or at an extremum: ``e`` on a grid from the shortest final the steep ratio
    allows, every point the nominal search evaluated (jump sides among them), then
    bisection to the boundary beside the best point. Returns the ``found`` tuple of
    ``_plan_to.family_build``. ``solve(w, n)`` and ``solved_at(n)`` are ``_construct``'s
    (in still air ``n`` changes nothing; in wind it is the drift of ``n`` turns).
    """
    lo, hi = setup.ratio_range
    gd, ek, min_h = setup.g_dirty, setup.final_energy_ft, setup.min_final_height_ft
    e_base = setup.e_min_ft + setup.u_min_ft  # e at w = 0
    w_lo = lo * (ek + min_h) - e_base  # the shortest final: flown at the steep ratio
    start = setup.start
    dist_ft = math.hypot(start.x_ft - threshold.x_ft, start.y_ft - threshold.y_ft)
    # The least energy any plan of this family needs: its final is e >= e_lo = lo (ek +
    # min_h) long and dissipates at least e / hi; the path before it at least the straight
    # line from the start to the final's start, at best at g0. Along e that total only
    # grows (d/de >= 1/hi - 1/g0 > 0), so e_lo decides: short of it there is no plan.
    e_lo = lo * (ek + min_h)
    h_rad = math.radians(threshold.heading_deg)
    if setup.wind is None:
        to_final_ft = math.hypot(start.x_ft - (threshold.x_ft - e_lo * math.sin(h_rad)),
                                 start.y_ft - (threshold.y_ft - e_lo * math.cos(h_rad)))
    else:  # the final's start (at least e_lo before the threshold over the ground) reached through the air
        k_ground = _final_air(setup.wind, threshold.heading_deg)[0]
        e_g = e_lo * k_ground
        to_final_ft = _least_air_distance_ft(threshold.x_ft - e_g * math.sin(h_rad) - start.x_ft,
                                             threshold.y_ft - e_g * math.cos(h_rad) - start.y_ft, setup.wind)
    if height_ft + ek < to_final_ft / setup.g0 + e_lo / hi:
        return None
    reach_ft = dist_ft + 4.0 * setup.radius_ft
    w_hi = max(max(solved_at(0)), reach_ft - e_base, 1.0)
    grid = _linspace(w_lo, w_hi, FAMILY_GRID)
    for n in range(n_count if setup.wind is not None else 1):
        for w in grid:
            solve(w, n)

    def score(w, n, left=None):
        """``(|r - nominal|, r, D, e)`` of the plan with ``n`` turns and ``e(w)``, None where infeasible
        (``left``: ``solve(w, n)[0]`` when known)."""
        if left is None:
            left = solve(w, n)[0]
        e = e_base + w
        d = left + (setup.u_min_ft + w) / gd - n * spiral_cost_ft  # height at the final's start
        energy = d + ek
        if e <= 0.0 or energy <= 0.0 or d < min_h - 1e-6:
            return None
        r = e / energy
        if not lo * (1.0 - 1e-12) <= r <= hi * (1.0 + 1e-12):
            return None
        return abs(r - gd), r, d, e

    best = None  # (score, n, w)
    for n in range(n_count):
        table = solved_at(n)  # solve(w, n) of every w in it
        for w in sorted(table):
            sc = score(w, n, table[w][0])
            if sc is not None and (best is None or sc[0] < best[0][0]):
                best = (sc, n, w)
    if best is None:
        return None
    (_, r_best, _, _), n, w_best = best
    side = r_best > gd
    ws = sorted(solved_at(n))
    i = ws.index(w_best)
    for j in (i - 1, i + 1):  # bisect towards a neighbour across a boundary or a jump
        if not 0 <= j < len(ws):
            continue
        good, bad = w_best, ws[j]
        sb = score(bad, n)
        if sb is not None and (sb[1] > gd) == side:
            continue
        while abs(bad - good) > JUMP_WIDTH_FT:
            mid = 0.5 * (good + bad)
            sm = score(mid, n)
            if sm is not None and (sm[1] > gd) == side:
                good = mid
            else:
                bad = mid
        sg = score(good, n)
        if sg[0] < best[0][0]:
            best = (sg, n, good)
    (_, r, d, e), n, w = best
    _, word, lengths = solve(w, n)
    error = height_ft - _dubins_loss(word, lengths, setup) - n * spiral_cost_ft - d  # 0 up to rounding
    return FINAL_RATIO, word, lengths, n, setup.bank_deg, e, d, r, error


def _linspace(lo: float, hi: float, num: int) -> list[float]:
    """``np.linspace(lo, hi, num).tolist()`` (``num >= 2``), its arithmetic in Python
    floats: ``i * step + lo`` with ``step = (hi - lo) / (num - 1)``, the last point ``hi``
    (numpy's own where the step is zero or not finite)."""
    step = (hi - lo) / (num - 1)
    if step == 0.0 or not math.isfinite(step):
        return np.linspace(lo, hi, num).tolist()
    out = [i * step + lo for i in range(num)]
    out[-1] = hi
    return out


def _dubins_loss(word, lengths, setup) -> float:
    a, b, c = lengths
    return (a + c) / setup.g_turn + b / setup.g0 if word[1] == "S" else (a + b + c) / setup.g_turn


def _spiral_bank_family(setup, solved, spiral_cost_ft, solve=None):
    """The exact plan with whole turns at a bank below the planned one, or None.

    A whole turn at bank ``phi`` costs ``2 pi r(phi) / (g0 cos phi) = 2 pi v^2 /
    (G g0 sin phi)`` of height: continuous and growing as the bank falls, so ``n``
    turns at some bank in ``[SPIRAL_BANK_MIN_DEG, planned]`` burn any height left
    between ``n`` turns' cost at the planned bank and at the shallowest. The Dubins
    part and the final are the paper's (nominal ratio) at a final length the nominal
    search evaluated; of those, the plan with the bank closest to the planned one.
    In wind the turns' time moves the final's start (``solve(w, t_sp_s=...)``): the
    bank is iterated with the height left at its own turns' time.
    """
    k = 2.0 * math.pi * setup.airspeed_kt ** 2 / (G_KN2_PER_FT * setup.g0)  # cost x sin(bank)
    cost_max = k / math.sin(math.radians(SPIRAL_BANK_MIN_DEG))
    best = None  # (bank, w, n)
    for w, (left, _, _) in solved.items():
        if w < 0.0 or left <= 0.0:
            continue
        n = int(left // spiral_cost_ft)  # most turns: the cost per turn closest to the planned bank's
        if n < 1 or left / n > cost_max:
            continue
        bank = math.degrees(math.asin(min(k * n / left, 1.0)))
        bank = min(max(bank, SPIRAL_BANK_MIN_DEG), setup.bank_deg)
        if best is None or bank > best[0]:
            best = (bank, w, n)
    if best is None:
        return None
    bank, w, n = best
    left, word, lengths = solved[w]
    if setup.wind is not None:
        for _ in range(INTERCEPT_ITERATIONS):
            t_sp = n * 2.0 * math.pi * turn_radius_ft(bank, setup.airspeed_kt) / setup.wind.v_fps
            left, word, lengths = solve(w, t_sp_s=t_sp)
            if left <= 0.0:
                return None
            new = min(max(math.degrees(math.asin(min(k * n / left, 1.0))), SPIRAL_BANK_MIN_DEG), setup.bank_deg)
            if abs(new - bank) < 1e-9:
                break
            bank = new
        t_sp = n * 2.0 * math.pi * turn_radius_ft(bank, setup.airspeed_kt) / setup.wind.v_fps
        left, word, lengths = solve(w, t_sp_s=t_sp)
    spiral_ft = n * 2.0 * math.pi * turn_radius_ft(bank, setup.airspeed_kt) / setup.model.path_ratio(bank)
    u = setup.u_min_ft + w
    if setup.wind is not None and abs(left - spiral_ft) > EXACT_TOLERANCE_FT / 2:
        return None
    return SPIRAL_BANK, word, lengths, n, bank, setup.e_min_ft + u, u / setup.g_dirty, setup.g_dirty, left - spiral_ft


def _word_family(setup, threshold, solve, height_ft, spiral_cost_ft, n_spiral, final_air=None):
    """The exact plan along a Dubins word other than the shortest, or None.

    Each word's length is continuous in ``e`` where the word exists (an arc wrapping
    past a full turn is a spiral turn more or less), so the height left along it,
    with ``n`` turns at the planned bank and the nominal final, has roots the
    shortest word's jumps skip. ``e`` on a grid over the nominal bracket, every word
    (both branches of the three-arc ones), Brent's method in each cell where a
    word's height left changes sign; of the exact roots, the shortest path. In wind
    each word intercepts the final's start as the air carries it (:func:`_intercept`,
    the word held), ``final_air`` the final's ``(ground per air ft, air heading)``.
    """
    gd, ux, uy = setup.g_dirty, math.sin(math.radians(threshold.heading_deg)), math.cos(math.radians(threshold.heading_deg))
    e_base = setup.e_min_ft + setup.u_min_ft
    hi = max(2.0 * math.pi * setup.radius_ft * gd / setup.g_turn, 1.0)  # the nominal bracket (n = 0)
    while solve(hi)[0] > 0.0 and hi < MAX_EXTENSION_FT:
        hi = min(2.0 * hi, MAX_EXTENSION_FT)
    start_t, r, wind = setup.start_t, setup.radius_ft, setup.wind
    k_ground, h_air = final_air if final_air is not None else (1.0, threshold.heading_deg)
    t_circle_s = 0.0 if wind is None else 2.0 * math.pi * r / wind.v_fps

    def ground_goal(w):
        e = (e_base + w) * k_ground
        return threshold.x_ft - e * ux, threshold.y_ft - e * uy

    def goal(w):
        e = e_base + w
        return threshold.x_ft - e * ux, threshold.y_ft - e * uy, threshold.heading_deg

    def words(w, n):
        """``{(word, branch): (height left with no spiral, lengths)}`` at ``w``."""
        out, seen = {}, Counter()
        base = height_ft - (setup.u_min_ft + w) / gd
        if wind is None:
            found = dubins._word_lengths(start_t, goal(w), r)
        else:  # the words to where the shortest one meets the moving final start
            l_ft = sum(solve(w, n)[2])
            t = l_ft / wind.v_fps + n * t_circle_s
            gx, gy = ground_goal(w)
            found = dubins._word_lengths(start_t, (gx - wind.wx_fps * t, gy - wind.wy_fps * t, h_air), r)
        for word, lengths in found:
            key = (word, seen[word])
            seen[word] += 1
            out[key] = base - _dubins_loss(word, lengths, setup), lengths
        return out

    last_l: dict = {}  # in wind: (word, branch, n) -> the last length found, the next one's first guess

    def one(w, key, n):
        """``(height left with no spiral, lengths)`` along word ``key`` at ``w``, or None."""
        if wind is None:
            lengths = dubins.word_lengths(start_t, goal(w), r, *key)
        else:
            gx, gy = ground_goal(w)
            guess = last_l.get((key, n))
            lengths = _intercept_word(start_t, gx, gy, h_air, r, key, wind, n * t_circle_s,
                                      sum(solve(w, n)[2]) if guess is None else guess)
            if lengths is not None:
                last_l[(key, n)] = sum(lengths)
        if lengths is None:
            return None
        return height_ft - (setup.u_min_ft + w) / gd - _dubins_loss(key[0], lengths, setup), lengths

    grid = _linspace(0.0, hi, FAMILY_GRID)
    tables = {}
    best = None  # (length, n, w, key, lengths, error)
    for n in range(n_spiral, -1, -1):
        tn = 0 if wind is None else n
        if tn not in tables:
            tables[tn] = [words(w, n) for w in grid]
        table = tables[tn]
        spiral_ft = n * spiral_cost_ft
        for key in sorted({k for t in table for k in t}):
            def f(w, key=key, n=n):
                hit = one(w, key, n)
                return -1e9 if hit is None else hit[0] - spiral_ft  # a vanishing word: a jump
            for a, b, ta, tb in zip(grid[:-1], grid[1:], table[:-1], table[1:]):
                if key not in ta or key not in tb:
                    continue
                fa, fb = ta[key][0] - spiral_ft, tb[key][0] - spiral_ft
                if (fa > 0.0) == (fb > 0.0) and fa != 0.0 and fb != 0.0:
                    continue
                w, _ = _brent(f, a, b, fa, fb)
                hit = one(w, key, n)
                if hit is None or abs(hit[0] - spiral_ft) > EXACT_TOLERANCE_FT / 2:
                    continue
                length = sum(hit[1]) + n * 2.0 * math.pi * r + e_base + w
                if best is None or length < best[0]:
                    best = (length, n, w, key, hit[1], hit[0] - spiral_ft)
    if best is None:
        return None
    _, n, w, key, lengths, error = best
    u = setup.u_min_ft + w
    return DUBINS_WORD, key[0], tuple(map(float, lengths)), n, setup.bank_deg, e_base + w, u / gd, gd, error


def _intercept_word(start_t, gx_ft, gy_ft, h_air_deg, radius_ft, key, wind, t_sp_s, l0_ft):
    """:func:`_intercept` along one word ``key = (word, branch)``: its lengths to the
    moving final start, or None where the word does not exist or does not settle (the
    compiled kernel's ``intercept_word`` where it is built, :func:`_intercept_word_py`'s
    operations)."""
    compiled = getattr(dubins._fast, "intercept_word", None)
    if compiled is None:
        return _intercept_word_py(start_t, gx_ft, gy_ft, h_air_deg, radius_ft, key, wind, t_sp_s, l0_ft)
    return compiled(*start_t, float(radius_ft), gx_ft, gy_ft, h_air_deg, key[0], key[1], wind.wx_fps, wind.wy_fps,
                    wind.v_fps, t_sp_s, l0_ft, INTERCEPT_TOL_FT, INTERCEPT_ITERATIONS)


def _intercept_word_py(start_t, gx_ft, gy_ft, h_air_deg, radius_ft, key, wind, t_sp_s, l0_ft):
    """:func:`_intercept_word` in Python."""
    wx, wy, inv_v = wind.wx_fps, wind.wy_fps, 1.0 / wind.v_fps
    word = key[0]
    th0 = math.radians(90.0 - start_t[2])
    l_ft, prev = max(l0_ft, 0.0), None
    for _ in range(INTERCEPT_ITERATIONS):
        t = l_ft * inv_v + t_sp_s
        lengths = dubins.word_lengths(start_t, (gx_ft - wx * t, gy_ft - wy * t, h_air_deg), radius_ft, *key)
        if lengths is None:
            return None
        f = lengths[0] + lengths[1] + lengths[2] - l_ft  # sum(): the same on 3.11, and the kernel's on 3.12+
        if abs(f) <= INTERCEPT_TOL_FT:
            return lengths
        step = _intercept_step(l_ft, f, prev, word, lengths[0], th0, radius_ft, wx, wy, wind.v_fps)
        prev = (l_ft, f)
        l_ft = max(l_ft + step, 0.0)
    return None


def _spiral_direction(word: str, lengths_ft, spiral: str) -> str:
    if spiral != "auto":
        return "L" if spiral == "left" else "R"
    turns = [c for c, l in zip(word, lengths_ft) if c != "S" and l > 1e-9]  # DubinsPath.segments
    return turns[-1] if turns else "L"


def _build(start, threshold, path, n_spiral, direction, e_ft, final_drop_ft, g_turn, g0, bank_deg,
           final_energy_ft, *, reachable, arrival_error_ft, deficit_ft, evaluations, final_ratio,
           excess_ft=0.0, family=NOMINAL, spiral_bank_deg=None, airspeed_kt=None, model=None,
           wind=None) -> PlannedPath:
    """The plan's legs: the Dubins part at ``bank_deg``, ``n_spiral`` whole turns at
    ``spiral_bank_deg`` (default ``bank_deg``; another bank needs ``airspeed_kt`` and
    ``model`` for its radius and glide ratio), a final of ``e_ft`` losing ``final_drop_ft``
    (lengths in the air mass; ``wind`` drifts them over the ground, module doc).

    In wind a plan called reachable is checked over the ground: its track, the air path
    plus the wind times the time flown, must end within ``EXACT_TOLERANCE_FT`` of the
    threshold (the intercept's fixed point can fail to settle where the word changes);
    one that does not is reported unreachable, short by ``EXACT_TOLERANCE_FT`` more."""
    r = path.radius_ft
    # letter, length, kind, height loss per ft, radius, bank (unsigned)
    legs: list[tuple[str, float, int, float, float, float]] = []
    for letter, length in path.segments():
        legs.append((letter, length, STRAIGHT if letter == "S" else TURN,
                     1.0 / (g0 if letter == "S" else g_turn), r, 0.0 if letter == "S" else bank_deg))
    spiral_r = 0.0
    if n_spiral:
        if spiral_bank_deg is None or spiral_bank_deg == bank_deg:
            spiral_bank_deg, spiral_r, spiral_g = bank_deg, r, g_turn
        else:
            spiral_r, spiral_g = turn_radius_ft(spiral_bank_deg, airspeed_kt), model.path_ratio(spiral_bank_deg)
        legs.append((direction, n_spiral * 2.0 * math.pi * spiral_r, SPIRAL, 1.0 / spiral_g, spiral_r,
                     spiral_bank_deg))
    else:
        spiral_bank_deg = 0.0
    if e_ft > 0.0:
        # a final never climbs: one starting level with the threshold (all its energy
        # kinetic) can come out of the solve a few 1e-7 ft below it
        legs.append(("S", e_ft, FINAL, max(final_drop_ft, 0.0) / e_ft, r, 0.0))
    total = sum(leg[1] for leg in legs)
    ground_miss: object = 0.0
    if wind is not None and not reachable:
        ground_miss = (start, threshold, legs, wind)  # PlannedPath.ground_miss_ft, on first use
    elif wind is not None:
        ground_miss = float(_ground_end_miss_ft(start, threshold, legs, wind))
        if ground_miss > EXACT_TOLERANCE_FT:
            reachable, family = False, ""
            deficit_ft = max(deficit_ft, EXACT_TOLERANCE_FT)
    return _planned_path(
        reachable=reachable, arrival_error_ft=float(arrival_error_ft), deficit_ft=float(deficit_ft),
        length_ft=float(total), turns=path.turns + n_spiral, spiral_turns=n_spiral,
        spiral_direction=direction, extension_ft=float(e_ft), bank_deg=bank_deg, radius_ft=r,
        dubins=path, evaluations=evaluations,
        _legs=(start.x_ft, start.y_ft, start.z_ft, start.heading_deg, tuple(legs),
               final_energy_ft if e_ft > 0.0 else 0.0, _drift(wind)),
        excess_ft=float(excess_ft), final_ratio=float(final_ratio) if e_ft > 0.0 else 0.0, family=family,
        spiral_bank_deg=float(spiral_bank_deg), spiral_radius_ft=float(spiral_r),
        wind_xy_fps=(0.0, 0.0) if wind is None else (wind.wx_fps, wind.wy_fps),
        _ground_miss=ground_miss, low_final_ft=0.0,
    )


def _planned_path(**fields) -> PlannedPath:
    """``PlannedPath(**fields)`` given every field, without the frozen dataclass's
    ``__init__`` (a ``object.__setattr__`` per field, 21 of them, twice per candidate of
    every replan: a third of :func:`_build`): the same instance."""
    path = object.__new__(PlannedPath)
    path.__dict__.update(fields)
    return path


def _drift(wind: _AirMass | None) -> tuple[float, float, float, float] | None:
    """What the sampler drifts the legs by: wind x, y (ft/s), seconds per air ft before the
    final and on it; None in still air."""
    return None if wind is None else (wind.wx_fps, wind.wy_fps, 1.0 / wind.v_fps, 1.0 / wind.vf_fps)


def _ground_end_miss_ft(start: Pose, threshold: Pose, legs, wind: _AirMass) -> float:
    """How far from the threshold the ground track of ``legs`` ends (exact integration)."""
    x, y, th, t = start.x_ft, start.y_ft, math.radians(90.0 - start.heading_deg), 0.0
    sin, cos, v, vf = math.sin, math.cos, wind.v_fps, wind.vf_fps
    for letter, length, kind, _, r, _ in legs:  # dubins.advance, inlined (the same operations)
        if letter == "S":
            x, y = x + length * cos(th), y + length * sin(th)
        elif letter == "L":
            cx, cy = x - r * sin(th), y + r * cos(th)
            th = th + length / r
            x, y = cx + r * sin(th), cy - r * cos(th)
        else:
            cx, cy = x + r * sin(th), y - r * cos(th)
            th = th + -length / r
            x, y = cx - r * sin(th), cy + r * cos(th)
        t += length / (vf if kind == FINAL else v)
    return math.hypot(x + wind.wx_fps * t - threshold.x_ft, y + wind.wy_fps * t - threshold.y_ft)


def _leg_rows(x0: float, y0: float, z0: float, heading_deg: float, legs, first: int, rows: list, ns: list,
              drift=None) -> int:
    """Append one row per leg (letter, length, kind, sink per ft, radius, bank) of a
    path flown from ``(x0, y0, z0)`` on ``heading_deg`` (its points numbered from
    ``first``) and its step count; returns the points after the start.

    A point s ft into a leg is x = px + sg * r * sin(th + sg * s / r) + s * ux (and y
    alike), with (px, py) the arc centre and sg = +-1 on an arc (u = 0), and the leg's
    start and sg = 0 on a straight: the same operations as dubins.sample_segment; in
    wind (``drift``: wind x, y ft/s and seconds per air ft before the final and on it)
    plus the wind times the time flown, ``t0 + s * dt``. A row is (first, step, z, sink,
    bank, px, py, ux, uy, th, sg, kind, r, length, t0, dt, wx, wy).
    """
    sin, cos = math.sin, math.cos
    x, y, z = x0, y0, z0
    th = math.radians(90.0 - heading_deg)
    total = first
    wx, wy, dt_path, dt_final = drift if drift is not None else (0.0, 0.0, 0.0, 0.0)
    t0 = 0.0
    for letter, length, kind, sink_per_ft, r, bank_deg in legs:
        n = max(1, math.ceil(length / MAX_STEP_FT - 1e-9))
        ns.append(n)
        dt = dt_final if kind == FINAL else dt_path
        if letter == "S":
            c, s_ = cos(th), sin(th)
            rows.append((total, length / n, z, sink_per_ft, 0.0, x, y, c, s_, th, 0.0, kind, r, length,
                         t0, dt, wx, wy))
            x, y = x + length * c, y + length * s_
        elif letter == "L":
            cx, cy = x - r * sin(th), y + r * cos(th)
            rows.append((total, length / n, z, sink_per_ft, -bank_deg, cx, cy, 0.0, 0.0, th, 1.0, kind, r, length,
                         t0, dt, wx, wy))
            th = th + length / r
            x, y = cx + r * sin(th), cy - r * cos(th)
        else:
            cx, cy = x + r * sin(th), y - r * cos(th)
            rows.append((total, length / n, z, sink_per_ft, bank_deg, cx, cy, 0.0, 0.0, th, -1.0, kind, r, length,
                         t0, dt, wx, wy))
            th = th - length / r
            x, y = cx - r * sin(th), cy + r * cos(th)
        z = z - length * sink_per_ft
        t0 += length * dt
        total += n
    return total - first


def sample_legs(x0: float, y0: float, z0: float, heading_deg: float, legs, radius_ft: float, bank_deg: float,
                final_energy_ft: float = 0.0, final_ratio: float = 0.0, drift=None) -> Trajectory:
    """The trajectory of ``legs`` (letter, length_ft, kind, height loss per ft, radius_ft,
    bank_deg) flown from ``(x0, y0, z0)`` on ``heading_deg``: each leg in
    ``ceil(length / MAX_STEP_FT)`` equal steps, exact arcs of the leg's radius, all legs
    sampled in one vectorised pass (``radius_ft`` and ``bank_deg``: the plan's, kept
    for the signature).

    The arithmetic is that of ``dubins.sample_segment`` leg by leg (``s = i * step``,
    the last point of a leg at exactly its length), so the points are those of the
    leg-by-leg construction. ``drift`` (in wind, see :func:`_leg_rows`) carries the
    air path over the ground.
    """
    return sample_many([(x0, y0, z0, heading_deg, legs, radius_ft, bank_deg, final_energy_ft, final_ratio,
                         drift)])[0]


def sample_paths(paths) -> list[Trajectory]:
    """The trajectories of many :class:`PlannedPath`: those not sampled yet in one
    vectorised pass (the same points as one by one), kept by each path."""
    todo = [p for p in paths if "trajectory" not in p.__dict__]
    specs = [p._legs[:5] + (p.radius_ft, p.bank_deg, p._legs[5], p.final_ratio, p._legs[6]) for p in todo]
    for p, traj in zip(todo, sample_many(specs)):
        p.__dict__["trajectory"] = traj  # what the cached property would keep
    return [p.trajectory for p in paths]


def sample_many(specs) -> list[Trajectory]:
    """:func:`sample_legs` of each ``(x0, y0, z0, heading_deg, legs, radius_ft, bank_deg,
    final_energy_ft, final_ratio[, drift])``, all in one vectorised pass; each trajectory's
    arrays are views of one block."""
    out: list[Trajectory | None] = []
    ns, ends, rows = [], [], []  # per leg: step count, last point (over all paths), _leg_rows row
    starts, start_rows, blocks = [], [], []  # start point and kind, its row, (row, count) of each path
    row = 0  # rows of the block so far
    total = 0  # points after the starts so far
    for x0, y0, z0, heading_deg, legs, r, bank_deg, final_energy_ft, final_ratio, *drift in specs:
        if not legs:  # start already on the threshold pose
            out.append(Trajectory(points=np.array([[x0, y0, z0, 0.0]]), kinds=np.full(1, FINAL, dtype=np.int8),
                                  final_energy_ft=final_energy_ft, final_ratio=final_ratio))
            continue
        out.append(None)
        first_leg = len(rows)
        local = _leg_rows(x0, y0, z0, heading_deg, legs, 0, rows, ns, drift[0] if drift else None)
        for n in ns[first_leg:]:
            total += n
            ends.append(total)
        starts.append((x0, y0, z0, rows[first_leg][4], rows[first_leg][11], final_energy_ft, final_ratio))
        start_rows.append(row)
        blocks.append((row, local + 1))
        row += local + 1
    if not rows:
        return out
    cols = np.repeat(np.array(rows).T, ns, axis=1)
    g = np.arange(1, total + 1, dtype=float)
    if len(blocks) > 1:  # count each path's points from 1
        counts = [n - 1 for _, n in blocks]
        g -= np.repeat(np.cumsum([0] + counts[:-1]).astype(float), counts)
    leg_rows = np.ones(row, dtype=bool)
    leg_rows[start_rows] = False
    points = np.empty((row, 4))
    start_pts = np.array(starts)
    points[start_rows] = start_pts[:, :4]
    points[leg_rows, 0], points[leg_rows, 1], points[leg_rows, 2] = _points_on_legs(g, cols, np.array(ends) - 1)
    points[leg_rows, 3] = cols[4]  # bank
    kinds = np.empty(row, dtype=np.int8)
    kinds[start_rows] = start_pts[:, 4]
    kinds[leg_rows] = cols[11]  # kind
    it = iter(zip(blocks, starts))
    return [t if t is not None else _block(points, kinds, *next(it)) for t in out]


def _points_on_legs(g: np.ndarray, cols: np.ndarray, last) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, y, z of points numbered ``g`` (as the ``first`` of their legs counts them),
    ``cols`` the :func:`_leg_rows` columns of each point's leg, ``last`` the points
    that end their legs (placed at exactly its length, as np.linspace does)."""
    first, step, zl, sink, _, px, py, ux, uy, thl, sg, _, r, length, t0, dt, wx, wy = cols
    s = g - first  # 1..n within each leg
    s *= step
    s[last] = length[last]
    ths = s / r
    ths *= sg
    ths += thl  # th + s/r (L), th - s/r (R), th (S)
    # L: cx + r sin, R: cx - r sin, S: x + s cos (and y alike)
    x, y = px + sg * (r * np.sin(ths)) + s * ux, py - sg * (r * np.cos(ths)) + s * uy
    if wx.any() or wy.any():  # in wind: carried by the air for the time flown
        t = t0 + s * dt
        x, y = x + wx * t, y + wy * t
    return x, y, zl - s * sink


def _block(points, kinds, block, start) -> Trajectory:
    at, n = block
    return Trajectory(points=points[at:at + n], kinds=kinds[at:at + n], final_energy_ft=start[5],
                      final_ratio=start[6])


def thinned_polylines(paths, max_points: int) -> tuple[np.ndarray, list[int]]:
    """The thinned x, y, z polylines of many :class:`PlannedPath` at once (for drawing):
    ``(M, 3)`` points of all paths in order and the count of each path.

    Each path's rows are those of ``thin_points(path.trajectory.points[:, :3],
    max_points)``; a trajectory not sampled yet is evaluated at those points only,
    with the arithmetic of :func:`sample_legs` (same values), and stays unsampled.
    """
    if max_points < 2:
        raise ValueError(f"max_points must be >= 2, got {max_points!r}")
    counts: list[int] = []
    sampled: list[tuple[int, np.ndarray, int, bool]] = []  # out position, points, stride, last appended
    lazy: list[tuple[int, int, float, float, float]] = []  # out position, count, start x, y, z
    rows: list[tuple] = []  # every evaluated leg: its _leg_rows row ...
    leg_ns: list[int] = []  # ... its step count ...
    ends: list[int] = []  # ... and its last point, numbered over all evaluated paths
    picks: list[np.ndarray] = []  # evaluated points (after each start), numbered the same way
    pos = 0  # rows of the output so far
    off = 0  # points (after the start) of the evaluated paths so far
    for p in paths:
        traj = p.__dict__.get("trajectory")
        if traj is not None:
            n = len(traj.points)
            step = thin_step(n, max_points)
            last = (n - 1) % step != 0
            k = (n - 1) // step + 1 + last
            sampled.append((pos, traj.points, step, last))
        else:
            x0, y0, z0, heading_deg, legs, _, drift = p._legs
            total = off + _leg_rows(x0, y0, z0, heading_deg, legs, off, rows, leg_ns, drift)
            for n in leg_ns[len(ends):]:
                ends.append((ends[-1] if ends else 0) + n)
            n = total - off + 1
            step = thin_step(n, max_points)
            if n > 1:
                picks.append(np.arange(off + step, total + 1, step))
                if (n - 1) % step:
                    picks.append(np.array([total]))
            k = (n - 1) // step + 1 + ((n - 1) % step != 0)
            lazy.append((pos, k, x0, y0, z0))
            off = total
        counts.append(k)
        pos += k
    out = np.empty((pos, 3))
    for at, pts, step, last in sampled:
        m = (len(pts) - 1) // step + 1
        out[at:at + m] = pts[::step, :3]
        if last:
            out[at + m] = pts[-1, :3]
    if lazy:
        ev = np.empty((0, 3))
        if picks:
            g = np.concatenate(picks)
            ends_a = np.array(ends)
            leg = np.searchsorted(ends_a, g, side="left")
            ev = np.empty((len(g), 3))
            ev[:, 0], ev[:, 1], ev[:, 2] = _points_on_legs(g.astype(float), np.array(rows)[leg].T, g == ends_a[leg])
        i = 0
        for at, k, x0, y0, z0 in lazy:
            out[at] = x0, y0, z0
            out[at + 1:at + k] = ev[i:i + k - 1]
            i += k - 1
    return out, counts
