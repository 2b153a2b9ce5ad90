# PPO on boat_gym/StationKeeping-v0 (rl-baselines3-zoo hyperparams format; see waypoint.yaml).
# Hold position and heading against a current for the last 20 s of 60.
# Waypoint-v0's settings with a longer horizon (gamma 0.995, 128-step rollouts:
# the hold is judged over 20 s = 200 steps); train with
#   python train/ppo.py --config configs/ppo/station_keeping.yaml --output runs/station_keeping
# Trained with the task's optional shaping (env_kwargs, as StationKeeping-v1's config); evaluate on
# the id's own reward with
#   train/evaluate.py --model <run> --env-kwargs distance_cost:0 heading_error_cost:0 inside_bonus:0 hold_bonus:0
# The shipped policy (models/station_keeping) is 2e6 steps of this config without the shaping on
# the physics before the exact hydrostatic moments, resumed on the current physics with it to
# 4.5e6 steps and again to 6e6 (the command is in its config.yaml).
boat_gym/StationKeeping-v0:
  n_envs: 32
  n_timesteps: !!float 6e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64])"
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
