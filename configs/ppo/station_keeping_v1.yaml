# PPO on boat_gym/StationKeeping-v1 (rl-baselines3-zoo hyperparams format): StationKeeping-v0's task on the marine physics (crossflow and transom drag); station_keeping.yaml's settings with Waypoint-v1's initial action noise.
#   python train/ppo.py --config configs/ppo/station_keeping_v1.yaml --output runs/station_keeping_v1
# Trained with the task's optional shaping (env_kwargs): a linear distance and heading-error cost, a
# bonus per step inside the success tolerances and one that grows with the unbroken hold; evaluate on
# the id's own reward with
#   train/evaluate.py --model <run> --env-kwargs distance_cost:0 heading_error_cost:0 inside_bonus:0 hold_bonus:0
# The shipped policy (models/station_keeping_v1) is 2e6 steps of this config without the shaping
# (env_kwargs {}), resumed with the first three shaping terms to 3e6, 4e6, 6e6 and 7e6 steps, then
# with all four to 9e6, then at a constant learning rate of 1e-4 to 11.5e6 (--resume applies the
# config's learning rate), then at 1e-4 with a position kernel 1.5 m wide to 15.5e6; its
# config.yaml holds the last command:
#   python train/ppo.py --config configs/ppo/station_keeping_v1.yaml --resume models/station_keeping_v1/model.zip --hyperparams n_timesteps:15500000 learning_rate:1e-4 --env-kwargs position_scale:1.5 --output runs/sk1n --save-freq 500000
# A run trained with position_scale set evaluates on the id's own reward with position_scale:4
# beside the four zeros above.
boat_gym/StationKeeping-v1:
  n_envs: 32
  n_timesteps: !!float 11.5e6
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
  env_kwargs: {distance_cost: 0.05, heading_error_cost: 0.5, inside_bonus: 0.5, hold_bonus: 1.0}
