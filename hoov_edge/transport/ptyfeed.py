"""A session's wristband stream written into a pseudo-terminal at real time, framed as the firmware frames
it (HELLO, then IMU_BATCH frames, COBS + CRC), for measuring the runtime on the live serial path.

``python -m hoov_edge.transport.ptyfeed --session FILE --fd N --t0 T [--speed 1]`` writes batch ``k`` at
monotonic time ``T + t_k / speed`` (``t_k``: device seconds of the batch's last sample since the first
IMU sample), a HELLO first and every 5 s of stream, to the descriptor ``N`` (the pty master, inherited).
The runtime reads the other end with :class:`~hoov_edge.transport.serial.SerialTransport`. The headset
client's ``--t0`` puts the headset stream on the same clock (``clock="headset"``).
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

from hoov_edge.transport.codec import frame_serial
from hoov_edge.transport.replay import session_to_wire


def serial_schedule(
    session: Any, samples_per_frame: int = 4, hello_every_s: float = 5.0
) -> list[tuple[float, bytes]]:
    """(device s of the data's last sample, bytes to write) in order; a HELLO leads and recurs."""
    hello, batches, _ = session_to_wire(session, samples_per_frame)
    tick_s = hello.tick_ns * 1e-9
    hello_bytes = b"\x00" + frame_serial(hello)  # a leading delimiter, as after a reset
    out: list[tuple[float, bytes]] = [(0.0, hello_bytes)]
    last_hello = 0.0
    for b in batches:
        t_last = b.t0 * tick_s + (b.n - 1) * b.period_ns * 1e-9
        data = frame_serial(b)
        if t_last - last_hello >= hello_every_s:
            last_hello = t_last
            data = frame_serial(hello) + data
        out.append((t_last, data))
    return out


def feed(fd: int, schedule: list[tuple[float, bytes]], t0: float, speed: float = 1.0) -> int:
    """Write the schedule to ``fd`` at its times; returns the bytes written (stops if the reader goes)."""
    n = 0
    for t, data in schedule:
        delay = t0 + t / speed - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        try:
            n += os.write(fd, data)
        except OSError:  # the runtime closed its end
            break
    return n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Write a session's wristband stream into a pty at real time.")
    ap.add_argument("--session", required=True)
    ap.add_argument("--fd", type=int, required=True, help="the pty master descriptor (inherited)")
    ap.add_argument("--t0", type=float, required=True, help="monotonic time of the first IMU sample")
    ap.add_argument("--speed", type=float, default=1.0)
    args = ap.parse_args(argv)
    from hoov_edge.data.session import read_session

    sched = serial_schedule(read_session(args.session))
    n = feed(args.fd, sched, args.t0, args.speed)
    print(f"wrote {n} bytes in {len(sched)} writes", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
