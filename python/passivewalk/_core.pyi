"""Type stubs of the Rust engine (passivewalk._core)."""

from typing import Any

import numpy as np
from numpy.typing import NDArray

__version__: str

class EngineError(Exception): ...

class StrideResult:
    @property
    def state(self) -> NDArray[np.float64]: ...
    @property
    def before_impact(self) -> NDArray[np.float64]: ...
    @property
    def period(self) -> float: ...
    @property
    def status(self) -> str: ...
    @property
    def reason(self) -> str: ...
    @property
    def events(self) -> list[tuple[float, str]]: ...
    @property
    def jacobian(self) -> NDArray[np.float64] | None: ...
    @property
    def period_gradient(self) -> NDArray[np.float64] | None: ...
    @property
    def rhs_evaluations(self) -> int: ...

class WalkResult:
    @property
    def times(self) -> NDArray[np.float64]: ...
    @property
    def states(self) -> NDArray[np.float64]: ...
    @property
    def modes(self) -> NDArray[np.uint64]: ...
    @property
    def event_times(self) -> NDArray[np.float64]: ...
    @property
    def event_kinds(self) -> list[str]: ...
    @property
    def section_states(self) -> NDArray[np.float64]: ...
    @property
    def periods(self) -> NDArray[np.float64]: ...
    @property
    def status(self) -> str: ...
    @property
    def reason(self) -> str: ...

class Engine:
    @staticmethod
    def simplest(
        slope: float, swings: int = 1, impulse: float = 0.0, hip_stiffness: float = 0.0
    ) -> Engine: ...
    @staticmethod
    def rimless(slope: float, half_angle: float) -> Engine: ...
    @staticmethod
    def planar(
        slope: float,
        thigh: tuple[float, float, float, float, float],
        shank: tuple[float, float, float, float, float] | None = None,
        hip_mass: float = 0.0,
        foot_radius: float = 0.0,
        foot_offset: float = 0.0,
        knee_stop: float = 0.0,
        gravity: float = 1.0,
        hip_stiffness: float = 0.0,
        hip_damping: float = 0.0,
        lock_knees: bool = False,
    ) -> Engine: ...
    @staticmethod
    def walker3d(
        slope: float,
        leg: tuple[float, float, float, float, float],
        inertia: list[float],
        hip_mass: float = 0.0,
        hip_spacing: float = 0.0,
        foot_radius: float = 0.0,
        hip_stiffness: float = 0.0,
        hip_damping: float = 0.0,
        steering_damping: float = 0.0,
        gravity: float = 1.0,
    ) -> Engine: ...
    def points3d(self, x: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def heelstrike_report3d(self, x: NDArray[np.float64]) -> dict[str, Any]: ...
    def angular_momenta3d(
        self, x: NDArray[np.float64], about: list[float]
    ) -> tuple[tuple[float, float, float], float]: ...
    def total_mass3d(self) -> float: ...
    @property
    def name(self) -> str: ...
    @property
    def state_dim(self) -> int: ...
    def enter(self, x: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def points(self, x: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def monitors(
        self, x: NDArray[np.float64], mode: int = 2
    ) -> tuple[float, float, float, float]: ...
    def heelstrike_report(self, x: NDArray[np.float64]) -> dict[str, Any]: ...
    def angular_momenta(
        self, x: NDArray[np.float64], about: tuple[float, float]
    ) -> tuple[float, float, float]: ...
    def planar_constants(self) -> tuple[float, float, float]: ...
    @property
    def dim(self) -> int: ...
    @property
    def section_dim(self) -> int: ...
    def stride(
        self,
        x: NDArray[np.float64],
        rtol: float = 1e-10,
        atol: float = 1e-10,
        t_max: float | None = None,
        method: str = "dop853",
        jacobian: bool = False,
    ) -> StrideResult: ...
    def strides(
        self,
        xs: NDArray[np.float64],
        rtol: float = 1e-10,
        atol: float = 1e-10,
        t_max: float | None = None,
        method: str = "dop853",
        threads: int | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.uint8], list[str]]: ...
    def simulate(
        self,
        x: NDArray[np.float64],
        steps: int = 1,
        rtol: float = 1e-10,
        atol: float = 1e-10,
        t_max: float | None = None,
        method: str = "dop853",
        dt: float = 0.0,
    ) -> WalkResult: ...
    def lift(self, z: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def project(self, x: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def lift_jacobian(self, z: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def project_jacobian(self, x: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def rhs(self, x: NDArray[np.float64], mode: int = 0) -> NDArray[np.float64]: ...
    def energy(self, x: NDArray[np.float64], mode: int = 0) -> float: ...
    def kinetic_energy(self, x: NDArray[np.float64], mode: int = 0) -> float: ...

def bifurcation_sweep(
    engines: list[Engine],
    x0: NDArray[np.float64],
    transient: int,
    keep: int,
    chunk_len: int,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    t_max: float | None = None,
    method: str = "dop853",
) -> tuple[NDArray[np.float64], NDArray[np.int64], list[str]]: ...

#: status codes of a stride in a batch (``Strides.codes``)
STRIDE_OK: int
STRIDE_FELL: int
STRIDE_FAILED: int
#: modes of a planar kneed walker's step: swing knee held at its stop, free, locked
PLANAR_KNEE_HELD: int
PLANAR_KNEE_FREE: int
PLANAR_KNEE_LOCKED: int
