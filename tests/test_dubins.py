"""Dubins paths: end poses, optimality against an independent sampled construction,
and the degenerate cases the paper's version fails on."""
import math
from functools import partial

import numpy as np
import pytest
from hypothesis import assume, example, given, settings, strategies as st
from scipy.optimize import brentq

from planner import dubins

TWO_PI = 2 * math.pi


def _same(a, b) -> bool:
    """Equal element for element, a NaN equal to a NaN: the compiled kernel and the Python
    reference are the same operations, so a degenerate input (found lengths 5e-302 ft apart
    in w: a slope that overflows) gives NaN in both, and NaN != NaN is not a difference."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return type(a) is type(b) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b


def _wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


def _assert_reaches(path, goal, tol_ft=1e-4):
    x, y, h = dubins.end_pose(path)
    assert math.hypot(x - goal[0], y - goal[1]) < tol_ft
    assert abs(_wrap_deg(h - goal[2])) < 1e-5


# ---------- an independent construction: sweep the first arc, solve the rest by tangency

def _centre(x, y, th, r, side):
    s = 1.0 if side == "L" else -1.0
    return x - s * r * np.sin(th), y + s * r * np.cos(th)


def _arc(th_from, th_to, side):
    d = (th_to - th_from) if side == "L" else (th_from - th_to)
    return np.mod(d, TWO_PI)


def _brute_force_length(start, goal, r, n=4000):
    """Shortest length over every word, found by sweeping the first arc angle.

    For each first arc a the rest of the word is fixed by a tangency condition
    (straight tangent to the goal circle, or middle circle touching it); roots of
    that condition are refined with Brent's method. Shares no code with
    planner.dubins.
    """
    x0, y0 = start[0], start[1]
    th0, th1 = math.radians(90 - start[2]), math.radians(90 - goal[2])
    best = math.inf
    grid = np.linspace(0.0, TWO_PI, n)
    for first in "LR":
        sgn = 1.0 if first == "L" else -1.0
        c0x, c0y = _centre(x0, y0, th0, r, first)

        def pose(a):
            th = th0 + sgn * a
            return c0x + sgn * r * np.sin(th), c0y - sgn * r * np.cos(th), th

        for last in "LR":
            cx, cy = _centre(goal[0], goal[1], th1, r, last)
            want = r if last == "L" else -r

            def f_csc(a):
                px, py, th = pose(a)
                return np.cos(th) * (cy - py) - np.sin(th) * (cx - px) - want

            def length_csc(a):
                px, py, th = pose(a)
                s = np.cos(th) * (cx - px) + np.sin(th) * (cy - py)
                return r * a + s + r * _arc(th, th1, last) if s >= -1e-9 else math.inf

            if first == last:
                mid = "R" if first == "L" else "L"

                def f_ccc(a):
                    px, py, th = pose(a)
                    mx, my = _centre(px, py, th, r, mid)
                    return np.hypot(mx - cx, my - cy) - 2 * r

                def length_ccc(a):
                    px, py, th = pose(a)
                    mx, my = _centre(px, py, th, r, mid)
                    # tangent point between middle and goal circles, and heading there
                    tx, ty = (mx + cx) / 2, (my + cy) / 2
                    sm = 1.0 if mid == "L" else -1.0
                    th_t = math.atan2(sm * (tx - mx), -sm * (ty - my))
                    return r * (a + _arc(th, th_t, mid) + _arc(th_t, th1, last))

                families = [(f_csc, length_csc), (f_ccc, length_ccc)]
            else:
                families = [(f_csc, length_csc)]
            for f, length in families:
                vals = f(grid)
                for i in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) <= 0)[0]:
                    if vals[i] == 0:
                        a = grid[i]
                    else:
                        a = brentq(f, grid[i], grid[i + 1], xtol=1e-13)
                    best = min(best, length(a))
    return best


poses = st.tuples(st.floats(-30000, 30000), st.floats(-30000, 30000), st.floats(0, 359.999))


@settings(max_examples=150, deadline=None)
@given(poses, poses, st.floats(300, 12000))
def test_shortest_matches_independent_construction(start, goal, r):
    # Dubins distance is discontinuous where the goal sits just behind the start
    # on its heading; floating point decides such cases, so keep poses apart.
    assume(math.hypot(goal[0] - start[0], goal[1] - start[1]) > 1.0)
    path = dubins.shortest(start, goal, r)
    _assert_reaches(path, goal)
    brute = _brute_force_length(start, goal, r)
    assert path.length_ft <= brute + 1e-3 * r
    assert path.length_ft == pytest.approx(brute, abs=1e-3 * r)


@settings(max_examples=300, deadline=None)
@given(poses, st.floats(0, 1), st.floats(0, 359.999), st.floats(0, 359.999), st.floats(300, 12000))
def test_close_poses_all_candidates_reach_goal(start, frac, bearing, heading, r):
    """Goal within 2R (where CSC words fail), any heading: every candidate is exact."""
    d = 2 * r * frac
    goal = (start[0] + d * math.sin(math.radians(bearing)), start[1] + d * math.cos(math.radians(bearing)), heading)
    cands = dubins.candidates(start, goal, r)
    assert cands
    for p in cands:
        _assert_reaches(p, goal)
        assert all(length >= 0 for length in p.lengths_ft)


def test_straight_ahead_is_pure_straight():
    p = dubins.shortest((0, 0, 90), (5000, 0, 90), 2000)
    assert p.length_ft == pytest.approx(5000)
    assert p.turns == 0


def test_start_right_above_goal_other_heading():
    for heading in (0.0, 45.0, 90.0, 179.0, 180.0, 270.0):
        p = dubins.shortest((100, 200, 44), (100, 200, 44 + heading), 4000)
        _assert_reaches(p, (100, 200, (44 + heading) % 360))
        if heading == 0.0:
            assert p.length_ft == 0.0
        else:
            assert p.length_ft > 0


def test_goal_on_turning_circle_is_one_arc():
    r = 3000.0
    # quarter right turn from north to east, centre at (r, 0)
    p = dubins.shortest((0, 0, 0), (r, r, 90), r)
    assert p.length_ft == pytest.approx(math.pi * r / 2)
    assert p.turns == 1
    # goal straight behind on the same circle: a half turn
    p = dubins.shortest((0, 0, 0), (2 * r, 0, 180), r)
    assert p.length_ft == pytest.approx(math.pi * r)


def test_ccc_shortest_when_close():
    r = 1000.0
    p = dubins.shortest((0, 0, 0), (500, 0, 180), r)
    assert p.word in ("LRL", "RLR") or p.length_ft < 3 * math.pi * r
    _assert_reaches(p, (500, 0, 180))


def test_no_spurious_full_loop_from_rounding():
    # an exact quarter turn computed through floating point must not become 1.25 turns
    r = 4484.0
    p = dubins.shortest((0.0, 0.0, 0.0), (r, r, 90.0), r)
    assert p.length_ft < math.pi * r


def test_bad_radius():
    with pytest.raises(ValueError, match="turn radius"):
        dubins.shortest((0, 0, 0), (1, 1, 0), 0.0)
    with pytest.raises(ValueError, match="turn radius"):
        dubins.shortest((0, 0, 0), (1, 1, 0), float("nan"))


# ---------- the fast path is the reference, bit for bit

def _reference_shortest(start, goal, r):
    word, lens = min(dubins._word_lengths(start, goal, r), key=lambda wl: wl[1][0] + wl[1][1] + wl[1][2])
    return word, tuple(map(float, lens))


near_goal = st.tuples(st.floats(0, 5), st.floats(0, 359.999), st.floats(0, 359.999))


@settings(max_examples=1500, deadline=None)
@given(poses, poses, near_goal, st.booleans(), st.floats(300, 12000))
def test_shortest_from_is_bit_identical_to_min_over_all_words(start, far, near, use_near, r):
    """``shortest_from`` / ``shortest_lengths`` (inlined, start circles once) return
    exactly what ``min`` over ``_word_lengths`` returns, CCC cases included."""
    if use_near:  # within 5 R, any heading: where the CCC words and the 2R limit live
        frac, bearing, heading = near
        goal = (start[0] + frac * r * math.sin(math.radians(bearing)),
                start[1] + frac * r * math.cos(math.radians(bearing)), heading)
    else:
        goal = far
    expected = _reference_shortest(start, goal, r)
    assert dubins.shortest_lengths(start, goal, r) == expected
    assert dubins.shortest_from(start, r)(*goal) == expected
    assert dubins.shortest_from_py(start, r)(*goal) == expected
    p = dubins.shortest(start, goal, r)
    assert (p.word, p.lengths_ft) == expected


@pytest.mark.parametrize("goal", [(100, 200, 44), (100, 200, 224), (4000, 4000, 90), (8000, 200, 44),
                                  (100 + 1e-10, 200, 44), (0, 0, 0)])
def test_shortest_from_degenerate_cases_match_reference(goal):
    start, r = (100, 200, 44), 4000.0
    assert dubins.shortest_lengths(start, goal, r) == _reference_shortest(start, goal, r)


def test_shortest_from_bad_radius():
    with pytest.raises(ValueError, match="turn radius"):
        dubins.shortest_from((0, 0, 0), -1.0)
    with pytest.raises(ValueError, match="turn radius"):
        dubins.shortest_from_py((0, 0, 0), float("inf"))


def test_the_compiled_kernel_is_built_and_used():
    """The install builds planner/_dubins_fast.c; without it planning is several times slower."""
    assert dubins.COMPILED, "planner._dubins_fast is not built: run `make install` (needs gcc and Python headers)"
    assert dubins.shortest_from((0, 0, 0), 1000.0).func is dubins._fast.shortest


def test_compiled_kernel_rejects_bad_arguments():
    fast = pytest.importorskip("planner._dubins_fast")
    with pytest.raises(TypeError, match="takes 7 numbers, got 2"):
        fast.shortest(1.0, 2.0)
    with pytest.raises(TypeError):
        fast.shortest(0, 0, 0, 1000, "north", 0, 0)
    with pytest.raises(ValueError, match="math domain error"):  # as math.sin of the heading in Python
        fast.shortest(0, 0, float("inf"), 1000, 0, 0, 0)


@pytest.mark.parametrize("args", [
    (0, 0, 0, 1e154, 1000, 0, 180),  # 4 R^2 overflows: NaN kept as Python's max keeps it
    (5.1392913330196e-311, -3.8536401969337e-311, 196.25827711889607, 5.397624589425e-311,
     -2.908685380797e-311, 1.776640931636e-311, 148.60912435701323),  # subnormal lengths
    (0, 0, 0, 1000, float("nan"), 0, 0),
    (0, 0, float("nan"), 1000, 5000, 0, 0),
    (1e300, -1e300, 10, 1e6, -1e300, 1e300, 350),
    (0.0, 0.0, 0.0, 1000.0, 0.0, 0.0, 0.0),
    (-0.0, 0.0, -0.0, 1000.0, 0.0, -0.0, 360.0),
])
def test_compiled_kernel_matches_python_at_the_edges(args):
    fast = pytest.importorskip("planner._dubins_fast")
    x0, y0, h0, r, x1, y1, h1 = args
    want = dubins.shortest_from_py((x0, y0, h0), r)(x1, y1, h1)
    got = fast.shortest(*map(float, args))
    assert got[0] == want[0]
    assert all(a == b or (math.isnan(a) and math.isnan(b)) for a, b in zip(got[1], want[1]))
    assert [math.copysign(1, v) for v in got[1]] == [math.copysign(1, v) for v in want[1]]


def test_without_the_compiled_kernel_the_python_one_gives_the_same_plans(monkeypatch):
    from planner.path import Pose
    from planner.trajectory import plan_path
    from aircraft.model import GlideModel

    model = GlideModel.with_dirty_ratio(17.25, 9.0)
    args = (Pose(-20000, 30000, 6000, 180), Pose(0, 0, 20, 44), model, 30, 210)
    compiled = plan_path(*args, final_energy_ft=1179.4)
    monkeypatch.setattr(dubins, "_fast", None)
    assert not isinstance(dubins.shortest_from((0, 0, 0), 1000.0), partial)
    python = plan_path(*args, final_energy_ft=1179.4)
    assert (python.arrival_error_ft, python.extension_ft, python.dubins) == (
        compiled.arrival_error_ft, compiled.extension_ft, compiled.dubins)


_coord = st.floats(-60000, 60000)


@settings(max_examples=1500, deadline=None)
@given(st.tuples(_coord, _coord, st.floats(0, 359.999)), st.floats(1500, 12000), _coord, _coord,
       st.floats(0, 359.999), st.floats(-120, 120), st.floats(-120, 120), st.floats(250, 450), st.floats(0, 600),
       st.floats(-5000, 150000), st.integers(0, 12))
def test_compiled_wind_intercept_is_the_python_one_bit_for_bit(start, r, gx, gy, h_air, wx, wy, v, t_sp, l0, fast):
    """planner._dubins_fast.intercept (the wind intercept's fixed-point steps) returns what
    planner.trajectory._settle_py returns: the settled word, lengths and solves, or the
    points it evaluated, in order, for the search that continues in Python."""
    kernel = pytest.importorskip("planner._dubins_fast")
    from planner.trajectory import _settle_py

    args = (gx, gy, h_air, wx, wy, v, t_sp, l0, 0.01, fast)
    want = _settle_py(dubins.shortest_from_py(start, r), start, r, *args)
    got = kernel.intercept(*start, r, *args)
    assert _same(got, want)


def test_compiled_wind_intercept_rejects_bad_arguments():
    kernel = pytest.importorskip("planner._dubins_fast")
    with pytest.raises(TypeError, match="takes 14 numbers, got 2"):
        kernel.intercept(1.0, 2.0)
    with pytest.raises(ValueError, match="n_fast"):
        kernel.intercept(0, 0, 0, 1000, 5000, 0, 0, 10, 0, 300, 0, 0, 0.01, 64)
    with pytest.raises(ValueError, match="math domain error"):
        kernel.intercept(0, 0, 0, 1000, 5000, 0, float("inf"), 10, 0, 300, 0, 0, 0.01, 8)


def test_without_the_compiled_kernel_wind_plans_are_the_same(monkeypatch):
    """In wind the intercept's fixed-point steps run in the kernel too; the Python ones plan the same."""
    from planner.path import Pose
    from planner.trajectory import plan_paths
    from aircraft.model import GlideModel

    model = GlideModel.with_dirty_ratio(17.25, 9.0, steep_g=5.0)
    thresholds = [Pose(0, 0, 20, 44), Pose(9000, -4000, 10, 220), Pose(-15000, 2000, 0, 310)]
    args = (Pose(-20000, 30000, 6000, 180), thresholds, model, 30, 210)
    kw = dict(final_energy_ft=1179.4, wind_xy_fps=(25.0, -18.0), path_tas_kt=230.0, final_tas_kt=190.0)

    def key(p):
        return (p.reachable, p.family, p.arrival_error_ft, p.extension_ft, p.dubins, p.evaluations, p.final_ratio,
                p.ground_miss_ft, p.trajectory.points.tolist())

    compiled = [key(p) for p in plan_paths(*args, **kw)]
    monkeypatch.setattr(dubins, "_fast", None)
    assert [key(p) for p in plan_paths(*args, **kw)] == compiled


@settings(max_examples=1500, deadline=None)
@given(st.tuples(_coord, _coord, st.floats(0, 359.999)), st.floats(1500, 12000), _coord, _coord,
       st.floats(0, 359.999), st.sampled_from(dubins.WORDS), st.integers(0, 1), st.floats(-120, 120),
       st.floats(-120, 120), st.floats(250, 450), st.floats(0, 600), st.floats(-5000, 150000))
def test_compiled_word_intercept_is_the_python_one_bit_for_bit(start, r, gx, gy, h_air, word, branch, wx, wy, v,
                                                               t_sp, l0):
    """planner._dubins_fast.intercept_word (one word followed to the moving final start)
    returns what planner.trajectory._intercept_word_py returns."""
    kernel = pytest.importorskip("planner._dubins_fast")
    from planner.trajectory import INTERCEPT_ITERATIONS, INTERCEPT_TOL_FT, _AirMass, _intercept_word_py

    want = _intercept_word_py(start, gx, gy, h_air, r, (word, branch), _AirMass(wx, wy, v, v), t_sp, l0)
    got = kernel.intercept_word(*start, r, gx, gy, h_air, word, branch, wx, wy, v, t_sp, l0, INTERCEPT_TOL_FT,
                                INTERCEPT_ITERATIONS)
    assert _same(got, want)


@settings(max_examples=800, deadline=None)
@given(st.tuples(_coord, _coord, st.floats(0, 359.999)), st.floats(1500, 12000), _coord, _coord,
       st.floats(0, 359.999), st.floats(-120, 120), st.floats(-120, 120), st.floats(250, 450), st.floats(0, 600),
       st.lists(st.tuples(st.floats(-3000, 30000), st.floats(0, 150000)), max_size=6), st.floats(-3000, 30000))
@example((0.0, 0.0, 0.0), 1500.0, 0.0, 0.0, 0.0, 0.0, 0.0, 250.0, 0.0,
         [(0.0, 0.0), (-4.926194448581735e-302, 140569.0)], -63.0)  # found by Hypothesis: NaN in both
def test_compiled_settle_step_is_the_python_one_bit_for_bit(start, r, gx, gy, h_air, wx, wy, v, t_sp, found, w):
    """planner._dubins_fast.settle_step (the guess from the lengths found, the intercept, the
    insertion) does what planner.trajectory._settle_step_py does, to the lists too."""
    kernel = pytest.importorskip("planner._dubins_fast")
    from planner.trajectory import _settle_py, _settle_step_py

    found = sorted(found)
    ws, ls = [x for x, _ in found], [y for _, y in found]
    ws2, ls2 = list(ws), list(ls)
    settle = partial(_settle_py, dubins.shortest_from_py(start, r), start, r)
    args = (gx, gy, h_air, wx, wy, v, t_sp)
    want = _settle_step_py(settle, *args, ws, ls, w, 0.01, 8)
    got = kernel.settle_step(*start, r, *args, ws2, ls2, w, 0.01, 8)
    assert _same((got, ws2, ls2), (want, ws, ls))
