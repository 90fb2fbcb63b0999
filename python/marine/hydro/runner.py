"""Scenario kind ``hydro`` for ``marine run``: the imported vessel in 6 DOF (Cummins' equation with
fluid memory) in a seeded irregular sea, with wind, current and an optional linear mooring.

A ``kind = "hydro"`` scenario has ``[run]`` (duration, dt = RK4 step, seed, decimate), ``[vessel]``
(``hydro`` = a Capytaine ``.nc`` file or WAMIT stem relative to the scenario file, mass properties,
damping, mooring; :class:`HydroVesselSection`), ``[fluid_memory]`` (the kernel fit), ``[wave]`` (the
sea state, :class:`marine.config.WaveSection`), ``[wave_loads]`` (drift model and wave-frequency
response path), ``[wind]`` (mean wind, Blendermann coefficients on ``[vessel] wind_areas``) and
``[current]``. Outputs in ``out``:

* ``timeseries.parquet`` / ``timeseries.csv``: ``t`` s, ``x y z`` m (NED), ``phi theta psi`` rad,
  ``u v w`` m/s, ``p q r`` rad/s, and the second-order wave force ``drift_x drift_y`` N and
  ``drift_n`` N m (body frame, at the mean position and heading);
* ``timeseries.png`` and ``summary.md``.

The wave-frequency response (``[wave_loads] response``): ``"force"`` integrates the first-order
wave loads of the force RAOs in Cummins' equation; ``"motion_rao"`` integrates the low-frequency
model (drift, wind, current, mooring) and adds the first-order motions of the motion RAOs
(superposition; the velocities are the low-frequency ones): solved from the data with ``[vessel]
damping`` and ``mooring`` (``[wave_loads] motion_rao_source = "solved"``, the default), or read from
the WAMIT ``.4`` file next to the ``[vessel] hydro`` stem (``"file"``, :func:`motion_rao_table`; the
file's RAOs are used as printed: ``[vessel] damping`` and ``mooring`` do not enter them). Decisions and
numbers: docs/decisions/hydro.md ("Kind hydro").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from marine import _core, waves
from marine.config import (
    MAX_POSITION,
    ConfigModel,
    CurrentSection,
    HydroCog,
    HydroMass,
    HydroRadii,
    RunSection,
    SymmetryTol,
    WaveSection,
    WindSection,
    check_wind_areas,
    validate,
)
from marine.errors import ConfigError, NumericalError
from marine.hydro.core import F64
from marine.metrics import declare, pick
from marine.results import RunOutput, RunResult

__all__ = [
    "METRICS",
    "FluidMemorySection",
    "HydroScenario",
    "HydroVesselSection",
    "WaveLoadsSection",
    "build",
    "check",
    "frequency_domain_drift",
    "motion_rao_table",
    "run",
    "run_batch",
    "validate_scenario",
]

#: What ``marine run`` and ``marine sweep`` report of a 6-DOF run.
METRICS = declare(
    ("mean_x", "m", "time mean of the north position"),
    ("mean_y", "m", "time mean of the east position"),
    ("std_x", "m", "standard deviation of the north position"),
    ("std_y", "m", "standard deviation of the east position"),
    ("std_heave", "m", "standard deviation of the heave z"),
    ("std_roll_deg", "deg", "standard deviation of the roll angle"),
    ("std_pitch_deg", "deg", "standard deviation of the pitch angle"),
    ("max_yaw_deg", "deg", "largest |psi|"),
    ("drift_x_mean", "N", "time mean of the second-order surge force of the run"),
    ("drift_y_mean", "N", "time mean of the second-order sway force of the run"),
    ("drift_x_components", "N", "mean surge drift of the components, sum a_k^2 D_x(w_k, theta_k)"),
    ("drift_y_components", "N", "mean sway drift of the components, sum a_k^2 D_y(w_k, theta_k)"),
    ("drift_x_spectral", "N", "frequency-domain mean surge drift 2 int S D_x dw (long-crested sea)", True),
    ("drift_y_spectral", "N", "frequency-domain mean sway drift 2 int S D_y dw (long-crested sea)", True),
)

#: Frequency points of the spectral drift integral over the overlap of the sea's and the data's bands.
N_DRIFT_INTEGRAL = 20001

_Nonneg = Annotated[float, Field(ge=0, le=1e15)]


class HydroVesselSection(ConfigModel):
    """``[vessel]`` of kind ``hydro``: the imported database and what it does not hold."""

    hydro: str = Field(
        min_length=1, max_length=4096, description="Capytaine .nc file or WAMIT stem, relative to the scenario file"
    )
    mass: HydroMass = None
    cog: HydroCog = None
    radii_of_gyration: HydroRadii = None
    symmetry_tol: SymmetryTol = 5e-2
    kinematics: Literal["euler", "quaternion"] = Field("euler", description="attitude representation")
    coriolis: bool = Field(True, description="include C_RB(nu) nu + C_A(nu_r) nu_r")
    damping: list[_Nonneg] = Field(
        default_factory=lambda: [0.0] * 6,
        min_length=6,
        max_length=6,
        description="linear viscous damping per DOF (diagonal), N s/m and N m s/rad",
    )
    quadratic_damping: list[_Nonneg] = Field(
        default_factory=lambda: [0.0] * 6,
        min_length=6,
        max_length=6,
        description="quadratic damping per DOF (diagonal) of |nu_r| nu_r, N s^2/m^2 and N m s^2/rad^2",
    )
    mooring: list[_Nonneg] = Field(
        default_factory=lambda: [0.0] * 3,
        min_length=3,
        max_length=3,
        description="linear springs towards north = east = 0 and psi = 0: [N/m surge, N/m sway, N m/rad yaw]",
    )
    eta0: list[Annotated[float, Field(ge=-MAX_POSITION, le=MAX_POSITION)]] = Field(
        default_factory=lambda: [0.0] * 6,
        min_length=6,
        max_length=6,
        description="initial [north m, east m, down m, roll deg, pitch deg, yaw deg]",
    )
    wind_ship_type: str = Field("offshore_supply_vessel", description="Blendermann (1994) ship type")
    wind_areas: list[float] | None = Field(
        None, min_length=5, max_length=5, description="[A_F m^2, A_L m^2, L_oa m, s_H m, s_L m] (with wind)"
    )

    @model_validator(mode="after")
    def _areas(self) -> HydroVesselSection:
        check_wind_areas(self.wind_areas)
        if any(abs(a) >= 80.0 for a in self.eta0[3:5]):
            raise ValueError(f"eta0 roll and pitch within +-80 deg (got {self.eta0[3:5]})")
        return self


class FluidMemorySection(ConfigModel):
    """``[fluid_memory]``: the fit of the radiation kernel (docs/decisions/hydro.md, "Fluid memory")."""

    tol: float = Field(0.05, gt=0, le=1, description="accepted error of the fit, of max |K| per pair")
    max_order: int = Field(10, ge=2, le=20, description="highest order per DOF pair")
    coupling_threshold: float = Field(
        1e-3, ge=0, le=1, description="couplings below this fraction of sqrt(max|K_ii| max|K_jj|) are dropped"
    )


class WaveLoadsSection(ConfigModel):
    """``[wave_loads]``: the second-order model and the wave-frequency response path."""

    drift: Literal["newman", "mean", "none"] = Field(
        "newman", description="Newman's slowly-varying drift, the constant mean drift, or none"
    )
    response: Literal["force", "motion_rao"] = Field(
        "force", description="first-order loads in Cummins' equation, or motion-RAO superposition"
    )
    outside: Literal["error", "zero"] = Field(
        "error", description="wave components outside the database's frequencies: an error, or left out"
    )
    motion_rao_source: Literal["solved", "file"] = Field(
        "solved",
        description="motion RAOs of response = 'motion_rao': solved from the data, or the WAMIT .4 file of the stem",
    )


class HydroScenario(ConfigModel):
    """A ``kind = "hydro"`` scenario file."""

    kind: Literal["hydro"]
    title: str = "imported vessel in a seaway"
    run: RunSection
    vessel: HydroVesselSection
    fluid_memory: FluidMemorySection = FluidMemorySection()
    wave: WaveSection = WaveSection(spectrum="none")
    wave_loads: WaveLoadsSection = WaveLoadsSection()
    wind: WindSection = WindSection()
    current: CurrentSection = CurrentSection()

    @model_validator(mode="after")
    def _checks(self) -> HydroScenario:
        if self.wind.speed > 0:
            if self.vessel.wind_areas is None:
                raise ValueError("vessel.wind_areas for wind.speed > 0 (the database has no above-water geometry)")
            if self.wind.coefficients != "blendermann":
                raise ValueError(f"wind.coefficients = 'blendermann' for kind 'hydro' (got {self.wind.coefficients!r})")
            if self.wind.gust_spectrum != "none":
                raise ValueError(f"wind.gust_spectrum = 'none' for kind 'hydro' (got {self.wind.gust_spectrum!r})")
        if self.wave_loads.motion_rao_source == "file" and self.wave_loads.response != "motion_rao":
            raise ValueError(
                "wave_loads.motion_rao_source = 'file' is used by response = 'motion_rao' "
                f"(got response = {self.wave_loads.response!r})"
            )
        n_dir = 1 if self.wave.spreading is None else self.wave.spreading.n_directions
        n_comp = 0 if self.wave.spectrum == "none" else self.wave.n_components * n_dir
        if n_comp > 10_000:
            raise ValueError(f"wave.n_components * n_directions <= 10000 for kind 'hydro' (got {n_comp})")
        work = self.run.duration / self.run.dt * max(n_comp, 1)
        if work > 1e10:
            raise ValueError(f"run.duration / run.dt * wave components <= 1e10 (got {work:.3g})")
        return self


def validate_scenario(data: dict[str, Any]) -> HydroScenario:
    """Validates a ``hydro`` scenario dict; errors name the key path."""
    return validate(HydroScenario, data)


def _wind_model(v: HydroVesselSection) -> _core.wind.WindLoadModel:
    assert v.wind_areas is not None
    params = _core.wind.blendermann_params(v.wind_ship_type)
    a_f, a_l, l_oa, s_h, s_l = v.wind_areas
    return _core.wind.WindLoadModel.blendermann(params, a_f, a_l, l_oa, s_h, s_l)


#: Extensions of a WAMIT stem's files (``[vessel] hydro`` may name the stem or one of them).
_WAMIT_FILES = (".1", ".3", ".hst", ".4")


def motion_rao_table(hydro: Path) -> tuple[_core.waves.RaoTable, Path]:
    """The motion RAOs of the WAMIT ``.4`` file of the stem ``hydro`` as a :class:`marine._core.waves.RaoTable`
    for :func:`marine._core.waves.first_order_series`, and the file's path.

    Parameters
    ----------
    hydro : Path
        The resolved ``[vessel] hydro``: a WAMIT stem, or one of its ``.1``/``.3``/``.hst``/``.4`` files.

    Returns
    -------
    tuple
        ``(table, path)``: the table holds :func:`marine.hydro.wamit.read_wamit_rao`'s RAOs (time
        factor ``exp(+i w t)``, z down, per m amplitude, ``ULEN = 1`` as the database), its headings the
        encounter angle ``chi = theta - pi`` of :class:`marine._core.waves.RaoTable` (``theta`` "from"), real
        and imaginary parts interpolated linearly in frequency and in heading (periodic), as the
        database's tables; a frequency outside the file's range is refused or left out by
        ``[wave_loads] outside``.

    Raises
    ------
    marine.ConfigError
        Naming ``wave_loads.motion_rao_source`` when there is no ``.4`` file (a Capytaine ``.nc``
        has none), and ``vessel.hydro`` for a malformed one.
    """
    from marine.hydro.wamit import read_wamit_rao

    stem = hydro.with_suffix("") if hydro.suffix in _WAMIT_FILES else hydro
    path = Path(f"{stem}.4")
    if hydro.suffix == ".nc" or not path.is_file():
        raise ConfigError(
            "wave_loads.motion_rao_source: expected a WAMIT stem with a .4 motion-RAO file for 'file', "
            f"got vessel.hydro {str(hydro)!r} (no {str(path)!r}); use 'solved'"
        )
    try:
        omega, theta, rao = read_wamit_rao(path)
    except ConfigError as e:
        raise ConfigError(f"vessel.hydro {str(path)!r}: {e}") from None
    chi = np.mod(theta - math.pi, 2 * math.pi)
    chi[chi >= 2 * math.pi] = 0.0
    order = np.argsort(chi, kind="stable")
    rao = rao[:, order, :]
    table = _core.waves.RaoTable(omega, chi[order], np.abs(rao), np.angle(rao), interpolation="real_imaginary")
    return table, path


class _Built:
    """Everything a run needs, built from a validated scenario."""

    def __init__(self, sc: HydroScenario, seed: int, source: str | None) -> None:
        from marine.hydro.vessel import hydro_path, load_hydro, mass_matrix

        v = sc.vessel
        # the .4 file first: a missing one fails before the database is loaded and fitted
        self.rao_file: Path | None = None
        self.rao_table: _core.waves.RaoTable | None = None
        if sc.wave_loads.response == "motion_rao" and sc.wave_loads.motion_rao_source == "file":
            self.rao_table, self.rao_file = motion_rao_table(hydro_path(v.hydro, source))
        self.data = load_hydro(
            hydro_path(v.hydro, source),
            m_rb=mass_matrix(v.mass, v.cog, v.radii_of_gyration),
            symmetry_tol=v.symmetry_tol,
        )
        fm = sc.fluid_memory
        self.memory = _core.hydro.FluidMemory(
            self.data, max_order=fm.max_order, tol=fm.tol, coupling_threshold=fm.coupling_threshold
        )
        k = np.zeros((6, 6))
        k[0, 0], k[1, 1], k[5, 5] = v.mooring
        c = sc.current
        cur = math.radians(c.direction_deg)
        w = sc.wind
        self.vessel = _core.hydro.CumminsVessel(
            self.data,
            self.memory,
            d_lin=np.diag(np.asarray(v.damping, dtype=np.float64)),
            d_quad=np.diag(np.asarray(v.quadratic_damping, dtype=np.float64)),
            kinematics=v.kinematics,
            coriolis=v.coriolis,
            current=(c.speed * math.cos(cur), c.speed * math.sin(cur), 0.0),
            wind=_wind_model(v) if w.speed > 0 else None,
            wind_speed=w.speed,
            # [wind] direction_deg: where it comes from; the vessel takes where it blows towards
            wind_direction=math.radians(w.direction_deg) + math.pi,
            stiffness=k,
        )
        self.spectrum = waves.spectrum_from_config(sc.wave)
        self.field = waves.wave_field_from_config(sc.wave, seed)
        e = np.asarray(v.eta0, dtype=np.float64)
        self.eta0 = np.concatenate([e[:3], np.radians(e[3:])])
        self.seed = seed
        if self.field is not None and self.data.drift is None and sc.wave_loads.drift != "none":
            self.drift_note = "the database has no mean-drift coefficients: the second-order load is **zero**"
        else:
            self.drift_note = ""
        if self.field is not None:
            # components outside the data: fail here (validate) rather than after the fit
            self.loads(np.array([0.0]), sc, part="second")
            if self.rao_table is not None:
                try:
                    self.file_motions(1.0, 1, sc)
                except ConfigError as e:
                    raise ConfigError(f"wave_loads.motion_rao_source = 'file' ({self.rao_file}): {e}") from None

    def file_motions(self, dt: float, n: int, sc: HydroScenario) -> F64:
        """First-order motions (n, 6) at ``t = m dt`` by superposition of the ``.4`` file's motion
        RAOs (``first_order_series``, exact sin/cos per sample)."""
        assert self.field is not None and self.rao_table is not None
        return np.asarray(
            _core.waves.first_order_series(
                self.rao_table, self.field, float(self.eta0[5]), 1.0, dt, n, x0=float(self.eta0[0]),
                y0=float(self.eta0[1]), outside=sc.wave_loads.outside, recurrence=False,
            )
        )  # fmt: skip

    def loads(self, t: F64, sc: HydroScenario, part: str, slow: bool | None = None) -> F64:
        """Wave loads (n, 6) of the scenario's sea at times ``t`` (zeros without a sea)."""
        if self.field is None:
            return np.zeros((len(t), 6))
        if part == "second" and sc.wave_loads.drift == "none":
            return np.zeros((len(t), 6))
        return np.asarray(
            self.vessel.wave_loads(
                self.field,
                t,
                x0=float(self.eta0[0]),
                y0=float(self.eta0[1]),
                psi0=float(self.eta0[5]),
                slow_drift=sc.wave_loads.drift == "newman" if slow is None else slow,
                outside=sc.wave_loads.outside,
                part=part,
            )
        )


def build(sc: HydroScenario, seed: int | None = None, source: str | None = None) -> _Built:
    """The database, fitted fluid memory, 6-DOF vessel and wave field of a validated scenario
    (``seed`` None: the file's own)."""
    return _Built(sc, sc.run.seed if seed is None else seed, source)


def check(sc: HydroScenario, seed: int | None, source: str) -> None:
    """``marine validate``: load the database, fit the fluid memory, build the vessel and the sea."""
    build(sc, seed, source)


def frequency_domain_drift(data: _core.hydro.HydroData, spectrum: Any, theta: float, band: tuple[float, float]) -> F64:
    """Mean drift (6,) ``2 int S(w) D(w, theta) dw`` of a long-crested sea from the heading ``theta``
    (rad, from, relative to the bow; linear between the data's headings, periodic), over the
    overlap of ``band`` with the data's frequencies (trapezoid, :data:`N_DRIFT_INTEGRAL` points)."""
    d = data.drift
    if d is None:
        return np.zeros(6)
    drift = np.asarray(d)
    w, h = np.asarray(data.omega), np.asarray(data.heading)
    lo, hi = max(band[0], float(w[0])), min(band[1], float(w[-1]))
    if hi <= lo:
        return np.zeros(6)
    # heading interpolation (periodic), as the time-domain loads do
    hh = np.concatenate([h, [h[0] + 2 * np.pi]])
    dd = np.concatenate([drift, drift[:, :1, :]], axis=1)
    th = float(np.mod(theta, 2 * np.pi))
    if th < hh[0]:
        th += 2 * np.pi
    k = int(np.clip(np.searchsorted(hh, th, side="right") - 1, 0, len(hh) - 2))
    s = (th - hh[k]) / (hh[k + 1] - hh[k]) if len(h) > 1 else 0.0
    d_theta = dd[:, k, :] * (1 - s) + dd[:, min(k + 1, len(hh) - 1), :] * s
    wg = np.linspace(lo, hi, N_DRIFT_INTEGRAL)
    sg = np.asarray(spectrum(wg), dtype=np.float64)
    return np.array([2.0 * np.trapezoid(sg * np.interp(wg, w, d_theta[:, j]), wg) for j in range(6)])


def _simulate(sc: HydroScenario, seed: int | None, source: str | None) -> tuple[_Built, F64, F64, F64, F64]:
    """One run of a validated scenario: the built models and ``t``, ``eta`` (n, 6), ``nu`` (n, 6) and
    the second-order load (n, 6) at the output samples (all per-step work in Rust)."""
    b = build(sc, seed, source)
    dt, dec = sc.run.dt, sc.run.decimate
    n_steps = int(math.floor(sc.run.duration / dt + 1e-9))
    motion = sc.wave_loads.response == "motion_rao" and b.field is not None
    kw: dict[str, Any] = {}
    if b.field is not None:
        kw = dict(
            field=b.field,
            x0=float(b.eta0[0]),
            y0=float(b.eta0[1]),
            psi0=float(b.eta0[5]),
            outside=sc.wave_loads.outside,
            slow_drift=sc.wave_loads.drift == "newman",
            first_order=not motion,
            drift=sc.wave_loads.drift != "none",
        )
    traj = b.vessel.simulate(b.eta0, np.zeros(6), dt, n_steps, decimate=dec, **kw)
    t = np.asarray(traj.t)
    eta = np.array(traj.eta)
    nu = np.asarray(traj.nu)
    if motion:
        assert b.field is not None
        if b.rao_table is None:
            eta += np.asarray(
                b.vessel.wave_motions(
                    b.field, t, x0=float(b.eta0[0]), y0=float(b.eta0[1]), psi0=float(b.eta0[5]),
                    outside=sc.wave_loads.outside,
                )
            )  # fmt: skip
        else:
            # the output samples are t = m dt decimate (the file's RAOs need the uniform grid)
            eta += b.file_motions(dt * dec, len(t), sc)
    drift = b.loads(t, sc, "second")
    bad = ~np.isfinite(eta).all(axis=1)
    if bad.any():
        raise NumericalError(f"hydro: non-finite motion at t = {t[np.argmax(bad)]:g} s")
    return b, t, eta, nu, drift


def _metrics(sc: HydroScenario, b: _Built, eta: F64, drift: F64) -> dict[str, float]:
    """:data:`METRICS` of one run (the optional spectral drift only for a long-crested sea with drift)."""
    # the mean drift of the components (the constant second-order load), sum a_k^2 D(w_k, theta_k)
    mean_comp = b.loads(np.array([0.0]), sc, "second", slow=False)[0]
    summary: dict[str, float] = {
        "mean_x": float(np.mean(eta[:, 0])),
        "mean_y": float(np.mean(eta[:, 1])),
        "std_x": float(np.std(eta[:, 0])),
        "std_y": float(np.std(eta[:, 1])),
        "std_heave": float(np.std(eta[:, 2])),
        "std_roll_deg": math.degrees(float(np.std(eta[:, 3]))),
        "std_pitch_deg": math.degrees(float(np.std(eta[:, 4]))),
        "max_yaw_deg": math.degrees(float(np.max(np.abs(eta[:, 5])))),
        "drift_x_mean": float(np.mean(drift[:, 0])),
        "drift_y_mean": float(np.mean(drift[:, 1])),
        "drift_x_components": float(mean_comp[0]),
        "drift_y_components": float(mean_comp[1]),
    }
    if b.field is not None and sc.wave.spreading is None and sc.wave_loads.drift != "none":
        assert b.spectrum is not None
        theta = math.remainder(math.radians(sc.wave.direction_deg) - float(b.eta0[5]), 2 * math.pi)
        fd = frequency_domain_drift(b.data, b.spectrum, theta, (sc.wave.omega_min, sc.wave.omega_max))
        summary["drift_x_spectral"], summary["drift_y_spectral"] = float(fd[0]), float(fd[1])
    bad_keys = [k for k, v in summary.items() if not math.isfinite(v)]
    if bad_keys:
        raise NumericalError(f"hydro: non-finite summary {', '.join(f'{k} = {summary[k]}' for k in bad_keys)}")
    return summary


#: Time-series columns of a run (``timeseries.parquet``; a sweep's kept series).
_MOTIONS = ("x", "y", "z", "phi", "theta", "psi")
_VELOCITIES = ("u", "v", "w", "p", "q", "r")


def _columns(t: F64, eta: F64, nu: F64, drift: F64) -> dict[str, F64]:
    cols = {"t": t}
    for k, name in enumerate(_MOTIONS):
        cols[name] = eta[:, k]
    for k, name in enumerate(_VELOCITIES):
        cols[name] = nu[:, k]
    cols["drift_x"], cols["drift_y"], cols["drift_n"] = drift[:, 0], drift[:, 1], drift[:, 5]
    return cols


def run_batch(
    scenarios: Sequence[HydroScenario], seeds: Sequence[int], record: Sequence[bool], threads: int, decimate: int
) -> list[RunOutput]:
    """Metrics of every run of a ``hydro`` sweep batch (``marine sweep``).

    Parameters
    ----------
    scenarios : one validated scenario per run (the sweep's values applied; ``[vessel] hydro``
        already resolved against the scenario file by the sweep)
    seeds : root seed of each run (the scenario's ``run.seed`` is ignored in a sweep)
    record : per run, whether its time series is returned (every ``decimate``-th output row)
    threads : unused: each run is one Rust simulation, the batch's runs follow one another (a run
        depends only on its scenario and seed, so the table is the same for any worker count)
    decimate : decimation of the returned time series (on top of ``run.decimate``)

    Returns
    -------
    list of RunOutput
        :data:`METRICS` as ``marine run`` reports them (the optional spectral drift only for a
        long-crested sea with drift: a sweep must not mix those with other seas, whose rows would
        have other columns; the engine refuses such a batch).
    """
    del threads
    out = []
    for sc, seed, rec in zip(scenarios, seeds, record, strict=True):
        b, t, eta, nu, drift = _simulate(sc, seed, None)
        m = pick(_metrics(sc, b, eta, drift), METRICS)
        ts = {k: v[::decimate] for k, v in _columns(t, eta, nu, drift).items()} if rec else None
        out.append(RunOutput(m, ts))
    return out


def run(sc: HydroScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """Simulate a validated scenario; tables, a plot and a summary into ``out``."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    from matplotlib.figure import Figure

    b, t, eta, nu, drift = _simulate(sc, seed, source)
    dt = sc.run.dt
    cols = _columns(t, eta, nu, drift)
    out.mkdir(parents=True, exist_ok=True)
    table = pa.table(cols).replace_schema_metadata(
        {
            "seed": str(b.seed),
            "source": source,
            "units": "t s, x y z m, phi theta psi rad, u v w m/s, p q r rad/s, drift_x drift_y N, drift_n N m",
        }
    )
    files = [out / "timeseries.parquet", out / "timeseries.csv"]
    pq.write_table(table, files[0])
    pacsv.write_csv(table, files[1])

    summary = _metrics(sc, b, eta, drift)

    fig = Figure(figsize=(9, 7))
    axs = fig.subplots(3, 1, sharex=True)
    axs[0].plot(t, eta[:, 0], lw=0.8, label="x (north)")
    axs[0].plot(t, eta[:, 1], lw=0.8, label="y (east)")
    axs[0].plot(t, eta[:, 2], lw=0.8, label="z (heave)")
    axs[0].set_ylabel("m")
    axs[1].plot(t, np.degrees(eta[:, 3]), lw=0.8, label="roll")
    axs[1].plot(t, np.degrees(eta[:, 4]), lw=0.8, label="pitch")
    axs[1].plot(t, np.degrees(eta[:, 5]), lw=0.8, label="yaw")
    axs[1].set_ylabel("deg")
    axs[2].plot(t, drift[:, 0], lw=0.8, label="drift surge")
    axs[2].plot(t, drift[:, 1], lw=0.8, label="drift sway")
    axs[2].set_ylabel("N")
    axs[2].set_xlabel("t [s]")
    for ax in axs:
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    files.append(out / "timeseries.png")
    fig.savefig(files[-1], dpi=110, bbox_inches="tight")

    rows = [f"| {m.name} | {summary[m.name]:.6g} | {m.unit} | {m.description} |" for m in METRICS if m.name in summary]
    names = b.data.dof_names
    lines = [
        f"# {sc.title}",
        "",
        f"Scenario `{source}`, seed {b.seed}, imported vessel `{sc.vessel.hydro}` in 6 DOF (Cummins, "
        f"{b.memory.n_states} fluid-memory states, fit pairs "
        + ", ".join(f"{names[p.i]}-{names[p.j]} order {p.order} error {p.rel_error:.3g}" for p in b.memory.pairs)
        + f"), RK4 at dt = {dt} s for {sc.run.duration} s; wave response `{sc.wave_loads.response}`"
        + (
            f" (motion RAOs of `{b.rao_file.name}` as printed: [vessel] damping and mooring not in them)"
            if b.rao_file is not None
            else ""
        )
        + ", drift "
        f"`{sc.wave_loads.drift}`" + (f", {len(b.field)} components" if b.field is not None else ", no sea") + ".",
        "",
    ]
    if b.drift_note:
        lines += [b.drift_note + ".", ""]
    lines += ["| metric | value | unit | meaning |", "|---|---|---|---|", *rows, ""]
    files.append(out / "summary.md")
    files[-1].write_text("\n".join(lines), encoding="utf-8")
    return RunResult(out=out, files=files, summary=pick(summary, METRICS))
