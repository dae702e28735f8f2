"""hoov-edge: HOOV inertial out-of-view hand tracking, from training checkpoint to edge runtime and firmware."""

__version__ = "0.1.0"
