"""Progress along a guided path (sim.path_following): no short cuts, the early-stop scan."""
from __future__ import annotations

import math

import numpy as np
import pytest

from planner.path import TURN, Trajectory
from sim.path_following import GuidedPath

def test_progress_never_shortcuts_a_self_crossing_path():
    # two full circles over the same ground (a spiral), then a straight exit north
    r, n = 700.0, 90
    a = np.linspace(0, 4 * math.pi, 2 * n + 1)
    pts = np.column_stack([r * np.sin(a), r * np.cos(a) - r, 5000 - 50 * a, np.full(a.shape, 30.0)])
    exit_ = np.column_stack([np.zeros(20), np.arange(1, 21) * 100.0, np.full(20, 4300.0), np.zeros(20)])
    traj = Trajectory(np.vstack([pts, exit_]), np.array([2] * len(pts) + [1] * 20))
    path = GuidedPath(traj)
    k = 0
    for ang in np.linspace(0, 4 * math.pi, 400):  # fly the circles twice
        k_new, _, e = path.project(k, r * math.sin(ang) + 3.0, r * math.cos(ang) - r, 600.0)
        assert k_new >= k
        assert abs(e) < 10.0
        k = k_new
        s_here = path.s[k]
        assert s_here == pytest.approx(r * ang, abs=150.0)  # never jumped a loop ahead


def _project_full_scan(path, k, x, y, window_ft):
    """GuidedPath.project without its early stop: every segment of the window."""
    from bisect import bisect_right

    m = bisect_right(path.s, path.s[k] + window_ft, k, path.n_seg)
    best = (math.inf, k, 0.0)
    for j in range(k, m):
        dx, dy = x - path.x[j], y - path.y[j]
        a = min(max(dx * path.ux[j] + dy * path.uy[j], 0.0), path.seglen[j])
        ex, ey = dx - a * path.ux[j], dy - a * path.uy[j]
        if ex * ex + ey * ey < best[0]:
            best = (ex * ex + ey * ey, j, a)
    _, j, a = best
    return j, a, (x - path.x[j]) * path.uy[j] - (y - path.y[j]) * path.ux[j]


@pytest.mark.parametrize("seed", range(6))
def test_project_stops_early_with_the_full_scans_answer(seed):
    """Random wiggly paths and tight loops that come back past themselves, aircraft
    on and far off the path: the early stop never changes the closest segment."""
    rng = np.random.default_rng(seed)
    heading = np.cumsum(rng.normal(0.0, 0.6 if seed % 2 else 0.1, 300))
    step = rng.uniform(20.0, 150.0, 300)
    xy = np.cumsum(np.column_stack([step * np.sin(heading), step * np.cos(heading)]), axis=0)
    pts = np.column_stack([xy, np.linspace(5000, 100, 300), np.zeros(300)])
    path = GuidedPath(Trajectory(pts, np.full(300, TURN)))
    for _ in range(400):
        k = int(rng.integers(0, path.n_plan - 2))
        x, y = path.x[k] + rng.normal(0, 400.0), path.y[k] + rng.normal(0, 400.0)
        window = float(rng.uniform(100.0, 5000.0))
        for _ in range(3):  # the same k and window again: the kept bounds
            assert path.project(k, x, y, window) == _project_full_scan(path, k, x, y, window)
            x, y = x + rng.normal(0, 30.0), y + rng.normal(0, 30.0)


def test_past_the_threshold_the_height_goes_on_down_the_finals_slope():
    """The final re-referenced to cross the threshold 50 ft high goes on down its slope to the
    runway (the aim point), then along it: at d028e80 it dropped the 50 ft within the next
    100 ft (1549, KTEB 24: the plan's height fell 30-47 ft under the aircraft just above the flare)."""
    from planner.path import FINAL, STRAIGHT
    from sim.path_following import Centreline

    d = np.arange(6000.0, -1.0, -100.0)  # north to a threshold at y = 6000, a 1:10 final
    pts = np.column_stack([np.zeros_like(d), 6000.0 - d, 20.0 + d / 10.0, np.zeros_like(d)])
    kinds = np.where(d > 3000.0, STRAIGHT, FINAL)
    cl = Centreline(0.0, 6000.0, 0.0, 20.0, 5000.0)
    path = GuidedPath(Trajectory(pts, kinds), cl, threshold_crossing_ft=50.0)
    z, s = np.array(path.z), np.array(path.s)
    s_thr = path.s_threshold
    assert z[path.n_plan - 1] == pytest.approx(70.0)  # crosses 50 ft above the runway
    past = s > s_thr
    slope = (z[path.n_plan - 2] - z[path.n_plan - 1]) / (s[path.n_plan - 1] - s[path.n_plan - 2])
    assert np.all(np.diff(z) <= 1e-9)  # never climbs
    assert np.all(z[past] >= 20.0 - 1e-9)
    expected = np.maximum(70.0 - slope * (s[past] - s_thr), 20.0)
    assert np.allclose(z[past], expected)
    assert z[past][0] > 60.0 and z[-1] == pytest.approx(20.0)  # at the runway by the end
