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
sharp transient. (A veto on the low-passed magnitude was tried and lost taps.)

Transient mode (the default): the accelerometer *vector* through ``tr_stages`` first-order high-pass
stages at ``tr_cutoff`` (each stage ``y = x - lp(x)``), per axis; the envelope of its magnitude
``e_t = e_{t-1} (1 - b) + 427 dt |y_t|`` (``b = dt / (tr_tau + dt)``, so the score does not depend on the
rate); minus ``tr_band_gain`` times the same envelope of the motion band (two stages at
``tr_band_cutoff`` minus the transient part: what fast arm and wrist motion leave between the two
corners). Threshold ``tr_threshold + tr_adapt_gain x`` the 1 s low-pass of the (non-negative) score.
The vector keeps a transient whatever its direction relative to gravity, where ``|a|`` sees only its
projection; the stages cut the 5-20 Hz content of wrist flicks and fast reaches that a first-order
high-pass of ``|a|`` lets through. See docs/fusion.md for the measured comparison and the chosen default.

The streaming :class:`PinchDetector` (scalar kernels) and the batch :func:`detect_pinches` (numpy lanes
over B streams) evaluate the same expressions; decisions and scores are identical.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge._types import F64, Lane, Mask
from hoov_edge.fusion import native as _native
from hoov_edge.fusion.lanes import VECTOR, Ops

PAPER_RATE = 427.0  # Hz at which D and the threshold were defined
GRAVITY = 9.80665


MODES = ("reference", "gated", "transient")
#: the transient mode needs the stream's Nyquist frequency at least 5/3 of its stages' corner (60 Hz: a
#: stream of >= 200 Hz; the LSM6DSOX band at 417 Hz and BROAD's 286 Hz pass, a watch's 100 Hz does not)
TRANSIENT_MIN_RATE_PER_HZ = 10.0 / 3.0
MAX_STAGES = 6  # transient mode: most high-pass stages (the compiled kernel's state has room for these)


@dataclass(frozen=True)
class PinchConfig:
    mode: str = "transient"  # "reference" | "gated" | "transient"
    decay: float = 1.07  # D per sample at PAPER_RATE
    threshold: float = 4.9  # m/s^2
    refractory: float = 0.150  # s
    # gated mode's three settings: chosen by `hoov-edge pinch-eval --loo` (docs/fusion.md)
    hp_cutoff: float = 15.0  # Hz, gated mode: high-pass of |a| before differencing
    gated_threshold: float = 6.0  # m/s^2, base threshold of the gated score
    adapt_gain: float = 3.0  # gated mode: threshold += adapt_gain * (score low-passed over adapt_tau)
    adapt_tau: float = 1.0  # s
    # transient mode's settings: chosen by `hoov-edge pinch-eval --loo --mode transient` (docs/fusion.md)
    tr_cutoff: float = 60.0  # Hz, corner of each high-pass stage
    tr_stages: int = 5  # first-order stages (1 .. MAX_STAGES)
    tr_tau: float = 0.010  # s, envelope time constant
    tr_band_cutoff: float = 8.0  # Hz, lower corner of the motion band
    tr_band_gain: float = 0.0  # score -= gain x the motion band's envelope
    tr_threshold: float = 0.75  # m/s^2 (envelope units: 427 dt |y| summed with leak b)
    tr_adapt_gain: float = 3.0  # threshold += gain x (score low-passed over adapt_tau)

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"PinchConfig.mode must be one of {MODES}, not {self.mode!r}")
        if not (isinstance(self.tr_stages, int) and 1 <= self.tr_stages <= MAX_STAGES):
            raise ValueError(f"PinchConfig.tr_stages must be an int in 1..{MAX_STAGES}: {self.tr_stages!r}")
        for k in ("tr_cutoff", "tr_tau", "tr_band_cutoff", "hp_cutoff", "adapt_tau"):
            v = getattr(self, k)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"PinchConfig.{k} must be finite and > 0, not {v!r}")

    def with_mode(self, mode: str) -> PinchConfig:
        return replace(self, mode=mode)


def rate_warning(cfg: PinchConfig, rate_hz: float) -> str | None:
    """Why ``cfg`` cannot detect pinches in a stream sampled at ``rate_hz`` (None: it can)."""
    need = TRANSIENT_MIN_RATE_PER_HZ * cfg.tr_cutoff
    if cfg.mode != "transient" or not rate_hz < need:
        return None
    return (
        f"the wristband samples at {rate_hz:.0f} Hz: the transient pinch detector's {cfg.tr_cutoff:g} Hz "
        f"stages need >= {need:.0f} Hz and will miss pinches; use the gated mode (hoov-edge run "
        "--pinch-mode gated)"
    )


class PinchState:
    __slots__ = (
        "armed", "band", "c", "clp", "e_band", "e_hf", "hf", "init",
        "lp_hp", "m_prev", "t", "t_event", "x_prev",
    )  # fmt: skip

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
        # transient mode: the low-pass state of high-pass stage k, axis i at [3 k + i] (MAX_STAGES stages),
        # of the motion band's two stages, and the two envelopes
        self.hf: tuple[Lane, ...] = (0.0,) * (3 * MAX_STAGES)
        self.band: tuple[Lane, ...] = (0.0,) * 6
        self.e_hf: Lane = 0.0
        self.e_band: Lane = 0.0


def _pinch_step(s: PinchState, t: Lane, m: Lane, cfg: PinchConfig, ops: Ops) -> tuple[PinchState, Lane, Mask]:
    """One sample of ``|a|`` (m/s^2) at time ``t``: returns (state, score, event). Vector lanes."""
    if not ops.vector:
        c, ev, _ = _pinch_scalar(s, t, m, cfg)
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


def _pinch_scalar(
    s: PinchState, t: float, m: float, cfg: PinchConfig, inhibit: bool = False
) -> tuple[float, bool, bool]:
    """Scalar form of :func:`_pinch_step` (same arithmetic; ``s`` updated in place); ``inhibit``: no event
    on this sample (see :func:`_fire`)."""
    if not (math.isfinite(t) and math.isfinite(m)) or (s.init and not t > s.t):
        return s.c, False, False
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
    clp = s.clp if inhibit else s.clp + a_lp * (s.c - s.clp)  # a knock is not motion energy
    if cfg.mode == "reference":
        th = cfg.threshold
    else:
        th = cfg.gated_threshold + cfg.adapt_gain * clp
    s.m_prev, s.x_prev, s.lp_hp = m, x, lp_hp
    return _fire(s, t, c, clp, th, cfg.refractory, inhibit)


def _fire(
    s: PinchState, t: float, c: float, clp: float, th: float, refractory: float, inhibit: bool
) -> tuple[float, bool, bool]:
    """Every mode's end of a sample: score ``c`` against threshold ``th``, the refractory period and the
    re-arming (a transient above the threshold is consumed, fired, refractory or inhibited); stores
    ``c``, ``clp`` and ``t``. Returns (score, event, suppressed: an event ``inhibit`` held back). While
    inhibited, the callers also hold ``clp``: the band's knock does not raise the adaptive threshold."""
    above = c > th
    cand = above and s.armed and t - s.t_event >= refractory
    ev = cand and not inhibit
    s.c, s.clp, s.t, s.init = c, clp, t, True
    if ev:
        s.t_event = t
    s.armed = not above
    return c, ev, cand and inhibit


def _transient_scalar(
    s: PinchState, t: float, a: tuple, cfg: PinchConfig, inhibit: bool = False
) -> tuple[float, bool, bool]:
    """One accelerometer sample (m/s^2 3-tuple) of the transient mode; ``s`` updated in place."""
    ax, ay, az = a
    m = math.sqrt(ax * ax + ay * ay + az * az)
    if not (math.isfinite(t) and math.isfinite(m)) or (s.init and not t > s.t):
        return s.c, False, False
    n = cfg.tr_stages
    hf, band = list(s.hf), list(s.band)
    if s.init:
        dt = t - s.t
        if not dt <= 0.1:
            dt = 0.1
        a_h, a_b, b_env, a_lp = _tr_coeffs(cfg.tr_cutoff, cfg.tr_band_cutoff, cfg.tr_tau, cfg.adapt_tau, dt)
        w = PAPER_RATE * dt
        yh, yb = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        for i, x0 in enumerate((ax, ay, az)):
            x = x0
            for k in range(n):
                j = 3 * k + i
                hf[j] = hf[j] + a_h * (x - hf[j])
                x = x - hf[j]
            yh[i] = x
            x = x0
            for k in range(2):
                j = 3 * k + i
                band[j] = band[j] + a_b * (x - band[j])
                x = x - band[j]
            yb[i] = x - yh[i]
        nh = math.sqrt(yh[0] * yh[0] + yh[1] * yh[1] + yh[2] * yh[2])
        nb = math.sqrt(yb[0] * yb[0] + yb[1] * yb[1] + yb[2] * yb[2])
        e_hf = s.e_hf * (1.0 - b_env) + w * nh
        e_band = s.e_band * (1.0 - b_env) + w * nb
    else:
        dt = 1.0 / PAPER_RATE
        a_lp = dt / (cfg.adapt_tau + dt)
        hf[0:3] = [ax, ay, az]  # the first stage starts at the first sample: every output starts at 0
        band[0:3] = [ax, ay, az]
        e_hf = e_band = 0.0
    c = e_hf - cfg.tr_band_gain * e_band
    prev = s.c if s.c > 0.0 else 0.0
    clp = s.clp if inhibit else s.clp + a_lp * (prev - s.clp)  # a knock is not motion energy
    s.hf, s.band, s.e_hf, s.e_band, s.m_prev = tuple(hf), tuple(band), e_hf, e_band, m
    return _fire(s, t, c, clp, cfg.tr_threshold + cfg.tr_adapt_gain * clp, cfg.refractory, inhibit)


def _transient_step(
    s: PinchState, t: F64, a: F64, cfg: PinchConfig
) -> tuple[PinchState, F64, NDArray[np.bool_]]:
    """:func:`_transient_scalar` on B streams at once: ``t`` (B,), ``a`` (B, 3); the same expressions."""
    ax, ay, az = a[:, 0], a[:, 1], a[:, 2]
    m = np.sqrt(ax * ax + ay * ay + az * az)
    ok = np.isfinite(t) & np.isfinite(m) & (~s.init | (t > s.t))
    init = np.asarray(s.init, bool)
    dt = np.where(init, t - s.t, 1.0 / PAPER_RATE)
    dt = np.where(dt <= 0.1, dt, 0.1)
    a_h, a_b = _alpha(cfg.tr_cutoff, dt), _alpha(cfg.tr_band_cutoff, dt)
    b_env = dt / (cfg.tr_tau + dt)
    a_lp = dt / (cfg.adapt_tau + dt)
    w = PAPER_RATE * dt
    n = cfg.tr_stages
    hf, band = list(s.hf), list(s.band)
    yh, yb = [], []
    for i, x0 in enumerate((ax, ay, az)):
        x = x0
        for k in range(n):
            j = 3 * k + i
            start = x0 if k == 0 else 0.0
            hf[j] = np.where(init, hf[j] + a_h * (x - hf[j]), start)
            x = x - hf[j]
        yh.append(x)
        x = x0
        for k in range(2):
            j = 3 * k + i
            start = x0 if k == 0 else 0.0
            band[j] = np.where(init, band[j] + a_b * (x - band[j]), start)
            x = x - band[j]
        yb.append(x - yh[i])
    nh = np.sqrt(yh[0] * yh[0] + yh[1] * yh[1] + yh[2] * yh[2])
    nb = np.sqrt(yb[0] * yb[0] + yb[1] * yb[1] + yb[2] * yb[2])
    e_hf = np.where(init, s.e_hf * (1.0 - b_env) + w * nh, 0.0)
    e_band = np.where(init, s.e_band * (1.0 - b_env) + w * nb, 0.0)
    c = e_hf - cfg.tr_band_gain * e_band
    prev = np.where(s.c > 0.0, s.c, 0.0)
    clp = s.clp + a_lp * (prev - s.clp)
    above = c > cfg.tr_threshold + cfg.tr_adapt_gain * clp
    ev = above & s.armed & (t - s.t_event >= cfg.refractory) & ok
    out = PinchState()
    out.hf = tuple(np.where(ok, h1, h0) for h1, h0 in zip(hf, s.hf, strict=True))
    out.band = tuple(np.where(ok, b1, b0) for b1, b0 in zip(band, s.band, strict=True))
    out.e_hf = np.where(ok, e_hf, s.e_hf)
    out.e_band = np.where(ok, e_band, s.e_band)
    out.c = np.where(ok, c, s.c)
    out.clp = np.where(ok, clp, s.clp)
    out.m_prev = np.where(ok, m, s.m_prev)
    out.x_prev, out.lp_hp = s.x_prev, s.lp_hp
    out.t = np.where(ok, t, s.t)
    out.t_event = np.where(ev, t, s.t_event)
    out.armed = np.where(ok, ~above, s.armed)
    out.init = s.init | ok
    return out, out.c, ev


@functools.lru_cache(maxsize=1024)
def _tr_coeffs(
    fc: float, fb: float, tau: float, adapt_tau: float, dt: float
) -> tuple[float, float, float, float]:
    """Per-``dt`` factors of the transient step (stage alpha, band alpha, envelope leak, adaptive alpha),
    memoised as :func:`_coeffs`."""
    return _alpha(fc, dt), _alpha(fb, dt), dt / (tau + dt), dt / (adapt_tau + dt)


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
_NATIVE_FIELDS = (
    "c", "clp", "m_prev", "x_prev", "lp_hp", "t", "t_event", "armed", "init", "e_hf", "e_band", "hf", "band"
)  # fmt: skip
_MODE_CODE = {"gated": 0.0, "reference": 1.0, "transient": 2.0}


def native_config(cfg: PinchConfig) -> tuple[float, ...]:
    """``PinchConfig`` as ``_ckernels.Pinch`` takes it: the per-``dt`` factors' constants from the
    functions ``_leak`` / ``_alpha`` use."""
    return (
        _MODE_CODE[cfg.mode],
        _leak_rate(cfg.decay),
        _lp_tau(cfg.hp_cutoff),
        float(cfg.adapt_tau),
        float(cfg.threshold),
        float(cfg.gated_threshold),
        float(cfg.adapt_gain),
        float(cfg.refractory),
        1.0 / PAPER_RATE,
        _lp_tau(cfg.tr_cutoff),
        _lp_tau(cfg.tr_band_cutoff),
        float(cfg.tr_tau),
        float(cfg.tr_band_gain),
        float(cfg.tr_threshold),
        float(cfg.tr_adapt_gain),
        float(cfg.tr_stages),
        PAPER_RATE,
    )


class PinchDetector(_native.CompiledBacked):
    """Streaming detector: ``push(t, acc) -> (score, event)``; events are counted in ``events``.

    ``native`` (default): the compiled kernel where :func:`hoov_edge.fusion.native.kernels` offers it (the
    same floats); False keeps the Python kernel. ``state`` reads and writes the :class:`PinchState`
    (compiled: reading gives a copy; assign it back to change the detector)."""

    def __init__(self, config: PinchConfig | None = None, native: bool = True) -> None:
        self.config = config or PinchConfig()
        self._vector_mode = self.config.mode == "transient"
        self._state = PinchState()
        self._events = 0
        self._suppressed = 0
        self._inhibit = False
        self._attach_default(native)

    def attach(self, mod: ModuleType) -> None:
        """Continue on the compiled kernel of ``mod`` (state and counts carry over)."""
        c = mod.Pinch(native_config(self.config))
        c.load(*(getattr(self._state, k) for k in _NATIVE_FIELDS))
        c.events, c.suppressed, c.inhibit = self._events, self._suppressed, self._inhibit
        self._c = c

    def _python_state(self) -> dict[str, object]:
        return {"_state": self.state, "_events": self.events, "_suppressed": self.suppressed,
                "_inhibit": self.inhibit}  # fmt: skip

    @property
    def inhibit(self) -> bool:
        """True while the wristband's own actuator shakes the accelerometer (the IMU batches' flag
        ``HAPTIC_ACTIVE``): the score runs on, but no event fires (each one held back counts in
        :attr:`suppressed`), so a knock cannot confirm itself."""
        return self._inhibit if self._c is None else bool(self._c.inhibit)

    @inhibit.setter
    def inhibit(self, on: bool) -> None:
        if self._c is None:
            self._inhibit = bool(on)
        else:
            self._c.inhibit = bool(on)

    @property
    def suppressed(self) -> int:
        """Events held back by :attr:`inhibit`."""
        return self._suppressed if self._c is None else int(self._c.suppressed)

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
        """One sample from a float 3-tuple (m/s^2): the score of ``|a|`` (reference, gated) or of the vector
        (transient)."""
        if self._c is not None:
            return self._c.push_acc(t, acc)
        if self._vector_mode:
            c, ev, held = _transient_scalar(self._state, t, acc, self.config, self._inhibit)
            self._events += ev
            self._suppressed += held
            return c, ev
        return self.push_norm(t, math.sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]))

    def push_norm(self, t: float, m: float) -> tuple[float, bool]:
        """One sample of ``|a|`` (reference and gated modes; the transient mode needs the vector)."""
        if self._vector_mode:
            raise ValueError("the transient pinch mode takes the accelerometer vector: use push_acc")
        if self._c is not None:
            return self._c.push_norm(t, m)
        c, ev, held = _pinch_scalar(self._state, t, m, self.config, self._inhibit)
        self._events += ev
        self._suppressed += held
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
    vec = cfg.mode == "transient"  # the vector, else |a|
    x = np.asarray(acc, np.float64) if vec else acc_norm(acc)
    one = t.ndim == 1
    if one:
        t, x = t[None], x[None]
    if x.shape != ((*t.shape, 3) if vec else t.shape):
        raise ValueError(f"detect_pinches: t {t.shape} and acc {np.shape(acc)} do not match")
    bsz, n = t.shape
    score = np.zeros((bsz, n))
    event = np.zeros((bsz, n), bool)
    if bsz == 1:
        det = PinchDetector(cfg)
        tl, xl = t[0].tolist(), x[0].tolist()
        if vec:
            for i in range(n):
                score[0, i], event[0, i] = det.push_acc(tl[i], tuple(xl[i]))
        else:
            for i in range(n):
                score[0, i], event[0, i] = det.push_norm(tl[i], xl[i])
    else:
        s = PinchState()
        z = np.zeros(bsz)
        s.c, s.clp, s.m_prev, s.x_prev, s.lp_hp, s.t = z, z, z, z, z + GRAVITY, z
        s.t_event, s.armed, s.init = z - 1e9, np.ones(bsz, bool), np.zeros(bsz, bool)
        s.hf, s.band, s.e_hf, s.e_band = (z,) * (3 * MAX_STAGES), (z,) * 6, z, z
        for i in range(n):
            if vec:
                s, score[:, i], event[:, i] = _transient_step(s, t[:, i], x[:, i], cfg)
            else:
                s, score[:, i], event[:, i] = _pinch_step(s, t[:, i], x[:, i], cfg, VECTOR)
    return (score[0], event[0]) if one else (score, event)
