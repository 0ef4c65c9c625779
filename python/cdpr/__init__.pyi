from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
STATUS_NAMES: Tuple[str, ...]

ArrayLike = npt.ArrayLike

class Room:
    @staticmethod
    def load(path: str) -> Room: ...
    @staticmethod
    def from_toml(text: str) -> Room: ...
    def with_clearance(self, clearance: float) -> Room: ...
    @property
    def clearance(self) -> float: ...
    def obstacles(self) -> List[Dict[str, Any]]: ...
    def __len__(self) -> int: ...

class Robot:
    @staticmethod
    def builtin(name: str = "seed8") -> Robot: ...
    @staticmethod
    def builtin_names() -> list[str]: ...
    @staticmethod
    def load(path: str) -> Robot: ...
    @staticmethod
    def from_toml(text: str) -> Robot: ...
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Robot: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def num_cables(self) -> int: ...
    @property
    def payload_mass(self) -> float: ...
    def with_payload(self, mass: float) -> Robot: ...
    @property
    def home_position(self) -> npt.NDArray[np.float64]: ...
    def solve(
        self,
        position: Sequence[float],
        rpy_deg: Optional[Sequence[float]] = None,
        quaternion: Optional[Sequence[float]] = None,
        wrench: Optional[Sequence[float]] = None,
        gravity: Optional[bool] = None,
        method: str = "exact-qp",
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
        twist: Optional[Sequence[float]] = None,
    ) -> Dict[str, Any]: ...
    def lengths(
        self, positions: ArrayLike, rpy_deg: Optional[ArrayLike] = None, quaternions: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]: ...
    def jacobians(
        self, positions: ArrayLike, rpy_deg: Optional[ArrayLike] = None, quaternions: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]: ...
    def tensions(
        self,
        positions: ArrayLike,
        rpy_deg: Optional[ArrayLike] = None,
        quaternions: Optional[ArrayLike] = None,
        wrenches: Optional[ArrayLike] = None,
        gravity: Optional[bool] = None,
        method: str = "exact-qp",
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.str_]]: ...
    def trajectory(
        self,
        vias: Optional[ArrayLike] = None,
        profile: Optional[str] = "time-optimal",
        *,
        task: Optional[str] = None,
        duration: Optional[float] = None,
        max_speed: Optional[float] = None,
        max_accel: Optional[float] = None,
        max_jerk: Optional[float] = None,
        max_angular_speed: Optional[float] = None,
        max_angular_accel: Optional[float] = None,
        max_angular_jerk: Optional[float] = None,
        cable_speed_max: Optional[float] = None,
        cable_accel_max: Optional[float] = None,
        grid: Optional[int] = None,
        pass_through: bool = False,
        payload: Optional[float] = None,
        method: Optional[str] = None,
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
        dt: Optional[float] = None,
        verify_simulation: bool = False,
        stiffness: Optional[float] = None,
        damping_ratio: Optional[float] = None,
        max_tracking_error: Optional[float] = None,
        cable_jerk_max: Optional[float] = None,
        tension_rate_max: Optional[float] = None,
    ) -> Dict[str, Any]: ...
    def simulate(
        self,
        vias: Optional[ArrayLike] = None,
        profile: Optional[str] = "time-optimal",
        *,
        task: Optional[str] = None,
        hold: Optional[Sequence[float]] = None,
        rpy_deg: Optional[Sequence[float]] = None,
        controller: str = "lengths",
        kp: Optional[ArrayLike] = None,
        kd: Optional[ArrayLike] = None,
        stiffness: Optional[float] = None,
        damping_ratio: Optional[float] = None,
        dt: Optional[float] = None,
        integrator: str = "rk4",
        control_dt: Optional[float] = None,
        duration: Optional[float] = None,
        payload: Optional[float] = None,
        actual_payload: Optional[float] = None,
        winch_speed_max: Optional[float] = None,
        winch_accel_max: Optional[float] = None,
        method: Optional[str] = None,
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
        sample_dt: Optional[float] = None,
        segment_duration: Optional[float] = None,
        max_speed: Optional[float] = None,
        max_accel: Optional[float] = None,
        max_jerk: Optional[float] = None,
        max_angular_speed: Optional[float] = None,
        max_angular_accel: Optional[float] = None,
        max_angular_jerk: Optional[float] = None,
        cable_speed_max: Optional[float] = None,
        cable_accel_max: Optional[float] = None,
        grid: Optional[int] = None,
        pass_through: bool = False,
        verify_simulation: bool = False,
        max_tracking_error: Optional[float] = None,
        cable_jerk_max: Optional[float] = None,
        tension_rate_max: Optional[float] = None,
    ) -> Dict[str, Any]: ...
    def collisions(
        self, positions: Any, rpy_deg: Any = None, quaternions: Any = None, *, room: Room
    ) -> Dict[str, Any]: ...
    def is_valid(
        self,
        position: Sequence[float],
        rpy_deg: Optional[Sequence[float]] = None,
        *,
        room: Room,
        method: str = "exact-qp",
    ) -> bool: ...
    def plan(
        self,
        start: Any = None,
        goal: Any = None,
        *,
        task: Optional[str] = None,
        obstacles: Optional[Sequence[str]] = None,
        clearance: Optional[float] = None,
        payload: Optional[float] = None,
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
        seed: Optional[int] = None,
        time_limit: Optional[float] = None,
        dt: Optional[float] = None,
        **limits: Any,
    ) -> Dict[str, Any]: ...
    def workspace(
        self,
        resolution: int = 32,
        rpy_deg: Sequence[float] = (0.0, 0.0, 0.0),
        tilt_deg: Optional[float] = None,
        tilt_samples: int = 3,
        wrench: Optional[Sequence[float]] = None,
        gravity: Optional[bool] = None,
        feasibility_only: bool = False,
        cable_diameter: float = 0.01,
        obstacles: Optional[str] = None,
    ) -> Dict[str, Any]: ...
