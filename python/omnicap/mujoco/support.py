"""The support region of a configuration's foot, on world points: the disk of
radius w (the paper's model) or the sole rectangle of ``[robot.sole]``
(docs/model.md section 11).

The soles do not turn: both stay parallel to the world x axis (the robot
faces +x), so the support frame is the world frame translated to the support
sole and, for left support, mirrored in y. Both shapes are symmetric under
that mirror, so an offset from a sole's centre in world axes is a
support-frame point. The sole's tests and nearest points are omnicap's own
(``omnicap.Model``: ``foot_contains``, ``nearest_cop``, ``hull_contains``,
``hull_nearest``, the ones the solver, controller and LIPM simulator use);
the disk's are the walker's closed forms.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np


def segment_fraction(p, a, b) -> float:
    """The position of p's projection along the segment from a to b, clipped
    to [0, 1] (0 at a, 1 at b; 0 when a = b): the load fraction on b of a
    point between two soles, and the capsule's nearest segment point."""
    ab = b - a
    return float(np.clip(np.dot(p - a, ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0))


class SupportShape:
    """Each foot's support region (world xy points [m])."""

    def __init__(self, model) -> None:
        self.model = model  # omnicap.Model
        # (length_m, width_m), or None for the disk of radius w
        self.sole_m: Optional[tuple] = model.sole_m
        # w: the disk's radius; a sole's inner radius min(L, W) / 2
        self.w = float(model.foot_radius_m)

    @property
    def is_sole(self) -> bool:
        return self.sole_m is not None

    def contains(self, p, centre) -> bool:
        """Whether p lies strictly inside the foot at ``centre`` (P0 of one
        foot; balanced): |p - s| < w, or |x| < L/2 and |y| < W/2."""
        if self.sole_m is None:
            return float(np.hypot(*(p - centre))) < self.w
        return bool(self.model.foot_contains(p - centre))

    def nearest(self, p, centre) -> np.ndarray:
        """The point of the foot at ``centre`` nearest p (p itself inside): the
        paper's CoP; for the disk s + (p - s) w / |p - s| outside it, for the
        sole p clamped to the rectangle (feet.md F2)."""
        rel = p - centre
        if self.sole_m is None:
            r = float(np.hypot(*rel))
            if r > self.w:
                rel = rel * (self.w / r)
            return centre + rel
        return centre + np.array(self.model.nearest_cop(rel))

    def clip_offset(self, delta) -> np.ndarray:
        """An offset from a sole's centre clipped into the foot (the CoP of one
        sole in double support)."""
        return self.nearest(delta, np.zeros(2))

    def hull_contains(self, p, a, b) -> bool:
        """Whether p lies strictly inside the hull of the feet at a and b (the
        capsule P0, model.md section 4; for the sole, the hull of both
        rectangles, feet.md F3)."""
        if self.sole_m is None:
            k = segment_fraction(p, a, b)
            return float(np.hypot(*(p - (a + k * (b - a))))) < self.w
        return bool(self.model.hull_contains(p - a, b - a))

    def hull_nearest(self, p, a, b) -> np.ndarray:
        """The point of the closed hull of the feet at a and b nearest p (p
        itself inside): the double-support CoP (extended model E2; feet.md F3)."""
        if self.sole_m is None:
            c = a + segment_fraction(p, a, b) * (b - a)
            dc = float(np.hypot(*(p - c)))
            return c + (p - c) * (self.w / dc) if dc > self.w else np.array(p, dtype=float)
        return a + np.array(self.model.hull_nearest(p - a, b - a))

    def ankle_limit_mps(self, omega0: float, direction_rad: float) -> float:
        """The largest CoM velocity change from rest that the ankles alone hold
        in the LIPM, pushed in ``direction_rad``: the foot's boundary distance
        in that direction times omega0 (w omega0 for the disk)."""
        if self.sole_m is None:
            return self.w * omega0
        hx, hy = 0.5 * self.sole_m[0], 0.5 * self.sole_m[1]
        c, s = abs(math.cos(direction_rad)), abs(math.sin(direction_rad))
        along = hx / c if c > 0.0 else math.inf
        across = hy / s if s > 0.0 else math.inf
        return min(along, across) * omega0
