# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --config models/path_follow/config.yaml --resume models/path_follow/model.zip --hyperparams n_timesteps:4500000 'env_kwargs:{cross_track_weight: 0.2, completion_bonus: 50.0}' --output runs/pf4 --no-baseline --no-progress-bar
boat_gym/PathFollow-v0:
  n_envs: 32
  n_timesteps: 4500000
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=-0.5)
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
  env_kwargs:
    cross_track_weight: 0.2
    completion_bonus: 50.0
  seed: 0
