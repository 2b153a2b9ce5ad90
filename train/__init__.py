"""Training, evaluation and recording of boat_gym policies (Stable-Baselines3 PPO).

    python train/ppo.py --config configs/ppo/waypoint.yaml --output runs/waypoint
    python train/evaluate.py --model runs/waypoint --episodes 100 --output eval.json
    python train/report.py runs/waypoint
    python train/record.py --model runs/waypoint --output videos/waypoint.mp4

The functions behind the scripts live in :mod:`train.common` (configs,
loading), :mod:`train.ppo` (with :mod:`train.progress`), :mod:`train.evaluate`
(with :mod:`train.evaluate_multi`), :mod:`train.report` and :mod:`train.record`.
"""
