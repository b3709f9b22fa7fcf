"""Random numbers that belong to ensemble members, not to the order they are drawn in."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["MemberStreams"]


class MemberStreams:
    """Per-member random streams: member ``i``'s ``d``-th draw depends only on the seed,
    ``i`` and ``d``, however the batch is split into chunks or workers and whichever
    members have stopped.

    Members are grouped in blocks of ``block`` consecutive indices; block ``b`` draws
    from its own generator, spawned from ``SeedSequence(seed)`` (NumPy's recipe for
    independent streams), ``block`` values per draw, of which each member takes its
    own. The model draws through the object as through a ``numpy.random.Generator``
    (``normal(loc, scale, size)``), for the members the engine has selected:
    :func:`~hybrid.simulate_ensemble` selects the running members before every
    controller update; for a single run under :func:`~hybrid.simulate`, select its
    index once.

    Parameters
    ----------
    seed
        The seed (an integer, or a ``numpy.random.SeedSequence``).
    block
        Members per generator: draws cost one generator call per block.

    Examples
    --------
    Member 3's numbers are the same in a batch of 5 and on its own:

    >>> streams = MemberStreams(2020)
    >>> batch = [streams.select(range(5)).normal(size=5)[3] for _ in range(3)]
    >>> alone = MemberStreams(2020).select([3])
    >>> [float(alone.normal()) for _ in range(3)] == [float(v) for v in batch]
    True
    """

    def __init__(self, seed: int | np.random.SeedSequence, *, block: int = 256) -> None:
        if not (isinstance(block, (int, np.integer)) and block >= 1):
            raise ValueError(f"`block` must be an integer >= 1, got {block!r}")
        if isinstance(seed, bool) or not isinstance(
            seed, (int, np.integer, np.random.SeedSequence)
        ):
            raise ValueError(f"`seed` must be an integer or a SeedSequence, got {seed!r}")
        if not isinstance(seed, np.random.SeedSequence) and seed < 0:
            raise ValueError(f"`seed` must be >= 0, got {seed!r}")
        self._root = (
            seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        )
        self.block = int(block)
        self._generators: dict[int, np.random.Generator] = {}
        self._members = np.zeros(0, dtype=int)

    def _generator(self, b: int) -> np.random.Generator:
        generator = self._generators.get(b)
        if generator is None:
            # the b-th child of the root, without spawning (and storing) all before it
            key = (*self._root.spawn_key, b)
            child = np.random.SeedSequence(self._root.entropy, spawn_key=key)
            generator = self._generators[b] = np.random.default_rng(child)
        return generator

    def select(self, members: Sequence[int] | np.ndarray) -> MemberStreams:
        """Draw for these member indices from now on; returns ``self``."""
        members = np.asarray(members, dtype=int).reshape(-1)
        if members.size and members.min() < 0:
            raise ValueError(f"member indices must be >= 0, got {members.min()}")
        self._members = members
        return self

    def _standard(self, dist: str) -> np.ndarray:
        """One draw of ``dist`` for every selected member."""
        members, block = self._members, self.block
        out = np.empty(members.shape[0])
        blocks = members // block
        for b in np.unique(blocks):
            values = getattr(self._generator(int(b)), dist)(size=block)
            at = blocks == b
            out[at] = values[members[at] % block]
        return out

    def _shaped(self, values: np.ndarray, size: Any) -> Any:
        shape = () if size is None else tuple(int(n) for n in np.atleast_1d(size))
        if shape == () and values.shape[0] == 1:
            return float(values[0])
        if math.prod(shape) != values.shape[0]:
            raise ValueError(
                f"the model drew values of shape {shape} for {values.shape[0]} selected "
                "members; draw one value per member"
            )
        return values.reshape(shape)

    def normal(self, loc: Any = 0.0, scale: Any = 1.0, size: Any = None) -> Any:
        """Gaussian values, one per selected member (as ``Generator.normal``)."""
        return loc + scale * self._shaped(self._standard("standard_normal"), size)

    def uniform(self, low: Any = 0.0, high: Any = 1.0, size: Any = None) -> Any:
        """Uniform values on ``[low, high)``, one per selected member."""
        return low + (high - low) * self._shaped(self._standard("random"), size)
