# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --config configs/ppo/station_keeping_v1.yaml --resume models/station_keeping_v1/model.zip --hyperparams n_timesteps:15500000 learning_rate:1e-4 --env-kwargs position_scale:1.5 --output runs/sk1n --threads 1 --save-freq 500000 --no-progress-bar
boat_gym/StationKeeping-v1:
  n_envs: 32
  n_timesteps: 15500000
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=-0.5)
  normalize: true
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  learning_rate: 1e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  env_kwargs:
    distance_cost: 0.05
    heading_error_cost: 0.5
    inside_bonus: 0.5
    hold_bonus: 1.0
    position_scale: 1.5
  seed: 0
