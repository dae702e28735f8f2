"""Shared pytest configuration."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

# Keep numeric libraries to one thread per test process: the CI machine has 2 cores.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO


@pytest.fixture(scope="session")
def broad_dir() -> Path:
    path = REPO / "data" / "broad"
    assert path.is_dir(), f"BROAD data missing at {path}"
    return path


# The everyday loop is `python -m pytest -m "not slow"`; CI runs everything. A test is slow when it exports
# a paper-size network, builds or fuzzes the firmware, or streams in real time for seconds (each took
# > 3 s on a quiet 2-core machine). Whole files and single tests here, or @pytest.mark.slow in place.
SLOW_FILES = frozenset(
    {
        "test_export_rmt_split.py",
        "test_export_prior.py",
        "test_export_pipeline.py",
        "test_export_htp_precision.py",
        "test_export_paper.py",
        "test_export_inplace.py",
        "test_export_cpufuse.py",
        "test_evaluate_onnx.py",
        "test_firmware_fuzz.py",
        "test_firmware_host.py",
        "test_firmware_cross.py",
        "test_firmware_lint.py",
        "test_firmware_west.py",
        "test_firmware_clock.py",
        "test_models_shipped.py",
        "test_runtime_bench.py",
        "test_runtime_bench_affinity.py",
        "test_runtime_live.py",
        "test_export_mobile.py",
        "test_export_qnn_context.py",
        "test_export_litert.py",
        "test_headset_browser.py",
    }
)
# single tests of otherwise quick files (> 3 s each on this machine)
SLOW_TESTS = frozenset(
    {
        "test_data_import.py::test_memory_is_bounded_by_the_block_size",
        "test_headset_spec.py::test_the_headset_leaving_out_of_view_stops_hoov_poses",
        "test_headset_cli.py::test_demo_view_feeds_a_viewer_with_ground_truth",
        "test_fusion_stress.py::test_stress_signals_are_the_derivatives_of_the_pose",
        "test_runtime_cli.py::test_record_then_run_on_the_recording",
        "test_headset_web_bundle.py::test_committed_bundle_matches_a_fresh_build",
        "test_headset_spec.py::test_status_t_and_pose_t_share_one_timeline_in_a_replay",
        "test_fusion_orient_eval.py::test_leave_one_out_scores_each_trial_with_the_other_trials_choice",
    }
)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        name = f"{item.path.name}::{item.name.split('[')[0]}"
        if item.path.name in SLOW_FILES or name in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
