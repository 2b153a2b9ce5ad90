# PPO on boat_gym/StationKeeping-v4 (rl-baselines3-zoo hyperparams format): StationKeeping-v2 with the
# exponential average of the station offset (10 s) observed beside the offset itself.
#   python train/ppo.py --config configs/ppo/station_keeping_v4.yaml --output runs/station_keeping_v4
# The policy in models/station_keeping_v4 starts from StationKeeping-v2's shipped policy, its first
# layers given zero weights for the two new entries (it acts as -v2's until training weighs them):
#   python train/extend_observation.py --model models/station_keeping_v2 --env boat_gym/StationKeeping-v4 --output runs/sk4_start
#   python train/ppo.py --config configs/ppo/station_keeping_v4.yaml --resume runs/sk4_start/model.zip --hyperparams n_timesteps:20000000 learning_rate:1e-4 --output runs/sk4 --save-freq 500000
boat_gym/StationKeeping-v4:
  n_envs: 32
  n_timesteps: !!float 13.5e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"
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
