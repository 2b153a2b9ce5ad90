# Parameter-shared residual PPO on the multi-boat crossing task
# (rl-baselines3-zoo hyperparams format): every boat is one sub-env of one SB3
# VecEnv, all driven by one policy. n_envs agents = n_envs / num_boats worlds
# of num_boats boats, stepped in one batched World
# (boat_gym.multi.sb3.make_multi_sb3_vec_env("crossing", n_envs, num_boats=...)).
# The policy learns a correction to the collision-avoiding baseline
# (residual: avoid adds boat_gym.multi.evaluate.avoiding_policy's action to
# each action), so an untrained policy whose mean action is 0 drives as the
# baseline does. The first 4e5 steps train the critic alone (critic_warmup,
# the actor frozen, at critic_warmup_lr); then PPO at a constant 3e-5 with
# a small exploration noise (log_std_init -2). With residual control the
# action cost (0.5 per unit squared) is on the correction: it keeps the
# correction at 0 where the clip to [-1, 1] makes it idle (without it the
# rudder's correction drifted to +0.15 everywhere and the policy fell below
# the baseline). gamma 0.999 (gamma 0.99 made arriving sooner worth more
# than not colliding: 0.64 against 0.79 after 1.6e6 steps). The arrival
# bonus is 30 (the task's default 10): training reward only; success, the
# score, is unchanged. The shipped policy (models/multi_crossing) is this
# run (796,672 steps, rounded up to whole rollouts: 98 updates of 64 x 128,
# 802,816 steps) resumed at a constant 1e-5 to 2e6 steps:
#   python train/ppo.py --resume runs/multi_crossing/model.zip --n-timesteps 2.0e6 \
#       --hyperparams learning_rate:1.0e-5 --output runs/multi_crossing_2e6
# Train with
#   python train/ppo.py --config configs/ppo/multi_crossing.yaml       # -> runs/multi_crossing
# which ends by evaluating the policy and the avoiding baseline on the same
# worlds (eval.json: both, and their paired difference); again later with
#   python -m boat_gym.multi.evaluate --model runs/multi_crossing --baseline \
#       --scripted avoid --episodes 100 --seed 10000 --num-worlds 25
# Episodes are at most 400 steps (40 s); 16 worlds x 4 boats give 64 agents,
# n_steps 128 gives 8192 agent-steps per update.
boat_gym/multi/crossing:
  n_envs: 64
  n_timesteps: 796672
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[128, 128], log_std_init=-2.0)"
  normalize: true
  n_steps: 128
  batch_size: 1024
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  learning_rate: !!float 3e-5
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.02
  critic_warmup: !!float 4e5
  critic_warmup_lr: !!float 3e-4
  env_kwargs:
    num_boats: 4
    residual: avoid
    action_cost: 0.5
    arrival_bonus: 30.0
