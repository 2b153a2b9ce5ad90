# PPO on boat_gym/PathFollow-v0 (rl-baselines3-zoo hyperparams format; see waypoint.yaml).
# Follow a curved path (cross-track error, progress along the path).
# Waypoint-v0's settings with Waypoint-v1's initial action noise, 3e6 steps; train with
#   python train/ppo.py --config configs/ppo/path_follow.yaml --output runs/path_follow
# The shipped policy (models/path_follow): 1e6 steps, resumed twice for 1e6 with --resume, then
# 1.5e6 more with a stronger cross-track term and completion bonus as shaping (scored on the id's
# own reward: train/evaluate.py --env-kwargs cross_track_weight:0.05 completion_bonus:20):
#   python train/ppo.py --config <the 3e6 run>/config.yaml --resume <the 3e6 run>/model.zip \
#       --hyperparams n_timesteps:4500000 "env_kwargs:{cross_track_weight: 0.2, completion_bonus: 50.0}"
boat_gym/PathFollow-v0:
  n_envs: 32
  n_timesteps: !!float 3e6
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
