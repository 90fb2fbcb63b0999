"""Fin + rudder roll damping and course keeping by MIMO variable-structure control.

Thesis Sec 3.2 (eqs 3.42-3.86), specification sections 2.4 and 3.8. Every per-step computation
runs in Rust (``marine._core.studies.fin_rudder_*``); this module holds the configuration and its defaults
(:class:`StudyConfig`, sent to Rust once as a typed :meth:`StudyConfig.spec`), runs the
analysis, single recorded runs and the seeds x cases x controllers study, and summarises them.

Units are SI and angles radians, except in names ending ``_deg``.

Controllers (index used by :func:`run_case` and in study rows): ``0`` MIMO sliding mode
(eq 3.85), ``1`` rudder-only PID heading autopilot, ``2`` fins-only PD roll damper, ``3`` open
loop (actuators held at zero).
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, fields
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from marine import _core
from marine.data import thesis_scenario
from marine.errors import ConfigError
from marine.seakeeping import WAVE_OMEGA_MAX

__all__ = [
    "LAWS",
    "THESIS_HEADING_REFERENCE",
    "RollRms",
    "StudyConfig",
    "analyse",
    "from_scenario",
    "roll_spectral_rms",
    "run_case",
    "run_study",
    "setups",
    "summarise",
    "zero_output_simulation",
]

#: RMS of roll and roll rate (the result of :func:`roll_spectral_rms`).
RollRms = _core.rolldamp.RollRms

#: Controller names by index.
LAWS: tuple[str, ...] = ("mimo_smc", "rudder_pid", "fin_pd", "open")

_F = npt.NDArray[np.float64]

#: Heading reference model of the Fig 3.12 reading: ``(w rad/s, zeta, r_max rad/s, a_max rad/s^2)``
#: = (0.1, 1, 1.5 deg/s, 0.5 deg/s^2), the course autopilot's default reference model; the same
#: values as ``HeadingReferenceSpec::thesis()`` in Rust.
THESIS_HEADING_REFERENCE: tuple[float, float, float, float] = (0.1, 1.0, math.radians(1.5), math.radians(0.5))


@dataclass(frozen=True)
class StudyConfig:
    """Configuration of the fin/rudder case study (SI, rad); defaults = the thesis set-up.

    Parameters
    ----------
    speed : cruise speed U, m/s (7, Sec 3.2.8)
    seas : sea states ``(Hs m, T1 s)`` (Sec 3.2.8: (0.3, 6), (2.5, 7.5))
    chis : encounter angles, rad (45, 90, 135 deg; 0 = following seas)
    h, duration, t_on, t_step, psi_ref : step s, length s, controller start s, heading step time s,
        heading reference after the step rad (0.01, 1000, 300, 600, 10 deg)
    heading_reference : ``(w rad/s, zeta, r_max rad/s, a_max rad/s^2)`` of the third-order heading
        reference model (rate and acceleration limits; ``marine_core::control::autopilot``) that turns
        the heading set-point step into the desired heading ``psi_d``, or ``None`` for the bare step.
        Default :data:`THESIS_HEADING_REFERENCE` (the course autopilot's reference model): the reading
        closest to the Fig 3.12 caption, which a bare step contradicts (``docs/decisions/rolldamp.md``)
    record_every : record every n-th step in :func:`run_case` (10 -> 10 Hz)
    rudder_max_angle, rudder_max_rate, rudder_time_constant : rad, rad/s, s (40 deg, 20 deg/s, 0.1)
    fin_limits : ``"force"`` (default: the printed 1e7 N, 1.5e5 N/s, which the Fig 3.12 caption says
        are never reached) or ``"angle"`` (stall 28.8 deg, 23 deg/s through the lift curve: 5.8e4 N,
        4.6e4 N/s at 7 m/s); specification section 8 item 10
    rao_w0 : natural roll frequency of the RAO model of the roll targets, rad/s
    roll_w_max, rao_w_max : upper wave frequency of the roll targets and of the RAO disturbance
        components, rad/s (both the shared :data:`marine.seakeeping.WAVE_OMEGA_MAX`)
    disturbance : ``"filter"`` (2nd-order filtered white noise, thesis) or ``"rao"`` (RAO moment)
    filter_lambda : relative damping of the wave-response filters [ASSUMED 0.1]
    yaw_rate_ratio : open-loop yaw-rate RMS target / RAO roll-rate RMS, times ``|sin 2 chi|``
    smc_lambda, smc_epsilon, smc_eta : surface slopes 1/s, (minimum) boundary layers rad/s, margins rad/s^2
    smc_bandwidth : boundary-layer bandwidths 1/s; width = max(epsilon, k / bandwidth) (0 = fixed width)
    smc_rho_f, smc_delta_g, w_sigma_factor : drift and input-gain uncertainty bounds; W = factor x std(w_H)
    nominal_delta_f, nominal_delta_g : the nominal model's actual errors (f and g-column scalings)
    pid : ``(w_n rad/s, zeta, w_i 1/s)`` of the heading autopilot
    fin_pd : ``(k_phi rad/s^2/rad, k_p 1/s)`` of the roll damper
    """

    speed: float = 7.0
    seas: tuple[tuple[float, float], ...] = ((0.3, 6.0), (2.5, 7.5))
    chis: tuple[float, ...] = (math.radians(45.0), math.radians(90.0), math.radians(135.0))
    h: float = 0.01
    duration: float = 1000.0
    t_on: float = 300.0
    t_step: float = 600.0
    psi_ref: float = math.radians(10.0)
    heading_reference: tuple[float, float, float, float] | None = THESIS_HEADING_REFERENCE
    record_every: int = 10
    rudder_max_angle: float = math.radians(40.0)
    rudder_max_rate: float = math.radians(20.0)
    rudder_time_constant: float = 0.1
    fin_limits: Literal["angle", "force"] = "force"
    fin_max_angle: float = math.radians(28.8)
    fin_max_rate: float = math.radians(23.0)
    fin_max_force: float = 1.0e7
    fin_max_force_rate: float = 1.5e5
    fin_time_constant: float = 0.1
    rao_w0: float = 0.9571779259247462
    roll_w_max: float = WAVE_OMEGA_MAX
    disturbance: Literal["filter", "rao"] = "filter"
    filter_lambda: float = 0.1
    yaw_rate_ratio: float = 0.1
    rao_n: int = 200
    rao_w_min: float = 0.2
    rao_w_max: float = WAVE_OMEGA_MAX
    smc_lambda: tuple[float, float] = (0.8, 0.1)
    smc_epsilon: tuple[float, float] = (0.002, 0.01)
    smc_bandwidth: tuple[float, float] = (10.0, 0.0)
    smc_eta: tuple[float, float] = (0.01, 0.001)
    smc_rho_f: float = 0.06
    smc_d_f: tuple[float, float] = (0.0, 0.0)
    smc_delta_g: float = 0.12
    w_sigma_factor: float = 3.0
    nominal_delta_f: float = 0.05
    nominal_delta_g: tuple[float, float] = (-0.1, 0.1)
    pid: tuple[float, float, float] = (0.1, 0.9, 0.02)
    fin_pd: tuple[float, float] = (0.0, 1.0)

    def spec(self) -> _core.studies.FinRudderSpec:
        """The configuration as the core's typed spec (built field by field; validated there).

        Raises
        ------
        ConfigError
            Naming the field with a wrong type, length or value.

        Examples
        --------
        >>> from marine.rolldamp import StudyConfig
        >>> type(StudyConfig(seas=((2.5, 7.5),)).spec()).__name__
        'FinRudderSpec'
        """
        return _core.studies.FinRudderSpec(**{f.name: getattr(self, f.name) for f in fields(self)})

    @property
    def cases(self) -> list[tuple[float, float, float]]:
        """``(Hs, T1, chi)`` of every case, sea-state major."""
        return [(hs, t1, c) for hs, t1 in self.seas for c in self.chis]


def from_scenario(name: str = "fin_rudder_roll_damping", **overrides: Any) -> StudyConfig:
    """Study configuration from a bundled thesis scenario (degrees converted to radians).

    Parameters
    ----------
    name : bundled scenario name (``python/marine/data/thesis/<name>.toml``)
    overrides : any :class:`StudyConfig` field

    Raises
    ------
    ConfigError
        If the scenario lacks a required key.
    """
    sc = thesis_scenario(name)
    try:
        v, act, tl = sc["vessel"], sc["actuators"], sc["timeline"]
        base: dict[str, Any] = {
            "speed": float(v["cruise_speed_m_s"]),
            "seas": tuple(
                (float(s["significant_wave_height_m"]), float(s["mean_period_T1_s"])) for s in sc["sea_states"]
            ),
            "chis": tuple(math.radians(float(a)) for a in sc["encounter"]["angles_deg"]),
            "duration": float(tl["duration_s"]),
            "t_on": float(tl["controller_start_s"]),
            "t_step": float(tl["yaw_reference_step_time_s"]),
            "psi_ref": math.radians(float(tl["yaw_reference_final_deg"]) - float(tl["yaw_reference_initial_deg"])),
            "rudder_max_angle": math.radians(float(act["rudder"]["max_angle_deg"])),
            "rudder_max_rate": math.radians(float(act["rudder"]["max_rate_deg_s"])),
            "fin_max_angle": math.radians(float(act["fins"]["max_angle_deg"])),
            "fin_max_rate": math.radians(float(act["fins"]["max_rate_deg_s"])),
            "fin_max_force": float(act["fins"]["max_force_N"]),
            "fin_max_force_rate": float(act["fins"]["max_force_rate_N_s"]),
        }
    except KeyError as e:
        raise ConfigError(f"{name}: expected key {e.args[0]!r} in the scenario") from None
    base.update(overrides)
    return StudyConfig(**base)


def analyse(speed: float = 7.0, x0: _F | None = None, eta_max: float = 2.0, n: int = 41) -> dict[str, Any]:
    """Relative degree, decoupling matrix, internal coordinate and zero dynamics of the vessel.

    Parameters
    ----------
    speed : surge speed U, m/s
    x0 : state ``[v m/s, p rad/s, r rad/s, phi rad, psi_tilde rad]`` (default 0)
    eta_max : half-width of the eta grid of the zero-dynamics fit (eta units: m/s scaled by alpha)
    n : grid points

    Returns
    -------
    dict
        ``relative_degree``, ``decoupling`` (eq 3.60), ``det``, ``rcond``, ``geometry_det``
        (eq 3.61), ``cos_phi`` (eq 3.62), ``eta_row`` = [alpha, beta, gamma, 0, 0] (eqs 3.71-3.73),
        ``eta_row_generic``, ``lg_eta`` (max |L_gj eta|), ``zd_a``, ``zd_b`` (q = -a|eta|eta - b eta,
        1/(eta unit s), 1/s), ``zd_eta``, ``zd_q``, ``zd_residual_rms``, ``minimum_phase``, ``g``.
    """
    x = np.zeros(5) if x0 is None else np.ascontiguousarray(x0, dtype=np.float64)
    return _as_dict(_core.studies.fin_rudder_analyse(speed, x, eta_max, n))


def zero_output_simulation(speed: float, x0: _F, h: float, n: int, pole: float = 1.0) -> _F:
    """Full-model states ``(n + 1, 5)`` under the input that holds ``y = [phi, psi_tilde] = 0``.

    Parameters
    ----------
    speed : m/s
    x0 : initial state (should satisfy xi(x0) = 0, e.g. ``[v0, 0, 0, 0, 0]``)
    h : step, s
    n : number of RK4 steps
    pole : stabilising pole of the zeroing input, rad/s (removes numerical drift)
    """
    return _core.rolldamp.zero_output_sim(speed, np.ascontiguousarray(x0, dtype=np.float64), h, n, pole)


def setups(config: StudyConfig | None = None) -> list[dict[str, Any]]:
    """Per-case disturbance set-up: RAO roll targets, filter frequency and gains, std of w_H."""
    return [_as_dict(s) for s in _core.studies.fin_rudder_setups((config or StudyConfig()).spec())]


def run_case(config: StudyConfig, case: int, law: int, seed: int) -> dict[str, Any]:
    """One recorded run (channels at ``1 / (h record_every)`` Hz).

    Parameters
    ----------
    config : study configuration
    case : index into ``config.cases``
    law : controller index (see :data:`LAWS`)
    seed : disturbance seed

    Returns
    -------
    dict
        ``t`` s, ``x`` (n, 5) [v, p, r, phi, psi], ``psi_d`` rad, ``u``/``u_cmd`` (n, 2) [rad, N],
        ``w`` (n, 2) disturbance, ``s``/``k`` (n, 2) sliding variables and gains (MIMO), ``eta``
        internal coordinate, ``rms_phi`` rad, ``rms_p`` rad/s, ``peak_u``, ``peak_rate``,
        ``limits`` [[rudder max, rate], [fin max, rate]].
    """
    if not 0 <= case < len(config.cases):
        raise ConfigError(f"case: expected an index in [0, {len(config.cases)}), got {case}")
    return _as_dict(_core.studies.fin_rudder_run(config.spec(), case, law, seed))


def run_study(config: StudyConfig, seeds: list[int], threads: int = 1) -> dict[str, npt.NDArray[Any]]:
    """The seeds x cases x controllers batch (controllers 0-2), each against an uncontrolled run
    with the same seed over ``[t_on, duration]``; bit-identical for any ``threads``.

    Returns
    -------
    dict
        Equal-length arrays: ``case``, ``seed``, ``law``, ``rms_phi_c``, ``rms_phi_u``, ``rms_p_c``,
        ``rms_p_u``, ``rsr_phi`` %, ``rsr_p`` %, ``peak_rudder`` rad, ``peak_fin`` N,
        ``peak_rudder_rate`` rad/s, ``peak_fin_rate`` N/s.
    """
    if not seeds:
        raise ConfigError("seeds: expected at least one seed, got []")
    raw = _core.studies.fin_rudder_study(config.spec(), [int(s) for s in seeds], threads)
    return {k: np.asarray(v) for k, v in _as_dict(raw).items()}


def _as_dict(result: object) -> dict[str, Any]:
    """The fields of a frozen result of ``marine._core`` as a dict (name -> value); a field that is
    None is left out."""
    kinds = (types.GetSetDescriptorType, types.MemberDescriptorType)
    names = [k for k, v in vars(type(result)).items() if isinstance(v, kinds)]
    return {k: getattr(result, k) for k in names if getattr(result, k) is not None}


def summarise(rows: dict[str, npt.NDArray[Any]], key: str = "rsr_phi") -> dict[tuple[int, int], tuple[float, float]]:
    """Mean and sample standard deviation of ``key`` over seeds, per ``(case, law)``."""
    out: dict[tuple[int, int], tuple[float, float]] = {}
    for c in np.unique(rows["case"]):
        for law in np.unique(rows["law"]):
            sel = (rows["case"] == c) & (rows["law"] == law)
            v = rows[key][sel].astype(np.float64)
            out[(int(c), int(law))] = (float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0)
    return out


def roll_spectral_rms(
    hs: float,
    t1: float,
    chi: float,
    speed: float,
    w0: float,
    zeta: float,
    w_max: float = WAVE_OMEGA_MAX,
    n: int = 20001,
) -> RollRms:
    """RMS of roll (rad) and roll rate (rad/s) of the RAO model (eqs 3.1, 3.16, MPM slope spectrum).

    Parameters
    ----------
    hs : significant wave height, m
    t1 : mean period, s
    chi : encounter angle, rad (0 = following seas)
    speed : m/s
    w0 : natural roll frequency, rad/s
    zeta : roll damping ratio
    w_max : upper wave frequency of the quadrature, rad/s (the shared cut-off
        :data:`marine.seakeeping.WAVE_OMEGA_MAX` by default)
    n : quadrature points

    Returns
    -------
    RollRms
        ``roll`` (rad) and ``roll_rate`` (rad/s) RMS.
    """
    return _core.rolldamp.roll_spectral_rms(hs, t1, chi, speed, w0, zeta, w_max, n)
