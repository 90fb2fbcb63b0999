"""The imported barge as a 3-DOF DP vessel (``[vessel] hydro`` in kind ``dp``).

Independent checks: the projection against the database's own surge/sway/yaw entries; the closed
loop against the static balance of the linear model ``M nu_r_dot + D nu_r = tau`` (eq 4.1, no
Coriolis): at station (``nu = 0``, ``psi = 0``) in a constant current ``v_c`` the thrusters deliver
``tau = D nu_r = -D v_c``, and the PID's integral action drives the position offset to zero.
"""

from __future__ import annotations

import copy
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from marine import cli
from marine.dp_runner import build, check, imported_vessel, validate_scenario
from marine.errors import ConfigError
from marine.hydro import read_capytaine
from marine.hydro.vessel import horizontal_vessel
from marine.runners import resolve_scenario

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
#: Capytaine's B couplings of the bundled barge are asymmetric by up to 15 % (docs/decisions/hydro.md).
SYM = 0.2
SCENARIO = resolve_scenario("dp_barge_station_keeping")


def _scenario() -> dict[str, Any]:
    with SCENARIO.open("rb") as f:
        return tomllib.load(f)


def test_projection_takes_the_surge_sway_yaw_entries() -> None:
    d = read_capytaine(BARGE, symmetry_tol=SYM)
    w = d.omega
    k = [0, 1, 5]
    du = np.diag([1e3, 2e3, 3e4])
    v = horizontal_vessel(d, length=20.0, d_user=du)
    for r, i in enumerate(k):
        for c, j in enumerate(k):
            m_ij = d.m_rb[i, j] + 0.5 * (d.added_mass[0, i, j] + d.added_mass[0, j, i])
            assert v.M[r, c] == pytest.approx(m_ij, rel=1e-12, abs=1e-9 * abs(d.m_rb[0, 0]))
            d_ij = 0.5 * (d.damping[0, i, j] + d.damping[0, j, i]) + du[r, c]
            assert v.D[r, c] == pytest.approx(d_ij, rel=1e-12, abs=1e-9 * du[0, 0])
    vi = horizontal_vessel(d, length=20.0, added_mass="infinite", omega_low=float(w[3]))
    assert vi.M[0, 0] == pytest.approx(d.m_rb[0, 0] + d.added_mass_inf[0, 0], rel=1e-12)
    assert vi.D[1, 1] == pytest.approx(d.damping[3, 1, 1], rel=1e-12)
    # halfway between two grid frequencies: the mean of the two (linear interpolation)
    vh = horizontal_vessel(d, length=20.0, omega_low=0.5 * float(w[0] + w[1]))
    expect = d.m_rb[1, 1] + 0.5 * (d.added_mass[0, 1, 1] + d.added_mass[1, 1, 1])
    assert vh.M[1, 1] == pytest.approx(expect, rel=1e-12)


def test_projection_rejects_a_frequency_outside_the_data() -> None:
    d = read_capytaine(BARGE, symmetry_tol=SYM)
    with pytest.raises(ConfigError, match=r"vessel\.low_frequency: expected a frequency in the data's range"):
        horizontal_vessel(d, length=20.0, omega_low=0.5 * float(d.omega[0]))
    with pytest.raises(ConfigError, match=r"vessel\.added_mass"):
        horizontal_vessel(d, length=20.0, added_mass="zero")


def test_station_keeping_in_a_current_matches_the_static_balance() -> None:
    data = _scenario()
    data["run"].update(duration=1500.0, decimate=10)
    data["output"] = {"plots": False}
    data["vessel"]["eta0"] = [0.0, 0.0, 0.0]
    sc = validate_scenario(data)
    res = build(sc, 1, str(SCENARIO))
    t = np.asarray(res.t)
    late = t >= 1200.0
    v = imported_vessel(sc.vessel, str(SCENARIO))
    beta = math.radians(sc.current.direction_deg)
    v_c = sc.current.speed * np.array([math.cos(beta), math.sin(beta), 0.0])  # psi = 0: body = NED
    tau_expect = -v.D @ v_c
    # integral action: no offset (the transient of the current onset has decayed, 0.1 rad/s loop)
    for key in ("north", "east"):
        assert np.max(np.abs(np.asarray(res[key])[late])) < 1e-3, key
    assert np.max(np.abs(np.asarray(res["psi"])[late])) < 1e-4
    names = [n for n in res.names if n.startswith("tau_") and not n.startswith(("tau_env", "tau_cmd"))]
    tau = np.array([np.mean(np.asarray(res[n])[late]) for n in names[:3]])
    scale = np.abs(tau_expect[:2]).max()
    assert tau[:2] == pytest.approx(tau_expect[:2], abs=1e-3 * scale), names
    assert abs(tau[2] - tau_expect[2]) < 1e-3 * scale * 10.0  # N m, lever ~ L/2


def test_relative_hydro_path_is_resolved_against_the_scenario(tmp_path: Path) -> None:
    data = _scenario()
    sc = validate_scenario(data)
    with pytest.raises(ConfigError, match=r"vessel\.hydro: expected an existing Capytaine \.nc file"):
        imported_vessel(sc.vessel, str(tmp_path / "x.toml"))
    assert imported_vessel(sc.vessel, str(SCENARIO)).M[0, 0] > 0


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda d: d["thrusters"].update(layout="default"), "thrusters.layout = 'custom'"),
        (lambda d: d["vessel"].pop("length"), "length (m) of the hull"),
        (lambda d: d["vessel"].update(mass=1e5), "vessel.cog: expected mass, cog and radii_of_gyration together"),
        (lambda d: d["vessel"].update(low_frequency=50.0), "vessel.low_frequency"),
    ],
)
def test_bad_imported_vessel_names_the_field(edit: Any, needle: str) -> None:
    data = copy.deepcopy(_scenario())
    edit(data)
    with pytest.raises(ConfigError) as exc:
        check(validate_scenario(data), None, str(SCENARIO))  # what `marine validate` runs
    assert needle in str(exc.value)


def test_bundled_barge_scenario_runs(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "o"
    with pytest.raises(SystemExit) as exc:
        cli.main(["run", "dp_barge_station_keeping", "--out", str(out)])
    err = capsys.readouterr().err
    assert exc.value.code == 0, err
    md = (out / "summary.md").read_text()
    assert "box_barge.nc" in md
    table = [ln.split("|") for ln in md.splitlines() if ln.startswith("| ") and "value" not in ln]
    rows = {c[1].strip(): float(c[2]) for c in table}
    # from 7 m / 5 deg off, held within a metre once settled (state feedback, 0.3 m/s current)
    assert rows["max_excursion"] < 1.0, rows
