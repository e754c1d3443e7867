"""Boundary-following escape of the robust stack (issue 14): a Bug-2 / tangent-bug style mode, `follow`.

Reactive avoidance circles or waits in local minima (dense clutter, U-traps). The robot notices it from what
it senses only (the measured target, the IR ring, its clock; never the planner's map):

* **Enter** `follow` from attraction or avoidance when the robot has not moved `progress` mm toward the
  measured target (the sum over ticks of its odometric displacement along the target's direction, which a
  target moving away does not hide) for `stall` s while a front or side sensor sees something, unless it is
  in a passage (both sides nearer than PASSAGE, the front free: creeping on is the way) and has moved
  CREEP mm within the last `stall` s (else it is wedged there: the governor stops it), or within the
  capture distance of a moving target (tracking is about to take over). The episode remembers d_hit, the
  smallest measured distance d to the target since the last reset, and the side s of the boundary: +1
  keeps it on the left (sensors 0, 1), -1 on the right (5, 4): an obstacle seen beside the robot, nearer
  than anything ahead, stays on its side; else the robot goes round on the target's side
  (s = -sign(bearing)). The side alternates when the previous episode gave up or this one starts no
  closer than the previous one did.
* **Follow** the boundary at the clearance c: with the wall distance w = min(d_side, d_diag - DIAG) (a
  diagonal cone reads a parallel wall about DIAG mm farther than the side cone),

      v = speed,  w_turn = s clip(K (w - c), -W_AWAY, speed / (R + ROUND c))

  (toward the boundary at most on the circle of radius R + ROUND c round a corner it has lost), and turn away in
  place (v = 0, w_turn = -s W_AWAY) when the front cones read less than c + FRONT or the governor's free
  distance ahead is below AHEAD. The safety governor bounds every command as in the other modes; `follow`
  never reverses.
* **Leave** to attraction after at least `min_follow` s, once d < d_hit - `leave_margin` and the way toward
  the target is free: it lies within 90 degrees of the heading and the body could translate toward it by
  min(c + FREE, d) (the governor's rule for the free distance, along that bearing: `free_along`).
* **Give up** (back to attraction, the next episode on the other side) after max_follow 2^k s, k the
  episodes that ran out of time so far (short escapes first: in clutter a long one wanders off; a U-trap needs a long
  one), or when no front or side sensor has seen anything for LOST s (the boundary is lost).

* **Approach** a stopped target within the capture distance, within 90 degrees of the heading, when the
  free translation toward it covers the distance (from attraction, avoidance or `follow`, an obstacle
  beside it or not: the governor bounds the arc's chord), unless a front or side sensor read below NEAR
  within the last HUG s (hugging an obstacle) or tracking would hand back to avoidance at once.

Between an episode's end and the next one lie at least `stall` s: the mode cannot chatter. The parameters
are the scenario's `[escape]` section.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzyrules.robot.kinematics import unicycle_to_wheels
from fuzzyrules.robot.sensors import SensorModel
from fuzzyrules.sim import robust
from fuzzyrules.sim.result import APPROACH, ATTRACT, AVOID, FOLLOW, TRACK
from fuzzyrules.sim.scenario import Escape

DIAG = 9.0  # mm: a diagonal (45 deg) cone reads a wall parallel to the heading this much farther than the side one
FRONT = 10.0  # mm: the front cones closer than clearance + FRONT: turn away in place
FREE = 20.0  # mm: beyond the clearance, the free translation toward the target that lets the robot leave
ROUND = 0.5  # a lost boundary is rounded on a circle of radius R + ROUND c: with R + c (55 mm) the body could not
# turn into a wall's gap of 80-95 mm (its far side came within the governor's reach and the follower passed it)
K = 0.05  # rad/s per mm of wall-distance error
W_AWAY = 2.0  # rad/s: the fastest turn away from the boundary
AHEAD = 5.0  # mm: the governor's free distance ahead below which the follower turns away in place (else it
# would stand still: the governor stops a translation that a side or diagonal cone sees blocked)
PASSAGE = 40.0  # mm: both sides nearer than this with the front free is a passage: the robot creeps on
CREEP = 5.0  # mm: a robot in a passage that has not moved this far within `stall` s is wedged, not creeping
NEAR, HUG = 10.0, 1.0  # mm, s: a robot that read an obstacle nearer than NEAR within HUG s is not sent to approach
LOST = 1.5  # s: an episode whose front and side sensors saw nothing this long has lost its boundary: it ends


@dataclass(frozen=True)
class Params:
    """Each robot's `[escape]` settings as (N,) arrays (robots of one batch may differ in them)."""

    enabled: np.ndarray
    stall: np.ndarray
    progress: np.ndarray
    clearance: np.ndarray
    speed: np.ndarray
    leave_margin: np.ndarray
    min_follow: np.ndarray
    max_follow: np.ndarray

    @classmethod
    def of(cls, settings: list[Escape]) -> Params:
        return cls(**{name: np.array([getattr(e, name) for e in settings]) for name in Escape.model_fields})


@dataclass
class State:
    """Per robot: progress bookkeeping and the current or last episode."""

    gain: np.ndarray  # how far the robot moved toward the measured target since the last progress [mm]
    prev: np.ndarray  # (N, 2) position at the previous tick [mm]
    since: np.ndarray  # time of the last progress [s]
    best: np.ndarray  # smallest distance since the last reset [mm]
    side: np.ndarray  # +1 boundary on the left, -1 on the right
    began: np.ndarray  # start of the episode [s]
    hit: np.ndarray  # d_hit of the episode [mm]
    last_hit: np.ndarray  # d_hit of the previous episode [mm]
    flip: np.ndarray  # the next episode follows the other side
    seen_at: np.ndarray  # last time a front or side sensor saw something [s]
    tries: np.ndarray  # episodes that gave up so far
    anchor: np.ndarray  # (N, 2) where the robot was when it last moved CREEP mm [mm]
    moved_at: np.ndarray  # when it last moved CREEP mm from the anchor [s]
    near_at: np.ndarray  # when a front or side sensor last read below NEAR [s]

    @classmethod
    def start(cls, n: int) -> State:
        inf = np.full(n, np.inf)
        return cls(gain=np.zeros(n), prev=np.full((n, 2), np.nan), since=np.zeros(n), best=inf.copy(),
                   side=np.ones(n), began=np.zeros(n),
                   hit=inf.copy(), last_hit=inf.copy(), flip=np.zeros(n, dtype=bool), seen_at=np.zeros(n),
                   tries=np.zeros(n), anchor=np.full((n, 2), np.nan), moved_at=np.zeros(n),
                   near_at=np.full(n, -np.inf))


free_along = robust.free_along  # the governor's rule along any body angle


def select(state: State, mode, running, t: float, pose, distance, bearing, estimate, model: SensorModel,
           radius: float, params: Params, ahead, stopped, capture: float) -> np.ndarray:
    """The mode after the escape's enter / leave / give-up rules (module docstring); updates `state`."""
    reactive = running & np.isin(mode, (ATTRACT, AVOID))
    following = running & (mode == FOLLOW)
    # progress bookkeeping in the reactive modes; the deliberative ones reset it
    state.best = np.where(reactive, np.minimum(state.best, distance), state.best)
    toward_target = pose[:, 2] + bearing
    step = np.nan_to_num((pose[:, 0] - state.prev[:, 0]) * np.cos(toward_target)
                         + (pose[:, 1] - state.prev[:, 1]) * np.sin(toward_target))
    state.prev = pose[:, :2].copy()
    state.gain = state.gain + np.where(reactive, step, 0.0)
    deliberative = running & np.isin(mode, (TRACK, APPROACH))
    reset = (reactive & (state.gain >= params.progress)) | deliberative
    state.gain = np.where(reset, 0.0, state.gain)
    state.since = np.where(reset, t, state.since)
    state.best = np.where(deliberative, distance, state.best)

    seen = estimate[:, :6].min(axis=1) < model.d_max - 1e-9
    # between two obstacles with the front free (a passage) creeping on is the way: no escape there, as long
    # as the robot does creep (it moved CREEP mm within the last `stall` s; else it is wedged in, and waits)
    crept = ~(np.hypot(*(pose[:, :2] - state.anchor).T) < CREEP)  # nan (first tick) counts as moved
    state.anchor = np.where(crept[:, None], pose[:, :2], state.anchor)
    state.moved_at = np.where(crept, t, state.moved_at)
    passage = ((estimate[:, :2].min(axis=1) < PASSAGE) & (estimate[:, 4:6].min(axis=1) < PASSAGE)
               & (estimate[:, 2:4].min(axis=1) >= params.clearance + FRONT) & (t - state.moved_at < params.stall))
    # a moving target within the capture distance is about to be tracked: not a trap to escape from
    enter = (reactive & params.enabled & (t - state.since >= params.stall) & seen & ~passage
             & ((distance >= capture) | stopped))
    # go round on the target's side (the boundary on the other) when the obstacle is ahead; an obstacle seen
    # beside the robot, nearer than anything ahead, is kept on its side (else the follower turned toward an
    # empty side, circled and lost it)
    left, right, front = estimate[:, :2].min(axis=1), estimate[:, 4:6].min(axis=1), estimate[:, 2:4].min(axis=1)
    first = np.where(front <= np.minimum(left, right), -np.where(bearing >= 0, 1.0, -1.0),
                     np.where(left < right, 1.0, -1.0))
    again = state.flip | (state.best >= state.last_hit - params.leave_margin)
    side = np.where(again & np.isfinite(state.last_hit), -state.side, first)
    state.side = np.where(enter, side, state.side)
    state.hit = np.where(enter, state.best, state.hit)
    state.began = np.where(enter, t, state.began)
    state.flip = np.where(enter, False, state.flip)
    state.seen_at = np.where(enter | seen, t, state.seen_at)

    length = t - state.began
    toward = free_along(estimate, model, radius, bearing)
    leave = (following & (length >= params.min_follow) & (distance < state.hit - params.leave_margin)
             & (np.abs(bearing) <= np.pi / 2) & (toward >= np.minimum(params.clearance + FREE, distance)))
    lost = following & (t - state.seen_at >= LOST)
    longest = params.max_follow * 2.0 ** state.tries
    give_up = following & ~leave & ((length >= longest) | lost)
    state.tries = np.where(give_up & ~lost, state.tries + 1, state.tries)
    # a stopped target within the capture distance with the way to it free: approach it, obstacle beside or not
    # (the governor bounds the arc's chord, so the turns on the way sweep nothing unseen; and not where tracking
    # would hand back to avoidance at once: `_select_robust`'s `blocked`)
    blocked = (ahead < robust.D_BLOCK) & (distance > ahead + robust.D_BLOCK)
    # nor while hugging an obstacle (a front or side sensor read below NEAR within the last HUG s): the
    # approach law then turns and creeps beside it, and a corner between the cones' rays reads several mm
    # too far (start_close-1055 touched a box corner read at 5-15 mm, 0.4-0.7 mm away)
    state.near_at = np.where(estimate[:, :6].min(axis=1) < NEAR, t, state.near_at)
    clear = (running & params.enabled & np.isin(mode, (ATTRACT, AVOID, FOLLOW)) & stopped & (distance < capture)
             & (np.abs(bearing) <= np.pi / 2) & (toward >= distance) & ~blocked & (t - state.near_at >= HUG))
    out_now = leave | give_up | (clear & following)
    state.last_hit = np.where(out_now, state.hit, state.last_hit)
    state.flip = np.where(give_up, True, state.flip)
    state.gain = np.where(out_now, 0.0, state.gain)
    state.best = np.where(out_now, distance, state.best)
    state.since = np.where(out_now, t, state.since)
    new = np.where(enter, FOLLOW, mode)
    new = np.where(out_now, ATTRACT, new)
    return np.where(clear, APPROACH, new)


def command(mode, v_r, v_l, state: State, estimate, ahead, params: Params, radius: float, wheel_base: float):
    """The wheel speeds with the boundary-following law (module docstring) for the robots in `follow`."""
    on = mode == FOLLOW
    if not on.any():
        return v_r, v_l
    s = state.side
    rows = np.arange(len(s))
    d_side = estimate[rows, np.where(s > 0, 0, 5)]
    d_diag = estimate[rows, np.where(s > 0, 1, 4)]
    wall = np.minimum(d_side, d_diag - DIAG)
    c = params.clearance
    turn = s * np.clip(K * (wall - c), -W_AWAY, params.speed / (radius + ROUND * c))
    blocked = (estimate[:, 2:4].min(axis=1) < c + FRONT) | (ahead < AHEAD)
    v = np.where(blocked, 0.0, params.speed)
    turn = np.where(blocked, -s * W_AWAY, turn)
    f_r, f_l = unicycle_to_wheels(v, turn, wheel_base)
    return np.where(on, f_r, v_r), np.where(on, f_l, v_l)
