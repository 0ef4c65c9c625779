from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
STATUS_NAMES: Tuple[str, ...]

ArrayLike = npt.ArrayLike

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
        gravity: bool = True,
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
        gravity: bool = True,
        method: str = "exact-qp",
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.str_]]: ...
    def workspace(
        self,
        resolution: int = 32,
        rpy_deg: Sequence[float] = (0.0, 0.0, 0.0),
        tilt_deg: Optional[float] = None,
        tilt_samples: int = 3,
        wrench: Optional[Sequence[float]] = None,
        gravity: bool = True,
        feasibility_only: bool = False,
        cable_diameter: float = 0.01,
    ) -> Dict[str, Any]: ...
