# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --config configs/ppo/station_keeping_v2.yaml --resume runs/sk2c/checkpoints/ppo_14002560_steps.zip --hyperparams n_timesteps:16000000 learning_rate:5e-5 --output runs/sk2d --save-freq 500000 --no-progress-bar
boat_gym/StationKeeping-v2:
  n_envs: 32
  n_timesteps: 16000000
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=-0.5)
  normalize: true
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  learning_rate: 5e-5
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  env_kwargs: {}
  seed: 0
