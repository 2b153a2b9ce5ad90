# PPO on boat_gym/Waypoint-v0 (rl-baselines3-zoo hyperparams format), default
# env settings (sea state 4 FFT ocean, wave-particle wake).
#   python train/ppo.py --config configs/ppo/waypoint.yaml --output runs/waypoint
# Tuned for wall time on 2 CPU cores: 32 boats stepped in one batched world
# (throughput grows with the batch), short rollouts (32 x 64 = 2048 steps per
# update) for many updates, a small net; log_std_init=-0.5 (initial action
# std 0.6 instead of 1: fewer saturated actions); 1e6 steps.
# Training reward shaping (env_kwargs; the id's score, the time to finish, is
# unchanged): a time cost of 0.1 per step (the id's 0.01), a throttle-change
# cost of 0.5 per unit (-v1's) and a sternway cost of 1 per m/s. On the
# current physics, 100 evaluation episodes against LOS's 1.00 in 28.6 s:
# on the id's own reward 1.00 in 39.4 s (throttle astern in 47% of its
# steps, stern first in 17%, sliding through its turns at 80 deg of drift);
# with the throttle-change cost alone 0.98 in 37.3 s; with the time cost
# too 0.99 in 33.6 s (24% of its steps stern first); with all three 0.97 in
# 27.7 s (0.4% stern first, 29 deg of drift; shipped in models/waypoint)
# and, by the README's command after a 0.1% change to the sternway term,
# 0.92 in 33.8 s, and with --seed 1 0.95 in 33.2 s; with the time cost 0.2,
# 0.97 in 30.6 s. For 2e6 steps (--n-timesteps 2e6): 0.99 in 28.1 s (seed 0)
# and 0.91 in 33.1 s (seed 1); the failures are time-outs looping round a waypoint.
# With gamma 0.995 (1e6 steps): 0.99 in 32.8 s (seed 0), 0.97 in 30.7 s (seed 1).
# With a braking cost (--env-kwargs braking_cost:0.2): 0.92 in 33.7 s (seed 0),
# 0.86 in 40.4 s (seed 1). Residual PPO on LOS: configs/ppo/waypoint_residual.yaml.
boat_gym/Waypoint-v0:
  n_envs: 32
  n_timesteps: !!float 1e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-0.5)"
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
