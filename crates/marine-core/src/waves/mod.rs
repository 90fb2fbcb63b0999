//! Ocean waves (thesis Ch. 2, Sec 2.3): spectra and moments, WMO sea-state codes, encounter
//! frequency and encounter spectrum, seeded sum-of-sinusoids synthesis, first-order wave loads
//! and motions from RAO tables, and mean / slowly-varying drift.
//!
//! Conventions: one-sided spectra in rad/s (m^2 s); deep water `k = omega^2/g` (eq 2.4);
//! propagation direction `beta` (rad, NED, towards which the waves travel) and encounter angle
//! `chi = beta - psi` (0 = following seas, Fig 2.8).

pub mod encounter;
pub mod quad;
pub mod rao;
pub mod seastate;
pub mod spectrum;
pub mod synthesis;
pub mod wmo;

pub use encounter::{
    EncounterSpectrum, encounter_frequency, encounter_jacobian, encounter_spectrum, max_encounter_frequency,
    singular_frequency, wave_frequencies,
};
pub use rao::{
    Outside, RaoInterpolation, RaoTable, first_order_derivative_series, first_order_series, mean_drift,
    slowly_varying_drift_series,
};
pub use spectrum::{JonswapNormalisation, Spectrum, TorsethaugenModel};
pub use synthesis::{Discretisation, Spreading, SynthesisOptions, WaveField, WaveSeries};
pub use wmo::{SeaStateCode, WMO_SEA_STATES, sea_state_code};
