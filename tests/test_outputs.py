"""Output files: checked before anything flies, written as .partial files renamed into
place, kept on Ctrl-C (exit 130), read back when a run was killed, and a sweep that
keeps every finished run and resumes. JSBSim really flies; rerun really writes."""
from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rerun.chunk import RrdReader
from rerun.error_utils import RerunWarning

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from scenarios import hudson_sweep, lga_hypothetical  # noqa: E402
from sim import outputs as outputs_mod  # noqa: E402
from sim.cli import main as sim_main  # noqa: E402
from sim.loop import ClosedLoop  # noqa: E402
from sim.rrd_read import events, is_partial, rrd_status, scalar_series, summarize_rrd  # noqa: E402

C172 = ROOT / "scenarios" / "c172_engine_out.toml"
HUDSON = ROOT / "scenarios" / "hudson_1549.py"
SWEEP = ROOT / "scenarios" / "hudson_sweep.py"
INTERRUPTED_LINE = re.compile(r"interrupted at t = (\d+\.\d) s; partial recording (\S+) kept")


def _long_c172(tmp_path: Path) -> Path:
    """The c172 engine-out from 9,000 ft: about 670 s simulated, 2 s of wall time, long
    enough to stop it part way."""
    text = C172.read_text().replace('name = "c172_engine_out"', 'name = "c172_long"')
    text = text.replace("alt_ft = 3000", "alt_ft = 9000") + "\n[run]\nmax_time_s = 3000\n"
    path = tmp_path / "c172_long.toml"
    path.write_text(text)
    return path


def _files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir()) if folder.exists() else []


# ---------------------------------------------------------------- checked first

@pytest.mark.parametrize("change", [
    ('airports = ["KCDW"]', 'airports = ["KCDW"]\nrunways = ["KCDW 99"]'),
    ('airports = ["KCDW"]', 'airports = ["ZZZZ"]'),
    ('airports = ["KCDW"]', 'airports = ["KCDW"]\nfile = "no_such_sites.csv"'),
])
def test_rejected_scenario_leaves_no_file(tmp_path, capsys, change):
    bad = tmp_path / "bad.toml"
    bad.write_text(C172.read_text().replace(*change))
    out = tmp_path / "out"
    assert sim_main(["run", str(bad), "--out-dir", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("python -m sim: error: ") and "\n" not in err
    assert not out.exists()  # not even the folder
    assert sim_main(["run", str(bad), "--out-dir", str(tmp_path), "--quiet"]) == 2
    assert _files(tmp_path) == ["bad.toml"]


def test_bad_output_paths_fail_before_flying(tmp_path, capsys, monkeypatch):
    def no_flight(*a, **k):
        raise AssertionError("flew before checking the output paths")

    monkeypatch.setattr(lga_hypothetical, "scenario_for", no_flight)
    monkeypatch.setattr(outputs_mod, "fly", no_flight)
    monkeypatch.setattr(hudson_sweep, "run_one", no_flight)
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    cases = [
        (lga_hypothetical.main, ["--alt-ft", "6000", "--runway", "13", "--rrd", "/nonexistent/d/x.rrd"],
         "--rrd /nonexistent/d/x.rrd: folder /nonexistent/d does not exist"),
        (lga_hypothetical.main, ["--alt-ft", "6000", "--runway", "13", "--summary", "/nonexistent/s.json"],
         "--summary /nonexistent/s.json: folder /nonexistent does not exist"),
        (lga_hypothetical.main, ["--alt-ft", "6000", "--runway", "13", "--summary", str(tmp_path)],
         f"--summary {tmp_path} is a folder"),
        (lga_hypothetical.main, ["--alt-ft", "6000", "--runway", "13", "--summary", str(tmp_path / "x"),
                                 "--rrd", str(tmp_path / "x")], "is also the --rrd"),
        (lga_hypothetical.main, ["--alt-ft", "6000", "--runway", "13", "--rrd", str(a_file)],
         f"--rrd {a_file} exists; pass --force"),
        (hudson_sweep.main, ["--start-s", "0", "--refine", "on", "--out", str(tmp_path)],
         f"--out {tmp_path} is a folder"),
        (hudson_sweep.main, ["--start-s", "0", "--refine", "on", "--out", "/nonexistent/sweep.json"],
         "folder /nonexistent does not exist"),
        (hudson_sweep.main, ["--start-s", "0", "--refine", "on", "--out", str(a_file)],
         f"--out {a_file} exists but its runs file"),
        (sim_main, ["run", str(C172), "--out-dir", str(a_file), "--quiet"], f"--out-dir {a_file} is a file"),
        (sim_main, ["run", str(C172), "--out-dir", str(a_file / "sub"), "--quiet"], "cannot be created"),
    ]
    for main, argv, message in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip()
        assert message in err and "\n" not in err, (argv, err)
    assert a_file.read_text() == "x" and _files(tmp_path) == ["a_file"]


# ---------------------------------------------------------------- atomic writes

def test_force_keeps_the_old_pair_until_the_new_one_is_complete(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert sim_main(["run", str(C172), "--out-dir", str(out), "--quiet"]) == 0
    rrd, js = out / "c172_engine_out.rrd", out / "c172_engine_out.json"
    old_rrd, old_js = rrd.read_bytes(), js.read_text()
    old = json.loads(old_js)
    assert old["recording"] == str(rrd) and old["recording_id"] == summarize_rrd(rrd)["recording_id"]

    # without --force nothing is touched
    assert sim_main(["run", str(C172), "--out-dir", str(out), "--quiet"]) == 2
    assert "--force" in capsys.readouterr().err and rrd.read_bytes() == old_rrd

    # --force, and the flight fails half way: the old pair stays, no .partial is left
    real_cycle = ClosedLoop.cycle
    seen = {}

    def failing_cycle(self):
        real_cycle(self)
        if self.flight.session.t_s > 60:
            seen["partial"] = (out / "c172_engine_out.rrd.partial").exists()
            seen["old_in_place"] = rrd.read_bytes() == old_rrd and js.read_text() == old_js
            raise RuntimeError("injected failure at t = 60 s")

    monkeypatch.setattr(ClosedLoop, "cycle", failing_cycle)
    with pytest.raises(RuntimeError, match="injected"):
        sim_main(["run", str(C172), "--out-dir", str(out), "--quiet", "--force"])
    assert seen == {"partial": True, "old_in_place": True}
    assert rrd.read_bytes() == old_rrd and js.read_text() == old_js
    assert _files(out) == ["c172_engine_out.json", "c172_engine_out.rrd"]

    # --force, flown to the end: both replaced, and they belong together
    monkeypatch.setattr(ClosedLoop, "cycle", real_cycle)
    assert sim_main(["run", str(C172), "--out-dir", str(out), "--quiet", "--force"]) == 0
    new = json.loads(js.read_text())
    assert new["recording_id"] != old["recording_id"]
    assert summarize_rrd(rrd)["recording_id"] == new["recording_id"] and not is_partial(rrd)
    assert _files(out) == ["c172_engine_out.json", "c172_engine_out.rrd"]


# ---------------------------------------------------------------- Ctrl-C

def _sigint_after_progress(cmd: list[str], *, cwd: Path) -> tuple[int, str, str]:
    """Start ``cmd``, send SIGINT once its first progress line ('t = ... s') is out."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = []
    for ln in proc.stderr:
        lines.append(ln)
        if ln.startswith("t = "):
            proc.send_signal(signal.SIGINT)
            break
    out, err = proc.communicate(timeout=60)
    return proc.returncode, out, "".join(lines) + err


def _check_interrupted_pair(err: str, folder: Path, name: str, shown: str) -> float:
    """The one-line message (naming the recording as ``shown``) and the kept pair."""
    assert "Traceback" not in err, err
    last = err.strip().splitlines()[-1]
    m = INTERRUPTED_LINE.search(last)
    assert m, err
    t_s = float(m.group(1))
    assert m.group(2) == shown and 30.0 <= t_s
    rrd = folder / f"{name}.rrd"
    summary = json.loads((folder / f"{name}.json").read_text())
    assert summary["outcome"] == "interrupted" and summary["sim_time_s"] == pytest.approx(t_s, abs=0.0501)  # the message gives t to 0.1 s
    assert summary["within_tolerance"] is False
    # the recorder was closed: a finished file, complete up to the interrupt
    assert not is_partial(rrd)
    s = summarize_rrd(rrd)
    assert s["partial"] is False and s["recording_id"] == summary["recording_id"]
    assert s["events"][-1]["kind"] == "interrupted" and s["events"][-1]["t_s"] == pytest.approx(t_s, abs=0.0501)
    t, alt = scalar_series(rrd, "plots/altitude_ft")
    assert len(t) > 10 and t[-1] <= t_s + 1e-6 and t[-1] > t_s - 5.0
    assert not list(folder.glob("*.partial"))
    return t_s


def test_ctrl_c_in_sim_run_keeps_the_recording(tmp_path):
    scenario = _long_c172(tmp_path)
    code, out, err = _sigint_after_progress([sys.executable, "-m", "sim", "run", str(scenario), "--out-dir", "out"],
                                            cwd=tmp_path)
    assert code == 130, err
    t_s = _check_interrupted_pair(err, tmp_path / "out", "c172_long", "out/c172_long.rrd")
    assert t_s < 600  # well before the touchdown at about 660 s
    assert out == ""  # no summary screen for an unfinished run


def test_ctrl_c_in_hudson_1549(tmp_path):
    code, _, err = _sigint_after_progress([sys.executable, str(HUDSON), "--out-dir", str(tmp_path)], cwd=tmp_path)
    assert code == 130, err
    _check_interrupted_pair(err, tmp_path, "hudson_1549", str(tmp_path / "hudson_1549.rrd"))


# ---------------------------------------------------------------- killed runs

def test_sigkill_leaves_a_readable_partial_recording(tmp_path):
    scenario = _long_c172(tmp_path)
    out = tmp_path / "out"
    part = out / "c172_long.rrd.partial"
    proc = subprocess.Popen([sys.executable, "-m", "sim", "run", str(scenario), "--out-dir", str(out), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    seen_live = 0
    try:
        deadline = time.monotonic() + 60
        while proc.poll() is None and time.monotonic() < deadline:
            # read the file being written, as partial, until samples and events are in it
            if part.exists() and part.stat().st_size > 0 and is_partial(part):
                t, _ = scalar_series(part, "plots/altitude_ft")
                if len(t) and events(part):
                    seen_live = len(t)
                    proc.kill()
                    break
            time.sleep(0.01)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    assert _files(out) == ["c172_long.rrd.partial"]  # nothing renamed into place
    with pytest.warns(RerunWarning, match="no footer"):
        reader = RrdReader(part)
    with pytest.raises(RuntimeError, match="no footer"):
        reader.store()  # what rerun's own store refuses, sim.rrd_read reads
    assert is_partial(part) and rrd_status(part)["stores"] >= 1
    s = summarize_rrd(part)
    assert s["partial"] is True and s["recording_id"]
    assert [e["kind"] for e in s["events"][:2]] == ["wind", "replan"]  # the first plan in the wind at t = 0
    t, alt = scalar_series(part, "plots/altitude_ft")
    assert len(t) >= seen_live and alt[0] == pytest.approx(9000, abs=60) and t[-1] < 600
    assert s["scalars"]["plots/altitude_ft"] == len(t) and s["replans"] > 0


def test_truncated_copies_read_as_partial(tmp_path):
    assert sim_main(["run", str(C172), "--out-dir", str(tmp_path), "--quiet"]) == 0
    full = tmp_path / "c172_engine_out.rrd"
    data = full.read_bytes()
    whole = summarize_rrd(full)
    assert whole["partial"] is False and not is_partial(full)
    n_events = len(whole["events"])
    for cut in (0, 3, 12, 20, 150, len(data) // 3, len(data) // 2, len(data) - 40, len(data) - 1):
        cp = tmp_path / f"cut_{cut}.rrd"
        cp.write_bytes(data[:cut])
        assert is_partial(cp), cut
        s = summarize_rrd(cp)
        assert s["partial"] is True, cut
        assert len(s["events"]) <= n_events
        assert len(events(cp)) == len(s["events"])
        t, _ = scalar_series(cp, "plots/altitude_ft")
        assert len(t) <= whole["scalars"]["plots/altitude_ft"]
    # the footer alone lost: everything is still there
    s = summarize_rrd(tmp_path / f"cut_{len(data) - 1}.rrd")
    assert len(s["events"]) == n_events and s["scalars"] == whole["scalars"]
    (tmp_path / "not.rrd").write_bytes(b"PK\x03\x04 a zip file")
    with pytest.raises(ValueError, match="not an .rrd file"):
        summarize_rrd(tmp_path / "not.rrd")


# ---------------------------------------------------------------- sweep

def _sweep(capsys, *argv: str) -> tuple[int, str, str]:
    code = hudson_sweep.main(["--refine", "on", *argv])
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def _records(path: Path) -> list[dict]:
    return [json.loads(ln) for ln in path.read_text().splitlines()]


def _comparable(r: dict) -> str:
    return json.dumps({k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True)


def _verdicts(stdout: str) -> list[str]:
    return [ln for ln in stdout.splitlines() if ln.startswith("latest start")]


@pytest.fixture(scope="module")
def full_sweep(tmp_path_factory):
    """Three starts flown without interruption: the reference records."""
    folder = tmp_path_factory.mktemp("sweep_full")
    out = folder / "sweep.json"
    code = hudson_sweep.main(["--refine", "on", "--start-s", "0,4,8", "--out", str(out)])
    assert code == 0
    return out


def test_sweep_writes_runs_as_they_finish(full_sweep):
    runs = _records(full_sweep.with_suffix(".jsonl"))
    assert [r["start_s"] for r in runs] == [0.0, 4.0, 8.0]
    assert all(r["seed"] == 1549 and r["refine"] is True and r["residual_throttle"] is None for r in runs)
    doc = json.loads(full_sweep.read_text())
    assert doc["complete"] is True and doc["pending"] == [] and doc["runs_file"] == str(full_sweep.with_suffix(".jsonl"))
    assert [_comparable(r) for r in doc["runs"]] == [_comparable(r) for r in runs]
    assert doc["verdicts"] == [{"refine": True, "residual_throttle": None,
                                "latest_lga_start_s": hudson_sweep.latest_lga(runs, True, None)}]


def test_sweep_resumes_after_a_cut_off_write(tmp_path, capsys, full_sweep):
    ref = _records(full_sweep.with_suffix(".jsonl"))
    out = tmp_path / "sweep.json"
    lines = full_sweep.with_suffix(".jsonl").read_text().splitlines(keepends=True)
    # a sweep killed while writing its second run: one complete line, half of the next
    (tmp_path / "sweep.jsonl").write_text(lines[0] + lines[1][: len(lines[1]) // 2])
    code, stdout, err = _sweep(capsys, "--start-s", "0,4,8", "--out", str(out))
    assert code == 0, err
    assert "dropped an incomplete last line" in err
    flown = stdout.splitlines()
    assert flown[0].startswith("[ 1/3]") and flown[0].endswith("resumed")
    assert not flown[1].endswith("resumed") and not flown[2].endswith("resumed")
    assert "(1 resumed from" in stdout
    got = _records(tmp_path / "sweep.jsonl")
    assert [_comparable(r) for r in got] == [_comparable(r) for r in ref]  # each run once, as uninterrupted
    doc = json.loads(out.read_text())
    assert doc["complete"] is True and [_comparable(r) for r in doc["runs"]] == [_comparable(r) for r in ref]
    # run again: everything resumed, nothing appended
    code, stdout, _ = _sweep(capsys, "--start-s", "0,4,8", "--out", str(out))
    assert code == 0 and "(3 resumed from" in stdout and len(_records(tmp_path / "sweep.jsonl")) == 3
    # a wider sweep flies only the new start
    code, stdout, _ = _sweep(capsys, "--start-s", "4,12", "--out", str(out))
    assert code == 0 and "(1 resumed from" in stdout
    assert [r["start_s"] for r in _records(tmp_path / "sweep.jsonl")] == [0.0, 4.0, 8.0, 12.0]
    assert [r["start_s"] for r in json.loads(out.read_text())["runs"]] == [4.0, 12.0]
    # --force starts over
    code, stdout, _ = _sweep(capsys, "--start-s", "0", "--out", str(out), "--force")
    assert code == 0 and "resumed" not in stdout
    assert [r["start_s"] for r in _records(tmp_path / "sweep.jsonl")] == [0.0]
    assert _files(tmp_path) == ["sweep.json", "sweep.jsonl"]


def test_ctrl_c_in_a_sweep_keeps_finished_runs_and_resumes(tmp_path, capsys, full_sweep):
    out = tmp_path / "sweep.json"
    proc = subprocess.Popen([sys.executable, str(SWEEP), "--refine", "on", "--start-s", "0,4,8,12,16",
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = proc.stdout.readline()
    proc.send_signal(signal.SIGINT)
    rest, err = proc.communicate(timeout=60)
    assert first.startswith("[ 1/5]"), (first, err)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    msg = err.strip().splitlines()[-1]
    assert msg.startswith("hudson_sweep: interrupted") and "run again with the same --out to resume" in msg
    kept = _records(tmp_path / "sweep.jsonl")
    n = len(kept)
    assert 1 <= n < 5 and f"{n} finished runs kept" in msg
    doc = json.loads(out.read_text())
    assert doc["complete"] is False and len(doc["runs"]) == n and len(doc["pending"]) == 5 - n
    code, stdout, err = _sweep(capsys, "--start-s", "0,4,8,12,16", "--out", str(out))
    assert code == 0, err
    assert f"({n} resumed from" in stdout
    got = _records(tmp_path / "sweep.jsonl")
    assert [r["start_s"] for r in got] == [0.0, 4.0, 8.0, 12.0, 16.0]
    ref = _records(full_sweep.with_suffix(".jsonl"))
    assert [_comparable(r) for r in got[:3]] == [_comparable(r) for r in ref]
    assert json.loads(out.read_text())["complete"] is True


# ---------------------------------------------------------------- in-process interrupts

def _interrupt_at(monkeypatch, t_s: float) -> None:
    """Ctrl-C (a KeyboardInterrupt, as SIGINT raises it) once the flight passes ``t_s``."""
    real_cycle = ClosedLoop.cycle

    def cycle(self):
        real_cycle(self)
        if self.flight.session.t_s > t_s:
            raise KeyboardInterrupt

    monkeypatch.setattr(ClosedLoop, "cycle", cycle)


def test_ctrl_c_in_lga_hypothetical_keeps_the_pair(tmp_path, capsys, monkeypatch):
    rrd, js = tmp_path / "lga.rrd", tmp_path / "lga.json"
    _interrupt_at(monkeypatch, 40.0)
    code = lga_hypothetical.main(["--alt-ft", "4000", "--runway", "31", "--rrd", str(rrd), "--summary", str(js)])
    err = capsys.readouterr().err.strip()
    assert code == 130 and "\n" not in err
    m = INTERRUPTED_LINE.search(err)
    assert m and m.group(2) == str(rrd) and err.startswith("lga_hypothetical: interrupted at t = ")
    summary = json.loads(js.read_text())
    assert summary["outcome"] == "interrupted" and summary["recording"] == str(rrd)
    assert summary["recording_id"] == summarize_rrd(rrd)["recording_id"] and not is_partial(rrd)
    assert events(rrd)[-1]["kind"] == "interrupted"
    assert _files(tmp_path) == ["lga.json", "lga.rrd"]


def test_ctrl_c_before_the_first_step_keeps_the_previous_outputs(tmp_path, capsys, monkeypatch):
    assert sim_main(["run", str(C172), "--out-dir", str(tmp_path), "--quiet"]) == 0
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}

    def no_start(self, *a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(ClosedLoop, "__init__", no_start)
    assert sim_main(["run", str(C172), "--out-dir", str(tmp_path), "--quiet", "--force"]) == 130
    err = capsys.readouterr().err.strip()
    assert err == "python -m sim: interrupted before the flight started; no output written"
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
