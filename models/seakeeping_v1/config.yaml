# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --config runs/sea1_5e6/config.yaml --resume runs/sea1_5e6/model.zip --hyperparams n_timesteps:6e6 --output runs/sea1_6e6
boat_gym/Seakeeping-v1:
  n_envs: 32
  n_timesteps: 6000000.0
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
  env_kwargs: {}
  seed: 0
