# PPO on boat_gym/Seakeeping-v0 (rl-baselines3-zoo hyperparams format; see waypoint.yaml).
# Hold a commanded course and speed across the waves, with little slamming and roll.
# Same settings as Waypoint-v0 (tuned there); train with
#   python train/ppo.py --config configs/ppo/seakeeping.yaml --output runs/seakeeping
# Trained with Seakeeping-v1's linear speed- and course-error costs as shaping (env_kwargs; 0 in -v0:
# the kernels alone are flat far from the command); evaluate on the id's own reward with
#   train/evaluate.py --model <run> --env-kwargs speed_error_cost:0 course_error_cost:0
# The shipped policy (models/seakeeping) is 1e6 steps of this config without the costs on the physics
# before the exact hydrostatic moments, resumed on the current physics with them to 4e6 steps (the
# command is in its config.yaml).
boat_gym/Seakeeping-v0:
  n_envs: 32
  n_timesteps: !!float 4e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64])"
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
  env_kwargs: {speed_error_cost: 0.25, course_error_cost: 0.5}
