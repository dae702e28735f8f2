"""The compiled per-sample kernels (``hoov_edge.fusion._ckernels``) against the Python kernels, bit for bit.

Every comparison is on the IEEE bit patterns (so a -0.0 for a 0.0 fails too), on random streams that reach
the branches a recorded session may not: rest, gaps, saturation, non-finite values, timestamps going
backwards, orientation updates with and without a reset, head frames with gaps and buffer overflow.
"""

from __future__ import annotations

import itertools
import math
import struct
import types
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import check_extension_source, python_output

from hoov_edge.fusion import features as F
from hoov_edge.fusion import native
from hoov_edge.fusion.ekf import STAT_NAMES, EKFConfig, OrientationEKF
from hoov_edge.fusion.ekf import native_config as ekf_native_config
from hoov_edge.fusion.pinch import PinchConfig, PinchDetector
from hoov_edge.fusion.pipeline import FusionConfig, StreamingFusion
from hoov_edge.fusion.resample import CausalHeadResampler, ResampleConfig

MOD = native.kernels()


def _bits(v: object) -> bytes:
    """IEEE bit patterns of every float in a nested tuple / list (ints and bools as they are)."""
    out = bytearray()
    stack = [v]
    while stack:
        x = stack.pop()
        if isinstance(x, (tuple, list)):
            stack.extend(reversed(x))
        elif isinstance(x, bool) or x is None:
            out += repr(x).encode()
        elif isinstance(x, float):
            out += struct.pack("<d", x)
        elif isinstance(x, int):
            out += repr(x).encode() + b";"
        else:
            raise TypeError(type(x))
    return bytes(out)


def test_compiled_kernels_are_built_and_in_use() -> None:
    # CI installs with a C compiler: the module must be there and pass its self-check
    assert MOD is not None, native.status()
    assert native.status().startswith("compiled kernels in use")
    assert OrientationEKF().native and not OrientationEKF(native=False).native


def _random_imu(rng: np.random.Generator, n: int) -> list[tuple[float, tuple, tuple]]:
    t = 0.0
    out = []
    for i in range(n):
        mode = ("rest", "fast", "slow", "rest")[(i // 800) % 4]
        t += float(rng.choice([1.0 / 427.0, 1.0 / 400.0, 1.0 / 460.0]))
        r = rng.random() if mode != "rest" else 1.0  # rest stays clean (long enough to measure the bias)
        if r < 0.004:
            t += rng.uniform(0.1, 0.5)  # gap
        elif r < 0.008:
            t -= rng.uniform(0.003, 0.01)  # backwards
        s = {"rest": 0.002, "slow": 0.5, "fast": 6.0}[mode]
        gyro = tuple(float(v) for v in rng.normal(0.0, s, 3))
        acc = tuple(float(v) for v in rng.normal((0.0, 9.80665, 0.0), 0.05 + 3 * s / 6.0))
        r = rng.random() if mode != "rest" else 1.0
        if r < 0.01:
            acc = (float(rng.choice([1.0, -1.0]) * 80.0), acc[1], acc[2])  # accelerometer saturation
        elif r < 0.02:
            gyro = (gyro[0], 36.0, gyro[2])  # gyro saturation
        elif r < 0.025:
            acc = (acc[0], float(rng.choice([math.nan, math.inf])), acc[2])
        elif r < 0.027:
            gyro = (-math.inf, gyro[1], gyro[2])
        elif r < 0.03:
            acc = (acc[0] + float(rng.normal(0, 40.0)), acc[1], acc[2])  # knocks (pinch candidates)
        tt = t if rng.random() > 0.002 or mode == "rest" else float(rng.choice([math.nan, math.inf]))
        out.append((tt, gyro, acc))
    return out


def _rand_quat(rng: np.random.Generator) -> tuple:
    q = rng.normal(size=4)
    return tuple(float(v) for v in q / np.linalg.norm(q))


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built (checked by the test above)")
@pytest.mark.parametrize("seed", range(4))
def test_ekf_compiled_equals_python_on_random_streams(seed: int) -> None:
    rng = np.random.default_rng(seed)
    cfg = EKFConfig()
    if seed % 2:  # other parameters reach other branches (dynamic noise gain, tight gates, fast updates)
        cfg = replace(
            cfg, acc_dyn_gain=0.5, acc_rate_gain=0.01, innov_gate=0.01, update_interval=0.0, rest_min_t=0.3,
            bias_dyn_max=1.0, bias_rate_max=1.0, acc_tau_rest=0.5, acc_noise_rest=0.02, rest_fast_t=0.1,
        )  # fmt: skip
    if seed == 3:  # clipped samples left out of the gravity low-pass, and their neighbours too
        cfg = replace(cfg, acc_clip_in=0.0, clip_hold=0.02)
    py, c = OrientationEKF(cfg, native=False), OrientationEKF(cfg)
    assert c.native
    for i, (t, gyro, acc) in enumerate(_random_imu(rng, 3000)):
        assert _bits(py.step_lanes(t, gyro, acc)) == _bits(c.step_lanes(t, gyro, acc)), i
        if rng.random() < 0.03:  # orientation updates: near the state, far from it (reset), invalid
            r = rng.random()
            if r < 0.6:
                qm = tuple(float(v) for v in np.asarray(py.q_lanes) + rng.normal(0, 0.01, 4))
            elif r < 0.9:
                qm = _rand_quat(rng)
            else:
                qm = (math.nan, 0.0, 0.0, 1.0) if r < 0.95 else (0.0, 0.0, 0.0, 0.0)
            sigma = float(rng.choice([0.03, 0.001, -1.0, math.inf])) if rng.random() < 0.1 else 0.03
            py.ori_update_lanes(qm, sigma)
            c.ori_update_lanes(qm, sigma)
        if i % 500 == 0:
            assert _bits(py.state.to_native()) == _bits(c.state.to_native()), i
    assert _bits(py.state.to_native()) == _bits(c.state.to_native())
    assert py.stats == c.stats
    st = c.stats
    assert st["gaps"] and st["skipped_dt"] and st["skipped_nonfinite"] and st["rest"]
    assert st["gyro_saturated"] and st["acc_saturated"] and st["ori_updates"] and st["ori_rejected"]
    assert st["ori_resets"]
    if seed % 2:
        assert st["acc_innov_scaled"] and st["bias_frozen"]
    if seed == 3:
        assert st["acc_held"]


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_ekf_state_round_trip_continues_identically() -> None:
    rng = np.random.default_rng(7)
    stream = _random_imu(rng, 1200)
    py, c = OrientationEKF(native=False), OrientationEKF()
    for t, gyro, acc in stream[:600]:
        py.step_lanes(t, gyro, acc)
    c.state = py.state.copy()  # a Python state loaded into the compiled filter
    assert _bits(c.state.to_native()) == _bits(py.state.to_native())
    for t, gyro, acc in stream[600:]:
        assert _bits(py.step_lanes(t, gyro, acc)) == _bits(c.step_lanes(t, gyro, acc))
    assert np.array_equal(py.covariance, c.covariance) and np.array_equal(py.bias, c.bias)
    assert py.initialized and c.initialized
    late = OrientationEKF(native=False)  # attach() mid-stream carries the state over
    for t, gyro, acc in stream[:600]:
        late.step_lanes(t, gyro, acc)
    late.attach(MOD)
    ref = OrientationEKF(native=False)
    for t, gyro, acc in stream:
        q_ref = ref.step_lanes(t, gyro, acc)
    for t, gyro, acc in stream[600:]:
        q_late = late.step_lanes(t, gyro, acc)
    assert _bits(q_ref) == _bits(q_late)


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
@pytest.mark.parametrize("mode", ["gated", "reference", "transient"])
def test_pinch_compiled_equals_python(mode: str) -> None:
    rng = np.random.default_rng(3)
    cfg = PinchConfig(mode=mode)
    py, c = PinchDetector(cfg, native=False), PinchDetector(cfg)
    for t, _gyro, acc in _random_imu(rng, 4000):
        if rng.random() < 0.05:  # the band's actuator on / off (HAPTIC_ACTIVE)
            py.inhibit = c.inhibit = not py.inhibit
        assert py.inhibit == c.inhibit
        assert _bits(py.push_acc(t, acc)) == _bits(c.push_acc(t, acc))
        if mode == "transient":  # the vector only: a second sample 0.1 ms later
            a2 = tuple(float(v) for v in rng.normal(0.0, 6.0, 3))
            assert _bits(py.push_acc(t + 1e-4, a2)) == _bits(c.push_acc(t + 1e-4, a2))
            continue
        m = float(rng.normal(9.8, 3.0))
        assert _bits(py.push_norm(t + 1e-4, m)) == _bits(c.push_norm(t + 1e-4, m))
    assert py.events == c.events > 0 and py.suppressed == c.suppressed
    # (the paper's score stays above its threshold through this stream after the first event)
    assert py.suppressed > 0 or mode == "reference"
    ps, cs = py.state, c.state
    assert all(_bits(getattr(ps, k)) == _bits(getattr(cs, k)) for k in type(ps).__slots__)
    c.state = ps  # load a Python state, continue identically
    for t, _gyro, acc in _random_imu(rng, 500):
        assert _bits(py.push_acc(t, acc)) == _bits(c.push_acc(t, acc))


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_head_spline_compiled_equals_python() -> None:
    rng = np.random.default_rng(11)
    cfg = ResampleConfig(buffer=12)  # small buffer: frames drop off the front during the test
    py, c = CausalHeadResampler(cfg, native=False), CausalHeadResampler(cfg)
    assert _bits(py.query(0.0)) == _bits(c.query(0.0))  # no frame yet
    t = 0.0
    pushed = []
    for j in range(400):
        t += float(rng.choice([1 / 72, 1 / 90, 0.004]))
        if rng.random() < 0.03:
            t += float(rng.uniform(0.1, 0.4))  # a gap
        pos = tuple(float(v) for v in rng.normal(0, 1, 3))
        quat = tuple(float(v) for v in rng.normal(0, 1, 4))
        if rng.random() < 0.02:
            quat = (0.0, 0.0, 0.0, 0.0)  # refused by both
        if rng.random() < 0.02:
            t_push = t - 0.5  # not after the previous frame: refused
        else:
            t_push = t
        assert py.push(t_push, pos, quat) == c.push(t_push, pos, quat)
        pushed.append((t_push, pos, quat))
        for _ in range(6):
            tau = t + float(rng.uniform(-0.3, 0.12))
            assert _bits(py.query(tau)) == _bits(c.query(tau)), (j, tau)
    for tau in (math.nan, math.inf, -math.inf, t, t + 0.049, t + 0.051):
        assert _bits(py.query(tau)) == _bits(c.query(tau)), tau
    assert py.dropped == c.dropped > 0
    late = CausalHeadResampler(cfg, native=False)  # attach() after the frames: they carry over
    for frame in pushed:
        late.push(*frame)
    late.attach(MOD)
    taus = np.linspace(t - 0.3, t + 0.1, 50).tolist()
    assert all(_bits(late.query(tau)) == _bits(py.query(tau)) for tau in taus)


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_x_row_compiled_equals_python() -> None:
    rng = np.random.default_rng(5)
    from hoov_edge.fusion.pipeline import _x_row_py

    for _ in range(2000):
        fr = F.handoff_frame(rng.normal(0, 1, 3), _rand_quat(rng)).lanes()
        acc = tuple(float(v) for v in rng.normal(0, 10, 3))
        gyro = tuple(float(v) for v in rng.normal(0, 3, 3))
        if rng.random() < 0.1:
            acc = (math.nan, acc[1], acc[2])
        if rng.random() < 0.1:
            gyro = (gyro[0], gyro[1], -math.inf)
        hp = tuple(rng.normal(0, 1, 3).tolist())
        args = (*fr, acc, gyro, hp, _rand_quat(rng), _rand_quat(rng), _rand_quat(rng))
        assert _bits(_x_row_py(*args)) == _bits(MOD.x_row(*args))


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_streaming_fusion_compiled_equals_python_on_a_session() -> None:
    from hoov_edge.sim.generator import SimConfig, simulate_session

    s = simulate_session(21, SimConfig(duration=12.0))
    outs = []
    for nat in (False, True):
        sf = StreamingFusion(FusionConfig(), native=nat)
        res, rows = [], []
        hi = wi = 0
        tl, al, gl = s.imu.t.tolist(), s.imu.acc.tolist(), s.imu.gyro.tolist()
        for i in range(len(tl)):  # headset frames pushed as they become due (the live order)
            while hi < len(s.head.t) and s.head.t[hi] <= tl[i]:
                sf.push_head(s.head.t[hi], s.head.pos[hi], s.head.quat[hi])
                hi += 1
            while wi < len(s.hand.t) and s.hand.t[wi] <= tl[i]:
                sf.push_hand(s.hand.t[wi], s.hand.pos[wi], s.hand.quat[wi], bool(s.hand.tracked[wi]))
                wi += 1
            if i == len(tl) // 3:
                sf.begin_out_of_view()
                rows.append(sf.current_x().tobytes())
            if i == 2 * len(tl) // 3:
                sf.end_out_of_view()
            r = sf.push_imu(tl[i], al[i], gl[i])
            res.append((r.t, r.ekf_quat, r.wrist_quat, r.head_pos, r.head_quat, r.head_flag, r.hand_tracked,
                        r.pinch_score, r.pinch_event))  # fmt: skip
            if r.x is not None:
                rows.append(r.x.tobytes())
        outs.append((_bits(res), rows, sf.all_stats(), _bits(sf.history)))
    assert outs[0][0] == outs[1][0]
    assert outs[0][1] == outs[1][1] and len(outs[0][1]) > 1000
    assert outs[0][2] == outs[1][2] and outs[1][2]["orientation_updates"] > 0
    assert outs[0][3] == outs[1][3]


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_a_module_from_other_sources_is_refused() -> None:
    assert native._abi_check(MOD) == ""
    assert MOD.EKF_NCFG == len(ekf_native_config(EKFConfig()))
    assert MOD.EKF_NSTATS == len(STAT_NAMES)
    attrs = {k: getattr(MOD, k) for k in dir(MOD) if k != "ABI"}
    stale = types.SimpleNamespace(**attrs, ABI=native.KERNEL_ABI - 1)
    assert "other sources" in native._abi_check(stale)  # type: ignore[arg-type]


def test_native_imports_none_of_the_kernel_modules() -> None:
    # the kernels' modules import native; native imports none of them (no import cycle)
    src = Path(native.__file__).read_text()
    for mod in ("ekf", "pinch", "resample", "features", "pipeline", "mount"):
        assert f"hoov_edge.fusion.{mod}" not in src and f"import {mod}" not in src, mod


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_bad_arguments_raise_clear_errors() -> None:
    e = MOD.Ekf(ekf_native_config(EKFConfig()))
    with pytest.raises(ValueError, match="expected 3 values"):
        e.step(0.0, (1.0, 2.0), (0.0, 9.8, 0.0))
    with pytest.raises(TypeError, match="takes 3 arguments"):
        e.step(0.0, (1.0, 2.0, 3.0))
    with pytest.raises(TypeError):
        e.step(0.0, (1.0, "x", 3.0), (0.0, 9.8, 0.0))
    with pytest.raises(ValueError, match=f"expected {MOD.EKF_NCFG} values"):
        MOD.Ekf((1.0, 2.0))
    with pytest.raises(ValueError, match="buffer"):
        MOD.HeadSpline(0.1, 0.05, MOD.HEAD_MAX + 1)
    # a resampler configured beyond the compiled buffer stays on Python (and still works)
    big = CausalHeadResampler(ResampleConfig(buffer=MOD.HEAD_MAX + 1))
    assert big._c is None and big.query(0.0)[2] == 3


def test_disabled_by_environment_runs_on_python() -> None:
    code = (
        "from hoov_edge.fusion import native; from hoov_edge.fusion.pipeline import StreamingFusion;"
        "sf = StreamingFusion(); sf.push_imu(0.0, (0.0, 9.8, 0.0), (0.0, 0.0, 0.0));"
        "print(native.status(), sf.ekf.native, sf.ekf.initialized)"
    )
    assert python_output(code, HOOV_EDGE_NATIVE="0") == "disabled by HOOV_EDGE_NATIVE=0 False True"


@pytest.mark.skipif(MOD is None, reason="compiled kernels not built")
def test_copy_and_pickle_carry_the_compiled_state() -> None:
    import copy
    import pickle

    from hoov_edge.sim.generator import SimConfig, simulate_session

    s = simulate_session(4, SimConfig(duration=6.0))
    sf = StreamingFusion()
    for i in range(len(s.head.t)):
        sf.push_head(s.head.t[i], s.head.pos[i], s.head.quat[i])
    for i in range(len(s.hand.t)):
        sf.push_hand(s.hand.t[i], s.hand.pos[i], s.hand.quat[i], bool(s.hand.tracked[i]))
    tl, al, gl = s.imu.t.tolist(), s.imu.acc.tolist(), s.imu.gyro.tolist()
    half = len(tl) // 2
    for i in range(half):
        sf.push_imu(tl[i], al[i], gl[i])
    clones = [copy.deepcopy(sf), pickle.loads(pickle.dumps(sf))]
    assert all(c.ekf.native and c.pinch._c is not None and c.head._c is not None for c in clones)
    runs = []
    for f in (sf, *clones):
        res = [f.push_imu(tl[i], al[i], gl[i]) for i in range(half, len(tl))]
        runs.append(_bits([(r.ekf_quat, r.head_pos, r.head_quat, r.pinch_score, r.pinch_event) for r in res]))
    assert runs[0] == runs[1] == runs[2]
    assert sf.all_stats() == clones[0].all_stats() == clones[1].all_stats()


def test_kernel_source_builds_warning_free_and_cppcheck_clean(tmp_path) -> None:
    check_extension_source(Path(native.__file__).with_name("_ckernels.c"), tmp_path)


GYRO_P = ((1.006, 0.004, -0.002), (0.004, 0.993, 0.001), (-0.002, 0.001, 0.991))  # a gyro calibration
# an accelerometer calibration: (P, offset m/s^2)
ACC_C = (((0.995, 0.003, 0.0), (0.003, 1.004, -0.002), (0.0, -0.002, 1.001)), (0.15, -0.08, 0.19))


@pytest.mark.parametrize("cal", [False, True])
@pytest.mark.parametrize("nat", [False, True])
def test_push_block_equals_push_imu(nat: bool, cal: bool) -> None:
    """``push_block`` over blocks of 1..12 samples (frames pushed between blocks, as the runtime does) gives
    every sample's result, the X rows, the history and the statistics of one ``push_imu`` per sample, bit
    for bit; non-finite samples included; with gyro and accelerometer calibrations too."""
    from hoov_edge.fusion.pipeline import (
        COL_EKF_Q,
        COL_HEAD_FLAG,
        COL_HEAD_P,
        COL_HEAD_Q,
        COL_PINCH_EVENT,
        COL_PINCH_SCORE,
        COL_WRIST_Q,
        FUSED_COLS,
        ImuBlock,
    )
    from hoov_edge.sim.generator import SimConfig, simulate_session

    if nat and native.kernels() is None:
        pytest.skip("compiled kernels not built")
    s = simulate_session(22, SimConfig(duration=10.0))
    t = s.imu.t.copy()
    acc, gyro = s.imu.acc.copy(), s.imu.gyro.copy()
    acc[500, 1] = np.nan
    gyro[1500:1503, 2] = np.inf
    n = len(t)
    rng = np.random.default_rng(3)
    cuts = [0]
    while cuts[-1] < n:
        cuts.append(min(n, cuts[-1] + int(rng.integers(1, 13))))
    h = next(c for c in cuts if c > n // 3) - 1  # hand-off after sample h (the end of a block)
    e = next(c for c in cuts if c > 2 * n // 3)  # end of the out-of-view interval: a block start

    def feed(sf: StreamingFusion, i: int, cur: list[int]) -> None:
        while cur[0] < len(s.head.t) and s.head.t[cur[0]] <= t[i]:
            sf.push_head(s.head.t[cur[0]], s.head.pos[cur[0]], s.head.quat[cur[0]])
            cur[0] += 1
        while cur[1] < len(s.hand.t) and s.hand.t[cur[1]] <= t[i]:
            k = cur[1]
            sf.push_hand(s.hand.t[k], s.hand.pos[k], s.hand.quat[k], bool(s.hand.tracked[k]))
            cur[1] += 1

    cfg = FusionConfig(gyro_correction=GYRO_P if cal else None, acc_correction=ACC_C if cal else None)
    ref = StreamingFusion(cfg, native=nat)
    res, rows, cur = [], [], [0, 0]
    tl, al, gl = t.tolist(), acc.tolist(), gyro.tolist()
    for i in range(n):
        if i in cuts:
            feed(ref, i, cur)
        if i == e:
            ref.end_out_of_view()
        r = ref.push_imu(tl[i], al[i], gl[i])
        res.append((r.ekf_quat, r.wrist_quat, r.head_pos, r.head_quat, r.head_flag, r.pinch_score,
                    r.pinch_event, r.hand_tracked))  # fmt: skip
        if i == h:
            ref.begin_out_of_view()
            rows.append(ref.current_x().tobytes())
        elif r.x is not None:
            rows.append(r.x.tobytes())
    sf = StreamingFusion(cfg, native=nat)
    got, xrows, cur = [], [], [0, 0]
    for a, b in itertools.pairwise(cuts):
        feed(sf, a, cur)
        if a == e:
            sf.end_out_of_view()
        blk = ImuBlock(tl[a:b], np.concatenate([acc[a:b], gyro[a:b]], axis=1))
        out = np.empty((b - a, FUSED_COLS))
        k = 0
        while k < b - a:
            m = sf.push_block(blk, k, b - a, out)
            assert m >= 1
            if sf.out_of_view:
                xrows.extend(r.tobytes() for r in sf.x_rows(blk, out, k, k + m))
            for j in range(k, k + m):
                o = out[j].tolist()
                got.append((tuple(o[COL_EKF_Q]), tuple(o[COL_WRIST_Q]), tuple(o[COL_HEAD_P]),
                            tuple(o[COL_HEAD_Q]), int(o[COL_HEAD_FLAG]), o[COL_PINCH_SCORE],
                            o[COL_PINCH_EVENT] != 0.0, sf.hand_tracked))  # fmt: skip
            k += m
        if b - 1 == h:
            sf.begin_out_of_view()
            xrows.append(sf.current_x().tobytes())
    assert _bits(got) == _bits(res)
    assert xrows == rows and len(rows) > 1000
    assert sf.all_stats() == ref.all_stats() and ref.all_stats()["orientation_updates"] > 0
    assert _bits(sf.history) == _bits(ref.history)
    assert (
        sf.last is not None and ref.last is not None and _bits(sf.last.ekf_quat) == _bits(ref.last.ekf_quat)
    )
    if cal:  # the calibrations are applied: reading P w is feeding the samples P w, and differs from w
        from hoov_edge.fusion import acccal, gyrocal

        def last_q(gyro_rows: list, acc_rows: list) -> tuple:
            f, c = StreamingFusion(FusionConfig(), native=nat), [0, 0]
            for i in range(n):
                if i in cuts:
                    feed(f, i, c)
                if i == e:
                    f.end_out_of_view()
                f.push_imu(tl[i], acc_rows[i], gyro_rows[i])
                if i == h:
                    f.begin_out_of_view()
            assert f.last is not None
            return _bits(f.last.ekf_quat)

        acc_c = acccal.apply(ACC_C, acc).tolist()
        assert last_q(gyrocal.apply(GYRO_P, gyro).tolist(), acc_c) == _bits(ref.last.ekf_quat)
        assert last_q(gl, acc_c) != _bits(ref.last.ekf_quat)
        assert last_q(gyrocal.apply(GYRO_P, gyro).tolist(), al) != _bits(ref.last.ekf_quat)
