"""The walk study's draws: one walk's actuator, bus and robot parameters from the master
seed and the walk's index alone.

Per joint (each of the 12 independently) the drive parameters of
:data:`rh2_sim.walk.legs.DRIVE_SCALES` (spring stiffness c, Coulomb C_t and viscous f_t
friction, ΔC_t, rotor inertia J_m, R, L, K_t) are multiplied by a factor. By default the
factor follows Table 2's spread as the Monte Carlo study draws it
(:mod:`rh2_sim.studies.robustness.sampling`): a normal of σ = min distance of the nominal to
the stable domain's bounds / 3, truncated to the domain, divided by the Table 2 nominal —
the joint's own nominal value times the relative spread Table 2 gives that parameter
(f_t, whose nominal sits on its bound, stays nominal). With ``spread_percent`` P every
factor is uniform in [1 − P/100, 1 + P/100] instead.

Bus: T_sc and T_ca are the scenario's times a factor drawn the same way (Table 2's rows
T_sc, T_ca, or ±P %), rounded to the physics step; the encoder noise σ is the scenario's
times a uniform factor in [0.5, 1.5] (±P % with ``spread_percent``).
Robot: a payload welded to the trunk, mass uniform in [0, ``payload_max_kg``], its centre
of mass uniform in ±``payload_offset_max_m`` on each axis of the trunk frame; the sole–floor
friction uniform in ``floor_friction``. Optionally a lateral push (±y, sign drawn) of
magnitude uniform in ``push_n`` on the trunk for ``push_duration_s``, starting at a uniform
time of the plan's single-support phases.

Determinism: walk i draws from ``numpy.random.default_rng([seed, i])`` alone, in a fixed
order (every draw is made whatever the options, so an option changes only what it names),
so its values and noise seed do not depend on batching, workers or the controllers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rh2_sim.errors import ConfigError
from rh2_sim.params import TABLE2
from rh2_sim.studies.robustness.sampling import McDistribution, _truncated_normal
from rh2_sim.walk.legs import DRIVE_SCALES

__all__ = ["WalkDistribution", "WalkDraw", "draw_walk", "BUS_SYMBOLS"]

BUS_SYMBOLS = ("T_sc", "T_ca")


def _nominal(symbol: str) -> float:
    return next(r.nominal for r in TABLE2 if r.symbol == symbol)


@dataclass(frozen=True)
class WalkDistribution:
    """Where a walk's parameters are drawn (module docstring). Lengths in m, masses in kg,
    forces in N, times in s."""

    spread_percent: float | None = None
    """Uniform ±P % on every factor instead of Table 2's spreads (None: Table 2)."""
    encoder_noise_factor: tuple[float, float] = (0.5, 1.5)
    payload_max_kg: float = 3.0
    payload_offset_max_m: float = 0.05
    floor_friction: tuple[float, float] = (0.5, 1.0)
    push_n: tuple[float, float] | None = None
    """Lateral push magnitude range [N]; None: no push."""
    push_duration_s: float = 0.1

    def __post_init__(self) -> None:
        p = self.spread_percent
        if p is not None and not (isinstance(p, int | float) and 0 <= p < 100):
            raise ConfigError(f"spread_percent = {p!r} is invalid; allowed: a number in "
                              f"[0, 100)")
        for name, lo_min, hi_max in (("encoder_noise_factor", 0.0, math.inf),
                                     ("floor_friction", 0.0, 5.0)):
            lo, hi = getattr(self, name)
            if not lo_min <= lo <= hi <= hi_max:
                raise ConfigError(f"{name} = [{lo}, {hi}] is invalid; allowed: "
                                  f"{lo_min:g} <= min <= max <= {hi_max:g}")
        if not 0 <= self.payload_max_kg <= 1000:
            raise ConfigError(f"payload_max_kg = {self.payload_max_kg!r} is invalid; allowed: "
                              f"0 .. 1000 kg")
        if not 0 <= self.payload_offset_max_m <= 2:
            raise ConfigError(f"payload_offset_max_m = {self.payload_offset_max_m!r} is "
                              f"invalid; allowed: 0 .. 2 m")
        if self.push_n is not None:
            lo, hi = self.push_n
            if not 0 <= lo <= hi < math.inf:
                raise ConfigError(f"push_n = {lo},{hi} is invalid; allowed: MIN,MAX with "
                                  f"0 <= MIN <= MAX (N)")
        if not 0 < self.push_duration_s < math.inf:
            raise ConfigError(f"push_duration_s = {self.push_duration_s!r} is invalid; "
                              f"allowed: a number > 0 (s)")

    def factor(self, rng: np.random.Generator, symbol: str) -> float:
        """One multiplicative factor of the Table 2 parameter ``symbol`` [-]."""
        u = rng.random()
        if self.spread_percent is not None:
            p = self.spread_percent / 100.0
            return 1.0 - p + 2.0 * p * u
        dist = McDistribution()
        nominal = _nominal(symbol)
        lo, hi = dist.bounds[symbol]
        return _truncated_normal(u, nominal, dist.sigma(symbol), lo, hi) / nominal


@dataclass(frozen=True)
class WalkDraw:
    """One walk's drawn values (SI units; factors [-])."""

    index: int
    drive_scales: dict[str, dict[str, float]]
    """Joint name → {symbol of DRIVE_SCALES: factor}."""
    sensor_delay_s: float
    actuator_delay_s: float
    encoder_noise_rad: float
    payload_kg: float
    payload_offset_m: tuple[float, float, float]
    floor_friction: float
    push_force_n: float
    """Signed lateral (y) push force [N]; 0: no push."""
    push_start_s: float
    """Simulation time the push starts [s] (meaningless without a push)."""
    noise_seed: int

    def values(self) -> dict[str, float]:
        """Every drawn value, flat: ``<symbol>.<joint>`` factors, then the rest."""
        out = {f"{s}.{j}": f for j, scales in self.drive_scales.items()
               for s, f in scales.items()}
        out.update(T_sc=self.sensor_delay_s, T_ca=self.actuator_delay_s,
                   encoder_noise_rad=self.encoder_noise_rad, payload_kg=self.payload_kg,
                   payload_offset_x_m=self.payload_offset_m[0],
                   payload_offset_y_m=self.payload_offset_m[1],
                   payload_offset_z_m=self.payload_offset_m[2],
                   floor_friction=self.floor_friction, push_force_n=self.push_force_n,
                   push_start_s=self.push_start_s)
        return out


def draw_walk(seed: int, index: int, dist: WalkDistribution, joint_names: tuple[str, ...],
              nominal_delays_s: tuple[float, float], nominal_noise_rad: float,
              physics_step_s: float, single_support_s: list[tuple[float, float]]) -> WalkDraw:
    """Walk ``index``'s draw (module docstring). ``nominal_delays_s``: the scenario's (T_sc,
    T_ca) [s]; ``single_support_s``: the plan's single-support windows in simulation time
    [s] (where a push may start)."""
    rng = np.random.default_rng([seed, index])
    scales = {j: {s: dist.factor(rng, s) for s in DRIVE_SCALES} for j in joint_names}
    delays = [round(nom * dist.factor(rng, sym) / physics_step_s) * physics_step_s
              for nom, sym in zip(nominal_delays_s, BUS_SYMBOLS, strict=True)]
    u_noise = rng.random()
    if dist.spread_percent is None:
        lo, hi = dist.encoder_noise_factor
    else:
        lo, hi = 1 - dist.spread_percent / 100, 1 + dist.spread_percent / 100
    noise = nominal_noise_rad * (lo + (hi - lo) * u_noise)
    payload = dist.payload_max_kg * rng.random()
    offset = tuple(float(v) for v in dist.payload_offset_max_m * (2 * rng.random(3) - 1))
    friction = float(rng.uniform(*dist.floor_friction))
    u_push, u_sign, u_time = rng.random(3)
    force, start = 0.0, 0.0
    if dist.push_n is not None and single_support_s:
        force = (dist.push_n[0] + (dist.push_n[1] - dist.push_n[0]) * u_push) * \
            (1.0 if u_sign < 0.5 else -1.0)
        total = sum(b - a for a, b in single_support_s)
        at = u_time * total
        for a, b in single_support_s:
            if at <= b - a:
                start = a + at
                break
            at -= b - a
        start = round(start / physics_step_s) * physics_step_s
    noise_seed = int(rng.integers(0, 2**63 - 1))
    return WalkDraw(index, scales, float(delays[0]), float(delays[1]), float(noise),
                    float(payload), (float(offset[0]), float(offset[1]), float(offset[2])),
                    friction, float(force), float(start), noise_seed)
