"""``hoov-edge firmware ...``: flash the wristband, build/test the firmware on the host, run the
simulator check, export motion for the simulator.

    hoov-edge firmware flash [--board nrf52840dk|xiao_ble|feather_nrf52840] [--image PATH]
                             [--method pyocd|uf2] [--drive PATH] [--target nrf52840] [--probe ID]
    hoov-edge firmware build-host [--build-dir DIR] [--no-sanitize] [--test] [--cross] [--fuzz]
    hoov-edge firmware sim-check [--seconds 60] [--fast]
    hoov-edge firmware export-motion SESSION OUT.csv [--rate HZ]

The build helpers are plain functions so the tests drive exactly what the command runs. Nothing
here imports torch; the simulator check uses the wire codec and pyserial only.
"""

from __future__ import annotations

import argparse
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, TypedDict

REPO = Path(__file__).resolve().parents[2]
FIRMWARE_DIR = REPO / "firmware"
#: Debian packages that provide each tool (what CI installs).
APT_PACKAGES = {
    "cmake": "cmake",
    "gcc": "gcc",
    "clang": "clang-14 libclang-rt-14-dev",
    "clang-14": "clang-14 libclang-rt-14-dev",
    "arm-none-eabi-gcc": "gcc-arm-none-eabi libnewlib-arm-none-eabi",
    "arm-none-eabi-size": "binutils-arm-none-eabi",
    "qemu-system-arm": "qemu-system-arm",
    "cppcheck": "cppcheck",
}


#: MAX98357A sequencing of the core (hoov_amp_default_config): 5 ms clocks before SD_MODE + 10 ms turn-on.
AMP_TURN_ON_MS = 15.0
#: the simulator's audio pipeline: with the amplifier on, a knock starts at most this long after its command.
SIM_PIPELINE_MS = 2.0
KNOCK_PAIR_GAP_S = 0.3


class FirmwareToolError(RuntimeError):
    """A tool or source the firmware commands need is missing, or a build/run step failed."""


def require_tool(name: str) -> str:
    """Absolute path of ``name`` or a FirmwareToolError saying which package provides it."""
    path = shutil.which(name)
    if path is None:
        pkg = APT_PACKAGES.get(name)
        hint = f" (Debian/Ubuntu: apt-get install {pkg})" if pkg else ""
        raise FirmwareToolError(f"{name} not found on PATH{hint}")
    return path


def firmware_dir() -> Path:
    if not (FIRMWARE_DIR / "CMakeLists.txt").is_file():
        raise FirmwareToolError(
            f"firmware sources not found at {FIRMWARE_DIR}: run from a source checkout of hoov-edge"
        )
    return FIRMWARE_DIR


def _run(cmd: list[str], timeout: float, cwd: Path | None = None, env: dict[str, str] | None = None) -> str:
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)
    except subprocess.TimeoutExpired as exc:
        raise FirmwareToolError(f"{' '.join(cmd)} timed out after {timeout:.0f} s") from exc
    if res.returncode != 0:
        tail = (res.stdout + res.stderr)[-4000:]
        raise FirmwareToolError(f"{' '.join(cmd)} failed (exit {res.returncode}):\n{tail}")
    return res.stdout + res.stderr


def build(
    build_dir: str | os.PathLike[str] | None = None,
    *,
    sanitize: bool = True,
    cross: bool = False,
    fuzz: bool = False,
    targets: list[str] | None = None,
    jobs: int = 2,
    timeout: float = 600.0,
) -> Path:
    """Configure and build the firmware with CMake; returns the build directory.

    Host (default, gcc + ASan/UBSan), ``cross`` (arm-none-eabi, Cortex-M4F, tests for qemu) or
    ``fuzz`` (clang + libFuzzer). Missing tools raise FirmwareToolError naming the apt package.
    """
    src = firmware_dir()
    require_tool("cmake")
    if build_dir is None:
        name = "build-arm" if cross else ("build-fuzz" if fuzz else "build")
        build_dir = src / name
    out = Path(build_dir)
    # -Os for the Cortex-M4F figures (MinSizeRel); the host keeps asserts and debug info
    build_type = "MinSizeRel" if cross else "RelWithDebInfo"
    args = ["cmake", "-S", str(src), "-B", str(out), f"-DCMAKE_BUILD_TYPE={build_type}"]
    env = dict(os.environ)
    if cross:
        require_tool("arm-none-eabi-gcc")
        require_tool("arm-none-eabi-size")
        require_tool("qemu-system-arm")
        args.append(f"-DCMAKE_TOOLCHAIN_FILE={src / 'cross' / 'arm-none-eabi.cmake'}")
    elif fuzz:
        clang = shutil.which("clang-14") or require_tool("clang")
        env["CC"] = clang
        args += ["-DHOOV_FUZZ=ON", f"-DCMAKE_C_COMPILER={clang}"]
    elif shutil.which("cc") is None:
        require_tool("gcc")
    args.append(f"-DHOOV_SANITIZE={'ON' if sanitize else 'OFF'}")
    _run(args, timeout=120, env=env)
    cmd = ["cmake", "--build", str(out), f"-j{jobs}"]
    for t in targets or []:
        cmd += ["--target", t]
    _run(cmd, timeout=timeout, env=env)
    return out


def run_ctest(build_dir: str | os.PathLike[str], timeout: float = 300.0) -> str:
    require_tool("ctest")
    return _run(["ctest", "--test-dir", str(build_dir), "--output-on-failure"], timeout=timeout)


def find_simulator() -> Path:
    """An existing ``firmware/build*/hoov_sim`` (``$HOOV_SIM`` first), else a fresh host build."""
    env = os.environ.get("HOOV_SIM")
    if env:
        if not Path(env).is_file():
            raise FirmwareToolError(f"HOOV_SIM={env} does not exist")
        return Path(env)
    for cand in sorted(firmware_dir().glob("build*/hoov_sim")):
        if os.access(cand, os.X_OK):
            return cand
    return build(sanitize=False, targets=["hoov_sim"]) / "hoov_sim"


# ---- export-motion ------------------------------------------------------------------------------------


def export_motion(
    session_path: str | os.PathLike[str], out_csv: str | os.PathLike[str], rate_hz: float
) -> int:
    """Resample a session's IMU stream (hoov_edge.data.session) to the device rate and write the
    simulator's motion CSV (``ax,ay,az,gx,gy,gz`` per line, m/s^2 and rad/s). Returns the sample count."""
    import numpy as np

    try:
        from hoov_edge.data.session import read_session
    except ImportError as exc:  # pragma: no cover - the module ships with the package
        raise FirmwareToolError(f"hoov_edge.data.session is not available: {exc}") from exc
    if not (rate_hz > 0 and np.isfinite(rate_hz)):
        raise FirmwareToolError(f"rate must be a positive number of Hz, got {rate_hz}")
    session = read_session(session_path)
    imu = session.imu
    t = np.asarray(imu.t, dtype=np.float64)
    acc = np.asarray(imu.acc, dtype=np.float64)
    gyro = np.asarray(imu.gyro, dtype=np.float64)
    if t.ndim != 1 or len(t) < 2:
        raise FirmwareToolError(f"{session_path}: the IMU stream needs at least 2 samples")
    good = np.isfinite(t) & np.all(np.isfinite(acc), axis=1) & np.all(np.isfinite(gyro), axis=1)
    if good.sum() < 2:
        raise FirmwareToolError(f"{session_path}: fewer than 2 finite IMU samples")
    t, acc, gyro = t[good], acc[good], gyro[good]
    if np.any(np.diff(t) <= 0):
        order = np.argsort(t, kind="stable")
        t, acc, gyro = t[order], acc[order], gyro[order]
        keep = np.concatenate([[True], np.diff(t) > 0])
        t, acc, gyro = t[keep], acc[keep], gyro[keep]
    tq = t[0] + np.arange(int(np.floor((t[-1] - t[0]) * rate_hz)) + 1) / rate_hz
    cols = [np.interp(tq, t, acc[:, k]) for k in range(3)] + [np.interp(tq, t, gyro[:, k]) for k in range(3)]
    data = np.stack(cols, axis=1)
    header = (
        f"hoov_sim motion v1: {len(tq)} samples at {rate_hz:.6f} Hz from {Path(session_path).name}\n"
        "ax,ay,az (m/s^2, specific force, sensor frame), gx,gy,gz (rad/s)"
    )
    np.savetxt(out_csv, data, fmt="%.6f", delimiter=",", header=header, comments="# ")
    return len(tq)


# ---- sim-check ----------------------------------------------------------------------------------------


def sim_check(
    seconds: float = 60.0,
    *,
    fast: bool = False,
    knocks: int = 10,
    binary: str | os.PathLike[str] | None = None,
    log_dir: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Run the simulator on a pseudo-terminal for ``seconds`` of device time, read every frame with the
    Python codec through pyserial, send ``knocks`` haptic commands, and return the figures: samples
    made/received, lost, true rate, wall time, knock latencies (device log) and ACK round trips."""
    import serial  # pyserial

    from hoov_edge.transport import codec

    sim = Path(binary) if binary else find_simulator()
    tmp = Path(log_dir) if log_dir else Path(tempfile.mkdtemp(prefix="hoov-sim-check-"))
    log_path, stats_path = tmp / "haptic.log", tmp / "stats.txt"
    args = [
        str(sim),
        "--pty",
        "--duration",
        f"{seconds:g}",
        "--log",
        str(log_path),
        "--stats",
        str(stats_path),
    ]
    if fast:
        args.append("--fast")
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        assert proc.stdout is not None
        port = proc.stdout.readline().decode().strip()
        if not port.startswith("/dev/"):
            raise FirmwareToolError(f"hoov_sim printed no pty path ({port!r})")
        ser = serial.Serial(port, timeout=0.005)
        dec = codec.SerialFrameDecoder()
        batches: list[codec.ImuBatch] = []
        hello: codec.DeviceHello | None = None
        acks: dict[int, tuple[float, codec.Ack]] = {}
        sent: dict[int, float] = {}
        ser.write(codec.frame_serial(codec.Ping(id=1, flags=codec.PING_FLAG_HELLO)))
        t0 = time.monotonic()
        next_knock = 1.0
        knock_id = 100
        while True:
            try:
                data = ser.read(max(1, ser.in_waiting))
            except OSError:  # the pty closed: SerialException from read, a bare EIO from in_waiting
                try:
                    proc.wait(timeout=2.0)
                except subprocess.TimeoutExpired:
                    raise FirmwareToolError("the pty failed while hoov_sim was still running") from None
                data = b""  # the simulator closed the pty at the end of its run
            now = time.monotonic() - t0
            for m in dec.feed(data):
                if isinstance(m, codec.ImuBatch):
                    batches.append(m)
                elif isinstance(m, codec.DeviceHello):
                    hello = m
                elif isinstance(m, codec.Ack):
                    acks[m.cmd_id] = (now, m)
            if not fast and knock_id < 100 + knocks and now >= next_knock:
                sent[knock_id] = time.monotonic() - t0
                ser.write(codec.frame_serial(codec.HapticCommand(id=knock_id)))
                # in pairs: the first finds the amplifier shut down (it pays the turn-on), the second,
                # 0.3 s later, finds it still on (it shuts down 1 s after the last knock)
                pair_gap = KNOCK_PAIR_GAP_S if (knock_id - 100) % 2 == 0 else 0.0
                knock_id += 1
                next_knock += pair_gap or max(seconds - 2.0, 1.0) / max(knocks, 1) * 2 - KNOCK_PAIR_GAP_S
            if not data and (proc.poll() is not None or not ser.is_open):
                break
            if now > seconds * 3 + 30:
                raise FirmwareToolError("hoov_sim did not finish in time")
        ser.close()
    finally:
        if proc.poll() is None:
            proc.terminate()
        proc.wait(timeout=10)
    stats = dict(line.split("=", 1) for line in stats_path.read_text().split())
    index = [b.first_sample_index for b in batches]
    expected = 0
    gaps = 0
    for b in batches:
        if b.first_sample_index != expected:
            gaps += 1
        expected = b.first_sample_index + b.n
    received = sum(b.n for b in batches)
    lat: list[float] = []
    warm: list[bool] = []
    for line in log_path.read_text().splitlines():
        if line.startswith("cmd,"):
            parts = line.split(",")
            lat.append((int(parts[3]) - int(parts[2])) / 1000.0)
            warm.append((int(parts[1]) - 100) % 2 == 1)
    rtt = [1000.0 * (acks[k][0] - sent[k]) for k in sent if k in acks]
    return {
        "seconds": seconds,
        "fast": fast,
        "rate_hz": hello.sample_rate_hz if hello else float("nan"),
        "samples_made": int(stats["samples_made"]),
        "samples_received": received,
        "samples_lost": int(stats["samples_made"]) - received,
        "index_gaps": gaps,
        "first_index": index[0] if index else None,
        "frames": len(batches),
        "decoder_errors": dec.stats.errors,
        "wall_s": float(stats["wall_s"]),
        "knock_latency_ms": lat,
        "knock_latency_warm_ms": [x for x, w in zip(lat, warm, strict=True) if w],
        "knock_latency_cold_ms": [x for x, w in zip(lat, warm, strict=True) if not w],
        "ack_rtt_ms": rtt,
        "log": str(log_path),
    }


# ---- flash --------------------------------------------------------------------------------------------


class _BoardFields(TypedDict):
    target: str  # west board target
    method: str  # "pyocd" | "uf2"
    image: str  # the build's image file name


class Board(_BoardFields, total=False):
    app_base: int  # UF2 boards: the lowest application address the bootloader takes


#: Boards with an overlay in firmware/zephyr/boards: west board target, build directory under firmware/,
#: how they are flashed, and (UF2 boards) the lowest application address their bootloader takes.
BOARDS: dict[str, Board] = {
    "nrf52840dk": {"target": "nrf52840dk/nrf52840", "method": "pyocd", "image": "zephyr.hex"},
    "xiao_ble": {"target": "xiao_ble/nrf52840", "method": "uf2", "image": "zephyr.uf2", "app_base": 0x27000},
    "feather_nrf52840": {
        "target": "adafruit_feather_nrf52840/nrf52840/uf2",
        "method": "uf2",
        "image": "zephyr.uf2",
        "app_base": 0x26000,
    },
}
UF2_MAGIC = (0x0A324655, 0x9E5D5157, 0x0AB16F30)  # first, second, final magic (Microsoft UF2 spec)
UF2_FLAG_FAMILY = 0x00002000
UF2_FAMILY_NRF52840 = 0xADA52840
SEGGER_USB_VENDOR = "1366"


def board_build_dir(board: str) -> Path:
    return FIRMWARE_DIR / "build-zephyr" / board


def default_image(board: str) -> Path:
    return board_build_dir(board) / "zephyr" / BOARDS[board]["image"]


DEFAULT_IMAGE = default_image("nrf52840dk")


def check_uf2(data: bytes, min_address: int = 0) -> dict[str, int]:
    """Validate a UF2 file (every 512-byte block: magics, block numbering, nRF52840 family, addresses at
    or above ``min_address``) -> {blocks, start, end, family}; FirmwareToolError says what is wrong."""
    if not data or len(data) % 512:
        raise FirmwareToolError(f"not a UF2 file: {len(data)} bytes is not a multiple of 512")
    n = len(data) // 512
    lo, hi = 1 << 32, 0
    for i in range(n):
        blk = data[512 * i : 512 * (i + 1)]
        m0, m1, flags, addr, size, bno, total, family = struct.unpack_from("<8I", blk)
        (m_end,) = struct.unpack_from("<I", blk, 508)
        if (m0, m1, m_end) != UF2_MAGIC:
            raise FirmwareToolError(f"not a UF2 file: block {i} has no UF2 magic")
        if bno != i or total != n:
            raise FirmwareToolError(f"UF2 block {i} says it is {bno} of {total} (file has {n})")
        if not flags & UF2_FLAG_FAMILY or family != UF2_FAMILY_NRF52840:
            raise FirmwareToolError(
                f"UF2 block {i}: family 0x{family:08x}, not the nRF52840's 0x{UF2_FAMILY_NRF52840:08X}"
            )
        if size > 476 or size == 0:
            raise FirmwareToolError(f"UF2 block {i}: payload of {size} bytes")
        lo, hi = min(lo, addr), max(hi, addr + size)
    if lo < min_address:
        raise FirmwareToolError(
            f"UF2 image starts at 0x{lo:x}, below the bootloader's application start 0x{min_address:x}: it "
            "was built for another board (a DK build starts at 0x0); build with the board's west target"
        )
    return {"blocks": n, "start": lo, "end": hi, "family": UF2_FAMILY_NRF52840}


def _mount_points() -> list[Path]:
    cands: list[Path] = []
    mounts = Path("/proc/mounts")
    if mounts.is_file():
        for line in mounts.read_text().splitlines():
            parts = line.split()
            if len(parts) > 2 and parts[2] in ("vfat", "msdos", "fat", "exfat", "fuseblk"):
                cands.append(Path(parts[1].replace("\\040", " ")))
    for root in (Path("/Volumes"), Path("/media"), Path("/run/media")):
        if root.is_dir():
            cands += [p for p in root.glob("*") if p.is_dir()] + [p for p in root.glob("*/*") if p.is_dir()]
    if sys.platform == "win32":
        cands += [Path(f"{c}:\\") for c in "DEFGHIJKLMNOPQRSTUVWXYZ"]
    return cands


def find_uf2_drives(roots: list[Path] | None = None) -> list[tuple[Path, str]]:
    """UF2 bootloader drives (a folder with INFO_UF2.TXT) among ``roots`` (default: mounted FAT volumes,
    /Volumes, /media, /run/media, drive letters) -> [(path, Board-ID)]."""
    found = []
    for d in roots if roots is not None else _mount_points():
        info = d / "INFO_UF2.TXT"
        try:
            text = info.read_text(errors="replace")
        except OSError:
            continue
        board_id = ""
        for line in text.splitlines():
            if line.lower().startswith("board-id:"):
                board_id = line.split(":", 1)[1].strip()
        found.append((d, board_id))
    return found


def flash_uf2(
    image: Path,
    *,
    board: str = "xiao_ble",
    drive: Path | None = None,
    search: list[Path] | None = None,
    wait_drive_s: float = 30.0,
    wait_reboot_s: float = 15.0,
) -> dict[str, object]:
    """Copy a UF2 image to a board in its UF2 bootloader (double-tap reset): check the image, find the drive
    (or take ``drive``), copy, flush, and wait for the bootloader to take it (it resets the board, and the
    drive goes away). Returns what was done; FirmwareToolError on any failure."""
    if not image.is_file():
        raise FirmwareToolError(
            f"image {image} not found: build it first (cd firmware && west build -b "
            f"{BOARDS[board]['target']} -d {board_build_dir(board).relative_to(FIRMWARE_DIR)} zephyr), "
            "or pass --image"
        )
    data = image.read_bytes()
    info = check_uf2(data, BOARDS[board].get("app_base", 0))
    deadline = time.monotonic() + wait_drive_s
    drives: list[tuple[Path, str]] = []
    while True:
        drives = [(drive, "")] if drive is not None else find_uf2_drives(search)
        drives = [(d, b) for d, b in drives if (d / "INFO_UF2.TXT").is_file()]
        if drives or time.monotonic() >= deadline:
            break
        time.sleep(0.2)
    if not drives:
        raise FirmwareToolError(
            "no UF2 bootloader drive found (a volume with INFO_UF2.TXT): double-tap the board's reset button "
            "so that it shows up as a USB drive, or pass --drive PATH"
        )
    if len(drives) > 1:
        raise FirmwareToolError(f"several UF2 drives: {', '.join(str(d) for d, _ in drives)}; pass --drive")
    target, board_id = drives[0]
    if board_id == "":
        board_id = next((b for d, b in find_uf2_drives([target])), "")
    dest = target / "HOOV.UF2"
    with open(dest, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    # the bootloader writes the flash as the blocks arrive and resets when the last one is in: the drive
    # (and its INFO_UF2.TXT) disappears
    end = time.monotonic() + wait_reboot_s
    while (target / "INFO_UF2.TXT").exists() and time.monotonic() < end:
        time.sleep(0.1)
    if (target / "INFO_UF2.TXT").exists():
        raise FirmwareToolError(
            f"copied {len(data)} bytes to {dest}, but the bootloader drive is still there after "
            f"{wait_reboot_s:g} s: the bootloader did not take the image (wrong board or family?)"
        )
    return {"drive": str(target), "board_id": board_id, "bytes": len(data), **info}


def _usb_vendor_present(vendor: str, sysfs: Path = Path("/sys/bus/usb/devices")) -> bool:
    try:
        return any(p.read_text().strip().lower() == vendor for p in sysfs.glob("*/idVendor"))
    except OSError:
        return False


def flash(
    image: Path,
    target: str = "nrf52840",
    probe: str | None = None,
    frequency: int | None = None,
    *,
    sysfs: Path = Path("/sys/bus/usb/devices"),
) -> int:
    """``pyocd flash -t TARGET [--uid PROBE] [--frequency HZ] IMAGE`` with clear errors (CMSIS-DAP probes;
    a SEGGER J-Link needs SEGGER's software, said so)."""
    if not image.is_file():
        raise FirmwareToolError(
            f"image {image} not found: build the Zephyr app first "
            "(cd firmware && west build -b nrf52840dk/nrf52840 -d build-zephyr/nrf52840dk zephyr), "
            "or pass --image"
        )
    pyocd = shutil.which("pyocd")
    if pyocd is None:
        raise FirmwareToolError("pyocd not found: pip install pyocd (0.36 or newer has the nrf52840 target)")
    listing = subprocess.run([pyocd, "list"], capture_output=True, text=True, timeout=60)
    if "No available debug probes" in listing.stdout + listing.stderr:
        if _usb_vendor_present(SEGGER_USB_VENDOR, sysfs):
            raise FirmwareToolError(
                "a SEGGER J-Link is attached (the nRF52840 DK's on-board probe is a J-Link OB), but pyOCD "
                "sees no probe: pyOCD reaches a J-Link only through SEGGER's J-Link Software and "
                "Documentation Pack (install it from segger.com, then run this again). Or flash without "
                "pyOCD: 'west flash -d build-zephyr/nrf52840dk' (nrfutil, the DK's default runner in Zephyr "
                "4.2: install nrfutil and 'nrfutil install device') or 'west flash -r jlink'."
            )
        raise FirmwareToolError(
            "pyocd found no debug probe: connect a CMSIS-DAP/DAPLink probe to the board's SWD pins "
            "(UF2 boards: use --method uf2 instead)"
        )
    cmd = [pyocd, "flash", "-t", target]
    if probe:
        cmd += ["--uid", probe]
    if frequency:
        cmd += ["--frequency", str(frequency)]
    cmd.append(str(image))
    return subprocess.run(cmd).returncode


# ---- CLI ----------------------------------------------------------------------------------------------


def _cmd_flash(args: argparse.Namespace) -> int:
    board = args.board
    image = Path(args.image) if args.image else default_image(board)
    method = args.method or ("uf2" if image.suffix.lower() == ".uf2" else BOARDS[board]["method"])
    try:
        if method == "uf2":
            r = flash_uf2(image, board=board, drive=Path(args.drive) if args.drive else None)
            print(
                f"copied {r['bytes']} bytes ({r['blocks']} UF2 blocks, 0x{r['start']:x}-0x{r['end']:x}) to "
                f"{r['drive']} (Board-ID {r['board_id'] or '?'}); the bootloader took it and reset the board"
            )
            return 0
        return flash(image, args.target, args.probe, args.frequency)
    except FirmwareToolError as exc:
        print(f"hoov-edge firmware flash: {exc}", file=sys.stderr)
        return 2


def _cmd_build_host(args: argparse.Namespace) -> int:
    try:
        out = build(args.build_dir, sanitize=not args.no_sanitize, cross=args.cross, fuzz=args.fuzz)
        print(f"built {out}")
        if args.test and not args.fuzz:
            print(run_ctest(out))
    except FirmwareToolError as exc:
        print(f"hoov-edge firmware build-host: {exc}", file=sys.stderr)
        return 1
    return 0


def _cmd_sim_check(args: argparse.Namespace) -> int:
    try:
        r = sim_check(args.seconds, fast=args.fast, knocks=args.knocks)
    except FirmwareToolError as exc:
        print(f"hoov-edge firmware sim-check: {exc}", file=sys.stderr)
        return 1
    mode = "as fast as possible" if r["fast"] else "real time"
    print(f"hoov_sim {r['seconds']:g} s ({mode}) over a pty, decoded by hoov_edge.transport.codec")
    print(f"  true rate            {r['rate_hz']:.3f} Hz")
    print(f"  samples made / recv  {r['samples_made']} / {r['samples_received']}  (lost {r['samples_lost']})")
    print(f"  IMU frames           {r['frames']}  index gaps {r['index_gaps']}")
    print(f"  decoder errors       {r['decoder_errors']}")
    print(f"  wall time            {r['wall_s']:.2f} s")
    for key, what in (("knock_latency_cold_ms", "amplifier off"), ("knock_latency_warm_ms", "amplifier on")):
        lat = r[key]
        if lat:
            mean = sum(lat) / len(lat)
            n = len(lat)
            print(f"  knock start - rx     {what}: max {max(lat):.3f} ms, mean {mean:.3f} ms over {n} knocks")
    if r["ack_rtt_ms"]:
        rtt = sorted(r["ack_rtt_ms"])
        print(f"  haptic ACK round trip median {rtt[len(rtt) // 2]:.2f} ms, max {rtt[-1]:.2f} ms (host side)")
    ok = r["samples_lost"] == 0 and r["index_gaps"] == 0 and r["decoder_errors"] == 0
    ok = ok and all(x <= SIM_PIPELINE_MS for x in r["knock_latency_warm_ms"])
    ok = ok and all(x <= AMP_TURN_ON_MS + SIM_PIPELINE_MS for x in r["knock_latency_cold_ms"])
    print("  PASS" if ok else "  FAIL")
    return 0 if ok else 1


def _cmd_export_motion(args: argparse.Namespace) -> int:
    try:
        n = export_motion(args.session, args.out, args.rate)
    except (FirmwareToolError, OSError, ValueError) as exc:
        print(f"hoov-edge firmware export-motion: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {n} samples at {args.rate:g} Hz to {args.out}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("firmware", help="wristband firmware: flash, host build/tests, simulator")
    sub = p.add_subparsers(dest="firmware_command", metavar="SUBCOMMAND")
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])

    f = sub.add_parser("flash", help="flash the Zephyr image: pyOCD (SWD probe) or UF2 (bootloader drive)")
    f.add_argument("--board", choices=sorted(BOARDS), default="nrf52840dk", help="default: %(default)s")
    f.add_argument(
        "--image", default=None, help="HEX/ELF/BIN (pyOCD) or UF2 image (default: build-zephyr/BOARD/zephyr/)"
    )
    f.add_argument("--method", choices=["pyocd", "uf2"], default=None, help="default: from the board / image")
    f.add_argument("--drive", default=None, help="UF2 bootloader drive (default: found by its INFO_UF2.TXT)")
    f.add_argument("--target", default="nrf52840", help="pyOCD target (default: %(default)s)")
    f.add_argument("--probe", default=None, help="probe unique ID (pyocd list) when several are attached")
    f.add_argument("--frequency", type=int, default=None, help="SWD clock, Hz (e.g. 4000000)")
    f.set_defaults(func=_cmd_flash)

    b = sub.add_parser("build-host", help="build the firmware core, tests and simulator with CMake")
    b.add_argument("--build-dir", default=None, help="default: firmware/build (build-arm, build-fuzz)")
    b.add_argument("--no-sanitize", action="store_true", help="without ASan/UBSan")
    b.add_argument("--cross", action="store_true", help="Cortex-M4F cross build (tests run under qemu)")
    b.add_argument("--fuzz", action="store_true", help="clang + libFuzzer targets")
    b.add_argument("--test", action="store_true", help="run ctest after building")
    b.set_defaults(func=_cmd_build_host)

    s = sub.add_parser("sim-check", help="stream the simulator over a pty and check every sample arrives")
    s.add_argument("--seconds", type=float, default=60.0, help="device time to run (default 60)")
    s.add_argument("--fast", action="store_true", help="as fast as possible instead of real time")
    s.add_argument("--knocks", type=int, default=10, help="haptic commands to send (real time only)")
    s.set_defaults(func=_cmd_sim_check)

    e = sub.add_parser("export-motion", help="session file -> simulator motion CSV at the device rate")
    e.add_argument("session", help="session file (hoov_edge.data.session format)")
    e.add_argument("out", help="output CSV")
    e.add_argument("--rate", type=float, default=427.313, help="device rate, Hz (simulator default 427.313)")
    e.set_defaults(func=_cmd_export_motion)
