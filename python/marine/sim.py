"""Closed-loop DP simulation (Rust core: ``marine_core::sim``).

:func:`simulate` runs the whole multi-rate loop in Rust: RK4 plant at ``dt``, thrusters with
first-order dynamics and faults, the built-in environment (constant current, eq 4.3 bias,
eq 4.4 wave-frequency motion added to the output), GNSS/compass (and optional velocity)
sensors at their own rates, and a controller sampled every ``control_dt``. The controller is
either the built-in PID (:class:`marine.dp.Pid`, also ``marine.sim.Pid``) or any Python callable
``f(meas) -> (thrust, alpha)`` (called once per control sample from the Rust loop; much slower
than a Rust controller).

``meas`` given to a Python controller is a dict with ``k``, ``t``, ``eta_m`` (measured
[N, E, psi] incl. WF motion and noise), ``eta_new`` (which entries are fresh), ``nu_m``,
``nu_new``, ``eta``/``nu`` (true LF state), ``eta_ref``, ``thrust`` (delivered, N) and
``alpha`` (rad). The dict and its numpy arrays are made once per run and refreshed in place
before every call (no allocation per step): **they are only valid during the call**; copy
(``meas["eta"].copy()``) whatever you keep.

The result is a :class:`SimResult`: named channels as numpy views of one ``(rows, channels)``
array (stored column by column, so each channel is contiguous), convertible to pandas and
writable to Parquet (pyarrow) or CSV. ``channels=`` records only the named channels. Same
inputs and seed give bit-identical output.

An external load ``tau_ext`` (body frame, N, N, N m) can be added to the environment's load:
one row per plant step, or rows at their own times ``tau_ext_t``; it is interpolated linearly
in time at every RK4 stage and appears in the ``tau_env_*`` channels.

Beyond one run: :func:`simulate_batch` runs many seeds and/or vessels with the built-in PID in
one Rust call (threads, GIL released) and returns numpy arrays of metrics;
:class:`VesselBatch` steps N vessels held in an ``(N, 6)`` array by one RK4 step per call, and
``Vessel3.rk4_step(x, tau, h)`` is the single-vessel step.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from marine import _core, checks
from marine._core.control import Pid
from marine._core.dpsystem import DpLoop
from marine._core.sim import BasicEnvironment, SensorSpec
from marine._core.vessel import Thrusters, Vessel3, VesselBatch
from marine.errors import ConfigError, file_errors
from marine.results import Result

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.animation import FuncAnimation

__all__ = [
    "BasicEnvironment",
    "BatchResult",
    "Pid",
    "SensorSpec",
    "SimResult",
    "VesselBatch",
    "simulate",
    "simulate_batch",
]

_F = npt.NDArray[np.float64]
ControllerLike = Pid | DpLoop | Callable[[dict[str, Any]], tuple[Any, Any]]


def __getattr__(name: str) -> Any:
    # `PidController` was the name of the simulation's PID before the one `marine.dp.Pid`
    if name == "PidController":
        import warnings

        warnings.warn(
            "marine.sim.PidController is marine.dp.Pid (one PID class): use Pid(kp, ki, kd, ...)",
            DeprecationWarning,
            stacklevel=2,
        )
        return Pid
    raise AttributeError(f"module 'marine.sim' has no attribute {name!r}")


@dataclass(frozen=True, repr=False)
class SimResult(Result, Mapping[str, _F]):
    """Named channels of a run (SI units, rad); ``result["north"]`` is a view, not a copy.

    Attributes
    ----------
    names : tuple of str
        Channel names, in column order (``t`` in s, ``north``/``east`` in m, ``psi`` in rad, ...).
    data : numpy.ndarray
        Array of shape (rows, len(names)), SI units.

    Examples
    --------
    >>> from marine.sim import Pid, simulate
    >>> from marine.vessels import Thrusters, Vessel3
    >>> v = Vessel3.builtin("supply")
    >>> r = simulate(v, Thrusters.supply_table_4_1(0.0, 0.0), Pid.from_bandwidth(v, 0.08),
    ...              dt=0.1, control_dt=0.1, duration=2.0)
    >>> float(r["t"][-1]), r.to_pandas().shape[0]
    (2.0, 21)
    """

    names: tuple[str, ...]
    data: _F

    def __post_init__(self) -> None:
        # `simulate` makes its results without __init__ (their shape is the engine's); this checks
        # the ones a user builds
        if not (isinstance(self.names, tuple) and all(isinstance(n, str) for n in self.names)):
            raise ConfigError(f"names: expected a tuple of channel names (str), got {self.names!r:.80}")
        if len(set(self.names)) != len(self.names):
            dup = next(n for n in self.names if self.names.count(n) > 1)
            raise ConfigError(f"names: expected distinct channel names, got {dup!r} twice")
        if not isinstance(self.data, np.ndarray) or self.data.ndim != 2 or self.data.shape[1] != len(self.names):
            got = f"shape {self.data.shape}" if isinstance(self.data, np.ndarray) else type(self.data).__name__
            raise ConfigError(
                f"data: expected a numpy array of shape (rows, {len(self.names)}) (one column per name), got {got}"
            )

    def __getitem__(self, key: str) -> _F:
        try:
            j = self.names.index(key)
        except ValueError:
            raise KeyError(f"no channel {key!r}; channels: {list(self.names)}") from None
        col: _F = self.data[:, j]
        return col

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)

    @property
    def t(self) -> _F:
        """Time, s."""
        return self["t"]

    def to_pandas(self) -> pd.DataFrame:
        """A DataFrame with one column per channel (copies the data)."""
        import pandas as pd

        return pd.DataFrame(self.data, columns=list(self.names))

    def summary(self) -> dict[str, Any]:
        """Rows, channels and the time span (s)."""
        t = self.data[:, self.names.index("t")] if "t" in self.names and len(self.data) else np.zeros(1)
        return {"rows": self.data.shape[0], "channels": len(self.names), "t_end": float(t[-1])}

    def plot(self, ax: Any = None, columns: list[str] | None = None, **kwargs: Any) -> Any:
        """``columns`` (default: ``north``, ``east`` and ``psi`` where logged) against ``t``; returns
        the axes. An unknown column is a ConfigError naming it."""
        from marine.results import plot_frame

        cols: list[str] = columns if columns is not None else [c for c in ("north", "east", "psi") if c in self.names]
        return plot_frame(self.to_pandas(), x="t", columns=cols, ax=ax)

    def _rows(self, decimate: int) -> _F:
        step = checks.integer("decimate", decimate, 1, 2**63 - 1)
        return self.data[::step]

    def to_parquet(self, path: str | Path, decimate: int = 1) -> Path:
        """Writes the channels (every ``decimate``-th row, ``decimate >= 1``) to a Parquet file
        with pyarrow; a path that cannot be written is a :class:`marine.FileError`."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        d = self._rows(decimate)
        table = pa.table({n: np.ascontiguousarray(d[:, j]) for j, n in enumerate(self.names)})
        p = Path(path)
        with file_errors(p):
            pq.write_table(table, p)
        return p

    def to_csv(self, path: str | Path, decimate: int = 1) -> Path:
        """Writes the channels (every ``decimate``-th row, ``decimate >= 1``) to a CSV file with a
        header line; a path that cannot be written is a :class:`marine.FileError`."""
        p = Path(path)
        d = self._rows(decimate)
        with file_errors(p):
            np.savetxt(p, d, delimiter=",", header=",".join(self.names), comments="", fmt="%.10g", encoding="utf-8")
        return p

    def animate(self, thrusters: Thrusters | None = None, *, length: float, **kwargs: Any) -> FuncAnimation:
        """The run as an animation in the north-east plane (:func:`marine.animation.animate`).

        Parameters
        ----------
        thrusters : marine.vessels.Thrusters, optional
            The bank of the run: its thrust arrows are drawn.
        length : float
            Hull length, m (``Vessel3.length``).
        **kwargs
            The other keywords of :func:`marine.animation.animate` (``beam``, ``frames``, ``fps``,
            ``trail``, ``arrow_scale``, ``path`` ending in ``.gif``, ``dpi``, ``title``).

        Returns
        -------
        matplotlib.animation.FuncAnimation
        """
        from marine.animation import animate

        return animate(self, thrusters, length=length, **kwargs)


def _arr(name: str, x: npt.ArrayLike) -> _F:
    try:
        return np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected an array of numbers, got {type(x).__name__}") from None


def simulate(
    vessel: Vessel3,
    thrusters: Thrusters,
    controller: ControllerLike,
    environment: BasicEnvironment | None = None,
    setpoints: npt.ArrayLike | None = None,
    *,
    dt: float,
    control_dt: float,
    duration: float,
    decimate: int = 1,
    seed: int = 0,
    eta0: npt.ArrayLike | None = None,
    nu0: npt.ArrayLike | None = None,
    gnss: SensorSpec | None = None,
    compass: SensorSpec | None = None,
    velocity: SensorSpec | None = None,
    channels: Sequence[str] | None = None,
    tau_ext: npt.ArrayLike | None = None,
    tau_ext_t: npt.ArrayLike | None = None,
) -> SimResult:
    """Runs a closed-loop DP simulation.

    Parameters
    ----------
    vessel : 3-DOF model
    thrusters : thruster bank (copied; faults added to it apply)
    controller : :class:`marine.dp.Pid`, :class:`marine.dp.DpLoop` (its DP system, built anew for
        this vessel and bank; its ``control_dt`` and thruster count must match) or callable
        ``f(meas: dict) -> (thrust (n,), alpha (n,))``; ``meas`` and its arrays are reused between
        calls (valid only during the call)
    environment : built-in environment (default: calm, no current)
    setpoints : rows ``[t_start s, north m, east m, psi rad]``, first ``t_start <= 0``
        (default: hold the origin)
    dt : plant step, s
    control_dt : controller sample time, s (integer multiple of ``dt``)
    duration : simulated time, s
    decimate : keep every n-th plant step
    seed : root seed of every random draw
    eta0, nu0 : initial [N, E, psi] (m, rad) and [u, v, r] (m/s, rad/s)
    gnss, compass, velocity : sensor specs (defaults: GNSS 1 Hz 0.5 m, compass 10 Hz 0.1 deg, each
        at most 1/dt; no velocity sensor)
    channels : names of the channels to record, in this order (default: all)
    tau_ext : external body-frame load (rows, 3) [X N, Y N, N N m] added to the environment's
        load: ``duration/dt + 1`` rows on the plant grid ``t = k dt``, or any number of rows at
        the times ``tau_ext_t``; linear interpolation in time
    tau_ext_t : (rows,) strictly increasing sample times of ``tau_ext``, s, covering
        ``[0, duration]``

    Returns
    -------
    SimResult

    Examples
    --------
    >>> from marine.vessels import supply, thrusters_for
    >>> v = supply()
    >>> ctrl = Pid.from_bandwidth(v, [0.05, 0.05, 0.06], 0.9)
    >>> tau = np.tile([2e4, 0.0, 0.0], (1001, 1))  # 20 kN surge push, every step of 100 s at 0.1 s
    >>> r = simulate(v, thrusters_for("supply"), ctrl, dt=0.1, control_dt=0.1, duration=100.0, tau_ext=tau)
    >>> float(r["tau_env_x"][-1])
    20000.0
    """
    sp = None if setpoints is None else np.atleast_2d(_arr("setpoints", setpoints))
    if (
        eta0 is None
        and nu0 is None
        and gnss is None
        and compass is None
        and velocity is None
        and channels is None
        and tau_ext is None
        and tau_ext_t is None
    ):
        # the common call: the arguments left at None are not passed, the others by position
        # (each passed keyword costs the binding a name match)
        names, data = _core_simulate(
            vessel, thrusters, controller, environment, sp, dt, control_dt, duration, decimate, seed
        )
    else:
        names, data = _core_simulate(
            vessel,
            thrusters,
            controller,
            environment,
            sp,
            dt,
            control_dt,
            duration,
            decimate,
            seed,
            eta0=None if eta0 is None else _arr("eta0", eta0),
            nu0=None if nu0 is None else _arr("nu0", nu0),
            gnss=gnss,
            compass=compass,
            velocity=velocity,
            channels=None if channels is None else list(channels),
            tau_ext=None if tau_ext is None else _arr("tau_ext", tau_ext),
            tau_ext_t=None if tau_ext_t is None else _arr("tau_ext_t", tau_ext_t),
        )
    # (rows, channels) in Fortran order from Rust: each channel contiguous. The frozen
    # dataclass's two fields go straight into the instance dict: the state its __init__ makes,
    # without its Python frame and two object.__setattr__ calls (`names` is already a tuple)
    r = _new_object(SimResult)
    d = r.__dict__
    d["names"] = names
    d["data"] = data
    return r


# the binding's entry point and object.__new__, looked up once (`simulate` calls them every run)
_core_simulate = _core.sim.simulate
_new_object = object.__new__


@dataclass(frozen=True)
class BatchResult:
    """Metrics of a batch of DP runs: ``metrics[name]`` is an ``(n_runs,)`` array (SI, rad).

    Attributes
    ----------
    names : metric names (``marine._core.sim.DP_METRIC_NAMES``): ISE (m^2, rad^2), RMS errors (m, rad),
        max excursion (m), max heading error (rad), RMS delivered thrust (N), peak thrust / rating
    values : array (n_runs, len(names)), run order
    seeds : (n_runs,) root seed of each run
    trajectories : per run, a :class:`SimResult` if ``record`` asked for it, else None
    """

    names: tuple[str, ...]
    values: _F
    seeds: npt.NDArray[np.uint64]
    trajectories: tuple[SimResult | None, ...]

    def __getitem__(self, key: str) -> _F:
        try:
            j = self.names.index(key)
        except ValueError:
            raise KeyError(f"no metric {key!r}; metrics: {list(self.names)}") from None
        col: _F = self.values[:, j]
        return col

    def to_pandas(self) -> pd.DataFrame:
        """One row per run (``seed`` plus the metrics)."""
        import pandas as pd

        df = pd.DataFrame(self.values, columns=list(self.names))
        df.insert(0, "seed", self.seeds)
        return df


def _per_run(name: str, x: Any, n: int) -> list[Any]:
    if isinstance(x, list | tuple):
        if len(x) != n:
            raise ConfigError(f"{name}: expected one value or {n} (one per run), got {len(x)}")
        return list(x)
    return [x] * n


def _rows(name: str, x: npt.ArrayLike | None, n: int, width: int) -> list[_F | None]:
    if x is None:
        return [None] * n
    a = _arr(name, x)
    if a.ndim == 1 and a.shape == (width,):
        return [a] * n
    if a.shape != (n, width):
        raise ConfigError(f"{name}: expected shape ({width},) or ({n}, {width}), got {a.shape}")
    return [np.ascontiguousarray(a[i]) for i in range(n)]


def simulate_batch(
    vessel: Vessel3 | Sequence[Vessel3],
    thrusters: Thrusters | Sequence[Thrusters],
    controller: Pid | Sequence[Pid],
    environment: BasicEnvironment | Sequence[BasicEnvironment] | None = None,
    setpoints: npt.ArrayLike | None = None,
    *,
    seeds: npt.ArrayLike,
    dt: float,
    control_dt: float,
    duration: float,
    decimate: int = 1,
    eta0: npt.ArrayLike | None = None,
    nu0: npt.ArrayLike | None = None,
    gnss: SensorSpec | None = None,
    compass: SensorSpec | None = None,
    velocity: SensorSpec | None = None,
    t0: float | None = None,
    record: npt.ArrayLike | bool = False,
    threads: int = 1,
) -> BatchResult:
    """Runs many closed-loop DP runs with the built-in PID in one Rust call; numpy in, numpy out.

    One run per entry of ``seeds``. ``vessel``, ``thrusters``, ``controller`` and ``environment``
    are one object for every run or a list with one per run; ``eta0``/``nu0`` are ``(3,)`` or
    ``(n_runs, 3)``. The runs execute on ``threads`` threads with the GIL released; each is a pure
    function of its inputs, so the result is bit-identical for any thread count and equals
    :func:`simulate` run by run.

    The parameters not listed below are those of :func:`simulate`.

    Parameters
    ----------
    seeds : array_like of int
        ``(n_runs,)`` non-negative integer root seeds.
    t0 : float, optional
        Start of the metric window, s (default ``min(duration / 2, 200)``).
    record : bool or array_like of bool
        Keep the trajectory of every run (True) or of the runs where the ``(n_runs,)`` bool
        array is True.
    threads : int
        Worker threads (>= 1).

    Returns
    -------
    BatchResult

    Examples
    --------
    >>> from marine.vessels import supply, thrusters_for
    >>> v = supply()
    >>> pid = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    >>> env = BasicEnvironment(bias_noise=[500.0, 500.0, 5e3])
    >>> b = simulate_batch(v, thrusters_for("supply"), pid, env, seeds=np.arange(4), dt=0.1, control_dt=0.5,
    ...                    duration=300.0, eta0=[2.0, -1.0, 0.05])
    >>> b["rms_north"].shape
    (4,)
    """
    s = np.asarray(seeds)
    if s.ndim != 1 or s.size == 0 or not np.issubdtype(s.dtype, np.integer) or (s < 0).any():
        raise ConfigError(f"seeds: expected a non-empty 1-D array of integers >= 0, got {s.dtype} shape {s.shape}")
    n = int(s.size)
    vs, ths, cs = (
        _per_run("vessel", vessel, n),
        _per_run("thrusters", thrusters, n),
        _per_run("controller", controller, n),
    )
    envs = _per_run("environment", environment, n)
    e0, n0 = _rows("eta0", eta0, n, 3), _rows("nu0", nu0, n, 3)
    rec = np.broadcast_to(np.asarray(record, dtype=bool), (n,)) if np.ndim(record) == 0 else np.asarray(record)
    if rec.shape != (n,) or rec.dtype != bool:
        raise ConfigError(f"record: expected a bool or a bool array of shape ({n},), got shape {rec.shape}")
    sp = np.zeros((1, 4)) if setpoints is None else np.atleast_2d(_arr("setpoints", setpoints))
    window = min(duration / 2.0, 200.0) if t0 is None else t0
    jobs = [
        _core.sim.DpJob(
            vs[i],
            ths[i],
            cs[i],
            envs[i] if envs[i] is not None else BasicEnvironment(),
            sp,
            dt=dt,
            control_dt=control_dt,
            duration=duration,
            decimate=decimate,
            seed=int(s[i]),
            eta0=e0[i],
            nu0=n0[i],
            gnss=gnss,
            compass=compass,
            velocity=velocity,
            t0=window,
            record=bool(rec[i]),
        )
        for i in range(n)
    ]
    outs = _core.sim.simulate_dp_batch(jobs, threads)
    names = tuple(_core.sim.DP_METRIC_NAMES)
    values = np.array([[getattr(o.metrics, k) for k in names] for o in outs], dtype=np.float64).reshape(n, len(names))
    trajs = tuple(None if o.names is None else SimResult(tuple(o.names), np.asarray(o.data)) for o in outs)
    return BatchResult(names, values, s.astype(np.uint64), trajs)
