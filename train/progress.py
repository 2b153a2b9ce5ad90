"""What a training run shows and keeps while it learns: SB3 callbacks and a
logger output for :mod:`train.ppo`.

* :func:`episode_stats_callback`: per rollout, the mean per-episode sum of
  every reward term and the fraction of episodes ending for each reason
  (TensorBoard ``episode/...``), and one row per finished training episode
  for the learning curve (:mod:`train.report`);
* :func:`progress_bar_callback`: SB3's rich progress bar over the steps PPO
  really runs (:func:`planned_timesteps`: whole rollouts);
* :func:`one_line_output`: one console line per log dump instead of SB3's
  table (steps, mean return, success and length of the last 100 episodes,
  how they ended, steps/s, time left).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "planned_timesteps",
    "episode_stats_callback",
    "progress_bar_callback",
    "one_line_output",
]


def planned_timesteps(remaining: int, n_envs: int, n_steps: int) -> int:
    """The steps PPO runs for ``remaining`` requested: whole rollouts of
    ``n_steps x n_envs`` (it stops at the first rollout end past the total)."""
    rollout = int(n_envs) * int(n_steps)
    return -(-max(int(remaining), 0) // rollout) * rollout


def episode_stats_callback():
    from stable_baselines3.common.callbacks import BaseCallback

    class EpisodeStatsCallback(BaseCallback):
        """Logs, per rollout, the mean per-episode sum of every ``reward_<term>``
        and the fraction of episodes ending for each reason (``episode/...``),
        and keeps one row per finished episode (``self.rows``: steps at its
        end, return, length, success, reason) for the learning curve.
        Multi-boat padding (an agent out before its world ends) is no episode."""

        def _on_training_start(self) -> None:
            self._sums: dict[str, np.ndarray] = {}
            self._ended: list[tuple[dict, str]] = []
            if not hasattr(self, "rows"):
                self.rows: list[dict] = []

        def _on_step(self) -> bool:
            infos, dones = self.locals["infos"], self.locals["dones"]
            n = len(infos)
            for k in infos[0]:
                if k.startswith("reward_") and k not in self._sums:
                    self._sums[k] = np.zeros(n)
            for i, info in enumerate(infos):
                for k in self._sums:
                    self._sums[k][i] += info.get(k, 0.0)
                if dones[i]:
                    if "episode" in info:
                        reason = (
                            "time_limit"
                            if info.get("TimeLimit.truncated")
                            else str(info.get("termination_reason", ""))
                        )
                        self._ended.append(({k: s[i] for k, s in self._sums.items()}, reason))
                        self.rows.append(
                            {
                                "timesteps": int(self.num_timesteps),
                                "return": float(info["episode"]["r"]),
                                "length": int(info["episode"]["l"]),
                                "success": int(bool(info.get("is_success"))),
                                "reason": reason,
                            }
                        )
                    for s in self._sums.values():
                        s[i] = 0.0
            return True

        def _on_rollout_end(self) -> None:
            if not self._ended:
                return
            for k in self._ended[0][0]:
                self.logger.record(f"episode/{k}", float(np.mean([e[0][k] for e in self._ended])))
            reasons = [e[1] for e in self._ended]
            for r in sorted(set(reasons)):
                self.logger.record(f"episode/end_{r}", reasons.count(r) / len(reasons))
            self._ended = []

    return EpisodeStatsCallback()


def progress_bar_callback(total: int):
    from stable_baselines3.common.callbacks import ProgressBarCallback

    class ProgressBar(ProgressBarCallback):
        """SB3's bar with the total PPO will run (whole rollouts)."""

        def _on_training_start(self) -> None:
            from tqdm.rich import tqdm

            self.pbar = tqdm(total=int(total), unit="steps")

    return ProgressBar()


def _clock(seconds: float) -> str:
    s = int(max(seconds, 0))
    return (
        f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"
    )


def one_line_output(end: int, episodes):
    """An SB3 logger output writing one console line per dump (steps of
    ``end``, the last 100 episodes of ``episodes.rows``, steps/s, time left)."""
    from stable_baselines3.common.logger import KVWriter

    class OneLine(KVWriter):
        def write(self, key_values, key_excluded, step=0) -> None:
            steps = int(key_values.get("time/total_timesteps", step))
            fps = float(key_values.get("time/fps", 0.0))
            elapsed = float(key_values.get("time/time_elapsed", 0.0))
            parts = [f"{steps:>10,d}/{end:,d} steps ({100.0 * steps / max(end, 1):3.0f}%)"]
            rows = episodes.rows[-100:]
            if rows:
                parts.append(f"return {np.mean([r['return'] for r in rows]):8.2f}")
                parts.append(f"success {np.mean([r['success'] for r in rows]):4.2f}")
                parts.append(f"length {np.mean([r['length'] for r in rows]):4.0f}")
            else:
                parts.append("no episode ended yet")
            ends = {k[len("episode/end_") :]: v for k, v in key_values.items()
                    if k.startswith("episode/end_")}  # fmt: skip
            if ends:
                parts.append("ends " + " ".join(f"{k} {v:.2f}" for k, v in sorted(ends.items())))
            left = (end - steps) / fps if fps > 0 else float("nan")
            parts.append(f"{fps:4.0f} steps/s, {_clock(elapsed)} elapsed, ~{_clock(left)} left"
                         if fps > 0 else f"{_clock(elapsed)} elapsed")  # fmt: skip
            print(" | ".join(parts), flush=True)

        def close(self) -> None:
            pass

    return OneLine()
