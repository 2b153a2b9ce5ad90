# PPO on boat_gym/StationKeeping-v2 (rl-baselines3-zoo hyperparams format): StationKeeping-v1 with the
# heading free (weathervaning: scored on the position alone), its own reward the shaping -v1 was trained with.
#   python train/ppo.py --config configs/ppo/station_keeping_v2.yaml --output runs/station_keeping_v2
# The shipped policy (models/station_keeping_v2) is StationKeeping-v1's policy at 9e6 steps (shipped
# in models/station_keeping_v1 up to commit 54136c6: git show 54136c6:models/station_keeping_v1/model.zip
# and vecnormalize.pkl) resumed on this id for 3.5e6 steps with a constant learning rate (--resume
# applies the config's learning rate, epochs, ...):
#   python train/ppo.py --config configs/ppo/station_keeping_v2.yaml --resume models/station_keeping_v1/model.zip --hyperparams n_timesteps:12500000 learning_rate:1e-4 --output runs/sk2
# then resumed at a constant learning rate of 5e-5: 1.5e6 steps to its 14.0e6-step checkpoint (that run
# was stopped there), and 2e6 more from that checkpoint (the shipped model, 16e6 steps in all):
#   python train/ppo.py --config configs/ppo/station_keeping_v2.yaml --resume runs/sk2/model.zip --hyperparams n_timesteps:20000000 learning_rate:5e-5 --output runs/sk2c --save-freq 500000
#   python train/ppo.py --config configs/ppo/station_keeping_v2.yaml --resume runs/sk2c/checkpoints/ppo_14002560_steps.zip --hyperparams n_timesteps:16000000 learning_rate:5e-5 --output runs/sk2d --save-freq 500000
boat_gym/StationKeeping-v2:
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
