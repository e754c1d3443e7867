"""A map of the robot's own IR hits and an optimistic grid planner that aims the attraction (issue 14).

Reactive attraction heads straight for the measured target; in clutter that leads into pockets that the
boundary follower then circles. Each robot keeps a grid of cell size h over a window round its start and
the first measured target, built only from what it senses:

* **Hits.** A front or side sensor j that sees something (d_j < d_max) marks the cell of the point on its
  axis at the measured distance, p = x + Rot(theta) (o_j + d_j u_j), from the odometric pose. Each hit
  blocks the cells within `inflate` mm of it (the body's centre keeps away from an obstacle; less than R,
  since a hit is only one point of the obstacle and the grid is optimistic). Unseen cells are free.
* **Plan.** When the straight segment from the robot to the target crosses a blocked cell, a Dijkstra search
  over 8-neighbours (edge costs h, h sqrt 2) from the target's cell gives the path length g(c) to it from
  every cell; it is recomputed when new cells were blocked or the target moved a cell since, at most every
  `replan` s. The cells within `inflate` of the robot and of the target are free for the search (a robot
  beside a wall, a target parked at one).
* **Aim.** The waypoint is the cell reached from the robot's cell by `lookahead` / h steps of steepest
  descent of g; the attraction controller, the avoidance's side (tie) and the free-way rule
  (`fuzzyrules.sim.robust`) get the bearing to it instead of the target's. With the segment free, or no path
  in the map, the robot aims at the target as before.

The parameters are the scenario's `[map]` section, off by default: on clutter_30 and wall_gap (T1, seeds
0-59) aiming at the waypoint gained nothing over the free-way rule alone and lost wall_gap layouts (README).
"""

from __future__ import annotations

import numpy as np

from fuzzyrules.robot.sensors import SensorModel

PAD = 400.0  # mm: the window reaches this far beyond the start and the first target
STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))  # (di, dj) 8-neighbours


class SensorMap:
    """Per robot: the blocked cells, the last plan's path lengths and when it was made."""

    def __init__(self, starts: np.ndarray, targets: np.ndarray, cell: float, inflate: float, lookahead: float,
                 replan: float) -> None:
        self.h, self.inflate, self.replan = cell, inflate, replan
        self.look = max(1, int(round(lookahead / cell)))
        low = np.minimum(starts, targets) - PAD
        extent = (np.maximum(starts, targets) + PAD - low).max(axis=0)
        self.origin = low  # (N, 2): the centre of cell (0, 0) [mm]
        self.shape = (int(np.ceil(extent[1] / cell)) + 1, int(np.ceil(extent[0] / cell)) + 1)  # rows (y), cols (x)
        n = len(starts)
        self.blocked = np.zeros((n, *self.shape), dtype=bool)
        self.g = np.full((n, *self.shape), np.inf)
        self.planned_at = np.full(n, -np.inf)
        self.goal = np.full((n, 2), -1, dtype=int)
        self.dirty = np.ones(n, dtype=bool)
        r = int(np.floor(inflate / cell))
        di, dj = np.mgrid[-r:r + 1, -r:r + 1]
        keep = np.hypot(di, dj) * cell <= inflate
        self.disc = np.stack([di[keep], dj[keep]], axis=1)  # (K, 2) cell offsets within `inflate`
        self.edges = _edges(self.shape, cell)

    def cell_of(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) integer (row, col) of world points (N, 2), clipped to the grid."""
        col = np.rint((points[:, 0] - self.origin[:, 0]) / self.h).astype(int)
        row = np.rint((points[:, 1] - self.origin[:, 1]) / self.h).astype(int)
        return np.stack([np.clip(row, 0, self.shape[0] - 1), np.clip(col, 0, self.shape[1] - 1)], axis=1)

    def add_hits(self, pose: np.ndarray, estimate: np.ndarray, model: SensorModel, running: np.ndarray) -> None:
        """Block the cells round each front or side sensor's axis point at its measured distance."""
        angle = pose[:, 2:3] + model.pointing[None, :6]
        mount = pose[:, 2:3] + model.mount[None, :6]
        d = estimate[:, :6]
        x = pose[:, 0:1] + model.radius * np.cos(mount) + d * np.cos(angle)
        y = pose[:, 1:2] + model.radius * np.sin(mount) + d * np.sin(angle)
        seen = (d < model.d_max - 1e-9) & running[:, None]
        robots, sensors = np.nonzero(seen)
        self.mark(robots, np.stack([x[robots, sensors], y[robots, sensors]], axis=1))

    def mark(self, robots: np.ndarray, points: np.ndarray) -> None:
        """Block, for robot robots[m], the cells within `inflate` of the hit points[m] (M, 2) [mm]."""
        if len(robots) == 0:
            return
        hit = self.cell_of_rows(robots, points[:, 0], points[:, 1])
        cells = hit[:, None, :] + self.disc[None]  # (M, K, 2)
        rows = np.broadcast_to(robots[:, None], cells.shape[:2])
        inside = ((cells[..., 0] >= 0) & (cells[..., 0] < self.shape[0]) & (cells[..., 1] >= 0)
                  & (cells[..., 1] < self.shape[1]))
        r, i, j = rows[inside], cells[..., 0][inside], cells[..., 1][inside]
        new = ~self.blocked[r, i, j]
        self.blocked[r, i, j] = True
        self.dirty[np.unique(r[new])] = True

    def cell_of_rows(self, robots, x, y) -> np.ndarray:
        """(M, 2) integer (row, col) of points (x[m], y[m]) in robot robots[m]'s grid, not clipped."""
        col = np.rint((x - self.origin[robots, 0]) / self.h).astype(int)
        row = np.rint((y - self.origin[robots, 1]) / self.h).astype(int)
        return np.stack([row, col], axis=1)

    def aim(self, t: float, pose: np.ndarray, target: np.ndarray, use: np.ndarray):
        """(N, 2) the point each robot in `use` aims at: the plan's waypoint, or the target (module docstring);
        and (N,) whether it is a waypoint."""
        out, planned = target.copy(), np.zeros(len(target), dtype=bool)
        here, goal = self.cell_of(pose[:, :2]), self.cell_of(target)
        ask = use & self._crossed(here, goal)
        moved = np.any(goal != self.goal, axis=1)
        stale = ask & (self.dirty | moved) & (t - self.planned_at >= self.replan - 1e-9)
        for k in np.nonzero(stale)[0]:
            self._plan(k, here[k], goal[k])
            self.goal[k], self.dirty[k], self.planned_at[k] = goal[k], False, t
        rows = np.nonzero(ask)[0]
        if len(rows) == 0:
            return out, planned
        cur = here[rows].copy()
        value = self.g[rows, cur[:, 0], cur[:, 1]]
        reachable = np.isfinite(value)
        for _ in range(self.look):
            best, best_cell = value.copy(), cur.copy()
            for di, dj in STEPS:
                i = np.clip(cur[:, 0] + di, 0, self.shape[0] - 1)
                j = np.clip(cur[:, 1] + dj, 0, self.shape[1] - 1)
                v = self.g[rows, i, j]
                better = v < best
                best = np.where(better, v, best)
                best_cell = np.where(better[:, None], np.stack([i, j], axis=1), best_cell)
            cur, value = best_cell, best
        point = self.origin[rows] + self.h * cur[:, ::-1]
        use_it = reachable & np.any(cur != here[rows], axis=1)
        out[rows] = np.where(use_it[:, None], point, target[rows])
        planned[rows] = use_it
        return out, planned

    def _crossed(self, here: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """(N,) whether the straight segment between the cells passes a blocked cell (beyond the ends' discs)."""
        span = np.abs(goal - here).max(axis=1)
        steps = int(span.max()) * 2 + 1
        f = np.linspace(0.0, 1.0, max(steps, 2))
        cells = np.rint(here[:, None, :] + f[None, :, None] * (goal - here)[:, None, :]).astype(int)
        n = len(here)
        hit = self.blocked[np.arange(n)[:, None], cells[..., 0], cells[..., 1]]
        # the ends' own surroundings are free for the search too (`_plan`): only what lies between counts
        ends = ((np.hypot(*(cells - here[:, None, :]).transpose(2, 0, 1)) * self.h <= self.inflate)
                | (np.hypot(*(cells - goal[:, None, :]).transpose(2, 0, 1)) * self.h <= self.inflate))
        return np.any(hit & ~ends, axis=1)

    def _plan(self, k: int, here: np.ndarray, goal: np.ndarray) -> None:
        # scipy only here: the map is off by default and `fuzzy simulate`'s start-up counts (issue 20)
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import dijkstra

        free = ~self.blocked[k]
        for centre in (here, goal):
            cells = centre[None] + self.disc
            ok = ((cells[:, 0] >= 0) & (cells[:, 0] < self.shape[0]) & (cells[:, 1] >= 0)
                  & (cells[:, 1] < self.shape[1]))
            free[cells[ok, 0], cells[ok, 1]] = True
        src, dst, cost = self.edges
        flat = free.ravel()
        keep = flat[src] & flat[dst]
        size = free.size
        graph = csr_matrix((cost[keep], (src[keep], dst[keep])), shape=(size, size))
        start = goal[0] * self.shape[1] + goal[1]
        self.g[k] = dijkstra(graph, directed=True, indices=start).reshape(self.shape)


def _edges(shape: tuple[int, int], cell: float):
    """Directed 8-neighbour edges (src, dst, cost) of a grid of `shape`, flat indices."""
    rows, cols = shape
    index = np.arange(rows * cols).reshape(shape)
    src, dst, cost = [], [], []
    for di, dj in STEPS:
        a = index[max(0, -di):rows - max(0, di), max(0, -dj):cols - max(0, dj)]
        b = index[max(0, di):rows - max(0, -di) or None, max(0, dj):cols - max(0, -dj) or None]
        src.append(a.ravel())
        dst.append(b.ravel())
        cost.append(np.full(a.size, cell * np.hypot(di, dj)))
    return np.concatenate(src), np.concatenate(dst), np.concatenate(cost)
