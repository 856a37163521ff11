"""Local planning frame: geodetic <-> feet on an azimuthal equidistant plane.

x east, y north (ft) on an azimuthal equidistant projection (WGS84) centred on the
frame's origin, so the distance from the origin is the true geodesic distance and
every azimuth from the origin is true. z is height MSL (ft) passed through
unchanged: we deliberately do *not* use the geometric ENU "up", in which a runway
10 nm away at the origin's height would sit ~88 ft below the tangent plane (earth
curvature), because glide performance works on height MSL.

Headings: true headings are clockwise from true north; grid headings are
clockwise from +y in the local plane. They differ by the meridian convergence
(grid = true - convergence) plus the projection's small angular distortion away
from the origin (< 0.01 deg within 100 nm); both are taken from the projection's
Jacobian, so conversions are exact to ~1e-4 deg.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from pyproj import Geod, Proj, Transformer
from pyproj.enums import TransformDirection

from core.units import FPS_PER_KT, FT_PER_M, KT_PER_FPS, M_PER_FT, M_PER_NM  # noqa: F401  (re-exported)

#: Frames serve a region; beyond this range from the origin (well short of the
#: antipode, where the projection folds) coordinates are rejected.
MAX_RANGE_FT = 10_000 * M_PER_NM * FT_PER_M
WGS84 = Geod(ellps="WGS84")
_E2 = WGS84.es


def normalize_deg(angle_deg: float) -> float:
    """Angle wrapped to [0, 360)."""
    a = angle_deg % 360.0
    return 0.0 if a >= 360.0 else a  # -1e-17 % 360 == 360.0


def angle_diff_deg(a_deg: float, b_deg: float) -> float:
    """``a - b`` wrapped to [-180, 180)."""
    return (a_deg - b_deg + 180.0) % 360.0 - 180.0


def _wrap360(angle_deg: np.ndarray) -> np.ndarray:
    a = np.mod(angle_deg, 360.0)
    return np.where(a >= 360.0, 0.0, a)


def magnetic_to_true_deg(h_deg: float, variation_deg: float) -> float:
    """True heading from a magnetic one: true = H + V, V east positive / west negative."""
    if not math.isfinite(h_deg):
        raise ValueError(f"h_deg must be a finite number of degrees, got {h_deg!r}")
    if not (math.isfinite(variation_deg) and -180.0 <= variation_deg <= 180.0):
        raise ValueError(f"variation_deg must be in [-180, 180] (west negative), got {variation_deg!r}")
    return normalize_deg(h_deg + variation_deg)


def _aeqd(lat0_deg: float, lon0_deg: float) -> str:
    return f"+proj=aeqd +lat_0={lat0_deg!r} +lon_0={lon0_deg!r} +ellps=WGS84 +units=m"


@lru_cache(maxsize=64)
def _projection(lat0_deg: float, lon0_deg: float) -> tuple[Transformer, Proj]:
    """Transformer (lon, lat deg -> x, y m) and Proj (for factors), cached per origin."""
    definition = _aeqd(lat0_deg, lon0_deg)
    transformer = Transformer.from_pipeline(
        f"+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad +step {definition}"
    )
    return transformer, Proj(definition)


_RANGE_MSG = f"point must be finite and within {MAX_RANGE_FT:.0f} ft (10,000 nm) of the frame origin"


def _is_scalar(*values) -> bool:
    return all(isinstance(v, (int, float)) for v in values)


@dataclass(frozen=True)
class LocalFrame:
    """Local frame in feet centred on (lat0_deg, lon0_deg); see module docstring.

    ``h0_ft`` is the origin's reference height MSL, kept for callers; z is not
    offset by it (z is always height MSL).
    """

    lat0_deg: float
    lon0_deg: float
    h0_ft: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lat0_deg) and -90.0 <= self.lat0_deg <= 90.0):
            raise ValueError(f"lat0_deg must be in [-90, 90], got {self.lat0_deg!r}")
        if not (math.isfinite(self.lon0_deg) and -180.0 <= self.lon0_deg <= 180.0):
            raise ValueError(f"lon0_deg must be in [-180, 180], got {self.lon0_deg!r}")
        if not math.isfinite(self.h0_ft):
            raise ValueError(f"h0_ft must be a finite height MSL in ft, got {self.h0_ft!r}")

    def to_local(self, lat_deg, lon_deg, h_ft):
        """Geodetic (deg, deg, ft MSL) -> (x_ft, y_ft, z_ft); scalars or numpy arrays."""
        transformer = _projection(self.lat0_deg, self.lon0_deg)[0]
        if _is_scalar(lat_deg, lon_deg, h_ft):
            if not (-90.0 <= lat_deg <= 90.0):  # also rejects NaN
                raise ValueError(f"lat_deg must be finite and in [-90, 90], got {lat_deg!r}")
            if not (-180.0 <= lon_deg <= 180.0):
                raise ValueError(f"lon_deg must be finite and in [-180, 180], got {lon_deg!r}")
            if not math.isfinite(h_ft):
                raise ValueError(f"h_ft must be a finite height MSL in ft, got {h_ft!r}")
            x_m, y_m = transformer.transform(lon_deg, lat_deg)
            x_ft, y_ft = x_m * FT_PER_M, y_m * FT_PER_M
            if not math.hypot(x_ft, y_ft) <= MAX_RANGE_FT:
                raise ValueError(_RANGE_MSG)
            return x_ft, y_ft, float(h_ft)
        lat, lon, h = np.broadcast_arrays(
            np.asarray(lat_deg, dtype=float), np.asarray(lon_deg, dtype=float), np.asarray(h_ft, dtype=float)
        )
        if not np.all(np.abs(lat) <= 90.0):  # also rejects NaN
            raise ValueError("lat_deg must be finite and in [-90, 90]")
        if not np.all(np.abs(lon) <= 180.0):
            raise ValueError("lon_deg must be finite and in [-180, 180]")
        if not np.all(np.isfinite(h)):
            raise ValueError("h_ft must be a finite height MSL in ft")
        x_m, y_m = transformer.transform(lon, lat)
        x, y = np.asarray(x_m) * FT_PER_M, np.asarray(y_m) * FT_PER_M
        if not np.all(np.hypot(x, y) <= MAX_RANGE_FT):
            raise ValueError(_RANGE_MSG)
        return x, y, h.copy()

    def to_geodetic(self, x_ft, y_ft, z_ft):
        """Local (ft, ft, ft MSL) -> (lat_deg, lon_deg, h_ft); scalars or numpy arrays."""
        transformer = _projection(self.lat0_deg, self.lon0_deg)[0]
        inverse = TransformDirection.INVERSE
        if _is_scalar(x_ft, y_ft, z_ft):
            if not math.isfinite(z_ft):
                raise ValueError(f"z_ft must be a finite height MSL in ft, got {z_ft!r}")
            if not math.hypot(x_ft, y_ft) <= MAX_RANGE_FT:  # also rejects NaN
                raise ValueError(_RANGE_MSG)
            lon, lat = transformer.transform(x_ft * M_PER_FT, y_ft * M_PER_FT, direction=inverse)
            return lat, lon, float(z_ft)
        x, y, z = np.broadcast_arrays(
            np.asarray(x_ft, dtype=float), np.asarray(y_ft, dtype=float), np.asarray(z_ft, dtype=float)
        )
        if not np.all(np.isfinite(z)):
            raise ValueError("z_ft must be a finite height MSL in ft")
        if not np.all(np.hypot(x, y) <= MAX_RANGE_FT):
            raise ValueError(_RANGE_MSG)
        lon, lat = transformer.transform(x * M_PER_FT, y * M_PER_FT, direction=inverse)
        return np.asarray(lat), np.asarray(lon), z.copy()

    def _jacobian(self, lat_deg, lon_deg):
        """d(x, y)/d(east, north) at the point: (dx/de, dx/dn, dy/de, dy/dn), dimensionless."""
        if _is_scalar(lat_deg, lon_deg):
            if not (-90.0 < lat_deg < 90.0):  # also rejects NaN
                raise ValueError(f"lat_deg must be in (-90, 90) for a heading (undefined at a pole), got {lat_deg!r}")
            if not (-180.0 <= lon_deg <= 180.0):
                raise ValueError(f"lon_deg must be finite and in [-180, 180], got {lon_deg!r}")
            s = math.sin(math.radians(lat_deg))
            w = 1.0 - _E2 * s * s
            n_east = math.sqrt(w) / math.cos(math.radians(lat_deg))  # d(lam)/d(east), per semi-major axis
        else:
            lat = np.asarray(lat_deg, dtype=float)
            lon_deg = np.asarray(lon_deg, dtype=float)
            if not np.all(np.abs(lat) < 90.0):
                raise ValueError("lat_deg must be in (-90, 90) for a heading (undefined at a pole)")
            if not np.all(np.abs(lon_deg) <= 180.0):
                raise ValueError("lon_deg must be finite and in [-180, 180]")
            s = np.sin(np.radians(lat))
            w = 1.0 - _E2 * s * s
            n_east = np.sqrt(w) / np.cos(np.radians(lat))
            lat_deg = lat
        m_north = w**1.5 / (1.0 - _E2)  # d(phi)/d(north)
        f = _projection(self.lat0_deg, self.lon0_deg)[1].get_factors(lon_deg, lat_deg)
        j = (f.dx_dlam * n_east, f.dx_dphi * m_north, f.dy_dlam * n_east, f.dy_dphi * m_north)
        # scalars by math (numpy's isfinite and all cost 25 us a float: a third of a heading's conversion)
        finite = all(map(math.isfinite, j)) if _is_scalar(*j) else all(np.all(np.isfinite(v)) for v in j)
        if not finite:
            raise ValueError("point is outside the frame's projection domain (near the origin's antipode)")
        return j

    def true_to_grid_deg(self, lat_deg, lon_deg, true_heading_deg):
        """True heading at (lat, lon) -> grid heading, clockwise from +y, in [0, 360)."""
        xe, xn, ye, yn = self._jacobian(lat_deg, lon_deg)
        if _is_scalar(xe, true_heading_deg):
            if not math.isfinite(true_heading_deg):
                raise ValueError(f"true_heading_deg must be finite, got {true_heading_deg!r}")
            a = math.radians(true_heading_deg)
            east, north = math.sin(a), math.cos(a)
            return normalize_deg(math.degrees(math.atan2(xe * east + xn * north, ye * east + yn * north)))
        a = np.radians(np.asarray(true_heading_deg, dtype=float))
        if not np.all(np.isfinite(a)):
            raise ValueError("true_heading_deg must be finite")
        east, north = np.sin(a), np.cos(a)
        return _wrap360(np.degrees(np.arctan2(xe * east + xn * north, ye * east + yn * north)))

    def grid_to_true_deg(self, lat_deg, lon_deg, grid_heading_deg):
        """Grid heading (clockwise from +y) at (lat, lon) -> true heading in [0, 360)."""
        xe, xn, ye, yn = self._jacobian(lat_deg, lon_deg)
        scalar = _is_scalar(xe, grid_heading_deg)
        if not (math.isfinite(grid_heading_deg) if scalar else np.all(np.isfinite(grid_heading_deg))):
            raise ValueError(f"grid_heading_deg must be finite, got {grid_heading_deg!r}")
        b = math.radians(grid_heading_deg) if scalar else np.radians(np.asarray(grid_heading_deg, dtype=float))
        dx, dy = (math.sin(b), math.cos(b)) if scalar else (np.sin(b), np.cos(b))
        # Solve [[xe, xn], [ye, yn]] @ [east, north] = [dx, dy]; det > 0 (orientation kept),
        # so the common 1/det factor does not change the direction.
        east = yn * dx - xn * dy
        north = xe * dy - ye * dx
        if scalar:
            return normalize_deg(math.degrees(math.atan2(east, north)))
        return _wrap360(np.degrees(np.arctan2(east, north)))


def distance_nm(lat1_deg: float, lon1_deg: float, lat2_deg: float, lon2_deg: float) -> float:
    """Geodesic (WGS84) distance between two points, nm."""
    *_, dist_m = WGS84.inv(lon1_deg, lat1_deg, lon2_deg, lat2_deg)
    return dist_m / M_PER_NM


def wind_ne_fps(from_deg: float, speed_kt: float) -> tuple[float, float]:
    """(north, east) ft/s of a wind blowing FROM ``from_deg`` (true, clockwise from
    north, meteorological) at ``speed_kt``: the air moves toward ``from_deg + 180``."""
    if not (math.isfinite(from_deg) and math.isfinite(speed_kt) and speed_kt >= 0.0):
        raise ValueError(f"wind must be a finite from-direction (deg true) and a speed >= 0 kt, "
                         f"got from {from_deg!r} deg at {speed_kt!r} kt")
    to_rad = math.radians(from_deg + 180.0)
    v_fps = speed_kt * FPS_PER_KT
    return v_fps * math.cos(to_rad), v_fps * math.sin(to_rad)


def wind_from_deg_kt(north_fps: float, east_fps: float) -> tuple[float, float]:
    """(from_deg, speed_kt) of a wind moving the air ``north_fps``, ``east_fps``; the
    from-direction is true, clockwise from north, in [0, 360) (0 for a calm)."""
    speed_kt = math.hypot(north_fps, east_fps) * KT_PER_FPS
    if speed_kt == 0.0:
        return 0.0, 0.0
    return normalize_deg(math.degrees(math.atan2(-east_fps, -north_fps))), speed_kt


def wind_grid_xy_fps(frame: LocalFrame, lat_deg: float, lon_deg: float, north_fps: float,
                     east_fps: float) -> tuple[float, float]:
    """A wind vector (the air moving toward true north and east, ft/s) at (lat, lon) in
    ``frame``'s grid: (x, y) ft/s, the same speed, its direction turned by the grid's
    convergence there."""
    speed = math.hypot(north_fps, east_fps)
    if speed == 0.0:
        return 0.0, 0.0
    to_grid = math.radians(frame.true_to_grid_deg(lat_deg, lon_deg, math.degrees(math.atan2(east_fps, north_fps))))
    return speed * math.sin(to_grid), speed * math.cos(to_grid)
