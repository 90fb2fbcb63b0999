//! Reconfiguration (thesis Sec 4.5.5, Fig 4.6, eq 4.63): the bank c0..c6 of allocation laws.
//!
//! * c0 (nominal): `tau = T_bar u` with the pair constraints `u1 = u2, u3 = u4, u5 = u6` (eq 4.7):
//!   three unknowns `v`, `tau = (T_bar P) v`.
//! * c_i (fault on thruster i isolated): `u_i` fixed to 0 (complete loss) or to its stall value,
//!   the pair constraint of i's pair dropped (the partner becomes a free single unknown), the other
//!   two pairs kept: again three unknowns, `tau - T_bar[:, i] u_i = G_i w`.
//!
//! Each law is a square 3 x 3 problem solved exactly. When the exact solution violates the thrust
//! limits (pair limits are the intersection of both thrusters' limits) the law falls back to the
//! box-constrained weighted least squares `min |S (G w - b)|^2, w_lo <= w <= w_hi`, `S = diag(1, 1, 1/L)`,
//! solved globally by enumerating the 3^3 active sets (free / lower / upper per unknown) and keeping
//! the feasible candidate of least cost; [`Allocation::exact`] reports which case happened.
//! `tau` is the force demand (N, N, N m); in the thesis' DTVSC the demand `tau_bar + tau_I` of eq
//! (4.63) is a velocity increment and must be mapped to a force first (spec §4.3: `G_0^-1`).

use nalgebra::{Matrix3, Vector3};

use super::config::{N_THR, PAIRS, Thrust, ThrusterConfig};
use crate::error::{MarineError, Result, check};

/// Kind of thruster fault handled by controller c_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// Complete loss: u_i = 0.
    Loss,
    /// Stall at a thrust value (N): u_i = value.
    Stall(f64),
}

/// An isolated thruster fault: zero-based thruster index and kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrusterFault {
    /// Zero-based thruster index 0..5 (thesis thruster i + 1).
    pub index: usize,
    /// Loss or stall.
    pub kind: FaultKind,
}

/// Result of [`Reconfigurator::allocate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Thrust of each thruster (N), within limits.
    pub u: Thrust,
    /// Achieved generalised force `T_bar u` (N, N, N m).
    pub tau: Vector3<f64>,
    /// True when `T_bar u = tau_demand` was met exactly (no limit active).
    pub exact: bool,
}

/// The bank c0..c6 (Fig 4.6).
#[derive(Debug, Clone, PartialEq)]
pub struct Reconfigurator {
    cfg: ThrusterConfig,
    yaw_scale_m: f64,
}

/// Unknown j of a law: thrusters it drives (one or two) and its bounds.
#[derive(Debug, Clone, Copy)]
struct Unknown {
    thr: [usize; 2],
    n: usize,
    lo: f64,
    hi: f64,
}

impl Reconfigurator {
    /// The yaw moment-to-force scale (m) of the allocation when none is given (the binding's `None`).
    pub const YAW_SCALE_M: f64 = 76.2;

    /// Bank for `cfg`; `yaw_scale_m` (m) is L of the weighting `S = diag(1, 1, 1/L)` used only when
    /// limits are active.
    pub fn new(cfg: ThrusterConfig, yaw_scale_m: f64) -> Result<Self> {
        check::positive("reconfig.yaw_scale_m", yaw_scale_m)?;
        Ok(Self { cfg, yaw_scale_m })
    }

    /// The configuration.
    pub fn config(&self) -> &ThrusterConfig {
        &self.cfg
    }

    fn unknowns(&self, fault: Option<ThrusterFault>) -> [Unknown; 3] {
        let (lo, hi) = (&self.cfg.u_min, &self.cfg.u_max);
        let mut out = [Unknown { thr: [0, 0], n: 0, lo: 0.0, hi: 0.0 }; 3];
        for (p, pair) in PAIRS.iter().enumerate() {
            out[p] = match fault {
                Some(f) if pair.contains(&f.index) => {
                    let j = if pair[0] == f.index { pair[1] } else { pair[0] };
                    Unknown { thr: [j, j], n: 1, lo: lo[j], hi: hi[j] }
                }
                _ => Unknown { thr: *pair, n: 2, lo: lo[pair[0]].max(lo[pair[1]]), hi: hi[pair[0]].min(hi[pair[1]]) },
            };
        }
        out
    }

    /// Law c0 (`fault = None`) or c_{i+1} (`fault = Some`): thrusts realising `tau` (N, N, N m).
    pub fn allocate(&self, tau: &Vector3<f64>, fault: Option<ThrusterFault>) -> Result<Allocation> {
        check::all_finite("reconfig.tau", tau.as_slice())?;
        let mut u = Thrust::zeros();
        let mut b = *tau;
        if let Some(f) = fault {
            if f.index >= N_THR {
                return Err(MarineError::config("reconfig.fault.index", f.index, "a thruster index 0..5"));
            }
            if let FaultKind::Stall(v) = f.kind {
                check::in_range("reconfig.fault.stall", v, self.cfg.u_min[f.index], self.cfg.u_max[f.index])?;
                u[f.index] = v;
                b -= self.cfg.column(f.index) * v;
            }
        }
        let unk = self.unknowns(fault);
        let g = Matrix3::from_fn(|r, j| {
            let c = unk[j];
            if c.n == 2 {
                self.cfg.t_bar[(r, c.thr[0])] + self.cfg.t_bar[(r, c.thr[1])]
            } else {
                self.cfg.t_bar[(r, c.thr[0])]
            }
        });
        let lu = g.lu();
        let mut w = lu.solve(&b).ok_or_else(|| {
            MarineError::numerical(
                "reconfig.allocate",
                format!("singular law matrix (det {:e}) for fault {fault:?}", g.determinant()),
            )
        })?;
        let inside = (0..3).all(|j| w[j] >= unk[j].lo && w[j] <= unk[j].hi);
        if !inside {
            w = self.box_lsq(&g, &b, &unk)?;
        }
        for j in 0..3 {
            for &t in &unk[j].thr[..unk[j].n] {
                u[t] = w[j];
            }
        }
        let achieved = self.cfg.t_bar * u;
        Ok(Allocation { u, tau: achieved, exact: inside })
    }

    /// Global solution of the 3-unknown box-constrained weighted least squares by active-set enumeration.
    fn box_lsq(&self, g: &Matrix3<f64>, b: &Vector3<f64>, unk: &[Unknown; 3]) -> Result<Vector3<f64>> {
        let s = Vector3::new(1.0, 1.0, 1.0 / self.yaw_scale_m);
        let gs = Matrix3::from_fn(|r, j| g[(r, j)] * s[r]);
        let bs = b.component_mul(&s);
        let mut best: Option<(f64, Vector3<f64>)> = None;
        for code in 0..27u32 {
            // state per unknown: 0 free, 1 lower, 2 upper
            let st = [code % 3, (code / 3) % 3, code / 9];
            let mut w = Vector3::zeros();
            for j in 0..3 {
                w[j] = match st[j] {
                    1 => unk[j].lo,
                    2 => unk[j].hi,
                    _ => 0.0,
                };
            }
            let rhs_b = bs - gs * w;
            let mut n = gs.transpose() * gs;
            let mut rhs = gs.transpose() * rhs_b;
            for j in 0..3 {
                if st[j] != 0 {
                    for k in 0..3 {
                        n[(j, k)] = 0.0;
                        n[(k, j)] = 0.0;
                    }
                    n[(j, j)] = 1.0;
                    rhs[j] = 0.0;
                }
            }
            let Some(x) = n.lu().solve(&rhs) else { continue };
            let cand = w + x;
            let tol = 1e-9;
            if (0..3).all(|j| {
                cand[j] >= unk[j].lo - tol * unk[j].hi.abs().max(1.0)
                    && cand[j] <= unk[j].hi + tol * unk[j].hi.abs().max(1.0)
            }) {
                let cand = Vector3::from_fn(|j, _| cand[j].clamp(unk[j].lo, unk[j].hi));
                let cost = (gs * cand - bs).norm_squared();
                if best.is_none_or(|(c, _)| cost < c) {
                    best = Some((cost, cand));
                }
            }
        }
        best.map(|(_, w)| w)
            .ok_or_else(|| MarineError::numerical("reconfig.box_lsq", "no feasible active set (empty box?)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::config::supply_six_thrusters;

    #[test]
    fn c0_reproduces_tau_with_equal_pairs() {
        let r = Reconfigurator::new(supply_six_thrusters(), 76.2).unwrap();
        let tau = Vector3::new(1e5, -5e4, 2e6);
        let a = r.allocate(&tau, None).unwrap();
        assert!(a.exact);
        assert!((a.tau - tau).norm() < 1e-9 * tau.norm());
        for p in PAIRS {
            assert_eq!(a.u[p[0]], a.u[p[1]]);
        }
    }

    #[test]
    fn ci_fixes_the_faulty_thruster() {
        let cfg = supply_six_thrusters();
        let r = Reconfigurator::new(cfg.clone(), 76.2).unwrap();
        let tau = Vector3::new(8e4, 3e4, -1e6);
        for i in 0..6 {
            for kind in [FaultKind::Loss, FaultKind::Stall(2e4)] {
                let a = r.allocate(&tau, Some(ThrusterFault { index: i, kind })).unwrap();
                let fixed = if let FaultKind::Stall(v) = kind { v } else { 0.0 };
                assert!((a.u[i] - fixed).abs() < 1e-9, "{i} {kind:?}");
                assert!(a.exact, "{i} {kind:?}: {:?}", a.u);
                assert!((cfg.t_bar * a.u - tau).norm() < 1e-9 * tau.norm());
            }
        }
    }

    #[test]
    fn saturated_demand_stays_in_limits_and_beats_clipping() {
        let cfg = supply_six_thrusters();
        let r = Reconfigurator::new(cfg.clone(), 76.2).unwrap();
        let tau = Vector3::new(2e6, 1e6, 5e7);
        let a = r.allocate(&tau, None).unwrap();
        assert!(!a.exact);
        for i in 0..6 {
            assert!(a.u[i] >= cfg.u_min[i] && a.u[i] <= cfg.u_max[i]);
        }
        assert!(r.allocate(&tau, Some(ThrusterFault { index: 7, kind: FaultKind::Loss })).is_err());
        assert!(r.allocate(&tau, Some(ThrusterFault { index: 0, kind: FaultKind::Stall(1e9) })).is_err());
    }
}
