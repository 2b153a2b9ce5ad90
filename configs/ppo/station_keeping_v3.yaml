# PPO on boat_gym/StationKeeping-v3 (rl-baselines3-zoo hyperparams format): StationKeeping-v2 on a slight
# sea (WMO 3) instead of a moderate one, the same reward and success.
#   python train/ppo.py --config configs/ppo/station_keeping_v3.yaml --output runs/station_keeping_v3
# The shipped policy (models/station_keeping_v3) is StationKeeping-v2's shipped policy (16e6 steps)
# resumed on this id for 3e6 steps at a constant learning rate of 1e-4:
#   python train/ppo.py --config configs/ppo/station_keeping_v3.yaml --resume models/station_keeping_v2/model.zip --output runs/sk3 --save-freq 500000
boat_gym/StationKeeping-v3:
  n_envs: 32
  n_timesteps: !!float 19e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"
  normalize: true
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  learning_rate: !!float 1e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  env_kwargs: {}
