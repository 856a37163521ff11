"""Rerun recording of a closed-loop run: flown path, replans, events, time series.

Timeline ``sim_time`` (a duration, seconds of simulated time). Entity paths:

* ``world`` (static RIGHT_HAND_Z_UP; x east, y north, z MSL, ft) and
  ``world/runways/<label>`` (static outlines, ``log_runways``);
* ``world/replans/candidates``: every replan's candidates, faint (one row per
  ``log_replan``); ``world/plan/chosen``: the plan being flown, bold;
  Both are drawn down to their site's elevation (``planner.record.clip_at_ground``);
* ``world/flown``: Points3D of the aircraft position, decimated to
  ``flown_rate_hz`` (the first sample of each 1/rate bin of sim time);
* ``world/aircraft``: the aircraft marker, a Transform3D per flown point (its
  position, oriented by the track's heading and climb angle and the bank), with
  static children ``body`` (Boxes3D, ``MARKER_SCALE`` times the A320's size, not
  to scale) and ``heading`` (Arrows3D along the nose);
* ``map/runways`` (static GeoLineStrings), ``map/flown`` (GeoPoints per flown
  point), ``map/aircraft`` (GeoPoints, the aircraft now), ``map/plan/chosen``
  (GeoLineStrings per replan) and ``map/track`` (the whole flown path, static,
  written on close): the same on a map, latitude and longitude (needs a frame);
* ``plots/altitude_ft``, ``plots/airspeed_kt``, ``plots/g_hat``,
  ``plots/g0_estimate`` (accepted estimates), ``plots/g0_model`` (the g0 the
  planner uses: the prior until an estimate is accepted), ``plots/cross_track_ft``,
  ``plots/g0_standard_error``, ``plots/wind_speed_kt``, ``plots/wind_from_deg``
  (the wind estimate): Scalars, every sample whose value is finite (NaN = "not
  available", not sent);
* ``events``: TextLog "<kind>: <text>" with a level, plus AnyValues ``kind``.

The layout is ``sim.flight_view.flight_blueprint``; on close the recorder sends
it again framed on the flown path and the last chosen plan.

Per-step samples are buffered in memory by ``add_samples`` and sent with
``send_columns`` in batches (``flush``, every ``flush_every`` samples, and
``close``, and at least every ``flush_interval_s`` of wall time, so that a run
killed while writing leaves a partial file holding all but its last moments;
see ``sim.rrd_read.is_partial``): never one log call per physics step. About 0.15 s per 100,000
per-step samples (buffering, the series and the flown points, close; measured with five series).
Replans are buffered too and sent in columns with the samples: one row of
candidates (thinned to ``max_candidate_points`` each, computed without sampling
an unsampled trajectory) and one of the chosen plan per replan.
"""
from __future__ import annotations

import math
import os
import re
import time
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import rerun as rr

from planner import record
from sim import flight_view
from sim.flight_view import FLOWN, MAP_FLOWN, REPLANS, Focus, flight_blueprint

if TYPE_CHECKING:
    from core.geo import LocalFrame
    from planner.path import Pose
    from planner.plan import Candidate, PlanSet
    from planner.runways import LandingSite

APPLICATION_ID = "glide-dddas"
TIMELINE = "sim_time"
CHOSEN = "world/plan/chosen"
EVENTS = flight_view.EVENTS
AIRCRAFT = "world/aircraft"
MAP_RUNWAYS = "map/runways"
MAP_AIRCRAFT = "map/aircraft"
MAP_CHOSEN = "map/plan/chosen"
MAP_TRACK = "map/track"
#: Sample field -> plot entity, in ``add_samples`` order after t, x, y, z.
SERIES = {
    "alt_ft": "plots/altitude_ft",
    "kcas": "plots/airspeed_kt",
    "g_hat": "plots/g_hat",
    "g0": "plots/g0_estimate",
    "cross_track_ft": "plots/cross_track_ft",
    "g0_se": "plots/g0_standard_error",
    "wind_speed_kt": "plots/wind_speed_kt",
    "wind_from_deg": "plots/wind_from_deg",
    "g0_model": "plots/g0_model",
}
SERIES_NAMES = {
    "plots/altitude_ft": "altitude ft MSL",
    "plots/airspeed_kt": "airspeed KCAS",
    "plots/g_hat": "g_hat (measured glide ratio)",
    "plots/g0_estimate": "g0 accepted estimates",
    "plots/g0_model": "g0 in use (prior until an estimate)",
    "plots/cross_track_ft": "cross-track error ft",
    "plots/g0_standard_error": "g0 standard error (1 sigma, last accepted estimate)",
    "plots/wind_speed_kt": "wind speed kt (estimated)",
    "plots/wind_from_deg": "wind from deg true (estimated)",
}
#: Event kinds and their TextLog level; other kinds are INFO.
EVENT_LEVELS = {
    "replan": "DEBUG",
    "plan_switch": "INFO",
    "config": "INFO",
    "g0_update": "INFO",
    "touchdown": "INFO",
    "no_reachable_site": "WARN",
    "forced_landing": "WARN",
    "interrupted": "WARN",
    "error": "ERROR",
}
LEVELS = ("CRITICAL", "ERROR", "WARN", "INFO", "DEBUG", "TRACE")
FLOWN_COLOR = (255, 170, 0, 255)
AIRCRAFT_COLOR = (255, 60, 200, 255)
#: The marker is this many times an A320's size (123 ft long, 112 ft span), to be seen at a glide's scale.
MARKER_SCALE = 25.0
_KIND = re.compile(r"[a-z][a-z0-9_]*\Z")
_NCOL = 14  # t, x, y, z, then SERIES' columns in order (alt ... g0_model), bank_deg
_BANK = 13
_SCALAR_TYPES = (float, int, np.floating, np.integer)
NAN = float("nan")


def _rgba32(color: tuple[int, int, int, int]) -> int:
    """A colour as rerun stores it (0xRRGGBBAA)."""
    r, g, b, a = color
    return (r << 24) | (g << 16) | (b << 8) | a


_REACHABLE, _UNREACHABLE, _CHOSEN = (_rgba32(c) for c in (record.REACHABLE_COLOR, record.UNREACHABLE_COLOR,
                                                           record.CHOSEN_COLOR))


def _ns(t_s: np.ndarray) -> np.ndarray:
    """Seconds -> timedelta64[ns], rounded (rerun would truncate float seconds)."""
    return np.round(np.asarray(t_s, dtype=float) * 1e9).astype(np.int64).astype("timedelta64[ns]")


def marker_quaternions(heading_deg: np.ndarray, climb_deg: np.ndarray, bank_deg: np.ndarray) -> np.ndarray:
    """Rotations (x, y, z, w) of the marker's body frame (x right wing, y nose, z up) into the
    world frame (x east, y north, z up): heading (clockwise from north), then climb, then bank."""
    def q(axis: int, angle_rad: np.ndarray) -> np.ndarray:
        out = np.zeros((len(angle_rad), 4))
        out[:, axis] = np.sin(0.5 * angle_rad)
        out[:, 3] = np.cos(0.5 * angle_rad)
        return out

    def mul(p: np.ndarray, r: np.ndarray) -> np.ndarray:
        (x1, y1, z1, w1), (x2, y2, z2, w2) = p.T, r.T
        return np.column_stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                                w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])

    yaw = q(2, -np.radians(heading_deg))
    return mul(mul(yaw, q(0, np.radians(climb_deg))), q(1, np.radians(bank_deg)))


def track_angles_deg(xyz: np.ndarray, previous: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Heading (deg clockwise from +y) and climb angle (deg) at each row of ``(n, 3)`` positions,
    from the row before it (``previous`` for the first; without it, the first row after)."""
    before = np.vstack([xyz[:1] if previous is None else previous[None, :], xyz[:-1]])
    d = xyz - before
    if previous is None and len(xyz) > 1:
        d[0] = xyz[1] - xyz[0]
    heading = np.degrees(np.arctan2(d[:, 0], d[:, 1])) % 360.0
    climb = np.degrees(np.arctan2(d[:, 2], np.hypot(d[:, 0], d[:, 1])))
    return heading, climb


def check_new_path(path: str | os.PathLike, overwrite: bool) -> Path:
    """``path`` as a Path; FileExistsError if it exists and ``overwrite`` is False."""
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"recording path {path} is a folder; give a file name such as run.rrd")
    if path.exists() and not overwrite:
        raise FileExistsError(f"recording {path} already exists; refusing to overwrite it "
                              "(pass overwrite=True, or choose another file name)")
    if not path.parent.is_dir():
        raise FileNotFoundError(f"folder {path.parent} does not exist (recording {path})")
    return path


class FlightRecorder:
    """Records one closed-loop run to an .rrd file; use as a context manager or call ``close``."""

    def __init__(
        self,
        path: str | os.PathLike,
        frame: LocalFrame | None,
        *,
        application_id: str = APPLICATION_ID,
        recording_id: str | None = None,
        overwrite: bool = False,
        flown_rate_hz: float = 10.0,
        flush_every: int = 20_000,
        flush_interval_s: float = 0.5,
        max_candidate_points: int = 120,
        replans_per_send: int = 16,
    ) -> None:
        if not (math.isfinite(flown_rate_hz) and flown_rate_hz > 0.0):
            raise ValueError(f"flown_rate_hz must be a finite number > 0, got {flown_rate_hz!r}")
        if flush_every < 1:
            raise ValueError(f"flush_every must be >= 1, got {flush_every!r}")
        if not (isinstance(flush_interval_s, _SCALAR_TYPES) and flush_interval_s > 0.0):
            raise ValueError(f"flush_interval_s must be a number of seconds > 0, got {flush_interval_s!r}")
        self.path = check_new_path(path, overwrite)
        self.frame = frame
        self.flown_rate_hz = float(flown_rate_hz)
        self.flush_every = int(flush_every)
        self.flush_interval_s = float(flush_interval_s)
        self._last_send = time.monotonic()
        self.max_candidate_points = int(max_candidate_points)
        if replans_per_send < 1:
            raise ValueError(f"replans_per_send must be >= 1, got {replans_per_send!r}")
        self.replans_per_send = int(replans_per_send)
        self.samples_added = 0
        self.replans_logged = 0
        self._rows: list[tuple] = []
        self._blocks: list[np.ndarray] = []
        self._buffered = 0
        self._last_bin: float | None = None
        self._replan_t: list[float] = []
        self._replan_points: list[np.ndarray] = []
        self._replan_counts: list[list[int]] = []
        self._replan_colors: list[list[int]] = []
        self._chosen: list[tuple[float, np.ndarray, str]] = []
        self._replan_buffered = 0
        self._last_xyz: np.ndarray | None = None  # the last flown sample (for the marker's heading)
        self._flown_kept: list[np.ndarray] = []  # the flown points sent, for the framing and map/track
        self._last_chosen: np.ndarray | None = None  # the last chosen plan's points, for the framing
        self._closed = False
        self._rec = rr.RecordingStream(application_id, recording_id=recording_id)
        self._rec.set_log_time_enabled(False)  # sim_time is the only timeline
        self._rec.save(self.path, default_blueprint=flight_blueprint())
        record.log_world(self._rec)
        if frame is not None:
            record.log_frame_property(self._rec, frame)
        for entity, name in SERIES_NAMES.items():
            style = (rr.SeriesPoints(names=name, marker_sizes=3.0) if entity == SERIES["g0"]
                     else rr.SeriesLines(names=name))
            self._rec.log(entity, style, static=True)
        self._rec.log(FLOWN, rr.Points3D.from_fields(colors=[FLOWN_COLOR], radii=[rr.Radius.ui_points(1.5)]),
                      static=True)
        self._log_marker()
        self._rec.log(MAP_FLOWN, rr.GeoPoints.from_fields(colors=[FLOWN_COLOR], radii=[rr.Radius.ui_points(1.5)]),
                      static=True)
        self._rec.log(MAP_AIRCRAFT, rr.GeoPoints.from_fields(colors=[AIRCRAFT_COLOR],
                                                              radii=[rr.Radius.ui_points(7.0)]), static=True)

    @property
    def recording(self) -> rr.RecordingStream:
        """The underlying stream, for extra logging by the caller."""
        return self._rec

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` has run (the file is finished, footer included)."""
        return self._closed

    @property
    def recording_id(self) -> str:
        return self._rec.get_recording_id()

    # ------------------------------------------------------------ geometry

    def _log_marker(self) -> None:
        """The aircraft marker's static shape, in its body frame (ft; x right wing, y nose, z up)."""
        k = MARKER_SCALE
        self._rec.log(f"{AIRCRAFT}/body", rr.Boxes3D(
            centers=[[0, 0, 0], [0, 8 * k, 0], [0, -50 * k, 0], [0, -55 * k, 12 * k]],
            half_sizes=[[7 * k, 61 * k, 7 * k], [56 * k, 10 * k, 1.5 * k], [20 * k, 6 * k, 1 * k],
                        [1 * k, 6 * k, 12 * k]],  # fuselage, wing, tailplane, fin
            colors=[AIRCRAFT_COLOR], fill_mode=rr.components.FillMode.Solid), static=True)
        self._rec.log(f"{AIRCRAFT}/heading", rr.Arrows3D(vectors=[[0, 80 * k, 0]], origins=[[0, 61 * k, 0]],
                                                          colors=[AIRCRAFT_COLOR], radii=[rr.Radius.ui_points(2.0)]),
                      static=True)

    def _geo(self, xyz: np.ndarray) -> np.ndarray:
        """``(n, 3)`` local points -> ``(n, 2)`` latitude, longitude (deg)."""
        lat, lon, _ = self.frame.to_geodetic(xyz[:, 0], xyz[:, 1], np.zeros(len(xyz)))
        return np.column_stack([lat, lon])

    def log_runways(self, sites_with_poses: Iterable[tuple[LandingSite, Pose | None]]) -> list[str]:
        """Static runway outlines (poses ``None`` are computed from the frame)."""
        self._check_open()
        sites_with_poses = list(sites_with_poses)
        paths = record.log_runways(self._rec, self.frame, sites_with_poses)
        if self.frame is not None:
            outlines = [self._geo(record.runway_outline_ft(pose, getattr(site, "landing_length_ft", site.length_ft),
                                                           site.width_ft))
                        for site, pose in record.unique_sites_with_poses(self.frame, sites_with_poses)]
            self._rec.log(MAP_RUNWAYS, rr.GeoLineStrings(lat_lon=outlines, colors=[record.RUNWAY_COLOR],
                                                         radii=[rr.Radius.ui_points(2.0)]), static=True)
        return paths

    def log_replan(self, t_s: float, planset: PlanSet, chosen: Candidate | None) -> None:
        """A replan at ``t_s``: all its candidates faint, ``chosen`` bold (None clears it).

        Buffered (one row of each entity per replan, sent in columns every
        ``replans_per_send`` replans and by ``flush``): the candidates' strips are
        thinned to at most ``max_candidate_points`` points without sampling their
        trajectories.
        """
        self._check_open()
        self._set_time(t_s)
        cands = planset.candidates
        points, counts = record.candidate_polylines(cands, self.max_candidate_points)
        self._replan_t.append(float(t_s))
        self._replan_points.append(points.astype(np.float32))
        self._replan_counts.append(counts)
        self._replan_colors.append([_REACHABLE if c.reachable else _UNREACHABLE for c in cands])
        self._replan_buffered += len(points)
        if chosen is None:
            self._flush_replans()
            record.log_chosen(self._rec, CHOSEN, None)
            if self.frame is not None:
                self._rec.log(MAP_CHOSEN, rr.Clear(recursive=False))
        else:
            self._chosen.append((float(t_s), record.chosen_points(chosen), record.candidate_label(chosen)))
            self._replan_buffered += len(self._chosen[-1][1])
        self.replans_logged += 1
        if len(self._replan_t) >= self.replans_per_send or self._replan_buffered >= 50 * self.flush_every:
            self._flush_replans()  # let the writer thread encode them while the run goes on

    def _flush_replans(self) -> None:
        """Send the buffered replans: candidates and chosen plans, one row each per replan."""
        if self._replan_t:
            t_ns = _ns(self._replan_t)
            counts = [n for row in self._replan_counts for n in row]
            strips = record.strips_array(np.concatenate(self._replan_points), counts)
            colors = np.array([c for row in self._replan_colors for c in row], dtype=np.uint32)
            per_row = [len(row) for row in self._replan_counts]
            cols = []
            for col in rr.LineStrips3D.columns(strips=strips, colors=colors,
                                               radii=np.full(len(t_ns), record.FAINT_RADIUS, dtype=np.float32)):
                cols.append(col if col.descriptor.component.endswith(":radii") else col.partition(per_row))
            self._rec.send_columns(REPLANS, indexes=[rr.TimeColumn(TIMELINE, duration=t_ns)], columns=cols,
                                   strict=True)
            self._replan_t, self._replan_points, self._replan_counts, self._replan_colors = [], [], [], []
        if self._chosen:
            t_ns = _ns([c[0] for c in self._chosen])
            pts = [c[1][:, :3] for c in self._chosen]
            strips = record.strips_array(np.concatenate(pts), [len(p) for p in pts])
            n = len(pts)
            cols = rr.LineStrips3D.columns(
                strips=strips, colors=np.full(n, _CHOSEN, dtype=np.uint32),
                radii=np.full(n, record.BOLD_RADIUS, dtype=np.float32),
                labels=[c[2] for c in self._chosen], show_labels=np.ones(n, dtype=bool))
            self._rec.send_columns(CHOSEN, indexes=[rr.TimeColumn(TIMELINE, duration=t_ns)], columns=cols,
                                   strict=True)
            if self.frame is not None:
                cols = rr.GeoLineStrings.columns(line_strings=[self._geo(p) for p in pts],
                                                 colors=np.full(n, _CHOSEN, dtype=np.uint32),
                                                 radii=np.full(n, record.BOLD_RADIUS, dtype=np.float32))
                self._rec.send_columns(MAP_CHOSEN, indexes=[rr.TimeColumn(TIMELINE, duration=t_ns)], columns=cols,
                                       strict=True)
            self._last_chosen = pts[-1]
            self._chosen = []
        self._replan_buffered = 0

    def log_event(self, t_s: float, kind: str, text: str, *, level: str | None = None) -> None:
        """A TextLog line "<kind>: <text>" under ``events``; level from EVENT_LEVELS unless given."""
        self._check_open()
        if not (isinstance(kind, str) and _KIND.match(kind)):
            raise ValueError(f"event kind must be lower_snake_case (e.g. 'plan_switch'), got {kind!r}")
        level = (level or EVENT_LEVELS.get(kind, "INFO")).upper()
        if level not in LEVELS:
            raise ValueError(f"level must be one of {', '.join(LEVELS)}, got {level!r}")
        self._set_time(t_s)
        self._rec.log(EVENTS, rr.TextLog(f"{kind}: {text}", level=level), rr.AnyValues(kind=kind))

    def _set_time(self, t_s: float) -> None:
        if not (isinstance(t_s, _SCALAR_TYPES) and math.isfinite(t_s)):
            raise ValueError(f"t_s must be a finite number of seconds, got {t_s!r}")
        self._rec.set_time(TIMELINE, duration=np.timedelta64(round(float(t_s) * 1e9), "ns"))

    # ------------------------------------------------------------ samples

    def add_samples(self, t_s, x_ft, y_ft, z_ft, alt_ft, kcas, g_hat=NAN, g0=NAN, cross_track_ft=NAN,
                    g0_se=NAN, wind_speed_kt=NAN, wind_from_deg=NAN, g0_model=NAN, bank_deg=NAN) -> None:
        """Buffer one step (scalars) or many (equal-length 1-D arrays, scalars broadcast).

        x/y/z are the local frame position (ft, z MSL) for the flown path and the
        marker (``bank_deg`` rolls it; NaN: wings level); ``g0`` is an accepted
        estimate, ``g0_model`` the g0 the planner uses; NaN marks a value as not
        available (no point / no plot sample).
        """
        if self._closed:
            raise RuntimeError(f"recorder for {self.path} is closed")
        if isinstance(t_s, _SCALAR_TYPES):
            if not math.isfinite(t_s):
                raise ValueError(f"t_s must be finite, got {t_s!r}")
            self._rows.append((t_s, x_ft, y_ft, z_ft, alt_ft, kcas, g_hat, g0, cross_track_ft, g0_se,
                               wind_speed_kt, wind_from_deg, g0_model, bank_deg))
            self._buffered += 1
        else:
            values = (t_s, x_ft, y_ft, z_ft, alt_ft, kcas, g_hat, g0, cross_track_ft, g0_se, wind_speed_kt,
                      wind_from_deg, g0_model, bank_deg)
            shape = np.broadcast_shapes(*(np.shape(v) for v in values))
            if len(shape) != 1:
                raise ValueError(f"t_s must be a scalar or a 1-D array, got shape {shape}")
            block = np.empty((shape[0], _NCOL))
            for i, v in enumerate(values):
                block[:, i] = v  # broadcast, as float
            if not np.all(np.isfinite(block[:, 0])):
                raise ValueError("t_s must be finite")
            self._move_rows()
            self._blocks.append(block)
            self._buffered += shape[0]
        if self._buffered >= self.flush_every or time.monotonic() - self._last_send >= self.flush_interval_s:
            self.flush()

    def _move_rows(self) -> None:
        if self._rows:
            self._blocks.append(np.array(self._rows, dtype=float).reshape(-1, _NCOL))
            self._rows = []

    def flush(self) -> int:
        """Send the buffered replans and samples (send_columns, one call per entity); returns
        how many samples."""
        if self._closed:
            return 0
        self._last_send = time.monotonic()
        self._flush_replans()
        self._move_rows()
        if not self._blocks:
            return 0
        data = self._blocks[0] if len(self._blocks) == 1 else np.concatenate(self._blocks)
        self._blocks = []
        self._buffered = 0
        t = data[:, 0]
        t_ns = _ns(t)
        for i, entity in enumerate(SERIES.values(), start=4):
            v = data[:, i]
            keep = np.isfinite(v)
            if keep.any():
                self._rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=t_ns[keep])],
                                       columns=rr.Scalars.columns(scalars=v[keep]), strict=True)
        self._send_flown(t, t_ns, data[:, 1:4], data[:, _BANK])
        self._rec.flush(timeout_sec=0.0)  # start writing, don't wait
        self.samples_added += len(data)
        return len(data)

    def _send_flown(self, t: np.ndarray, t_ns: np.ndarray, xyz: np.ndarray, bank_deg: np.ndarray) -> None:
        """The flown points (first sample of each 1/flown_rate_hz bin), the marker's pose and the
        map's points at the same times."""
        ok = np.all(np.isfinite(xyz), axis=1)
        t, t_ns, xyz, bank_deg = t[ok], t_ns[ok], xyz[ok], bank_deg[ok]
        if not len(t):
            return
        heading, climb = track_angles_deg(xyz, self._last_xyz)
        self._last_xyz = xyz[-1].copy()
        bins = np.floor(t * self.flown_rate_hz)
        keep = np.empty(len(bins), dtype=bool)
        keep[0] = self._last_bin is None or bins[0] != self._last_bin
        keep[1:] = bins[1:] != bins[:-1]
        self._last_bin = float(bins[-1])
        if not keep.any():
            return
        index = [rr.TimeColumn(TIMELINE, duration=t_ns[keep])]
        kept = xyz[keep]
        self._flown_kept.append(kept)
        self._rec.send_columns(FLOWN, indexes=index, columns=rr.Points3D.columns(positions=kept), strict=True)
        bank = np.nan_to_num(bank_deg[keep], nan=0.0)
        self._rec.send_columns(AIRCRAFT, indexes=index, strict=True, columns=rr.Transform3D.columns(
            translation=kept, quaternion=marker_quaternions(heading[keep], climb[keep], bank)))
        if self.frame is not None:
            geo = rr.GeoPoints.columns(positions=self._geo(kept))
            self._rec.send_columns(MAP_FLOWN, indexes=index, columns=geo, strict=True)
            self._rec.send_columns(MAP_AIRCRAFT, indexes=index, columns=geo, strict=True)

    def focus(self) -> Focus | None:
        """What the 3D view and the map open on: the flown path and the last chosen plan (None before
        anything was flown or planned, or without a frame)."""
        parts = self._flown_kept + ([self._last_chosen] if self._last_chosen is not None else [])
        if self.frame is None or not parts:
            return None
        return Focus.of(np.concatenate(parts), self.frame.lat0_deg)

    def _log_track(self) -> None:
        """The whole flown path on the map, static (the overview the trail builds up to)."""
        if self.frame is not None and self._flown_kept:
            track = np.concatenate(self._flown_kept)
            self._rec.log(MAP_TRACK, rr.GeoLineStrings(lat_lon=[self._geo(track)], colors=[FLOWN_COLOR],
                                                       radii=[rr.Radius.ui_points(1.5)]), static=True)

    # ------------------------------------------------------------ lifetime

    def close(self) -> None:
        """Flush everything and finish the file (footer included); idempotent."""
        if self._closed:
            return
        try:
            self.flush()
            self._log_track()
            focus = self.focus()
            if focus is not None:
                self._rec.send_blueprint(flight_blueprint(focus), make_active=True, make_default=True)
            self._rec.flush()
        finally:
            self._closed = True
            self._rec.disconnect()

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError(f"recorder for {self.path} is closed")

    def __enter__(self) -> FlightRecorder:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        if not getattr(self, "_closed", True) and (getattr(self, "_buffered", 0) or getattr(self, "_replan_t", None)):
            warnings.warn(f"FlightRecorder for {self.path} was not closed; {self._buffered} buffered "
                          f"samples and {len(self._replan_t)} replans are lost", ResourceWarning, stacklevel=2)
