"""Spectral views of a response: the H1 transmissibility and the r.m.s. in a band.

:func:`transmissibility` estimates the frequency response from base to seat acceleration
from recorded histories (Welch segments of :func:`segment_length`), and :func:`band_rms`
is the r.m.s. of the part of a record inside a frequency band; they explain the
objectives of :mod:`seatmoo.metrics`, which re-exports every name of this module.

References
----------
Bendat, J. S. and Piersol, A. G., Random Data: Analysis and Measurement Procedures,
4th ed., Wiley, 2010 (single-input/single-output frequency response estimation).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy import signal

__all__ = [
    "SEGMENT_DURATION",
    "Transmissibility",
    "segment_length",
    "transmissibility",
    "band_rms",
]

#: Default length of a Welch segment [s]: 8 s resolves 0.125 Hz, four lines per 0.5 Hz,
#: the lower edge of the paper's excitation band.
SEGMENT_DURATION = 8.0


class Transmissibility(NamedTuple):
    """H1 estimate of a frequency response, from base to seat acceleration.

    Attributes
    ----------
    f : numpy.ndarray
        Frequency [Hz].
    H : numpy.ndarray
        Complex frequency response, seat over base acceleration [-].
    coherence : numpy.ndarray
        Magnitude-squared coherence between base and seat [-], in ``[0, 1]``.
    """

    f: np.ndarray
    H: np.ndarray
    coherence: np.ndarray


def segment_length(n_samples, fs, nperseg=None):
    """Welch segment length: ``nperseg`` if given, else :data:`SEGMENT_DURATION`.

    Parameters
    ----------
    n_samples : int
        Length of the record [samples].
    fs : float
        Sampling frequency [Hz].
    nperseg : int, optional
        Requested segment length [samples]; must be ``2 <= nperseg <= n_samples``.

    Returns
    -------
    int
        Segment length [samples]; by default ``SEGMENT_DURATION * fs``, or the whole record
        when it is shorter.

    Raises
    ------
    ValueError
        If ``nperseg`` is outside ``[2, n_samples]``.
    """
    if nperseg is None:
        return int(min(n_samples, round(SEGMENT_DURATION * fs)))
    if not 2 <= nperseg <= n_samples:
        raise ValueError(
            f"nperseg must lie between 2 and the record length ({n_samples} samples), "
            f"got {nperseg}"
        )
    return int(nperseg)


def transmissibility(base_acc, seat_acc, fs, nperseg=None):
    """H1 estimate of the acceleration transmissibility from base to seat.

    Parameters
    ----------
    base_acc : array_like
        Base (input) acceleration [m/s^2], 1-D.
    seat_acc : array_like
        Seat (output) acceleration [m/s^2], 1-D, same length.
    fs : float
        Sampling frequency [Hz].
    nperseg : int, optional
        Welch segment length [samples]; default from :func:`segment_length` (8 s).

    Returns
    -------
    Transmissibility
        ``(f, H, coherence)``.

    Notes
    -----
    ``H1 = P_xy / P_xx`` with ``x`` the base and ``y`` the seat acceleration, cross and
    auto spectra by Welch's method (Hann window, 50 % overlap). H1 is unbiased by noise on
    the output; read it where the coherence is close to 1.

    References
    ----------
    Bendat, J. S. and Piersol, A. G., Random Data: Analysis and Measurement Procedures,
    4th ed., Wiley, 2010 (single-input/single-output frequency response estimation).
    """
    base_acc, seat_acc = np.asarray(base_acc, float), np.asarray(seat_acc, float)
    if base_acc.shape != seat_acc.shape or base_acc.ndim != 1:
        raise ValueError(
            f"base_acc and seat_acc must be 1-D arrays of the same length, got shapes "
            f"{base_acc.shape} and {seat_acc.shape}"
        )
    nperseg = segment_length(base_acc.size, fs, nperseg)
    f, p_xx = signal.welch(base_acc, fs, nperseg=nperseg)
    _, p_xy = signal.csd(base_acc, seat_acc, fs, nperseg=nperseg)
    _, coherence = signal.coherence(base_acc, seat_acc, fs, nperseg=nperseg)
    with np.errstate(divide="ignore", invalid="ignore"):
        h1 = p_xy.astype(complex) / p_xx  # csd is real when x is y; H is always complex
    return Transmissibility(f, h1, coherence)


def band_rms(a, fs, band):
    """R.m.s. value of the part of a signal inside a frequency band.

    Parameters
    ----------
    a : array_like
        Signal, e.g. acceleration [m/s^2], 1-D.
    fs : float
        Sampling frequency [Hz].
    band : tuple of float
        ``(f_low, f_high)`` [Hz], ``0 <= f_low < f_high``; both edges included.

    Returns
    -------
    float
        Band r.m.s., in the unit of ``a``.

    Notes
    -----
    Computed from the one-sided periodogram of the whole record (FFT, rectangular window,
    no averaging): by Parseval's theorem the mean square is the sum of the line powers,
    ``|X_0|^2 / n^2`` for the DC line (and the Nyquist line of an even ``n``) and
    ``2 |X_k|^2 / n^2`` for the others; the band r.m.s. sums the lines with
    ``f_low <= f_k <= f_high``. Over ``(0, fs/2)`` it equals the r.m.s. of ``a``. Lines
    are ``fs / n`` apart, so a component between lines leaks into its neighbours.
    """
    a = np.asarray(a, dtype=float)
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
        raise ValueError("a must be a non-empty 1-D array of finite values")
    f_low, f_high = (float(x) for x in band)
    if not (0.0 <= f_low < f_high and math.isfinite(f_high)):
        raise ValueError(f"band must satisfy 0 <= f_low < f_high < inf [Hz], got {band}")
    n = a.size
    f = np.fft.rfftfreq(n, 1.0 / fs)
    power = 2.0 * np.abs(np.fft.rfft(a)) ** 2 / n**2
    power[0] /= 2.0
    if n % 2 == 0:
        power[-1] /= 2.0
    inside = (f >= f_low) & (f <= f_high)
    return float(np.sqrt(power[inside].sum()))
