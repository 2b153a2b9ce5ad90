# Residual PPO on boat_gym/Waypoint-v0 (rl-baselines3-zoo hyperparams format):
# the policy's action is a correction added to the LOS baseline's
# (env_kwargs residual: los; boat_gym.baselines.LOSGuidance, default gains),
# so every run starts from LOS's behaviour (1.00 of the evaluation episodes
# in 28.6 s) and learns what to change; the reward is the id's own of the
# applied controls, plus the shaping of configs/ppo/waypoint.yaml.
#   python train/ppo.py --config configs/ppo/waypoint_residual.yaml --output runs/waypoint_residual
# The first 1e5 steps train the critic alone (critic_warmup), so that the
# first policy updates follow the value of LOS's behaviour, not noise; the
# initial action std is 0.37 (log_std_init -1) so that exploration does not
# swamp the baseline's steering.
# Not yet a config that beats LOS: in every run the training success starts
# at 0.98-1.00 and falls as the policy moves away from LOS (the failures are
# time-outs). As it is, seeds 0 and 1: 0.81-0.84 training success at 4.3e5
# steps (stopped there; seed 0's 4e5 checkpoint finished 0.84 of 32 episodes
# in 35.2 s); with log_std_init -1.5 and a constant learning rate of 3e-5:
# 0.48 [0.38, 0.58] of 100 episodes in 48.1 s; of 1e-4: 0.88 [0.80, 0.93] in
# 36.1 s; at 1e-4 with a cost on the correction (--env-kwargs
# residual_cost:0.5): 0.99 [0.95, 1.00] in 31.8 s (residual_cost:0.1: 0.96
# in 35.1 s). LOS: 1.00 in 28.6 s.
boat_gym/Waypoint-v0:
  n_envs: 32
  n_timesteps: !!float 1e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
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
  critic_warmup: !!float 1e5
  env_kwargs:
    residual: los
    time_cost: 0.1
    throttle_change_cost: 0.5
    sternway_cost: 1.0
