"""cdpr: cable-driven parallel robots on numpy arrays.

The same solver core as the ``cdpr`` command line (Rust): inverse kinematics, ``J_inv``, tension
distribution (eight methods, ``exact-qp`` by default) and the wrench-feasible workspace. Batched
calls take arrays of poses and run in Rust on all cores with the GIL released.

Conventions (as everywhere in cdpr): SI units (m, N, N·m, kg, s); orientations as roll, pitch, yaw
in degrees, fixed-axis XYZ, ``R = Rz(yaw) Ry(pitch) Rx(roll)``, or quaternions ``w, x, y, z``;
cable ``i`` goes from the frame exit point ``u_i`` to the platform point ``s_i``,
``l_i = R s_i + o - u_i``; rows of ``J_inv`` are ``[l̂_iᵀ, (R s_i × l̂_i)ᵀ]``; statics
``J_invᵀ τ = w`` with ``w`` the external wrench on the platform.

The load: ``gravity=True`` (default) adds the weight of platform and payload; ``wrench`` adds a
fixed external wrench ``[fx, fy, fz, mx, my, mz]``. ``wrench=W, gravity=False`` is exactly ``W``.

Example::

    import cdpr, numpy as np
    robot = cdpr.Robot.builtin("seed8")
    robot.solve([0, 0, 1])["tensions"]         # the seed's 419.143 / 399.342 N
    tau, status = robot.tensions(np.random.uniform([-2, -2, 0.5], [2, 2, 2.5], (1000, 3)))
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from . import _core

__all__ = ["Robot", "STATUS_NAMES", "__version__"]
__version__: str = _core.__version__

#: The statuses ``Robot.tensions`` reports, one per pose.
STATUS_NAMES: Tuple[str, ...] = tuple(_core.STATUS_NAMES)
_STATUS_ARRAY = np.array(STATUS_NAMES)


def _rows(x: Any, width: int, name: str, n: Optional[int] = None) -> np.ndarray:
    """``x`` as a C-contiguous float64 array of shape (n, width); one row is broadcast to n."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be an array of numbers: {e}") from None
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != width:
        raise ValueError(f"{name} must have shape (n, {width}) or ({width},), got {np.shape(x)}")
    if n is not None and a.shape[0] != n:
        if a.shape[0] != 1:
            raise ValueError(f"{name} has {a.shape[0]} rows where {n} poses were given")
        a = np.broadcast_to(a, (n, width))
    return np.ascontiguousarray(a)


def _vector(x: Any, width: int, name: str) -> Optional[list]:
    if x is None:
        return None
    if isinstance(x, (list, tuple)) and len(x) == width:
        try:
            return [float(v) for v in x]
        except (TypeError, ValueError):
            pass
    a = np.asarray(x, dtype=np.float64).reshape(-1)
    if a.shape != (width,):
        raise ValueError(f"{name} must have {width} values, got {np.shape(x)}")
    return [float(v) for v in a]


def _poses(positions: Any, rpy_deg: Any, quaternions: Any):
    p = _rows(positions, 3, "positions")
    n = p.shape[0]
    if rpy_deg is not None and quaternions is not None:
        raise ValueError("give rpy_deg or quaternions, not both")
    r = None if rpy_deg is None else _rows(rpy_deg, 3, "rpy_deg", n)
    q = None if quaternions is None else _rows(quaternions, 4, "quaternions", n)
    return p, r, q


def _limit(x: Optional[float], name: str) -> Optional[float]:
    if x is None:
        return None
    try:
        return float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of N") from None


class Robot:
    """A cable robot model. Build one with :meth:`builtin`, :meth:`load` or :meth:`from_dict`."""

    __slots__ = ("_r",)

    def __init__(self, core: "_core.Robot"):
        self._r = core

    # -- construction ------------------------------------------------------------------------
    @staticmethod
    def builtin(name: str = "seed8") -> "Robot":
        """A built-in robot: ``seed8`` (the seed report's 8-cable robot), ``seed6``, ``ipanema2``."""
        return Robot(_core.Robot.builtin(name))

    @staticmethod
    def builtin_names() -> list:
        """Names of the built-in robots."""
        return list(_core.Robot.builtin_names())

    @staticmethod
    def load(path: str) -> "Robot":
        """A robot from a file: cdpr TOML, a CASPR cables ``.xml`` or a WireX ``.wcrfx``."""
        return Robot(_core.Robot.load(str(path)))

    @staticmethod
    def from_toml(text: str) -> "Robot":
        """A robot from the text of a cdpr TOML robot file."""
        return Robot(_core.Robot.from_toml(text))

    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "Robot":
        """A robot from its model dict (:meth:`to_dict`); validated like a file."""
        import json

        try:
            text = json.dumps(d, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"robot dict: {e}") from None
        return Robot(_core.Robot.from_json(text))

    def to_dict(self) -> Dict[str, Any]:
        """The model as ``cdpr robot show --json`` prints it (unbounded limits are None)."""
        return self._r.to_dict()

    def to_toml(self) -> str:
        """The model as the text of a TOML robot file."""
        return self._r.to_toml()

    def __reduce__(self):
        # Pickled (e.g. to a Dask worker) as its model dict's JSON: exact, and small.
        return (_from_json, (self._r.to_json(),))

    def __repr__(self) -> str:
        return repr(self._r)

    @property
    def name(self) -> str:
        """Short name, e.g. ``seed8``."""
        return self._r.name

    @property
    def payload_mass(self) -> float:
        """Payload mass, kg."""
        return self._r.payload_mass

    def with_payload(self, mass: float) -> "Robot":
        """The same robot carrying ``mass`` kg of payload of the same shape (inertia scaled)."""
        return Robot(self._r.with_payload_mass(float(mass)))

    @property
    def num_cables(self) -> int:
        """Number of cables N."""
        return self._r.num_cables

    @property
    def home_position(self) -> np.ndarray:
        """The home position, m."""
        return np.array(self._r.home_position)

    # -- one pose ----------------------------------------------------------------------------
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
    ) -> Dict[str, Any]:
        """Solves one pose; returns the ``cdpr solve --json`` document as a dict.

        Raises ``ValueError`` for bad input (NaN, a pose outside the frame, an unknown method);
        an infeasible tension distribution is ``result["status"]``, not an exception.
        """
        return self._r.solve(
            _vector(position, 3, "position"),
            _vector(rpy_deg, 3, "rpy_deg"),
            _vector(quaternion, 4, "quaternion"),
            _vector(wrench, 6, "wrench"),
            bool(gravity),
            str(method),
            _limit(tension_min, "tension_min"),
            _limit(tension_max, "tension_max"),
            _vector(twist, 6, "twist"),
        )

    # -- batches -----------------------------------------------------------------------------
    def lengths(self, positions: Any, rpy_deg: Any = None, quaternions: Any = None) -> np.ndarray:
        """Cable lengths, shape (n, N), m, for positions (n, 3) and optional orientations
        (n, 3) roll-pitch-yaw in degrees or (n, 4) quaternions w, x, y, z (one row broadcasts)."""
        return self._r.lengths(*_poses(positions, rpy_deg, quaternions))

    def jacobians(self, positions: Any, rpy_deg: Any = None, quaternions: Any = None) -> np.ndarray:
        """``J_inv`` per pose, shape (n, N, 6): row i is ``[l̂_iᵀ, (R s_i × l̂_i)ᵀ]``."""
        return self._r.jacobians(*_poses(positions, rpy_deg, quaternions))

    def tensions(
        self,
        positions: Any,
        rpy_deg: Any = None,
        quaternions: Any = None,
        wrenches: Any = None,
        gravity: bool = True,
        method: str = "exact-qp",
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """Tensions (n, N) in N and a status per pose (n,) of str (see ``STATUS_NAMES``).

        ``wrenches`` (n, 6) or (6,) is the external wrench on the platform (world frame, about
        the platform origin); ``gravity`` adds the weight. Where a pose cannot be served at all
        (``outside-frame``, ``invalid-pose``) its tensions are NaN; otherwise they are the
        method's answer even when the status is not ``feasible``.
        """
        p, r, q = _poses(positions, rpy_deg, quaternions)
        w = None if wrenches is None else _rows(wrenches, 6, "wrenches", p.shape[0])
        tau, codes = self._r.tensions(
            p,
            r,
            q,
            w,
            bool(gravity),
            str(method),
            _limit(tension_min, "tension_min"),
            _limit(tension_max, "tension_max"),
        )
        return tau, _STATUS_ARRAY[codes]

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
    ) -> Dict[str, Any]:
        """The wrench-feasible workspace on a ``resolution``³ grid of the frame's box.

        Returns a dict of arrays over the m grid points (x fastest, then y, then z):
        ``positions`` (m, 3), ``inside_frame``, ``feasible``, ``wrench_closure``, ``interference``
        (bool), ``margin`` (N, NaN where infeasible or not computed), ``min_cable_distance`` (m),
        and ``grid`` {``lo``, ``hi``, ``counts``}, ``orientations``, ``volume_m3``.
        ``tilt_deg`` asks for every roll and pitch offset in ±tilt (``tilt_samples`` per axis) to
        be feasible, as ``cdpr workspace --tilt``.
        """
        lo, hi, counts = self._r.workspace_grid(int(resolution))
        total = counts[0] * counts[1] * counts[2]
        part = self._workspace_range(
            resolution, 0, total, rpy_deg, tilt_deg, tilt_samples, wrench, gravity,
            feasibility_only, cable_diameter,
        )
        return _finish_workspace([part], lo, hi, counts)

    def _workspace_range(
        self, resolution, start, stop, rpy_deg, tilt_deg, tilt_samples, wrench, gravity,
        feasibility_only, cable_diameter,
    ) -> Dict[str, Any]:
        return self._r.workspace_range(
            int(resolution),
            int(start),
            int(stop),
            _vector(rpy_deg, 3, "rpy_deg"),
            0.0 if tilt_deg is None else float(tilt_deg),
            int(tilt_samples),
            _vector(wrench, 6, "wrench"),
            bool(gravity),
            bool(feasibility_only),
            float(cable_diameter),
        )


def _from_json(text: str) -> Robot:
    return Robot(_core.Robot.from_json(text))


_POINT_KEYS = (
    "positions",
    "inside_frame",
    "feasible",
    "margin",
    "wrench_closure",
    "min_cable_distance",
    "interference",
)


def _finish_workspace(parts, lo, hi, counts) -> Dict[str, Any]:
    """Concatenates range results in grid order and adds the grid and the summary."""
    out: Dict[str, Any] = {k: np.concatenate([p[k] for p in parts]) for k in _POINT_KEYS}
    out["grid"] = {"lo": np.array(lo), "hi": np.array(hi), "counts": tuple(counts)}
    out["orientations"] = parts[0]["orientations"]
    out["volume_m3"] = float(np.count_nonzero(out["feasible"])) * parts[0]["cell_volume"]
    return out
