"""A session's wristband stream written into a pseudo-terminal at real time, framed as the firmware frames
it (HELLO, then IMU_BATCH frames, COBS + CRC), for measuring the runtime on the live serial path.

``python -m hoov_edge.bench.ptyfeed --session FILE --fd N --t0 T [--speed 1]`` writes batch ``k`` at
monotonic time ``T + t_k / speed`` (``t_k``: device seconds of the batch's last sample since the first
IMU sample), a HELLO first and every 5 s of stream, to the descriptor ``N`` (the pty master, inherited).
The runtime reads the other end with :class:`~hoov_edge.transport.serial.SerialTransport`. The headset
client's ``--t0`` puts the headset stream on the same clock (``clock="headset"``).
"""

from __future__ import annotations

import argparse
import os
import time
from typing import TYPE_CHECKING

from hoov_edge.transport.codec import frame_serial
from hoov_edge.transport.replay import session_to_wire, wire_schedule

if TYPE_CHECKING:
    from hoov_edge.data.session import Session


def serial_schedule(
    session: Session, samples_per_frame: int = 4, hello_every_s: float = 5.0
) -> list[tuple[float, bytes]]:
    """(device s of the data's last sample, bytes to write) in order: the replay transport's schedule
    (``wire_schedule``), each message framed for the serial link; a HELLO leads and recurs."""
    hello, batches, _ = session_to_wire(session, samples_per_frame)
    hello_frame = frame_serial(hello)
    out: list[tuple[float, bytes]] = [(0.0, b"\x00" + hello_frame)]  # a leading delimiter, as after a reset
    for t_last, hello_due, b in wire_schedule(hello, batches, hello_every_s):
        out.append((t_last, (hello_frame if hello_due else b"") + frame_serial(b)))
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
