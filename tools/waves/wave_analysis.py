#!/usr/bin/env python3
"""Wave-flume analysis of flumen's gauge files (docs/physics/waves.md 6.10): the measuring
window, the first-harmonic fit and zero-up-crossing heights, the phase speed from two
gauges and the Goda & Suzuki (1976) separation of incident and reflected waves.
The C++ regression tests carry the same analysis (tests/regression/wave_analysis.hpp)."""
import math

import numpy as np


def wave_number(omega, depth, g=9.81):
    k = omega * omega / g / math.tanh((omega * omega * depth / g) ** 0.75) ** (2 / 3)
    for _ in range(50):
        t = math.tanh(k * depth)
        step = (g * k * t - omega * omega) / (g * t + g * k * depth * (1 - t * t))
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def group_velocity(omega, k, depth):
    return omega / (2 * k) * (1 + 2 * k * depth / math.sinh(2 * k * depth))


def piston_ratio(kd):
    return 4 * math.sinh(kd) ** 2 / (math.sinh(2 * kd) + 2 * kd)


def flap_ratio(kd, hinge_fraction=0.0):
    l = hinge_fraction
    profile = math.sinh(kd) - (math.cosh(kd) - math.cosh(kd * l)) / (kd * (1 - l))
    return 4 * math.sinh(kd) / (math.sinh(2 * kd) + 2 * kd) * profile


def read_gauge(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1]


def window(t, eta, t0, t1):
    m = (t >= t0) & (t <= t1)
    return t[m], eta[m]


def harmonic_fit(t, eta, omega, harmonics=2):
    """Least squares eta = a + s t + sum_n (b_n cos n w t + c_n sin n w t); returns the
    complex amplitudes Z_n = b_n - i c_n (eta = Re Z e^{i n w t})."""
    cols = [np.ones_like(t), t - t.mean()]
    for n in range(1, harmonics + 1):
        cols += [np.cos(n * omega * t), np.sin(n * omega * t)]
    A = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(A, eta, rcond=None)
    return [complex(coef[2 * n], -coef[2 * n + 1]) for n in range(1, harmonics + 1)], coef[0]


def zero_up_crossing_heights(t, eta):
    """Crest-to-trough height of each wave between two zero-up-crossings of the
    detrended record."""
    e = eta - np.polyval(np.polyfit(t, eta, 1), t)
    up = np.where((e[:-1] < 0) & (e[1:] >= 0))[0]
    return np.array([e[a:b + 1].max() - e[a:b + 1].min() for a, b in zip(up[:-1], up[1:])])


def goda_suzuki(z1, z2, x1, x2, k):
    """Incident and reflected complex amplitudes from two gauges' first harmonics:
    Z(x) = a_I e^{-ikx} + a_R e^{ikx}."""
    M = np.array([[np.exp(-1j * k * x1), np.exp(1j * k * x1)],
                  [np.exp(-1j * k * x2), np.exp(1j * k * x2)]])
    a_i, a_r = np.linalg.solve(M, np.array([z1, z2]))
    return a_i, a_r


def measured_wave_number(z1, z2, x1, x2, k_theory):
    """k from the phase lag of the first harmonics of two gauges (incident wave
    Z ~ e^{-ikx}), on the 2 pi branch nearest the theory."""
    dphi = np.angle(z1) - np.angle(z2)
    dx = x2 - x1
    n = round((k_theory * dx - dphi) / (2 * math.pi))
    return (dphi + 2 * math.pi * n) / dx
