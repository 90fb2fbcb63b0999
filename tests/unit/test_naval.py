"""Naval vessel (thesis §2.3-2.4): the Rust model against a numpy re-implementation of the
published equations written here from the specification and the bundled MSS parameters."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.signal as ss
from hypothesis import given
from hypothesis import strategies as st

import marine
from marine import naval

KN15 = 15 * 1852 / 3600


def _raw() -> dict[str, float]:
    text = resources.files("marine.data").joinpath("vessels/navalvessel_parameters.json").read_text()
    return {k.split(".", 1)[1]: float(v["value"]) for k, v in json.loads(text)["parameters"].items()}


P = _raw()


def np_mass() -> np.ndarray:
    m, xg, zg = P["m"], P["xG"], P["zG"]
    return np.array(
        [
            [m - P["Xudot"], 0, 0, 0],
            [0, m - P["Yvdot"], -(m * zg + P["Ypdot"]), m * xg - P["Yrdot"]],
            [0, -(m * zg + P["Kvdot"]), P["Ixx"] - P["Kpdot"], -P["Krdot"]],
            [0, m * xg - P["Nvdot"], -P["Npdot"], P["Izz"] - P["Nrdot"]],
        ]
    )


def np_forces(u: float, v: float, p: float, r: float, phi: float) -> np.ndarray:
    """Eqs (3.46)-(3.48) with the MSS surge terms and the §2.4 Coriolis signs (right-hand side)."""
    a = abs
    m, xg, zg = P["m"], P["xG"], P["zG"]
    X = P["Xuau"] * u * a(u) + P["Xvr"] * v * r + m * (v * r + xg * r**2 - zg * p * r)
    Y = (
        P["Yauv"] * a(u) * v
        + P["Yur"] * u * r
        + P["Yvav"] * v * a(v)
        + P["Yrar"] * r * a(r)
        + P["Yvar"] * v * a(r)
        + P["Yrav"] * r * a(v)
        + P["Ybauv"] * phi * a(u * v)
        + P["Ybaur"] * phi * a(u * r)
        + P["Ybuu"] * phi * u**2
        - m * u * r
    )
    K = (
        P["Kauv"] * a(u) * v
        + P["Kur"] * u * r
        + P["Kvav"] * v * a(v)
        + P["Krar"] * r * a(r)
        + P["Kvar"] * v * a(r)
        + P["Krav"] * r * a(v)
        + P["Kbauv"] * phi * a(u * v)
        + P["Kbaur"] * phi * a(u * r)
        + P["Kbuu"] * phi * u**2
        + P["Kaup"] * a(u) * p
        + P["Kpap"] * p * a(p)
        + P["Kp"] * p
        + P["Kbbb"] * phi**3
        - P["rho_water"] * P["g"] * P["disp"] * P["gm"] * phi
        + m * zg * u * r
    )
    N = (
        P["Nauv"] * a(u) * v
        + P["Naur"] * a(u) * r
        + P["Nrar"] * r * a(r)
        + P["Nrav"] * r * a(v)
        + P["Nbauv"] * phi * a(u * v)
        + P["Nbuar"] * phi * u * a(r)
        + P["Nbuau"] * phi * u * a(u)
        - m * xg * u * r
    )
    return np.array([X, Y, K, N])


def np_xdot(x: np.ndarray, tau: np.ndarray) -> np.ndarray:
    u, v, p, r, phi, psi = x
    nu_dot = np.linalg.solve(np_mass(), np_forces(u, v, p, r, phi) + tau)
    return np.concatenate([nu_dot, [p, r * np.cos(phi)]])


def np_reduced_a_b(U: float, z_r: float, x_r: float = -23.79) -> tuple[np.ndarray, np.ndarray]:
    """Linearised (v, p, r, phi) at u = U written from eqs (3.44)-(3.51), per unit rudder lift."""
    m, zg, xg = P["m"], P["zG"], P["xG"]
    rgv = P["rho_water"] * P["g"] * P["gm"] * P["disp"]
    F = np.array(
        [
            [P["Yauv"] * U, 0, P["Yur"] * U - m * U, P["Ybuu"] * U * U],
            [P["Kauv"] * U, P["Kaup"] * U + P["Kp"], P["Kur"] * U + m * zg * U, P["Kbuu"] * U * U - rgv],
            [P["Nauv"] * U, 0, P["Naur"] * U - m * xg * U, P["Nbuau"] * U * U],
        ]
    )
    M3inv = np.linalg.inv(np_mass()[1:, 1:])
    A = np.zeros((4, 4))
    A[:3] = M3inv @ F
    A[3, 1] = 1.0
    b = np.zeros(4)
    b[:3] = M3inv @ np.array([1.0, -z_r, x_r])
    return A, b


def invariant_zeros(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Finite invariant zeros of (A, b, c, 0) and their relative condition numbers.

    The zeros are the finite generalised eigenvalues of the Rosenbrock pencil
    ``[[A, b], [c, 0]] - s [[I, 0], [0, 0]]`` (scipy.linalg.eig, QZ: backward stable, unlike roots of
    an ss2tf numerator). ``b`` is scaled to ``|b| = |A|`` first (zeros do not depend on input
    scaling) so that a normwise perturbation of the pencil is a relative one of each block. The
    condition number of a simple eigenvalue with right/left eigenvectors x, y is
    ``|x| |y| (|P| + |s| |Q|) / (|s| |y^H Q x|)`` (Higham & Higham 1998); a seeded perturbation
    check below confirms it bounds the observed sensitivity.
    """
    n = A.shape[0]
    P = np.zeros((n + 1, n + 1))
    P[:n, :n] = A
    P[:n, n] = b * np.linalg.norm(A, 2) / np.linalg.norm(b)
    P[n, :n] = c
    Q = np.zeros_like(P)
    Q[:n, :n] = np.eye(n)
    w, vl, vr = sla.eig(P, Q, left=True, right=True, homogeneous_eigvals=True)
    finite = np.abs(w[1]) > 1e-12 * np.abs(w[0])
    s = w[0, finite] / w[1, finite]
    x, y = vr[:, finite], vl[:, finite]
    num = np.linalg.norm(x, axis=0) * np.linalg.norm(y, axis=0) * (np.linalg.norm(P, 2) + np.abs(s))
    kappa = num / (np.abs(s) * np.abs(np.einsum("ij,ik,kj->j", y.conj(), Q, x)))
    # perturbation check: 20 seeded relative perturbations of size 1e-10 move each zero by less
    # than kappa * 1e-10 (first-order bound; factor 2 for the second-order term)
    rng = np.random.default_rng(20131)
    for _ in range(20):
        E = rng.standard_normal(P.shape)
        E *= 1e-10 * np.linalg.norm(P, 2) / np.linalg.norm(E, 2)
        s2 = sla.eigvals(P + E, Q)
        s2 = s2[np.isfinite(s2)]
        moved = np.array([np.min(np.abs(s2 - z)) for z in s]) / np.abs(s)
        assert np.all(moved <= 2 * kappa * 1e-10), (moved, kappa)
    return s, kappa


states = st.tuples(
    st.floats(-12, 12),
    st.floats(-3, 3),
    st.floats(-0.5, 0.5),
    st.floats(-0.3, 0.3),
    st.floats(-0.6, 0.6),
    st.floats(-4, 4),
)


def test_bundled_parameters_equal_embedded_defaults() -> None:
    loaded = naval.load_parameters()
    defaults = naval.naval_default_params()
    for k, v in loaded.items():
        assert getattr(defaults, k) == pytest.approx(v, rel=1e-15, abs=0), k


def test_mass_matrix_against_json_and_positive_definite() -> None:
    vessel = naval.mss_vessel()
    M = vessel.mass_matrix()
    text = resources.files("marine.data").joinpath("vessels/navalvessel_parameters.json").read_text()
    M_json = np.array(json.loads(text)["derived_matrices"]["M_4x4_u_v_p_r"])
    np.testing.assert_allclose(M, M_json, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(M, np_mass(), rtol=1e-15)
    # not symmetric for these data (Kvdot != Ypdot); its symmetric part is positive definite,
    # so the kinetic energy x^T M x / 2 is positive
    assert np.all(np.linalg.eigvalsh(0.5 * (M + M.T)) > 0)
    assert not np.allclose(M, M.T)


@given(states, st.tuples(*[st.floats(-1e6, 1e6)] * 4))
def test_state_derivative_matches_numpy(x: tuple[float, ...], tau: tuple[float, ...]) -> None:
    vessel = naval.mss_vessel()
    xa, ta = np.array(x), np.array(tau)
    got = vessel.state_derivative(xa, ta)
    want = np_xdot(xa, ta)
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12)


def test_position_kinematics() -> None:
    vessel = naval.mss_vessel()
    x = np.array([7.0, 0.5, 0.01, 0.02, 0.1, 0.7, 10.0, -3.0])
    d = vessel.state_derivative(x, np.zeros(4))
    u, v, phi, psi = 7.0, 0.5, 0.1, 0.7
    # R = Rz(psi) Rx(phi) applied to [u, v, 0]
    assert d[6] == pytest.approx(u * np.cos(psi) - v * np.cos(phi) * np.sin(psi), rel=1e-14)
    assert d[7] == pytest.approx(u * np.sin(psi) + v * np.cos(phi) * np.cos(psi), rel=1e-14)


def test_zero_input_equilibria() -> None:
    vessel = naval.mss_vessel()
    assert np.all(vessel.state_derivative(np.zeros(6), np.zeros(4)) == 0.0)
    # straight course at U with the propeller balancing the resistance X = -Xuau U|U|
    U = 8.0
    tau = np.array([-P["Xuau"] * U * U, 0, 0, 0])
    np.testing.assert_allclose(vessel.state_derivative(np.array([U, 0, 0, 0, 0, 0.3]), tau), 0.0, atol=1e-15)


def test_roll_natural_frequency_and_poles_at_rest() -> None:
    # §2.2: sqrt(rho g Vol GM / (Ixx - Kpdot)) = 1.113546 rad/s from the bundled data
    w = np.sqrt(P["rho_water"] * P["g"] * P["disp"] * P["gm"] / (P["Ixx"] - P["Kpdot"]))
    assert w == pytest.approx(1.113546, abs=5e-7)
    assert naval.uncoupled_roll_frequency() == pytest.approx(1.113546, abs=5e-7)
    # the Rust linearisation at (almost) zero speed has the poles of the numpy model at U = 0;
    # the sway-roll coupling of M raises the roll frequency above the uncoupled 1.1135 rad/s
    A, _ = np_reduced_a_b(0.0, 2.97)
    tf = naval.mss_reduced(1e-9).input_to_roll(1)
    np.testing.assert_allclose(np.sort_complex(tf.poles), np.sort_complex(np.linalg.eigvals(A)), atol=1e-7)
    wn = np.abs(tf.poles[np.argmax(tf.poles.imag)])
    assert wn > w


def test_free_roll_decay_frequency_at_rest() -> None:
    """Small free roll decay at U = 0 oscillates at the linearised roll frequency."""
    vessel = naval.mss_vessel()
    h, n = 0.01, 6000
    x0 = np.array([0, 0, 0, 0, np.radians(2.0), 0, 0, 0])
    traj = vessel.simulate(x0, h, n)
    phi = traj[:, 4]
    t = np.arange(n + 1) * h
    up = np.where((phi[:-1] < 0) & (phi[1:] >= 0))[0]
    tz = t[up] - phi[up] * h / (phi[up + 1] - phi[up])
    period = np.mean(np.diff(tz))
    A, _ = np_reduced_a_b(0.0, 2.97)
    ev = np.linalg.eigvals(A)
    wd = ev[np.argmax(ev.imag)].imag
    assert 2 * np.pi / period == pytest.approx(wd, rel=5e-3)


def test_linearisation_matches_spec_numbers_at_15kn() -> None:
    tf = naval.mss_reduced(KN15).input_to_roll(0)
    p = np.sort_complex(tf.poles)
    np.testing.assert_allclose(p.real, [-0.42524852807580044, -0.1071, -0.1071, -0.04014966266374291], atol=1e-4)
    np.testing.assert_allclose(sorted(p.imag), [-1.1384, 0, 0, 1.1384], atol=1e-4)
    mode = tf.oscillatory_mode()
    assert mode is not None
    w, z = mode.wn, mode.zeta
    assert w == pytest.approx(1.1434412851013496, rel=1e-9)
    assert z == pytest.approx(0.09363033807563921, rel=1e-9)


@pytest.mark.parametrize(
    ("z_r", "q1", "tol"), [(1.0, 0.69, 5e-3), (2.0, 0.30, 6e-3), (2.5, 0.2276, 1e-4), (2.97, 0.1794, 2e-4)]
)
def test_rhp_zero_versus_rudder_depth(z_r: float, q1: float, tol: float) -> None:
    table = naval.rhp_zero_table([KN15], [z_r])
    # spec values are rounded to 2-4 digits (and z_r = 2.97 m is itself rounded)
    assert table.q1[0, 0] == pytest.approx(q1, abs=tol)
    # independent: invariant zeros of the numpy state space from its Rosenbrock pencil
    A, b = np_reduced_a_b(KN15, z_r)
    zeros, kappa = invariant_zeros(A, b, np.array([0, 0, 0, 1.0]))
    k = int(np.argmax(np.where(zeros.real > 0, zeros.real, -np.inf)))
    rhp = zeros[k].real
    assert abs(zeros[k].imag) <= 1e-12 * abs(zeros[k])
    # Tolerance from the reference's conditioning: numpy and Rust build A and b through different
    # solves with the mass matrix, so their data differ by ~cond(M) eps (cond(M) ~ 120); the zero
    # moves by its relative condition number kappa (75 at z_r = 1 m to 140 at 2.97 m) times that.
    # Factor 100 for Rust's own path (Faddeev-LeVerrier numerator, companion roots): rel ~ 3e-10.
    # (The old ss2tf reference cancelled to a spurious 1e-15 leading coefficient, off by 1.5e-8.)
    cond_m = float(np.linalg.cond(np_mass()[1:, 1:]))
    assert table.q1[0, 0] == pytest.approx(rhp, rel=100 * kappa[k] * cond_m * np.finfo(float).eps)


def test_rudder_roll_tf_helper() -> None:
    tf = naval.rudder_roll_tf(KN15, z_r=2.5)
    assert tf.rhp_zero() == pytest.approx(0.2276, abs=1e-4)
    # scipy evaluates the same rational function from num/den
    w = np.array([0.3, 1.1, 3.0])
    _, h = ss.freqs(tf.num, tf.den, worN=w)
    np.testing.assert_allclose(h, [tf.eval(float(x)) for x in w], rtol=1e-10)


def test_lhp_zero_q2_and_gain() -> None:
    table = naval.rhp_zero_table([KN15], [2.97])
    assert table.q2[0, 0] == pytest.approx(0.336, abs=2e-3)
    model = naval.mss_reduced(KN15)
    tf = model.input_to_roll(0)
    A, b = np_reduced_a_b(KN15, 2.97)
    kr = 0.5 * P["rho_water"] * KN15**2 * 1.5 * np.degrees(0.054)
    c = np.array([0, 0, 0, 1.0])
    # high-frequency gain c A b (relative degree 2) and DC gain -c A^-1 b, times the lift gain
    assert tf.gain == pytest.approx(kr * c @ A @ b, rel=1e-10)
    assert tf.dc_gain == pytest.approx(-kr * c @ np.linalg.solve(A, b), rel=1e-10)
    w = 0.7
    want = kr * c @ np.linalg.solve(1j * w * np.eye(4) - A, b)
    assert tf.eval(w) == pytest.approx(want, rel=1e-10)


def test_rhp_zero_decreases_with_depth_and_varies_with_speed() -> None:
    table = naval.rhp_zero_table([5.0, KN15, 10.0], [1.5, 2.0, 2.5, 3.0])
    assert np.all(np.diff(table.q1, axis=1) < 0)
    assert np.all(np.isfinite(table.q1))


def test_reduced_f_g_against_numpy() -> None:
    U = 7.0
    model = naval.mss_reduced(U)
    x = np.array([0.4, -0.03, 0.015, 0.08, 0.1])
    v, p, r, phi, _ = x
    rhs = np_forces(U, v, p, r, phi)[1:]
    want = np.concatenate([np.linalg.solve(np_mass()[1:, 1:], rhs), [p, r * np.cos(phi)]])
    np.testing.assert_allclose(model.f(x), want, rtol=1e-12, atol=1e-15)
    kr = 0.5 * P["rho_water"] * U**2 * 1.5 * np.degrees(0.054)
    fins = model.fins
    Tcs = np.array(
        [[kr, np.sin(fins.tilt)], [-2.97 * kr, 2 * fins.r_fins], [-23.79 * kr, fins.x_fins * np.sin(fins.tilt)]]
    )
    g = model.g()
    np.testing.assert_allclose(g[:3], np.linalg.solve(np_mass()[1:, 1:], Tcs), rtol=1e-12)
    np.testing.assert_array_equal(g[3:], 0.0)
    # affine structure: derivative = f + g (u + w)
    u, w = np.array([0.1, 2e4]), np.array([-0.02, 1e3])
    np.testing.assert_allclose(model.derivative(x, u, w), model.f(x) + g @ (u + w), rtol=1e-14)


# v and r at least 1e-3 from zero (the |u v| and |u r| terms are not differentiable there), drawn so
# rather than filtered: hypothesis 6.100 (the oldest allowed) tries 0.0 so often that a filter fails
# its health check
_AWAY_FROM_ZERO = st.floats(1e-3, 0.5) | st.floats(-0.5, -1e-3)


@given(st.tuples(_AWAY_FROM_ZERO, st.floats(-0.5, 0.5), _AWAY_FROM_ZERO, st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)))
def test_jacobian_against_central_differences(xt: tuple[float, ...]) -> None:
    model = naval.mss_reduced(7.0, fins=naval.FinGeometry(tilt=0.3))
    x = np.array(xt)
    J = model.jacobian_f(x)
    eps = 1e-6
    Jn = np.column_stack([(model.f(x + eps * e) - model.f(x - eps * e)) / (2 * eps) for e in np.eye(5)])
    np.testing.assert_allclose(J, Jn, rtol=1e-5, atol=1e-9)


def test_linearise_state_space() -> None:
    model = naval.mss_reduced(KN15)
    ss = model.linearise()
    A, B, C, D = ss.A, ss.B, ss.C, ss.D
    A4, b4 = np_reduced_a_b(KN15, 2.97)
    kr = 0.5 * P["rho_water"] * KN15**2 * 1.5 * np.degrees(0.054)
    np.testing.assert_allclose(A[:4, :4], A4, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(A[4], [0, 0, 1, 0, 0], atol=0)
    np.testing.assert_allclose(B[:4, 0], kr * b4, rtol=1e-12)
    np.testing.assert_array_equal(C, [[0, 0, 0, 1, 0], [0, 0, 0, 0, 1]])
    np.testing.assert_array_equal(D, 0.0)


def test_steady_turn_signs() -> None:
    """Constant rudder at 15 kn: a positive rudder angle (positive sway force at the stern)
    turns the ship to port (r < 0); the steady heel is then to starboard (phi > 0, outward),
    after an initial inward heel."""
    vessel = naval.mss_vessel()
    U = KN15
    h, n = 0.05, 8000
    tau = np.tile([-P["Xuau"] * U * U, 0, 0, 0], (n, 1))
    delta = np.full(n, np.radians(10.0))
    traj = vessel.simulate(np.array([U, 0, 0, 0, 0, 0, 0, 0]), h, n, tau=tau, delta=delta)
    u, v, p, r, phi = traj[-1, :5]
    # steady state reached
    np.testing.assert_allclose(traj[-200:, 3], r, rtol=1e-4)
    assert r < 0
    assert phi > 0
    # centripetal acceleration u r points to port; the outward heel is to starboard
    assert u * r < 0
    # heading decreases
    assert traj[-1, 5] < traj[0, 5]
    # non-minimum phase (RHP zero q1): the first roll response is inward (to port), the lift
    # acting below the CG
    assert traj[: int(5.0 / h), 4].min() < -np.radians(0.5)


def test_restoring_options() -> None:
    lin = naval.NavalVessel(restoring="linear")
    ws = naval.NavalVessel(restoring="wall_sided")
    phi = 0.3
    k_lin = lin.hydrodynamic_forces(np.zeros(4), phi)[2]
    k_ws = ws.hydrodynamic_forces(np.zeros(4), phi)[2]
    rgv = P["rho_water"] * P["g"] * P["disp"]
    assert k_lin == pytest.approx(P["Kbbb"] * phi**3 - rgv * P["gm"] * phi, rel=1e-13)
    gz = np.sin(phi) * (P["gm"] + 0.5 * P["bm"] * np.tan(phi) ** 2)
    assert k_ws == pytest.approx(P["Kbbb"] * phi**3 - rgv * gz, rel=1e-13)
    tab = naval.NavalVessel(restoring="table", gz_phi=np.array([0.0, 0.2, 0.5]), gz=np.array([0.0, 0.2, 0.4]))
    k_tab = tab.hydrodynamic_forces(np.zeros(4), -0.3)[2]
    gz_tab = -(0.2 + (0.4 - 0.2) / 0.3 * 0.1)
    assert k_tab == pytest.approx(P["Kbbb"] * (-0.3) ** 3 - rgv * gz_tab, rel=1e-13)


def test_bad_parameters_are_config_errors() -> None:
    with pytest.raises(marine.ConfigError, match="naval.m"):
        naval.NavalVessel(params={"m": -1.0})
    with pytest.raises(marine.ConfigError, match="parameter name"):
        naval.NavalVessel(params={"Yfoo": 1.0})
    with pytest.raises(marine.ConfigError, match="Ixx - Kpdot"):
        naval.NavalVessel(params={"Kpdot": 3e6})
    with pytest.raises(marine.ConfigError, match="restoring"):
        naval.NavalVessel(restoring="cubic")
    with pytest.raises(marine.ConfigError, match="speed"):
        naval.ReducedModel(-1.0)
    with pytest.raises(marine.ConfigError, match="x"):
        naval.mss_vessel().state_derivative(np.zeros(5), np.zeros(4))
    with pytest.raises(marine.ConfigError):
        naval.RudderGeometry(area=0.0)


def test_divergent_simulation_is_numerical_error() -> None:
    vessel = naval.mss_vessel()
    with pytest.raises(marine.NumericalError, match="non-finite"):
        vessel.simulate(np.array([1e150, 0, 0, 0, 0, 0, 0, 0]), 10.0, 50)


@pytest.mark.parametrize("n_steps", [2**63, 100_000_001, 2**26])
def test_a_step_count_beyond_the_caps_is_refused_before_allocating(n_steps: int) -> None:
    # 2**63 once overflowed the input buffer's size (a Rust panic); 1e8 + 1 is one above MAX_STEPS;
    # 2**26 steps x 8 states is above MAX_ELEMENTS (2**26)
    with pytest.raises(marine.ConfigError, match=r"^n_steps: "):
        naval.mss_vessel().simulate(np.zeros(8), 0.1, n_steps)
    with pytest.raises(marine.ConfigError, match=r"^n_steps: "):
        naval.ReducedModel(5.0).simulate(np.zeros(5), 0.1, n_steps)


def test_seaway_run_wave_moment_matches_the_mpm_slope_spectrum() -> None:
    """k_wave std = rho g Vol GM_t sin(chi) sqrt(sum S_slope(w_i) dw) (eqs 3.12-3.16), numpy reference."""
    from marine.naval import load_parameters, seaway_run

    hs, t1, chi_deg, n = 2.5, 7.5, 60.0, 200
    r = seaway_run(hs=hs, t1=t1, encounter_deg=chi_deg, n_components=n, duration=200.0, decimate=10, seed=3)
    p = load_parameters()
    w = np.linspace(0.2, 3.0, n)
    dw = w[1] - w[0]
    s = 172.75 * hs**2 / t1**4 / w**5 * np.exp(-691.0 / t1**4 / w**4)  # MPM, eq 2.7
    s_slope = w**4 / 9.81**2 * s
    c = p["rho_water"] * p["g"] * p["disp"] * p["gm"] * np.sin(np.radians(chi_deg))
    assert r.k_wave_std == pytest.approx(c * np.sqrt(np.sum(s_slope * dw)), rel=1e-3)
    t = r.channels["t"]
    assert t[0] == 0.0 and np.allclose(np.diff(t), 0.1, rtol=0, atol=1e-9)
    # the recorded moment's spread approaches its spectral std over 200 s
    assert np.std(r.channels["k_wave"]) == pytest.approx(r.k_wave_std, rel=0.2)
    # roll responds, surge stays near the set speed (constant thrust, small coupling)
    assert 0.0 < r.rms_phi < 0.5
    assert np.all(np.abs(r.channels["u"] - 7.0) < 0.3)
    again = seaway_run(hs=hs, t1=t1, encounter_deg=chi_deg, n_components=n, duration=200.0, decimate=10, seed=3)
    assert np.array_equal(again.channels["phi"], r.channels["phi"])


@pytest.mark.parametrize(("kw", "field"), [({"hs": -1.0}, "hs"), ({"decimate": 0}, "decimate"), ({"dt": 0.0}, "h")])
def test_seaway_run_bad_input_names_the_field(kw: dict[str, float], field: str) -> None:
    from marine import ConfigError
    from marine.naval import seaway_run

    with pytest.raises(ConfigError, match=field):
        seaway_run(duration=10.0, **kw)  # type: ignore[arg-type]
