from typing import Any, Dict, List, Optional, Sequence, Tuple

from . import Robot

def chunk_ranges(total: int, chunks: int) -> List[Tuple[int, int]]: ...
def workspace(
    robot: Robot,
    client: Any,
    resolution: int = 32,
    rpy_deg: Sequence[float] = (0.0, 0.0, 0.0),
    tilt_deg: Optional[float] = None,
    tilt_samples: int = 3,
    wrench: Optional[Sequence[float]] = None,
    gravity: Optional[bool] = None,
    feasibility_only: bool = False,
    cable_diameter: float = 0.01,
    obstacles: Optional[str] = None,
    chunks: Optional[int] = None,
    retries: int = 3,
    progress: bool = True,
) -> Dict[str, Any]: ...
