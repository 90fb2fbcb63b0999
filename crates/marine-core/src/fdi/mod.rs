//! Fault diagnosis, isolation and reconfiguration for DP (thesis Sec 4.5, Figs 4.4-4.6,
//! Tables 4.1-4.4, eqs 4.55-4.63).
//!
//! Architecture (Fig 4.4): residual generation ([`residual`]: parity space and Luenberger observer)
//! -> change detection ([`cusum`], eq 4.62 in the standard Page form) -> isolation logic
//! ([`isolation`], Table 4.4, plus a directional test that also separates the two azimuths)
//! -> reconfiguration ([`reconfig`], bank c0..c6 of eq 4.63). [`structural`] computes detectability
//! and isolability from a signature matrix; [`config`] holds the six-thruster supply-vessel layout.
//! Every per-sample `step` / `allocate` is allocation-free. Faults are additive (eq 4.8):
//! `tau = T_bar (u + f)`, loss `f_i = -u_i`, stall `f_i = u_stall - u_i`.

pub mod config;
pub mod cusum;
pub mod isolation;
pub mod reconfig;
pub mod residual;
pub mod structural;

pub use config::{N_THR, PAIRS, TBar, Thrust, ThrusterConfig, supply_six_thrusters};
pub use cusum::{Cusum, CusumStep, Direction, arl_one_sided, estimate_noise, siegmund_arl, threshold_for_arl};
pub use isolation::{
    CusumParams, DirectionalIsolator, FdiChain, FdiChainConfig, FdiOutput, LeuReading, TABLE_4_3, TABLE_4_4,
    TableIsolator, psa_alarms, psa_group,
};
pub use reconfig::{Allocation, FaultKind, Reconfigurator, ThrusterFault};
pub use residual::{LuenbergerResidual, ParityResidual};
pub use structural::{StructuralReport, analyse};
