"""``hoov-edge bench`` keeps the headset client off the runtime's pinned cores (Linux affinity)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from hoov_edge.runtime.bench import client_cpus, pin_process

pytestmark = pytest.mark.skipif(not hasattr(os, "sched_setaffinity"), reason="Linux CPU affinity only")


def test_client_cpus_are_the_ones_the_runtime_is_not_pinned_to() -> None:
    allowed = sorted(os.sched_getaffinity(0))
    code = (
        "import os; from hoov_edge.runtime.bench import client_cpus; "
        f"os.sched_setaffinity(0, {{{allowed[0]}}}); print(sorted(client_cpus() or []))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    want = sorted(set(range(os.cpu_count() or 1)) - {allowed[0]})
    assert out.strip() == str(want)
    if len(allowed) == (os.cpu_count() or 1):  # this process is not pinned: the client may use any CPU
        assert client_cpus() is None


def test_pin_process_moves_a_child() -> None:
    allowed = sorted(os.sched_getaffinity(0))
    target = {allowed[-1]}
    code = "import os, sys; sys.stdin.readline(); print(sorted(os.sched_getaffinity(0)))"
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert pin_process(proc.pid, target)
    out, _ = proc.communicate("go\n", timeout=30)
    assert out.strip() == str(sorted(target))
    assert not pin_process(proc.pid, None) and not pin_process(proc.pid, set())
