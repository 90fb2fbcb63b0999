//! Hydrodynamic databases from BEM codes and the 6-DOF Cummins vessel built on them (issue 18).
//!
//! * [`data`]: [`HydroData`], one typed, validated, dimensional (SI) database: frequencies,
//!   headings and DOF names explicit; A(w), B(w), A(inf), first-order excitation per heading,
//!   hydrostatic stiffness, rigid-body mass matrix, mean drift.
//! * [`memory`]: the fluid-memory (radiation) kernel `K(jw) = B(w) + jw (A(w) - A(inf))` fitted
//!   per DOF pair to a stable, passive state-space model.
//! * [`cummins`]: Cummins' equation in 6 DOF with that model, restoring, viscous damping,
//!   first-order wave loads for a seeded sea and mean drift.
//!
//! Conventions (the readers in `marine.hydro` convert every source into these; see
//! docs/decisions/hydro.md): body axes x forward, y starboard, z down (Fossen/SNAME), DOF order
//! surge, sway, heave, roll, pitch, yaw; time dependence `Re(X e^{+i w t})` (a positive phase is a
//! lead); the wave heading is the direction the waves come *from*, relative to the bow, measured
//! clockwise seen from above (0 = head seas, pi/2 = waves from starboard), rad in `[0, 2 pi)`;
//! first-order quantities per metre of wave amplitude at the reference point, drift per m^2.

pub mod cummins;
pub mod data;
pub mod memory;

pub use cummins::{CumminsOptions, CumminsVessel, CumminsWind, Kinematics, WaveLoads};
pub use data::{DOF_NAMES, HydroData, HydroInput, MassProperties, Tolerances};
pub use memory::{FitOptions, FluidMemory, PairFit, retardation_from_damping};
