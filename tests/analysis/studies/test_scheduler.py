"""Every ``--scheduler`` that is not a Dask scheduler fails at once: exit status 2 within
the stated timeout, one line, nothing written.

The servers are loopback sockets served by a thread: one that accepts and says nothing,
an HTTP server (silent until asked, then ``HTTP/1.1 400``), one that sends other bytes
first, one that closes at once.
"""

import socket
import threading
import time
from contextlib import contextmanager, suppress

import pytest

import analysis.studies._scheduler as scheduler
from analysis.cli import main
from analysis.studies import DaskExecutor, SchedulerError
from analysis.studies._scheduler import parse_scheduler, probe_scheduler

BASIN = ["basin", "fig3-8", "--grid", "2", "2", "--t-final", "5", "--quiet"]


def _silent(connection):
    connection.recv(1 << 16)  # whatever the client says, then nothing, until closed


def _http_400(connection):
    connection.recv(1 << 16)
    connection.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")
    connection.recv(1 << 16)


def _greets_in_http(connection):
    connection.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n")
    connection.recv(1 << 16)


def _closes(connection):
    connection.close()


@contextmanager
def _server(behaviour):
    """A loopback server, each connection handled by ``behaviour`` in a thread."""
    listener = socket.create_server(("127.0.0.1", 0))
    connections = []

    def serve():
        while True:
            try:
                connection, _ = listener.accept()
            except OSError:
                return
            connections.append(connection)
            threading.Thread(target=_quietly, args=(behaviour, connection), daemon=True).start()

    threading.Thread(target=serve, daemon=True).start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        listener.close()
        for connection in connections:
            connection.close()


def _quietly(behaviour, connection):
    with suppress(OSError):
        behaviour(connection)


BEHAVIOURS = {
    "silent": (_silent, "it accepts connections but said nothing within 0.5 s"),
    "http 400": (_http_400, "it accepts connections but said nothing within 0.5 s"),
    "http first": (_greets_in_http, r"its first bytes are b'HTTP/1.1'"),
    "closes": (_closes, "it closed the connection"),
}


@pytest.mark.parametrize("kind", BEHAVIOURS, ids=list(BEHAVIOURS))
def test_a_server_that_is_not_a_scheduler_is_refused_within_the_timeout(kind):
    behaviour, message = BEHAVIOURS[kind]
    with _server(behaviour) as address:
        start = time.monotonic()
        with pytest.raises(SchedulerError, match=f"not a Dask scheduler \\({message}"):
            probe_scheduler(address, timeout=0.5)
        assert time.monotonic() - start < 3.0


@pytest.mark.parametrize("kind", ["silent", "http 400"])
def test_the_reported_hangs_exit_2_in_one_line_writing_nothing(tmp_path, monkeypatch, capsys, kind):
    """Regression: a silent port ran for 300 s; an HTTP 400 ended in a MemoryError."""
    pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
    monkeypatch.setattr(scheduler, "SCHEDULER_TIMEOUT", 0.5)
    out = tmp_path / "study"
    with _server(BEHAVIOURS[kind][0]) as address:
        start = time.monotonic()
        assert main([*BASIN, "--scheduler", address, "--out", str(out)]) == 2
        assert time.monotonic() - start < 20.0  # the timeout, and the CLI's checks
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a Dask scheduler" in err[0], err
    assert list(tmp_path.iterdir()) == []


def test_a_real_scheduler_passes_the_probe():
    distributed = pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
    with distributed.LocalCluster(
        n_workers=0, processes=False, protocol="tcp://", dashboard_address=None
    ) as cluster:
        probe_scheduler(cluster.scheduler_address, timeout=5.0)


@pytest.mark.parametrize(
    ("address", "message"),
    [
        ("tcp://127.0.0.1:99999999", r"the port must be in 1\.\.65535, got 99999999"),
        ("tcp://127.0.0.1:0", r"the port must be in 1\.\.65535, got 0"),
        ("tcp://:8786", "must be tcp://HOST:PORT or local"),
        ("tcp://host:80/path", "must be tcp://HOST:PORT or local"),
        ("tcp://host", "must be tcp://HOST:PORT or local"),
    ],
)
def test_an_address_out_of_range_is_refused_naming_the_port(address, message):
    """Regression: port 99999999 said "timed out"."""
    with pytest.raises(ValueError, match=message):
        parse_scheduler(address)
    pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
    with pytest.raises(ValueError, match=message):
        DaskExecutor(address)


def test_a_refused_connection_names_the_reason():
    listener = socket.create_server(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    listener.close()  # nothing listens there now
    with pytest.raises(SchedulerError, match=r"could not connect \(Connection refused\)"):
        probe_scheduler(f"tcp://127.0.0.1:{port}", timeout=2.0)
