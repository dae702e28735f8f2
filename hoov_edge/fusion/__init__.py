"""Sensor fusion: orientation EKF, strap-mount calibration, head-pose resampling, features X/S, pinch.

numpy only (no torch, no scipy): this package runs in the live runtime and in training-data preparation,
with the same code (see docs/fusion.md).
"""
