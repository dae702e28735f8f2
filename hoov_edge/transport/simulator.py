"""The firmware host simulator (``firmware/host/hoov_sim``: the real firmware core on POSIX with a fake
IMU) as a wristband on a pseudo-terminal, reached through the ordinary ``SerialTransport``.

``FirmwareSimulator`` starts ``hoov_sim --pty``, reads the slave path it prints and hands it to a
``SerialTransport``; the pipeline cannot tell it from a USB wristband. ``find_or_build_simulator``
locates the binary (``$HOOV_SIM``, ``firmware/build*/hoov_sim``) or builds it with CMake.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from hoov_edge.transport.serial import SerialTransport

REPO = Path(__file__).resolve().parents[2]
KNOCK_SHAKE_MAX = 100.0  # m/s^2, the limit hoov_sim --knock-shake accepts (firmware/host/hoov_sim.c)


class SimulatorError(RuntimeError):
    pass


def find_or_build_simulator(build_dir: str | os.PathLike[str] | None = None) -> Path:
    """Path of ``hoov_sim``: ``$HOOV_SIM``, an existing ``firmware/build*/hoov_sim``, or a CMake build."""
    env = os.environ.get("HOOV_SIM")
    if env:
        p = Path(env)
        if not p.is_file():
            raise SimulatorError(f"HOOV_SIM={env} does not exist")
        return p
    for cand in sorted((REPO / "firmware").glob("build*/hoov_sim")):
        if cand.is_file() and os.access(cand, os.X_OK):
            return cand
    src = REPO / "firmware"
    if not (src / "CMakeLists.txt").is_file():
        raise SimulatorError("firmware/ sources not found; set HOOV_SIM to a hoov_sim binary")
    if shutil.which("cmake") is None:
        raise SimulatorError("cmake not found: install cmake and a C compiler, or set HOOV_SIM")
    out = Path(build_dir) if build_dir else Path(tempfile.gettempdir()) / "hoov-edge-sim-build"
    try:
        subprocess.run(
            ["cmake", "-S", str(src), "-B", str(out), "-DHOOV_SANITIZE=OFF"],
            check=True,
            capture_output=True,
            timeout=120,
        )
        subprocess.run(
            ["cmake", "--build", str(out), "--target", "hoov_sim", "-j2"],
            check=True,
            capture_output=True,
            timeout=300,
        )
    except (subprocess.CalledProcessError, subprocess.TimeoutExpired) as exc:
        err = getattr(exc, "stderr", b"") or b""
        raise SimulatorError(f"building hoov_sim failed: {err.decode(errors='replace')[-500:]}") from exc
    binary = out / "hoov_sim"
    if not binary.is_file():
        raise SimulatorError(f"build finished but {binary} is missing")
    return binary


class FirmwareSimulator:
    """``with FirmwareSimulator(...) as sim: transport = sim.transport()``."""

    def __init__(
        self,
        binary: str | os.PathLike[str] | None = None,
        duration_s: float = 0.0,
        fast: bool = False,
        motion_csv: str | None = None,
        log_path: str | None = None,
        stats_path: str | None = None,
        freq_fine: int | None = None,
        samples_per_frame: int | None = None,
        knock_every_s: float = 0.0,
        knock_shake: float = 0.0,
    ) -> None:
        """``knock_every_s``: the firmware plays a knock every that many seconds as if a host sent it;
        ``knock_shake``: the FAKE coupling of its actuator into the accelerometer (m/s^2, 170 Hz on z),
        within [0, ``KNOCK_SHAKE_MAX``] (the simulator's own limit) or a ValueError."""
        if not (math.isfinite(knock_shake) and 0.0 <= knock_shake <= KNOCK_SHAKE_MAX):
            raise ValueError(
                f"--knock-shake must be within [0, {KNOCK_SHAKE_MAX:g}] m/s^2, got {knock_shake}"
            )
        self.binary = Path(binary) if binary else find_or_build_simulator()
        self.args = [str(self.binary), "--pty"]
        if duration_s:
            self.args += ["--duration", f"{duration_s:g}"]
        if fast:
            self.args.append("--fast")
        if motion_csv:
            self.args += ["--motion", motion_csv]
        if log_path:
            self.args += ["--log", log_path]
        if stats_path:
            self.args += ["--stats", stats_path]
        if freq_fine is not None:
            self.args += ["--freq-fine", str(freq_fine)]
        if samples_per_frame is not None:
            self.args += ["--spf", str(samples_per_frame)]
        if knock_every_s:
            self.args += ["--knock-every", f"{knock_every_s:g}"]
        if knock_shake:
            self.args += ["--knock-shake", f"{knock_shake:g}"]
        self.proc: subprocess.Popen[bytes] | None = None
        self.port: str | None = None

    def start(self, timeout: float = 5.0) -> str:
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        assert self.proc.stdout is not None and self.proc.stderr is not None  # both piped
        deadline = time.monotonic() + timeout
        line = b""
        while time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if line.strip():
                break
            if self.proc.poll() is not None:
                break
        path = line.decode(errors="replace").strip()
        if not path.startswith("/dev/"):
            err = self.proc.stderr.read().decode(errors="replace") if self.proc.poll() is not None else ""
            self.stop()
            raise SimulatorError(f"hoov_sim did not print a pty path (got {path!r}) {err[-300:]}")
        self.port = path
        return path

    def transport(self, **kw: object) -> SerialTransport:
        if self.port is None:
            self.start()
        return SerialTransport(self.port, **kw)  # type: ignore[arg-type]

    def stop(self) -> int | None:
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=3.0)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=3.0)
        for f in (self.proc.stdout, self.proc.stderr):
            with contextlib.suppress(Exception):
                assert f is not None  # piped; an AssertionError is suppressed as AttributeError was
                f.close()
        rc = self.proc.returncode
        self.proc = None
        return rc

    def __enter__(self) -> FirmwareSimulator:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
