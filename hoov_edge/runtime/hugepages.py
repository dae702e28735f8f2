"""Transparent huge pages for the runtime's heap (Linux, glibc >= 2.35).

The step graph runs every 18.7 ms at 427 Hz; in between, the weights (4-5 MB INT8), the 1 MB KV cache
and onnxruntime's code go cold, and at 1x a step costs ~1.05 ms of CPU against ~0.62 ms back to back
(docs/runtime.md). On 4 KB pages every step also walks ~1,500 page-table entries for the weights alone.
glibc's ``glibc.malloc.hugetlb=1`` tunable makes malloc ask for transparent huge pages
(``madvise(MADV_HUGEPAGE)``) for the memory it maps, which onnxruntime's arena and numpy's buffers come
from; measured here on the reference's cpu-int8 export at 1x: step p50 1.06-1.08 -> 0.96-0.97 ms and the
process 11.6-12.1 -> 11.0-11.2 % of one core (three interleaved runs each).

Tunables are read when a process starts, so the ``hoov-edge`` console script and ``python -m hoov_edge``
restart themselves once (``os.execve``, same PID) with the tunable added for the commands that stream
(``run``, ``bench``, ``demo``). Nothing happens elsewhere (not Linux, not glibc, glibc < 2.35, the
tunable already set, or ``HOOV_EDGE_NO_HUGEPAGES=1``); with THP set to ``never`` the tunable is inert.
``main()`` called from Python (tests, embedding) never restarts anything.
"""

from __future__ import annotations

import os
import platform
import sys
from collections.abc import Mapping, Sequence

TUNABLE = "glibc.malloc.hugetlb=1"
OPT_OUT = "HOOV_EDGE_NO_HUGEPAGES"
COMMANDS = frozenset({"run", "bench", "demo"})
MIN_GLIBC = (2, 35)


def _libc() -> tuple[str, tuple[int, ...]]:
    name, ver = platform.libc_ver()
    try:
        parts = tuple(int(p) for p in ver.split(".")[:2])
    except ValueError:
        parts = ()
    return name, parts


def reexec_plan(
    argv: Sequence[str],
    environ: Mapping[str, str],
    system: str | None = None,
    libc: tuple[str, tuple[int, ...]] | None = None,
) -> tuple[list[str], dict[str, str]] | None:
    """``argv`` (the command line after the program name) -> (argv, environment) to restart this process
    with glibc's huge-page malloc, or None when it should run as it is (see the module docstring)."""
    if (system or sys.platform) != "linux" or not argv or argv[0] not in COMMANDS:
        return None
    opted_out = environ.get(OPT_OUT, "") not in ("", "0")
    if opted_out or "glibc.malloc.hugetlb" in environ.get("GLIBC_TUNABLES", ""):
        return None
    name, ver = libc if libc is not None else _libc()
    if name != "glibc" or ver < MIN_GLIBC:
        return None
    env = dict(environ)
    env["GLIBC_TUNABLES"] = ":".join(t for t in (environ.get("GLIBC_TUNABLES", ""), TUNABLE) if t)
    return [sys.executable, "-m", "hoov_edge", *argv], env


def anon_huge_pages_mb() -> float | None:
    """This process's anonymous memory on transparent huge pages (MB; Linux), or None if unknown."""
    try:
        with open("/proc/self/smaps_rollup") as f:
            for line in f:
                if line.startswith("AnonHugePages:"):
                    return int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        return None
    return None


def entry() -> None:
    """The ``hoov-edge`` console script: restart once with huge pages where that applies, then the CLI
    (imported after the decision: a process about to be replaced need not load it)."""
    plan = reexec_plan(sys.argv[1:], os.environ)
    if plan is not None:
        args, env = plan
        try:
            sys.stdout.flush()
            sys.stderr.flush()
            os.execve(args[0], args, env)
        except OSError:
            pass  # run as it is
    from hoov_edge.cli import main

    sys.exit(main())
