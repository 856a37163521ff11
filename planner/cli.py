"""``python -m planner``: plan glide trajectories from one state (or a batch of states)."""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from aircraft.model import GlideModel
from aircraft.profiles import PROFILES, get_profile
from planner.geo import magnetic_to_true_deg
from planner.plan import DEFAULT_BANKS_DEG, PlanSet, StartState, plan
from planner.runways import LandingSite, airport_runways, find_runway, load_sites, runways_within
from planner.trajectory import SEARCHES, final_energy_ft

PROG = "python -m planner"


class InputError(ValueError):
    """Bad user input: reported as one line, exit status 2."""


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Plan loss-of-thrust glide trajectories (Dubins airplane paths with spirals "
                    "and an extended final) from one aircraft state to every candidate runway "
                    "and bank angle, and rank them by the six safety metrics of Paul et al. (2017).",
        epilog="Headings are true, clockwise from north. Altitudes are MSL feet. Example: "
               f"{PROG} --lat 40.8513 --lon -73.8767 --alt-ft 3152 --magnetic-heading-deg 0.7 "
               "--magnetic-variation-deg -13.25 --airspeed-kt 207 --airport KLGA --bank 30 45",
    )
    state = p.add_argument_group("start state")
    state.add_argument("--lat", type=float, help="latitude, deg (north positive)")
    state.add_argument("--lon", type=float, help="longitude, deg (east positive)")
    state.add_argument("--alt-ft", type=float, help="altitude, ft MSL")
    state.add_argument("--heading-deg", type=float, help="true heading, deg [0, 360)")
    state.add_argument("--magnetic-heading-deg", type=float, help="magnetic heading H, deg (instead of --heading-deg)")
    state.add_argument("--magnetic-variation-deg", type=float,
                       help="magnetic variation V, deg, west negative: true = H + V")
    state.add_argument("--airspeed-kt", type=float,
                       help="true airspeed flown in turns, kt (sets the turn radius; default: the "
                            "aircraft's best-glide speed)")
    model = p.add_argument_group("aircraft")
    model.add_argument("--aircraft", choices=sorted(PROFILES), default=None,
                       help="aircraft profile (default a320 unless --g0 is given)")
    model.add_argument("--g0", type=float, help="clean best-glide ratio (overrides the profile)")
    model.add_argument("--dirty-g", type=float, help="dirty (gear + flaps) glide ratio of the final")
    sites = p.add_argument_group("landing sites")
    sites.add_argument("--airport", action="append", default=[], metavar="ICAO",
                       help="candidate airport, every open runway end (repeatable)")
    sites.add_argument("--runway", action="append", default=[], metavar="IDENT",
                       help="keep only these runway ends of the --airport airports (repeatable, e.g. 04)")
    sites.add_argument("--within-nm", type=float, metavar="R", help="every runway end within R nm of the start")
    sites.add_argument("--sites", type=Path, metavar="FILE",
                       help="custom sites CSV: name,lat_deg,lon_deg,elevation_ft,heading_deg,length_ft,width_ft")
    opts = p.add_argument_group("planning and output")
    opts.add_argument("--bank", type=float, nargs="+", default=None, metavar="DEG",
                      help=f"bank angles, deg in (0, 90) (default {' '.join(f'{b:g}' for b in DEFAULT_BANKS_DEG)})")
    opts.add_argument("--search", choices=SEARCHES, default="exact",
                      help="extended-final solve: exact (to 0.001 ft) or the paper's linear 50 ft steps")
    opts.add_argument("--approach-kt", type=float, metavar="KT",
                      help="true airspeed at the threshold: the kinetic energy from --airspeed-kt down to it "
                           "is budgeted on the final, which gets longer (default: none, the paper's model)")
    opts.add_argument("--min-final-agl-ft", type=float, metavar="FT",
                      help="the final starts at least this high above the runway (default 0, the paper's model)")
    opts.add_argument("--json", action="store_true", help="print the result as JSON")
    opts.add_argument("--points", action="store_true", help="include trajectory points in the JSON")
    opts.add_argument("--rrd", type=Path, metavar="FILE", help="write a rerun recording of runways and candidates")
    opts.add_argument("--batch", type=Path, metavar="FILE.jsonl",
                      help="plan one state per line (keys as the flags, underscores: lat, alt_ft, airport, ...)")
    opts.add_argument("--out", type=Path, metavar="FILE", help="write --batch results here instead of stdout")
    opts.add_argument("--force", action="store_true", help="allow overwriting --out / --rrd files")
    return p


# ---------------------------------------------------------------- requests

_KEYS = {
    "lat": float, "lon": float, "alt_ft": float, "heading_deg": float,
    "magnetic_heading_deg": float, "magnetic_variation_deg": float, "airspeed_kt": float,
    "aircraft": str, "g0": float, "dirty_g": float, "airport": list, "runway": list,
    "within_nm": float, "sites": str, "bank": list, "search": str, "points": bool,
    "approach_kt": float, "min_final_agl_ft": float,
}


def _number(name: str, value: Any, *, lo: float | None = None, hi: float | None = None,
            lo_open: bool = False, hi_open: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{name}: expected a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{name}: must be finite, got {value!r}")
    if lo is not None and (value <= lo if lo_open else value < lo):
        raise InputError(f"{name}: must be {'>' if lo_open else '>='} {lo:g}, got {value:g}")
    if hi is not None and (value >= hi if hi_open else value > hi):
        raise InputError(f"{name}: must be {'<' if hi_open else '<='} {hi:g}, got {value:g}")
    return value


def _resolve_sites(req: dict[str, Any], lat: float, lon: float, alt_ft: float) -> list[LandingSite]:
    sites: list[LandingSite] = []
    airports = [str(a).upper() for a in req.get("airport") or []]
    runways = [str(r) for r in req.get("runway") or []]
    if runways and not airports:
        raise InputError("runway: give --airport too (runway designators belong to an airport)")
    try:
        for icao in airports:
            if runways:  # each designator must exist at each named airport
                sites += [find_runway(icao, ident) for ident in runways]
            else:
                sites += airport_runways(icao)
        if req.get("sites"):
            sites += load_sites(req["sites"])
    except ValueError as exc:
        raise InputError(str(exc)) from None
    for site in sites:
        if alt_ft < site.elevation_ft:
            raise InputError(f"alt_ft: start altitude {alt_ft:g} ft is below the elevation of "
                             f"{site.label} ({site.elevation_ft:g} ft); a glide cannot climb")
    if req.get("within_nm") is not None:
        radius = _number("within_nm", req["within_nm"], lo=0.0, lo_open=True, hi=500.0)
        near = [s for s in runways_within(lat, lon, radius) if s.elevation_ft <= alt_ft]
        sites += [s for s in near if s not in sites]
    if not sites:
        raise InputError("no landing sites: give --airport ICAO, --within-nm R (none found) or --sites FILE")
    return sites


def parse_request(req: dict[str, Any]) -> tuple[StartState, list[LandingSite], GlideModel, list[float], str]:
    """Validate one planning request (flag names with underscores) into planner inputs
    (the final's options: :func:`final_options`)."""
    unknown = sorted(set(req) - set(_KEYS))
    if unknown:
        raise InputError(f"unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(_KEYS))}")
    for name in ("lat", "lon", "alt_ft"):
        if req.get(name) is None:
            raise InputError(f"{name}: required")
    lat = _number("lat", req["lat"], lo=-90.0, hi=90.0)
    lon = _number("lon", req["lon"], lo=-180.0, hi=180.0)
    alt_ft = _number("alt_ft", req["alt_ft"], lo=-1500.0, hi=60000.0)
    if req.get("heading_deg") is not None:
        if req.get("magnetic_heading_deg") is not None:
            raise InputError("heading_deg: give a true heading or a magnetic one, not both")
        heading = _number("heading_deg", req["heading_deg"], lo=0.0, hi=360.0, hi_open=True)
    elif req.get("magnetic_heading_deg") is not None:
        if req.get("magnetic_variation_deg") is None:
            raise InputError("magnetic_variation_deg: required with magnetic_heading_deg (west negative)")
        h = _number("magnetic_heading_deg", req["magnetic_heading_deg"], lo=0.0, hi=360.0, hi_open=True)
        v = _number("magnetic_variation_deg", req["magnetic_variation_deg"], lo=-180.0, hi=180.0)
        heading = magnetic_to_true_deg(h, v)
    else:
        raise InputError("heading_deg: required (true, deg), or magnetic_heading_deg with magnetic_variation_deg")

    if req.get("aircraft") is not None:
        try:
            profile = get_profile(str(req["aircraft"]))
        except ValueError as exc:
            raise InputError(f"aircraft: {exc}") from None
    else:
        profile = PROFILES["a320"]
    g0 = _number("g0", req["g0"], lo=0.0, lo_open=True, hi=100.0) if req.get("g0") is not None else profile.g0
    dirty = (_number("dirty_g", req["dirty_g"], lo=0.0, lo_open=True) if req.get("dirty_g") is not None
             else min(profile.dirty_g, g0))
    if dirty > g0:
        raise InputError(f"dirty_g: must not exceed g0 ({g0:g}), got {dirty:g}")
    airspeed = (_number("airspeed_kt", req["airspeed_kt"], lo=0.0, lo_open=True, hi=1000.0)
                if req.get("airspeed_kt") is not None else profile.best_glide_kt)
    banks_in = req.get("bank")
    if banks_in is None:
        banks = list(DEFAULT_BANKS_DEG)
    else:
        if not isinstance(banks_in, list) or not banks_in:
            raise InputError("bank: expected a list of angles in (0, 90) deg")
        banks = [_number("bank", b, lo=0.0, lo_open=True, hi=90.0, hi_open=True) for b in banks_in]
    search = req.get("search") or "exact"
    if search not in SEARCHES:
        raise InputError(f"search: must be one of {', '.join(SEARCHES)}, got {search!r}")
    for key in ("airport", "runway"):
        if req.get(key) is not None and not isinstance(req[key], list):
            raise InputError(f"{key}: expected a list of strings, got {req[key]!r}")
    sites = _resolve_sites(req, lat, lon, alt_ft)
    state = StartState(lat, lon, alt_ft, heading, airspeed)
    return state, sites, GlideModel.with_dirty_ratio(g0, dirty), banks, search


def final_options(req: dict[str, Any], airspeed_kt: float) -> dict[str, float]:
    """``plan`` keyword arguments for the final: energy budget and least start height."""
    out: dict[str, float] = {}
    if req.get("approach_kt") is not None:
        approach = _number("approach_kt", req["approach_kt"], lo=0.0, lo_open=True, hi=1000.0)
        if approach > airspeed_kt:
            raise InputError(f"approach_kt: must not exceed the airspeed flown ({airspeed_kt:g} kt), got {approach:g}")
        out["final_energy_ft"] = final_energy_ft(airspeed_kt, approach)
    if req.get("min_final_agl_ft") is not None:
        out["min_final_height_ft"] = _number("min_final_agl_ft", req["min_final_agl_ft"], lo=0.0, hi=5000.0)
    return out


# ---------------------------------------------------------------- output

def result_json(result: PlanSet, *, points: bool = False) -> dict[str, Any]:
    frame = result.frame
    out = []
    for c in result.candidates:
        p = c.path
        row: dict[str, Any] = {
            "airport": c.site.airport,
            "runway": c.site.runway,
            "bank_deg": c.bank_deg,
            "reachable": p.reachable,
            "rank": c.rank,
            "utility": c.utility,
            "arrival_error_ft": p.arrival_error_ft if p.reachable else None,
            "deficit_ft": p.deficit_ft,
            "spiral_turns": p.spiral_turns,
            "extension_ft": p.extension_ft,
            "length_ft": p.length_ft,
            "metrics": c.metrics,
            "normalized": c.normalized,
        }
        if points:
            row["points"] = p.trajectory.points.round(3).tolist()
        out.append(row)
    return {"frame": {"lat0_deg": frame.lat0_deg, "lon0_deg": frame.lon0_deg, "h0_ft": frame.h0_ft},
            "elapsed_ms": result.elapsed_ms, "candidates": out}


def result_table(result: PlanSet) -> str:
    head = (f"{'rank':>4}  {'site':<12} {'bank':>4}  {'utility':>7}  {'z_bar ft':>8} {'d_bar ft':>8} "
            f"{'th/z':>7} {'turns':>5} {'length ft':>9} {'e ft':>7}  {'spirals':>7}  status")
    lines = [head, "-" * len(head)]
    for c in result.candidates:
        p = c.path
        if c.reachable:
            m = c.metrics
            lines.append(
                f"{c.rank:>4}  {c.site.label:<12} {c.bank_deg:>4.0f}  {c.utility:>7.3f}  "
                f"{m['avg_altitude_ft']:>8.0f} {m['avg_distance_ft']:>8.0f} {m['avg_bank_over_height']:>7.4f} "
                f"{m['turns']:>5.0f} {m['length_ft']:>9.0f} {m['extension_ft']:>7.0f}  {p.spiral_turns:>7d}  "
                f"reachable (arrives {p.arrival_error_ft:+.2f} ft)")
        else:
            lines.append(f"{'-':>4}  {c.site.label:<12} {c.bank_deg:>4.0f}  {'':>7}  {'':>8} {'':>8} {'':>7} "
                         f"{p.turns:>5d} {p.length_ft:>9.0f} {'':>7}  {'':>7}  unreachable "
                         f"(short by {p.deficit_ft:.0f} ft)")
    lines.append(f"planned {len(result.candidates)} candidates in {result.elapsed_ms:.1f} ms")
    return "\n".join(lines)


def _check_writable(path: Path, force: bool, flag: str) -> None:
    if path.exists() and not force:
        raise InputError(f"{flag}: {path} exists; pass --force to overwrite it")
    if not path.parent.exists():
        raise InputError(f"{flag}: folder {path.parent} does not exist")


def _args_request(args: argparse.Namespace) -> dict[str, Any]:
    req = {k: getattr(args, k) for k in _KEYS if k != "points"}
    req["sites"] = str(args.sites) if args.sites else None
    if args.aircraft is None and args.g0 is None:
        req["aircraft"] = "a320"
    return req


def _run_batch(args: argparse.Namespace) -> int:
    try:
        lines = args.batch.read_text().splitlines()
    except OSError as exc:
        raise InputError(f"batch: cannot read {args.batch}: {exc.strerror}") from None
    sink = open(args.out, "w") if args.out else sys.stdout
    failures = 0
    try:
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            try:
                req = json.loads(line)
                if not isinstance(req, dict):
                    raise InputError("expected a JSON object of flag names with underscores")
                state, sites, model, banks, search = parse_request(req)
                final = final_options(req, state.airspeed_kt)
                res = result_json(plan(state, sites, model, banks, search=search, **final),
                                  points=bool(req.get("points")))
                res = {"line": number, **res}
            except json.JSONDecodeError as exc:
                failures += 1
                res = {"line": number, "error": f"not JSON: {exc.msg} at column {exc.colno}"}
            except ValueError as exc:  # InputError included
                failures += 1
                res = {"line": number, "error": str(exc)}
            sink.write(json.dumps(res) + "\n")
            if args.out and number % 100 == 0:
                print(f"{PROG}: {number}/{len(lines)} lines", file=sys.stderr)
    finally:
        if args.out:
            sink.close()
    if failures:
        print(f"{PROG}: {failures} of {len(lines)} batch lines had errors (see their 'error' field)",
              file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        for path, flag in ((args.out, "--out"), (args.rrd, "--rrd")):
            if path is not None:
                _check_writable(path, args.force, flag)
        if args.batch:
            return _run_batch(args)
        req = _args_request(args)
        state, sites, model, banks, search = parse_request(req)
        result = plan(state, sites, model, banks, search=search, **final_options(req, state.airspeed_kt))
    except ValueError as exc:  # InputError included
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    if args.rrd:
        from planner.record import write_plan_recording

        write_plan_recording(args.rrd, result)
    if args.json:
        print(json.dumps(result_json(result, points=args.points)))
    else:
        print(result_table(result))
        if args.rrd:
            print(f"recording written to {args.rrd} (open with: rerun {args.rrd})")
    return 0
