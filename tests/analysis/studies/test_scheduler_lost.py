"""A Dask scheduler lost after the study started: one line, exit 1, the chunks kept.

The client is a fake that runs the first chunks and then fails as distributed's
client does when its scheduler goes away (its futures cancelled for
``scheduler-connection-lost``, which ``as_completed`` yields as their results, or the
connection's ``CommClosedError``); one test closes a real in-process scheduler.
"""

import types

import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analysis.cli import main
from analysis.studies import DaskExecutor, SchedulerLost, StudyConfig, run_study

from .toy import MODELS

distributed = pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
from distributed.client import FutureCancelledError  # noqa: E402
from distributed.comm import CommClosedError  # noqa: E402

LOST = {
    "futures cancelled": lambda: FutureCancelledError("chunk", "scheduler-connection-lost"),
    "connection closed": lambda: CommClosedError("in <TCP (closed)>: Stream is closed"),
}


class FakeFuture:
    def __init__(self, run):
        self.run = run

    def cancel(self):
        pass


class FakeClient:
    """Runs the first ``survive`` chunks, then loses its scheduler with ``error``."""

    def __init__(self, survive, error, still_running=False):
        self.survive, self.error, self.still_running = survive, error, still_running
        self.status = "running"

    def submit(self, function, *args, pure):
        return FakeFuture(lambda: function(*args))

    def as_completed(self, futures, with_results):
        for future in list(futures)[: self.survive]:
            yield future, future.run()
        if not self.still_running:
            self.status = "connecting"  # as distributed's _reconnect sets it
        if isinstance(self.error, FutureCancelledError):  # a cancelled future's result
            yield next(iter(futures)), self.error
        raise self.error

    def close(self):
        pass


def _faked(monkeypatch, client):
    def enter(self):
        self._client = client
        self._distributed = types.SimpleNamespace(as_completed=client.as_completed)
        return self

    monkeypatch.setattr(DaskExecutor, "__enter__", enter)


CONFIG = StudyConfig("toy", region=(-12.0, 4.0, -4.5, 4.5), grid=(3, 3), chunk_size=3)


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    return run_study(CONFIG, tmp_path_factory.mktemp("whole") / "study", models=MODELS)


@settings(max_examples=8, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(survive=st.integers(0, CONFIG.n_chunks - 1), lost=st.sampled_from(sorted(LOST)))
def test_a_lost_scheduler_raises_scheduler_lost_and_the_resume_verifies_the_kept_chunks(
    tmp_path_factory, whole, survive, lost
):
    out = tmp_path_factory.mktemp("lost") / "study"
    with pytest.MonkeyPatch.context() as monkeypatch:
        _faked(monkeypatch, FakeClient(survive, LOST[lost]()))
        with pytest.raises(SchedulerLost, match=r"lost the Dask scheduler tcp://127\.0\.0\.1:8786"):
            run_study(CONFIG, out, executor=DaskExecutor("tcp://127.0.0.1:8786"), models=MODELS)
    ran = []
    resumed = run_study(CONFIG, out, resume=True, models=MODELS,
                        progress=lambda chunks, members: ran.append(chunks))  # fmt: skip
    assert len(ran) == CONFIG.n_chunks - survive  # the kept chunks verified, not run again
    pd.testing.assert_frame_equal(resumed, whole)


def test_a_chunks_own_error_with_the_scheduler_connected_is_not_called_a_loss(
    tmp_path, monkeypatch
):
    _faked(monkeypatch, FakeClient(0, OSError("No space left on device"), still_running=True))
    with pytest.raises(OSError, match="No space left on device"):
        run_study(CONFIG, tmp_path / "study", executor=DaskExecutor("tcp://127.0.0.1:8786"),
                  models=MODELS)  # fmt: skip


ARGS = ["basin", "pointmass-apf", "--grid", "3", "3", "--region", "5", "7", "5", "7",
        "--t-final", "10", "--chunk-size", "4"]  # fmt: skip


def test_the_command_line_exits_1_in_one_line_and_resume_completes(tmp_path, monkeypatch, capsys):
    """Regression: the lost connection's OSError was reported as "could not write the
    results"."""
    out = tmp_path / "study"
    _faked(monkeypatch, FakeClient(1, LOST["connection closed"]()))
    assert main([*ARGS, "--out", str(out), "--scheduler", "tcp://127.0.0.1:8786"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert "lost the Dask scheduler tcp://127.0.0.1:8786 after the study had started" in err
    assert f"every finished chunk is kept in {out / 'members'}: --resume continues" in err
    assert "could not write" not in err
    kept = {p.name: p.read_bytes() for p in (out / "members").iterdir()}
    assert len(kept) == 1
    monkeypatch.undo()
    assert main([*ARGS, "--out", str(out), "--resume"]) == 0
    assert "damaged" not in capsys.readouterr().err
    assert all((out / "members" / name).read_bytes() == data for name, data in kept.items())
    assert len(pd.read_parquet(out / "members")) == 9


@pytest.mark.slow  # the in-process cluster takes some 30 s to stop without its scheduler
def test_a_real_scheduler_closed_after_the_first_chunk(tmp_path, whole):
    """distributed's own behaviour: the cancelled futures come out of ``as_completed``
    as results (an earlier version took the error for a chunk's table: AttributeError)."""
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, protocol="tcp://",
        dashboard_address=None,
    ) as cluster:  # fmt: skip

        def close_the_scheduler(chunks, members):
            if cluster.scheduler.status.name != "closed":
                cluster.sync(cluster.scheduler.close)

        with pytest.raises(SchedulerLost, match="after the study had started"):
            run_study(CONFIG, tmp_path / "study", executor=DaskExecutor(cluster.scheduler_address),
                      progress=close_the_scheduler, models=MODELS)  # fmt: skip
    kept = sorted(p.name for p in (tmp_path / "study" / "members").iterdir())
    assert 1 <= len(kept) < CONFIG.n_chunks
    resumed = run_study(CONFIG, tmp_path / "study", resume=True, models=MODELS)
    pd.testing.assert_frame_equal(resumed, whole)
