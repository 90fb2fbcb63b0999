"""Static DP capability of an imported vessel (``[vessel] hydro`` in kind ``capability``).

Independent checks: the polar of the bundled barge against the static balance worked by hand from
the same load coefficients and thruster limits (four unrestricted azimuths symmetric about both
axes deliver 4 f_max along x or y with no yaw moment); the mean drift of a database with drift
coefficients against the closed-form band energy of a Pierson-Moskowitz sea
(``int_a^b S dw = Hs^2/16 [exp(-5/4 (w_p/b)^4) - exp(-5/4 (w_p/a)^4)]``).
"""

from __future__ import annotations

import copy
import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from marine import _core, cli
from marine.capability.model import CapabilityScenario, build_problem, pm_peak_period, run_capability
from marine.capability.sweep import check
from marine.config import load_toml, validate
from marine.errors import ConfigError
from marine.hydro import read_capytaine, write_wamit
from marine.hydro.vessel import mean_drift_load
from marine.runners import resolve_scenario

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
SCENARIO = resolve_scenario("capability_barge")
RHO_A, RHO_W = _core.RHO_AIR, _core.RHO_WATER


def _scenario() -> dict[str, Any]:
    return copy.deepcopy(load_toml(SCENARIO))


def _per_level_squared(data: dict[str, Any]) -> tuple[float, float]:
    """Hand coefficients (N per level^2) of the head-on surge and beam sway loads of the barge file:
    Blendermann at gamma = 0 gives C_X = -CD_l_AF(bow), at gamma = -pi/2 C_Y = -CD_t (den = 1),
    the cross flow q_c B T c_xc and q_c L T c_yc; both relation columns are linear in the level."""
    v, ld, t = data["vessel"], data["loads"], data["environment"]["table"]
    kw = t["wind_speed"][1] / t["level"][1]
    kc = t["current_speed"][1] / t["level"][1]
    bp = _core.wind.blendermann_params(ld["blendermann_type"])
    cd_t, cd_bow = bp.cd_t, bp.cd_l_af_bow
    qa, qc = 0.5 * RHO_A * kw**2, 0.5 * RHO_W * kc**2
    head = qa * v["frontal_wind_area"] * cd_bow + qc * v["beam"] * v["draft"] * ld["current_cx"]
    beam = qa * v["lateral_wind_area"] * cd_t + qc * v["length"] * v["draft"] * ld["current_cy"]
    return head, beam


def test_barge_polar_matches_the_static_balance_by_hand() -> None:
    data = _scenario()
    head, beam = _per_level_squared(data)
    f_total = 4 * data["thrusters"][0]["f_max"]
    res = run_capability(SCENARIO, failures=False)
    dirs = list(res.directions_deg)
    # from the beam the thrusters saturate inside the relation: (beam L^2) = 4 f_max
    l_beam = math.sqrt(f_total / beam)
    assert 0 < l_beam < 10
    tol = data.get("analysis", {}).get("tolerance", 1e-3)
    for d in (90.0, 270.0):
        assert res.intact[dirs.index(d)] == pytest.approx(l_beam, abs=2 * tol)
    # from ahead the top of the relation (level 10) is held with scale s = 4 f_max / (head 10^2)
    assert res.intact[dirs.index(0.0)] == pytest.approx(10.0)
    prob = build_problem(validate(CapabilityScenario, data), str(SCENARIO))
    tau = prob.tau_env(0.0, 10.0)
    assert tau == pytest.approx([-head * 100.0, 0.0, 0.0], rel=1e-9, abs=1e-6 * head)
    s = prob.balance(0.0, 10.0).scale
    assert s == pytest.approx(f_total / (head * 100.0), rel=1e-5)
    assert prob.tau_env(math.pi / 2, 4.0) == pytest.approx([0.0, -beam * 16.0, 0.0], abs=1e-6 * beam * 16)


def test_barge_has_no_drift_data_and_the_report_says_so(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # with every other load switched off the polar sits at the top of the relation: zero drift
    data = _scenario()
    data["environment"].update(include_wind=False, include_current=False)
    res = run_capability(data, failures=False, source=str(SCENARIO))
    assert np.all(res.intact == 10.0)
    out = tmp_path / "o"
    with pytest.raises(SystemExit) as exc:
        cli.main(["run", "capability_barge", "--out", str(out)])
    assert exc.value.code == 0, capsys.readouterr().err
    md = (out / "report.md").read_text()
    assert "mean wave drift **zero**: the database has no mean-drift coefficients" in md
    assert "c_yc = 1" in md


def _barge_with_drift(tmp_path: Path, d0: np.ndarray) -> Path:
    """The barge database with a frequency-independent drift ``d0[heading]`` (per m^2), as WAMIT."""
    src = read_capytaine(BARGE, symmetry_tol=0.2)
    nw, nh = len(src.omega), len(src.heading)
    drift = np.broadcast_to(d0[None, :, :], (nw, nh, 6)).copy()
    re, im = src.excitation
    data = _core.hydro.HydroData(
        src.omega, src.heading, src.added_mass, src.damping, src.added_mass_inf, src.hydrostatic,
        src.m_rb, re, im, drift=drift, rho=src.rho, g=src.g, reference_point=src.reference_point,
        symmetry_tol=0.2,
    )  # fmt: skip
    stem = tmp_path / "barge"
    write_wamit(data, stem)
    return stem


def test_drift_from_the_data_is_the_band_energy_of_the_sea(tmp_path: Path) -> None:
    src = read_capytaine(BARGE, symmetry_tol=0.2)
    heading = np.asarray(src.heading)
    d0 = np.zeros((len(heading), 6))
    d0[:, 0] = -800.0 * np.cos(heading)  # N per m^2, pushing away from the incoming waves
    d0[:, 1] = -3000.0 * np.sin(heading)
    d0[:, 5] = 500.0 * np.sin(2 * heading)
    stem = _barge_with_drift(tmp_path, d0)
    data = _scenario()
    m = float(np.asarray(src.m_rb)[0, 0])
    data["vessel"].update(hydro=str(stem), mass=m, cog=[0.0, 0.0, 0.0], radii_of_gyration=[2.5, 6.0, 6.0])
    data["environment"].update(include_wind=False, include_current=False)
    sc = validate(CapabilityScenario, data)
    prob = build_problem(sc)
    w = np.asarray(src.omega)
    t = data["environment"]["table"]
    for level in (3.0, 10.0):
        hs = t["hs"][int(level)]
        wp = 2 * math.pi / pm_peak_period(hs)
        band = hs**2 / 16 * (math.exp(-1.25 * (wp / w[-1]) ** 4) - math.exp(-1.25 * (wp / w[0]) ** 4))
        for k in (1, 4):
            want = 2 * band * d0[k, [0, 1, 5]]
            got = prob.tau_env(float(heading[k]), level)
            assert got == pytest.approx(want, rel=1e-4, abs=1e-4 * np.abs(want).max())
    # halfway between two levels: the mean of their drift loads (linear in the level)
    mid = prob.tau_env(float(heading[1]), 3.5)
    assert mid == pytest.approx(0.5 * (prob.tau_env(float(heading[1]), 3.0) + prob.tau_env(float(heading[1]), 4.0)))
    with pytest.raises(ConfigError, match="expected a database with mean-drift coefficients"):
        mean_drift_load(src, 1.0, 5.0)


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda d: d["loads"].pop("current_cy"), "loads.current_cy: expected the quadratic current-drag"),
        (lambda d: d["loads"].update(current_model="vessel"), "loads.current_model = 'cross_flow'"),
        (lambda d: d["vessel"].update(mass=1e5), "vessel.cog: expected mass, cog and radii_of_gyration together"),
        (lambda d: d["vessel"].update(hydro="nowhere.nc"), "vessel.hydro: expected an existing Capytaine .nc file"),
        (lambda d: d["vessel"].update(hydro=None, mass=1e5), "mass only with hydro"),
        (lambda d: d["vessel"].update(hydro=None), "symmetry_tol only with hydro"),
        (lambda d: d["loads"].update(drift_gamma=0.5), "loads.drift_gamma"),
    ],
)
def test_bad_imported_capability_names_the_field(edit: Any, needle: str) -> None:
    data = _scenario()
    edit(data)
    with pytest.raises(ConfigError) as exc:
        # what `marine validate` runs: the kind validates the file, then checks the model
        check(validate(CapabilityScenario, data, source=str(SCENARIO)), None, str(SCENARIO))
    assert needle in str(exc.value)


def test_time_domain_of_an_imported_vessel_in_a_current_uses_the_static_cross_flow() -> None:
    # the bundled file (with current) builds a time-domain problem whose current load is the
    # quadratic cross flow of its [loads] coefficients (k_x = rho B T c_xc / 2, k_y = rho L T c_yc / 2,
    # k_n = rho L^2 T c_nc), by hand from the file (the limits: tests/unit/test_hydro_capability_td.py)
    from marine.capability.timedomain import _cross_flow, build_time_domain

    d = _scenario()
    sc = validate(CapabilityScenario, d)
    build_time_domain(sc, source=str(SCENARIO))
    v, ld = d["vessel"], d["loads"]
    rho = 1025.0
    by_hand = (
        0.5 * rho * v["beam"] * v["draft"] * ld["current_cx"],
        0.5 * rho * v["length"] * v["draft"] * ld["current_cy"],
        rho * v["length"] ** 2 * v["draft"] * ld["current_cn"],
    )
    assert _cross_flow(sc) == pytest.approx(by_hand, rel=1e-12)


def test_sweep_resolves_a_relative_hydro_path_against_the_scenario_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import shutil
    import tomllib

    from marine.sweep.engine import load_results, run_sweep

    folder = tmp_path / "project"
    folder.mkdir()
    shutil.copy(BARGE, folder / "barge.nc")
    text = SCENARIO.read_text(encoding="utf-8").replace('"../data/hydro/box_barge.nc"', '"barge.nc"')
    text += "\n[sweep]\nn_runs = 2\nroot_seed = 1\n\n[sweep.vary]\n"
    text += '"thrusters.0.f_max" = { dist = "grid", values = [2e4, 4e4] }\n'
    (folder / "sweep.toml").write_text(text, encoding="utf-8")
    assert tomllib.loads(text)["vessel"]["hydro"] == "barge.nc"
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the working folder has no barge.nc
    run_sweep(folder / "sweep.toml", tmp_path / "out", summarise=False)
    df = load_results(tmp_path / "out").to_pandas()
    # the same runs as the static analysis of the scenario file with each rating
    for f_max, got in zip(df["param.thrusters.0.f_max"], df["intact_min"], strict=True):
        data = load_toml(folder / "sweep.toml")
        data.pop("sweep")
        data["thrusters"][0]["f_max"] = f_max
        want = run_capability(data, source=str(folder / "sweep.toml"), failures=False).intact.min()
        assert got == want
    assert df["intact_min"].iloc[0] < df["intact_min"].iloc[1]
