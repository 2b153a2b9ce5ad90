"""Shared pieces of the training scripts: the rl-baselines3-zoo style config
loader, schedule and ``policy_kwargs`` parsing, model folders and loading a
trained policy.

Config files (``configs/ppo/*.yaml``) follow rl-baselines3-zoo's
``hyperparams/ppo.yml``: a mapping keyed by env id whose value holds

* the zoo keys ``n_envs``, ``n_timesteps`` (``!!float 1e6``), ``policy``,
  ``policy_kwargs`` (a string ``"dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``,
  parsed without ``eval``), ``normalize`` (``true`` or a mapping / ``dict(...)``
  string of ``VecNormalize`` keyword arguments) and ``env_kwargs``;
* PPO's hyperparameters (``learning_rate``, ``n_steps``, ``batch_size``, ...);
  ``learning_rate``, ``clip_range`` and ``clip_range_vf`` take schedules
  ``lin_<initial value>`` (linear decay to 0 over training).

Any other key raises :class:`ValueError` naming it.

A model folder (what ``train/ppo.py`` writes, e.g. ``models/waypoint/``) holds
``model.zip``, ``vecnormalize.pkl`` (when trained with ``normalize``) and the
resolved ``config.yaml`` (a valid config file: it trains the same run again).
"""

from __future__ import annotations

import argparse
import ast
import math
import numbers
import os
import pickle
import re
import shlex
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NoReturn

import numpy as np
import yaml

__all__ = [
    "REPO_ROOT",
    "DEFAULT_MODEL_DIR",
    "DEFAULT_ENV_ID",
    "read_env_entry",
    "versions",
    "ZOO_KEYS",
    "TRAIN_KEYS",
    "PPO_KEYS",
    "parse_schedule",
    "parse_python_dict",
    "parse_policy_kwargs",
    "normalize_kwargs",
    "load_config",
    "validate_hyperparams",
    "ppo_kwargs",
    "save_config",
    "add_run_arguments",
    "run_kwargs",
    "ModelFiles",
    "model_files",
    "model_arg",
    "output_arg",
    "TrainedPolicy",
    "check_actor_spaces",
    "check_env_id",
    "load_policy",
    "set_torch_threads",
    "wilson_interval",
    "MULTI_PREFIX",
    "is_multi",
    "UsageError",
    "usage_error",
    "user_errors",
    "at_least",
    "add_env_kwargs_argument",
    "add_policy_argument",
    "check_run_arguments",
    "check_env_arg",
]

REPO_ROOT = Path(__file__).resolve().parent.parent
#: the evaluation scripts' batch-size help (``--n-envs``, ``--eval-n-envs``)
BATCH_HELP = (
    "(for speed: episode k of a single-boat task has the same seed whatever the batch; its "
    "float results agree to rounding, which grows over a long episode and can tip a "
    "borderline one)"
)
DEFAULT_MODEL_DIR = REPO_ROOT / "models" / "waypoint"
DEFAULT_ENV_ID = "boat_gym/Waypoint-v0"
#: the prefix of the multi-boat config ids (``boat_gym.multi.sb3.ID_PREFIX``)
MULTI_PREFIX = "boat_gym/multi/"

#: rl-baselines3-zoo keys this loader understands (besides PPO's own)
ZOO_KEYS = ("n_envs", "n_timesteps", "policy", "policy_kwargs", "normalize", "env_kwargs")
#: boat_gym's own training keys: ``critic_warmup`` (environment steps, all
#: agents, at the start of a run from scratch during which only the value
#: function learns, the policy's actor frozen) and ``critic_warmup_lr`` (its
#: learning rate; default the run's)
TRAIN_KEYS = ("critic_warmup", "critic_warmup_lr")
#: PPO constructor arguments a config may set
PPO_KEYS = (
    "learning_rate",
    "n_steps",
    "batch_size",
    "n_epochs",
    "gamma",
    "gae_lambda",
    "clip_range",
    "clip_range_vf",
    "normalize_advantage",
    "ent_coef",
    "vf_coef",
    "max_grad_norm",
    "use_sde",
    "sde_sample_freq",
    "target_kl",
    "stats_window_size",
    "seed",
)
SCHEDULE_KEYS = ("learning_rate", "clip_range", "clip_range_vf")
_INT_KEYS = ("n_envs", "n_steps", "batch_size", "n_epochs", "sde_sample_freq", "stats_window_size")
_FLOAT_RE = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


# ------------------------------------------------------------------ parsing
def parse_schedule(value: Any, name: str = "schedule"):
    """A constant (float) or rl-zoo's ``"lin_<x>"``: linear from ``x`` at the
    start of training to 0 at the end (SB3's :class:`LinearSchedule`).

    Raises:
        ValueError: anything else (the value and ``name`` in the message).
    """
    from stable_baselines3.common.utils import LinearSchedule

    if isinstance(value, bool):
        raise ValueError(f"{name}: expected a number or 'lin_<number>', got {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        text = value.strip()
        if text.startswith("lin_"):
            num = text[4:]
            if _FLOAT_RE.match(num):
                return LinearSchedule(float(num), 0.0, 1.0)
        elif _FLOAT_RE.match(text):
            return float(text)
    raise ValueError(
        f"{name}: expected a number or 'lin_<number>' (e.g. 'lin_3e-4'), got {value!r}"
    )


# names a dict(...) string may refer to: torch activations and optimisers
def _allowed_names() -> dict[str, Any]:
    import torch

    names: dict[str, Any] = {}
    for act in ("Tanh", "ReLU", "ELU", "LeakyReLU", "SiLU", "GELU", "Sigmoid", "Identity"):
        cls = getattr(torch.nn, act)
        for prefix in ("nn.", "th.nn.", "torch.nn."):
            names[prefix + act] = cls
    for opt in ("Adam", "AdamW", "RMSprop", "SGD"):
        cls = getattr(torch.optim, opt)
        for prefix in ("optim.", "th.optim.", "torch.optim."):
            names[prefix + opt] = cls
    return names


def _dotted(node: ast.AST) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        base = _dotted(node.value)
        return None if base is None else f"{base}.{node.attr}"
    return None


def _safe_value(node: ast.AST, names: dict[str, Any], text: str) -> Any:
    if isinstance(node, ast.Call):
        if _dotted(node.func) != "dict" or node.args:
            raise ValueError(f"only dict(key=value, ...) calls are allowed, in {text!r}")
        return {kw.arg: _safe_value(kw.value, names, text) for kw in node.keywords}
    if isinstance(node, ast.Dict):
        return {
            ast.literal_eval(k): _safe_value(v, names, text)
            for k, v in zip(node.keys, node.values, strict=True)
        }
    if isinstance(node, (ast.List, ast.Tuple)):
        items = [_safe_value(e, names, text) for e in node.elts]
        return items if isinstance(node, ast.List) else tuple(items)
    dotted = _dotted(node)
    if dotted is not None and dotted not in ("True", "False", "None"):
        if dotted not in names:
            allowed = sorted(k for k in names if k.startswith(("nn.", "optim.")))
            raise ValueError(f"unknown name {dotted!r} in {text!r}; allowed: {allowed}")
        return names[dotted]
    try:
        return ast.literal_eval(node)
    except ValueError as exc:
        raise ValueError(f"not a literal: {ast.unparse(node)!r} in {text!r}") from exc


def parse_python_dict(text: str) -> dict:
    """A mapping from the string ``"dict(a=1, b=[2, 3], act=nn.Tanh)"`` (or a
    ``{...}`` literal) without ``eval``: literals, nested ``dict(...)`` and
    a few torch names (``nn.Tanh``, ``nn.ReLU``, ... ``th.optim.Adam``)."""
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ValueError(f"cannot parse {text!r}: {exc.msg}") from exc
    value = _safe_value(tree.body, _allowed_names(), text)
    if not isinstance(value, dict):
        raise ValueError(f"expected dict(...) or {{...}}, got {text!r}")
    return value


def parse_policy_kwargs(value: Any) -> dict:
    """``policy_kwargs`` as a string (zoo form) or a mapping -> dict."""
    if value is None:
        return {}
    if isinstance(value, str):
        return parse_python_dict(value)
    if isinstance(value, dict):
        return dict(value)
    raise ValueError(f"policy_kwargs: expected a 'dict(...)' string or a mapping, got {value!r}")


def normalize_kwargs(value: Any, gamma: float | None = None) -> dict | None:
    """``normalize`` -> VecNormalize keyword arguments, or None when off.

    ``true`` gives obs and reward normalisation; a mapping or ``dict(...)``
    string gives those keyword arguments. As in rl-zoo, the reward
    normaliser's ``gamma`` is the algorithm's unless given.
    """
    if value is None or value is False:
        return None
    if value is True:
        kwargs: dict = {}
    elif isinstance(value, str):
        kwargs = parse_python_dict(value)
    elif isinstance(value, dict):
        kwargs = dict(value)
    else:
        raise ValueError(f"normalize: expected true/false, a mapping or 'dict(...)', got {value!r}")
    allowed = {
        "norm_obs",
        "norm_reward",
        "clip_obs",
        "clip_reward",
        "gamma",
        "epsilon",
        "norm_obs_keys",
    }
    unknown = sorted(set(kwargs) - allowed)
    if unknown:
        raise ValueError(
            f"normalize: unknown VecNormalize keys {unknown}; allowed: {sorted(allowed)}"
        )
    if gamma is not None:
        kwargs.setdefault("gamma", float(gamma))
    return kwargs


# ------------------------------------------------------------------ configs
def validate_hyperparams(hp: dict, source: str = "config") -> dict:
    """Check one env's hyperparameters: unknown keys rejected (named), numbers
    given as strings (``"1e6"`` without ``!!float``) converted, and the
    zoo-only entries parsed once so that errors show at load time.

    Returns a new dict (the values as written, numbers converted).
    """
    if not isinstance(hp, dict):
        raise ValueError(
            f"{source}: expected a mapping of hyperparameters, got {type(hp).__name__}"
        )
    allowed = set(ZOO_KEYS) | set(PPO_KEYS) | set(TRAIN_KEYS)
    unknown = sorted(set(hp) - allowed)
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    out = dict(hp)
    for k, v in out.items():
        if isinstance(v, str) and k not in SCHEDULE_KEYS and _FLOAT_RE.match(v.strip()):
            out[k] = float(v)
    if "n_timesteps" not in out:
        raise ValueError(f"{source}: 'n_timesteps' is required")
    if not isinstance(out["n_timesteps"], (int, float)) or out["n_timesteps"] < 1:
        raise ValueError(
            f"{source}: n_timesteps must be a positive number, got {out['n_timesteps']!r}"
        )
    for k in _INT_KEYS:
        if k in out:
            v = out[k]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v != int(v):
                raise ValueError(f"{source}: {k} must be an integer, got {v!r}")
            out[k] = int(v)
    if out.get("n_envs", 1) < 1:
        raise ValueError(f"{source}: n_envs must be >= 1, got {out['n_envs']}")
    for k in TRAIN_KEYS:
        v = out.get(k)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0):
            raise ValueError(f"{source}: {k} must be a number >= 0, got {v!r}")
    env_kwargs = out.get("env_kwargs")
    if env_kwargs is not None and not isinstance(env_kwargs, dict):
        raise ValueError(f"{source}: env_kwargs must be a mapping, got {env_kwargs!r}")
    policy = out.get("policy", "MlpPolicy")
    if policy not in ("MlpPolicy", "CnnPolicy", "MultiInputPolicy"):
        raise ValueError(
            f"{source}: policy must be MlpPolicy, CnnPolicy or MultiInputPolicy, got {policy!r}"
        )
    for k in SCHEDULE_KEYS:
        if out.get(k) is not None:
            parse_schedule(out[k], f"{source}: {k}")
    try:
        parse_policy_kwargs(out.get("policy_kwargs"))
        normalize_kwargs(out.get("normalize"))
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from exc
    return out


def command_line(script: str, argv: list[str]) -> str:
    """The shell command of a run, for its config header: ``python <script>``
    and the quoted arguments, with absolute paths inside the repository
    written relative to its root (the command as run from there, not the
    machine's own folders)."""
    root = str(REPO_ROOT) + os.sep

    def rel(a: str) -> str:
        if a.startswith(root):
            return a[len(root) :]
        if "=" in a and a.split("=", 1)[1].startswith(root):  # --output=/abs/path
            k, v = a.split("=", 1)
            return f"{k}={v[len(root) :]}"
        return a

    return " ".join(["python", script] + [shlex.quote(rel(a)) for a in argv])


def add_run_arguments(
    ap: argparse.ArgumentParser,
    *,
    configs: str,
    output: str,
    quick: str,
    resume: str,
    threads: str,
    eval_episodes: str,
    eval_n_envs: str,
) -> None:
    """The arguments train/ppo.py and train/rllib_ppo.py share, with the
    help texts where they differ: ``configs`` (the YAML folder, relative to the
    repository; :func:`run_kwargs` takes the same), ``output``
    (the default run folder), ``quick`` (--quick's run), ``resume`` (what
    --resume takes), ``threads``, ``eval_episodes``, ``eval_n_envs``."""
    ap.add_argument("--config", default=None, help=f"YAML under {configs}/ (keyed by env id)")
    ap.add_argument("--env", default=None, help="env id inside the config (when it holds several)")
    ap.add_argument("--output", default=None, help=f"run folder (default {output})")
    ap.add_argument("--seed", type=int, default=None, help="seed (default: the config's, else 0)")
    ap.add_argument(
        "--n-timesteps", type=float, default=None, help="override the config's n_timesteps"
    )
    ap.add_argument("--quick", action="store_true", help=quick)
    ap.add_argument("--resume", default=None, help=resume)
    ap.add_argument(
        "--hyperparams", nargs="*", default=None, metavar="KEY:VALUE", help="config overrides"
    )
    ap.add_argument(
        "--env-kwargs", nargs="*", default=None, metavar="KEY:VALUE", help="env_kwargs overrides"
    )
    ap.add_argument(
        "--save-freq", type=int, default=100_000, help="checkpoint every this many steps"
    )
    ap.add_argument("--threads", type=int, default=1, help=threads)
    ap.add_argument("--record", action="store_true", help="write video.mp4 of the final policy")
    ap.add_argument("--eval-episodes", type=int, default=None, help=eval_episodes)
    ap.add_argument(
        "--eval-seed", type=int, default=None, help="evaluation episode k is reset with seed + k"
    )
    ap.add_argument("--eval-n-envs", type=int, default=32, help=eval_n_envs)


def run_kwargs(args: argparse.Namespace, script: str, argv: list[str] | None, configs: str) -> dict:
    """The keywords of a training run from the arguments of
    :func:`add_run_arguments` (and ``--no-baseline``, ``--verbose``): the
    default task's config under ``configs`` when neither --config nor
    --resume names one, and the run's command line for its config header."""
    config = args.config
    if config is None and args.resume is None:
        config = str(REPO_ROOT / configs / "waypoint.yaml")
    return {
        "config": config,
        "env_id": args.env,
        "output": args.output,
        "seed": args.seed,
        "n_timesteps": args.n_timesteps,
        "quick": args.quick,
        "resume": args.resume,
        "hyperparams": parse_overrides(args.hyperparams),
        "env_kwargs": parse_overrides(args.env_kwargs, "--env-kwargs"),
        "save_freq": args.save_freq,
        "threads": args.threads,
        "verbose": args.verbose,
        "record": args.record,
        "command": command_line(script, sys.argv[1:] if argv is None else list(argv)),
        "eval_episodes": args.eval_episodes,
        "eval_seed": args.eval_seed,
        "eval_n_envs": args.eval_n_envs,
        "baseline": not args.no_baseline,
    }


def parse_overrides(items: list[str] | None, what: str = "--hyperparams") -> dict:
    """``["key:value", ...]`` (values as YAML: ``0.01``, ``true``, ``[64, 64]``) -> dict."""
    out = {}
    for item in items or []:
        key, sep, value = item.partition(":")
        if not sep or not key:
            raise ValueError(f"{what}: expected key:value, got {item!r}")
        v = yaml.safe_load(value) if value.strip() else None
        if isinstance(v, str) and _EXPONENT_NUMBER.fullmatch(v.strip()):
            v = float(v)  # YAML 1.1 reads 1e-4 (no dot) as a string
        out[key.strip()] = v
    return out


#: a number in exponent notation without a dot (``1e-4``, ``2E6``), which
#: YAML 1.1's float pattern does not match
_EXPONENT_NUMBER = re.compile(r"[-+]?\d+[eE][-+]?\d+")


def load_config(path: str | os.PathLike, env_id: str | None = None) -> tuple[str, dict]:
    """Read a zoo-style YAML file; returns ``(env_id, hyperparameters)``.

    Args:
        path: the YAML file (a mapping keyed by env id).
        env_id: which entry to take; may be omitted when the file has one.

    Raises:
        ValueError: a malformed file, a missing id, an unknown key.
    """
    path = Path(path)
    env_id, entry = read_env_entry(path, env_id)
    return env_id, validate_hyperparams(entry, f"{path} [{env_id}]")


def read_env_entry(path: str | os.PathLike, env_id: str | None = None) -> tuple[str, object]:
    """``(env_id, entry)`` of a YAML file keyed by env id (``env_id`` may be
    omitted when the file has one entry); ValueError on a malformed file or a
    missing id. The entry is returned unvalidated."""
    from boat_gym.configlang import load_yaml

    path = Path(path)
    data = load_yaml(path)  # a missing file, bad YAML or a non-mapping: ValueError
    if not data:
        raise ValueError(f"{path}: expected a mapping keyed by env id")
    if env_id is None:
        if len(data) != 1:
            raise ValueError(f"{path}: holds {sorted(data)}; choose one with --env")
        env_id = next(iter(data))
    if env_id not in data:
        raise ValueError(f"{path}: no entry for {env_id!r} (has {sorted(data)})")
    return env_id, data[env_id]


def ppo_kwargs(hp: dict) -> dict:
    """PPO constructor keyword arguments from validated hyperparameters
    (schedules and ``policy_kwargs`` parsed; zoo-only keys dropped)."""
    out = {k: hp[k] for k in PPO_KEYS if k in hp}
    for k in SCHEDULE_KEYS:
        if out.get(k) is not None:
            out[k] = parse_schedule(out[k], k)
    out["policy"] = hp.get("policy", "MlpPolicy")
    out["policy_kwargs"] = parse_policy_kwargs(hp.get("policy_kwargs"))
    return out


def save_config(path: str | os.PathLike, env_id: str, hp: dict, header: str = "") -> None:
    """Write ``{env_id: hp}`` as YAML (loadable again by :func:`load_config`),
    ``header`` lines as comments on top."""
    text = yaml.safe_dump({env_id: dict(hp)}, sort_keys=False, default_flow_style=False)
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    Path(path).write_text("\n".join(lines) + ("\n" if lines else "") + text, encoding="utf-8")


# ------------------------------------------------------------------ models
@dataclass(frozen=True)
class ModelFiles:
    """The files of one trained policy."""

    model: Path
    vecnormalize: Path | None
    config: Path | None


def model_files(path: str | os.PathLike) -> ModelFiles:
    """Locate ``model.zip``, the VecNormalize statistics and ``config.yaml``
    from a model folder or a ``.zip`` (a final model or an SB3 checkpoint
    ``<prefix>_<N>_steps.zip``, whose statistics are
    ``<prefix>_vecnormalize_<N>_steps.pkl``)."""
    p = Path(path)
    if p.is_dir():
        zip_path = p / "model.zip"
    else:
        zip_path = p if p.suffix == ".zip" else p.with_suffix(".zip")
    if not zip_path.exists():
        raise FileNotFoundError(f"no model at {zip_path}")
    folder = zip_path.parent
    m = re.match(r"^(.*)_(\d+)_steps$", zip_path.stem)
    candidates = []
    if m:
        candidates.append(folder / f"{m.group(1)}_vecnormalize_{m.group(2)}_steps.pkl")
    candidates.append(folder / "vecnormalize.pkl")
    vecnorm = next((c for c in candidates if c.exists()), None)
    config = next(
        (c for c in (folder / "config.yaml", folder.parent / "config.yaml") if c.exists()), None
    )
    return ModelFiles(zip_path, vecnorm, config)


def output_arg(path: str | os.PathLike, what: str = "--output") -> Path:
    """A file path a run will write to, checked before the run: not a folder,
    and its nearest existing folder writable (the missing ones are made when
    the file is written). ValueError naming ``what`` otherwise."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{what} {path} is a folder; give a file path (e.g. {p / 'eval.json'})")
    parent = p.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise ValueError(f"{what} {path}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{what} {path}: the folder {parent} is not writable")
    return p


def model_arg(path: str | os.PathLike, what: str = "--model") -> ModelFiles:
    """:func:`model_files` of a command-line argument: FileNotFoundError
    naming ``what`` when there is no model there."""
    try:
        return model_files(path)
    except FileNotFoundError as exc:
        raise FileNotFoundError(
            f"{what} {path}: {exc} (expected a model or run folder holding model.zip, or a .zip)"
        ) from exc


class TrainedPolicy:
    """A trained PPO policy with its observation normalisation, acting on raw
    observations (as the env returns them).

    Attributes:
        model: the SB3 PPO model (on the CPU).
        obs_rms: VecNormalize's observation statistics, or None.
        env_id, hyperparams: from the saved ``config.yaml`` (None / {} without one).
    """

    def __init__(
        self, model, vecnormalize=None, env_id: str | None = None, hyperparams: dict | None = None
    ):
        self.model = model
        self.vecnormalize = vecnormalize
        self.env_id = env_id
        self.hyperparams = hyperparams or {}

    @property
    def env_kwargs(self) -> dict:
        return dict(self.hyperparams.get("env_kwargs") or {})

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        """Observations normalised with the training statistics (frozen)."""
        vn = self.vecnormalize
        if vn is None or not vn.norm_obs:
            return obs
        return vn.normalize_obs(obs)

    def act(self, obs: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """Actions for a batch ``(N, obs_dim)`` (or a single observation)."""
        action, _ = self.model.predict(self.normalize(obs), deterministic=deterministic)
        return action


def _space_signature(space):
    """What a policy relies on in a Gymnasium space: its kind and shape (or
    size), recursively for a Dict."""
    from gymnasium import spaces

    if isinstance(space, spaces.Dict):
        return ("Dict", tuple((k, _space_signature(v)) for k, v in space.spaces.items()))
    if isinstance(space, spaces.Discrete):
        return ("Discrete", int(space.n))
    if isinstance(space, spaces.MultiDiscrete):
        return ("MultiDiscrete", tuple(int(n) for n in np.ravel(space.nvec)))
    return (type(space).__name__, tuple(space.shape or ()))


def check_actor_spaces(actor, env_id: str, obs_space, action_space) -> None:
    """ValueError when ``actor`` (a :class:`boat_gym.baselines.Baseline` or a
    :class:`TrainedPolicy`) cannot read the observations or give the actions
    of ``env_id`` as it was made (its ``obs_type`` / ``action_type`` env
    keywords): refused before the first step instead of failing in it."""
    from boat_gym.baselines import Baseline

    if isinstance(actor, Baseline):
        if actor.env_id != env_id:
            raise ValueError(
                f"the {actor.name} controller was made for {actor.env_id!r}, not {env_id!r}: "
                f"make it for this task (boat_gym.baselines.make_baseline({actor.name!r}, "
                f"{env_id!r}))"
            )
        want_obs = ("Box", (actor.obs_dim,))
        want_act = ("Box", (2,))
        if _space_signature(obs_space) != want_obs or _space_signature(action_space) != want_act:
            raise ValueError(
                f"the {actor.name} controller reads {env_id}'s state observations ({actor.obs_dim} "
                f"entries) and gives continuous [throttle, rudder] actions; this env observes "
                f"{obs_space} and acts in {action_space}: leave obs_type and action_type out of "
                "--env-kwargs (or set them to state and continuous)"
            )
        return
    model = getattr(actor, "model", None)
    m_obs = getattr(model, "observation_space", None)
    m_act = getattr(model, "action_space", None)
    if m_obs is None or m_act is None:
        return
    if _space_signature(m_obs) != _space_signature(obs_space) or _space_signature(
        m_act
    ) != _space_signature(action_space):
        raise ValueError(
            f"the model observes {m_obs} and acts in {m_act}, but {env_id} with these env "
            f"keywords observes {obs_space} and acts in {action_space}: evaluate it on the env "
            "it was trained on (its config.yaml's env id and env_kwargs; obs_type and "
            "action_type among them)"
        )


def check_env_id(model_env_id: str | None, env_id: str | None, where=None) -> None:
    """ValueError when a model (loaded from ``where``, a path; None: a
    :class:`TrainedPolicy` passed in) was trained on another env id than ``env_id``."""
    if env_id is not None and model_env_id is not None and env_id != model_env_id:
        model = "the model" if where is None else f"the model at {where}"
        raise ValueError(
            f"{model} was trained on {model_env_id!r} (its config.yaml), not on "
            f"the env asked for, {env_id!r}; pass --env {model_env_id} or another model"
        )


def load_policy(
    path: str | os.PathLike = DEFAULT_MODEL_DIR, env_id: str | None = None
) -> TrainedPolicy:
    """Load a model folder or ``.zip`` (see :func:`model_files`) for inference:
    VecNormalize statistics frozen (``training=False``), no reward
    normalisation; the optimiser's schedules are not needed and replaced.

    Model files are pickles (SB3's format): load only files you trust.
    ``env_id``: refuse (ValueError, before unpickling) a model whose
    ``config.yaml`` names another env id.
    """
    from stable_baselines3 import PPO

    files = model_files(path)
    if env_id is not None and files.config is not None:
        check_env_id(load_config(files.config)[0], env_id, path)
    custom = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
    model = PPO.load(files.model, device="cpu", custom_objects=custom)
    vn = None
    if files.vecnormalize is not None:
        with open(files.vecnormalize, "rb") as f:
            vn = pickle.load(f)
        vn.training = False
        vn.norm_reward = False
    env_id, hp = None, {}
    if files.config is not None:
        env_id, hp = load_config(files.config)
    if vn is None:
        # SB3 saves no trace of VecNormalize in model.zip: without the statistics a
        # policy trained on normalised observations acts on the wrong inputs
        norm = normalize_kwargs(hp.get("normalize")) if files.config is not None else None
        if norm is not None and norm.get("norm_obs", True):
            raise FileNotFoundError(
                f"the model at {path} was trained on normalised observations (normalize: true in "
                f"{files.config}) but no vecnormalize.pkl is beside {files.model}: copy it there"
            )
        if files.config is None:
            warnings.warn(
                f"{files.model} has no config.yaml and no vecnormalize.pkl beside it: its "
                "observations are not normalised (right only for a model trained with "
                "normalize: false)",
                stacklevel=2,
            )
    return TrainedPolicy(model, vn, env_id, hp)


def set_torch_threads(n: int) -> None:
    """Torch intra-op threads (1 is fastest for small MLPs next to the simulator)."""
    import torch

    torch.set_num_threads(max(1, int(n)))


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95% for the default z)."""
    if n <= 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


class UsageError(SystemExit, ValueError):
    """A script's refusal of its command line: the exit of argparse's usage
    error (status 2, no traceback) that is also the :class:`ValueError` it
    reports, so that callers of a script's ``main()`` may catch either."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.code = 2


def usage_error(ap: argparse.ArgumentParser, error: BaseException | str) -> NoReturn:
    """What ``ap.error(str(error))`` does (the usage line and ``<prog>: error:
    <message>`` on stderr, exit status 2), raised as a :class:`UsageError`."""
    ap.print_usage(sys.stderr)
    sys.stderr.write(f"{ap.prog}: error: {error}\n")
    raise UsageError(str(error))


def user_errors() -> tuple[type[Exception], ...]:
    """The errors by which the scripts' set-up refuses what they were given
    (a value out of range, a missing file, an unknown env id or keyword):
    their ``main()`` turns those raised before a run starts into usage errors."""
    import gymnasium

    return (ValueError, FileNotFoundError, gymnasium.error.Error)


def check_env_arg(env_id: str, what: str = "--env") -> None:
    """ValueError naming ``what`` when ``env_id`` is no registered Gymnasium
    id (boat_gym's listed)."""
    import gymnasium

    import boat_gym  # noqa: F401  (registers the ids)
    from boat_gym.registration import ENV_IDS

    if is_multi(env_id):
        raise ValueError(
            f"{what} {env_id}: a multi-boat task (not a Gymnasium id); evaluate its models with "
            "python -m boat_gym.multi.evaluate --model <run>, film it with "
            "python benchmarks/make_multi_frames.py, train it with train/ppo.py --config "
            "configs/ppo/multi_crossing.yaml"
        )
    try:
        gymnasium.spec(env_id)
    except gymnasium.error.Error as exc:
        raise ValueError(
            f"{what}: {env_id!r} is not a registered env ({exc}); boat_gym's ids: "
            f"{', '.join(ENV_IDS)}"
        ) from exc


def add_env_kwargs_argument(ap: argparse.ArgumentParser, example: str) -> None:
    """The ``--env-kwargs KEY:VALUE ...`` option of the evaluation and video
    scripts (parsed by :func:`parse_overrides`); ``example`` ends its help."""
    ap.add_argument(
        "--env-kwargs",
        nargs="*",
        default=None,
        metavar="KEY:VALUE",
        help="env keywords (values as YAML) merged over the model's config.yaml env_kwargs, "
        + example,
    )


def add_policy_argument(ap: argparse.ArgumentParser, choices) -> None:
    """The ``--policy`` option of the scripts that run a model or a baseline."""
    ap.add_argument(
        "--policy",
        choices=choices,
        default="model",
        help="what acts: the PPO model of --model, a boat_gym.baselines controller, or "
        "'baseline' (the --env task's own: los, ilos, dp or autopilot)",
    )


def check_run_arguments(save_freq, threads, eval_n_envs, n_timesteps) -> None:
    """The checks a training run (train/ppo.py, train/rllib_ppo.py) makes of
    its counts before anything is written."""
    at_least("--save-freq", 1, save_freq)
    at_least("--threads", 1, threads)
    at_least("--eval-n-envs", 1, eval_n_envs)
    if n_timesteps is not None:
        at_least("--n-timesteps", 1, n_timesteps, integer=False)


def at_least(name: str, low: float, value, integer: bool = True) -> None:
    """ValueError naming ``name`` unless ``value`` is a number >= ``low`` (an
    integer with ``integer``)."""
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and value >= low
    if ok and integer:
        ok = float(value).is_integer()
    if not ok:
        what = "an integer" if integer else "a number"
        raise ValueError(f"{name} must be {what} >= {low:g}, got {value!r}")


def is_multi(env_id: str | None) -> bool:
    """Whether ``env_id`` names a multi-boat task (``boat_gym/multi/<task>``)."""
    return str(env_id or "").startswith(MULTI_PREFIX)


def versions(*packages: str) -> dict:
    """The versions a run records: Python, boat_gym, each of ``packages``
    (imported by name, e.g. ``"torch"``) and numpy."""
    import importlib
    import platform

    import boat_gym

    out = {"python": platform.python_version(), "boat_gym": boat_gym.__version__}
    for name in packages:
        out[name] = importlib.import_module(name).__version__
    out["numpy"] = np.__version__
    return out
