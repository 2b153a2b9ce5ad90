# RLlib PPO on boat_gym/StationKeeping-v4 (keys: train/rllib_ppo.py KEYS): StationKeeping-v2 with the
# averaged station offset observed, with configs/rllib/station_keeping.yaml's settings. Not trained yet:
#   python train/rllib_ppo.py --config configs/rllib/station_keeping_v4.yaml   # -> runs/rllib_station_keeping_v4
boat_gym/StationKeeping-v4:
  n_timesteps: 2.0e+6
  seed: 0
  num_env_runners: 0
  num_envs_per_env_runner: 32
  train_batch_size: 4096
  minibatch_size: 512
  num_epochs: 10
  lr: lin_3e-4
  gamma: 0.995
  lambda: 0.95
  clip_param: 0.2
  entropy_coeff: 0.0
  vf_loss_coeff: 0.5
  grad_clip: 0.5
  fcnet_hiddens: [64, 64]
  normalize_obs: true
  env_kwargs: {}
