# boat_gym PPO run, resolved config (loadable by train/ppo.py --config)
# command: python train/ppo.py --resume runs/multi_crossing_res/model.zip --n-timesteps 2.0e6 --hyperparams learning_rate:1.0e-5 --output runs/multi_crossing_res_b --eval-n-envs 100 --threads 1 --save-freq 400000 --no-progress-bar
boat_gym/multi/crossing:
  n_envs: 64
  n_timesteps: 2000000.0
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[128, 128], log_std_init=-2.0)
  normalize: true
  n_steps: 128
  batch_size: 1024
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  learning_rate: 1.0e-05
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.02
  critic_warmup: 400000.0
  critic_warmup_lr: 0.0003
  env_kwargs:
    num_boats: 4
    residual: avoid
    action_cost: 0.5
    arrival_bonus: 30.0
  seed: 0
