"""Closest point of approach and COLREGs encounters (rules 13-17), in numpy.

Geometry (world x east, y north; headings counter-clockwise from east; body
y to port). For an ordered pair (own vessel i, other vessel j) of the same
world: ``d = p_j - p_i``, ``dv = v_j - v_i``; the time to the closest point
of approach is ``tcpa = -d.dv / |dv|^2`` and its distance ``dcpa = |d + dv
tcpa|``. The relative bearing ``beta_ij`` of j seen from i is the angle of
``d`` from i's heading, in (-pi, pi], positive to port.

An encounter starts when a pair runs a *risk of collision* (Rule 7): range
under ``encounter_range``, ``0 < tcpa < horizon`` and ``dcpa <
safe_distance``. It is classified once, at its onset, from the geometry:

* **head-on** (Rule 14): each sees the other ahead or nearly ahead,
  ``|beta_ij| < head_on_angle`` and ``|beta_ji| < head_on_angle``. Both shall
  alter course to starboard so that each passes on the port side of the
  other: compliant when, at the closest approach, the other vessel is on the
  own port side (port-to-port pass).
* **overtaking** (Rule 13): i comes up with j from more than 22.5 deg abaft
  j's beam, ``|beta_ji| > 112.5 deg``. The overtaking vessel keeps out of
  the way: compliant when the closest approach is at least
  ``safe_distance``. The overtaken vessel is the stand-on vessel (Rule 17).
* **crossing** (Rule 15), any other geometry: the vessel which has the other
  on its own starboard side (``beta_ij < 0``) is the *give-way* vessel
  (Rule 16: early and substantial action to keep well clear) and shall avoid
  crossing ahead of the other: compliant when, at the closest approach, it
  is astern of the other (behind the other's beam) and at least
  ``safe_distance`` away. The other is the *stand-on* vessel.
* **stand-on** (Rule 17(a)(i)): keeps its course and speed: compliant when,
  while the range exceeds ``stand_on_range`` (closer in, Rule 17(a)(ii) and
  (b) allow and then require its own action), its heading stays within
  ``course_tolerance`` of the onset heading and its speed does not fall more
  than ``speed_tolerance`` below the onset speed (a boat still gathering
  way towards its cruising speed is not counted as changing speed).

An encounter is resolved when the range opens again (``d.dv > 0``) by more
than ``resolve_margin`` beyond the closest range seen, when the range
exceeds ``encounter_range``, or when either vessel leaves the sea; each
vessel's role is then scored compliant or violated. A contact between the
two vessels during the encounter is a violation for both (Rule 8, Rule
17(b)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from boat_gym.config import _Validated, param

__all__ = [
    "ColregsConfig",
    "EncounterTracker",
    "ROLES",
    "NONE",
    "HEAD_ON",
    "GIVE_WAY",
    "STAND_ON",
    "OVERTAKING",
    "OVERTAKEN",
    "cpa",
    "relative_bearing",
    "wrap_angle",
]

NONE, HEAD_ON, GIVE_WAY, STAND_ON, OVERTAKING, OVERTAKEN = range(6)
#: role names by code (the role of the own vessel in an encounter)
ROLES = ("none", "head_on", "give_way", "stand_on", "overtaking", "overtaken")
#: rule of the COLREGs that sets each role's duty
RULE_OF_ROLE = {HEAD_ON: 14, GIVE_WAY: 16, STAND_ON: 17, OVERTAKING: 13, OVERTAKEN: 17}

_ABAFT = math.radians(112.5)  # 22.5 deg abaft the beam (Rule 13(b))


@dataclass(frozen=True)
class ColregsConfig(_Validated):
    """Encounter detection and compliance thresholds."""

    safe_distance: float = param(10.0, "m", "closest approach counted as safe", 0.1, 1e4)
    encounter_range: float = param(120.0, "m", "range within which encounters start", 1.0, 1e5)
    horizon: float = param(60.0, "s", "largest time to CPA that counts as a risk", 0.1, 1e4)
    head_on_angle: float = param(
        10.0, "deg", "half-width of the 'ahead or nearly ahead' sector (Rule 14)", 0.1, 45.0
    )
    stand_on_range: float = param(
        20.0, "m", "range below which the stand-on vessel may act (Rule 17(a)(ii))", 0.0, 1e4
    )
    course_tolerance: float = param(
        15.0, "deg", "heading change a stand-on vessel may make", 0.0, 180.0
    )
    speed_tolerance: float = param(
        1.0, "m/s", "loss of speed a stand-on vessel may have", 0.0, 100.0
    )
    resolve_margin: float = param(
        2.0, "m", "opening beyond the closest range that ends an encounter", 0.0, 1e3
    )


def wrap_angle(a):
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=np.float64), 2.0 * np.pi)


def relative_bearing(d, heading):
    """Bearing (rad, port positive) of world vectors ``d (..., 2)`` from a
    vessel with ``heading`` (rad, broadcast to ``d``'s leading shape)."""
    d = np.asarray(d, dtype=np.float64)
    return wrap_angle(np.arctan2(d[..., 1], d[..., 0]) - heading)


def cpa(d, dv, horizon: float = np.inf):
    """Time (s) and distance (m) of the closest point of approach of
    relative positions ``d (..., 2)`` moving at ``dv (..., 2)``; the time is
    clipped to ``[0, horizon]`` for the distance (an opening pair's CPA is
    now). Returns ``(tcpa unclipped, dcpa)``."""
    d = np.asarray(d, dtype=np.float64)
    dv = np.asarray(dv, dtype=np.float64)
    vv = np.sum(dv * dv, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(vv > 1e-12, -np.sum(d * dv, axis=-1) / np.maximum(vv, 1e-12), 0.0)
    tc = np.clip(t, 0.0, horizon)
    return t, np.linalg.norm(d + dv * tc[..., None], axis=-1)


class EncounterTracker:
    """COLREGs encounters of the ordered pairs of M worlds of K vessels.

    Call :meth:`reset` for worlds that restart and :meth:`update` once per
    step. ``role[m, i, j]`` is vessel i's role towards j (``ROLES``).
    """

    def __init__(self, num_worlds: int, num_boats: int, config: ColregsConfig | None = None):
        self.config = config or ColregsConfig()
        self.M, self.K = int(num_worlds), int(num_boats)
        shape = (self.M, self.K, self.K)
        self.role = np.zeros(shape, dtype=np.int64)
        self.onset_heading = np.zeros(shape)
        self.onset_speed = np.zeros(shape)
        self.min_range = np.full(shape, np.inf)
        self.cpa_other_y = np.zeros(shape)  # other's body y in own frame at the CPA, m
        self.cpa_own_x = np.zeros(shape)  # own x in the other's body frame at the CPA, m
        self.course_dev = np.zeros(shape)  # rad, largest, while beyond stand_on_range
        self.speed_dev = np.zeros(shape)  # m/s
        self.contact = np.zeros(shape, dtype=bool)

    def reset(self, worlds) -> None:
        w = np.atleast_1d(np.asarray(worlds, dtype=np.int64))
        self.role[w] = NONE
        self.min_range[w] = np.inf
        self.contact[w] = False

    def update(self, position, velocity, heading, alive, contact=None):
        """Advance the encounters by one step.

        Args:
            position: ``(M, K, 2)`` world m. velocity: ``(M, K, 2)`` m/s.
            heading: ``(M, K)`` rad. alive: ``(M, K)`` bool.
            contact: ``(M, K, K)`` bool hull contacts this step.

        Returns:
            dict of ``(M, K, K)`` arrays: ``started`` / ``resolved`` /
            ``violated`` (bool) and ``role`` (int, the role of the encounters
            that started or were resolved this step).
        """
        c = self.config
        pos = np.asarray(position, dtype=np.float64)
        vel = np.asarray(velocity, dtype=np.float64)
        psi = np.asarray(heading, dtype=np.float64)
        alive = np.asarray(alive, dtype=bool)
        K = self.K
        d = pos[:, None, :, :] - pos[:, :, None, :]  # d[m, i, j] = p_j - p_i
        dv = vel[:, None, :, :] - vel[:, :, None, :]
        rng = np.linalg.norm(d, axis=-1)
        tcpa, dcpa = cpa(d, dv, c.horizon)
        beta = relative_bearing(d, psi[:, :, None])  # j seen from i
        beta_t = np.swapaxes(beta, 1, 2)  # i seen from j
        speed = np.linalg.norm(vel, axis=-1)
        eye = np.eye(K, dtype=bool)[None]
        active = alive[:, :, None] & alive[:, None, :] & ~eye
        if contact is not None:
            self.contact |= np.asarray(contact, dtype=bool) & (self.role > NONE)

        # ---- onsets (classified once per unordered pair, both roles written)
        upper = np.triu(np.ones((K, K), dtype=bool), k=1)[None]
        risk = active & (rng < c.encounter_range) & (tcpa > 0) & (tcpa < c.horizon)
        risk &= dcpa < c.safe_distance
        start = risk & upper & (self.role == NONE) & (np.swapaxes(self.role, 1, 2) == NONE)
        ho = math.radians(c.head_on_angle)
        head_on = (np.abs(beta) < ho) & (np.abs(beta_t) < ho)
        i_overtakes = ~head_on & (np.abs(beta_t) > _ABAFT)
        j_overtakes = ~head_on & ~i_overtakes & (np.abs(beta) > _ABAFT)
        crossing = ~head_on & ~i_overtakes & ~j_overtakes
        role_i = np.select(
            [head_on, i_overtakes, j_overtakes, crossing & (beta < 0)],
            [HEAD_ON, OVERTAKING, OVERTAKEN, GIVE_WAY],
            STAND_ON,
        )
        partner = {HEAD_ON: HEAD_ON, OVERTAKING: OVERTAKEN, OVERTAKEN: OVERTAKING}
        role_j = np.select(
            [role_i == k for k in (HEAD_ON, OVERTAKING, OVERTAKEN, GIVE_WAY)],
            [partner[HEAD_ON], partner[OVERTAKING], partner[OVERTAKEN], STAND_ON],
            GIVE_WAY,
        )
        started = start | np.swapaxes(start, 1, 2)
        new_role = np.where(start, role_i, 0) + np.swapaxes(np.where(start, role_j, 0), 1, 2)
        self.role = np.where(started, new_role, self.role)
        self.onset_heading = np.where(started, psi[:, :, None], self.onset_heading)
        self.onset_speed = np.where(started, speed[:, :, None], self.onset_speed)
        self.min_range = np.where(started, np.inf, self.min_range)
        self.course_dev = np.where(started, 0.0, self.course_dev)
        self.speed_dev = np.where(started, 0.0, self.speed_dev)
        self.contact = np.where(started, False, self.contact)

        # ---- ongoing encounters: closest approach and stand-on deviations
        on = self.role > NONE
        live = on & active
        closer = live & (rng < self.min_range)
        self.min_range = np.where(closer, rng, self.min_range)
        self.cpa_other_y = np.where(closer, rng * np.sin(beta), self.cpa_other_y)
        self.cpa_own_x = np.where(closer, rng * np.cos(beta_t), self.cpa_own_x)
        far = live & (rng > c.stand_on_range)
        dev_c = np.abs(wrap_angle(psi[:, :, None] - self.onset_heading))
        dev_s = np.maximum(self.onset_speed - speed[:, :, None], 0.0)  # a loss of speed
        self.course_dev = np.where(far, np.maximum(self.course_dev, dev_c), self.course_dev)
        self.speed_dev = np.where(far, np.maximum(self.speed_dev, dev_s), self.speed_dev)

        # ---- resolution
        opening = np.sum(d * dv, axis=-1) > 0
        done = on & (
            ~active
            | (opening & (rng > self.min_range + c.resolve_margin))
            | (rng > c.encounter_range)
        )
        role = self.role.copy()
        ok = np.zeros_like(done)
        safe = self.min_range >= c.safe_distance
        ok |= (role == HEAD_ON) & (self.cpa_other_y > 0)
        ok |= (role == GIVE_WAY) & (self.cpa_own_x < 0) & safe
        ok |= (role == OVERTAKING) & safe
        stand = (role == STAND_ON) | (role == OVERTAKEN)
        ok |= stand & (self.course_dev <= math.radians(c.course_tolerance))
        ok &= ~(stand & (self.speed_dev > c.speed_tolerance))
        ok &= ~self.contact
        violated = done & ~ok
        self.role = np.where(done, NONE, self.role)
        return {
            "started": started,
            "resolved": done,
            "violated": violated,
            "role": np.where(started | done, role, NONE),
        }
