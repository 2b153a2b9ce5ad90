# PPO on boat_gym/StationKeeping-v0 (rl-baselines3-zoo hyperparams format; see waypoint.yaml).
# Hold position and heading against a current for the last 20 s of 60.
# Waypoint-v0's settings with a longer horizon (gamma 0.995, 128-step rollouts:
# the hold is judged over 20 s = 200 steps); train with
#   python train/ppo.py --config configs/ppo/station_keeping.yaml --output runs/station_keeping
boat_gym/StationKeeping-v0:
  n_envs: 32
  n_timesteps: !!float 2e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64])"
  normalize: true
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  env_kwargs: {}
