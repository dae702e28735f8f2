"""Pinch detector on the wrist accelerometer.

Reference mode (HOOV): ``c_t = c_{t-1} / D + | |a_t| - |a_{t-1}| |``, ``D = 1.07``, event when
``c_t > 4.9 m/s^2``. The paper's values are **per sample at 427 Hz**; at another rate ``fs`` the leak is
converted so that the decay per *second* stays the same: ``D_fs = D ** (427 / fs)`` (the summed term is a
total variation, which for smooth signals does not depend on the rate). Threshold unchanged.
Refractory: an event needs the score to rise above the threshold (from below) at least ``refractory`` s
(150 ms) after the previous event; a rise inside the refractory period is consumed without an event, so
one pinch (or a double tap within 150 ms) gives one event.

Gated mode: the same leaky score on the *high-passed* magnitude ``h_t = |a_t| - lp(|a|)_t`` (first-order
low-pass with cut-off ``hp_cutoff``): reach and arm motion live below a few Hz, a pinch/tap impact is a
sharp transient. (A veto on the low-passed magnitude was tried and lost taps.) See docs/fusion.md for
the measured comparison and the chosen default.

One kernel (:func:`_pinch_step` on :mod:`lanes` ops) for the streaming :class:`PinchDetector` and the
batch :func:`detect_pinches`; decisions are identical.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge._types import Lane, Mask
from hoov_edge.fusion import native as _native
from hoov_edge.fusion.lanes import VECTOR, Ops

PAPER_RATE = 427.0  # Hz at which D and the threshold were defined
GRAVITY = 9.80665


@dataclass(frozen=True)
class PinchConfig:
    mode: str = "gated"  # "reference" | "gated"
    decay: float = 1.07  # D per sample at PAPER_RATE
    threshold: float = 4.9  # m/s^2
    refractory: float = 0.150  # s
    # gated mode's three settings: chosen by `hoov-edge pinch-eval --loo` (docs/fusion.md)
    hp_cutoff: float = 15.0  # Hz, gated mode: high-pass of |a| before differencing
    gated_threshold: float = 6.0  # m/s^2, base threshold of the gated score
    adapt_gain: float = 3.0  # gated mode: threshold += adapt_gain * (score low-passed over adapt_tau)
    adapt_tau: float = 1.0  # s

    def with_mode(self, mode: str) -> PinchConfig:
        return replace(self, mode=mode)


class PinchState:
    __slots__ = ("armed", "c", "clp", "init", "lp_hp", "m_prev", "t", "t_event", "x_prev")

    def __init__(self) -> None:
        self.c: Lane = 0.0
        self.clp: Lane = 0.0  # slow low-pass of the score (adaptive threshold, gated mode)
        self.m_prev: Lane = 0.0
        self.x_prev: Lane = 0.0
        self.lp_hp: Lane = GRAVITY
        self.t: Lane = 0.0
        self.t_event: Lane = -1e9
        self.armed: Mask = True
        self.init: Mask = False


def _pinch_step(s: PinchState, t: Lane, m: Lane, cfg: PinchConfig, ops: Ops) -> tuple[PinchState, Lane, Mask]:
    """One sample of ``|a|`` (m/s^2) at time ``t``: returns (state, score, event). Vector lanes."""
    if not ops.vector:
        c, ev = _pinch_scalar(s, t, m, cfg)
        return s, c, ev
    ok = np.isfinite(t) & np.isfinite(m) & (~s.init | (t > s.t))
    m = np.where(ok, m, s.m_prev)
    t = np.where(ok, t, s.t + 1.0)
    dt = np.where(s.init, t - s.t, 1.0 / PAPER_RATE)
    dt = np.where(dt <= 0.1, dt, 0.1)
    leak = _leak(cfg.decay, dt)
    a_hp = _alpha(cfg.hp_cutoff, dt)
    lp_hp = np.where(s.init, s.lp_hp + a_hp * (m - s.lp_hp), m)
    x = m if cfg.mode == "reference" else m - lp_hp
    th = cfg.threshold if cfg.mode == "reference" else cfg.gated_threshold
    d = np.where(s.init, np.abs(x - s.x_prev), 0.0)
    c = s.c * leak + d
    clp = s.clp + (dt / (cfg.adapt_tau + dt)) * (s.c - s.clp)
    if cfg.mode != "reference":
        th = th + cfg.adapt_gain * clp
    above = c > th
    ev = above & s.armed & (t - s.t_event >= cfg.refractory) & ok
    out = PinchState()
    out.c = np.where(ok, c, s.c)
    out.clp = np.where(ok, clp, s.clp)
    out.m_prev = np.where(ok, m, s.m_prev)
    out.x_prev = np.where(ok, x, s.x_prev)
    out.lp_hp = np.where(ok, lp_hp, s.lp_hp)
    out.t = np.where(ok, t, s.t)
    out.t_event = np.where(ev, t, s.t_event)
    out.armed = np.where(ok, ~above, s.armed)
    out.init = s.init | ok
    return out, out.c, ev


def _pinch_scalar(s: PinchState, t: float, m: float, cfg: PinchConfig) -> tuple[float, bool]:
    """Scalar form of :func:`_pinch_step` (same arithmetic; ``s`` updated in place)."""
    if not (math.isfinite(t) and math.isfinite(m)) or (s.init and not t > s.t):
        return s.c, False
    if s.init:
        dt = t - s.t
        if not dt <= 0.1:
            dt = 0.1
        leak, a_hp, a_lp = _coeffs(cfg.decay, cfg.hp_cutoff, cfg.adapt_tau, dt)
        lp_hp = s.lp_hp + a_hp * (m - s.lp_hp)
        x = m if cfg.mode == "reference" else m - lp_hp
        d = abs(x - s.x_prev)
    else:
        dt = 1.0 / PAPER_RATE
        leak, _, a_lp = _coeffs(cfg.decay, cfg.hp_cutoff, cfg.adapt_tau, dt)
        lp_hp = m
        x = m if cfg.mode == "reference" else m - lp_hp
        d = 0.0
    c = s.c * leak + d
    clp = s.clp + a_lp * (s.c - s.clp)
    if cfg.mode == "reference":
        th = cfg.threshold
    else:
        th = cfg.gated_threshold + cfg.adapt_gain * clp
    above = c > th
    ev = above and s.armed and t - s.t_event >= cfg.refractory
    s.clp = clp
    s.c, s.m_prev, s.x_prev, s.lp_hp, s.t, s.init = c, m, x, lp_hp, t, True
    if ev:
        s.t_event = t
    s.armed = not above  # a transient above the threshold is consumed, fired or (refractory) not
    return c, ev


@functools.lru_cache(maxsize=1024)
def _coeffs(decay: float, hp_cutoff: float, adapt_tau: float, dt: float) -> tuple[float, float, float]:
    """Per-``dt`` factors of the scalar step (leak, high-pass alpha, adaptive low-pass alpha), memoised:
    a stream's sample spacing takes few distinct values, and a cached float is the very value computed."""
    return _leak(decay, dt), _alpha(hp_cutoff, dt), dt / (adapt_tau + dt)


def _leak_rate(decay: float) -> float:
    """``x / dt`` of :func:`_leak`: PAPER_RATE ln(D) / 16 per second (also the compiled kernel's constant)."""
    return PAPER_RATE * math.log(decay) / 16.0


def _lp_tau(fc: float) -> float:
    """Time constant (s) of the first-order low-pass with cut-off ``fc`` Hz (also the compiled kernel's)."""
    return 1.0 / (2.0 * math.pi * fc)


def _leak(decay: float, dt: Lane) -> Lane:
    """``(1/D) ** (PAPER_RATE * dt) = exp(-x)``, by the Taylor series of exp(-x/16) squared four times:
    only + and *, so float and array evaluation agree bit for bit (relative error < 1e-11 for dt <= 0.1 s)."""
    x = _leak_rate(decay) * dt
    e = 1.0 - x * (
        1.0
        - x
        / 2.0
        * (
            1.0
            - x
            / 3.0
            * (1.0 - x / 4.0 * (1.0 - x / 5.0 * (1.0 - x / 6.0 * (1.0 - x / 7.0 * (1.0 - x / 8.0)))))
        )
    )
    for _ in range(4):
        e = e * e
    return e


def _alpha(fc: float, dt: Lane) -> Lane:
    """First-order low-pass coefficient for cut-off ``fc`` Hz: dt / (tau + dt)."""
    tau = _lp_tau(fc)
    return dt / (tau + dt)


# PinchState's fields in the order of ``_ckernels.Pinch.export`` / ``load``
_NATIVE_FIELDS = ("c", "clp", "m_prev", "x_prev", "lp_hp", "t", "t_event", "armed", "init")


def native_config(cfg: PinchConfig) -> tuple[float, ...]:
    """``PinchConfig`` as ``_ckernels.Pinch`` takes it: the per-``dt`` factors' constants from the
    functions ``_leak`` / ``_alpha`` use."""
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


class PinchDetector(_native.CompiledBacked):
    """Streaming detector: ``push(t, acc) -> (score, event)``; events are counted in ``events``.

    ``native`` (default): the compiled kernel where :func:`hoov_edge.fusion.native.kernels` offers it (the
    same floats); False keeps the Python kernel. ``state`` reads and writes the :class:`PinchState`
    (compiled: reading gives a copy; assign it back to change the detector)."""

    def __init__(self, config: PinchConfig | None = None, native: bool = True) -> None:
        self.config = config or PinchConfig()
        if self.config.mode not in ("reference", "gated"):
            raise ValueError(f"PinchConfig.mode must be 'reference' or 'gated', not {self.config.mode!r}")
        self._state = PinchState()
        self._events = 0
        self._attach_default(native)

    def attach(self, mod: ModuleType) -> None:
        """Continue on the compiled kernel of ``mod`` (state and event count carry over)."""
        c = mod.Pinch(native_config(self.config))
        c.load(*(getattr(self._state, k) for k in _NATIVE_FIELDS))
        c.events = self._events
        self._c = c

    def _python_state(self) -> dict[str, object]:
        return {"_state": self.state, "_events": self.events}

    @property
    def state(self) -> PinchState:
        if self._c is None:
            return self._state
        s = PinchState()
        for k, v in zip(_NATIVE_FIELDS, self._c.export(), strict=True):
            setattr(s, k, v)
        return s

    @state.setter
    def state(self, s: PinchState) -> None:
        if self._c is None:
            self._state = s
        else:
            self._c.load(*(getattr(s, k) for k in _NATIVE_FIELDS))

    @property
    def events(self) -> int:
        return self._events if self._c is None else int(self._c.events)

    def push(self, t: float, acc: Iterable[float]) -> tuple[float, bool]:
        ax, ay, az = (float(v) for v in acc)
        return self.push_acc(float(t), (ax, ay, az))

    def push_acc(self, t: float, acc: tuple) -> tuple[float, bool]:
        """One sample from a float 3-tuple (m/s^2): the score of ``|a|``."""
        if self._c is not None:
            return self._c.push_acc(t, acc)
        return self.push_norm(t, math.sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]))

    def push_norm(self, t: float, m: float) -> tuple[float, bool]:
        if self._c is not None:
            return self._c.push_norm(t, m)
        c, ev = _pinch_scalar(self._state, t, m, self.config)
        if ev:
            self._events += 1
        return c, ev


def acc_norm(acc: ArrayLike) -> NDArray[np.float64]:
    """|a| with the same arithmetic as the streaming detector."""
    a = np.asarray(acc, np.float64)
    return np.sqrt(a[..., 0] * a[..., 0] + a[..., 1] * a[..., 1] + a[..., 2] * a[..., 2])


def detect_pinches(
    t: ArrayLike, acc: ArrayLike, config: PinchConfig | None = None
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Batch form over one stream (N,) or B streams (B, N): (score, event) arrays, equal to streaming."""
    cfg = config or PinchConfig()
    t = np.asarray(t, np.float64)
    m = acc_norm(acc)
    one = t.ndim == 1
    if one:
        t, m = t[None], m[None]
    if m.shape != t.shape:
        raise ValueError(f"detect_pinches: t {t.shape} and acc {np.shape(acc)} do not match")
    bsz, n = t.shape
    score = np.zeros((bsz, n))
    event = np.zeros((bsz, n), bool)
    if bsz == 1:
        det = PinchDetector(cfg)
        tl, ml = t[0].tolist(), m[0].tolist()
        for i in range(n):
            score[0, i], event[0, i] = det.push_norm(tl[i], ml[i])
    else:
        s = PinchState()
        z = np.zeros(bsz)
        s.c, s.clp, s.m_prev, s.x_prev, s.lp_hp, s.t = z, z, z, z, z + GRAVITY, z
        s.t_event, s.armed, s.init = z - 1e9, np.ones(bsz, bool), np.zeros(bsz, bool)
        for i in range(n):
            s, score[:, i], event[:, i] = _pinch_step(s, t[:, i], m[:, i], cfg, VECTOR)
    return (score[0], event[0]) if one else (score, event)
