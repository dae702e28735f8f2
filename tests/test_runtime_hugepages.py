"""The console script's restart with glibc's huge-page malloc: when it applies, and what it runs."""

from __future__ import annotations

import subprocess
import sys

from hoov_edge.runtime.hugepages import TUNABLE, anon_huge_pages_mb, reexec_plan

GLIBC = ("glibc", (2, 36))


def test_restarts_streaming_commands_once_with_the_tunable() -> None:
    plan = reexec_plan(["run", "--replay", "x.mcap"], {"PATH": "/bin"}, "linux", GLIBC)
    assert plan is not None
    args, env = plan
    assert args == [sys.executable, "-m", "hoov_edge", "run", "--replay", "x.mcap"]
    assert env["GLIBC_TUNABLES"] == TUNABLE and env["PATH"] == "/bin"
    # other tunables are kept; the restarted process (tunable present) does not restart again
    _, env2 = reexec_plan(["bench"], {"GLIBC_TUNABLES": "glibc.malloc.arena_max=2"}, "linux", GLIBC)  # type: ignore[misc]
    assert env2["GLIBC_TUNABLES"] == f"glibc.malloc.arena_max=2:{TUNABLE}"
    assert reexec_plan(["demo"], env2, "linux", GLIBC) is None


def test_no_restart_where_it_does_not_apply() -> None:
    assert reexec_plan(["export", "--checkpoint", "c"], {}, "linux", GLIBC) is None  # not a streaming command
    assert reexec_plan([], {}, "linux", GLIBC) is None
    assert reexec_plan(["run"], {}, "darwin", GLIBC) is None
    assert reexec_plan(["run"], {}, "linux", ("musl", (1, 2))) is None
    assert reexec_plan(["run"], {}, "linux", ("glibc", (2, 31))) is None  # no hugetlb tunable before 2.35
    assert reexec_plan(["run"], {"HOOV_EDGE_NO_HUGEPAGES": "1"}, "linux", GLIBC) is None
    assert reexec_plan(["run"], {"HOOV_EDGE_NO_HUGEPAGES": "0"}, "linux", GLIBC) is not None


def test_console_entry_runs_the_cli_after_the_restart() -> None:
    """The real entry point in a child process: `bench --help` (restarted first where the plan says so)
    still ends in the CLI's help for that command; the huge-page probe gives a number or None."""
    code = (
        "import sys; sys.argv = ['hoov-edge', 'bench', '--help']; "
        "from hoov_edge.runtime.hugepages import entry; entry()"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "bench" in out.stdout.splitlines()[0] and "--realtime" in out.stdout
    v = anon_huge_pages_mb()
    assert v is None or v >= 0.0
