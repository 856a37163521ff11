"""Shortest 2D Dubins paths: all six words, degenerate cases included.

Poses are ``(x_ft, y_ft, heading_deg)`` with the heading clockwise from +y (north),
as everywhere in the project. Internally angles are mathematical (counter-
clockwise from +x, radians): a left turn increases them.

The construction is geometric (turning-circle centres and their tangents), so
the cases that defeat the usual closed-form table are ordinary here: goal on a
turning circle, start and goal closer than ``2R``, start right above the goal.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * math.pi
#: Arcs within this many radians of a full turn are taken as no turn at all:
#: a rounding error must never become a spurious 360-degree loop.
_ARC_EPS = 1e-9

WORDS = ("LSL", "RSR", "LSR", "RSL", "RLR", "LRL")


def _mod2pi(angle_rad: float) -> float:
    a = math.fmod(angle_rad, TWO_PI)
    if a < 0.0:
        a += TWO_PI
    return 0.0 if a > TWO_PI - _ARC_EPS else a


def heading_to_math_rad(heading_deg: float) -> float:
    return math.radians(90.0 - heading_deg)


def math_rad_to_heading(theta_rad: float) -> float:
    return (90.0 - math.degrees(theta_rad)) % 360.0


@dataclass(frozen=True)
class DubinsPath:
    """A Dubins path: three segments of ``word`` with lengths in ft."""

    word: str
    lengths_ft: tuple[float, float, float]
    radius_ft: float
    start: tuple[float, float, float]  # x_ft, y_ft, heading_deg

    @property
    def length_ft(self) -> float:
        return sum(self.lengths_ft)

    @property
    def turn_length_ft(self) -> float:
        return sum(l for c, l in zip(self.word, self.lengths_ft) if c != "S")

    @property
    def straight_length_ft(self) -> float:
        return sum(l for c, l in zip(self.word, self.lengths_ft) if c == "S")

    @property
    def turns(self) -> int:
        """Number of turning segments actually flown (non-zero arcs)."""
        return sum(1 for c, l in zip(self.word, self.lengths_ft) if c != "S" and l > 1e-6)

    def segments(self) -> list[tuple[str, float]]:
        """Non-empty ``(letter, length_ft)`` segments in flying order."""
        return [(c, l) for c, l in zip(self.word, self.lengths_ft) if l > 1e-9]


def _centre(x: float, y: float, th: float, r: float, side: str) -> tuple[float, float]:
    if side == "L":
        return x - r * math.sin(th), y + r * math.cos(th)
    return x + r * math.sin(th), y - r * math.cos(th)


def _csc_same(c0, c1, th0, th1, r, turn):
    vx, vy = c1[0] - c0[0], c1[1] - c0[1]
    d = math.hypot(vx, vy)
    ths = math.atan2(vy, vx) if d > 1e-9 else th1
    if turn == "L":
        return _mod2pi(ths - th0) * r, d, _mod2pi(th1 - ths) * r
    return _mod2pi(th0 - ths) * r, d, _mod2pi(ths - th1) * r


def _csc_opposite(c0, c1, th0, th1, r, first):
    vx, vy = c1[0] - c0[0], c1[1] - c0[1]
    d2 = vx * vx + vy * vy
    if d2 < 4.0 * r * r:
        return None
    s = math.sqrt(max(d2 - 4.0 * r * r, 0.0))
    ang = math.atan2(vy, vx)
    if first == "L":  # LSR
        ths = ang + math.atan2(2.0 * r, s)
        return _mod2pi(ths - th0) * r, s, _mod2pi(ths - th1) * r
    ths = ang - math.atan2(2.0 * r, s)  # RSL
    return _mod2pi(th0 - ths) * r, s, _mod2pi(th1 - ths) * r


def _ccc(c0, c1, th0, th1, r, outer):
    """LRL (outer == 'L') or RLR: both middle circles, lengths of each."""
    vx, vy = c1[0] - c0[0], c1[1] - c0[1]
    d = math.hypot(vx, vy)
    if d > 4.0 * r or d < 1e-12:
        return []
    h = math.sqrt(max(4.0 * r * r - d * d / 4.0, 0.0))
    ux, uy = vx / d, vy / d
    out = []
    for sgn in (1.0, -1.0):
        c2 = (c0[0] + vx / 2 - sgn * h * uy, c0[1] + vy / 2 + sgn * h * ux)
        w1 = ((c2[0] - c0[0]) / (2 * r), (c2[1] - c0[1]) / (2 * r))
        w2 = ((c1[0] - c2[0]) / (2 * r), (c1[1] - c2[1]) / (2 * r))
        if outer == "L":
            tha = math.atan2(w1[0], -w1[1])
            thb = math.atan2(-w2[0], w2[1])
            out.append((_mod2pi(tha - th0) * r, _mod2pi(tha - thb) * r, _mod2pi(th1 - thb) * r))
        else:
            tha = math.atan2(-w1[0], w1[1])
            thb = math.atan2(w2[0], -w2[1])
            out.append((_mod2pi(th0 - tha) * r, _mod2pi(thb - tha) * r, _mod2pi(thb - th1) * r))
    return out


def _word_lengths(start, goal, radius_ft: float) -> list[tuple[str, tuple[float, float, float]]]:
    """``(word, segment lengths)`` of every feasible path (all words, all branches)."""
    if not (math.isfinite(radius_ft) and radius_ft > 0.0):
        raise ValueError(f"turn radius must be finite and > 0 ft, got {radius_ft!r}")
    x0, y0, h0 = start
    x1, y1, h1 = goal
    th0, th1 = heading_to_math_rad(h0), heading_to_math_rad(h1)
    r = radius_ft
    l0, r0 = _centre(x0, y0, th0, r, "L"), _centre(x0, y0, th0, r, "R")
    l1, r1 = _centre(x1, y1, th1, r, "L"), _centre(x1, y1, th1, r, "R")
    found: list[tuple[str, tuple[float, float, float]]] = [
        ("LSL", _csc_same(l0, l1, th0, th1, r, "L")),
        ("RSR", _csc_same(r0, r1, th0, th1, r, "R")),
    ]
    for word, lens in (("LSR", _csc_opposite(l0, r1, th0, th1, r, "L")),
                       ("RSL", _csc_opposite(r0, l1, th0, th1, r, "R"))):
        if lens is not None:
            found.append((word, lens))
    found += [("LRL", lens) for lens in _ccc(l0, l1, th0, th1, r, "L")]
    found += [("RLR", lens) for lens in _ccc(r0, r1, th0, th1, r, "R")]
    return found


def candidates(start, goal, radius_ft: float) -> list[DubinsPath]:
    """Every feasible Dubins path between two poses (all words, all branches)."""
    start_t = (float(start[0]), float(start[1]), float(start[2]))
    return [DubinsPath(w, tuple(map(float, lens)), radius_ft, start_t)
            for w, lens in _word_lengths(start, goal, radius_ft)]


def shortest(start, goal, radius_ft: float) -> DubinsPath:
    """The shortest Dubins path from ``start`` to ``goal`` (x_ft, y_ft, heading_deg)."""
    word, lens = min(_word_lengths(start, goal, radius_ft), key=lambda wl: wl[1][0] + wl[1][1] + wl[1][2])
    return DubinsPath(word, tuple(map(float, lens)), radius_ft, (float(start[0]), float(start[1]), float(start[2])))


def advance(x: float, y: float, th: float, letter: str, s: float, r: float):
    """Pose after flying ``s`` ft of segment ``letter`` (math angle ``th``)."""
    if letter == "S":
        return x + s * math.cos(th), y + s * math.sin(th), th
    dth = s / r if letter == "L" else -s / r
    cx, cy = _centre(x, y, th, r, letter)
    th2 = th + dth
    if letter == "L":
        return cx + r * math.sin(th2), cy - r * math.cos(th2), th2
    return cx - r * math.sin(th2), cy + r * math.cos(th2), th2


def sample_segment(x, y, th, letter, length, r, n):
    """``n + 1`` poses evenly along one segment (arrays x, y, th), exact arcs."""
    s = np.linspace(0.0, length, n + 1)
    if letter == "S":
        return x + s * math.cos(th), y + s * math.sin(th), np.full_like(s, th)
    cx, cy = _centre(x, y, th, r, letter)
    if letter == "L":
        ths = th + s / r
        return cx + r * np.sin(ths), cy - r * np.cos(ths), ths
    ths = th - s / r
    return cx - r * np.sin(ths), cy + r * np.cos(ths), ths


def end_pose(path: DubinsPath) -> tuple[float, float, float]:
    """Where the path ends (x_ft, y_ft, heading_deg), by exact integration."""
    x, y, h = path.start
    th = heading_to_math_rad(h)
    for letter, length in path.segments():
        x, y, th = advance(x, y, th, letter, length, path.radius_ft)
    return x, y, math_rad_to_heading(th)
