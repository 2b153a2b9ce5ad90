# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --config runs/multi_2p4/config.yaml --resume runs/multi_2p4/model.zip --hyperparams n_timesteps:3.6e6 --output runs/multi_3p6 --eval-n-envs 100 --threads 1
boat_gym/multi/crossing:
  n_envs: 64
  n_timesteps: 3600000.0
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[128, 128], log_std_init=-0.5)
  normalize: true
  n_steps: 64
  batch_size: 1024
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  env_kwargs:
    num_boats: 4
  seed: 0
