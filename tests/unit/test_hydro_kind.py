"""Kind ``hydro``: the imported vessel in 6 DOF in a scenario (``marine run``).

Independent values:

* a current on a moored vessel: the steady offset is the static balance
  ``k x = D_l v_c + D_q |v_c| v_c`` per horizontal DOF (no Coriolis; the radiation kernel has
  ``K(0) = 0``, so the fluid memory carries no steady load);
* the time mean of Newman's drift force of a long seeded run against the frequency-domain mean
  drift ``2 int S D dw``, within ``4 sqrt(sigma_T^2 + sigma_N^2)``: ``sigma_T^2 = 8 pi int (S D)^2 dw / T`` is the
  variance of the time mean of the difference-frequency terms over the run length ``T`` (random
  phases, ``|c_k|^2 = 2 S D dw``, ``int sinc^2(mu T / 2) dmu = 2 pi / T``), and
  ``sigma_N^2 = d^3 int f'^2 dw / 12`` the variance of the random-in-band sum of ``f = 2 S D``
  (one frequency uniform in each band of width ``d``: unbiased);
* motion-RAO superposition of one regular component against the RAO solved here with numpy from
  the database (linear in frequency), and the Cummins force path's steady state against it.
"""

from __future__ import annotations

import copy
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest

from marine import _core
from marine.errors import ConfigError
from marine.hydro import read_capytaine, write_wamit
from marine.hydro.barge import mass_properties
from marine.hydro.runner import build, validate_scenario
from marine.kinds import KINDS
from marine.runners import resolve_scenario, run_scenario

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
SYM = 0.2
SCENARIO = resolve_scenario("hydro_barge_seakeeping")


def _scenario() -> dict[str, Any]:
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["vessel"]["hydro"] = str(BARGE)
    return d


def _write(d: dict[str, Any], path: Path) -> Path:
    lines = []
    for k, v in d.items():
        if not isinstance(v, dict):
            lines.append(f"{k} = {_toml(v)}")
    for k, v in d.items():
        if isinstance(v, dict):
            lines.append(f"[{k}]")
            lines += [f"{kk} = {_toml(vv)}" for kk, vv in v.items()]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _toml(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\") + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    return repr(v)


def _drift(w: np.ndarray) -> np.ndarray:
    """D(w) per m^2 (6 DOFs), one sign over the band in surge and sway."""
    return np.stack([800.0 * w**2, -2500.0 * w, 0 * w, 0 * w, 0 * w, 4000.0 * (w - 1.0)], axis=-1)


def _with_drift(tmp: Path) -> Path:
    """The bundled barge with the drift coefficients of :func:`_drift`, as a WAMIT set (stem)."""
    src = read_capytaine(BARGE, symmetry_tol=SYM)
    w = np.asarray(src.omega)
    nh = len(src.heading)
    re, im = src.excitation
    data = _core.hydro.HydroData(
        src.omega, src.heading, src.added_mass, src.damping, src.added_mass_inf, src.hydrostatic, src.m_rb,
        re, im, drift=np.repeat(_drift(w)[:, None, :], nh, axis=1), rho=src.rho, g=src.g,
        reference_point=src.reference_point, symmetry_tol=SYM,
    )  # fmt: skip
    stem = tmp / "barge_drift"
    write_wamit(data, stem)
    return stem


def _mass_keys() -> dict[str, Any]:
    m, cg, inertia = mass_properties()
    return {
        "mass": m,
        "cog": [cg[0], -cg[1], -cg[2]],
        "radii_of_gyration": [math.sqrt(i / m) for i in inertia],
    }


def test_the_kind_is_registered_and_its_bundled_file_runs(tmp_path: Path) -> None:
    assert "hydro" in KINDS
    d = _scenario()
    d["run"]["duration"] = 60.0
    res = run_scenario(str(_write(d, tmp_path / "s.toml")), tmp_path / "out")
    names = {f.name for f in res.files}
    assert {"timeseries.parquet", "timeseries.csv", "summary.md", "timeseries.png"} <= names
    tab = pq.read_table(tmp_path / "out" / "timeseries.parquet")
    assert tab.column_names[:7] == ["t", "x", "y", "z", "phi", "theta", "psi"]
    assert tab.num_rows == 60.0 / d["run"]["dt"] / d["run"]["decimate"] + 1
    text = (tmp_path / "out" / "summary.md").read_text()
    # the bundled barge has no drift coefficients: zero, and said so
    assert "no mean-drift coefficients" in text
    assert res.summary["drift_x_mean"] == 0.0
    # the coupled fluid memory is used (sway-roll, surge-pitch)
    assert "sway-roll" in text.lower() and "surge-pitch" in text.lower()
    assert np.isfinite(list(res.summary.values())).all()
    assert res.summary["std_heave"] > 0


def test_moored_vessel_in_a_current_settles_at_the_static_balance(tmp_path: Path) -> None:
    d = _scenario()
    d["run"].update(duration=900.0, dt=0.1, decimate=10)
    d["wave"] = {"spectrum": "none"}
    d["wind"] = {"speed": 0.0}
    d["vessel"].update(
        coriolis=False,
        damping=[8.0e4, 1.2e5, 0.0, 2.0e5, 0.0, 4.0e6],
        quadratic_damping=[8.0e3, 2.0e4, 0.0, 0.0, 0.0, 0.0],
        mooring=[2.0e3, 5.0e3, 2.0e5],
    )
    d["current"] = {"speed": 0.4, "direction_deg": 30.0}
    run_scenario(str(_write(d, tmp_path / "s.toml")), tmp_path / "out")
    tab = pq.read_table(tmp_path / "out" / "timeseries.parquet").to_pandas()
    vc = 0.4 * np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0))])
    dl = np.array([8.0e4, 1.2e5])
    dq = np.array([8.0e3, 2.0e4])
    k = np.array([2.0e3, 5.0e3])
    want = (dl * vc + dq * np.abs(vc) * vc) / k
    got = np.array([tab["x"].iloc[-1], tab["y"].iloc[-1]])
    # surge/sway damping ratio >= 0.7 and 900 s >> 2 pi / w_n (~90 s): the transient is below 1e-4
    np.testing.assert_allclose(got, want, rtol=1e-3)


def test_time_mean_drift_of_a_long_run_is_the_spectral_integral(tmp_path: Path) -> None:
    stem = _with_drift(tmp_path)
    hs, tp, band, n, duration = 2.0, 8.0, (0.3, 2.0), 300, 100000.0
    d = _scenario()
    d["vessel"] = {"hydro": str(stem), "symmetry_tol": SYM, **_mass_keys(),
                   "damping": [5e4, 8e4, 0.0, 2e5, 0.0, 4e6], "mooring": [2e3, 5e3, 2e5]}  # fmt: skip
    d["run"] = {"duration": duration, "dt": 0.25, "control_dt": 0.25, "seed": 7, "decimate": 8}
    d["wave"] = {"spectrum": "jonswap", "hs": hs, "tp": tp, "gamma": 3.3, "direction_deg": 180.0,
                 "n_components": n, "omega_min": band[0], "omega_max": band[1]}  # fmt: skip
    d["wave_loads"] = {"drift": "newman", "response": "force"}
    d["wind"] = {"speed": 0.0}
    d["current"] = {"speed": 0.0}
    path = _write(d, tmp_path / "s.toml")
    res = run_scenario(str(path), tmp_path / "out")
    # independent frequency-domain value: the scenario's spectrum, the analytic D, a fine trapezoid
    spec = build(validate_scenario(d), None, str(path)).spectrum
    wg = np.linspace(*band, 200001)
    sg = np.asarray(spec(wg))
    for dof, key in ((0, "x"), (1, "y")):
        f = 2.0 * sg * _drift(wg)[:, dof]
        integral = float(np.trapezoid(f, wg))
        sigma = math.sqrt(8.0 * math.pi * float(np.trapezoid((sg * _drift(wg)[:, dof]) ** 2, wg)) / duration)
        # random-in-band: unbiased (w_k uniform in its band), variance <= d^3 int f'^2 dw / 12
        dw = (band[1] - band[0]) / n
        sigma_n = math.sqrt(dw**3 * float(np.trapezoid(np.gradient(f, wg) ** 2, wg)) / 12.0)
        tol = 4.0 * math.hypot(sigma, sigma_n)
        got = res.summary[f"drift_{key}_mean"]
        assert abs(got - integral) <= tol, (key, got, integral, sigma, sigma_n)
        # the run's own frequency-domain value: the same integral of D linear between the data's points
        w_data = np.asarray(read_capytaine(BARGE, symmetry_tol=SYM).omega)
        d_lin = np.interp(wg, w_data, _drift(w_data)[:, dof])
        assert res.summary[f"drift_{key}_spectral"] == pytest.approx(float(np.trapezoid(2 * sg * d_lin, wg)), rel=1e-6)
        assert tol < 0.15 * abs(integral)  # the check has teeth


def _rao_numpy(data: _core.hydro.HydroData, w: float, ih: int, d_lin: np.ndarray, k: np.ndarray) -> np.ndarray:
    """RAO per m amplitude at ``w`` (linear in frequency between the data's points), heading index ``ih``."""
    om = np.asarray(data.omega)
    a = np.array([[np.interp(w, om, np.asarray(data.added_mass)[:, i, j]) for j in range(6)] for i in range(6)])
    b = np.array([[np.interp(w, om, np.asarray(data.damping)[:, i, j]) for j in range(6)] for i in range(6)])
    re, im = (np.asarray(x)[:, ih, :] for x in data.excitation)
    f = np.array([np.interp(w, om, re[:, i]) + 1j * np.interp(w, om, im[:, i]) for i in range(6)])
    z = -(w**2) * (np.asarray(data.m_rb) + a) + 1j * w * (b + d_lin) + np.asarray(data.hydrostatic) + k
    return np.linalg.solve(z, f)


def _harmonic(t: np.ndarray, x: np.ndarray, w: float) -> complex:
    """Complex amplitude X of x = Re(X e^{iwt}) + c0 + c1 t by least squares."""
    m = np.stack([np.ones_like(t), t - t[0], np.cos(w * t), np.sin(w * t)], axis=1)
    s = np.linalg.lstsq(m, x, rcond=None)[0]
    return complex(s[2], -s[3])


def test_motion_rao_path_equals_the_rao_and_agrees_with_the_force_path(tmp_path: Path) -> None:
    data = read_capytaine(BARGE, symmetry_tol=SYM)
    heading = np.asarray(data.heading)
    ih = 2  # a heading of the database: no heading interpolation in either path
    w = 0.83  # between two grid frequencies
    damping = [5e4, 8e4, 0.0, 3e5, 0.0, 4e6]
    mooring = [2e3, 5e3, 2e5]
    d_lin = np.diag(damping)
    k = np.zeros((6, 6))
    k[0, 0], k[1, 1], k[5, 5] = mooring
    want = _rao_numpy(data, w, ih, d_lin, k)
    base = _scenario()
    base["vessel"].update(damping=damping, mooring=mooring, quadratic_damping=[0.0] * 6)
    base["wind"] = {"speed": 0.0}
    base["current"] = {"speed": 0.0}
    base["wave"] = {"spectrum": "jonswap", "hs": 0.002, "tp": 2 * math.pi / w, "n_components": 1,
                    "omega_min": w - 1e-9, "omega_max": w + 1e-9,
                    "direction_deg": math.degrees(float(heading[ih]))}  # fmt: skip
    base["wave_loads"] = {"drift": "none"}
    period = 2 * math.pi / w
    base["run"] = {"duration": 600.0, "dt": period / 100, "control_dt": period / 100, "seed": 3, "decimate": 1}
    out = {}
    for resp in ("motion_rao", "force"):
        d = copy.deepcopy(base)
        d["wave_loads"]["response"] = resp
        run_scenario(str(_write(d, tmp_path / f"{resp}.toml")), tmp_path / resp)
        out[resp] = pq.read_table(tmp_path / resp / "timeseries.parquet").to_pandas()
    field = build(validate_scenario(base), None, None).field  # the run's seeded component
    a, phase, wk = float(field.amplitude[0]), float(field.phase[0]), float(field.omega[0])
    cols = ["x", "y", "z", "phi", "theta", "psi"]
    t = out["motion_rao"]["t"].to_numpy()
    scale_t, scale_r = np.abs(want[:3]).max(), np.abs(want[3:]).max()
    for dof, c in enumerate(cols):
        expect = np.real(a * want[dof] * np.exp(1j * (wk * t + phase)))
        got = out["motion_rao"][c].to_numpy()
        # superposition: exactly the RAO (round-off of the 6x6 solve and the phase at t ~ 600 s)
        np.testing.assert_allclose(got, expect, rtol=0, atol=1e-9 * a * (scale_t if dof < 3 else scale_r))
        # the Cummins force path in the steady state (last 8 periods) within the 2 %
        tf = out["force"]["t"].to_numpy()
        sel = tf >= tf[-1] - 8 * period
        x_f = _harmonic(tf[sel], out["force"][c].to_numpy()[sel], wk) / a * np.exp(-1j * phase)
        ref = max(abs(want[dof]), 1e-3 * (scale_t if dof < 3 else scale_r))
        assert abs(x_f - want[dof]) / ref < 0.02, (c, x_f, want[dof])


def test_scenario_errors_name_the_key() -> None:
    d = _scenario()
    d["wind"] = {"speed": 5.0, "coefficients": "isherwood"}
    with pytest.raises(ConfigError, match="wind.coefficients"):
        validate_scenario(d)
    d = _scenario()
    del d["vessel"]["wind_areas"]
    with pytest.raises(ConfigError, match="wind_areas"):
        validate_scenario(d)


# --- motion RAOs of a WAMIT .4 file (``[wave_loads] motion_rao_source = "file"``) ---------------
#
# Independent source: Capytaine's own RAO solve ``capytaine.post_pro.rao`` of the bundled barge's
# dataset ((-w^2 (M + A) - i w B + C) x = F, its exp(-i w t) convention, z up), written as a WAMIT
# ``.4`` with Capytaine's own WAMIT line formatter (conjugates to exp(+i w t); PER, BETA towards in
# degrees, MOD, PHA, RE, IM; Capytaine 3.0's ``export_to_wamit`` writes no ``.4``). The formatter
# prints RE and IM as ``%12.6e`` (7 significant digits: each within 5e-7 of its own magnitude) and PER
# as ``%12.6e`` (the file's frequency nodes within 5e-7 relative of the data's).

RAO_DIGITS = 5e-7


def _capytaine_rao_file(path: Path, ulen: float) -> None:
    """The ``.4`` of Capytaine's RAO of the bundled barge, non-dimensionalised with ``ulen``."""
    pytest.importorskip("capytaine")
    import xarray as xr
    from capytaine.io.wamit import _format_excitation_line
    from capytaine.io.xarray import merge_complex_values
    from capytaine.post_pro.rao import rao

    with xr.open_dataset(BARGE) as src:
        ds = merge_complex_values(src.load())
    ds = ds.sel(omega=ds.omega.values[np.isfinite(ds.omega.values) & (ds.omega.values > 0)])
    dofs = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    x = rao(ds).transpose("omega", "wave_direction", "radiating_dof").sel(radiating_dof=dofs)
    lines = []
    for a, w in enumerate(ds.omega.values):
        for b, beta in enumerate(ds.wave_direction.values):
            for i in range(6):
                xi = complex(x.values[a, b, i]) * ulen ** (1 if i >= 3 else 0)
                lines.append(_format_excitation_line(2 * np.pi / w, float(np.degrees(beta)), i + 1, xi))
    path.write_text("".join(lines))


def test_wamit_rao_file_of_capytaine_equals_the_solved_rao(tmp_path: Path) -> None:
    from marine.hydro.wamit import read_wamit_rao

    ulen = 20.0  # ULEN = the barge's length: rotations are scaled by 1 / L on reading
    _capytaine_rao_file(tmp_path / "b.4", ulen)
    w_f, th_f, x_f = read_wamit_rao(tmp_path / "b.4", ulen=ulen)
    data = read_capytaine(BARGE, symmetry_tol=SYM)
    w, th = np.asarray(data.omega), np.asarray(data.heading)
    np.testing.assert_allclose(w_f, w, rtol=RAO_DIGITS)  # PER printed to 7 digits
    rr, ri = data.motion_rao()
    want = np.asarray(rr) + 1j * np.asarray(ri)
    # the file's headings ("from", sorted) against the data's: BETA printed to 1e-6 deg
    idx = [int(np.argmin(np.abs(np.angle(np.exp(1j * (th_f - h)))))) for h in th]
    np.testing.assert_allclose(th_f[idx], th, atol=1e-7)
    got = x_f[:, idx, :]
    # each printed part within 5e-7 of itself; 1e-9 of the DOF's largest value for the two solves
    scale = np.abs(want).max(axis=(0, 1))
    bound = RAO_DIGITS * (np.abs(want.real) + np.abs(want.imag)) + 1e-9 * scale
    assert np.all(np.abs(got - want) <= bound), np.max(np.abs(got - want) / bound)
    # sign and phase: a free-floating body follows long waves, heave -> 1 up (z down: -1) with zero
    # phase, within the inertia and draught terms w^2 (M33 + A33) / C33 + k T of the lowest frequency
    w0 = w[0]
    m33 = float(data.m_rb[2, 2] + np.asarray(data.added_mass)[0, 2, 2])
    long_wave = w0**2 * m33 / data.hydrostatic[2, 2] + w0**2 / data.g * 2.0
    raw = [r.split() for r in (tmp_path / "b.4").read_text().splitlines()]
    heave0 = [r for r in raw if int(r[2]) == 3 and abs(float(r[0]) - 2 * np.pi / w0) < 1e-5 * 2 * np.pi / w0]
    assert len(heave0) == len(th)
    for r in heave0:
        assert abs(float(r[3]) - 1.0) < long_wave and abs(math.radians(float(r[4]))) < long_wave, r
    np.testing.assert_allclose(got[0, :, 2], -1.0, atol=long_wave)
    assert long_wave < 0.01


def _kind_with_rao_file(tmp_path: Path, source: str) -> dict[str, Any]:
    """The barge as a WAMIT stem with the ``.4`` of Capytaine's RAO; one regular component from a
    database heading at a database frequency; no damping, mooring, wind, current or drift (the
    ``.4`` holds the free-floating RAOs)."""
    data = read_capytaine(BARGE, symmetry_tol=SYM)
    stem = tmp_path / "barge"
    write_wamit(data, stem)
    _capytaine_rao_file(tmp_path / "barge.4", 1.0)
    w = float(np.asarray(data.omega)[8])
    d = _scenario()
    d["vessel"] = {"hydro": str(stem), "symmetry_tol": SYM, **_mass_keys()}
    d["wind"] = {"speed": 0.0}
    d["current"] = {"speed": 0.0}
    h = 2.0**-10  # one component at the band's midpoint: w
    d["wave"] = {"spectrum": "jonswap", "hs": 0.002, "tp": 2 * math.pi / w, "n_components": 1,
                 "omega_min": w - h, "omega_max": w + h, "discretisation": "equal_energy",
                 "direction_deg": math.degrees(float(np.asarray(data.heading)[2]))}  # fmt: skip
    d["wave_loads"] = {"drift": "none", "response": "motion_rao", "motion_rao_source": source}
    d["run"] = {"duration": 300.0, "dt": 0.05, "seed": 3, "decimate": 2}
    return d


def test_motion_rao_path_from_the_file_equals_the_solved_path(tmp_path: Path) -> None:
    from marine.hydro.wamit import read_wamit_rao

    data = read_capytaine(BARGE, symmetry_tol=SYM)
    out = {}
    for source in ("solved", "file"):
        d = _kind_with_rao_file(tmp_path, source)
        if source == "solved":
            # the WAMIT stem's mass properties are the dataset's (so both solve the same system)
            b = build(validate_scenario(d), None, None)
            np.testing.assert_allclose(b.data.m_rb, data.m_rb, rtol=1e-12, atol=1e-6)
        res = run_scenario(str(_write(d, tmp_path / f"{source}.toml")), tmp_path / source)
        out[source] = pq.read_table(tmp_path / source / "timeseries.parquet").to_pandas()
        if source == "file":
            assert "barge.4" in (tmp_path / source / "summary.md").read_text()
        assert np.isfinite(list(res.summary.values())).all()
    field = build(validate_scenario(d), None, None).field
    assert field is not None
    a, wk = float(field.amplitude[0]), float(field.omega[0])
    w = np.asarray(data.omega)
    k = 8
    assert abs(wk - w[k]) < 1e-14
    # the file's node k sits within 5e-7 relative of w_k: its interpolation mixes in the neighbour
    # with the weight |w_k - w_file,k| / (spacing); plus the printed digits of the node itself
    w_f, _, x_f = read_wamit_rao(tmp_path / "barge.4")
    rr, ri = data.motion_rao()
    x = np.asarray(rr)[:, 2, :] + 1j * np.asarray(ri)[:, 2, :]
    mix = abs(wk - w_f[k]) / min(w_f[k + 1] - w_f[k], w_f[k] - w_f[k - 1])
    per_dof = RAO_DIGITS * (np.abs(x[k].real) + np.abs(x[k].imag)) + mix * np.maximum(
        np.abs(x[k + 1] - x[k]), np.abs(x[k - 1] - x[k])
    )
    scale = np.abs(x[k])
    assert np.allclose(np.asarray(x_f)[k, :, :].shape, (len(data.heading), 6))
    for dof, c in enumerate(["x", "y", "z", "phi", "theta", "psi"]):
        got, want = out["file"][c].to_numpy(), out["solved"][c].to_numpy()
        assert np.abs(want).max() > 0.5 * a * scale[dof] or scale[dof] < 1e-6 * scale.max()
        tol = a * (per_dof[dof] + 1e-9 * scale.max())
        np.testing.assert_allclose(got, want, rtol=0, atol=tol, err_msg=c)


def test_motion_rao_file_without_a_4_file_names_the_field(tmp_path: Path) -> None:
    d = _scenario()
    d["wave_loads"] = {"response": "motion_rao", "motion_rao_source": "file"}
    with pytest.raises(ConfigError, match=r"wave_loads\.motion_rao_source.*\.4"):
        build(validate_scenario(d), None, None)
    d["wave_loads"] = {"response": "force", "motion_rao_source": "file"}
    with pytest.raises(ConfigError, match=r"motion_rao_source"):
        validate_scenario(d)


def test_motion_rao_file_outside_its_frequencies_is_refused_or_left_out(tmp_path: Path) -> None:
    d = _kind_with_rao_file(tmp_path, "file")
    # keep the .4 rows of periods above 2 pi / 0.85 s: the component at 0.9 rad/s is outside the file
    path = tmp_path / "barge.4"
    rows = [r for r in path.read_text().splitlines() if float(r.split()[0]) > 2 * math.pi / 0.85]
    path.write_text("\n".join(rows) + "\n")
    with pytest.raises(
        ConfigError, match=r"wave_loads\.motion_rao_source = 'file'.*omega\[0\].*RAO table.*got 0\.(9|8999)"
    ):
        build(validate_scenario(d), None, None)
    d["wave_loads"]["outside"] = "zero"
    d["run"]["duration"] = 20.0
    run_scenario(str(_write(d, tmp_path / "zero.toml")), tmp_path / "zero")
    z = pq.read_table(tmp_path / "zero" / "timeseries.parquet").column("z").to_numpy()
    assert np.all(z == 0.0)  # no first-order motion and no low-frequency load


def test_wamit_rao_file_rows_are_checked(tmp_path: Path) -> None:
    from marine.hydro.wamit import read_wamit_rao

    _capytaine_rao_file(tmp_path / "b.4", 1.0)
    rows = (tmp_path / "b.4").read_text().splitlines()
    # WAMIT's zero- and infinite-frequency rows (PER -1, 0) are dropped, not divided by
    extra = [f"{per} 0.0 {i} 1.0 0.0 1.0 0.0" for per in (-1.0, 0.0) for i in range(1, 7)]
    (tmp_path / "c.4").write_text("\n".join(extra + rows) + "\n")
    w_b, _, x_b = read_wamit_rao(tmp_path / "b.4")
    w_c, _, x_c = read_wamit_rao(tmp_path / "c.4")
    np.testing.assert_array_equal(w_c, w_b)
    np.testing.assert_array_equal(x_c, x_b)
    # a missing mode is named, not read as zero
    (tmp_path / "d.4").write_text("\n".join(r for r in rows if r.split()[2] != "4") + "\n")
    with pytest.raises(ConfigError, match=r"wamit\.d\.4: expected all 6 modes.*missing modes \[4\]"):
        read_wamit_rao(tmp_path / "d.4")
