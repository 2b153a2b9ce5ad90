# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --config configs/ppo/waypoint.yaml --env-kwargs time_cost:0.1 throttle_change_cost:0.5 sternway_cost:1.0 --output runs/wp_C
boat_gym/Waypoint-v0:
  n_envs: 32
  n_timesteps: 1000000.0
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=-0.5)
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
  env_kwargs:
    time_cost: 0.1
    throttle_change_cost: 0.5
    sternway_cost: 1.0
  seed: 0
