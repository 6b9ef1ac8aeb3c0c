"""Compiled kernels of linear (Airy) wave kinematics, summed over wave components.

The loops run over components outside and points inside, so that the inner loop is an
element-wise update that the compiler vectorises. numba offers no vector sin/cos/exp on
this platform (no SVML), so they are written here as polynomials with Cody-Waite range
reduction (the fdlibm kernels' coefficients; relative error ~1e-16 for |phase| < 1e6 rad).

Phase convention (paper eq. 2): q = omega t - kx x - ky y - eps, zeta = a sin q.
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from seamujoco._compiled import cached_njit

# pi/2 as its first 33 bits, exact in a product with n < 2^20, and the rest of it
# (fdlibm e_rem_pio2's pio2_1, pio2_1t)
_PIO2_1 = 1.57079632673412561417e00
_PIO2_1T = 6.07710050650619224932e-11
_TWO_OVER_PI = 6.36619772367581382433e-01
_ROUNDING_SHIFT = 6755399441055744.0  # 1.5 * 2^52: x + it - it rounds x to an integer
# sin and cos on [-pi/4, pi/4] (fdlibm k_sin.c, k_cos.c).
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# exp on [-ln2/2, ln2/2] by its Taylor series to r^12 (error < 2e-17), times 2^n.
_LN2_HI, _LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10
_INV_LN2 = 1.44269504088896338700e00
_EXP_MIN = -700.0  # below this exp() is taken as e^-700 (~1e-304): zero for every purpose here


@intrinsic
def _bits_as_float(typingctx, bits):
    """The float64 whose bit pattern is the int64 bits (a bit cast, which vectorises)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.int64), codegen


@intrinsic
def _float_as_bits(typingctx, x):
    """The int64 bit pattern of the float64 x (a bit cast)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.int64(types.float64), codegen


@njit(inline="always")
def _sincos(x):
    """(sin x, cos x), branch-free so that loops calling it vectorise.

    x = n pi/2 + r, |r| <= pi/4: n is rounded by adding 1.5 * 2^52 (the sum's low bits are
    n, two's complement), which needs the kernels' fastmath to leave out reassociation. The
    quadrant n mod 4 picks sin r or cos r and flips the sign bit."""
    shifted = x * _TWO_OVER_PI + _ROUNDING_SHIFT
    n = shifted - _ROUNDING_SHIFT
    r = (x - n * _PIO2_1) - n * _PIO2_1T
    r2 = r * r
    s = r + r * r2 * (_S1 + r2 * (_S2 + r2 * (_S3 + r2 * (_S4 + r2 * (_S5 + r2 * _S6)))))
    c = 1.0 - 0.5 * r2 + r2 * r2 * (_C1 + r2 * (_C2 + r2 * (_C3 + r2 * (_C4 + r2 * (_C5 + r2 * _C6)))))
    quadrant = _float_as_bits(shifted)
    swap = (quadrant & 1) == 1
    sine = c if swap else s
    cosine = s if swap else c
    return (_bits_as_float(_float_as_bits(sine) ^ ((quadrant & 2) << 62)),
            _bits_as_float(_float_as_bits(cosine) ^ (((quadrant + 1) & 2) << 62)))


@njit(inline="always")
def _exp_nonpositive(x):
    """exp(x) for x <= 0 (x > 0 gives 1; NaN, from a diverging state, gives e^-700).

    exp(x) = 2^n e^r with n = round(x / ln 2) (rounded as in _sincos), r = x - n ln 2;
    2^n is built from its bit pattern, (n + 1023) << 52, a normal number for the n >= -1010
    that the clamp leaves."""
    x = x if x > _EXP_MIN else _EXP_MIN
    x = x if x < 0.0 else 0.0
    shifted = x * _INV_LN2 + _ROUNDING_SHIFT
    n = shifted - _ROUNDING_SHIFT  # n <= 0
    r = (x - n * _LN2_HI) - n * _LN2_LO
    p = 1.0 + r * (1.0 + r * (1.0 / 2 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120 + r * (
        1.0 / 720 + r * (1.0 / 5040 + r * (1.0 / 40320 + r * (1.0 / 362880 + r * (
            1.0 / 3628800 + r * (1.0 / 39916800 + r * (1.0 / 479001600))))))))))))
    return p * _bits_as_float((_float_as_bits(shifted) + 1023) << 52)


@njit(inline="always")
def _exp_pair(x):
    """(e^x, e^-x) for -345 <= x <= 0 from one range reduction: x = n ln 2 + r,
    e^{+-r} = C(r^2) +- r S(r^2) (the even and odd terms of _exp_nonpositive's series)."""
    x = x if x > -345.0 else -345.0
    x = x if x < 0.0 else 0.0
    shifted = x * _INV_LN2 + _ROUNDING_SHIFT
    n = shifted - _ROUNDING_SHIFT
    r = (x - n * _LN2_HI) - n * _LN2_LO
    r2 = r * r
    even = 1.0 + r2 * (1.0 / 2 + r2 * (1.0 / 24 + r2 * (1.0 / 720 + r2 * (1.0 / 40320 + r2 * (
        1.0 / 3628800 + r2 * (1.0 / 479001600))))))
    odd = r * (1.0 + r2 * (1.0 / 6 + r2 * (1.0 / 120 + r2 * (1.0 / 5040 + r2 * (
        1.0 / 362880 + r2 * (1.0 / 39916800))))))
    bits = _float_as_bits(shifted)
    return ((even + odd) * _bits_as_float((bits + 1023) << 52),
            (even - odd) * _bits_as_float((1023 - bits) << 52))


@cached_njit(refcounts=False, fastmath={"contract"})
def cosine_series(t, omega, phase, out):
    """out_m = cos(omega_m t + phi_m) for the M terms of a gust series, in one vectorised
    pass; out (>= M,)."""
    for m in range(omega.shape[0]):
        _, out[m] = _sincos(omega[m] * t + phase[m])


@cached_njit(refcounts=False, fastmath={"contract"})
def cosine_sum(t, amplitude, omega, phase, scratch):
    """sum_m a_m cos(omega_m t + phi_m) over M terms (a gust series); scratch (>= M,).

    The cosines are taken first (cosine_series), then summed in eight interleaved partial
    sums: a single running sum is one chain of dependent additions, eight times slower."""
    cosine_series(t, omega, phase, scratch)
    return dot(amplitude, scratch, amplitude.shape[0])


@njit(inline="always")
def dot(a, b, n):
    """sum_i a_i b_i over the first n, in eight interleaved partial sums (see cosine_sum)."""
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
    i = 0
    while i + 8 <= n:
        s0 += a[i] * b[i]
        s1 += a[i + 1] * b[i + 1]
        s2 += a[i + 2] * b[i + 2]
        s3 += a[i + 3] * b[i + 3]
        s4 += a[i + 4] * b[i + 4]
        s5 += a[i + 5] * b[i + 5]
        s6 += a[i + 6] * b[i + 6]
        s7 += a[i + 7] * b[i + 7]
        i += 8
    while i < n:
        s0 += a[i] * b[i]
        i += 1
    return ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7))


@cached_njit(fastmath={"contract"})
def elevation_kernel(x, y, t, amp, omega, kx, ky, phase, out):
    """zeta_i = sum_j a_j sin(omega_j t - kx_j x_i - ky_j y_i - eps_j), into out (N,)."""
    n = x.shape[0]
    for i in range(n):
        out[i] = 0.0
    for j in range(amp.shape[0]):
        wt = omega[j] * t - phase[j]
        a, kxj, kyj = amp[j], kx[j], ky[j]
        for i in range(n):
            s, _ = _sincos(wt - kxj * x[i] - kyj * y[i])
            out[i] += a * s


# rows of kinematics_kernel's waves (K components) and out (N points)
WAVE_ROWS = ("amplitude", "omega", "kx", "ky", "wavenumber", "phase")
KINEMATICS_ROWS = ("zeta", "u", "v", "w", "du_dt", "dv_dt", "dw_dt", "p_dyn")


def kinematics_scratch(components: int, points: int) -> np.ndarray:
    """The working space of kinematics_kernel for K components at N points."""
    return np.empty((4 * components + 4, points))


@cached_njit(refcounts=False, fastmath={"contract"})
def kinematics_kernel(points, t, waves, depth, wheeler, rho_g, out, scratch):
    """Surface elevation and particle kinematics at N points, summed over K components.

    With q = omega t - k.x - eps, P = e^{k z'}, Q = e^{-k (z' + 2h)} (Q = 0 in deep water):
      cosh k(z'+h)/sinh kh = (P + Q)/(1 - e^{-2kh}),  sinh k(z'+h)/sinh kh = (P - Q)/(1 - e^{-2kh}),
      cosh k(z'+h)/cosh kh = (P + Q)/(1 + e^{-2kh}),
    forms that neither overflow for large kh nor lose accuracy in shallow water, and
      u_h = a w cosh/sinh sin q (kx, ky)/k      u_z = a w sinh/sinh cos q
      du_h/dt = a w^2 cosh/sinh cos q (kx, ky)/k  du_z/dt = -a w^2 sinh/sinh sin q
      p_dyn = rho g a cosh/cosh sin q
    (Faltinsen 1990, Sea Loads, Table 2.1, with z up and the phase of paper eq. 2).
    z' is the evaluation depth: Wheeler's z' = h (z - zeta)/(h + zeta) (z - zeta in deep
    water), or z' = min(z, 0) (vertical stretching). Points above the instantaneous surface
    or below the seabed get zero kinematics.

    Q is left out of a component where it cannot change P + Q: Q/P = e^{-2k(z'+h)} < e^{-40}
    at every point (far below half an ulp of P), or 2kh > 690 (P itself < e^{-345} at
    the seabed, where Q matters).

    The work is done in passes over the components, each an element-wise loop over the
    points that the compiler vectorises: the sines and cosines and the elevation (which the
    evaluation depth needs), then P and Q (both from one range reduction, _exp_pair), then
    the sums. One fused pass is 1.5 times slower.

    Shapes: points (N, 3); waves (6, K), the rows WAVE_ROWS (amplitude m, omega rad/s,
    kx, ky, k rad/m, phase rad); out (8, N), the rows KINEMATICS_ROWS: elevation zeta (m),
    velocity (3 rows, m/s), acceleration (3 rows, m/s^2), dynamic pressure (Pa);
    scratch (4 K + 4, N) (kinematics_scratch). depth = inf (m) for deep water.
    """
    amp, omega, kx, ky, k, phase = waves[0], waves[1], waves[2], waves[3], waves[4], waves[5]
    zeta, vel, acc, pres = out[0], out[1:4], out[4:7], out[7]
    n = points.shape[0]
    ncomp = amp.shape[0]
    sin_buf, cos_buf = scratch[:ncomp], scratch[ncomp:2 * ncomp]
    p_buf, q_buf = scratch[2 * ncomp:3 * ncomp], scratch[3 * ncomp:4 * ncomp]  # P, Q when wet
    x = scratch[4 * ncomp]  # contiguous copies: the strided (N, 3) reads would block vectorising
    y = scratch[4 * ncomp + 1]
    zeval = scratch[4 * ncomp + 2]
    wet = scratch[4 * ncomp + 3]
    for i in range(n):
        zeta[i] = 0.0
        x[i] = points[i, 0]
        y[i] = points[i, 1]
    for j in range(ncomp):
        wt = omega[j] * t - phase[j]
        a, kxj, kyj = amp[j], kx[j], ky[j]
        for i in range(n):
            s, c = _sincos(wt - kxj * x[i] - kyj * y[i])
            sin_buf[j, i] = s
            cos_buf[j, i] = c
            zeta[i] += a * s

    finite = math.isfinite(depth)
    lowest = 0.0  # the lowest evaluation depth of a wet point
    for i in range(n):
        z = points[i, 2]
        inside = z <= zeta[i] and (not finite or z >= -depth)
        wet[i] = 1.0 if inside else 0.0
        if wheeler:
            if finite:
                ze = depth * (z - zeta[i]) / (depth + zeta[i])
            else:
                ze = z - zeta[i]
        else:
            ze = z
        ze = min(ze, 0.0)
        zeval[i] = ze
        if inside:
            lowest = min(lowest, ze)
        pres[i] = 0.0
    vel[:, :] = 0.0
    acc[:, :] = 0.0

    for j in range(ncomp):
        kj = k[j]
        if finite and _q_counts(kj, lowest, depth):
            e2kh = _exp_nonpositive(-2.0 * kj * depth)
            for i in range(n):
                p_, q_ = _exp_pair(kj * zeval[i])
                p_buf[j, i] = p_ * wet[i]
                q_buf[j, i] = e2kh * q_ * wet[i]
        else:
            for i in range(n):
                p_buf[j, i] = _exp_nonpositive(kj * zeval[i]) * wet[i]

    for j in range(ncomp):
        a, w, kj = amp[j], omega[j], k[j]
        cx, cy = kx[j] / kj, ky[j] / kj
        alpha = beta = 1.0
        if finite:
            e2kh = _exp_nonpositive(-2.0 * kj * depth)
            alpha = 1.0 / (1.0 - e2kh)
            beta = 1.0 / (1.0 + e2kh)
        aw = a * w * alpha
        aw2 = aw * w
        apg = rho_g * a * beta
        if finite and _q_counts(kj, lowest, depth):
            for i in range(n):
                ch = p_buf[j, i] + q_buf[j, i]
                sh = p_buf[j, i] - q_buf[j, i]
                _accumulate(i, ch, sh, sin_buf[j, i], cos_buf[j, i], aw, aw2, apg, cx, cy,
                            vel, acc, pres)
        else:
            for i in range(n):
                ch = p_buf[j, i]
                _accumulate(i, ch, ch, sin_buf[j, i], cos_buf[j, i], aw, aw2, apg, cx, cy,
                            vel, acc, pres)


@njit(inline="always")
def _q_counts(k, lowest, depth):
    """Whether Q = e^{-k (z' + 2h)} can change P + Q at a point as deep as lowest (m, <= 0)
    (kinematics_kernel)."""
    return 2.0 * k * (lowest + depth) < 40.0 and 2.0 * k * depth < 690.0


@njit(inline="always")
def _accumulate(i, ch, sh, s, c, aw, aw2, apg, cx, cy, vel, acc, pres):
    """One component's velocity, acceleration and dynamic pressure added at point i."""
    uh = aw * ch * s
    ah = aw2 * ch * c
    vel[0, i] += uh * cx
    vel[1, i] += uh * cy
    vel[2, i] += aw * sh * c
    acc[0, i] += ah * cx
    acc[1, i] += ah * cy
    acc[2, i] -= aw2 * sh * s
    pres[i] += apg * ch * s
