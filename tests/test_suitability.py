"""Runway suitability (issue 10, item 3): landing length and surface per aircraft."""
from __future__ import annotations

import json

import pytest

from aircraft.profiles import PROFILES
from planner.runways import SURFACES, LandingSite, airport_runways
from planner.suitability import exclusion_note, screen, unsuitable_reason

A320, C172 = PROFILES["A320G"], PROFILES["c172p"]


def _site(length_ft=5000.0, displaced_ft=0.0, surface="paved", name="X"):
    return LandingSite(name, "09", 40.0, -74.0, 10.0, 90.0, length_ft, 100.0, displaced_ft, surface)


def test_profiles_carry_landing_figures():
    for p in PROFILES.values():
        assert p.landing_length_ft > 0 and p.max_crosswind_kt > 0
        assert p.surfaces <= set(SURFACES) and "water" not in p.surfaces
    assert 3.5 <= A320.landing_length_ft / C172.landing_length_ft <= 5.0  # "a factor of about four"
    assert A320.surfaces == {"paved", "unknown"}
    assert (A320.max_crosswind_kt, A320.max_tailwind_kt) == (38.0, 10.0)
    assert (C172.max_crosswind_kt, C172.max_tailwind_kt) == (15.0, None)


def test_shorter_than_needed_is_excluded_with_the_numbers():
    short = _site(length_ft=4552.0, displaced_ft=371.0)  # KCDW 04: 4,181 ft from the threshold
    assert unsuitable_reason(short, A320) == "short: 4,181 ft < 4,724 ft needed"
    assert unsuitable_reason(short, C172) is None
    assert unsuitable_reason(_site(length_ft=4724.0), A320) is None  # exactly enough is enough
    assert unsuitable_reason(_site(length_ft=5100.0, displaced_ft=401.0), A320) is not None  # displaced counts


def test_surfaces_per_aircraft():
    assert unsuitable_reason(_site(9000.0, surface="grass"), A320) == "surface grass: A320G lands on paved, unknown"
    assert unsuitable_reason(_site(9000.0, surface="unknown"), A320) is None
    assert unsuitable_reason(_site(3000.0, surface="grass"), C172) is None
    assert unsuitable_reason(_site(3000.0, surface="unpaved"), C172) is None
    assert "surface water" in unsuitable_reason(_site(3000.0, surface="water"), C172)
    both = unsuitable_reason(_site(3000.0, surface="water"), A320)
    assert both.startswith("short: 3,000 ft") and "surface water" in both


def test_kcdw_excluded_for_the_a320_and_usable_for_the_c172():
    ends = airport_runways("KCDW")
    kept, excluded = screen(ends, A320)
    assert kept == [] and [e.site.runway for e in excluded] == ["04", "10", "22", "28"]
    assert [e.site.landing_length_ft for e in excluded] == [4181.0, 3719.0, 4552.0, 3719.0]
    note = exclusion_note(excluded, A320, "pass --include-short")
    assert "every runway end of KCDW" in note and "KCDW 04 (short: 4,181 ft < 4,724 ft needed)" in note
    assert "--include-short" in note
    assert screen(ends, C172) == (ends, [])


@pytest.mark.parametrize("icao", ["KLGA", "KTEB", "KEWR"])
def test_new_york_airliner_airports_keep_every_end(icao):
    ends = airport_runways(icao)
    assert screen(ends, A320) == (ends, []) and screen(ends, C172) == (ends, [])


# --- python -m planner ----------------------------------------------------------------

from planner.cli import main  # noqa: E402

KCDW_START = ["--lat", "40.87", "--lon", "-74.2", "--alt-ft", "6000", "--heading-deg", "270", "--bank", "30"]


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_all_excluded_at_the_named_airport_says_so(capsys):
    code, out, err = _run(KCDW_START + ["--airport", "KCDW"], capsys)
    assert code == 2 and out == ""
    assert "no landing sites: 4 runway ends excluded for A320G (every runway end of KCDW)" in err
    assert "KCDW 04 (short: 4,181 ft < 4,724 ft needed)" in err and "--include-short" in err


def test_cli_named_short_runway_excluded_with_a_note(capsys):
    code, out, _ = _run(KCDW_START + ["--airport", "KCDW", "--airport", "KTEB", "--json"], capsys)
    res = json.loads(out)
    assert code == 0 and {c["airport"] for c in res["candidates"]} == {"KTEB"}
    assert [(e["runway"], e["landing_length_ft"], e["reason"]) for e in res["excluded"]][0] == (
        "04", 4181.0, "short: 4,181 ft < 4,724 ft needed")
    code, out, _ = _run(KCDW_START + ["--airport", "KCDW", "--airport", "KTEB"], capsys)
    assert code == 0 and "4 runway ends excluded for A320G (every runway end of KCDW)" in out.splitlines()[-1]


def test_cli_include_short_lists_them_marked(capsys):
    code, out, _ = _run(KCDW_START + ["--airport", "KCDW", "--include-short"], capsys)
    assert code == 0
    rows = [line for line in out.splitlines() if "KCDW 04" in line]
    assert len(rows) == 1 and "paved" in rows[0] and rows[0].endswith("[short: 4,181 ft < 4,724 ft needed]")
    code, out, _ = _run(KCDW_START + ["--airport", "KCDW", "--include-short", "--json"], capsys)
    res = json.loads(out)
    assert res["excluded"] == [] and len(res["candidates"]) == 4
    assert all(c["unsuitable"].startswith("short: ") and c["surface"] == "paved" for c in res["candidates"])


def test_cli_c172_uses_kcdw_and_table_shows_surface(capsys):
    code, out, _ = _run(["--lat", "40.87", "--lon", "-74.2", "--alt-ft", "3000", "--heading-deg", "270",
                         "--bank", "30", "--airport", "KCDW", "--aircraft", "c172p"], capsys)
    assert code == 0 and "excluded" not in out and "[short" not in out
    assert out.splitlines()[0].split()[:4] == ["rank", "site", "surface", "bank"]
    assert sum("KCDW" in line and " paved " in line for line in out.splitlines()) == 4


def test_cli_custom_site_short_for_the_a320(tmp_path, capsys):
    sites = tmp_path / "sites.csv"
    sites.write_text("name,lat_deg,lon_deg,elevation_ft,heading_deg,length_ft,width_ft,surface\n"
                     "Field,40.80,-74.10,10,90,3000,60,grass\nLong,40.80,-74.0,10,90,9000,150,\n")
    code, out, _ = _run(KCDW_START + ["--sites", str(sites), "--json"], capsys)
    res = json.loads(out)
    assert code == 0 and [c["airport"] for c in res["candidates"]] == ["Long"]
    assert res["excluded"][0]["reason"] == "short: 3,000 ft < 4,724 ft needed; surface grass: A320G lands on " \
                                           "paved, unknown"
    assert res["candidates"][0]["surface"] == "unknown"


def test_batch_include_short_key(tmp_path, capsys):
    batch = tmp_path / "b.jsonl"
    line = {"lat": 40.87, "lon": -74.2, "alt_ft": 6000, "heading_deg": 270, "bank": [30], "airport": ["KCDW"]}
    batch.write_text(json.dumps(line) + "\n" + json.dumps({**line, "include_short": True}) + "\n")
    code, out, _ = _run(["--batch", str(batch)], capsys)
    first, second = (json.loads(x) for x in out.splitlines())
    assert code == 0 and "every runway end of KCDW" in first["error"]
    assert len(second["candidates"]) == 4


# --- scenarios --------------------------------------------------------------------------

from sim.scenario import ScenarioError, parse_scenario  # noqa: E402
from sim.setup import resolve_sites, screen_sites  # noqa: E402


def _scenario(aircraft="A320G", **sites):
    return {"name": "x", "aircraft": aircraft,
            "start": {"lat_deg": 40.87, "lon_deg": -74.2, "alt_ft": 6000, "heading_deg": 270, "kcas": 200},
            "sites": sites}


def test_scenario_all_excluded_is_rejected_with_the_reason():
    with pytest.raises(ScenarioError, match=r"sites: no landing sites left: 4 runway ends excluded for A320G "
                                            r"\(every runway end of KCDW\).*set sites.include_short = true"):
        parse_scenario(_scenario(airports=["KCDW"]))


def test_scenario_named_short_runway_is_rejected():
    with pytest.raises(ScenarioError, match=r"sites.runways: KCDW 04 is excluded for A320G \(short: 4,181 ft < "
                                            r"4,724 ft needed\); set sites.include_short = true"):
        parse_scenario(_scenario(airports=["KCDW", "KTEB"], runways=["KCDW 04", "KTEB 6"]))


def test_scenario_partial_exclusion_and_include_short():
    s = parse_scenario(_scenario(airports=["KCDW", "KTEB"]))
    kept, excluded = screen_sites(s)
    assert {k.airport for k in kept} == {"KTEB"} and len(excluded) == 4
    s = parse_scenario(_scenario(airports=["KCDW"], include_short=True))
    assert s.include_short and [x.label for x in resolve_sites(s)] == ["KCDW 04", "KCDW 10", "KCDW 22", "KCDW 28"]
    assert screen_sites(s)[1] == []
    c172 = parse_scenario(_scenario("c172p", airports=["KCDW"]))
    assert len(resolve_sites(c172)) == 4 and screen_sites(c172)[1] == []


def test_loop_says_what_it_excluded():
    from sim.loop import ClosedLoop

    loop = ClosedLoop(parse_scenario(_scenario(airports=["KCDW", "KTEB"])))
    assert {s.airport for s in loop.sites} == {"KTEB"}
    first = next(e for e in loop.log.events if e.kind == "sites_excluded")
    assert first.t_s == 0.0
    assert "every runway end of KCDW" in first.text and "sites.include_short = true" in first.text
