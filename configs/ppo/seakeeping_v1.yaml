# PPO on boat_gym/Seakeeping-v1 (rl-baselines3-zoo hyperparams format): Seakeeping-v0's task on the marine physics (crossflow and transom drag) with linear speed- and course-error costs; seakeeping.yaml's settings with Waypoint-v1's initial action noise.
#   python train/ppo.py --config configs/ppo/seakeeping_v1.yaml --output runs/seakeeping_v1
# The shipped policy (models/seakeeping_v1) is a 1e6-step run of this config resumed 1e6 steps at a
# time to 6e6 (--hyperparams n_timesteps:<N> --resume <the last model>; the last command is in its
# config.yaml). Each resume restarts the linear learning-rate schedule at the resumed fraction.
boat_gym/Seakeeping-v1:
  n_envs: 32
  n_timesteps: !!float 6e6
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
