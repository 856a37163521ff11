"""Estimator benchmark: the compensated and the paper's estimator side by side, flown.

    python -m sim.bench_estimator [--quick] [--json FILE]

Each case is flown closed loop in JSBSim (refinement on, the scenario's sensor
noise) once per method. Per flight: the truth (``sim.truth.true_g0``, the
aerodynamic ratio at best glide), the number of accepted estimates, the time of
the first after the start, the error range of all of them, how many lie within 2
standard errors of the truth (an honest one covers about 95 %), the longest wait
between accepted estimates after the first while clean (to the final, flown on
a frozen plan), the last standard error, and the outcome. Then 1549 from t+4
with refinement on and off, and the latest recorder start that still lands at
LaGuardia with each; with ``--seeds N``, 1549 t+4, t+12 and t+40 with noise seeds 1..N
(the tail one seed per case cannot show). Then the compensated estimator's standard error
by source 20 and 25 s into 1549 t+4 and t+12, with the sensor noise and with perfect
sensors (``CompensatedEstimator.se_budget``: what keeps the first estimate waiting; alone
with ``--budget``). ``--replay N``: 1549 t+4 with N + 1 noise seeds, each flight's samples
replayed through the wind filter with its allowances changed (what a wind model would buy,
and whether its standard errors stay honest), and the layered wind's shear likewise. Figures, not pass/fail: the targets are in
issue 12.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from threadpoolctl import threadpool_limits  # noqa: E402

from core.units import FPS_PER_KT  # noqa: E402
from scenarios.hudson_1549 import scenario_data  # noqa: E402
from refinement.wind import WindEstimator  # noqa: E402
from sim.loop import ClosedLoop, run_scenario  # noqa: E402
from sim.scenario import Scenario, load_scenario, parse_scenario  # noqa: E402
from sim.setup import make_estimator, wind_params  # noqa: E402
from sim.truth import true_g0  # noqa: E402

METHODS = ("compensated", "paper")
RECORDER_STARTS_S = tuple(float(t) for t in range(0, 41, 4))


@dataclass(frozen=True)
class Row:
    case: str
    method: str
    truth: float
    accepted: int
    first_s: float | None
    err_min_pct: float | None
    err_max_pct: float | None
    longest_wait_s: float | None
    last_se: float | None
    outcome: str
    wall_s: float
    #: accepted estimates within 2 standard errors of the truth, and how many had one
    within_2se: int = 0
    with_se: int = 0


def fly(case: str, scenario: Scenario, method: str) -> Row:
    scenario = scenario.with_changes(estimator=method, refine=True)
    truth = true_g0(scenario)
    t0 = time.perf_counter()
    s = run_scenario(scenario)
    wall = time.perf_counter() - t0
    times = [t for t, _ in s.g0_estimates]
    errs = [(g - truth) / truth * 100.0 for _, g in s.g0_estimates]
    clean_end = next((t for t, kind, _ in s.events if kind == "config"), s.sim_time_s)
    marks = [t for t in times if t <= clean_end] + ([clean_end] if times and times[0] <= clean_end else [])
    wait = max(b - a for a, b in zip(marks, marks[1:])) if len(marks) > 1 else None
    ses = [se for _, se in s.g0_standard_errors] if s.g0_standard_errors else []
    outcome = s.outcome + ("" if s.touchdown is None or s.outcome not in ("landed", "overran", "off_runway")
                           else f" {s.airport} {s.runway}{'' if s.within_tolerance else ' (out of tolerance)'}")
    covered, with_se = coverage(s.g0_estimates, s.g0_standard_errors, truth)
    return Row(case, method, truth, len(times), times[0] if times else None, min(errs) if errs else None,
               max(errs) if errs else None, wait, ses[-1] if ses else None, outcome, wall, covered, with_se)


def coverage(estimates, standard_errors, truth: float) -> tuple[int, int]:
    """How many accepted estimates lie within 2 standard errors of the truth, of how many
    carry a finite one (an honest standard error covers about 95 %)."""
    se_at = dict(standard_errors)
    pairs = [(g, se_at.get(t, math.nan)) for t, g in estimates]
    pairs = [(g, se) for g, se in pairs if math.isfinite(se)]
    return sum(abs(g - truth) <= 2.0 * se for g, se in pairs), len(pairs)


def wind_case(base: Scenario, from_deg: float, speed_kt: float) -> Scenario:
    import math

    v = speed_kt * FPS_PER_KT  # blowing toward from + 180
    north, east = -v * math.cos(math.radians(from_deg)), -v * math.sin(math.radians(from_deg))
    return base.with_changes(wind_ned_fps=(north, east, 0.0), name=f"wind_{speed_kt:g}kt_from_{from_deg:03.0f}")


def cases(quick: bool) -> list[tuple[str, Scenario]]:
    starts = (4.0, 28.0) if quick else RECORDER_STARTS_S
    out = [(f"1549 t+{t:g}", parse_scenario(scenario_data(t, None, True, 1549), source="bench")) for t in starts]
    out.append(("damaged A320G", load_scenario(ROOT / "scenarios" / "damaged_a320.toml")))
    out.append(("c172p engine out", load_scenario(ROOT / "scenarios" / "c172_engine_out.toml")))
    base = load_scenario(ROOT / "scenarios" / "steady_wind.toml")
    speeds, dirs = ((15.0,), (0.0, 180.0)) if quick else ((15.0, 25.0), (0.0, 90.0, 180.0, 270.0))
    out += [(f"A320G wind {kt:g} kt from {d:03.0f}", wind_case(base, d, kt)) for kt in speeds for d in dirs]
    return out


def fmt(v, spec: str, none: str = "-") -> str:
    return none if v is None else format(v, spec)


def table(rows: list[Row]) -> str:
    head = ("| case | method | truth | accepted | first (s) | error range (%) | within 2 se | longest gap after first (s) | "
            "last se | outcome |\n|---|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for r in rows:
        err = "-" if r.err_min_pct is None else f"{r.err_min_pct:+.1f} .. {r.err_max_pct:+.1f}"
        cov = f"{r.within_2se}/{r.with_se}" if r.with_se else "-"
        lines.append(f"| {r.case} | {r.method} | {r.truth:.2f} | {r.accepted} | {fmt(r.first_s, '.0f')} | {err} | {cov} | "
                     f"{fmt(r.longest_wait_s, '.0f')} | {fmt(r.last_se, '.2f')} | {r.outcome} |")
    return "\n".join(lines)


def refine_on_off(starts: tuple[float, ...]) -> str:
    lines = ["| recorder start | refine | outcome | touchdown along (ft) | g0 flown at the end |", "|---|---|---|---|---|"]
    latest = {True: None, False: None}
    for t in starts:
        for refine in (True, False):
            s = run_scenario(parse_scenario(scenario_data(t, None, refine, 1549), source="bench"))
            td = "-" if s.touchdown is None else f"{s.touchdown.along_ft:.0f}"
            ok = s.outcome == "landed" and s.within_tolerance and s.airport == "KLGA"
            if ok:
                latest[refine] = t
            lines.append(f"| t+{t:g} | {'on' if refine else 'off'} | {s.outcome} {s.airport} {s.runway} | {td} | "
                         f"{s.g0_final:.2f} |")
    lines.append("")
    lines.append(f"latest recorder start landing at KLGA within tolerance: refine on t+{latest[True]}, "
                 f"refine off t+{latest[False]}")
    return "\n".join(lines)


def seed_sweep(starts: tuple[float, ...], seeds: int) -> str:
    """1549 from ``starts`` with sensor-noise seeds 1..``seeds``, compensated estimator: per
    start the first estimate's range over the seeds, the worst error and how many flights
    accepted an estimate more than 3 % off (one seed per case says little about a tail)."""
    lines = ["| recorder start | seeds | first (s), min .. max | worst error (%) | flights with an estimate outside 3 % | "
             "within 2 se |", "|---|---|---|---|---|---|"]
    for t in starts:
        firsts, worst, outside, covered, with_se = [], 0.0, 0, 0, 0
        for seed in range(1, seeds + 1):
            sc = parse_scenario(scenario_data(t, None, True, seed), source="bench").with_changes(estimator="compensated")
            truth = true_g0(sc)
            s = run_scenario(sc)
            errs = [(g - truth) / truth * 100.0 for _, g in s.g0_estimates]
            if s.g0_estimates:
                firsts.append(s.g0_estimates[0][0])
            worst = max([worst] + [abs(e) for e in errs])
            outside += any(abs(e) > 3.0 for e in errs)
            c, w = coverage(s.g0_estimates, s.g0_standard_errors, truth)
            covered, with_se = covered + c, with_se + w
            print(f"seed sweep t+{t:g} seed {seed}: {len(errs)} accepted", file=sys.stderr, flush=True)
        first = f"{min(firsts):.0f} .. {max(firsts):.0f}" if firsts else "-"
        lines.append(f"| t+{t:g} | {seeds} | {first} | {worst:.1f} | {outside} | {covered}/{with_se} |")
    return "\n".join(lines)


def se_budgets_at(scenario: Scenario, times_s: tuple[float, ...]) -> list[tuple[float, dict[str, float]]]:
    """Fly ``scenario`` (compensated estimator, refinement on) closed loop and return, at each of
    ``times_s`` (increasing), the time reached and the estimator's last fit's relative standard
    error by source (``CompensatedEstimator.se_budget``)."""
    loop = ClosedLoop(scenario.with_changes(estimator="compensated", refine=True))
    out = []
    with threadpool_limits(limits=1, user_api="blas"):  # as ClosedLoop.run flies
        for t_s in times_s:
            while loop.t_s < t_s - 1e-9 and (loop.last is None or loop.last.outcome is None):
                loop.cycle()
            out.append((loop.t_s, loop.estimator.se_budget))
    return out


#: Where the budget is read: the starts whose first estimate waits longest (issue 12), at the
#: target's 25 s and 5 s before.
BUDGET_STARTS_S = (4.0, 12.0)
BUDGET_TIMES_S = (20.0, 25.0)


def budget_table(starts_s: tuple[float, ...] = BUDGET_STARTS_S, times_s: tuple[float, ...] = BUDGET_TIMES_S) -> str:
    """The standard error by source for 1549 from ``starts_s`` at ``times_s``, with the scenario's
    sensor noise and with the sensors perfect (noise off: the wind filter keeps its default noise
    figures and allowances, so what is left is what the model allows for, not what the noise did)."""
    cols: list[tuple[str, float, dict[str, float]]] = []
    for start in starts_s:
        base = parse_scenario(scenario_data(start, None, True, 1549), source="bench")
        for label, sc in (("noise", base), ("perfect sensors", base.with_changes(
                sensors=replace(base.sensors, noise=False)))):
            for t, budget in se_budgets_at(sc, times_s):
                cols.append((f"t+{start:g} {label}", t, budget))
    keys = list(dict.fromkeys(k for _, _, b in cols for k in b))

    def total(b):
        return math.sqrt(max(sum(math.copysign(v * v, v) for v in b.values()), 0.0)) if b else math.nan

    lines = ["standard error of 1549 by source (% of g0, 1 sigma; squares add, a cross term signed); the gate "
             "accepts at most 1.5",
             "| source | " + " | ".join(f"{name} at {t:.0f} s" for name, t, _ in cols) + " |",
             "|---|" + "---|" * len(cols)]
    lines += [f"| {k} | " + " | ".join(f"{100 * b[k]:+.2f}" if k in b else "-" for _, _, b in cols) + " |" for k in keys]
    lines.append("| total | " + " | ".join(f"{100 * total(b):.2f}" for _, _, b in cols) + " |")
    return "\n".join(lines)


def capture(scenario: Scenario, until_s: float) -> tuple[list[tuple[str, tuple, dict]], list]:
    """Fly ``scenario`` (compensated, refinement on) closed loop to ``until_s``; the calls the
    loop made to its wind filter and estimator, in order (("w" | "e" | "r", args, kwargs)), and
    the estimator's answers (its ``Sample`` per "e" call)."""
    loop = ClosedLoop(scenario.with_changes(estimator="compensated", refine=True))
    calls: list[tuple[str, tuple, dict]] = []
    answers: list = []

    def tap(kind, fn):
        def wrapped(*a, **k):
            calls.append((kind, a, k))
            out = fn(*a, **k)
            if kind == "e":
                answers.append(out)
            return out
        return wrapped

    loop.wind.update = tap("w", loop.wind.update)
    loop.estimator.update = tap("e", loop.estimator.update)
    loop.estimator.reset = tap("r", loop.estimator.reset)
    with threadpool_limits(limits=1, user_api="blas"):
        while loop.t_s < until_s - 1e-9 and (loop.last is None or loop.last.outcome is None):
            loop.cycle()
    return calls, answers


def replay(scenario: Scenario, calls, heading_bias_deg: float = 0.0, max_rel_se: float | None = None,
           **wind_changes) -> list[tuple[float, object, float]]:
    """The captured ``calls`` through a fresh wind filter (``wind_changes`` to its parameters)
    and estimator: per estimator sample (time, ``Sample``, relative standard error or NaN).
    ``heading_bias_deg``: added to every heading the wind filter reads (a biased heading
    reference; the estimator's own inputs have no heading in them); ``max_rel_se``: the
    estimator's acceptance gate, if not its own."""
    wind = WindEstimator(replace(wind_params(scenario.sensors), **wind_changes))
    est = make_estimator(scenario, scenario.profile.glide_model(scenario.g0_prior or scenario.profile.g0,
                                                                scenario.dirty_g or scenario.profile.dirty_g))
    if max_rel_se is not None:
        est.params = replace(est.params, max_rel_se=max_rel_se)
    est.attach_wind(wind)
    out = []
    for kind, a, k in calls:
        if kind == "w":
            wind.update(a[0], a[1], (a[2] + heading_bias_deg) % 360.0, *a[3:], **k)
        elif kind == "r":
            est.reset()
        else:
            sample = est.update(*a, **k)
            b = est.se_budget if sample.g_hat is not None else {}
            se = math.sqrt(max(sum(math.copysign(v * v, v) for v in b.values()), 0.0)) if b else math.nan
            out.append((float(a[0]), sample, se))
    return out


#: Variants replayed by --replay: the wind filter's allowances one at a time, a heading
#: reference biased by 0.5 deg (the bias prior's 1 sigma) read with and without the allowance,
#: and the acceptance gate looser than the estimator's 1.5 %
REPLAY_VARIANTS = (("as flown", {}), ("no heading-bias prior", {"heading_bias_sd_deg": 0.0}),
                   ("near-constant wind (walk 0.03)", {"wind_walk_fps_per_sqrt_s": 0.03}),
                   ("both", {"heading_bias_sd_deg": 0.0, "wind_walk_fps_per_sqrt_s": 0.03}),
                   ("heading biased 0.5 deg", {"heading_bias_deg": 0.5}),
                   ("heading biased 0.5 deg, no bias prior", {"heading_bias_deg": 0.5, "heading_bias_sd_deg": 0.0}),
                   ("gate 2 % (not 1.5)", {"max_rel_se": 0.02}), ("gate 3 %", {"max_rel_se": 0.03}))


def replay_table(seeds: int, start_s: float = 4.0, until_s: float = 50.0, at_s=(20.0, 25.0, 30.0)) -> str:
    """1549 from ``start_s`` with noise seeds 1..``seeds`` and 1549, flown to ``until_s``; the same
    samples replayed with the wind filter's allowances changed: the first accepted estimate, the
    worst accepted error, and the errors and standard errors ``at_s`` seconds after the start
    (what a wind model would buy, and whether its standard errors stay honest)."""
    flights = []
    for seed in list(range(1, seeds + 1)) + [1549]:
        sc = parse_scenario(scenario_data(start_s, None, True, seed), source="bench").with_changes(
            estimator="compensated")
        flights.append((sc, true_g0(sc), capture(sc, until_s)[0]))
        print(f"replay: captured t+{start_s:g} seed {seed}", file=sys.stderr, flush=True)
    lines = [f"1549 t+{start_s:g}, {len(flights)} noisy flights replayed (errors in % of the truth)",
             "| variant | first (s) | worst accepted | " + " | ".join(
                 f"at {t:g} s: RMS error, largest, mean se" for t in at_s) + " |", "|---|---|---|" + "---|" * len(at_s)]
    for name, changes in REPLAY_VARIANTS:
        firsts, worst, errs, ses = [], 0.0, {t: [] for t in at_s}, {t: [] for t in at_s}
        for sc, truth, calls in flights:
            rows = replay(sc, calls, **changes)
            acc = [(t, 100.0 * (smp.estimate.g0 - truth) / truth) for t, smp, _ in rows if smp.estimate is not None]
            firsts += [acc[0][0]] if acc else []
            worst = max([worst] + [abs(e) for _, e in acc])
            for t in at_s:
                near = [r for r in rows if r[1].g_hat is not None and abs(r[0] - t) <= 0.5]
                if near:
                    errs[t].append(100.0 * (near[0][1].g_hat - truth) / truth)
                    ses[t].append(100.0 * near[0][2])
        first = f"{min(firsts):.0f} .. {max(firsts):.0f}" if firsts else "-"
        cells = [f"{math.sqrt(sum(e * e for e in errs[t]) / len(errs[t])):.1f}, {max(map(abs, errs[t])):.1f}, "
                 f"{sum(ses[t]) / len(ses[t]):.1f}" if errs[t] else "-" for t in at_s]
        lines.append(f"| {name} | {first} ({len(firsts)}/{len(flights)}) | {worst:.1f} | " + " | ".join(cells) + " |")
    lines += ["", shear_replay_table()]
    return "\n".join(lines)


def shear_replay_table(until_s: float = 150.0) -> str:
    """The layered wind (a shear: 270/10 at the start to 320/25 at the surface) flown once and
    replayed with the wind's random walk cut: what the walk's allowance is for."""
    sc = load_scenario(ROOT / "scenarios" / "layered_wind.toml").with_changes(estimator="compensated", refine=True)
    truth = true_g0(sc)
    calls = capture(sc, until_s)[0]
    lines = [f"layered wind, one flight replayed to {until_s:g} s (errors in % of the truth)",
             "| wind model | first (s) | accepted | error range |", "|---|---|---|---|"]
    for name, changes in (("as flown", {}), ("walk 0.1", {"wind_walk_fps_per_sqrt_s": 0.1}),
                          ("near-constant wind (walk 0.03)", {"wind_walk_fps_per_sqrt_s": 0.03})):
        acc = [(t, 100.0 * (smp.estimate.g0 - truth) / truth) for t, smp, _ in replay(sc, calls, **changes)
               if smp.estimate is not None]
        err = f"{min(e for _, e in acc):+.1f} .. {max(e for _, e in acc):+.1f}" if acc else "-"
        lines.append(f"| {name} | {fmt(acc[0][0] if acc else None, '.0f')} | {len(acc)} | {err} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m sim.bench_estimator", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="two 1549 starts, two winds (a few minutes less)")
    p.add_argument("--json", type=Path, help="also write the rows as JSON to this file")
    p.add_argument("--seeds", type=int, default=0, metavar="N",
                   help="also fly 1549 t+4, t+12, t+40 with noise seeds 1..N (compensated) and count the flights "
                        "with an estimate outside 3 %%")
    p.add_argument("--budget", action="store_true", help="only the standard-error budget table (four short flights)")
    p.add_argument("--replay", type=int, default=0, metavar="N",
                   help="only: 1549 t+4 with noise seeds 1..N and 1549, replayed with the wind filter's allowances "
                        "changed (first estimate, errors and standard errors at 20, 25, 30 s)")
    args = p.parse_args(argv)
    if args.replay < 0:
        p.error(f"--replay must be >= 0, got {args.replay}")
    if args.replay:
        print(replay_table(args.replay))
        return 0
    if args.budget:
        print(budget_table())
        return 0
    if args.seeds < 0:
        p.error(f"--seeds must be >= 0, got {args.seeds}")
    rows = []
    todo = cases(args.quick)
    for i, (name, scenario) in enumerate(todo, 1):
        for method in METHODS:
            rows.append(fly(name, scenario, method))
            print(f"[{i}/{len(todo)}] {name} {method}: {rows[-1].accepted} accepted, {rows[-1].outcome}",
                  file=sys.stderr, flush=True)
    print(table(rows))
    print()
    print(refine_on_off((4.0, 28.0) if args.quick else RECORDER_STARTS_S))
    if args.seeds:
        print()
        print(seed_sweep((4.0, 12.0, 40.0), args.seeds))
    print()
    print(budget_table())
    if args.json:
        args.json.write_text(json.dumps([r.__dict__ for r in rows], indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
