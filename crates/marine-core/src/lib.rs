//! # marine-core
//!
//! Pure-Rust core of **marine**: simulation, control and fault diagnosis of marine surface
//! vessels, after Raspa (2013), *Advanced strategies for control and fault diagnosis of marine
//! surface vessels* (PhD thesis, UNIVPM), with notation of Fossen (2021) and SNAME (1950).
//!
//! Conventions: SI units and radians everywhere; frames `n` (North-East-Down) and `b` (body:
//! x forward, y starboard, z down); `eta` = position/attitude in `n`, `nu` = body velocities,
//! `tau` = generalised forces. Every random draw comes from an explicit `u64` seed.
//!
//! This crate has no Python dependency; `marine-py` wraps it.

pub mod caps;
pub mod error;
pub mod integrate;
pub mod kinematics;
pub mod math;
pub mod parallel;
pub mod quaternion;

// Environment (thesis Ch. 2, Sec 4.2.2)
pub mod current;
pub mod disturbance;
// Hydrodynamic databases (BEM import) and the 6-DOF Cummins vessel (issue 18)
pub mod hydro;
pub mod seakeeping;
pub mod waves;
pub mod wind;

// Vessel models, actuators, sensors, closed-loop engine (thesis Ch. 2-5)
pub mod actuator;
pub mod metrics;
pub mod naval;
pub mod sensor;
pub mod sim;
pub mod vessel;

// Roll damping (thesis Ch. 3)
pub mod rolldamp;
pub mod rrd;

// Dynamic positioning (thesis Ch. 4-5)
pub mod alloc;
pub mod control;
pub mod estimate;

// Fault diagnosis (thesis Sec 4.5)
pub mod fdi;

// The assembled DP control system (estimator + law + allocation) for the engine
pub mod dpsystem;

// DP capability analysis (DNV-ST-0111 Level 1 style), beyond the thesis
pub mod batch;
pub mod capability;

// Course keeping and manoeuvring: autopilots, wave filtering, zig-zag tests (issue 20)
pub mod course;

// The thesis experiments (case studies of Ch. 3-5), on top of every other layer
pub mod studies;

pub use error::{MarineError, Result};

/// Standard gravity used throughout (thesis and MSS value), m/s^2.
pub const G: f64 = 9.81;
/// Default sea-water density, kg/m^3.
pub const RHO_WATER: f64 = 1025.0;
/// Default air density, kg/m^3.
pub const RHO_AIR: f64 = 1.225;
