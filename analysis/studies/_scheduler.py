"""A Dask scheduler's address, checked, and a probe that it is one, bounded in time.

``distributed.Client(address, timeout=...)`` bounds the TCP connection but not
the handshake after it: a port that accepts and says nothing keeps it waiting
for ever, and a server that answers with something else (an HTTP server's
``HTTP/1.1 400``) has its first 8 bytes read as a message length (3 EiB). A
Dask scheduler speaks first: on accepting a connection it sends its handshake,
an 8-byte little-endian length and a message of that length (some tens of
bytes). :func:`probe_scheduler` reads that much, within one deadline, before
the client is made.
"""

from __future__ import annotations

import socket
import struct
import time
from urllib.parse import urlsplit

__all__ = [
    "SCHEDULER_TIMEOUT",
    "SchedulerError",
    "SchedulerLost",
    "parse_scheduler",
    "probe_scheduler",
]

#: The longest wait for a scheduler's connection and handshake [s].
SCHEDULER_TIMEOUT = 10.0
#: Largest handshake a scheduler sends [bytes]; distributed's is under 100.
HANDSHAKE_LIMIT = 1 << 16


class SchedulerError(ValueError):
    """The Dask scheduler cannot be reached: bad input (the command line's exit status 2),
    though found only when the study starts."""


class SchedulerLost(Exception):
    """The Dask scheduler went away after the study had started: a failure outside the
    program (the command line's exit status 1, one line); the chunks stored so far are
    kept, and a resume continues."""


def parse_scheduler(address: str) -> tuple[str, int]:
    """``(host, port)`` of ``tcp://HOST:PORT``; a ValueError naming ``--scheduler`` otherwise.

    Examples
    --------
    >>> parse_scheduler("tcp://127.0.0.1:8786")
    ('127.0.0.1', 8786)
    >>> parse_scheduler("tcp://127.0.0.1:99999999")
    Traceback (most recent call last):
    ...
    ValueError: --scheduler tcp://127.0.0.1:99999999: the port must be in 1..65535, got 99999999
    """
    usage = f"--scheduler must be tcp://HOST:PORT or local, got {address!r}"
    if not isinstance(address, str) or not address.startswith("tcp://"):
        raise ValueError(usage)
    parts = urlsplit(address)
    text = parts.netloc.rpartition(":")[2]
    if not parts.hostname or not text.isdigit() or parts.path or parts.query or parts.fragment:
        raise ValueError(usage)
    if not 1 <= int(text) <= 65535:
        raise ValueError(f"--scheduler {address}: the port must be in 1..65535, got {int(text)}")
    return parts.hostname, int(text)


def _receive(connection: socket.socket, size: int, deadline: float) -> bytes:
    data = b""
    while len(data) < size:
        connection.settimeout(max(deadline - time.monotonic(), 1e-3))
        block = connection.recv(size - len(data))
        if not block:
            raise ConnectionError("before a handshake")
        data += block
    return data


def probe_scheduler(address: str, timeout: float | None = None) -> None:
    """Connect to ``address`` and read a Dask scheduler's handshake, within ``timeout``
    seconds (default :data:`SCHEDULER_TIMEOUT`).

    Raises
    ------
    SchedulerError
        Naming the address and what went wrong (no connection, no answer within
        ``timeout`` s, an answer that is not a Dask scheduler's).
    """
    host, port = parse_scheduler(address)
    timeout = SCHEDULER_TIMEOUT if timeout is None else timeout
    deadline = time.monotonic() + timeout
    try:
        connection = socket.create_connection((host, port), timeout=timeout)
    except OSError as error:  # refused, unreachable, unknown host, timed out
        reason = error.strerror or str(error) or type(error).__name__
        raise SchedulerError(f"--scheduler {address}: could not connect ({reason})") from None
    with connection:
        try:
            (size,) = struct.unpack("<Q", _receive(connection, 8, deadline))
            if 0 < size <= HANDSHAKE_LIMIT:
                _receive(connection, size, deadline)
                return
            problem = f"its first bytes are {struct.pack('<Q', size)!r}"
        except TimeoutError:  # socket.timeout is TimeoutError
            problem = f"it accepts connections but said nothing within {timeout:g} s"
        except OSError as error:
            problem = f"it closed the connection ({error.strerror or error})"
    raise SchedulerError(
        f"--scheduler {address}: the server there is not a Dask scheduler ({problem})"
    )
