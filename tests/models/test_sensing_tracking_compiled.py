"""The compiled tracker ticks (``Sensing(backend="numba", tracking=...)``) against the
NumPy :class:`~models.sensing.CircleTracker`: the same bits, since both use IEEE
``+``, ``*`` and ``/`` only, in the same order.

Cases: tracks and no tracks, scans and no scans, 0 to 4 ticks, and a whole noisy
tracked HAF run on the ensemble engine.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid import MemberStreams, simulate_ensemble
from models.avoidance import HafParameters, haf_zoh_controller_state, haf_zoh_leader
from models.avoidance._sensed import _tracked
from models.sensing import CircleTracker, Sensing
from models.source_seeking import SourceSeekingParameters

numba = pytest.importorskip(
    "numba", reason="the compiled backend is the optional extra hybridkit[numba]"
)
from models.sensing._tracking_compiled import tracked_memory  # noqa: E402

finite = st.floats(-50.0, 50.0, allow_nan=False)
positive = st.floats(1e-6, 10.0)
track_states = st.one_of(
    st.just([0.0] * 9),  # no track
    st.tuples(finite, finite, finite, finite, positive, positive, finite, positive, positive),
)
scans = st.one_of(st.just([0.0, 0.0, 0.0]), st.tuples(finite, finite, positive))
trackers = st.builds(
    CircleTracker,
    dt=st.floats(1e-3, 0.5),
    process_variance=st.floats(0.0, 1.0),
    process_rate_variance=st.floats(0.0, 1.0),
    measurement_variance=st.floats(1e-3, 10.0),
)


@settings(max_examples=200, deadline=None)
@given(
    tracker=trackers,
    pairs=st.lists(st.tuples(track_states, scans), min_size=1, max_size=6),
    n_ticks=st.integers(0, 4),
)
def test_the_compiled_ticks_are_the_numpy_ticks_bit_for_bit(tracker, pairs, n_ticks):
    track = np.array([p[0] for p in pairs], dtype=float)
    held = np.array([p[1] for p in pairs], dtype=float)
    expected = _tracked(tracker, track, held, n_ticks)
    np.testing.assert_array_equal(tracked_memory(tracker, track, held, n_ticks), expected)


def test_the_ticks_keep_the_batch_shape():
    tracker = CircleTracker()
    track = np.zeros((2, 3, 9))
    held = np.broadcast_to([3.0, 3.0, 0.5], (2, 3, 3))
    out = tracked_memory(tracker, track, held, 2)
    assert out.shape == (2, 3, 9)
    np.testing.assert_array_equal(out, _tracked(tracker, track, held, 2))


def test_a_tracked_noisy_haf_run_is_the_same_on_either_tracker_backend():
    seeking = SourceSeekingParameters(
        sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1
    )
    haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5)
    poses = np.array([[5.0, 5.0, -3 * np.pi / 4], [4.8, 5.2, -2.3], [6.0, 6.0, 3.0]])
    finals = []
    for backend in ("numpy", "numba"):
        sensing = Sensing(model="analytic", backend=backend, tracking=CircleTracker())
        streams = MemberStreams(31)
        leader = haf_zoh_leader(seeking, haf, (3.0, 3.0), 0.5, rng=streams, sensing=sensing)
        xc0 = haf_zoh_controller_state(poses, seeking, haf, (3.0, 3.0), sensing=sensing)
        run = simulate_ensemble(leader, poses, xc0, n_samples=400, streams=streams)
        finals.append((run.plant_final, run.controller_final))
    for numpy_side, numba_side in zip(*finals, strict=True):
        np.testing.assert_array_equal(numba_side, numpy_side)
