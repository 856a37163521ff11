"""Path following: the plan's polyline, progress along it, and the L1 lateral law.

The plan's 2D polyline (local grid frame) is tracked by an L1-type law on the
path's local tangent: the aim is the point one L1 distance ahead on the tangent
line, ``a = 2 V^2 / L1 sin(eta)`` (L1 = ``period * damping * V / pi``, sized to
ground speed), added to the feed-forward bank of the plan at a short preview
ahead of the current point: ``phi = atan(tan(phi_plan) + a / g)``. Progress
along the path is an index that only moves forward, chosen as the closest
segment inside a window ahead of the current one (about 2 L1): a path that
crosses itself (spirals, loops) is never short-cut.

Positions come in geodetic and are mapped into the plan's frame by a
linearisation of ``frame.to_local`` refreshed once a second (no pyproj per tick).
"""
from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass

import numpy as np

from core.units import G_FPS2, RAD_PER_DEG
from planner.path import FINAL, Trajectory

_D2R = RAD_PER_DEG
#: Speeds below this (ft/s) are taken as this in the L1 sizing and the lateral law.
MIN_SPEED_FPS = 30.0


def wrap_pi(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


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


class GuidedPath:
    """The plan's polyline plus the runway centreline beyond its end, as lists.

    ``n_plan`` points come from the trajectory (zero-length legs dropped); the
    last of them is the threshold. Extension points follow the centreline to
    the runway end plus 1000 ft, down the plan's last slope from its threshold
    height to the runway elevation (the aim point), then at it. The final leg is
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
        s = np.concatenate([[0.0], np.cumsum(seglen)])
        end = len(pts) - 1
        final_z, arrival_error_ft = _referenced_heights(pts[:, 2], kinds, s[:end + 1], centreline.elevation_ft,
                                                        threshold_crossing_ft)
        allp[:end + 1, 2] = final_z
        # past the threshold the height goes on down the final's slope to the runway (the aim
        # point), not to it at the next point: a plan crossing 50 ft high dropped 50 ft in 100
        # ft there, and the energy law dived from the flare's attitude just above the flare
        h_end = max(final_z[end] - centreline.elevation_ft, 0.0)
        slope = max((final_z[end - 1] - final_z[end]) / max(s[end] - s[end - 1], 1e-9), 0.0) if end else 0.0
        past = s[end + 1:] - s[end]
        allp[end + 1:, 2] = centreline.elevation_ft + (np.maximum(h_end - slope * past, 0.0) if slope > 0.0 else 0.0)
        u = seg / seglen[:, None]
        tang = np.empty((len(allp), 2))
        tang[0], tang[-1] = u[0], u[-1]
        mid = u[:-1] + u[1:]
        norm = np.hypot(mid[:, 0], mid[:, 1])
        bad = norm < 1e-6
        mid[bad] = u[1:][bad]
        norm[bad] = 1.0
        tang[1:-1] = mid / norm[:, None]
        self.x, self.y, self.z, self.bank_deg = (allp[:, i].tolist() for i in range(4))
        # each point's turn: the first point of its run of one non-zero bank (-1 on straights)
        self.turn_id = turn_id = []
        for i, b in enumerate(self.bank_deg):
            turn_id.append(-1 if b == 0.0 else turn_id[-1] if i and self.bank_deg[i - 1] == b else i)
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
        #: the glide ratio the final is planned at (0.0: not given, gear and full flaps)
        self.final_ratio = float(getattr(trajectory, "final_ratio", 0.0) or 0.0)
        #: height the plan arrives above the runway + threshold_crossing_ft at the threshold (a plan
        #: that does not quite close); taken out of the final's heights linearly
        self.arrival_error_ft = arrival_error_ft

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


def _referenced_heights(z: np.ndarray, kinds: np.ndarray, s: np.ndarray, elevation_ft: float,
                        crossing_ft: float) -> tuple[np.ndarray, float]:
    """The plan's heights with its final re-referenced to cross the threshold (its last
    point) ``crossing_ft`` above ``elevation_ft`` (the difference taken out linearly in
    distance along the final; unchanged without a FINAL leg), and that difference."""
    z = np.array(z, dtype=float)
    n = len(z)
    error = float(z[-1] - elevation_ft - crossing_ft)
    finals = [i for i in range(1, n) if kinds[i] == FINAL]
    if finals and abs(error) > 1.0:
        f0 = finals[0] - 1
        span = max(float(s[-1] - s[f0]), 1.0)
        z[f0 + 1:] -= error * (s[f0 + 1:] - s[f0]) / span
    return z, error


class Track:
    """Where the aircraft is on the path this tick (what the control law reads).

    Position and velocity in the plan's grid frame (ft, ft/s), the segment ``j``
    and the distance ``a_ft`` along it, cross-track ``e_ft`` (+ right), the path's
    course ``chi_p_rad`` and height ``z_plan_ft`` here, the plan's bank
    ``phi_plan_rad`` a preview ahead and ``phi_span_rad`` (signed), the plan's
    steepest bank from here to that preview, of turn ``span_turn`` (its first point;
    -1: none): a turn shorter than the preview lies inside it, not past it; the L1
    length and reference speed, and the aircraft's grid heading.
    """

    __slots__ = ("x_ft", "y_ft", "vx_fps", "vy_fps", "gs_fps", "v_ref_fps", "l1_ft", "j", "a_ft", "e_ft",
                 "chi_p_rad", "s_along_ft", "z_plan_ft", "phi_plan_rad", "phi_span_rad", "span_turn", "psi_grid_rad")


class PathFollower:
    """Progress along a :class:`GuidedPath` and the L1 lateral command (module docstring)."""

    def __init__(self, frame, gains) -> None:
        self.frame = frame
        self.gains = gains
        self.path: GuidedPath | None = None
        self.k = 0  # current segment: progress only moves forward
        self._lin_next_t = -math.inf

    def l1_ft(self, v_fps: float) -> float:
        gn = self.gains
        return max(gn.l1_min_ft, gn.l1_period_s * gn.l1_damping * v_fps / math.pi)

    def set_path(self, path: GuidedPath, t_s: float, lat_deg: float, lon_deg: float, v_north_fps: float,
                 v_east_fps: float, search_ft: float | None = None) -> None:
        """Follow ``path``; progress restarts at the nearest segment within ``search_ft``
        of its start (default about 4 L1)."""
        self.path = path
        self.k = 0
        self.relinearise(lat_deg, lon_deg, t_s)
        x, y = self.xy(lat_deg, lon_deg)
        v = math.hypot(v_north_fps, v_east_fps)
        window = search_ft if search_ft is not None else max(4.0 * self.l1_ft(v), 2000.0)
        self.k, _, _ = path.project(0, x, y, window)

    # -- geometry helpers (cheap linearisation of frame.to_local, refreshed each second)
    def relinearise(self, lat: float, lon: float, t: float) -> None:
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
        self.conv_rad = conv
        self._cos_c, self._sin_c = math.cos(conv), math.sin(conv)
        self._lin_next_t = t + 1.0

    def xy(self, lat: float, lon: float) -> tuple[float, float]:
        dlat, dlon = lat - self._lat0, lon - self._lon0
        return self._x0 + self._jxa * dlat + self._jxo * dlon, self._y0 + self._jya * dlat + self._jyo * dlon

    def track(self, st) -> Track:
        """This tick's :class:`Track` from an ``AircraftState`` (``sim.control_law``)."""
        gn = self.gains
        t, lat, lon = st.t_s, st.lat_deg, st.lon_deg
        if t >= self._lin_next_t:
            self.relinearise(lat, lon, t)
        dlat, dlon = lat - self._lat0, lon - self._lon0  # self.xy(lat, lon), inline
        x = self._x0 + self._jxa * dlat + self._jxo * dlon
        y = self._y0 + self._jya * dlat + self._jyo * dlon
        vn, ve = st.v_north_fps, st.v_east_fps
        c, sn = self._cos_c, self._sin_c
        vx, vy = ve * c + vn * sn, -ve * sn + vn * c
        gs = math.hypot(vx, vy)
        path = self.path
        v_ref = max(gs, MIN_SPEED_FPS)
        l1 = max(gn.l1_min_ft, gn.l1_period_s * gn.l1_damping * v_ref / math.pi)  # self.l1_ft(v_ref)
        j, a, e = path.project(self.k, x, y, max(2.0 * l1, 300.0))
        self.k = j
        L = path.seglen[j]
        w = a / L
        tx = path.tx[j] + w * (path.tx[j + 1] - path.tx[j])
        ty = path.ty[j] + w * (path.ty[j + 1] - path.ty[j])
        s_along = path.s[j] + a
        jb = path.segment_at(j, s_along + gn.bank_lead_s * v_ref)
        trk = _new_track(Track)
        trk.x_ft, trk.y_ft, trk.vx_fps, trk.vy_fps, trk.gs_fps = x, y, vx, vy, gs
        trk.v_ref_fps, trk.l1_ft, trk.j, trk.a_ft, trk.e_ft = v_ref, l1, j, a, e
        trk.chi_p_rad = math.atan2(tx, ty)
        trk.s_along_ft = s_along
        trk.z_plan_ft = path.z[j] + w * (path.z[j + 1] - path.z[j])
        bank = path.bank_deg
        trk.phi_plan_rad = bank[jb + 1] * _D2R if jb + 1 < path.n_plan else 0.0
        steep, turn = 0.0, -1
        for i in range(j + 1, min(jb + 2, path.n_plan)):
            if abs(bank[i]) > abs(steep):
                steep, turn = bank[i], path.turn_id[i]
        trk.phi_span_rad, trk.span_turn = steep * _D2R, turn
        trk.psi_grid_rad = st.psi_rad + self.conv_rad
        return trk

    @property
    def at_plan_end(self) -> bool:
        """Progress has reached the last segment of the path (past the runway's end)."""
        return self.k >= self.path.n_seg - 1


_new_track = object.__new__


def l1_bank_rad(trk: Track) -> float:
    """The L1 law's bank command (rad, unlimited): plan feed-forward plus the lateral
    acceleration toward the aim point one L1 ahead on the path's tangent."""
    l1, v_ref = trk.l1_ft, trk.v_ref_fps
    chi = math.atan2(trk.vx_fps, trk.vy_fps)
    ratio = clamp(trk.e_ft / l1, -1.0, 1.0)
    eta = clamp(wrap_pi(trk.chi_p_rad - math.asin(ratio) - chi), -0.5 * math.pi, 0.5 * math.pi)
    a_lat = 2.0 * v_ref * v_ref / l1 * math.sin(eta)
    return math.atan(math.tan(trk.phi_plan_rad) + a_lat / G_FPS2)
