# PPO on boat_gym/Waypoint-v1 (rl-baselines3-zoo hyperparams format): Waypoint
# on a WMO 5 sea with a 0.3-1.0 m/s current, scored by time, propulsive energy
# and slamming, with a cost on throttle swings. Waypoint-v0's settings, 1e6 steps.
#   python train/ppo.py --config configs/ppo/waypoint_v1.yaml --output runs/waypoint_v1
boat_gym/Waypoint-v1:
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
