"""Registration of the boat_gym environment ids with Gymnasium."""

from __future__ import annotations

ENV_IDS: tuple[str, ...] = ()


def register_envs() -> None:
    """Register every boat_gym id (idempotent)."""
