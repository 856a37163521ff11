"""Safety metrics and ranking (method.md section 4)."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from planner.path import FINAL, TURN, Trajectory
from planner.ranking import HEIGHT_FLOOR_FT, METRICS, normalise, rank, safety_metrics, safety_metrics_many


def test_normalise_directions_and_ties():
    assert normalise([1, 2, 3], True) == [0.0, 0.5, 1.0]
    assert normalise([1, 2, 3], False) == [1.0, 0.5, 0.0]
    assert normalise([5, 5, 5], True) == [1.0, 1.0, 1.0]
    assert normalise([5, 5], False) == [1.0, 1.0]
    assert normalise([], True) == []


def test_metrics_of_a_known_path():
    pts = np.array([[0, 1000, 120, 0], [0, 0, 20, 30], [0, 0, 10, 30]], dtype=float)
    traj = Trajectory(points=pts, kinds=np.array([TURN, TURN, FINAL]))
    m = safety_metrics(traj, (0, 0, 20), turns=2, extension_ft=500)
    assert m["avg_altitude_ft"] == pytest.approx((100 + 0 - 10) / 3)
    assert m["avg_distance_ft"] == pytest.approx((np.hypot(1000, 100) + 0 + 10) / 3)
    assert m["avg_bank_over_height"] == pytest.approx((0 + 30 / HEIGHT_FLOOR_FT + 30 / HEIGHT_FLOOR_FT) / 3)
    assert m["length_ft"] == pytest.approx(np.hypot(1000, 100) + 10)
    assert m["turns"] == 2 and m["extension_ft"] == 500


def test_rank_orders_by_utility():
    rows = [dict(avg_altitude_ft=1000, avg_distance_ft=9000, avg_bank_over_height=0.01, turns=2, length_ft=40000,
                 extension_ft=8000),
            dict(avg_altitude_ft=1500, avg_distance_ft=8000, avg_bank_over_height=0.005, turns=1, length_ft=30000,
                 extension_ft=9000)]
    normalized, utilities, ranks = rank(rows)
    assert ranks == [2, 1]
    assert utilities[1] == pytest.approx(1.0) and utilities[0] == pytest.approx(0.0)
    assert set(normalized[0]) == set(METRICS)


@given(st.lists(st.lists(st.floats(0, 1e5), min_size=6, max_size=6), min_size=1, max_size=12))
def test_rank_is_a_permutation_and_normalised_in_unit_range(values):
    rows = [dict(zip(METRICS, v)) for v in values]
    normalized, utilities, ranks = rank(rows)
    assert sorted(ranks) == list(range(1, len(rows) + 1))
    for row in normalized:
        assert all(0.0 <= x <= 1.0 + 1e-12 for x in row.values())
    by_rank = [utilities[ranks.index(r)] for r in range(1, len(rows) + 1)]
    assert by_rank == sorted(by_rank, reverse=True)


def _reference_metrics(traj, threshold_xyz_ft, turns, extension_ft):
    """The metrics as first written (np.mean, np.linalg.norm)."""
    pts = traj.points
    tx, ty, tz = threshold_xyz_ft
    height = np.maximum(pts[:, 2] - tz, HEIGHT_FLOOR_FT)
    dist = np.sqrt((pts[:, 0] - tx) ** 2 + (pts[:, 1] - ty) ** 2 + (pts[:, 2] - tz) ** 2)
    return {
        "avg_altitude_ft": float(np.mean(pts[:, 2] - tz)),
        "avg_distance_ft": float(np.mean(dist)),
        "avg_bank_over_height": float(np.mean(np.abs(pts[:, 3]) / height)),
        "turns": float(turns),
        "length_ft": float(np.sum(np.linalg.norm(np.diff(pts[:, :3], axis=0), axis=1))),
        "extension_ft": float(extension_ft),
    }


@given(st.integers(1, 1500), st.integers(0, 2**32 - 1))
def test_metrics_equal_the_reference_formulas_exactly(n, seed):
    rng = np.random.default_rng(seed)
    pts = np.cumsum(rng.normal(size=(n, 4)) * [100.0, 100.0, 20.0, 10.0], axis=0)
    traj = Trajectory(points=pts, kinds=np.full(n, TURN))
    thr = tuple(rng.uniform(-1000, 1000, 3))
    assert safety_metrics(traj, thr, 3, 1234.5) == _reference_metrics(traj, thr, 3, 1234.5)


@given(st.lists(st.integers(1, 400), min_size=1, max_size=8), st.integers(0, 2**32 - 1))
def test_metrics_of_many_equal_one_by_one_exactly(sizes, seed):
    rng = np.random.default_rng(seed)
    trajs = [Trajectory(points=np.cumsum(rng.normal(size=(n, 4)) * [100.0, 100.0, 20.0, 10.0], axis=0),
                        kinds=np.full(n, TURN)) for n in sizes]
    thrs = [tuple(rng.uniform(-1000, 1000, 3)) for _ in sizes]
    turns, ext = list(range(len(sizes))), [100.0 * i for i in range(len(sizes))]
    many = safety_metrics_many(trajs, thrs, turns, ext)
    assert many == [safety_metrics(t, thr, k, e) for t, thr, k, e in zip(trajs, thrs, turns, ext)]
    assert many == [_reference_metrics(t, thr, k, e) for t, thr, k, e in zip(trajs, thrs, turns, ext)]
    assert safety_metrics_many([], [], [], []) == []
