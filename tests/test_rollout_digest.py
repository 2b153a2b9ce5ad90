"""Seeded rollouts of the registered envs are bit-identical to the recorded
digests (tests/data/rollout_digests.json, from benchmarks/rollout_digest.py)
on the machine that recorded them; elsewhere (another CPU, numpy or taichi:
Taichi compiles for the host) the test is skipped, as bitwise equality is a
same-machine promise only. Rerun ``benchmarks/rollout_digest.py --write``
after a deliberate change of the dynamics."""

import json

import pytest

from benchmarks import rollout_digest as rd


def _recorded():
    if not rd.PATH.exists():
        pytest.skip(f"no recorded digests at {rd.PATH}")
    data = json.loads(rd.PATH.read_text())
    if data["fingerprint"] != rd.fingerprint() or data["steps"] != rd.STEPS:
        pytest.skip(f"digests recorded on {data['fingerprint']}, this is {rd.fingerprint()}")
    return data["digests"]


@pytest.mark.parametrize("name, env_id, kwargs, options", rd.CASES, ids=[c[0] for c in rd.CASES])
def test_seeded_rollout_matches_the_recorded_digest(name, env_id, kwargs, options):
    recorded = _recorded()
    assert rd.digest(env_id, kwargs, options) == recorded[name]


def test_a_changed_action_changes_the_digest():
    """The digest sees the dynamics: another seed gives another digest."""
    _, env_id, kwargs, options = rd.CASES[0]
    assert rd.digest(env_id, kwargs, options, seed=8) != rd.digest(env_id, kwargs, options)
