"""Plan from one aircraft state to every candidate site and bank, then rank."""
from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from aircraft.model import GlideModel, check_bank_deg
from core.geo import LocalFrame, wind_grid_xy_fps
from planner.obstacles import OBSTACLE_CLEARANCE_FT, Crossing, Obstacle, in_frame, lowest_clearance, shipped_obstacles
from planner.path import Pose
from planner.ranking import rank, safety_metrics_many, site_preference, wind_components_kt
from planner.runways import LandingSite
from planner.trajectory import FAMILIES, PlannedPath, miss_key, plan_paths, sample_paths

DEFAULT_BANKS_DEG = (20.0, 30.0, 45.0)


@dataclass(frozen=True)
class StartState:
    """Aircraft state at the start of planning; heading true, altitude MSL."""

    lat_deg: float
    lon_deg: float
    alt_ft: float
    heading_deg: float
    airspeed_kt: float  # true airspeed flown in the turns

    def __post_init__(self) -> None:
        check_state(self)


def check_state(state: StartState) -> None:
    checks = {
        "lat": (state.lat_deg, -90.0, 90.0),
        "lon": (state.lon_deg, -180.0, 180.0),
        "alt_ft": (state.alt_ft, -1500.0, 60000.0),
        "heading_deg": (state.heading_deg, 0.0, 360.0),
        "airspeed_kt": (state.airspeed_kt, 1e-9, 1000.0),
    }
    for name, (value, lo, hi) in checks.items():
        if not isinstance(value, (int, float)) or not math.isfinite(value) or not lo <= value <= hi:
            raise ValueError(f"{name} must be a finite number in [{lo:g}, {hi:g}], got {value!r}")


@dataclass(frozen=True, eq=False)
class Candidate:
    """One (site, bank) trajectory with its safety metrics and ranking."""

    site: LandingSite
    bank_deg: float
    threshold: Pose  # local frame, z = runway elevation
    path: PlannedPath
    metrics: dict[str, float] | None = None
    normalized: dict[str, float] | None = None
    utility: float | None = None
    rank: int | None = None
    #: the planning wind's component along the landing direction (+ headwind, - tailwind)
    #: and across it (+ from the right), kt; 0 and 0 in still air
    headwind_kt: float = 0.0
    crosswind_kt: float = 0.0
    #: the wind is beyond the aircraft's tailwind or crosswind limit on this runway:
    #: reachable candidates so marked rank after every one within limits
    beyond_wind_limits: bool = False
    #: the exact path's lowest pass over an obstacle (planner.obstacles), None: over none
    crossing: Crossing | None = None

    @property
    def blocked_by(self) -> Crossing | None:
        """The crossing, when less than OBSTACLE_CLEARANCE_FT above the obstacle's top: then
        the candidate is not reachable, however exactly it arrives."""
        c = self.crossing
        return c if c is not None and c.clearance_ft < OBSTACLE_CLEARANCE_FT else None

    @property
    def reachable(self) -> bool:
        return self.path.reachable and self.blocked_by is None

    @property
    def miss_text(self) -> str:
        """Why the candidate is not reachable (:func:`miss_text`, or the obstacle it is blocked by)."""
        return blocked_text(self.blocked_by) if self.blocked_by is not None else miss_text(self.path)


@dataclass(frozen=True, eq=False)
class PlanSet:
    frame: LocalFrame
    start: Pose
    candidates: tuple[Candidate, ...]  # ranked ones first (by rank), then unreachable
    elapsed_ms: float

    @property
    def best(self) -> Candidate | None:
        return self.candidates[0] if self.candidates and self.candidates[0].rank == 1 else None

    @property
    def closest_miss(self) -> Candidate | None:
        """The unreachable candidate that misses least (:func:`miss_key`): the smallest
        excess of those that can only arrive high (``PlannedPath.excess_ft``), else the
        smallest height deficit of those arriving low."""
        misses = [c for c in self.candidates if not c.reachable]
        return min(misses, key=miss_order) if misses else None


def rank_class(c: Candidate) -> tuple[bool, bool, bool]:
    """The classes the ranking orders a reachable candidate by before its utility (smaller
    first): a final meeting the least final height before one only below it
    (``PlannedPath.low_final_ft``), within the wind limits before beyond them, a runway
    before an off-airport site. Utilities compare only within one class (those of the
    two final-height groups are normalised apart)."""
    return c.path.low_final_ft > 0.0, c.beyond_wind_limits, c.site.off_airport


def miss_order(c: Candidate) -> tuple[bool, tuple[int, float]]:
    """Unreachable candidates, closest miss first; those blocked by an obstacle last (flown,
    they meet it)."""
    return c.blocked_by is not None, miss_key(c.path)


def blocked_text(crossing: Crossing) -> str:
    """"blocked by Williamsburg Bridge: crosses it 91 ft below its top (335 ft MSL), 35 ft above needed"."""
    where = "above" if crossing.clearance_ft >= 0.0 else "below"
    return (f"blocked by {crossing.obstacle.name}: crosses it {abs(crossing.clearance_ft):.0f} ft {where} its top "
            f"({crossing.obstacle.top_msl_ft:,.0f} ft MSL), {OBSTACLE_CLEARANCE_FT:.0f} ft above needed")


def low_final_text(path: PlannedPath) -> str:
    """How a plan reachable only below the least final height reaches: "reachable only with
    its final starting 178 ft above the threshold, 122 ft below the least final height"."""
    return (f"reachable only with its final starting {path.final_height_ft:.0f} ft above the threshold, "
            f"{path.low_final_ft:.0f} ft below the least final height")


def miss_text(path: PlannedPath) -> str:
    """How an unreachable plan misses: "short by 120 ft (the runway's elevation 2,040 ft
    before the threshold)" or "arrives 340 ft high"."""
    if path.deficit_ft <= 0.0 and path.excess_ft > 0.0:
        return f"arrives {path.excess_ft:.0f} ft high"
    return (f"short by {path.deficit_ft:.0f} ft (the runway's elevation {path.shortfall_ft:,.0f} ft before "
            f"the threshold along the path)")


def site_pose(frame: LocalFrame, site: LandingSite) -> Pose:
    """Landing threshold pose of ``site`` in ``frame`` (z = elevation, grid heading)."""
    x, y, _ = frame.to_local(site.lat_deg, site.lon_deg, site.elevation_ft)
    return Pose(x, y, site.elevation_ft, frame.true_to_grid_deg(site.lat_deg, site.lon_deg, site.heading_deg))


def start_pose(frame: LocalFrame, state: StartState) -> Pose:
    x, y, _ = frame.to_local(state.lat_deg, state.lon_deg, state.alt_ft)
    return Pose(x, y, state.alt_ft, frame.true_to_grid_deg(state.lat_deg, state.lon_deg, state.heading_deg))


def plan_from_pose(
    frame: LocalFrame,
    start: Pose,
    targets: Sequence[tuple[LandingSite, Pose]],
    model: GlideModel,
    banks_deg: Iterable[float],
    airspeed_kt: float,
    *,
    search: str = "exact",
    final_energy_ft: float = 0.0,
    min_final_height_ft: float = 0.0,
    families: tuple[str, ...] = FAMILIES,
    start_energy_ft: float = 0.0,
    wind_ne_fps: tuple[float, float] = (0.0, 0.0),
    path_tas_kt: float | None = None,
    final_tas_kt: float | None = None,
    max_tailwind_kt: float | None = None,
    max_crosswind_kt: float | None = None,
    final_floor_ft: float = 0.0,
    obstacles: Sequence[Obstacle] | None = None,
    wind_sd_fps: float = 0.0,
) -> PlanSet:
    """Plan to every (site, bank), rank the reachable ones (rank 1 = best).

    ``final_energy_ft``: kinetic energy height bled off on the final;
    ``min_final_height_ft``: least height of the final's start above the threshold
    (see ``planner.trajectory``; 0 and 0 are the paper's model; ``final_floor_ft``: the
    least it may start at where no plan meets that, ``planner.trajectory``, "The least
    final height"); ``start_energy_ft``:
    the start's kinetic energy height above that of best glide (a straight-in final
    from the start bleeds it too); ``families``: the
    constructions tried where the paper's does not arrive exactly. Reachable means
    exact; unreachable candidates (arriving low, ``deficit_ft``, or only high,
    ``excess_ft``) are not ranked and follow the ranked ones, closest miss first.
    Any reachable runway ranks before any off-airport site (``ranking.site_preference``);
    a plan reachable only with its final below ``min_final_height_ft``
    (``PlannedPath.low_final_ft``) ranks after every plan that meets it.

    Wind (``wind_ne_fps``: the air moving toward true north and east, ft/s, steady): the
    paths are planned in the air mass and flown over the ground (``planner.trajectory``,
    "Wind"), timed at ``path_tas_kt`` before the final and ``final_tas_kt`` on it (mean
    true airspeeds; default ``airspeed_kt``). Each candidate carries its head- and
    crosswind; a reachable one beyond ``max_tailwind_kt`` or ``max_crosswind_kt`` (None:
    no limit) ranks after every one within them. ``wind_sd_fps``: the wind's 1-sigma
    uncertainty (ft/s, per component), which a final below the least final height must
    have to spare (``planner.trajectory``, "The least final height").

    Obstacles (``obstacles``; None: the shipped ones, ``planner.obstacles``): an exact plan
    whose sampled path (over the ground) passes over one less than
    ``OBSTACLE_CLEARANCE_FT`` above its top is not reachable (``blocked_by``), ranks after
    every other miss and is never ranked.
    """
    t0 = time.perf_counter()
    banks = [check_bank_deg(b) for b in banks_deg]
    if not banks:
        raise ValueError("bank: give at least one bank angle in (0, 90) deg")
    for name, v in (("max_tailwind_kt", max_tailwind_kt), ("max_crosswind_kt", max_crosswind_kt)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
                              or v < 0.0):
            raise ValueError(f"{name} must be None (no limit) or a finite number >= 0 kt, got {v!r}")
    wind_xy = (0.0, 0.0)
    if any(wind_ne_fps):
        lat, lon, _ = frame.to_geodetic(start.x_ft, start.y_ft, start.z_ft)
        wind_xy = wind_grid_xy_fps(frame, lat, lon, *wind_ne_fps)
    poses = [pose for _, pose in targets]
    by_bank = [plan_paths(start, poses, model, bank, airspeed_kt, search=search, final_energy_ft=final_energy_ft,
                          min_final_height_ft=min_final_height_ft, families=families,
                          start_energy_ft=start_energy_ft, wind_xy_fps=wind_xy, path_tas_kt=path_tas_kt,
                          final_tas_kt=final_tas_kt, final_floor_ft=final_floor_ft, wind_sd_fps=wind_sd_fps)
                for bank in banks]
    components = [wind_components_kt(wind_xy, pose.heading_deg) for pose in poses]
    beyond = [(max_tailwind_kt is not None and -head > max_tailwind_kt + 1e-9)
              or (max_crosswind_kt is not None and abs(cross) > max_crosswind_kt + 1e-9) for head, cross in components]
    raw = [Candidate(site=site, bank_deg=bank, threshold=pose, path=paths[i], headwind_kt=components[i][0],
                     crosswind_kt=components[i][1], beyond_wind_limits=beyond[i])
           for i, (site, pose) in enumerate(targets) for bank, paths in zip(banks, by_bank)]
    exact = [c for c in raw if c.reachable]
    local = in_frame(frame, shipped_obstacles() if obstacles is None else tuple(obstacles))
    crossings = [lowest_clearance(t.points, local) for t in sample_paths([c.path for c in exact])] if local else []
    if any(x is not None for x in crossings):
        raw = [c if x is None else replace(c, crossing=x) for c, x in zip(exact, crossings)] + [c for c in raw if not c.reachable]
    # plans that meet the least final height, then those reachable only below it, each
    # ranked (normalised) among themselves
    reachable = [c for c in raw if c.reachable]
    ranked = []
    for group in ([c for c in reachable if c.path.low_final_ft <= 0.0],
                  [c for c in reachable if c.path.low_final_ft > 0.0]):
        ranked += [replace(c, rank=c.rank + len(ranked)) for c in _ranked(group)]
    missed = sorted((c for c in raw if not c.reachable), key=miss_order)
    elapsed_ms = (time.perf_counter() - t0) * 1e3
    return PlanSet(frame=frame, start=start, candidates=tuple(ranked + missed), elapsed_ms=elapsed_ms)


def _ranked(reachable: list[Candidate]) -> list[Candidate]:
    """``reachable`` with their metrics, normalised values, utilities and ranks 1..n, in rank order."""
    metrics = safety_metrics_many(sample_paths([c.path for c in reachable]),
                                  [(c.threshold.x_ft, c.threshold.y_ft, c.threshold.z_ft) for c in reachable],
                                  [c.path.turns for c in reachable], [c.path.extension_ft for c in reachable])
    normalized, utilities, ranks = rank(metrics)
    if any(c.site.off_airport or c.beyond_wind_limits for c in reachable):
        order = sorted(range(len(reachable)), key=lambda i: (
            reachable[i].beyond_wind_limits,
            *site_preference(reachable[i].site.off_airport, reachable[i].site.landing_length_ft, utilities[i],
                             reachable[i].headwind_kt), i))
        for position, i in enumerate(order, start=1):
            ranks[i] = position
    return sorted(
        (replace(c, metrics=m, normalized=n, utility=u, rank=r)
         for c, m, n, u, r in zip(reachable, metrics, normalized, utilities, ranks)),
        key=lambda c: c.rank,
    )


def plan(
    state: StartState,
    sites: Sequence[LandingSite],
    model: GlideModel,
    banks_deg: Iterable[float] = DEFAULT_BANKS_DEG,
    *,
    frame: LocalFrame | None = None,
    search: str = "exact",
    final_energy_ft: float = 0.0,
    min_final_height_ft: float = 0.0,
    families: tuple[str, ...] = FAMILIES,
    **wind,
) -> PlanSet:
    """Plan from a geodetic state; the frame defaults to one centred on the start;
    ``wind``: the wind arguments of :func:`plan_from_pose`."""
    t0 = time.perf_counter()
    if not sites:
        raise ValueError("no landing sites to plan to")
    frame = frame or LocalFrame(state.lat_deg, state.lon_deg, 0.0)
    targets = [(s, site_pose(frame, s)) for s in sites]
    result = plan_from_pose(frame, start_pose(frame, state), targets, model, banks_deg,
                            state.airspeed_kt, search=search, final_energy_ft=final_energy_ft,
                            min_final_height_ft=min_final_height_ft, families=families, **wind)
    elapsed_ms = (time.perf_counter() - t0) * 1e3
    return PlanSet(result.frame, result.start, result.candidates, elapsed_ms)
