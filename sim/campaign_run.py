"""Flying a campaign on Dask distributed, the results streamed to a Parquet file.

* **Workers.** An embedded ``LocalCluster`` by default (process workers, one
  thread each, one per core or ``workers``), or an existing cluster at
  ``scheduler`` (``tcp://HOST:8786``; its workers need this project installed).
  Each task flies one sample's scenario with :func:`sim.loop.run_scenario` (no
  recording; JSBSim instances live in the worker process) and returns one flat
  row (:func:`result_row`); a flight that raises is a row with its ``error``.
* **Results.** One Parquet file, one row per flight (:data:`RESULT_COLUMNS`
  after the sample index and the sampled inputs). It is rewritten as
  ``FILE.partial`` and renamed into place every ``flush_s`` seconds while
  results arrive (or every :data:`FLUSH_COST_FACTOR` times the last rewrite's
  duration, if longer: the whole file is rewritten, 16 ms at 2,000 rows, 0.25 s
  at 100,000), and at the end or on Ctrl-C, so a killed campaign loses at
  most the last ``flush_s`` seconds of flights (a large file's last few). The file's metadata holds the
  campaign's definition and its hash (:func:`campaign_meta`).
* **Resume.** Rerun with the same file: the samples it holds are not flown
  again. A file written by a different campaign definition (base, seed or
  distributions) is refused; ``samples`` may be raised (earlier rows do not
  change). ``force`` starts over: the old file stays until the new one has
  results at the end (or on Ctrl-C).
"""
from __future__ import annotations

import json
import logging
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import pyarrow as pa
import pyarrow.parquet as pq

from sim.campaign import INPUTS, Campaign, draw_samples, sample_row, scenarios
from sim.outputs import DeferSigint, OutputError, check_out_dir, check_output, partial_path

#: The Parquet metadata key of the campaign's definition (JSON).
META_KEY = b"glide.campaign"
INTERRUPTED = "interrupted"
#: The results file is rewritten at most once per this many times the last rewrite took (the
#: rewrites then cost the scheduling process at most 2 % of its time, however large the file).
FLUSH_COST_FACTOR = 50.0
ERROR = "error"

_KIND_TYPES = {"number": pa.float64(), "integer": pa.int64(), "bool": pa.bool_(), "text": pa.string()}
#: Every column after ``sample`` and the sampled inputs, in order.
RESULT_COLUMNS: tuple[tuple[str, pa.DataType], ...] = (
    ("outcome", pa.string()),  # sim.outcomes, or "error" when the flight raised
    ("within_tolerance", pa.bool_()),
    ("reason", pa.string()),
    ("airport", pa.string()),
    ("runway", pa.string()),
    ("bank_deg", pa.float64()),
    ("touchdown_along_ft", pa.float64()),
    ("touchdown_cross_ft", pa.float64()),
    ("touchdown_sink_fps", pa.float64()),
    ("touchdown_airspeed_kt", pa.float64()),
    ("on_runway", pa.bool_()),
    ("left_runway", pa.bool_()),
    ("g0_prior", pa.float64()),
    ("g0_final", pa.float64()),
    ("n_estimates", pa.int64()),
    ("first_estimate_s", pa.float64()),
    ("first_no_reachable_s", pa.float64()),
    ("replans", pa.int64()),
    ("plan_switches", pa.int64()),
    ("sim_time_s", pa.float64()),
    ("wall_time_s", pa.float64()),
    ("error", pa.string()),
)


# ---------------------------------------------------------------- one flight (on a worker)

def result_row(index: int, inputs: dict[str, Any], summary) -> dict[str, Any]:
    """One flight's flat row from its RunSummary."""
    td = summary.touchdown
    est = summary.g0_estimates
    row = {"sample": index, "outcome": summary.outcome, "within_tolerance": summary.within_tolerance,
            "reason": summary.reason, "airport": summary.airport, "runway": summary.runway,
            "bank_deg": summary.bank_deg,
            "touchdown_along_ft": None if td is None else td.along_ft,
            "touchdown_cross_ft": None if td is None else td.cross_ft,
            "touchdown_sink_fps": None if td is None else td.sink_fps,
            "touchdown_airspeed_kt": None if td is None else td.airspeed_kt,
            "on_runway": None if td is None else td.on_runway,
            "left_runway": None if td is None else td.left_runway,
            "g0_prior": summary.g0_prior, "g0_final": summary.g0_final, "n_estimates": len(est),
            "first_estimate_s": est[0][0] if est else None,
            "first_no_reachable_s": summary.first_no_reachable_s, "replans": summary.replans,
            "plan_switches": summary.plan_switches, "sim_time_s": summary.sim_time_s,
            "wall_time_s": summary.wall_time_s, "error": None}
    return {**row, **inputs}  # a sampled input that is also a result (g0_prior) is one column


def error_row(index: int, inputs: dict[str, Any], error: str, wall_s: float | None) -> dict[str, Any]:
    """The row of a flight that raised: outcome "error", the exception's text."""
    row = {"sample": index, **{name: None for name, _ in RESULT_COLUMNS}}
    row.update(outcome=ERROR, within_tolerance=False, wall_time_s=wall_s, error=error)
    return {**row, **inputs}


def fly_sample(index: int, scenario, inputs: dict[str, Any]) -> dict[str, Any]:
    """Fly one sample (a Dask task): its row, an error row if the flight raised; ``wall_time_s``
    is the worker's time for the whole task (the loop's set-up and JSBSim load included)."""
    from sim.loop import run_scenario

    t0 = time.perf_counter()
    try:
        row = result_row(index, inputs, run_scenario(scenario))
        row["wall_time_s"] = time.perf_counter() - t0  # the worker's whole flight, set-up included
        return row
    except Exception as exc:  # noqa: BLE001 - any failure of one flight is that flight's result
        return error_row(index, inputs, f"{type(exc).__name__}: {exc}", time.perf_counter() - t0)


def warm_up() -> None:
    """Import the simulator in a worker before the clock starts (rerun, JSBSim, the planner)."""
    import sim.loop  # noqa: F401


# ---------------------------------------------------------------- the results file

def results_schema(campaign: Campaign) -> pa.Schema:
    fields = [pa.field("sample", pa.int64(), nullable=False)]
    fields += [pa.field(name, _KIND_TYPES[INPUTS[name].kind]) for name in campaign.input_names]
    fields += [pa.field(name, t) for name, t in RESULT_COLUMNS if name not in campaign.input_names]  # g0_prior
    return pa.schema(fields, metadata={META_KEY: json.dumps(campaign_meta(campaign)).encode()})


def campaign_meta(campaign: Campaign) -> dict[str, Any]:
    """What the results file says about the campaign that wrote it."""
    return {"name": campaign.name, "source": campaign.source, "samples": campaign.samples,
            "hash": campaign.definition_hash(), "definition": campaign.definition(),
            "inputs": list(campaign.input_names)}


def read_results(path: Path) -> tuple[pa.Table, dict[str, Any]]:
    """A results file's table and its campaign metadata; OutputError if it is not one."""
    try:
        table = pq.read_table(path)
    except FileNotFoundError:
        raise OutputError(f"{path}: no such results file") from None
    except (pa.ArrowException, OSError) as exc:
        raise OutputError(f"{path}: not a Parquet file ({exc})") from None
    raw = (table.schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise OutputError(f"{path}: a Parquet file, but not a campaign's results (no {META_KEY.decode()} metadata)")
    return table, json.loads(raw)


def _differences(old: dict[str, Any], new: dict[str, Any], where: str = "") -> list[str]:
    out = []
    for key in sorted(set(old) | set(new)):
        a, b = old.get(key), new.get(key)
        name = f"{where}.{key}" if where else key
        if isinstance(a, dict) and isinstance(b, dict):
            out += _differences(a, b, name)
        elif a != b:
            out.append(f"{name}: {json.dumps(a)} -> {json.dumps(b)}")
    return out


class ResultsStore:
    """The results file of one campaign: what it already holds, rows added, rewritten atomically.

    Opening checks everything before a flight: the path, and an existing file's
    campaign (same definition hash, same columns, no sample beyond ``samples``).
    """

    def __init__(self, path: Path, campaign: Campaign, force: bool, make_folder: bool = False) -> None:
        self._make_folder = make_folder and not Path(path).parent.exists()  # created by the first write
        if self._make_folder:
            check_out_dir(Path(path).parent, "--out folder")
            self.path = Path(path)
        else:
            self.path = check_output(path, True, "--out")
        self.schema = results_schema(campaign)
        self.force = force
        self.table = self.schema.empty_table()
        self._new: list[dict[str, Any]] = []
        self._unrenamed = False  # FILE.partial holds rows the file does not (force: until the end)
        if self.path.exists() and not force:
            table, meta = read_results(self.path)
            mine = campaign_meta(campaign)
            if meta.get("hash") != mine["hash"]:
                diff = "; ".join(_differences(meta.get("definition") or {}, mine["definition"])) or "definition"
                raise OutputError(f"--out {self.path} holds the results of a different campaign ({diff}); pass "
                                  "--force to start over (the file is kept until new results replace it) or "
                                  "choose another --out")
            if table.schema.remove_metadata() != self.schema.remove_metadata():
                raise OutputError(f"--out {self.path}: its columns are not this version's ({', '.join(table.column_names)}); "
                                  "pass --force to start over or choose another --out")
            samples = table.column("sample").to_pylist()
            if samples and max(samples) >= campaign.samples:
                raise OutputError(f"--out {self.path} holds sample {max(samples)} but the campaign has samples = "
                                  f"{campaign.samples}; raise samples or pass --force to start over")
            if len(set(samples)) != len(samples):
                raise OutputError(f"--out {self.path} holds a sample twice; pass --force to start over")
            self.table = table.replace_schema_metadata(self.schema.metadata)

    @property
    def done(self) -> set[int]:
        """Sample indices held, written or not."""
        return set(self.table.column("sample").to_pylist()) | {r["sample"] for r in self._new}

    def rows(self) -> list[dict[str, Any]]:
        return self.table.to_pylist() + self._new

    def add(self, row: dict[str, Any]) -> None:
        self._new.append(row)

    @property
    def pending(self) -> int:
        """Rows added since the last write."""
        return len(self._new)

    def flush(self, final: bool = False) -> None:
        """Write every row (sorted by sample) to ``FILE.partial`` and rename it into place;
        with ``force`` the old file stays until ``final``."""
        tmp = partial_path(self.path)
        with DeferSigint():
            if self._new:
                if self._make_folder:
                    self.path.parent.mkdir(parents=True, exist_ok=True)
                self.table = pa.concat_tables([self.table, pa.Table.from_pylist(self._new, schema=self.schema)])
                self.table = self.table.sort_by("sample")
                self._new = []
                pq.write_table(self.table, tmp)
                self._unrenamed = True
            if self._unrenamed and (final or not self.force):
                os.replace(tmp, self.path)
                self._unrenamed = False


# ---------------------------------------------------------------- progress

def _duration(s: float) -> str:
    return f"{s:.0f} s" if s < 90 else f"{s / 60:.0f} min" if s < 5400 else f"{s / 3600:.1f} h"


class Progress:
    """The progress line on stderr: done/total, the running success rate, speed and time left."""

    def __init__(self, name: str, total: int, rows: list[dict[str, Any]], stream: TextIO | None,
                 period_s: float = 10.0) -> None:
        self.name, self.total, self.stream = name, total, stream
        self.resumed = len(rows)
        self.done = len(rows)
        self.ok = sum(bool(r["within_tolerance"]) for r in rows)
        self.errors = sum(r["outcome"] == ERROR for r in rows)
        self.flown = 0
        self.t0 = self.t_last = time.perf_counter()
        self.workers = 0
        self._last, self._shown = -1e9, ""
        self._tty = stream is not None and stream.isatty()
        self.period_s = 0.5 if self._tty else period_s

    def line(self) -> str:
        finished = self.done - self.errors
        rate = f"{100 * self.ok / finished:.1f} % ({self.ok}/{finished})" if finished else "-"
        dt = self.t_last - self.t0  # up to the last flight's result
        speed = self.flown / dt * 60.0 if dt > 0 else 0.0
        left = (self.total - self.done) / (self.flown / dt) if self.flown and dt > 0 else None
        return (f"{self.name}: {self.done}/{self.total} flights"
                + (f" ({self.resumed} from the file)" if self.resumed else "")
                + f", within tolerance {rate}" + (f", {self.errors} raised" if self.errors else "")
                + f", {speed:.1f} flights/min" + (f", {_duration(left)} left" if left is not None else ""))

    def update(self, row: dict[str, Any]) -> None:
        self.done += 1
        self.flown += 1
        self.t_last = time.perf_counter()
        self.ok += bool(row["within_tolerance"])
        self.errors += row["outcome"] == ERROR
        self.show()

    def show(self, final: bool = False) -> None:
        if self.stream is None:
            return
        now, text_ = time.perf_counter(), self.line()
        if (final and text_ != self._shown) or now - self._last >= self.period_s:
            self._last, self._shown = now, text_
            end = "\n" if final or not self._tty else ""
            print(("\r\x1b[K" if self._tty else "") + text_, end=end, file=self.stream, flush=True)
        elif final and self._tty:
            print(file=self.stream, flush=True)


# ---------------------------------------------------------------- the run

@dataclass(frozen=True)
class RunOptions:
    """How to run: where the results go, which workers, how often the file is rewritten."""

    out: Path
    workers: int | None = None  # embedded LocalCluster size (default: the cores)
    scheduler: str | None = None  # an existing cluster instead
    force: bool = False
    make_folder: bool = False  # create the folder of ``out`` (the default out/) when the first row is written
    flush_s: float = 5.0
    progress: TextIO | None = sys.stderr


@dataclass(frozen=True)
class RunResult:
    """What a run did: samples held at the end, flown now, whether it was interrupted;
    ``wall_s``: from the workers being ready to the last flight's result."""

    samples: int
    held: int
    flown: int
    resumed: int
    errors: int
    wall_s: float
    interrupted: bool
    workers: int


class CampaignInterrupted(Exception):
    """Ctrl-C during a campaign; the flights finished are in the file. ``result``: how far it got."""

    def __init__(self, result: RunResult, path: Path) -> None:
        super().__init__(f"interrupted: {result.held} of {result.samples} flights kept in {path} ({result.flown} "
                         "flown this run); run the same command again to resume")
        self.result = result


def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


#: Dask settings of the embedded cluster (its worker processes inherit them). Measured on
#: 1549 flights, 2 workers on 2 cores: the CPU of all the cluster's processes per flight fell
#: from 2.6-2.8 s to 1.9 s (in-process flight 2.0 s), and an idle cluster's from 13 % to 2 % of
#: a core. The worker's statistical profiler walked the flying thread's stack every 10 ms (for
#: a dashboard this cluster does not serve); the event-loop tick (20 ms), the memory monitor
#: (100 ms) and the system monitor (500 ms) woke each process's event loop, which then took the
#: GIL from the flight. A flight's process holds about 100 MB: a memory check a second is ample.
CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
}


def embedded_cluster(stack: ExitStack, workers: int | None = None):
    """The embedded ``LocalCluster`` (``workers`` single-threaded process workers, default one
    per core; :data:`CLUSTER_CONFIG`), closed with ``stack``."""
    import dask
    from dask.distributed import LocalCluster

    stack.enter_context(dask.config.set(CLUSTER_CONFIG))  # for the cluster's lifetime (read as it starts)
    with _workers_ignore_sigint():
        return stack.enter_context(LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1,
                                                processes=True, dashboard_address=None,
                                                silence_logs=logging.CRITICAL))


def _client(stack: ExitStack, opts: RunOptions):
    from dask.distributed import Client

    if opts.scheduler is not None:
        return stack.enter_context(Client(opts.scheduler, timeout="30s"))
    return stack.enter_context(Client(embedded_cluster(stack, opts.workers)))


@contextmanager
def _workers_ignore_sigint():
    """SIGINT ignored while the worker processes start: they inherit it (so Python installs no
    KeyboardInterrupt handler there) and a Ctrl-C in the terminal reaches only this process,
    which keeps the flights finished and closes the cluster."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _fly_pending(campaign: Campaign, opts: RunOptions, columns, flights, pending: list[int], store: ResultsStore,
                 progress: Progress, on_row) -> None:
    """Fly ``pending`` on the cluster, rows into ``store`` as they arrive; KeyboardInterrupt
    after the rows are written (the cluster is closed after that)."""
    with ExitStack() as stack:
        from dask.distributed import as_completed

        try:
            client = _client(stack, opts)
            client.run(warm_up)
            progress.workers = len(client.scheduler_info()["workers"])
            progress.t0 = progress.t_last = time.perf_counter()
            if progress.stream is not None:
                print(f"{campaign.name}: flying {len(pending)} of {campaign.samples} samples on {progress.workers} "
                      f"worker(s)" + (f", {progress.resumed} already in {store.path}" if progress.resumed else ""),
                      file=progress.stream, flush=True)
            rows = {i: sample_row(columns, i) for i in pending}
            futures = client.map(fly_sample, pending, [flights[i] for i in pending], [rows[i] for i in pending],
                                 pure=False)
            index_of = {f.key: i for f, i in zip(futures, pending)}
            last_flush, flush_cost_s = time.perf_counter(), 0.0
            for fut in as_completed(futures):
                try:
                    row = fut.result()
                except Exception as exc:  # noqa: BLE001 - a worker lost while flying it (KilledWorker)
                    i = index_of[fut.key]
                    row = error_row(i, rows[i], f"{type(exc).__name__}: {exc}", None)
                if row["outcome"] == INTERRUPTED:  # a worker got the Ctrl-C first: not a result
                    raise KeyboardInterrupt
                store.add(row)
                progress.update(row)
                if on_row is not None:
                    on_row(row)
                if time.perf_counter() - last_flush >= max(opts.flush_s, FLUSH_COST_FACTOR * flush_cost_s):
                    t_flush = time.perf_counter()
                    store.flush()
                    last_flush = time.perf_counter()
                    flush_cost_s = last_flush - t_flush
        except BaseException:  # Ctrl-C, a lost scheduler: keep what has been flown
            store.flush(final=True)
            raise
        store.flush(final=True)


def run_campaign(campaign: Campaign, opts: RunOptions,
                 on_row: Callable[[dict[str, Any]], None] | None = None) -> RunResult:
    """Fly every sample the results file does not hold yet; returns what was done.

    Checks the output first (:class:`ResultsStore`), then starts or joins the
    cluster. ``on_row`` sees each row as it arrives (tests). Ctrl-C writes the
    rows so far and raises :class:`CampaignInterrupted`.
    """
    columns = draw_samples(campaign)
    flights = scenarios(campaign, columns)
    store = ResultsStore(opts.out, campaign, opts.force, opts.make_folder)
    done = store.done
    pending = [i for i in range(campaign.samples) if i not in done]
    progress = Progress(campaign.name, campaign.samples, store.rows(), opts.progress)
    resumed, interrupted = len(done), False
    if pending:
        try:
            _fly_pending(campaign, opts, columns, flights, pending, store, progress, on_row)
        except KeyboardInterrupt:  # rows already written; this stopped the cluster's shutdown
            interrupted = True
    rows_now = store.rows()
    result = RunResult(samples=campaign.samples, held=len(rows_now), flown=len(rows_now) - resumed,
                       resumed=resumed, errors=sum(r["outcome"] == ERROR for r in rows_now),
                       wall_s=progress.t_last - progress.t0, interrupted=interrupted,
                       workers=progress.workers)
    progress.show(final=True)
    if interrupted:
        raise CampaignInterrupted(result, store.path)
    return result
