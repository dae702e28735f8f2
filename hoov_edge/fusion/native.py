"""The compiled per-sample kernels (``hoov_edge.fusion._ckernels``) and when they are used.

The live stream runs the fusion kernels once per IMU sample (427 Hz): on Python floats that is the larger
part of the runtime's CPU share. ``_ckernels.c`` is a line-by-line C transcription of the scalar kernels
(EKF step and orientation update, pinch score, head-pose spline, X row) with the same IEEE operations in
the same order and no fused multiply-add, so it gives the very same floats.

:func:`kernels` returns the module only if it was built (``pip install`` compiles it where a C compiler is
found; without one the package still installs and runs on the Python kernels), ``HOOV_EDGE_NATIVE`` is not
``0``, and it passes a self-check on first use: a built-in stream (rest, motion, gaps, saturation, NaNs,
orientation updates with and without a reset) through both forms, compared bit for bit. A compiler that
contracted ``a * b + c`` into an FMA would fail it; the Python kernels are then used and :func:`status`
says why. ``OrientationEKF``, ``PinchDetector`` and ``CausalHeadResampler`` pick the compiled form by
default (``native=False`` forces Python); their results do not depend on the choice.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import fields
from types import ModuleType
from typing import Any

from hoov_edge.compiled import CompiledExtension


def kernels() -> ModuleType | None:
    """The compiled kernel module, or None where the Python kernels are to be used."""
    return _EXT.module()  # (_EXT: below, after self_check)


def status() -> str:
    """One line: whether the compiled kernels are in use, and if not, why."""
    return _EXT.status()


class CompiledBacked:
    """Mixin of the objects whose per-sample kernel may run compiled: ``_c`` is the compiled object or
    None; ``attach(module)`` moves the current state onto it. Copies and pickles carry the Python state
    (:meth:`_python_state`) and attach again on arrival where the kernels are available there."""

    _c: Any
    _transient: tuple[str, ...] = ()  # instance attributes bound to the compiled object (not copied)

    def attach(self, mod: ModuleType) -> None:
        raise NotImplementedError

    @property
    def native(self) -> bool:
        """True while the compiled kernel does the work."""
        return self._c is not None

    def _can_attach(self, mod: ModuleType) -> bool:
        return True

    def _python_state(self) -> dict[str, Any]:
        """The attributes that hold the compiled object's state in Python form (for a copy)."""
        return {}

    def _attach_default(self, native: bool) -> None:
        self._c = None
        mod = kernels() if native else None
        if mod is not None and self._can_attach(mod):
            self.attach(mod)

    def __getstate__(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        for k in self._transient:
            d.pop(k, None)
        if self._c is not None:
            d.update(self._python_state())
            d["_c"] = True
        return d

    def __setstate__(self, d: dict[str, Any]) -> None:
        self.__dict__.update(d)
        self._attach_default(self._c is True)


def ekf_config(cfg: Any) -> tuple[float, ...]:
    """``EKFConfig`` as the flat tuple ``_ckernels.Ekf`` takes: its fields in order, then
    ``cos(reset_angle / 2)`` (``math.cos``, as ``_ori_update`` computes it)."""
    vals = [float(getattr(cfg, f.name)) for f in fields(cfg)]
    return (*vals, math.cos(0.5 * cfg.reset_angle))


def pinch_config(cfg: Any) -> tuple[float, ...]:
    """``PinchConfig`` as ``_ckernels.Pinch`` takes it: the per-``dt`` factors' constants from the
    functions ``pinch._leak`` / ``pinch._alpha`` use."""
    from hoov_edge.fusion.pinch import PAPER_RATE, _leak_rate, _lp_tau

    return (
        1.0 if cfg.mode == "reference" else 0.0,
        _leak_rate(cfg.decay),
        _lp_tau(cfg.hp_cutoff),
        float(cfg.adapt_tau),
        float(cfg.threshold),
        float(cfg.gated_threshold),
        float(cfg.adapt_gain),
        float(cfg.refractory),
        1.0 / PAPER_RATE,
    )


# ------------------------------------------------------------------------------------------ self-check
def _check_stream(n: int = 1400) -> list[tuple[float, tuple, tuple]]:
    """Deterministic IMU stream at ~427 Hz exercising every branch of the EKF and the pinch score."""
    out: list[tuple[float, tuple, tuple]] = []
    t = 0.0
    g = 9.80665
    for i in range(n):
        t += 1.0 / 427.0
        if i == 700:
            t += 0.25  # a gap (> max_dt)
        if i == 705:
            t -= 0.01  # a timestamp going backwards
        ph = 0.013 * i
        if i < 500:  # at rest (bias measured)
            gyro = (0.001, -0.002, 0.0015)
            acc = (0.02 * math.sin(ph), g, 0.01)
        else:  # motion, with a knock every 97 samples
            gyro = (1.5 * math.sin(ph), 0.8 * math.cos(1.7 * ph), 2.0 * math.sin(0.6 * ph))
            knock = 35.0 if i % 97 == 0 else 0.0
            acc = (3.0 * math.cos(ph) + knock, g + 2.0 * math.sin(2.1 * ph), 1.5 * math.sin(ph))
        if i == 900:
            gyro = (40.0, 0.0, 0.0)  # gyro saturation
        if i == 950:
            acc = (90.0, 0.0, 0.0)  # accelerometer saturation
        if i == 1000:
            acc = (math.nan, g, 0.0)
        if i == 1010:
            t_bad = math.inf
            out.append((t_bad, gyro, acc))
            continue
        out.append((t, gyro, acc))
    return out


def _head_frames() -> list[tuple[float, tuple, tuple]]:
    frames = []
    t = 0.0
    for i in range(140):
        t += 1.0 / 72.0 + (0.002 if i % 5 == 0 else 0.0)
        if i == 60:
            t += 0.3  # a gap (> max_gap)
        a = 0.02 * i
        q = (math.cos(a), 0.1 * math.sin(a), math.sin(a), 0.05)
        n = math.sqrt(sum(v * v for v in q))
        frames.append((t, (0.1 * math.sin(a), 1.6, -0.2 * a), tuple(v / n for v in q)))
    return frames


def self_check(mod: ModuleType) -> str:
    """Compare the compiled and the Python kernels on the built-in streams: '' or what differs."""
    from hoov_edge import geometry as g
    from hoov_edge.fusion import features as F
    from hoov_edge.fusion.ekf import EKFConfig, OrientationEKF
    from hoov_edge.fusion.pinch import PinchConfig, PinchDetector
    from hoov_edge.fusion.resample import CausalHeadResampler

    stream = _check_stream()
    cfg = EKFConfig()
    py, c = OrientationEKF(cfg, native=False), OrientationEKF(cfg, native=False)
    c.attach(mod)
    pins = []
    for mode in ("gated", "reference"):
        pc = PinchConfig(mode=mode)
        pp, cp = PinchDetector(pc, native=False), PinchDetector(pc, native=False)
        cp.attach(mod)
        pins.append((pp, cp))
    for i, (t, gyro, acc) in enumerate(stream):
        if py.step_lanes(t, gyro, acc) != c.step_lanes(t, gyro, acc):
            return f"EKF step differs at sample {i}"
        if i in (600, 800, 1200):  # orientation updates: small residual, then a reset (> 25 deg)
            a = 0.02 if i != 800 else 1.2
            qm = (math.cos(a), 0.0, math.sin(a), 0.0)
            py.ori_update_lanes(qm, 0.03)
            c.ori_update_lanes(qm, 0.03)
        for pp, cp in pins:
            if pp.push_acc(t, acc) != cp.push_acc(t, acc):
                return f"pinch score differs at sample {i}"
    if py.state.to_native() != c.state.to_native():
        return "EKF state differs at the end of the stream"
    if any(pp.events != cp.events for pp, cp in pins):
        return "pinch event counts differ"
    hp, hc = CausalHeadResampler(native=False), CausalHeadResampler(native=False)
    hc.attach(mod)
    frames = _head_frames()
    fr = F.handoff_frame((0.1, 1.6, 0.0), (0.9, 0.0, 0.4359, 0.0)).lanes()
    for j, (tf, p, q) in enumerate(frames):
        hp.push(tf, p, q)
        hc.push(tf, p, q)
        for k in range(8):
            tau = tf - 0.05 + 0.012 * k
            a, b = hp.query(tau), hc.query(tau)
            if a != b:
                return f"head spline differs after frame {j} at tau={tau!r}"
            t, gyro, acc = stream[(8 * j + k) % len(stream)]
            row = F.x_row_lanes(*fr, _finite(acc), _finite(gyro), a[0], a[1], q, (0.5, 0.5, 0.5, 0.5))
            if row != mod.x_row(*fr, acc, gyro, a[0], a[1], q, (0.5, 0.5, 0.5, 0.5)):
                return f"X row differs after frame {j}"
    for tau in (math.nan, -1.0, frames[-1][0] + 0.01, frames[-1][0] + 1.0):
        if hp.query(tau) != hc.query(tau):
            return f"head spline differs at tau={tau!r}"
    for (_, _, qa), (_, _, qb) in itertools.pairwise(frames):  # wrist = q_ekf * conj(q_mount)
        if g.lq_mul(qa, g.lq_conj(qb)) != mod.q_mul_conj(qa, qb):
            return "quaternion product differs"
    return ""


_EXT = CompiledExtension(
    "hoov_edge.fusion._ckernels", self_check, "compiled kernels in use (self-check passed)"
)


def _finite(v: tuple) -> tuple:
    return tuple(x if math.isfinite(x) else 0.0 for x in v)
