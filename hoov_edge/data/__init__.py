"""Session recording format (MCAP container, numpy only) and data splits."""

from hoov_edge.data.session import (
    FORMAT_VERSION,
    GroundTruth,
    HandStream,
    ImuStream,
    Label,
    PoseStream,
    Session,
    SessionFormatError,
    SessionWriter,
    handoffs,
    orientation_eval_arrays,
    orientation_eval_file,
    read_meta,
    read_session,
    write_session,
)
from hoov_edge.data.splits import split_for_body, split_paths

__all__ = [
    "FORMAT_VERSION",
    "GroundTruth",
    "HandStream",
    "ImuStream",
    "Label",
    "PoseStream",
    "Session",
    "SessionFormatError",
    "SessionWriter",
    "handoffs",
    "orientation_eval_arrays",
    "orientation_eval_file",
    "read_meta",
    "read_session",
    "split_for_body",
    "split_paths",
    "write_session",
]
