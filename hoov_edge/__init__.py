"""hoov-edge: HOOV inertial out-of-view hand tracking, from training checkpoint to edge runtime."""

__version__ = "0.1.0"
