# PPO on boat_gym/Waypoint-v0 (rl-baselines3-zoo hyperparams format), default
# env settings (sea state 4 FFT ocean, wave-particle wake).
#   python train/ppo.py --config configs/ppo/waypoint.yaml --output runs/waypoint
# Tuned for wall time on 2 CPU cores: 32 boats stepped in one batched world
# (throughput grows with the batch), short rollouts (32 x 64 = 2048 steps per
# update) for many updates, a small net; log_std_init=-0.5 (initial action
# std 0.6 instead of 1: fewer saturated actions). 1e6 steps: at 5e5 the
# policy finished 0.96 of its evaluation episodes, slower than LOS; at 1e6,
# 1.00 in 0.94x LOS's time (models/waypoint/eval.json; 47 min at 356 steps/s
# with three runs sharing the 2 cores, about 11 min alone).
boat_gym/Waypoint-v0:
  n_envs: 32
  n_timesteps: !!float 1e6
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
