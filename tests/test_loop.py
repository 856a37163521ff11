"""The closed DDDAS loop end to end: a c172p engine-out scenario lands on the
runway; summary schema; the recording read back; bad scenario files."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from sim.cli import main
from sim.rrd_read import scalar_series, summarize_rrd
from sim.scenario import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parent.parent
C172 = ROOT / "scenarios" / "c172_engine_out.toml"
SUMMARY_KEYS = {"outcome", "airport", "runway", "touchdown", "within_tolerance", "g0_prior", "g0_truth",
                "g0_estimates", "replans", "plan_switches", "sim_time_s", "wall_time_s"}


@pytest.fixture(scope="module")
def c172_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("c172")
    assert main(["run", str(C172), "--out-dir", str(out), "--quiet"]) == 0
    summary = json.loads((out / "c172_engine_out.json").read_text())
    return out, summary


def test_c172_lands_within_tolerance(c172_run):
    _, s = c172_run
    assert s["outcome"] == "landed" and s["within_tolerance"] is True
    td = s["touchdown"]
    assert abs(td["cross_ft"]) <= 40 and 0 <= td["along_ft"] <= 3000 and td["sink_fps"] <= 8
    assert s["airport"] == "KCDW"


def test_summary_schema(c172_run):
    _, s = c172_run
    assert SUMMARY_KEYS <= set(s)
    assert s["outcome"] in {"landed", "crashed", "no_reachable_site", "stopped"}
    assert set(s["touchdown"]) >= {"along_ft", "cross_ft", "sink_fps", "airspeed_kt"}
    assert all(len(p) == 2 for p in s["g0_estimates"])
    assert s["replans"] >= s["sim_time_s"] * 0.3  # replanned every second while gliding
    assert s["g0_prior"] == 9.0 and 7.0 < s["g0_truth"] < 12.0
    assert s["wall_time_s"] > 0 and s["sim_time_s"] > 30


def test_recording_contents(c172_run):
    out, s = c172_run
    rrd = out / "c172_engine_out.rrd"
    summary = summarize_rrd(rrd)
    kinds = [e["kind"] for e in summary["events"]]
    assert kinds[:2] == ["wind", "replan"] and "touchdown" in kinds and "config" in kinds  # planned in the wind at t = 0
    assert summary["replans"] == s["replans"]
    assert any("runways/KCDW_04" in e for e in summary["entities"])
    t, alt = scalar_series(rrd, "plots/altitude_ft")
    assert len(t) > 100 and alt[0] == pytest.approx(3000, abs=60) and alt[-1] < 300
    t, spd = scalar_series(rrd, "plots/airspeed_kt")
    assert len(t) > 100 and 50 < spd[len(spd) // 2] < 80
    assert summary["blueprint"]["present"]


def test_outputs_not_overwritten(c172_run):
    out, _ = c172_run
    proc = subprocess.run([sys.executable, "-m", "sim", "run", str(C172), "--out-dir", str(out), "--quiet"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "--force" in proc.stderr


@pytest.mark.parametrize("change, field", [
    ('aircraft = "b747"', "aircraft"),
    ("[start]\nlat_deg = 95", "start.lat_deg"),
    ('[start]\nkcas = "fast"', "start.kcas"),
    ("[planning]\nbanks_deg = [0]", "planning.banks_deg"),
    ("[sensors]\ncolour = 1", "sensors.colour"),
    ("[engines]\nthrottle = 0.3", "engines.throttle"),
    ("[planning]\nmin_final_agl_ft = -5", "planning.min_final_agl_ft"),
    ('[planning]\nfinal_energy = "yes"', "planning.final_energy"),
])
def test_bad_scenario_names_the_field(tmp_path, change, field):
    text = C172.read_text()
    section = change.split("\n")[0]
    if section.startswith("["):
        key = change.split("\n")[1].split("=")[0].strip()
        lines = [ln for ln in text.splitlines() if not ln.startswith(key + " ")]
        text = "\n".join(lines).replace(section, change, 1) if section in text else text + "\n" + change + "\n"
    else:
        text = "\n".join(change if ln.startswith(change.split("=")[0]) else ln for ln in text.splitlines())
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(ScenarioError, match=field.replace(".", r"\.")):
        load_scenario(bad)
    proc = subprocess.run([sys.executable, "-m", "sim", "run", str(bad), "--out-dir", str(tmp_path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and field in proc.stderr and "Traceback" not in proc.stderr


def test_not_toml_and_missing(tmp_path):
    bad = tmp_path / "x.toml"
    bad.write_text("name = \n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(bad)
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_scenario(tmp_path / "missing.toml")


def test_calm_wind_estimated_and_recorded(c172_run):
    out, s = c172_run
    assert s["wind_flown_from_deg"] is None and s["wind_flown_kt"] == 0.0
    w = s["wind_estimate"]
    assert w["speed_kt"] < 3.0 and w["updates"] > 30  # calm, within the estimate's noise
    t, spd = scalar_series(out / "c172_engine_out.rrd", "plots/wind_speed_kt")
    assert len(t) > 30 and max(spd[20:]) < 5.0
    t, frm = scalar_series(out / "c172_engine_out.rrd", "plots/wind_from_deg")
    assert len(t) == len(spd) and all(0.0 <= f < 360.0 for f in frm)
