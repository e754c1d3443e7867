"""The eight Khepera II infrared proximity sensors (PAPER-NOTES 1.1, 1.2 and 5 item 1).

Sensor i sits on the 70 mm body at radius 35 mm and body angle ``SENSOR_MOUNT[i]`` and looks along body
angle ``SENSOR_POINTING[i]`` (KiKS layout; robot frame x forward, y left, angles CCW). Each sensor is a
cone of ``n_rays`` rays spread over +/- ``aperture``; its distance is the minimum over the rays (one ray
leaves blind spots between sensors 1-2 and 3-4). The response (Enki's, in mm) and its inverse are

    raw = clip(min(raw_max, A exp(-(d - d0)/lam)) [d < range] + offset_i + sigma n_i, 0, raw_max),
    d_hat = clip(d0 - lam ln((raw - offset_i) / A), d_min, d_max)    (d_hat = d_max when raw <= offset_i),

with ``n_i`` standard normal draws supplied by the caller (see ``fuzzyrules.sim.noise``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.robot.world import Worlds, ray_cast

__all__ = ["BACK", "LEFT", "RIGHT", "SENSOR_MOUNT", "SENSOR_POINTING", "Readings", "SensorModel", "read"]

SENSOR_MOUNT = np.radians([68.0, 43.0, 13.0, -13.0, -43.0, -68.0, -158.0, 158.0])
SENSOR_POINTING = np.radians([90.0, 45.0, 10.0, -10.0, -45.0, -90.0, 180.0, 180.0])
SENSOR_MOUNT.setflags(write=False)
SENSOR_POINTING.setflags(write=False)
LEFT, RIGHT, BACK = (0, 1, 2), (3, 4, 5), (6, 7)


def _zeros8() -> np.ndarray:
    return np.zeros(8)


@dataclass(frozen=True, eq=False)
class SensorModel:
    """Geometry, response and noise of the IR ring.

    Attributes:
        amplitude: A [raw counts].
        d0: distance at which the unsaturated response equals A [mm].
        lam: decay length lambda [mm].
        raw_max: ADC saturation (10 bits) [raw counts].
        range_max: no response at or beyond this distance; also the ray length [mm].
        offset: (8,) or (N, 8) per-sensor ambient offset [raw counts].
        sigma: Gaussian noise standard deviation [raw counts].
        aperture: cone half-angle [rad]; the rays are spread evenly over [-aperture, +aperture].
        n_rays: rays per sensor (1 = a single ray along the pointing direction).
        d_min, d_max: clip range of the distance estimate [mm].
        radius: mounting radius on the body [mm].
        mount, pointing: (8,) body angles of the sensor positions and axes [rad].
    """

    amplitude: float = 1100.0
    d0: float = 10.0
    lam: float = 25.0
    raw_max: float = 1023.0
    range_max: float = 100.0
    offset: np.ndarray = field(default_factory=_zeros8)
    sigma: float = 0.0
    aperture: float = float(np.radians(15.0))
    n_rays: int = 3
    d_min: float = 5.0
    d_max: float = 60.0
    radius: float = 35.0
    mount: np.ndarray = field(default_factory=SENSOR_MOUNT.copy)
    pointing: np.ndarray = field(default_factory=SENSOR_POINTING.copy)

    def __post_init__(self) -> None:
        for name in ("offset", "mount", "pointing"):
            value = np.array(getattr(self, name), dtype=float)
            # offsets may differ per robot (a per-seed spread): (N, 8) broadcasts against (N, 8) readings
            if value.shape[-1:] != (8,) or value.ndim > (2 if name == "offset" else 1):
                raise ValueError(f"expected {name} of shape (8,){' or (N, 8)' if name == 'offset' else ''}, "
                                 f"but got {value.shape}")
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        if self.n_rays < 1:
            raise ValueError(f"expected n_rays >= 1, but got {self.n_rays}")

    def response(self, distance: ArrayLike) -> np.ndarray:
        """Noise-free response without offset: ``min(raw_max, A exp(-(d - d0)/lam))``, 0 for d >= range.

        Args:
            distance: (N, 8) or any shape [mm].

        Returns:
            Same shape [raw counts].
        """
        d = np.asarray(distance, dtype=float)
        r = np.minimum(self.raw_max, self.amplitude * np.exp(-(d - self.d0) / self.lam))
        return np.where(d < self.range_max, r, 0.0)

    def estimate_distance(self, raw: ArrayLike) -> np.ndarray:
        """Inverse response: ``clip(d0 - lam ln((raw - offset)/A), d_min, d_max)``, d_max if raw <= offset.

        Args:
            raw: (N, 8) readings [raw counts] (the offset broadcasts over the last axis).

        Returns:
            (N, 8) distance estimates [mm].
        """
        x = np.asarray(raw, dtype=float) - self.offset
        d = self.d0 - self.lam * np.log(np.where(x > 0, x, self.amplitude) / self.amplitude)
        return np.clip(np.where(x > 0, d, self.d_max), self.d_min, self.d_max)

    def rays(self, pose: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Ray origins and unit directions in the world frame.

        Args:
            pose: (N, 3) [mm, mm, rad].

        Returns:
            ``(origins, directions)``, each (N, 8, n_rays, 2) [mm] / unit.
        """
        pose = np.asarray(pose, dtype=float)
        a = pose[:, None, 2]  # (N, 1)
        at = a + self.mount  # (N, 8)
        origin = pose[:, None, :2] + self.radius * np.stack([np.cos(at), np.sin(at)], axis=-1)
        spread = np.linspace(-self.aperture, self.aperture, self.n_rays) if self.n_rays > 1 else np.zeros(1)
        beam = (a + self.pointing)[..., None] + spread  # (N, 8, n_rays)
        direction = np.stack([np.cos(beam), np.sin(beam)], axis=-1)
        return np.broadcast_to(origin[:, :, None, :], direction.shape), direction


@dataclass(frozen=True, eq=False)
class Readings:
    """One reading of the IR ring for N robots.

    Attributes:
        distance: (N, 8) true cone distance from each sensor position, ``range_max`` if nothing [mm].
        raw: (N, 8) simulated sensor values in [0, raw_max] [raw counts].
        estimate: (N, 8) distance estimates from ``raw``, what the controller sees [mm].
    """

    distance: np.ndarray
    raw: np.ndarray
    estimate: np.ndarray


def read(worlds: Worlds, pose: ArrayLike, model: SensorModel, noise: ArrayLike | None = None) -> Readings:
    """Cast the sensor cones and turn distances into raw values and distance estimates.

    Args:
        worlds: the N robots' worlds.
        pose: (N, 3) [mm, mm, rad].
        model: the sensor model.
        noise: (N, 8) standard normal draws scaled by ``model.sigma``, or None for no noise.

    Returns:
        The readings, (N, 8) each.
    """
    origins, directions = model.rays(pose)
    n, s, r = directions.shape[:3]
    t = ray_cast(worlds, origins.reshape(n, s * r, 2), directions.reshape(n, s * r, 2), model.range_max)
    distance = t.reshape(n, s, r).min(axis=-1)
    raw = model.response(distance) + model.offset
    if noise is not None:
        raw = raw + model.sigma * np.asarray(noise, dtype=float)
    raw = np.clip(raw, 0.0, model.raw_max)
    return Readings(distance=distance, raw=raw, estimate=model.estimate_distance(raw))
