"""Winding temperature on MuJoCo's ``<dcmotor thermal>``, plus the housing node it lacks.

MuJoCo 4's dcmotor carries a first-order thermal state (one activation, the winding's rise
``x = T_w − T_amb`` over its ``ambient``): at every physics step

    C' dx/dt = i'² R(T_w) − x / R',   R(T) = R_m (1 + α (T − T_ref)),   T_w = T_amb + x,

and R(T_w) is the resistance of its electrics (current ``V/R(T_w)`` at stall), while the
on-board controller's voltage law keeps the nominal R_m (a driver designed on the datasheet,
:mod:`rh2_sim.plant.motor_map`). The datasheet's network has a second, slow body, the
housing (:mod:`rh2_sim.params.thermal`). So MuJoCo's node is the winding against the
housing: ``R' = R_th1 / s²``, ``τ' = τ_w`` (s the current scale of
:class:`~rh2_sim.plant.motor_map.MotorMap`: MuJoCo's copper loss is s² times the physical
one, so ``x`` rises by P R_th1 exactly), and its ``ambient`` is the housing temperature
T_h, which :class:`HousingNodes` advances once per call to :meth:`HousingNodes.advance`
(the plant calls it after every batch of physics steps, i.e. once per control tick):

    T_h(t + h) = T_h∞ + (T_h(t) − T_h∞) e^(−h/τ'),  T_h∞ = (R_th2 T_w + R_th1 T_a)/(R_th1 + R_th2),
    τ' = C_h R_th1 R_th2 / (R_th1 + R_th2),

exact for T_w held over the tick; then ``ambient := T_h(t + h)`` and ``x := T_w − T_h`` (T_w
unchanged). The error is the winding seeing T_h as a staircase: at most h |dT_h/dt| ≈
h ΔT/τ_h (1 ms × 100 K / 1100 s ≈ 1e-4 K), docs/plant.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from rh2_sim.params.thermal import ThermalConditions, ThermalParams
from rh2_sim.plant.indexing import as_slice

__all__ = ["DriveThermal", "HousingNodes", "mujoco_thermal"]

_DYNPRM_RESISTANCE, _DYNPRM_AMBIENT = 2, 4
"""Where MuJoCo 4 keeps a dcmotor's thermal resistance and ambient in ``actuator_dynprm``
(measured: ``thermal = (R, C, τ, α, T_ref, T_amb)`` compiles to dynprm[2:5] = R, C, T_amb
and gainprm[2:4] = α, T_ref)."""


@dataclass(frozen=True)
class DriveThermal:
    """One drive's thermal data as the plant needs it."""

    params: ThermalParams
    conditions: ThermalConditions


def mujoco_thermal(params: ThermalParams, conditions: ThermalConditions,
                   current_scale: float) -> list[float]:
    """The dcmotor ``thermal`` attribute (R', C', τ, α, T_ref, T_amb) for the winding node
    against the housing, the housing starting at ``conditions.initial_temperature_c``."""
    return [params.winding_housing_k_per_w / current_scale**2, 0.0,
            params.winding_time_constant_s, params.temperature_coefficient_per_k,
            params.reference_temperature_c, conditions.start_c]


def has_thermal(model: mujoco.MjModel, actuators: np.ndarray) -> np.ndarray:
    """True where the dcmotor ``actuators`` carry a thermal state."""
    return model.actuator_dynprm[actuators, _DYNPRM_RESISTANCE] > 0.0


class HousingNodes:
    """The housings of a plant's drives, shape (n_sim, n_joint) (every drive has a thermal
    model), and the winding temperatures MuJoCo's state gives.

    Args:
        model, data: the plant's.
        actuators: the dcmotor ids, shape (n_sim, n_joint).
        temperature_adr: each drive's thermal activation (``data.act`` index).
        thermal: each drive's :class:`DriveThermal` (all of them have one).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, actuators: np.ndarray,
                 temperature_adr: np.ndarray, thermal: np.ndarray):
        self.model, self.data = model, data
        self.actuators = actuators
        self.temperature_adr = temperature_adr
        get = np.vectorize(lambda th, f: f(th), otypes=[float])
        self.r1 = get(thermal, lambda th: th.params.winding_housing_k_per_w)
        self.r2 = get(thermal, lambda th: th.params.housing_ambient_k_per_w)
        c_h = get(thermal, lambda th: th.params.housing_capacity_j_per_k)
        self.tau_s = c_h * self.r1 * self.r2 / (self.r1 + self.r2)
        self.ambient_c = get(thermal, lambda th: th.conditions.ambient_c)
        self.initial_c = get(thermal, lambda th: th.conditions.initial_temperature_c)
        self.limit_c = get(thermal, lambda th: th.params.max_winding_temperature_c)
        # hot path: views into MuJoCo's arrays (slices where the drives' entries are evenly
        # spaced), the steady-state weights and the decay factor of each interval length
        # used (one per control period)
        self._dynprm = model.actuator_dynprm[:, _DYNPRM_AMBIENT]
        self._act = data.act
        self._ambient_index = as_slice(actuators)
        self._act_index = as_slice(temperature_adr)
        self._w_winding = self.r2 / (self.r1 + self.r2)
        self._ambient_term = self.r1 * self.ambient_c / (self.r1 + self.r2)
        self._decay: dict[float, np.ndarray] = {}
        self.housing_c = self.initial_c.copy()
        self.reset()

    def reset(self) -> None:
        """Winding and housing at the initial temperature (the activation is 0 after
        ``mj_resetData``)."""
        self.housing_c = self.initial_c.copy()
        self._dynprm[self._ambient_index] = self.housing_c.reshape(-1)
        self._act[self._act_index] = 0.0

    def winding_c(self) -> np.ndarray:
        """T_w [°C]."""
        return self.housing_c + self._act[self._act_index].reshape(self.housing_c.shape)

    def advance(self, h_s: float) -> None:
        """Move the housings over the last ``h_s`` seconds with the winding temperature
        now (exact exponential), keeping the winding temperature."""
        decay = self._decay.get(h_s)
        if decay is None:
            decay = self._decay[h_s] = np.exp(-h_s / self.tau_s)
        t_w = self.winding_c()
        target = self._w_winding * t_w + self._ambient_term
        self.housing_c = target + (self.housing_c - target) * decay
        self._dynprm[self._ambient_index] = self.housing_c.reshape(-1)
        self._act[self._act_index] = (t_w - self.housing_c).reshape(-1)
