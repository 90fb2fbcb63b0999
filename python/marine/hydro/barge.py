"""A box barge solved with Capytaine (needs the ``marine[hydro]`` extra): the bundled example vessel
``marine/data/hydro/box_barge.nc`` and the slow test's reference."""

from __future__ import annotations

from typing import Any

import numpy as np

from marine.waves import RHO_WATER

#: Hull of the example barge: length, beam, draught (m); CG at the waterline on the centreline.
LENGTH, BEAM, DRAUGHT, HULL_HEIGHT = 20.0, 8.0, 2.0, 3.0
RHO = RHO_WATER


def mass_properties() -> tuple[float, tuple[float, float, float], tuple[float, float, float]]:
    """(mass kg, CG (x, y, z up) m, (Ixx, Iyy, Izz) about the CG kg m^2) of a uniform box of the hull height."""
    m = RHO * LENGTH * BEAM * DRAUGHT
    ixx = m * (BEAM**2 + HULL_HEIGHT**2) / 12.0
    iyy = m * (LENGTH**2 + HULL_HEIGHT**2) / 12.0
    izz = m * (LENGTH**2 + BEAM**2) / 12.0
    return m, (0.0, 0.0, 0.0), (ixx, iyy, izz)


def box_barge_dataset(omega: Any, headings_deg: Any, resolution: tuple[int, int, int] = (20, 8, 3)) -> Any:
    """Capytaine dataset of the barge (rotation centre at the CG on the waterline; lid against
    irregular frequencies; inertia given explicitly). ``omega`` should include ``np.inf``."""
    import capytaine as cpt
    import xarray as xr

    mesh = cpt.mesh_parallelepiped(
        size=(LENGTH, BEAM, HULL_HEIGHT),
        center=(0.0, 0.0, HULL_HEIGHT / 2.0 - DRAUGHT),
        resolution=resolution,
        name="box_barge",
    )
    hull = mesh.immersed_part()
    lid = hull.generate_lid(z=-0.01 * DRAUGHT)
    m, cg, (ixx, iyy, izz) = mass_properties()
    body = cpt.FloatingBody(
        mesh=hull,
        lid_mesh=lid,
        dofs=cpt.rigid_body_dofs(rotation_center=cg),
        center_of_mass=cg,
        mass=m,
        name="box_barge",
    )
    inertia = np.diag([m, m, m, ixx, iyy, izz])
    body.inertia_matrix = body.add_dofs_labels_to_matrix(inertia)
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=RHO)
    test_matrix = xr.Dataset(
        coords={
            "omega": np.asarray(omega, dtype=float),
            "wave_direction": np.radians(np.asarray(headings_deg, dtype=float)),
            "radiating_dof": list(body.dofs),
            "water_depth": [np.inf],
            "rho": [RHO],
        }
    )
    return cpt.BEMSolver().fill_dataset(test_matrix, body, n_jobs=1)
