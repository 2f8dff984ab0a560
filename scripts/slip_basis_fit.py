#!/usr/bin/env python3
"""Fit error of the slip basis of (L.3a), docs/ldv-filter.md.

A car's slip angle lags k a_lat through a first-order lag: fixed in time
(tau 0.05-0.5 s, (T.12)) or over a distance rolled (relaxation length L
0.3-1.5 m, tau = L / v, (T.12a)). The filter fits it with one set of gains,
for all speeds, on a direct term and lagged responses. For each true lag
this fits the frequency response by least squares over 0-4 rad/s and
2-15 m/s (weighted by v: the error is one of lateral velocity) and prints
the largest error in lateral velocity over the slip velocity at 10 m/s,
the worst over each kind of lag. Needs numpy.
"""
import numpy as np

W, V = np.meshgrid(np.linspace(0.0, 4.0, 81), np.linspace(2.0, 15.0, 27))


def lag(tau):
    return 1.0 / (1.0 + 1j * W * tau)


def fit_error(true, cols):
    a = np.stack([c.ravel() for c in cols], 1) * V.ravel()[:, None]
    b = true.ravel() * V.ravel()
    x, *_ = np.linalg.lstsq(np.vstack([a.real, a.imag]), np.concatenate([b.real, b.imag]), rcond=None)
    return np.abs(a @ x - b).max() / 10.0


def worst(time_lags, relax_m, t0, t_in=0.0, t_dir=0.0):
    """`t0`: added to the lags over distance; `t_in`: a low-pass before them;
    `t_dir`: a low-pass on the direct term."""
    cols = [lag(t_dir)] + [lag(t) for t in time_lags]
    cols += [lag(t_in) * lag(t0 + l / np.hypot(V, 1.0)) for l in relax_m]
    fixed = max(fit_error(lag(t), cols) for t in np.linspace(0.05, 0.5, 19))
    relax = max(fit_error(lag(l / V), cols) for l in np.linspace(0.3, 1.5, 13))
    return fixed, relax


for name, tl, rl, t0, t_in, t_dir in [
    ("time lags (0.18, 0.45) s alone", [0.18, 0.45], [], 0.0, 0.0, 0.0),
    ("+ L / v, L = 1.0 m", [0.18, 0.45], [1.0], 0.0, 0.0, 0.0),
    ("+ L / v, L = (0.5, 1.3) m", [0.18, 0.45], [0.5, 1.3], 0.0, 0.0, 0.0),
    ("+ 0.1 s + L / v, L = (0.7, 1.1) m", [0.18, 0.45], [0.7, 1.1], 0.1, 0.0, 0.0),
    ("+ LP 0.1 s, then L / v, L = (0.7, 1.1) m", [0.18, 0.45], [0.7, 1.1], 0.0, 0.1, 0.0),
    ("+ LP 0.15 s, then L / v, L = (0.7, 1.1) m (the code)", [0.18, 0.45], [0.7, 1.1], 0.0, 0.15, 0.0),
    ("  and the direct term through 0.03 s", [0.18, 0.45], [0.7, 1.1], 0.0, 0.15, 0.03),
    ("  and the direct term through 0.035 s", [0.18, 0.45], [0.7, 1.1], 0.0, 0.15, 0.035),
    ("  and the direct term through 0.05 s", [0.18, 0.45], [0.7, 1.1], 0.0, 0.15, 0.05),
    ("  and the direct term through 0.08 s", [0.18, 0.45], [0.7, 1.1], 0.0, 0.15, 0.08),
]:
    f, r = worst(tl, rl, t0, t_in, t_dir)
    print(f"{name:52s} fixed lags {100 * f:4.1f} %   relaxation {100 * r:4.1f} %")
