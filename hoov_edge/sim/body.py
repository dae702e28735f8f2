"""Randomised bodies: stature and segment lengths from standard anthropometric ratios.

Segment fractions of stature H after Drillis & Contini (1966) as reproduced in Winter, *Biomechanics and
Motor Control of Human Movement* (Fig. 4.1): upper arm 0.186 H, forearm 0.146 H, hand 0.108 H,
shoulder (biacromial) width 0.259 H, shoulder height 0.818 H, eye height 0.936 H, hip (greater
trochanter) height 0.530 H. Each segment gets an independent +-5 % jitter per body.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

HEIGHT_MEAN = 1.72  # m
HEIGHT_SD = 0.09  # m
HEIGHT_RANGE = (1.50, 1.95)  # m


@dataclass(frozen=True)
class Body:
    """One simulated user. Lengths in metres."""

    id: str
    seed: int
    height: float
    upper_arm: float  # shoulder joint centre -> elbow joint centre
    forearm: float  # elbow -> wrist joint centre
    hand: float  # wrist -> fingertip
    shoulder_half_width: float  # torso midline -> shoulder joint centre
    shoulder_height: float  # floor -> shoulder joint centre
    hip_height: float  # floor -> lumbar pivot of the torso
    eye_height: float  # floor -> eyes
    eye_forward: float  # neck axis -> eyes, forward
    wrist_radius: float  # wrist half thickness (dorsal skin above the joint centre)

    @property
    def arm_length(self) -> float:
        return self.upper_arm + self.forearm

    @property
    def tpose_neck_wrist(self) -> float:
        """Distance neck (torso midline at shoulder height) -> wrist in a T-pose."""
        return self.shoulder_half_width + self.arm_length

    @property
    def clavicle(self) -> float:
        """Sternoclavicular joint -> shoulder joint centre (model: SC 2 cm lateral of the midline)."""
        return self.shoulder_half_width - 0.02

    def to_meta(self) -> dict[str, object]:
        d = asdict(self)
        d["arm_length"] = self.arm_length
        d["tpose_neck_wrist"] = self.tpose_neck_wrist
        return d


def sample_body(seed: int) -> Body:
    """A deterministic body for ``seed``: H ~ N(1.72, 0.09) m clipped to [1.50, 1.95]."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 0xB0D1]))
    h = float(np.clip(rng.normal(HEIGHT_MEAN, HEIGHT_SD), *HEIGHT_RANGE))

    def j() -> float:
        return float(rng.uniform(0.95, 1.05))

    shoulder_w = 0.259 * h * j()
    return Body(
        id=f"body-{int(seed):d}",
        seed=int(seed),
        height=h,
        upper_arm=0.186 * h * j(),
        forearm=0.146 * h * j(),
        hand=0.108 * h * j(),
        # joint centres sit about 3 cm medial of the acromion
        shoulder_half_width=0.5 * shoulder_w - 0.03,
        shoulder_height=0.818 * h * j() - 0.03,
        hip_height=0.530 * h * j(),
        eye_height=0.936 * h,
        eye_forward=0.08 * j(),
        wrist_radius=float(rng.uniform(0.018, 0.026)),
    )
