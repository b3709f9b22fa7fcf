"""Chapter 3's 40 Hz seeker, the whole sampled loop compiled with numba.

The ``backend="numba"`` of :func:`models.seeker.simulate_zoh_seeker`: for a
block of steps in one call, every member's sample of Section 3-2 — the
sensor's position (Eq. 3-1.3 or 3-1.6/3-1.7), the field (Eq. 3-1.5), the
discrete high-pass filter (Eq. 3-2.1), the extremum-seeking law (Eq. 3-1.4
or 3-1.8), the ROSbot's saturation, the drive's exact interval
(:func:`models.drive.drive_interval`) and the unicycle's exact arc
(:func:`models.unicycle.unicycle_arc`, Eq. 3-1.2) — with the formulas and the
order of operations of those NumPy functions, so that the two backends agree
to rounding (tested sample by sample).

Members run across SIMD lanes: each state component is one contiguous array,
the inner loop runs over the members of a block with no branch that depends
on a member (modes are selects), and the cosine and sine are polynomials on a
Cody--Waite reduced angle (:func:`_cos_sin`) that LLVM vectorises, where
libm's scalar functions would not. The caller runs disjoint ranges of members
on threads (the loop releases the GIL).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["advance", "cos_sin", "dither_table"]

# pi/2 as a 33-bit head (its products with integers up to 2**20 are exact) and a tail
_PIO2_HEAD = 1.57079632673412561417e00
_PIO2_TAIL = 6.07710050650619224932e-11
_TWO_OVER_PI = 2.0 / math.pi
# models._trig's reduction by whole turns
_TWO_PI_HEAD = float.fromhex("0x1.921fb544p+2")
_TWO_PI_TAIL = float.fromhex("0x1.0b4611a626331p-32")
_INV_TWO_PI = 1.0 / (2.0 * np.pi)
_MAX_TURNS = 2.0**20
# fdlibm's minimax polynomials of sin and cos on [-pi/4, pi/4] (k_sin.c, k_cos.c)
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# sin(u)/u to u**8 (as models.unicycle._SINC_COEFFICIENTS)
_K1, _K2, _K3, _K4 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0
_SERIES_SQUARED = 0.1**2  # as models.unicycle._SERIES_HALF_TURN**2

jit = numba.njit(cache=True, inline="always", error_model="numpy")


@jit
def cos_sin(angle, exact):
    """``(cos angle, sin angle)``: vectorisable polynomials (:func:`_cos_sin_simd`), or
    with ``exact`` the model's own (:func:`_cos_sin_libm`, the same bits as NumPy's)."""
    return _cos_sin_libm(angle) if exact else _cos_sin_simd(angle)


@jit
def _cos_sin_libm(angle):
    """``models._trig.cos_sin``: the angle reduced by the nearest turn (Cody--Waite, the
    same operations), then libm's ``cos`` and ``sin``: scalar calls, no SIMD."""
    n = np.rint(angle * _INV_TWO_PI)
    n = n if abs(n) <= _MAX_TURNS else 0.0
    reduced = (angle - n * _TWO_PI_HEAD) - n * _TWO_PI_TAIL
    return math.cos(reduced), math.sin(reduced)


@jit
def _cos_sin_simd(angle):
    """``(cos angle, sin angle)`` without a branch: the quadrant ``n = rint(2 angle / pi)``,
    the reduced angle ``r = angle - n pi/2`` (two-part Cody--Waite, exact head), fdlibm's
    polynomials on ``r`` and the quadrant's signs and swap as selects. Within 1 ulp of
    libm's for ``|angle| < 2**20 pi/2`` (the caller keeps headings below that)."""
    n = np.floor(angle * _TWO_OVER_PI + 0.5)
    r = (angle - n * _PIO2_HEAD) - n * _PIO2_TAIL
    z = r * r
    s = r + (z * r) * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    poly = z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
    half = 0.5 * z
    w = 1.0 - half
    c = w + (((1.0 - w) - half) + poly)
    quadrant = n - 4.0 * np.floor(n * 0.25)  # 0, 1, 2 or 3
    odd = (quadrant == 1.0) | (quadrant == 3.0)
    cos_r, sin_r = (s if odd else c), (c if odd else s)
    flip_cos = (quadrant == 1.0) | (quadrant == 2.0)
    flip_sin = quadrant >= 2.0
    return (-cos_r if flip_cos else cos_r), (-sin_r if flip_sin else sin_r)


@numba.njit(cache=True)
def dither_table(k0, n, T, omega, t0, alpha, oscillating):
    """Per sample ``k0 .. k0 + n - 1`` (``t = k T``): the arm angle ``alpha sin(omega (t +
    t0))`` (Eq. 3-1.7; 0 for the fixed sensor), ``sin(omega (t + t0))`` and the fixed
    sensor's ``alpha omega cos(omega (t + t0))`` (Eq. 3-1.4; 0 for the oscillating one),
    by libm as :func:`models.source_seeking.es_inputs` takes them."""
    table = np.zeros((n, 3))
    for j in range(n):
        phase = omega * ((k0 + j) * T + t0)
        if oscillating:
            table[j, 0] = alpha * math.sin(phase)
        else:
            table[j, 2] = alpha * omega * math.cos(phase)
        table[j, 1] = math.sin(phase)
    return table


@jit
def _clip(value, low, high):
    """``numpy.clip``: ``min(max(value, low), high)``."""
    value = low if value < low else value
    return high if value > high else value


@jit
def _follow(w0, c, tau, a, T, lagged):
    """End value and mean of ``w' = clip((c - w)/tau, -a, a)`` over ``[0, T]``
    (``models.drive._follow``, the same operations)."""
    error = c - w0
    size = abs(error)
    ramp = _clip(size / a - tau, 0.0, T)
    sign = 1.0 if error > 0.0 else (-1.0 if error < 0.0 else 0.0)
    w_ramp = w0 + sign * (a * ramp if ramp > 0.0 else 0.0)
    rest = T - ramp
    # ``lagged`` is the same for every member: the branch is hoisted out of the loop
    decay = math.exp(-rest / tau) if lagged else (1.0 if rest <= 0.0 else 0.0)
    left = c - w_ramp
    end = c - left * decay
    area = ramp * (w0 + w_ramp) / 2.0 + c * rest - left * tau * (1.0 - decay)
    return end, area / T


@jit
def _sinc(u, series_only, exact):
    """``sin(u)/u`` as ``models.unicycle._sinc``: its series for ``|u| <= 0.1``."""
    s = u * u
    series = (((s * _K4 + _K3) * s + _K2) * s + _K1) * s + 1.0
    if series_only:  # every half-turn within 0.1 (the limits say so): hoisted
        return series
    safe = 1.0 if s <= _SERIES_SQUARED else u
    return series if s <= _SERIES_SQUARED else cos_sin(safe, exact)[1] / safe


@numba.njit(cache=True, nogil=True, error_model="numpy")
def advance(
    x,
    y,
    th,
    y_prev,
    j_prev,
    v_a,
    w_a,
    u_v,
    u_w,
    k0,
    n_steps,
    dither,
    noise,
    gains,
    drive,
    drive_mode,
    noisy,
    series_only,
    exact,
    history,
    record_every,
    start,
    stop,
    block,
):
    """Advance members ``start .. stop - 1`` by ``n_steps`` samples from sample ``k0``, in
    place, a block of ``block`` members at a time (each block's states stay in cache).

    Parameters
    ----------
    x, y, th, y_prev, j_prev, v_a, w_a : ndarray, shape (B,)
        The pose, the filter's ``y(k-1)`` and ``J(k-1)``, and the drive's
        velocities (unused without a drive); separate arrays, so that the
        compiler knows they do not overlap.
    u_v, u_w : ndarray, shape (B,)
        The held input ``(v, Omega)``, written at every sample.
    k0, n_steps : int
        First sample and number of samples.
    dither : ndarray, shape (n_steps, 3)
        Per sample: the sensor's arm angle (Eq. 3-1.7; 0 for the fixed sensor),
        ``sin(omega t)`` and the fixed sensor's ``alpha omega cos(omega t)`` (else 0).
    noise : ndarray, shape (n_steps, B) or (0, B)
        The measurement noise of each sample and member (no rows: none).
    gains : ndarray, shape (15,)
        ``R, pole, c, b, V_c, xi_scale, v_min, v_max, omega_max, T``, then the
        quadratic field's ``f*, q_x, q_y, x*, y*`` (Eq. 3-1.5).
    drive : ndarray, shape (4,)
        ``tau_v, tau_omega, accel, angular_accel``.
    drive_mode, noisy, series_only, exact : int, bool, bool, bool
        Compile-time constants (one compiled loop for each combination, with no
        branch on them inside): the drive (0 none, 1 rate limits only, 2 with a
        lag, whose ``exp`` is a scalar call); measurement noise; every
        half-turn within the series of ``sin(u)/u``; libm's ``cos`` and ``sin``
        (the NumPy model's bits, without SIMD) instead of the polynomials.
    history : ndarray, shape (K, B, 3)
        Where the poses of every ``record_every``-th sample go (row ``k // record_every``).
    record_every : int
        0: no history.
    start, stop : int
        The members this call advances (calls on disjoint ranges may run at once).
    block : int
        Members per block.
    """
    numba.literally(drive_mode)
    numba.literally(noisy)
    numba.literally(series_only)
    numba.literally(exact)
    for lo in range(start, stop, block):
        hi = min(stop, lo + block)
        _advance_block(
            x, y, th, y_prev, j_prev, v_a, w_a, u_v, u_w, lo, hi, k0, n_steps, dither, noise,
            gains, drive, drive_mode, noisy, series_only, exact, history, record_every,
        )  # fmt: skip


@numba.njit(cache=True, error_model="numpy")
def _advance_block(
    x, y, th, y_prev, j_prev, v_a, w_a, u_v, u_w, lo, hi, k0, n_steps, dither, noise,
    gains, drive, drive_mode, noisy, series_only, exact, history, record_every,
):  # fmt: skip
    """:func:`advance` for the members ``lo .. hi - 1``."""
    R, pole, c_gain, b_gain, v_c, xi_scale, v_min, v_max, w_max, T = gains[:10]
    f_star, q_x, q_y, src_x, src_y = gains[10:]
    tau_v, tau_w, acc_v, acc_w = drive[0], drive[1], drive[2], drive[3]
    numba.literally(drive_mode)
    numba.literally(noisy)
    numba.literally(series_only)
    numba.literally(exact)
    # views of the block, indexed from 0: addresses LLVM can bound (no wraparound)
    x, y, th, y_prev, j_prev = x[lo:hi], y[lo:hi], th[lo:hi], y_prev[lo:hi], j_prev[lo:hi]
    v_a, w_a, u_v, u_w, noise = v_a[lo:hi], w_a[lo:hi], u_v[lo:hi], u_w[lo:hi], noise[:, lo:hi]
    for j in range(n_steps):
        k = k0 + j
        if record_every > 0 and k % record_every == 0:
            row = history[k // record_every]
            for i in range(hi - lo):
                row[lo + i, 0] = x[i]
                row[lo + i, 1] = y[i]
                row[lo + i, 2] = th[i]
        arm, sin_phase, feedforward = dither[j, 0], dither[j, 1], dither[j, 2]
        first = k == 0
        for i in range(hi - lo):
            cos_a, sin_a = cos_sin(th[i] + arm, exact)
            dx = (x[i] + R * cos_a) - src_x
            dy = (y[i] + R * sin_a) - src_y
            J = f_star - dx * dx * q_x - dy * dy * q_y
            if noisy:
                J = J + noise[j, i]
            filtered = 0.0 if first else ((y_prev[i] * pole) + J) - j_prev[i]
            y_prev[i] = filtered
            j_prev[i] = J
            xi = xi_scale * filtered  # 1.0 * y is y
            w_cmd = c_gain * xi * sin_phase + feedforward
            v = _clip(v_c + b_gain * xi, v_min, v_max)
            w = _clip(w_cmd, -w_max, w_max)
            if drive_mode > 0:
                lagged = drive_mode == 2
                v_a[i], v = _follow(v_a[i], v, tau_v, acc_v, T, lagged and tau_v > 0.0)
                w_a[i], w = _follow(w_a[i], w, tau_w, acc_w, T, lagged and tau_w > 0.0)
            u_v[i], u_w[i] = v, w
            half = w * 0.5 * T
            chord = _sinc(half, series_only, exact) * (v * T)
            cos_m, sin_m = cos_sin(th[i] + half, exact)
            x[i] = x[i] + cos_m * chord
            y[i] = y[i] + sin_m * chord
            th[i] = th[i] + half * 2.0
