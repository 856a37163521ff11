"""sim.bench_estimator's bookkeeping: the coverage of the standard errors and the table (no
flight), and the replay of a flight's samples (one 20 s JSBSim flight)."""
from __future__ import annotations

import math

from scenarios.hudson_1549 import scenario_data
from sim.bench_estimator import Row, capture, coverage, replay, table
from sim.scenario import parse_scenario


def test_coverage_counts_estimates_within_two_standard_errors():
    estimates = [(10.0, 17.0), (11.0, 17.5), (12.0, 18.0), (13.0, 17.2)]
    ses = [(10.0, 0.2), (11.0, 0.1), (12.0, 0.3), (13.0, math.nan)]
    # |17.0 - 17.2| = 0.2 <= 0.4; |17.5 - 17.2| = 0.3 > 0.2; |18.0 - 17.2| = 0.8 > 0.6; NaN: not counted
    assert coverage(estimates, ses, 17.2) == (1, 3)
    assert coverage([], [], 17.2) == (0, 0)


def test_table_shows_the_coverage():
    row = Row("1549 t+4", "compensated", 17.21, 3, 34.0, -2.0, 1.0, 2.0, 0.2, "landed KLGA 22", 1.0, 2, 3)
    none = Row("c172p", "paper", 9.23, 0, None, None, None, None, None, "landed", 1.0)
    text = table([row, none])
    assert "| 1549 t+4 | compensated | 17.21 | 3 | 34 | -2.0 .. +1.0 | 2/3 | 2 | 0.20 | landed KLGA 22 |" in text
    assert "| c172p | paper | 9.23 | 0 | - | - | - | - | - | landed |" in text


def test_replay_as_flown_gives_the_flights_own_answers():
    """--replay's figures are the flight's only if the replay feeds the estimator what the loop
    did: 20 s of 1549 t+4 replayed with the wind filter unchanged give the same g_hat, status
    and standard error sample by sample; without the heading-bias prior the answers differ."""
    sc = parse_scenario(scenario_data(4.0, None, True, 1549), source="test").with_changes(estimator="compensated")
    calls, answers = capture(sc, 20.0)
    rows = replay(sc, calls)
    assert len(rows) == len(answers) >= 18
    assert [r[1].status for r in rows] == [a.status for a in answers]
    assert [r[1].g_hat for r in rows] == [a.g_hat for a in answers]
    assert any(r[1].g_hat is not None for r in rows) and all(math.isfinite(r[2]) for r in rows if r[1].g_hat)
    changed = replay(sc, calls, heading_bias_sd_deg=0.0)
    assert any(a.g_hat is not None and c[2] < r[2] for a, r, c in zip(answers, rows, changed))
