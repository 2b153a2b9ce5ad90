# Parameter-shared PPO on the multi-boat crossing task (rl-baselines3-zoo
# hyperparams format): every boat is one sub-env of one SB3 VecEnv, all
# driven by one policy. n_envs agents = n_envs / num_boats worlds of
# num_boats boats, stepped in one batched World
# (boat_gym.multi.sb3.make_multi_sb3_vec_env("crossing", n_envs, num_boats=...)).
# Train with
#   python train/ppo.py --config configs/ppo/multi_crossing.yaml       # -> runs/multi_crossing
# which ends by evaluating the policy and the scripted baseline on the same
# worlds (boat_gym.multi.evaluate); again later with
#   python -m boat_gym.multi.evaluate --model runs/multi_crossing --baseline \
#       --episodes 100 --seed 10000 --num-worlds 25
# The policy in models/multi_crossing is this run (1.2e6 steps, its first
# 699,776 in one process and the rest resumed from that checkpoint) resumed
# with --resume and --hyperparams n_timesteps:<N> to 2.4e6 and then 3.6e6
# steps (the last command is in models/multi_crossing/config.yaml).
# Episodes are at most 400 steps (40 s); 16 worlds x 4 boats give 64 agents,
# n_steps 64 gives 4096 agent-steps per update.
boat_gym/multi/crossing:
  n_envs: 64
  n_timesteps: !!float 3.6e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[128, 128], log_std_init=-0.5)"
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
