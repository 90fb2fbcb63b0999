//! DP-class-2 consequence analysis along a simulation: for the environmental load acting at each
//! logged time, would the vessel still hold position after the worst failure group?
//!
//! For each sample `k` with logged environmental load `tau_env,k` (body frame, N, N, N m; e.g.
//! the `tau_env_*` channels of a [`crate::sim::Trajectory`], smoothed by the caller) and each
//! failure group `g`, the balance scale `s_k,g = max { s : sum_{i not in g} T_i t_i + s (1 + a)
//! tau_env,k = 0 }` ([`super::max_scale`], exact SOCP); the consequence margin is
//! `s_k = min_g s_k,g` and the alarm is `s_k < 1`.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::{Capability, S_CAP, max_scale};
use crate::error::{MarineError, Result, check};

/// Consequence margins along a load history.
#[derive(Debug, Clone, PartialEq)]
pub struct ConsequenceSeries {
    /// `min_g s_k,g` per sample (capped at [`S_CAP`] when no thrust is needed).
    pub margin: Vec<f64>,
    /// Index (into the groups) of the group that gives the minimum, per sample.
    pub worst_group: Vec<usize>,
}

impl Capability {
    /// Consequence margins for the load history `tau` (body frame, N, N, N m) and the failure
    /// `groups` (thruster indices); samples in parallel, results in order (independent of the
    /// thread count). The dynamic allowance of the environment model multiplies every load.
    pub fn consequence_series(&self, tau: &[Vector3<f64>], groups: &[Vec<usize>]) -> Result<ConsequenceSeries> {
        if groups.is_empty() {
            return Err(MarineError::config("groups", "an empty list", "at least one failure group"));
        }
        for (k, t) in tau.iter().enumerate() {
            check::all_finite(&format!("tau_env[{k}]"), t.as_slice())?;
        }
        let actives: Vec<Vec<_>> = groups.iter().map(|g| self.active(g)).collect::<Result<_>>()?;
        let f = 1.0 + self.env.dynamic_allowance;
        let zero = Vector3::zeros();
        crate::parallel::progress_expect(tau.len());
        let rows: Vec<Result<(f64, usize)>> = tau
            .par_iter()
            .map(|t| {
                let _job = crate::parallel::job("capability consequence series")?;
                let load = t * f;
                let mut best = (S_CAP, 0);
                for (j, a) in actives.iter().enumerate() {
                    let s = max_scale(a, &load, &zero)?.s;
                    if s < best.0 {
                        best = (s, j);
                    }
                }
                Ok(best)
            })
            .collect();
        let mut out =
            ConsequenceSeries { margin: Vec::with_capacity(tau.len()), worst_group: Vec::with_capacity(tau.len()) };
        for r in rows {
            let (s, j) = r?;
            out.margin.push(s);
            out.worst_group.push(j);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{EnvRelation, EnvironmentModel};
    use super::*;
    use crate::actuator::ThrusterSpec;
    use approx::assert_relative_eq;

    #[test]
    fn two_co_located_azimuths_hold_until_the_weaker_one_saturates() {
        // both azimuths at the origin: after losing the stronger one, |F| <= 300 N can be held
        let az = |n: &str, f: f64| ThrusterSpec::azimuth(n, 0.0, 0.0, 0.0, f, 0.0, 0.0);
        let env = EnvironmentModel {
            wind: None,
            drift: None,
            drift_levels: None,
            current: None,
            current_hull: None,
            current_offset: 0.0,
            relation: EnvRelation::new(vec![0.0], vec![0.0], vec![0.0], vec![0.0]).unwrap(),
            dynamic_allowance: 0.0,
        };
        let cap = Capability::new(&[az("a", 300.0), az("b", 500.0)], env).unwrap();
        let tau: Vec<Vector3<f64>> =
            [100.0, 250.0, 299.0, 301.0, 450.0].iter().map(|m: &f64| Vector3::new(m * 0.6, -m * 0.8, 0.0)).collect();
        let c = cap.consequence_series(&tau, &[vec![0], vec![1]]).unwrap();
        for (k, m) in [100.0, 250.0, 299.0, 301.0, 450.0].iter().enumerate() {
            assert_relative_eq!(c.margin[k], 300.0 / m, max_relative = 1e-5);
            assert_eq!(c.worst_group[k], 1);
        }
    }
}
