"""Measured motion in: the CSV `simulate` writes, velocities and accelerations by zero-phase filtering.

Columns: `t`, `q_<joint>` and `tau_<joint>` for every joint, optionally
`qd_<joint>` and `qdd_<joint>`; other columns (energy, qref_*) are ignored.
Where velocities or accelerations are missing, q is low-pass filtered forward
and backward (Butterworth, SciPy's `filtfilt`: no phase lag) and
differentiated by central differences; τ goes through the same filter, so
that the torques and the states they are compared with see the same delay
(none) and the same attenuation ("parallel filtering"). The ends, where
filtfilt and the differences are least accurate, are cut off.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

MAX_ROWS = 2_000_000          # bounded work for any input file
FILTER_ORDER = 4


class DataError(ValueError):
    """Bad measurement data: the message names the file, the column or row, and the problem."""


@dataclass
class Motion:
    """Samples in time order: t (m,), q, qd, qdd, tau (m, n); how they were obtained."""
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    cutoff: float | None = None          # Hz, when filtered
    differentiated: bool = False
    filter: tuple | None = None          # (b, a) applied to τ: apply it to the regressor too
    keep: slice = field(default_factory=lambda: slice(None))   # samples kept after filtering the regressor

    def filtered(self, Y):
        """Y (m, ...) of the states with the filter τ went through, ends cut off."""
        if self.filter is None:
            return Y[self.keep]
        from scipy.signal import filtfilt
        return filtfilt(*self.filter, Y, axis=0)[self.keep]

    @property
    def samples(self):
        """(t, τ) of the samples kept."""
        return self.t[self.keep], self.tau[self.keep]


def read_csv(path, joint_names) -> dict:
    """{'t', 'q', 'qd'?, 'qdd'?, 'tau'} arrays from a CSV file; DataError naming what is wrong."""
    path = Path(path)
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip()
            lines = f.readlines(200 * MAX_ROWS)
    except FileNotFoundError:
        raise DataError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"{path}: cannot read: {exc}") from None
    columns = [c.strip() for c in header.split(",")]
    if len(lines) > MAX_ROWS:
        raise DataError(f"{path}: more than {MAX_ROWS} rows")
    index = {c: k for k, c in enumerate(columns)}
    needed = ["t"] + [f"q_{j}" for j in joint_names] + [f"tau_{j}" for j in joint_names]
    for c in needed:
        if c not in index:
            raise DataError(f"{path}: no column {c!r} (columns: {', '.join(columns[:12])}"
                            f"{', ...' if len(columns) > 12 else ''})")
    table = np.empty((len(lines), len(columns)))
    for r, line in enumerate(lines):
        cells = line.strip().split(",")
        if len(cells) != len(columns):
            if not line.strip():
                table = table[:r]
                break
            raise DataError(f"{path}: row {r + 2}: {len(cells)} values, the header has "
                            f"{len(columns)}")
        try:
            table[r] = [float(c) for c in cells]
        except ValueError:
            raise DataError(f"{path}: row {r + 2}: not a number in {line.strip()[:60]!r}") from None
    out = {"t": table[:, index["t"]]}
    for key in ("q", "qd", "qdd", "tau"):
        names = [f"{key}_{j}" for j in joint_names]
        if all(c in index for c in names):
            out[key] = table[:, [index[c] for c in names]]
    return _checked(out, str(path))


def _checked(data: dict, where: str) -> dict:
    t = np.asarray(data["t"], dtype=float).reshape(-1)
    if len(t) < 10:
        raise DataError(f"{where}: {len(t)} samples; identification needs many more")
    for key, value in data.items():
        if value is not None and not np.all(np.isfinite(value)):
            bad = int(np.argwhere(~np.isfinite(np.asarray(value)))[0][0])
            raise DataError(f"{where}: column {key}: row {bad + 2} is not a finite number")
    if np.any(np.diff(t) <= 0):
        raise DataError(f"{where}: column t: times must increase strictly "
                        f"(row {int(np.argmax(np.diff(t) <= 0)) + 3})")
    return data


def motion_from(data, joint_names, cutoff: float | None = None) -> Motion:
    """A Motion from a dict of arrays, a SimulationResult or a CSV path."""
    if isinstance(data, (str, Path)):
        data = read_csv(data, joint_names)
    elif not isinstance(data, dict):               # a SimulationResult or alike
        data = {k: getattr(data, k) for k in ("t", "q", "qd", "qdd", "tau")
                if getattr(data, k, None) is not None}
        data = _checked(data, "<data>")
    else:
        data = _checked(data, "<data>")
    t = np.asarray(data["t"], float)
    q = np.asarray(data["q"], float)
    tau = np.asarray(data["tau"], float)
    n = len(joint_names)
    for key, arr in (("q", q), ("tau", tau)):
        if arr.shape != (len(t), n):
            raise DataError(f"<data>: {key} has shape {arr.shape}, expected ({len(t)}, {n})")
    qd, qdd = data.get("qd"), data.get("qdd")
    if qd is not None and qdd is not None and cutoff is None:
        return Motion(t, q, np.asarray(qd, float), np.asarray(qdd, float), tau)
    return differentiate(t, q, tau, cutoff)


def choose_cutoff(t: np.ndarray, q: np.ndarray) -> float:
    """Five times the frequency below which 99.9 % of the motion's power lies (any joint),
    kept under 40 % of the sampling rate."""
    fs = 1.0 / np.median(np.diff(t))
    x = q - q.mean(axis=0)
    power = np.abs(np.fft.rfft(x * np.hanning(len(t))[:, None], axis=0)) ** 2
    freqs = np.fft.rfftfreq(len(t), 1.0 / fs)
    cumulative = np.cumsum(power, axis=0) / np.maximum(power.sum(axis=0), 1e-300)
    f_signal = max(freqs[min(int(np.searchsorted(cumulative[:, j], 0.999)), len(freqs) - 1)]
                   for j in range(q.shape[1]))
    return float(min(max(5.0 * f_signal, 2.0 * freqs[1] if len(freqs) > 1 else 1.0), 0.4 * fs))


def differentiate(t, q, tau, cutoff: float | None = None) -> Motion:
    """q̇, q̈ from q by zero-phase low-pass filtering and central differences; τ filtered alike."""
    from scipy.signal import butter, filtfilt
    dt = np.diff(t)
    if np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean() + 1e-12:
        raise DataError("<data>: column t: differentiating needs uniform sampling "
                        "(or give qd_ and qdd_ columns)")
    fs = 1.0 / dt.mean()
    if cutoff is None:
        cutoff = choose_cutoff(t, q)
    if not 0 < cutoff < fs / 2:
        raise DataError(f"--cutoff {cutoff:g} Hz: must lie between 0 and half the sampling "
                        f"rate ({fs / 2:g} Hz)")
    b, a = butter(FILTER_ORDER, cutoff / (fs / 2))
    edge = int(np.ceil(3 * fs / cutoff)) + 2         # a few time constants of the filter
    if len(t) <= 2 * edge + 10:
        raise DataError(f"<data>: {len(t)} samples are too few for a {cutoff:g} Hz filter at "
                        f"{fs:g} Hz")
    qf = filtfilt(b, a, q, axis=0)
    tf = filtfilt(b, a, tau, axis=0)
    qd = np.gradient(qf, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    return Motion(t, qf, qd, qdd, tf, cutoff=float(cutoff), differentiated=True,
                  filter=(b, a), keep=slice(edge, len(t) - edge))


__all__ = ["DataError", "Motion", "read_csv", "motion_from", "differentiate", "choose_cutoff"]
