"""Wave-filtering, multi-rate extended Kalman filter for DP (thesis Sec 4.3, eqs 4.9-4.19).

State ``x = [xi (6); eta_LF (3); b (3); d (n_d); nu_LF (3)]`` (N = 15 + n_d). Units SI, angles
rad; eta and b in NED, nu in body. :class:`Ekf` is the Rust class ``marine._core.estimate.Ekf``
(``help(Ekf)`` gives its parameters); :meth:`Ekf.run` processes a whole record without a Python
loop.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine import _core
from marine._core.estimate import Ekf, EkfRun, UpdateReport

F64 = npt.NDArray[np.float64]

__all__ = ["Ekf", "EkfRun", "UpdateReport", "chi2_quantile", "discretise", "q_d_thesis_series"]


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


def discretise(A: npt.ArrayLike, Qc: npt.ArrayLike, h: float) -> tuple[F64, F64]:  # noqa: N803
    """Exact ZOH pair (A_d, Q_d = int_0^h e^{As} Qc e^{A^T s} ds) as used by the EKF (series / Van Loan)."""
    return _core.estimate.ekf_discretise(_arr(np.atleast_2d(A)), _arr(np.atleast_2d(Qc)), float(h))


def q_d_thesis_series(A: npt.ArrayLike, Q: npt.ArrayLike, h: float) -> F64:  # noqa: N803
    """Thesis eq (4.17): Q h + (A Q + Q A^T) h^2/2 + A Q A^T h^3/3."""
    return _core.estimate.q_d_thesis_series(_arr(np.atleast_2d(A)), _arr(np.atleast_2d(Q)), float(h))


def chi2_quantile(p: float, dof: int) -> float:
    """Chi-square quantile for 1-3 degrees of freedom (gating thresholds)."""
    return _core.estimate.chi2_quantile(float(p), int(dof))
