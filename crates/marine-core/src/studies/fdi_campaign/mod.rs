//! Closed-loop fault campaign for fault-tolerant DP (thesis Sec 4.5, Fig 4.4-4.6; issue 7 item 5):
//! the 76.2 m supply vessel ([`Vessel3::supply`](crate::vessel::Vessel3::supply)) with the six thrusters of Table 4.1 keeps station
//! in a moderate sea under DTVSC (or PID) + wave-filtering EKF; the FDI chain (parity and
//! Luenberger residuals, CUSUM, isolation) watches the loop and the reconfiguration bank c0..c6
//! (eq 4.63) takes over the allocation after an isolated thruster fault.
//!
//! One run ([`simulate_run`]) is the engine [`Simulation`](crate::sim::Simulation) with the DP system of [`system_spec`]
//! ([`DpSystem::build`](crate::dpsystem::DpSystem::build): EKF, law, the reconfiguration bank as its allocation) supervised by the
//! FDI chain ([`FdiSupervisor`], a [`Supervisor`](crate::dpsystem::Supervisor) of the DP system); a campaign
//! ([`run_campaign`]) is every thruster x {loss, stall at each level} x seeds, plus fault-free runs,
//! each fault run simulated with and without reconfiguration, in parallel on an explicit rayon
//! pool. Run `i` uses the seed [`run_seed`]`(master, i)` (SplitMix64 finaliser of
//! `master + (i + 1) 0x9E3779B97F4A7C15`, the rule of every batch), so a run depends only on
//! `(spec, i)` and the table is bit-identical for any number of threads.
//!
//! Choices (the thesis gives no campaign; DESIGN.md §4 "fdicamp"):
//! * **Moderate sea** ([`SeaState::moderate`]): Hs = 2.5 m, w0 = 0.8 rad/s; WF motion of eq (4.4)
//!   on the position/heading measurements with stationary std 0.25 m (0.1 Hs) and 0.5 deg,
//!   lambda = 0.1; mean wind (10 m/s from 30 deg off the starboard bow) + mean wave drift lumped
//!   into the NED bias mean `b0 = (-60 kN, -50 kN, -1.0 MN m)` (eq 4.3), Gauss-Markov variation
//!   std (5 kN, 5 kN, 50 kN m), 300 s; current 0.5 m/s flowing towards south (from ahead). The
//!   required thrust (~(100 kN, 50 kN, 1 MN m)) loads every thruster by >= 24 kN under c0, so a
//!   loss is a detectable fault, and every c_i of the bank meets it with every stall level within
//!   80 % of the ratings (tested). Stall levels -25 %, -10 %, +35 % of the rating: larger ones
//!   (-50 % on a tunnel, +50 % on a main propeller) exceed the layout's capability under the
//!   remaining pair constraints.
//! * **Loop**: plant 0.1 s, control/FDI 0.5 s; DTVSC `lambda1 = -1.6, lambda2 = 0.64,
//!   lambda_u = 0.1`, bias integral mode, `K_p = 0.03 1/s` (stable at full scale only with such a
//!   slow position gain: the equivalent control is a one-sample velocity dead-beat that ignores the
//!   3-5 s thrust lags; `K_p = 0.06` drifts off); PID by pole placement (0.06 rad/s) as an option.
//!   Saturated fallback of the bank weighted with L = [`RECONFIG_YAW_SCALE_M`] (heading kept).
//! * **FDI measurement**: y = nu measured by a velocity sensor (DVL / GNSS-Doppler, LF velocity +
//!   white noise (0.005 m/s, 0.005 m/s, 0.01 deg/s) at the control rate), as eq (4.55) assumes.
//!   The thrust u fed to the residuals is the command passed through the **nominal actuator
//!   model** (a fault-free copy of the thruster bank: first-order lag, limits), averaged over the
//!   control interval (the plant holds thrust per plant step), so healthy thrusters give no residual.
//! * **Environment compensation**: the parity residual also sees the environment load
//!   (`eps = T_bar f + tau_env`). A slow estimate `tau_env_hat` (`+= (h/T) eps_k`, T = 10 s before
//!   arming, [`LoopTuning::track_time`] = 60 s after) is removed by feeding the chain `u + P (T_bar P)^-1 tau_env_hat`; it is
//!   frozen from the first alarm on.
//! * **Arming**: the CUSUMs are held at 0 until `t_arm` (transients); faults are injected at a
//!   uniform random time in `[t_fault_min, t_fault_max]` (ChaCha8, stream 77 of the run seed).
//! * **CUSUM design** ([`design_fdi`]): mu0, sigma of each residual from fault-free calibration runs
//!   (seeds [`run_seed`]`(master ^ 0xCA1B, j)`, disjoint from the campaign's), change
//!   `nu = change_sigmas sigma`, thresholds from Siegmund's ARL so that the three two-sided parity
//!   CUSUMs together give `false_alarms_per_hour` (each: ARL0 = 3 / rate). The residual samples
//!   are correlated at short lags (the parity filter of the sampled velocity noise), so the ARL is
//!   evaluated with the short-horizon long-run standard deviation ([`long_run_std`], Bartlett
//!   window of [`LONG_RUN_LAGS`] = 2 samples; [`threshold_long_run`]). Measured (16 fault-free runs,
//!   2 h, design 20/h, master seeds 7-10): 41, 41, 44, 44 alarms for 40 expected; with the
//!   marginal sigma ~1.7 x the design; a 40-lag window (slow environment residue the short-memory
//!   CUSUM does not integrate) over-corrects (0-38 alarms).
//! * **Isolation** by the directional isolator (all six thrusters) on the running mean of
//!   `r_psa - mu0` since the first alarm: decided when it returns the same unique thruster on
//!   [`CampaignSpec::confirm`] = 10 consecutive samples, else by the chain at the end of the window
//!   (60 samples). The Table 4.4 decision is scored on the chain's own full window (taken when
//!   it ends) in the run with c0 kept, in both Leu readings ([`LeuReading`](crate::fdi::isolation::LeuReading), spec `leu_reading`). The fixed value of the failed
//!   thruster for c_i is estimated from the first alarm on and refined until the window ends: `v_hat = mean(u_i) + (c_i^T S^2 eps_mean)/|S c_i|^2`, `S = diag(1, 1, 1/10 m)`;
//!   `|v_hat| < 10 %` of the thruster's rating -> loss (fixed to 0), else stall at `v_hat`.
//! * **False alarms**: an alarm whose first sample precedes the fault onset is counted as a false
//!   alarm and the chain is reset (no reconfiguration): the campaign measures false alarms without
//!   letting them change the experiment.

/// The seed of run `index` of the campaign (the project's one seed rule, [`crate::parallel::run_seed`]).
pub use crate::parallel::run_seed;

mod outcome;
mod run;
mod spec;
mod supervisor;

pub use outcome::{CampaignResult, CampaignTable, RunOutcome};
pub use run::{
    LONG_RUN_LAGS, campaign_cases, design_fdi, design_fdi_on, fault_time, long_run_std, run_campaign, run_campaign_on,
    run_campaign_with, simulate_run, simulate_run_on, threshold_long_run,
};
pub use spec::{
    CampaignLaw, CampaignSpec, EkfTuning, FaultCase, LoopTuning, SeaState, checked_stall_value, stall_value,
};
pub use supervisor::{FTC_LOG, FdiSupervisor, Plant, RECONFIG_YAW_SCALE_M, ekf_spec, law_spec, system_spec};

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::fdi::Reconfigurator;
    use crate::fdi::config::{N_THR, SUPPLY_U_MAX, SUPPLY_U_MIN, supply_six_thrusters};
    use crate::fdi::cusum::threshold_for_arl;
    use crate::fdi::reconfig::{FaultKind as LawFault, ThrusterFault};
    use crate::vessel::Vessel3;

    #[test]
    fn every_law_of_the_bank_meets_the_moderate_sea_within_limits() {
        // required thrust = -(mean bias + current drag D v_c) at psi = 0 (body = NED)
        let v = Vessel3::supply().unwrap();
        let sea = SeaState::moderate();
        let vc = Vector3::new(
            sea.current_speed * sea.current_direction.cos(),
            sea.current_speed * sea.current_direction.sin(),
            0.0,
        );
        let tau = -(Vector3::from_column_slice(&sea.bias_mean) + v.linearised_damping() * vc);
        let cfg = supply_six_thrusters();
        let r = Reconfigurator::new(cfg.clone(), 76.2).unwrap();
        let a0 = r.allocate(&tau, None).unwrap();
        assert!(a0.exact);
        for i in 0..N_THR {
            assert!(a0.u[i].abs() >= 24e3, "thruster {i} lightly loaded: {}", a0.u[i]);
        }
        let spec = CampaignSpec::default();
        for i in 0..N_THR {
            let mut kinds = vec![LawFault::Loss];
            kinds.extend(spec.stall_fractions.iter().map(|&f| LawFault::Stall(stall_value(i, f))));
            for kind in kinds {
                let a = r.allocate(&tau, Some(ThrusterFault { index: i, kind })).unwrap();
                assert!(a.exact, "c_{} {kind:?} saturates: {:?}", i + 1, a.u);
                // margin: 20 % of each rating left for the dynamics
                for j in (0..N_THR).filter(|&j| j != i) {
                    assert!(
                        a.u[j] <= 0.8 * SUPPLY_U_MAX[j] && a.u[j] >= 0.8 * SUPPLY_U_MIN[j],
                        "c_{} {kind:?}: u{j} = {}",
                        i + 1,
                        a.u[j]
                    );
                }
            }
        }
    }

    #[test]
    fn bad_specs_name_the_field() {
        let s = CampaignSpec { thrusters: vec![0, 6], ..Default::default() };
        assert!(s.validate().unwrap_err().to_string().contains("campaign.thrusters[1]"));
        let s = CampaignSpec { duration: -1.0, ..Default::default() };
        assert!(s.validate().unwrap_err().to_string().contains("campaign.duration"));
        let s = CampaignSpec { stall_fractions: vec![1.5], ..Default::default() };
        assert!(s.validate().unwrap_err().to_string().contains("campaign.stall_fractions[0]"));
        let c = FaultCase { thruster: Some(2), stall: Some(2e5) };
        assert!(c.validate().unwrap_err().to_string().contains("fault.stall"));
        assert!(FaultCase { thruster: Some(9), stall: None }.validate().is_err());
    }

    #[test]
    fn bad_sea_and_ekf_values_name_the_field_the_value_and_the_expectation() {
        let mut s = CampaignSpec::default();
        s.sea.w0 = -0.8;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.starts_with("campaign.sea.w0: expected") && e.contains("-0.8"), "{e}");
        let mut s = CampaignSpec::default();
        s.sea.bias_std[2] = f64::NAN;
        assert!(s.validate().unwrap_err().to_string().starts_with("campaign.sea.bias_std[2]"));
        let mut s = CampaignSpec::default();
        s.ekf.r_pos = 0.0;
        assert!(s.validate().unwrap_err().to_string().starts_with("campaign.ekf.r_pos"));
        let mut s = CampaignSpec::default();
        s.ekf.p0_bias_std[0] = -1.0;
        assert!(s.validate().unwrap_err().to_string().starts_with("campaign.ekf.p0_bias_std[0]"));
    }

    #[test]
    fn fault_times_are_seeded_and_in_the_window() {
        let spec = CampaignSpec::default();
        for i in 0..50 {
            let t = fault_time(&spec, run_seed(1, i));
            assert!((spec.t_fault_min..=spec.t_fault_max).contains(&t), "{t}");
            assert!(((t / spec.dt) - (t / spec.dt).round()).abs() < 1e-9);
            assert_eq!(t, fault_time(&spec, run_seed(1, i)));
        }
        assert_ne!(fault_time(&spec, 1), fault_time(&spec, 2));
    }

    #[test]
    fn checked_stall_values_refuse_a_bad_thruster_or_fraction() {
        // Table 4.1: main propellers [-250, 400] kN, tunnels +-150 kN
        assert_eq!(checked_stall_value(0, -0.25).unwrap(), -62.5e3);
        assert_eq!(checked_stall_value(2, 0.5).unwrap(), 75e3);
        assert!(checked_stall_value(6, 0.5).unwrap_err().to_string().starts_with("fault.thruster:"));
        assert!(checked_stall_value(0, 1.5).unwrap_err().to_string().starts_with("fault.fraction:"));
        assert!(checked_stall_value(0, f64::NAN).unwrap_err().to_string().starts_with("fault.fraction:"));
    }

    #[test]
    fn long_run_std_of_white_noise_is_its_std_and_the_threshold_reduces_to_siegmund() {
        use rand_distr::{Distribution, StandardNormal};
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let x: Vec<f64> = (0..200_000)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut rng);
                2.0 * z
            })
            .collect();
        let s = long_run_std(std::slice::from_ref(&x), 0.0, LONG_RUN_LAGS);
        assert!((s / 2.0 - 1.0).abs() < 0.01, "{s}");
        // MA(1) x_k = e_k - e_{k-1}: g0 = 2, g1 = -1 -> Bartlett(L=2): 2 + 2 (2/3)(-1) = 2/3
        let d: Vec<f64> = x.windows(2).map(|w| (w[1] - w[0]) / 2.0).collect();
        let s = long_run_std(&[d], 0.0, 2);
        assert!((s * s / (2.0 / 3.0) - 1.0).abs() < 0.02, "{}", s * s);
        let h0 = threshold_for_arl(5e3, 0.7, 2.8).unwrap();
        assert!((threshold_long_run(5e3, 0.7, 0.7, 2.8).unwrap() - h0).abs() < 1e-12 * h0);
        // a smaller long-run sigma needs a lower threshold for the same ARL0
        assert!(threshold_long_run(5e3, 0.7, 0.5, 2.8).unwrap() < h0);
    }

    #[test]
    fn reduced_campaign_detects_isolates_and_is_thread_invariant() {
        let spec = CampaignSpec {
            thrusters: vec![1, 4],
            stall_fractions: vec![0.35],
            n_seeds: 1,
            n_fault_free: 1,
            n_calibration: 2,
            ..CampaignSpec::default()
        };
        let a = run_campaign(&spec, 1).unwrap();
        let b = run_campaign(&spec, 2).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(a.table.run, b.table.run);
        assert_eq!(bits(&a.table.max_pos_reconf), bits(&b.table.max_pos_reconf));
        assert_eq!(bits(&a.table.max_pos_noreconf), bits(&b.table.max_pos_noreconf));
        assert_eq!(bits(&a.table.detection_delay), bits(&b.table.detection_delay));
        assert_eq!(a.table.isolated, b.table.isolated);
        let t = &a.table;
        assert_eq!(t.run.len(), 2 * 2 + 1);
        for k in 0..t.run.len() {
            if t.thruster[k] >= 0 {
                assert!(t.detected[k], "run {k}");
                assert_eq!(t.isolated[k], t.thruster[k], "run {k}");
                assert!(t.detection_delay[k] >= 0.0 && t.detection_delay[k] < 60.0);
                assert!(t.max_pos_reconf[k] < 10.0, "run {k}: {}", t.max_pos_reconf[k]);
            } else {
                assert!(!t.detected[k]);
                assert!(t.t_fault[k].is_nan());
            }
        }
    }
}
