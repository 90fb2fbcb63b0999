"""Your own vessel from hydrodynamic data: a frequency-domain database for a 100 m x 20 m x 5 m box
barge (added mass A(w) and radiation damping B(w) of a heave kernel
K(s) = c s / (s^2 + 2 zeta w_r s + w_r^2), Kramers-Kronig consistent by construction; restoring;
rigid-body mass) checked into a HydroData, its fluid memory fitted, a 6-DOF Cummins vessel built,
and a free heave decay from 0.5 m: the period of the decay beside the undamped natural period
2 pi / w_n with w_n = sqrt(C33 / (m + A33(w_n))). Then the same path from a real BEM file: the
Capytaine box barge bundled with marine.

Run: ``python examples/python/hydro.py``. Rust twin: ``examples/rust/hydro.rs``.
"""

from __future__ import annotations

import math

import numpy as np

from marine._core.hydro import CumminsVessel, FluidMemory, HydroData, rigid_body_mass_matrix
from marine.hydro.vessel import load_hydro, natural_periods

RHO, G = 1025.0, 9.81
L, B, T = 100.0, 20.0, 5.0
MASS = RHO * L * B * T  # kg, floating at draught T
C_KERNEL, W_R, ZETA_R = 4.0e6, 1.0, 0.6  # heave radiation kernel: N s/m, rad/s, -


def database() -> HydroData:
    omega = np.linspace(0.05, 4.0, 80)  # rad/s
    heading = np.array([0.0])  # rad, waves from ahead
    a_inf = np.diag([0.05 * MASS, 0.3 * MASS, 0.8 * MASS, 0.1 * MASS * B**2 / 12, 0.05 * MASS * L**2 / 12, 0.05 * MASS])
    s = 1j * omega
    k = C_KERNEL * s / (s * s + 2 * ZETA_R * W_R * s + W_R**2)  # K(i w)
    added_mass = np.repeat(a_inf[None], len(omega), axis=0)
    damping = np.zeros_like(added_mass)
    added_mass[:, 2, 2] += k.imag / omega  # A(w) = A_inf + Im K(i w) / w
    damping[:, 2, 2] = k.real  # B(w) = Re K(i w)
    c = np.zeros((6, 6))
    c[2, 2] = RHO * G * L * B  # N/m
    c[3, 3] = MASS * G * 2.0  # N m/rad, GM_T = 2 m
    c[4, 4] = MASS * G * 150.0  # N m/rad, GM_L = 150 m
    inertia = np.diag([MASS * (0.35 * B) ** 2, MASS * (0.25 * L) ** 2, MASS * (0.26 * L) ** 2])
    m_rb = rigid_body_mass_matrix(MASS, np.zeros(3), inertia)
    zero = np.zeros((len(omega), len(heading), 6))  # no wave excitation in a free decay
    return HydroData(omega, heading, added_mass, damping, a_inf, c, m_rb, zero, zero, rho=RHO, g=G)


def heave_period(t: np.ndarray, z: np.ndarray) -> float:
    """Mean period between the upward zero crossings of z(t), linearly interpolated, s."""
    i = np.flatnonzero((z[:-1] < 0.0) & (z[1:] >= 0.0))
    tc = t[i] - z[i] * (t[i + 1] - t[i]) / (z[i + 1] - z[i])
    return float(np.mean(np.diff(tc)))


def main() -> None:
    data = database()
    memory = FluidMemory(data)
    vessel = CumminsVessel(data, memory)
    w_n = data.natural_frequency(2)
    assert w_n is not None
    run = vessel.simulate(np.array([0, 0, 0.5, 0, 0, 0.0]), np.zeros(6), 0.05, 2400)  # 120 s
    z = run.eta[:, 2]
    print(f"fluid memory: {memory.n_states} states, largest pole real part {memory.max_pole_real_part:.3f} 1/s")
    print(f"heave: natural period {2 * math.pi / w_n:.3f} s, decay period {heave_period(run.t, z):.3f} s")
    print(f"heave amplitude after 60 s: {np.max(np.abs(z[run.t >= 60.0])):.4f} m (from 0.5 m)")
    # the bundled Capytaine barge (20 m x 8 m, 2 m draught): its coarse mesh leaves the radiation
    # damping couplings asymmetric by up to 15 %, so the check is widened (the scenarios do the same)
    barge = load_hydro("box_barge", symmetry_tol=0.2)
    for dof, (_, period, _) in natural_periods(barge).items():
        print(f"bundled Capytaine box barge, {barge.dof_names[dof]}: natural period {period:.2f} s")
    # and its fluid memory to 7 % of max|K| (the passive fit of this mesh reaches 6.2 % in sway-roll)
    b_vessel = CumminsVessel(barge, FluidMemory(barge, tol=0.07))
    b_run = b_vessel.simulate(np.array([0, 0, 0.2, 0, 0, 0.0]), np.zeros(6), 0.05, 1200)
    print(f"  its heave decay from 0.2 m: period {heave_period(b_run.t, b_run.eta[:, 2]):.2f} s")


if __name__ == "__main__":
    main()
