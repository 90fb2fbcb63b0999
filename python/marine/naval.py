"""The multipurpose naval vessel of the thesis' roll-damping chapters (Rust core).

Nonlinear 4-DOF surge-sway-roll-yaw model (thesis §2.4, eqs 3.44-3.49; Blanke & Christensen
1993, data of T. Perez in the MSS toolbox ``navalvessel.m``), its reduced sway-roll-yaw affine
form at constant speed (eqs 3.53-3.57), rudder and fin force models (eqs 3.51-3.52) with their
machinery, and the rudder-to-roll linearisation (eq 3.20).

Units: SI and radians; body frame with origin at the PMM reference point (midships,
waterline), x forward, y starboard, z down. The vessel parameters are read from the bundled
``data/vessels/navalvessel_parameters.json`` and passed to Rust by name.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import resources
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from marine.seakeeping import KNOT

if TYPE_CHECKING:
    import pandas as pd

from marine._core.naval import (
    FinGeometry,
    FinMachinery,
    NavalParams,
    NavalVessel,
    OscillatoryMode,
    ReducedModel,
    ReducedStateSpace,
    RudderGeometry,
    RudderMachinery,
    SisoTf,
)
from marine._core.naval import default_params as naval_default_params

F64 = npt.NDArray[np.float64]

__all__ = [
    "FinGeometry",
    "FinMachinery",
    "NavalParams",
    "NavalVessel",
    "OscillatoryMode",
    "ReducedModel",
    "ReducedStateSpace",
    "RhpZeroTable",
    "SeawayRun",
    "RudderGeometry",
    "RudderMachinery",
    "SisoTf",
    "KNOT",
    "load_parameters",
    "mss_vessel",
    "mss_reduced",
    "naval_default_params",
    "rhp_zero_table",
    "rudder_roll_tf",
    "seaway_run",
    "uncoupled_roll_frequency",
]

# JSON names that are not model parameters (rudder data and unused constants/derived values).
_SKIP_PREFIXES = ("rudder.",)
_SKIP = {
    "const.rho_air",
    "const.deg2rad",
    "const.rad2deg",
    "const.ms2kt",
    "const.kt2ms",
    "const.RPM2rads",
    "const.rads2RPM",
    "const.HP2W",
    "h.Lpp",
    "h.B",
    "h.D",
    "h.U_nom",
    "h.KM",
    "h.KB",
    "h.LCG",
    "h.VCG",
    "h.m_xg",
    "h.m_zg",
    "h.Dp",
    "h.Kb",
}


def load_parameters() -> dict[str, float]:
    """Model parameters of the bundled MSS ``navalvessel.m`` data, by MSS name.

    Returns
    -------
    dict
        ``{"rho_water": 1014.0, "m": 361998.0, "Yauv": -11800.0, ...}`` (SI, dimensional);
        the names accepted by :class:`NavalVessel` and :class:`ReducedModel` (``params=``).
    """
    text = resources.files("marine.data").joinpath("vessels/navalvessel_parameters.json").read_text(encoding="utf-8")
    raw = json.loads(text)["parameters"]
    out: dict[str, float] = {}
    for key, entry in raw.items():
        if key in _SKIP or key.startswith(_SKIP_PREFIXES):
            continue
        out[key.split(".", 1)[1]] = float(entry["value"])
    return out


def load_rudder() -> RudderGeometry:
    """Rudder geometry with the bundled MSS rudder area and lift slope (``rudder.A``, ``rudder.dCL``).

    The lever arms are not in the data; the defaults x_r = -23.79 m, z_r = 2.97 m are used
    (see :class:`RudderGeometry`).
    """
    text = resources.files("marine.data").joinpath("vessels/navalvessel_parameters.json").read_text(encoding="utf-8")
    raw = json.loads(text)["parameters"]
    return RudderGeometry(
        area=float(raw["rudder.A"]["value"]), dcl_dalpha=float(np.degrees(raw["rudder.dCL"]["value"]))
    )


def mss_vessel(fins: FinGeometry | None = None, rudder: RudderGeometry | None = None) -> NavalVessel:
    """The 4-DOF model with the bundled MSS parameters."""
    return NavalVessel(params=load_parameters(), rudder=rudder if rudder is not None else load_rudder(), fins=fins)


def mss_reduced(speed: float, fins: FinGeometry | None = None, rudder: RudderGeometry | None = None) -> ReducedModel:
    """The reduced affine model at surge speed ``speed`` (m/s) with the bundled MSS parameters."""
    return ReducedModel(
        float(speed), params=load_parameters(), rudder=rudder if rudder is not None else load_rudder(), fins=fins
    )


@dataclass(frozen=True)
class RhpZeroTable:
    """Rudder-to-roll RHP zero q1 (rad/s) on a grid of speeds and rudder depths.

    Attributes
    ----------
    speed : m/s, shape (n_u,)
    z_r : m (rudder centre of pressure below the model origin), shape (n_z,)
    q1 : rad/s, shape (n_u, n_z); NaN where the transfer function has no RHP zero
    q2 : rad/s, shape (n_u, n_z); minus the real LHP zero closest to the origin (NaN if none)
    """

    speed: F64
    z_r: F64
    q1: F64
    q2: F64


def rhp_zero_table(speeds: npt.ArrayLike, z_r: npt.ArrayLike, x_r: float = -23.79) -> RhpZeroTable:
    """Tabulate the rudder-to-roll zeros q1 (RHP) and q2 of eq (3.20) versus speed and rudder depth.

    Parameters
    ----------
    speeds : m/s, shape (n_u,), each > 0
    z_r : m, shape (n_z,), rudder centre-of-pressure depth below the model origin
    x_r : m, rudder centre-of-pressure x in the body frame (default: the aft perpendicular)

    Returns
    -------
    RhpZeroTable
        ``q1[i, j]`` and ``q2[i, j]`` (rad/s) at ``speed[i]``, ``z_r[j]``; NaN where the transfer
        function has no such zero (no RHP zero, e.g. a rudder above the roll axis; no real LHP zero).
    """
    u = np.ascontiguousarray(speeds, dtype=np.float64).reshape(-1)
    z = np.ascontiguousarray(z_r, dtype=np.float64).reshape(-1)
    params = load_parameters()
    base = load_rudder()
    q1 = np.full((u.size, z.size), np.nan)
    q2 = np.full((u.size, z.size), np.nan)
    for i, ui in enumerate(u):
        for j, zj in enumerate(z):
            rud = RudderGeometry(area=base.area, dcl_dalpha=base.dcl_dalpha, x_r=float(x_r), z_r=float(zj))
            tf = ReducedModel(float(ui), params=params, rudder=rud).input_to_roll(0)
            q = tf.rhp_zero()
            if q is not None:
                q1[i, j] = q
            zeros = tf.zeros
            lhp = [-zz.real for zz in zeros if zz.real < 0.0 and abs(zz.imag) <= 1e-9 * abs(zz)]
            if lhp:
                q2[i, j] = min(lhp)
    return RhpZeroTable(speed=u, z_r=z, q1=q1, q2=q2)


def rudder_roll_tf(speed: float, z_r: float = 2.97, x_r: float = -23.79) -> SisoTf:
    """Rudder angle (rad) -> roll angle (rad) transfer function of eq (3.20) at ``speed``.

    Parameters
    ----------
    speed : m/s, surge speed of the linearisation (> 0)
    z_r : m, rudder centre-of-pressure depth below the model origin (default reproduces
        q1 = 0.1794 rad/s at 15 kn)
    x_r : m, rudder centre-of-pressure x in the body frame (default: the aft perpendicular)

    Returns
    -------
    SisoTf
        ``G(s) = gain prod(s - zeros) / prod(s - poles)``; the thesis' ``K_roll = -gain``.
    """
    base = load_rudder()
    rud = RudderGeometry(area=base.area, dcl_dalpha=base.dcl_dalpha, x_r=float(x_r), z_r=float(z_r))
    return ReducedModel(float(speed), params=load_parameters(), rudder=rud).input_to_roll(0)


def uncoupled_roll_frequency(params: dict[str, float] | None = None) -> float:
    """Uncoupled roll natural frequency ``sqrt(rho g Vol GM / (Ixx - Kpdot))``, rad/s (§2.2).

    Parameters
    ----------
    params : MSS-named parameters (default: the bundled data, giving 1.113546 rad/s)
    """
    p = load_parameters() if params is None else params
    return float(np.sqrt(p["rho_water"] * p["g"] * p["disp"] * p["gm"] / (p["Ixx"] - p["Kpdot"])))


@dataclass(frozen=True)
class SeawayRun:
    """Open-loop seaway run of the 4-DOF naval vessel (:func:`seaway_run`).

    ``channels`` maps ``t`` (s), ``u``, ``v`` (m/s), ``p``, ``r`` (rad/s), ``phi``, ``psi`` (rad),
    ``n``, ``e`` (m), ``k_wave`` (N m) to arrays; ``rms_phi`` (rad), ``rms_p`` (rad/s) are over
    every step (full rate), ``k_wave_std`` (N m) is the standard deviation of the wave moment.
    """

    channels: dict[str, F64]
    rms_phi: float
    rms_p: float
    k_wave_std: float

    def to_pandas(self) -> pd.DataFrame:
        """The channels as a DataFrame."""
        import pandas as pd

        return pd.DataFrame(self.channels)


def seaway_run(
    vessel: NavalVessel | None = None,
    *,
    speed: float = 7.0,
    hs: float = 2.5,
    t1: float = 7.5,
    encounter_deg: float = 45.0,
    n_components: int = 200,
    seed: int = 0,
    dt: float = 0.01,
    duration: float = 1000.0,
    decimate: int = 1,
    rudder_deg: float = 0.0,
    fin_force: float = 0.0,
    w_min: float = 0.2,
    w_max: float = 3.0,
) -> SeawayRun:
    """Open-loop run of the nonlinear 4-DOF naval vessel in irregular seas (one Rust call).

    The wave load is the Froude-Krylov roll moment per unit slope of eqs (3.12)-(3.16) (MPM
    spectrum, ``n_components`` seeded components on ``[w_min, w_max]`` rad/s, encounter angle
    ``encounter_deg``: 0 following, 90 beam, 180 head seas); a constant surge thrust holds the
    calm-water speed ``speed`` (m/s). Defaults: the thesis' sea state 5 case (Sec 3.2.8: Hs 2.5 m,
    T1 7.5 s, 7 m/s), 100 Hz, 1000 s. ``rudder_deg`` and ``fin_force`` (N) are held constant.
    """
    v = mss_vessel() if vessel is None else vessel
    out = v.open_loop_run(
        speed=speed,
        hs=hs,
        t1=t1,
        chi=math.radians(encounter_deg),
        n_components=n_components,
        w_min=w_min,
        w_max=w_max,
        seed=seed,
        h=dt,
        duration=duration,
        decimate=decimate,
        rudder=math.radians(rudder_deg),
        fin_force=fin_force,
    )
    channels = {n: out.data[:, j] for j, n in enumerate(out.channels)}
    return SeawayRun(channels, rms_phi=out.rms_phi, rms_p=out.rms_p, k_wave_std=out.k_wave_std)
