//! Weighted pseudo-inverse allocation over any thruster bank (extended-thrust form of eqs
//! 4.65-4.69 for the steerable azimuths, one column per fixed-direction thruster).

use nalgebra::{DMatrix, Vector3};

use crate::actuator::{ThrusterSpec, config_column};
use crate::error::{MarineError, Result};

/// Minimum-norm allocation `tau -> (f, alpha)`, computed once for a fixed layout.
///
/// Fixed-direction thrusters (main, tunnel, non-steerable azimuth) contribute one column
/// `[cos a; sin a; l_x sin a - l_y cos a]`; each steerable azimuth contributes two
/// extended-thrust columns `[1; 0; -l_y]`, `[0; 1; l_x]` (eq 4.67). The extended thrust is
/// `t = W A^T (A W A^T)^-1 tau`, `W = diag(f_max,i^2)` (so large thrusters take more), then
/// `alpha_i = atan2(t_y,i, t_x,i)`, `f_i = |t_i|` (eq 4.69); finally every thrust is saturated
/// to its limits (the pseudo-inverse does not know them).
#[derive(Debug, Clone, PartialEq)]
pub struct PinvAllocator {
    /// (n_ext x 3) weighted pseudo-inverse.
    pinv: DMatrix<f64>,
    /// For each thruster: index of its first column, and whether it is steerable.
    map: Vec<(usize, bool)>,
    f_min: Vec<f64>,
    f_max: Vec<f64>,
    alpha_fixed: Vec<f64>,
    t: Vec<f64>,
}

impl PinvAllocator {
    /// Builds the allocator; the layout must span surge, sway and yaw.
    pub fn new(specs: &[ThrusterSpec]) -> Result<Self> {
        let mut cols: Vec<Vector3<f64>> = Vec::new();
        let mut w = Vec::new();
        let mut map = Vec::new();
        for s in specs {
            map.push((cols.len(), s.steerable()));
            let wi = s.f_max.abs().max(s.f_min.abs()).powi(2);
            if s.steerable() {
                cols.push(Vector3::new(1.0, 0.0, -s.l_y));
                cols.push(Vector3::new(0.0, 1.0, s.l_x));
                w.push(wi);
                w.push(wi);
            } else {
                cols.push(config_column(s.alpha0, s.l_x, s.l_y));
                w.push(wi);
            }
        }
        let a = DMatrix::from_fn(3, cols.len(), |i, j| cols[j][i]);
        let wm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(w));
        let awa = &a * &wm * a.transpose();
        let inv =
            awa.clone().try_inverse().filter(|_| awa.determinant().abs() > 1e-12 * awa.amax().powi(3)).ok_or_else(
                || {
                    MarineError::config(
                        "thrusters",
                        "a layout of rank < 3",
                        "thrusters able to produce surge, sway and yaw (A W A^T invertible)",
                    )
                },
            )?;
        let pinv = &wm * a.transpose() * inv;
        Ok(Self {
            t: vec![0.0; pinv.nrows()],
            pinv,
            map,
            f_min: specs.iter().map(|s| s.f_min).collect(),
            f_max: specs.iter().map(|s| s.f_max).collect(),
            alpha_fixed: specs.iter().map(|s| s.alpha0).collect(),
        })
    }

    /// Allocates `tau` (N, N, N m) into thrusts `f` and angles `alpha` (steerable azimuths keep
    /// their previous angle in `alpha` when their demanded thrust is below 1e-9 f_max).
    pub fn allocate(&mut self, tau: &Vector3<f64>, f: &mut [f64], alpha: &mut [f64]) {
        for j in 0..self.t.len() {
            self.t[j] = self.pinv[(j, 0)] * tau[0] + self.pinv[(j, 1)] * tau[1] + self.pinv[(j, 2)] * tau[2];
        }
        for (i, &(c, steer)) in self.map.iter().enumerate() {
            if steer {
                let (tx, ty) = (self.t[c], self.t[c + 1]);
                let mag = tx.hypot(ty);
                if mag > 1e-9 * self.f_max[i].abs() {
                    alpha[i] = ty.atan2(tx);
                }
                f[i] = mag.clamp(self.f_min[i], self.f_max[i]);
            } else {
                alpha[i] = self.alpha_fixed[i];
                f[i] = self.t[c].clamp(self.f_min[i], self.f_max[i]);
            }
        }
    }
}
