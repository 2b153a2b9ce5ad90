# RLlib PPO on boat_gym/Seakeeping-v1 (keys: train/rllib_ppo.py KEYS): Seakeeping-v0's task on the
# marine physics, with configs/rllib/seakeeping.yaml's settings. Not trained yet:
#   python train/rllib_ppo.py --config configs/rllib/seakeeping_v1.yaml   # -> runs/rllib_seakeeping_v1
boat_gym/Seakeeping-v1:
  n_timesteps: 1.0e+6
  seed: 0
  num_env_runners: 0
  num_envs_per_env_runner: 32
  train_batch_size: 2048
  minibatch_size: 512
  num_epochs: 10
  lr: lin_3e-4
  gamma: 0.99
  lambda: 0.95
  clip_param: 0.2
  entropy_coeff: 0.0
  vf_loss_coeff: 0.5
  grad_clip: 0.5
  fcnet_hiddens: [64, 64]
  normalize_obs: true
  env_kwargs: {}
