"""cdpr: cable-driven parallel robots on numpy arrays.

The same solver core as the ``cdpr`` command line (Rust): inverse kinematics, ``J_inv``, tension
distribution (eight methods, ``exact-qp`` by default), the wrench-feasible workspace, trajectories
(``cdpr trajectory``) and forward dynamics on elastic cables (``cdpr simulate``). Batched
calls take arrays of poses and run in Rust on all cores with the GIL released.

Conventions (as everywhere in cdpr): SI units (m, N, N·m, kg, s); orientations as roll, pitch, yaw
in degrees, fixed-axis XYZ, ``R = Rz(yaw) Ry(pitch) Rx(roll)``, or quaternions ``w, x, y, z``;
cable ``i`` goes from the frame exit point ``u_i`` to the platform point ``s_i``,
``l_i = R s_i + o - u_i``; rows of ``J_inv`` are ``[l̂_iᵀ, (R s_i × l̂_i)ᵀ]``; statics
``J_invᵀ τ = w`` with ``w`` the external wrench on the platform.

The load, one rule with the command line and the viewer: no load given is the weight of platform
and payload; a ``wrench`` ``[fx, fy, fz, mx, my, mz]`` alone is exactly that wrench;
``gravity=True`` adds the weight to it, ``gravity=False`` removes the weight (no wrench: no load).
(Before 0.2, ``gravity`` defaulted to True and a wrench had the weight added.)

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

__all__ = ["Robot", "Room", "STATUS_NAMES", "__version__"]

#: The obstacles of a room and the clearance kept from them: ``Room.load(path)`` (an obstacles
#: file, TOML ``[[obstacle]]`` boxes), ``Room.from_toml(text)``, ``room.with_clearance(m)``,
#: ``room.obstacles()`` (dicts), ``len(room)``.
Room = _core.Room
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


# The argument types `Robot.solve` hands straight to `_core`, which reads numbers from them.
_SEQUENCES = (list, tuple)


def _poses(positions: Any, rpy_deg: Any, quaternions: Any):
    p = _rows(positions, 3, "positions")
    n = p.shape[0]
    if rpy_deg is not None and quaternions is not None:
        raise ValueError("give rpy_deg or quaternions, not both")
    r = None if rpy_deg is None else _rows(rpy_deg, 3, "rpy_deg", n)
    q = None if quaternions is None else _rows(quaternions, 4, "quaternions", n)
    return p, r, q


def _gains(x: Any, name: str) -> Optional[list]:
    if x is None:
        return None
    a = np.asarray(x, dtype=np.float64).reshape(-1)
    if a.shape not in ((1,), (6,)):
        raise ValueError(f"{name} needs 1 or 6 gains, got {np.shape(x)}")
    return [float(v) for v in a]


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
        gravity: Optional[bool] = None,
        method: str = "exact-qp",
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
        twist: Optional[Sequence[float]] = None,
    ) -> Dict[str, Any]:
        """Solves one pose; returns the ``cdpr solve --json`` document as a dict.

        Raises ``ValueError`` for bad input (NaN, a pose outside the frame, an unknown method);
        an infeasible tension distribution is ``result["status"]``, not an exception.
        """
        # Each argument None or a list or tuple of its length, tested inline (a helper function
        # called five times cost half a microsecond, a tenth of the whole boundary).
        if (
            type(position) in _SEQUENCES
            and len(position) == 3
            and (rpy_deg is None or (type(rpy_deg) in _SEQUENCES and len(rpy_deg) == 3))
            and (quaternion is None or (type(quaternion) in _SEQUENCES and len(quaternion) == 4))
            and (wrench is None or (type(wrench) in _SEQUENCES and len(wrench) == 6))
            and (twist is None or (type(twist) in _SEQUENCES and len(twist) == 6))
        ):
            # Lists or tuples of the right lengths go straight to Rust, which reads any numbers in
            # them; anything else it cannot read (a TypeError) takes the checks below, with their
            # messages.
            try:
                return self._r.solve(
                    position, rpy_deg, quaternion, wrench, gravity, method,
                    tension_min, tension_max, twist,
                )
            except TypeError:
                pass
        return self._r.solve(
            _vector(position, 3, "position"),
            _vector(rpy_deg, 3, "rpy_deg"),
            _vector(quaternion, 4, "quaternion"),
            _vector(wrench, 6, "wrench"),
            None if gravity is None else bool(gravity),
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
        gravity: Optional[bool] = None,
        method: str = "exact-qp",
        tension_min: Optional[float] = None,
        tension_max: Optional[float] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """Tensions (n, N) in N and a status per pose (n,) of str (see ``STATUS_NAMES``).

        ``wrenches`` (n, 6) or (6,) is the external wrench on the platform (world frame, about
        the platform origin); the load rule applies (wrenches alone are the whole load; ``gravity=True``
        adds the weight, the default without wrenches). Where a pose cannot be served at all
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
            None if gravity is None else bool(gravity),
            str(method),
            _limit(tension_min, "tension_min"),
            _limit(tension_max, "tension_max"),
        )
        return tau, _STATUS_ARRAY[codes]

    # -- motion -----------------------------------------------------------------------------
    def trajectory(
        self,
        vias: Any = None,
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
    ) -> Dict[str, Any]:
        """Times a path of via poses and samples it: the ``cdpr trajectory --json`` document.

        ``vias`` is (n, 3) positions in m or (n, 6) positions and roll, pitch, yaw in degrees
        (rows of both kinds may mix), n ≥ 2, visited in order, rest to rest (``pass_through=True``:
        through every interior via on a blended corner, as ``--pass-through``); or give ``task``,
        a task file (TOML, as ``cdpr trajectory --task``: its vias, with their ``stop`` and
        ``blend``, and settings; this robot replaces the file's).
        ``profile`` is ``quintic`` (``duration`` s per segment), ``trapezoid``, ``s-curve`` or
        ``time-optimal``; ``None`` keeps the task file's. The limits are those of the command
        line (m/s, m/s², m/s³, deg/s, deg/s², deg/s³; winch ``cable_speed_max``,
        ``cable_accel_max``); ``grid`` is the time-optimal intervals per segment; ``payload``
        (kg), ``method`` and the tension limits (N) override the robot's; ``dt`` is the sampling
        step (s, default 1 ms). ``verify_simulation=True`` simulates the plan on the robot's
        elastic cables (``stiffness`` EA in N, ``damping_ratio``) with the lengths controller and
        the winch limits and re-plans tighter until no cable goes slack and the platform stays
        within ``max_tracking_error`` (m, default 1 mm), the winch commands within the limits
        (and ``cable_jerk_max`` m/s³, ``tension_rate_max`` N/s when given): the result is the
        document's ``simulation_check`` (a plan that did not pass is returned with
        ``passed`` False, not raised).

        Returns a dict with the document's keys. ``samples`` is a dict of arrays, one row per
        sample: ``t`` (n,), ``position`` (n, 3), ``quaternion`` (n, 4), ``velocity``,
        ``angular_velocity``, ``acceleration``, ``angular_acceleration`` (n, 3), ``lengths``,
        ``cable_speeds``, ``cable_accelerations``, ``tensions`` (n, N), ``wrench`` (n, 6) and
        ``status`` (n,) str; it is empty (``{}``) when time-optimal finds no timing.
        ``peak_tensions`` and ``max_cable_speeds`` are arrays; ``segments`` a list of dicts. An
        infeasible path is reported (``feasible`` False, ``infeasible_reason``), not raised; bad
        input raises ``ValueError`` with the command line's message.
        """
        return self._motion(
            self._r.trajectory,
            vias=vias, profile=profile, task=task, duration=duration, max_speed=max_speed,
            max_accel=max_accel, max_jerk=max_jerk, max_angular_speed=max_angular_speed,
            max_angular_accel=max_angular_accel, max_angular_jerk=max_angular_jerk,
            cable_speed_max=cable_speed_max, cable_accel_max=cable_accel_max, grid=grid, pass_through=pass_through,
            payload=payload, method=method, tension_min=tension_min, tension_max=tension_max,
            dt=dt, verify_simulation=verify_simulation, stiffness=stiffness,
            damping_ratio=damping_ratio, max_tracking_error=max_tracking_error,
            cable_jerk_max=cable_jerk_max, tension_rate_max=tension_rate_max,
        )

    def simulate(
        self,
        vias: Any = None,
        profile: Optional[str] = "time-optimal",
        *,
        task: Optional[str] = None,
        hold: Optional[Sequence[float]] = None,
        rpy_deg: Optional[Sequence[float]] = None,
        controller: str = "lengths",
        kp: Any = None,
        kd: Any = None,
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
    ) -> Dict[str, Any]:
        """Forward dynamics on elastic cables: the ``cdpr simulate --json`` document.

        What to follow: a trajectory through ``vias`` (or the ``task`` file), planned exactly as
        :meth:`trajectory` plans it (``profile``, the limits, ``segment_duration`` for quintic),
        or ``hold``, a position (m) held at ``rpy_deg``. A plan that cannot be followed (no
        timing, or a sample outside the tension or winch limits) raises ``ValueError`` and is not
        simulated. ``controller`` is ``lengths`` (open-loop winch lengths), ``tensions`` or
        ``computed-torque`` (gains ``kp``, ``kd``: one value or six); ``stiffness`` is every
        cable's EA (N), ``damping_ratio`` ζ, ``dt`` the integration step (s, default 0.5 ms;
        refused above the stable step), ``integrator`` ``rk4`` or ``semi-implicit``,
        ``duration`` the simulated time (default: the plan's; 2 s for ``hold``), ``payload`` the
        load the plan assumes and ``actual_payload`` the one carried (kg), ``sample_dt`` the
        time between samples (default 10 ms). The task's winch limits apply to the winches
        unless ``winch_speed_max`` / ``winch_accel_max`` are given; ``verify_simulation=True``
        (with ``max_tracking_error``, ``cable_jerk_max``, ``tension_rate_max``) plans as
        :meth:`trajectory` does with it and simulates the accepted plan (one that did not pass
        raises ``ValueError``).

        Returns a dict with the document's keys: ``status`` (``completed`` or ``diverged``: a
        run that diverges is returned, not raised), the tracking errors (m, deg),
        ``peak_tensions`` (N,), ``slack_events`` (a list of dicts), and ``samples``, a dict of
        arrays: ``t`` (n,), ``position``, ``velocity``, ``angular_velocity``,
        ``planned_position`` (n, 3), ``quaternion``, ``planned_quaternion`` (n, 4), ``lengths``,
        ``unstretched_lengths``, ``tensions`` (from the stretch), ``planned_tensions`` (n, N).
        """
        if hold is not None:
            hold = _vector(hold, 3, "hold")
            profile = None
        return self._motion(
            self._r.simulate,
            vias=vias, profile=profile, task=task, hold=hold,
            rpy_deg=_vector(rpy_deg, 3, "rpy_deg"), controller=controller,
            kp=_gains(kp, "kp"), kd=_gains(kd, "kd"), stiffness=stiffness,
            damping_ratio=damping_ratio, dt=dt, integrator=integrator, control_dt=control_dt,
            duration=duration, payload=payload, actual_payload=actual_payload,
            winch_speed_max=winch_speed_max, winch_accel_max=winch_accel_max, method=method,
            tension_min=tension_min, tension_max=tension_max, sample_dt=sample_dt,
            segment_duration=segment_duration, max_speed=max_speed, max_accel=max_accel,
            max_jerk=max_jerk, max_angular_speed=max_angular_speed,
            max_angular_accel=max_angular_accel, max_angular_jerk=max_angular_jerk,
            cable_speed_max=cable_speed_max, cable_accel_max=cable_accel_max, grid=grid, pass_through=pass_through,
            verify_simulation=verify_simulation, max_tracking_error=max_tracking_error,
            cable_jerk_max=cable_jerk_max, tension_rate_max=tension_rate_max,
        )

    def _motion(self, call, vias=None, profile=None, task=None, **options) -> Dict[str, Any]:
        if vias is not None:
            # One row per via: x, y, z or x, y, z, roll, pitch, yaw (rows of both kinds may mix).
            try:
                rows = [np.asarray(r, dtype=np.float64).reshape(-1) for r in vias]
            except (TypeError, ValueError) as e:
                raise ValueError(f"vias must be rows of numbers: {e}") from None
            if any(r.shape not in ((3,), (6,)) for r in rows):
                raise ValueError(
                    "vias must have shape (n, 3) or (n, 6): x, y, z[, roll, pitch, yaw], got rows of "
                    + ", ".join(sorted({str(r.size) for r in rows}))
                )
            options["vias"] = [r.tolist() for r in rows]
        elif task is None and options.get("hold") is None:
            raise ValueError("give vias (n, 3) or (n, 6), or a task file")
        if task is not None:
            options["task"] = str(task)
        if (vias is not None or task is not None) and profile is not None:
            options["profile"] = str(profile)
        opts = {k: v for k, v in options.items() if v is not None}
        doc = call(opts)
        samples = doc.get("samples", {})
        for k, col in samples.items():
            if isinstance(col, list):
                samples[k] = np.array(col)
        return doc

    # -- obstacles -----------------------------------------------------------------------
    def collisions(
        self, positions: Any, rpy_deg: Any = None, quaternions: Any = None, *, room: "Room"
    ) -> Dict[str, Any]:
        """The collision check of poses (n, 3) in ``room`` (a :class:`Room`), as ``cdpr solve
        --obstacles`` does: ``free`` (n,) bool, ``min_clearance`` (n,) m (inf without
        obstacles), ``collisions`` a list per pose of dicts (``cable`` or ``body``,
        ``obstacle``, ``distance`` m, negative inside)."""
        return self._r.collisions(*_poses(positions, rpy_deg, quaternions), room)

    def is_valid(
        self,
        position: Sequence[float],
        rpy_deg: Optional[Sequence[float]] = None,
        *,
        room: "Room",
        method: str = "exact-qp",
    ) -> bool:
        """Whether a pose is valid for planning: inside the frame, free in ``room``, and the
        weight held within the tension limits. An OMPL validity checker in one line:
        ``lambda s: robot.is_valid([s[0], s[1], s[2]], room=room)``."""
        return self._r.is_valid(
            _vector(position, 3, "position"),
            _vector(rpy_deg, 3, "rpy_deg") or [0.0, 0.0, 0.0],
            room,
            str(method),
        )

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
        prefer: Optional[str] = None,
        **limits: Any,
    ) -> Dict[str, Any]:
        """A collision-free motion among obstacles: the ``cdpr plan --json`` document.

        ``start`` and ``goal`` are poses x, y, z[, roll, pitch, yaw] (m, degrees), or give
        ``task`` (a task file: its vias are the legs, its obstacles and limits apply);
        ``obstacles`` is a list of obstacles files added to the task's; the time-optimal
        limits of :meth:`trajectory` (``cable_speed_max``, ...) are keywords. The result has
        ``found``, ``reason``, ``path`` (waypoints), ``path_length``, ``min_clearance``,
        ``planning_time_s``, ``validity_checks`` and ``trajectory`` (the :meth:`trajectory`
        document of the timed motion, samples as arrays). ``verify_simulation=True`` (with
        ``max_tracking_error``, ``cable_jerk_max``, ``tension_rate_max``) verifies the motion by
        simulation on the elastic cables as :meth:`trajectory` does (its ``simulation_check``).
        ``prefer`` is ``"fastest"`` (default: of the candidate paths, the one whose motion is
        the shortest, verified when asked) or ``"shortest"`` (the shortest path).
        No path is ``found`` False, not an
        exception; a start or goal in collision raises ``ValueError`` naming what hits what.
        """
        options: Dict[str, Any] = dict(limits)
        if start is not None:
            options["from"] = [float(v) for v in np.asarray(start, dtype=np.float64).reshape(-1)]
        if goal is not None:
            options["to"] = [float(v) for v in np.asarray(goal, dtype=np.float64).reshape(-1)]
        if task is not None:
            options["task"] = str(task)
        if obstacles is not None:
            options["obstacles"] = [str(o) for o in obstacles]
        for k, v in [("clearance", clearance), ("payload", payload), ("tension_min", tension_min),
                     ("tension_max", tension_max), ("seed", seed), ("time_limit", time_limit),
                     ("dt", dt), ("prefer", prefer)]:
            if v is not None:
                options[k] = v
        return self._r.plan(options)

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
    ) -> Dict[str, Any]:
        """The wrench-feasible workspace on a ``resolution``³ grid of the frame's box.

        Returns a dict of arrays over the m grid points (x fastest, then y, then z):
        ``positions`` (m, 3), ``inside_frame``, ``feasible``, ``wrench_closure``, ``interference``
        (bool), ``margin`` (N, NaN where infeasible or not computed), ``min_cable_distance`` (m),
        and ``grid`` {``lo``, ``hi``, ``counts``}, ``orientations``, ``volume_m3``.
        ``tilt_deg`` asks for every roll and pitch offset in ±tilt (``tilt_samples`` per axis) to
        be feasible, as ``cdpr workspace --tilt``. ``obstacles`` (an obstacles file) adds
        ``collision`` (bool): the points where something collides, as ``cdpr workspace
        --obstacles`` marks them (always there; all False without obstacles).
        """
        lo, hi, counts = self._r.workspace_grid(int(resolution))
        total = counts[0] * counts[1] * counts[2]
        part = self._workspace_range(
            resolution, 0, total, rpy_deg, tilt_deg, tilt_samples, wrench, gravity,
            feasibility_only, cable_diameter, _read_obstacles(obstacles),
        )
        return _finish_workspace([part], lo, hi, counts)

    def _workspace_range(
        self, resolution, start, stop, rpy_deg, tilt_deg, tilt_samples, wrench, gravity,
        feasibility_only, cable_diameter, obstacles_text=None,
    ) -> Dict[str, Any]:
        return self._r.workspace_range(
            int(resolution),
            int(start),
            int(stop),
            _vector(rpy_deg, 3, "rpy_deg"),
            0.0 if tilt_deg is None else float(tilt_deg),
            int(tilt_samples),
            _vector(wrench, 6, "wrench"),
            None if gravity is None else bool(gravity),
            bool(feasibility_only),
            float(cable_diameter),
            obstacles_text,
        )


def _read_obstacles(path: Optional[str]) -> Optional[str]:
    """The text of an obstacles file (what a workspace task carries), or None."""
    if path is None:
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        raise ValueError(f"cannot read obstacles file '{path}': {e}") from None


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
    "collision",
)


def _finish_workspace(parts, lo, hi, counts) -> Dict[str, Any]:
    """Concatenates range results in grid order and adds the grid and the summary."""
    out: Dict[str, Any] = {k: np.concatenate([p[k] for p in parts]) for k in _POINT_KEYS}
    out["grid"] = {"lo": np.array(lo), "hi": np.array(hi), "counts": tuple(counts)}
    out["orientations"] = parts[0]["orientations"]
    out["volume_m3"] = float(np.count_nonzero(out["feasible"])) * parts[0]["cell_volume"]
    return out
