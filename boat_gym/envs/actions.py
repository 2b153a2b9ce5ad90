"""Action coding: user actions (continuous or Discrete(15)) to (B, 2) [throttle, rudder]."""

from __future__ import annotations

import numpy as np

__all__ = ["DISCRETE_THROTTLE", "DISCRETE_RUDDER", "discrete_to_continuous", "validate_actions"]

DISCRETE_THROTTLE = (-1.0, -0.5, 0.0, 0.5, 1.0)
DISCRETE_RUDDER = (-1.0, 0.0, 1.0)


def discrete_to_continuous(a: np.ndarray) -> np.ndarray:
    """Discrete(15) indices -> (throttle, rudder): index = 3 * throttle_i + rudder_i."""
    a = np.asarray(a, dtype=np.int64)
    return np.stack([np.take(DISCRETE_THROTTLE, a // 3), np.take(DISCRETE_RUDDER, a % 3)], axis=-1)


def validate_actions(actions, action_type: str, num: int) -> np.ndarray:
    """(num, 2) float64 [throttle, rudder] from user actions; ValueError on bad input."""
    if action_type == "discrete":
        a = np.asarray(actions)
        if a.shape not in ((num,), () if num == 1 else (num,)):
            raise ValueError(
                f"action must be an integer in [0, 14] (shape {(num,) if num > 1 else ()}), got shape {a.shape}"
            )
        if not np.issubdtype(a.dtype, np.integer):
            if not np.all(np.isfinite(a.astype(np.float64))) or np.any(a != np.round(a)):
                raise ValueError(f"action must be an integer in [0, 14], got {actions!r}")
        a = a.astype(np.int64).reshape(num)
        if np.any(a < 0) or np.any(a > 14):
            raise ValueError(f"action must be an integer in [0, 14], got {actions!r}")
        return discrete_to_continuous(a)
    if np.iscomplexobj(actions):
        raise ValueError(
            f"action must be real numbers [throttle, rudder] in [-1, 1], got {actions!r}"
        )
    try:
        a = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"action must be numbers [throttle, rudder] in [-1, 1], got {actions!r}"
        ) from exc
    expect = (2,) if num == 1 else (num, 2)
    if a.shape != expect and not (num == 1 and a.shape == (1, 2)):
        raise ValueError(
            f"action must have shape {expect} ([throttle, rudder] in [-1, 1]), got {a.shape}"
        )
    a = a.reshape(num, 2)
    if not np.isfinite(a).all():
        raise ValueError(f"action must be finite [throttle, rudder] in [-1, 1], got {actions!r}")
    return np.minimum(np.maximum(a, -1.0), 1.0)  # np.clip, with less overhead
