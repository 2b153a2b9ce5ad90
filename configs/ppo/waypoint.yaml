# PPO on boat_gym/Waypoint-v0 (rl-baselines3-zoo hyperparams format), default
# env settings (sea state 4 FFT ocean, wave-particle wake).
#   python train/ppo.py --config configs/ppo/waypoint.yaml --output runs/waypoint
# Tuned for wall time on 2 CPU cores: 32 boats stepped in one batched world
# (throughput grows with the batch), short rollouts (32 x 64 = 2048 steps per
# update) for many updates, a small net; log_std_init=-0.5 (initial action
# std 0.6 instead of 1: fewer saturated actions). Measured: 5e5 steps in
# 11.8 min (706 steps/s, 2 CPU cores shared with other jobs) for 96%
# [90%, 98%] deterministic success over 100 episodes (models/waypoint/eval.json).
boat_gym/Waypoint-v0:
  n_envs: 32
  n_timesteps: !!float 5e5
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"
  normalize: true
  n_steps: 64
  batch_size: 512
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  env_kwargs: {}
