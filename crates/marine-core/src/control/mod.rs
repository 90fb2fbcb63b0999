//! Dynamic-positioning controllers (thesis Sec 4.4, eqs 4.20-4.54) and a PID baseline.
//!
//! * [`Dtvsc`]: discrete-time variable-structure control of Theorem 1 with integral action
//!   (eqs 4.26-4.34, 4.52-4.54), producing the force demand for allocation.
//! * [`ReferenceFilter`]: third-order reference model turning step set-points into smooth
//!   `eta_d`, `eta_d_dot`, `eta_d_ddot` (§8 #16).
//! * [`velocity_reference`]: `nu* = R(psi)^T (eta_d_dot + K_p (eta_d - eta))` (§8 #16).
//! * [`Pid`]: nonlinear MIMO PID DP controller with pole-placement gains and optional wind
//!   feed-forward.
//!
//! Heading autopilots (course keeping, issue 20): [`autopilot`] (Nomoto model, heading reference
//! model, PID with feed-forward), [`heading_smc`] (integral sliding mode).

pub mod autopilot;
mod dtvsc;
pub mod heading_smc;
mod pid;
mod reference;

pub use autopilot::{HeadingReference, HeadingSetpoint, Nomoto, PidHeading, PidHeadingGains};
pub use dtvsc::{Dtvsc, DtvscConfig, DtvscOutput, IntegralMode, control_model, design_gains};
pub use heading_smc::{HeadingSmc, HeadingSmcGains};
pub use pid::{Pid, PidConfig, PidForm, PidGains};
pub use reference::{ReferenceFilter, velocity_reference};
