"""Closed-loop DP simulation (Rust core: ``marine_core::sim``).

:func:`simulate` runs the whole multi-rate loop in Rust: RK4 plant at ``dt``, thrusters with
first-order dynamics and faults, the built-in environment (constant current, eq 4.3 bias,
eq 4.4 wave-frequency motion added to the output), GNSS/compass (and optional velocity)
sensors at their own rates, and a controller sampled every ``control_dt``. The controller is
either the built-in :class:`PidController` or any Python callable ``f(meas) -> (thrust, alpha)``
(called once per control sample from the Rust loop; much slower than a Rust controller).

``meas`` given to a Python controller is a dict with ``k``, ``t``, ``eta_m`` (measured
[N, E, psi] incl. WF motion and noise), ``eta_new`` (which entries are fresh), ``nu_m``,
``nu_new``, ``eta``/``nu`` (true LF state), ``eta_ref``, ``thrust`` (delivered, N) and
``alpha`` (rad).

The result is a :class:`SimResult`: named channels as numpy views of one ``(rows, channels)``
array, convertible to pandas and writable to Parquet (pyarrow) or CSV. Same inputs and seed
give bit-identical output.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from marine import _core
from marine._core import BasicEnvironment, PidController, SensorSpec, Thrusters, Vessel3
from marine.results import Result

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "BasicEnvironment",
    "PidController",
    "SensorSpec",
    "SimResult",
    "simulate",
]

_F = npt.NDArray[np.float64]
ControllerLike = PidController | Callable[[dict[str, Any]], tuple[Any, Any]]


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
    >>> from marine.sim import PidController, simulate
    >>> from marine.vessels import Thrusters, Vessel3
    >>> v = Vessel3.builtin("supply")
    >>> r = simulate(v, Thrusters.supply_table_4_1(0.0, 0.0), PidController.from_bandwidth(v, 0.08),
    ...              dt=0.1, control_dt=0.1, duration=2.0)
    >>> float(r["t"][-1]), r.to_pandas().shape[0]
    (2.0, 21)
    """

    names: tuple[str, ...]
    data: _F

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
        """``columns`` (default: ``north``, ``east`` and ``psi`` where logged) against ``t``; returns the axes."""
        from marine.results import plot_frame

        cols: list[str] = columns if columns is not None else [c for c in ("north", "east", "psi") if c in self.names]
        return plot_frame(self.to_pandas(), x="t", columns=cols, ax=ax)

    def to_parquet(self, path: str | Path, decimate: int = 1) -> Path:
        """Writes the channels (every ``decimate``-th row) to a Parquet file with pyarrow."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        d = self.data[:: max(1, int(decimate))]
        table = pa.table({n: np.ascontiguousarray(d[:, j]) for j, n in enumerate(self.names)})
        p = Path(path)
        pq.write_table(table, p)
        return p

    def to_csv(self, path: str | Path, decimate: int = 1) -> Path:
        """Writes the channels (every ``decimate``-th row) to a CSV file with a header line."""
        p = Path(path)
        d = self.data[:: max(1, int(decimate))]
        np.savetxt(p, d, delimiter=",", header=",".join(self.names), comments="", fmt="%.10g")
        return p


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
) -> SimResult:
    """Runs a closed-loop DP simulation.

    Parameters
    ----------
    vessel : 3-DOF model
    thrusters : thruster bank (copied; faults added to it apply)
    controller : :class:`PidController` or callable ``f(meas: dict) -> (thrust (n,), alpha (n,))``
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

    Returns
    -------
    SimResult
    """
    env = environment if environment is not None else BasicEnvironment()
    # default sensors never sample faster than the plant step
    if gnss is None:
        gnss = SensorSpec("gnss", min(1.0, 1.0 / dt), [0.5, 0.5])
    if compass is None:
        compass = SensorSpec("compass", min(10.0, 1.0 / dt), [float(np.deg2rad(0.1))])
    sp = np.zeros((1, 4)) if setpoints is None else np.atleast_2d(np.asarray(setpoints, dtype=np.float64))
    names, data = _core.simulate(
        vessel,
        thrusters,
        controller,
        env,
        np.ascontiguousarray(sp),
        dt=dt,
        control_dt=control_dt,
        duration=duration,
        decimate=decimate,
        seed=seed,
        eta0=None if eta0 is None else np.ascontiguousarray(eta0, dtype=np.float64),
        nu0=None if nu0 is None else np.ascontiguousarray(nu0, dtype=np.float64),
        gnss=gnss,
        compass=compass,
        velocity=velocity,
    )
    return SimResult(tuple(names), data)
