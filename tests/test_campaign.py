"""Campaigns: the file and its errors, reproducible sampling, the Wilson interval, the summary,
the results file (refusals, --force), and real campaigns on Dask (2 workers; resumed after an
interruption on an existing cluster)."""
import json
import re
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from sim.campaign import (CampaignError, draw_samples, fdr_start, inputs_table, load_campaign,
                          parse_campaign, scenarios, wind_ned_fps)
from sim.campaign_run import (META_KEY, CampaignInterrupted, ResultsStore, RunOptions, error_row, read_results,
                              run_campaign)
from sim.campaign_stats import bin_labels, format_summary, parse_bins, summarize, wilson
from sim.cli import main
from sim.outputs import OutputError

ROOT = Path(__file__).resolve().parent.parent
BASE = {"base": "hudson_1549", "samples": 5, "seed": 7,
        "inputs": {"start_s": {"dist": "uniform", "low": 0, "high": 40}}}


def campaign(**changes):
    data = json.loads(json.dumps(BASE))
    inputs = changes.pop("inputs", None)
    if inputs is not None:
        data["inputs"] = inputs
    data.update(changes)
    return parse_campaign(data, "test.toml", ROOT / "scenarios")


# ---------------------------------------------------------------- the file

def test_example_file_parses():
    c = load_campaign(ROOT / "scenarios" / "campaign_1549_delay.toml")
    assert c.name == "campaign_1549_delay" and c.samples == 200 and c.seed == 2009
    assert c.input_names == ("refine", "sensor_seed", "start_s")
    assert len(scenarios(c, draw_samples(c))) == 200


def test_every_campaign_file_shipped_parses():
    files = [p for p in (ROOT / "scenarios").glob("*.toml") if re.search(r"^base = ", p.read_text(), re.M)]
    assert files
    for path in files:
        assert load_campaign(path).samples >= 1


def test_every_input_sets_the_scenario():
    c = campaign(samples=3, inputs={
        "start_s": {"dist": "choice", "values": [8]},
        "extra_drag_cd": {"dist": "choice", "values": [0.01]},
        "g0_prior": {"dist": "choice", "values": [15.5]},
        "residual_throttle": {"dist": "choice", "values": [0.3]},
        "sensor_seed": {"dist": "choice", "values": [42]},
        "sensor_noise": {"dist": "choice", "values": [False]},
        "airspeed_sd_kt": {"dist": "choice", "values": [2.5]},
        "alt_sd_ft": {"dist": "choice", "values": [6]},
        "refine": {"dist": "choice", "values": [False]},
        "wind_from_deg": {"dist": "choice", "values": [270]},
        "wind_speed_kt": {"dist": "choice", "values": [10]},
    })
    s = scenarios(c, draw_samples(c))[0]
    assert s.alt_ft == pytest.approx(3232) and s.kcas == pytest.approx(200.25)
    assert (s.extra_drag_cd, s.g0_prior, s.running_engine, s.residual_throttle) == (0.01, 15.5, 0, 0.3)
    assert (s.sensors.seed, s.sensors.noise, s.sensors.airspeed_sd_kt, s.sensors.alt_sd_ft) == (42, False, 2.5, 6.0)
    assert s.refine is False
    assert s.wind_ned_fps[0] == pytest.approx(0.0, abs=1e-9) and s.wind_ned_fps[1] == pytest.approx(16.878, abs=1e-3)


def test_a_scenario_file_base():
    c = campaign(base="steady_wind.toml", inputs={"g0_prior": {"dist": "uniform", "low": 15, "high": 19}})
    s = scenarios(c, draw_samples(c))
    assert [x.name for x in s] == ["steady_wind"] * 5 and all(15 <= x.g0_prior <= 19 for x in s)
    assert s[0].wind_ned_fps[:2] == (-16.27, 19.39)


@pytest.mark.parametrize("changes, message", [
    ({"samplez": 3}, "unknown key(s) samplez; allowed: name, description, base, samples, seed, inputs"),
    ({"samples": 0}, "samples: must be an integer in [1, 1000000], got 0"),
    ({"seed": -1}, "seed: must be an integer in [0, 9223372036854775807], got -1"),
    ({"base": "nowhere.toml"}, 'base: must be "hudson_1549" or a scenario TOML file;'),
    ({"inputs": {}}, "inputs: must be a table of at least one input"),
    ({"inputs": {"drag": {"dist": "uniform", "low": 0, "high": 1}}},
     "inputs.drag: unknown input; allowed: start_s, refine, extra_drag_cd, g0_prior, residual_throttle, "
     "sensor_seed, sensor_noise, airspeed_sd_kt, alt_sd_ft, wind_from_deg, wind_speed_kt"),
    ({"inputs": {"start_s": 4}}, "inputs.start_s: must be a table such as"),
    ({"inputs": {"start_s": {"dist": "beta"}}}, "inputs.start_s.dist: must be one of uniform, normal, choice"),
    ({"inputs": {"start_s": {"dist": "uniform", "low": 0}}}, 'inputs.start_s.high: required for dist = "uniform"'),
    ({"inputs": {"start_s": {"dist": "uniform", "low": 0, "high": 40, "sd": 1}}},
     'inputs.start_s.sd: unknown key for dist = "uniform"; allowed: dist, low, high'),
    ({"inputs": {"start_s": {"dist": "uniform", "low": 0, "high": 50}}},
     "inputs.start_s.high: must be a finite number in [0, 40] s, got 50"),
    ({"inputs": {"start_s": {"dist": "uniform", "low": 10, "high": 10}}}, "inputs.start_s.high: must be above low"),
    ({"inputs": {"start_s": {"dist": "normal", "mean": 20, "sd": 0}}}, "inputs.start_s.sd: must be a finite number in (0"),
    ({"inputs": {"start_s": {"dist": "normal", "mean": 30, "sd": 5, "clip": [0, 20]}}},
     "inputs.start_s.mean: must lie within clip [0, 20], got 30"),
    ({"inputs": {"start_s": {"dist": "choice", "values": []}}}, "inputs.start_s.values: must be a list of 1 to 1000"),
    ({"inputs": {"refine": {"dist": "uniform", "low": 0, "high": 1}}},
     "inputs.refine.dist: must be one of choice for refine (a boolean)"),
    ({"inputs": {"refine": {"dist": "choice", "values": [1]}}}, "inputs.refine.values[0]: must be true or false"),
    ({"inputs": {"sensor_seed": {"dist": "normal", "mean": 5, "sd": 1}}},
     "inputs.sensor_seed.dist: must be one of uniform, choice for sensor_seed (an integer)"),
    ({"inputs": {"wind_speed_kt": {"dist": "uniform", "low": 0, "high": 20}}},
     "inputs.wind_speed_kt: give inputs.wind_from_deg too"),
    ({"inputs": {"wind_from_deg": {"dist": "normal", "mean": 10, "sd": 5, "clip": [0, 20]},
                 "wind_speed_kt": {"dist": "choice", "values": [5]}}}, "inputs.wind_from_deg.clip: not for a direction"),
    ({"base": "steady_wind.toml"}, 'inputs.start_s: only with base = "hudson_1549"'),
    ({"inputs": {"g0_prior": {"dist": "uniform", "low": 5, "high": 8}}},
     "sample 0 (g0_prior = "),
    ({"base": "c172_engine_out.toml", "inputs": {"extra_drag_cd": {"dist": "uniform", "low": 0, "high": 0.01}}},
     "damage.extra_drag_cd: only A320G can take extra drag"),
])
def test_errors_name_the_field_and_what_is_allowed(changes, message):
    with pytest.raises(CampaignError) as err:
        campaign(**changes)
    assert str(err.value).startswith("test.toml: ") and message in str(err.value)


def test_bad_files(tmp_path):
    with pytest.raises(CampaignError, match="no such campaign file"):
        load_campaign(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("samples = [")
    with pytest.raises(CampaignError, match="not valid TOML"):
        load_campaign(bad)


def test_inputs_table_in_readme():
    readme = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- campaign-inputs:start -->\n(.*?)\n<!-- campaign-inputs:end -->", readme, re.S)
    assert m, "README.md lacks the campaign-inputs table markers"
    assert m.group(1) == inputs_table(), "README's campaign inputs differ: python -m sim.campaign prints them"


# ---------------------------------------------------------------- sampling

def test_same_seed_same_samples_and_each_input_on_its_own():
    inputs = {"start_s": {"dist": "uniform", "low": 0, "high": 40},
              "extra_drag_cd": {"dist": "normal", "mean": 0.01, "sd": 0.01, "clip": [0, 0.02]},
              "refine": {"dist": "choice", "values": [True, False]},
              "sensor_seed": {"dist": "uniform", "low": 0, "high": 9}}
    a, b = draw_samples(campaign(inputs=inputs)), draw_samples(campaign(inputs=inputs))
    for name in inputs:
        np.testing.assert_array_equal(a[name], b[name])
    other = draw_samples(campaign(inputs=inputs, seed=8))
    assert not np.array_equal(a["start_s"], other["start_s"])
    # a row depends on its index only: more samples keep the first ones, another input changes nothing
    longer = draw_samples(campaign(inputs=inputs, samples=50))
    for name in inputs:
        np.testing.assert_array_equal(longer[name][:5], a[name])
    alone = draw_samples(campaign(inputs={"start_s": inputs["start_s"]}))
    np.testing.assert_array_equal(alone["start_s"], a["start_s"])
    # the distributions' ranges hold
    assert ((0 <= longer["extra_drag_cd"]) & (longer["extra_drag_cd"] <= 0.02)).all()
    assert set(longer["sensor_seed"].tolist()) <= set(range(10)) and longer["sensor_seed"].dtype == np.int64
    assert longer["refine"].dtype == bool and longer["start_s"].dtype == np.float64


def test_wind_direction_wraps():
    c = campaign(samples=400, inputs={"wind_from_deg": {"dist": "normal", "mean": 355, "sd": 20},
                                      "wind_speed_kt": {"dist": "choice", "values": [10]}})
    d = draw_samples(c)["wind_from_deg"]
    assert ((0 <= d) & (d < 360)).all() and (d < 30).any() and (d > 330).any()
    north, east = wind_ned_fps(0.0, 10.0)  # from the north: air moving south
    assert north == pytest.approx(-16.878, abs=1e-3) and east == pytest.approx(0.0, abs=1e-9)


def test_recorder_states_interpolated():
    assert fdr_start(4.0)["alt_ft"] == 3152 and fdr_start(4.0)["kcas"] == 207.125
    mid = fdr_start(14.0)  # between 0.4 and 358.9 deg: the short way round
    assert mid["alt_ft"] == pytest.approx(3332) and mid["magnetic_heading_deg"] == pytest.approx(359.65)
    assert fdr_start(40.0)["alt_ft"] == 2420


# ---------------------------------------------------------------- statistics

@pytest.mark.parametrize("k, n, lo, hi", [  # Newcombe (1998), Stat. Med. 17:857, table I, method 3
    (81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0, 0.1611), (1, 29, 0.0061, 0.1718),
    (10, 10, 0.7225, 1.0), (7, 13, 0.2914, 0.7679),
])
def test_wilson_interval(k, n, lo, hi):
    got = wilson(k, n)
    assert got == pytest.approx((lo, hi), abs=5e-5)


def test_wilson_rejects_nonsense():
    for k, n in ((0, 0), (3, 2), (-1, 4)):
        with pytest.raises(ValueError):
            wilson(k, n)


def test_bins():
    labels, order = bin_labels([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0], 2)
    assert order[1:-1] == ["[0, 3.5)", "[3.5, 7]"] and labels.count("[0, 3.5)") == 4
    labels, _ = bin_labels([1.0, 15.0, 45.0], (0.0, 10.0, 40.0))
    assert labels == ["[0, 10)", "[10, 40]", "> 40"]
    assert bin_labels([True, False, True], 4)[0] == ["True", "False", "True"]
    assert parse_bins("3") == 3 and parse_bins("0,10,40") == (0.0, 10.0, 40.0)
    for bad in ("0", "a", "10,5"):
        with pytest.raises(ValueError, match="--bins"):
            parse_bins(bad)


def _rows():
    rows = []
    for i, (ok, site) in enumerate([(True, "04"), (True, "04"), (False, "22"), (False, "04")]):
        rows.append({"sample": i, "start_s": float(i * 10), "outcome": "landed" if ok else "crashed",
                     "within_tolerance": ok, "airport": "KLGA", "runway": site})
    rows.append(error_row(4, {"start_s": 5.0}, "RuntimeError: boom", 0.1))
    return rows


def test_summary_counts_errors_apart():
    s = summarize(_rows(), ["start_s"], name="t", samples=5, bins=2)
    assert (s.flights, s.errors) == (5, 1) and (s.overall.k, s.overall.n) == (2, 4)
    assert [(r.label, r.k, r.n) for r in s.per_site] == [("KLGA 04", 2, 3), ("KLGA 22", 0, 1)]
    assert [(r.label, r.k, r.n) for r in dict(s.per_input)["start_s"]] == [("[0, 15)", 2, 2), ("[15, 30]", 0, 2)]
    text = format_summary(s)
    assert "1 raised (left out below)" in text and "KLGA 04" in text and "[" in text
    json.dumps(s.to_json())


# ---------------------------------------------------------------- the results file

def _store_with_rows(path, c, n=2):
    store = ResultsStore(path, c, force=False)
    for i in range(n):
        store.add(error_row(i, {"start_s": 1.0}, "x", 0.0))
    store.flush(final=True)
    return store


def test_results_file_refusals(tmp_path):
    out = tmp_path / "r.parquet"
    c = campaign()
    _store_with_rows(out, c)
    table, meta = read_results(out)
    assert table.num_rows == 2 and meta["hash"] == c.definition_hash() and meta["inputs"] == ["start_s"]
    assert ResultsStore(out, campaign(samples=9), force=False).done == {0, 1}  # raising samples extends
    with pytest.raises(OutputError, match=r"different campaign \(seed: 7 -> 8\); pass --force"):
        ResultsStore(out, campaign(seed=8), force=False)
    with pytest.raises(OutputError, match="inputs.start_s.high: 40.0 -> 30.0"):
        ResultsStore(out, campaign(inputs={"start_s": {"dist": "uniform", "low": 0, "high": 30}}), force=False)
    with pytest.raises(OutputError, match="holds sample 1 but the campaign has samples = 1"):
        ResultsStore(out, campaign(samples=1), force=False)
    other = tmp_path / "other.parquet"
    pq.write_table(table.replace_schema_metadata({}), other)
    with pytest.raises(OutputError, match="not a campaign's results"):
        ResultsStore(other, c, force=False)
    # --force: the old file stays until the new results are final
    store = ResultsStore(out, campaign(seed=8), force=True)
    assert store.done == set()
    store.add(error_row(0, {"start_s": 2.0}, "y", 0.0))
    store.flush()
    assert read_results(out)[1]["hash"] == c.definition_hash()
    store.flush(final=True)
    assert read_results(out)[1]["hash"] == campaign(seed=8).definition_hash() and not (tmp_path / "r.parquet.partial").exists()


def test_cli_errors_are_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "hudson_1549"\nsamples = 2\nseed = 1\n[inputs]\nstart_s = { dist = "uniform", low = 0 }\n')
    assert main(["campaign", str(bad), "--out", str(tmp_path / "x.parquet")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and 'inputs.start_s.high: required for dist = "uniform"' in err
    assert not (tmp_path / "x.parquet").exists()
    assert main(["campaign", str(ROOT / "scenarios" / "campaign_1549_delay.toml"), "--out",
                 str(tmp_path / "none" / "x.parquet")]) == 2
    assert "folder" in capsys.readouterr().err
    assert main(["campaign-summary", str(tmp_path / "none.parquet")]) == 2
    assert "no such results file" in capsys.readouterr().err


# ---------------------------------------------------------------- real campaigns on Dask

SMALL = """\
base = "hudson_1549"
samples = 3
seed = 11
[inputs]
start_s = { dist = "uniform", low = 36, high = 40 }
refine = { dist = "choice", values = [true, false] }
sensor_seed = { dist = "uniform", low = 0, high = 1000 }
"""
#: What a flight's result is, apart from timing.
OUTCOME_COLUMNS = ("sample", "start_s", "refine", "sensor_seed", "outcome", "within_tolerance", "airport", "runway",
                   "touchdown_along_ft", "g0_final", "n_estimates", "replans", "sim_time_s")


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    folder = tmp_path_factory.mktemp("campaign")
    path = folder / "small.toml"
    path.write_text(SMALL)
    return path


@pytest.fixture(scope="module")
def two_workers(small):
    """The small campaign flown by the command line on an embedded LocalCluster of 2 workers."""
    out = small.with_name("two.parquet")
    assert main(["campaign", str(small), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    return out


def _table(path):
    t = pq.read_table(path)
    return [{k: r[k] for k in OUTCOME_COLUMNS} for r in t.to_pylist()]


@pytest.mark.slow
def test_campaign_on_two_workers(small, two_workers, capsys):
    table, meta = read_results(two_workers)
    c = load_campaign(small)
    assert meta["hash"] == c.definition_hash() and meta["samples"] == 3
    rows = table.to_pylist()
    assert [r["sample"] for r in rows] == [0, 1, 2]
    drawn = draw_samples(c)
    for r in rows:  # the inputs flown are the rows drawn up front
        assert r["start_s"] == drawn["start_s"][r["sample"]] and r["refine"] == drawn["refine"][r["sample"]]
        assert r["error"] is None and r["outcome"] in ("landed", "crashed", "overran", "off_runway", "no_reachable_site")
        assert r["airport"] in ("KLGA", "KTEB") and r["wall_time_s"] > 0 and r["sim_time_s"] > 0
        assert r["g0_prior"] == 17.25 and r["replans"] > 0
    assert not two_workers.with_name("two.parquet.partial").exists()
    # a rerun flies nothing; the summary reads the file
    assert main(["campaign", str(small), "--out", str(two_workers), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "all 3 samples are in" in err
    assert main(["campaign-summary", str(two_workers), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["flights"] == 3 and summary["overall"]["flights"] == 3


@pytest.mark.slow
def test_resume_after_interrupt_on_an_existing_cluster(small, two_workers):
    from dask.distributed import LocalCluster

    out = small.with_name("resumed.parquet")
    c = load_campaign(small)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        opts = RunOptions(out=out, scheduler=cluster.scheduler_address, progress=None)

        def stop(_row):
            raise KeyboardInterrupt

        with pytest.raises(CampaignInterrupted) as err:
            run_campaign(c, opts, on_row=stop)
        assert err.value.result.held == 1 and err.value.result.interrupted
        first = pq.read_table(out).to_pylist()
        assert len(first) == 1
        result = run_campaign(c, opts)
    assert (result.resumed, result.flown, result.held) == (1, 2, 3)
    rows = pq.read_table(out).to_pylist()
    assert sorted(r["sample"] for r in rows) == [0, 1, 2]
    again = next(r for r in rows if r["sample"] == first[0]["sample"])
    assert again["wall_time_s"] == first[0]["wall_time_s"]  # kept, not flown twice
    # one worker, interrupted and resumed: the same table as two workers uninterrupted
    assert _table(out) == _table(two_workers)
    assert pq.read_table(out).schema.metadata[META_KEY] == pq.read_table(two_workers).schema.metadata[META_KEY]


def test_a_flight_that_raises_is_a_row_with_its_error():
    from sim.campaign_run import fly_sample

    row = fly_sample(3, None, {"start_s": 1.0})  # no scenario: run_scenario raises
    assert row["sample"] == 3 and row["outcome"] == "error" and row["within_tolerance"] is False
    assert row["error"].startswith("AttributeError: ") and row["start_s"] == 1.0 and row["wall_time_s"] >= 0


def test_with_samples_keeps_the_definition():
    from sim.campaign import with_samples

    c = campaign()
    more = with_samples(c, 9)
    assert more.samples == 9 and more.definition_hash() == c.definition_hash()
    np.testing.assert_array_equal(draw_samples(more)["start_s"][:5], draw_samples(c)["start_s"])
    with pytest.raises(CampaignError, match=r"samples: must be an integer in \[1, 1000000\], got 0"):
        with_samples(c, 0)


def test_a_changed_base_file_is_a_different_campaign(tmp_path):
    base = tmp_path / "base.toml"
    base.write_text((ROOT / "scenarios" / "steady_wind.toml").read_text())
    data = {"base": "base.toml", "samples": 2, "seed": 1, "inputs": {"g0_prior": {"dist": "choice", "values": [16]}}}
    c = parse_campaign(data, "c.toml", tmp_path)
    out = tmp_path / "r.parquet"
    store = ResultsStore(out, c, force=False)
    store.add(error_row(0, {"g0_prior": 16.0}, "x", 0.0))
    store.flush(final=True)
    table, _ = read_results(out)  # g0_prior is an input and a result: one column, the input's value
    assert table.column_names.count("g0_prior") == 1 and table.column("g0_prior").to_pylist() == [16.0]
    base.write_text(base.read_text().replace("seed = 31", "seed = 32"))
    with pytest.raises(OutputError, match="base_sha256"):
        ResultsStore(out, parse_campaign(data, "c.toml", tmp_path), force=False)


@pytest.mark.slow
def test_ctrl_c_keeps_the_flights_finished(tmp_path):
    import signal
    import subprocess
    import sys

    out = tmp_path / "c.parquet"
    text = SMALL.replace("samples = 3", "samples = 30")
    campaign_file = tmp_path / "c.toml"
    campaign_file.write_text(text)
    proc = subprocess.Popen([sys.executable, "-m", "sim", "campaign", str(campaign_file), "--out", str(out),
                             "--workers", "1"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    for ln in proc.stderr:
        lines.append(ln)
        if re.search(r": [1-9]\d*/30 flights", ln):
            proc.send_signal(signal.SIGINT)
            break
    _, err = proc.communicate(timeout=120)
    err = "".join(lines) + err
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    m = re.search(r"interrupted: (\d+) of 30 flights kept in .*c\.parquet \((\d+) flown this run\); run the same "
                  r"command again to resume", err.strip().splitlines()[-1])
    assert m, err
    rows = pq.read_table(out).to_pylist()
    assert len(rows) == int(m.group(1)) >= 1 and len({r["sample"] for r in rows}) == len(rows)
    assert not out.with_name("c.parquet.partial").exists()


@pytest.mark.slow
def test_the_bench_reads_the_workers_cpu_per_flight(small, tmp_path):
    """sim.campaign_bench flies on the embedded cluster it starts (as --scheduler joins one)
    and reads each worker's CPU time: a flight's CPU is positive and at most its wall time
    (one thread per worker), this process's a small share of it."""
    from sim.campaign_bench import flights_per_minute

    c = load_campaign(small)
    rate, flight_s, busy, cpu_s, own_s = flights_per_minute(c, 1, tmp_path)
    assert rate > 0 and 0.5 < busy <= 1.01
    assert 0.0 < cpu_s <= 1.05 * flight_s
    assert 0.0 <= own_s < 0.5 * cpu_s
    assert len(read_results(tmp_path / "bench_1.parquet")[0]) == c.samples
