//! What a campaign returns: one outcome per run, the table, the FDI design used.

use crate::fdi::isolation::FdiChainConfig;

/// Per-run outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOutcome {
    /// Fault onset (s), NaN for fault-free runs.
    pub t_fault: f64,
    /// A fault was detected at or after the onset.
    pub detected: bool,
    /// First alarm time minus onset (s), NaN if not detected.
    pub detection_delay: f64,
    /// Thruster isolated by the directional isolator (-1: none / ambiguous / not detected).
    pub isolated: i64,
    /// Thruster isolated by the Table 4.4 logic in the design's Leu reading at the end of the
    /// chain's own window (-1: none).
    pub table_isolated: i64,
    /// Table 4.4 decision in each Leu reading `[sign, normalised]` (-1: none).
    pub table_isolated_by_reading: [i64; 2],
    /// Alarm vector of that decision as bits `PSA1 + 2 PSA2 + 4 PSA3 + 8 Leu1 + 16 Leu2`, in
    /// each reading `[sign, normalised]` (-1: no decision).
    pub table_alm: [i64; 2],
    /// False alarms (alarms starting before the onset; every alarm of a fault-free run).
    pub false_alarms: u32,
    /// Estimated fixed thrust of the isolated thruster (N), NaN if none.
    pub stall_estimate: f64,
    /// The allocation was switched to c_i.
    pub reconfigured: bool,
    /// Max horizontal distance from the set-point over `[t_arm, onset)` (m).
    pub max_pos_before: f64,
    /// Max horizontal distance after the onset (fault-free: after `t_arm`) (m).
    pub max_pos: f64,
    /// Max |heading error| after the onset (fault-free: after `t_arm`) (rad).
    pub max_psi: f64,
}

/// Flat campaign table (one entry per run, in run order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CampaignTable {
    /// Run index.
    pub run: Vec<u64>,
    /// Run seed ([`run_seed`](super::run_seed)).
    pub seed: Vec<u64>,
    /// Faulty thruster (zero-based), -1 = fault-free.
    pub thruster: Vec<i64>,
    /// 0 = none, 1 = loss, 2 = stall.
    pub kind: Vec<u8>,
    /// Stall thrust (N), NaN for loss / fault-free.
    pub stall_value: Vec<f64>,
    /// Fault onset (s), NaN for fault-free.
    pub t_fault: Vec<f64>,
    /// Detected after the onset.
    pub detected: Vec<bool>,
    /// Detection delay (s), NaN if not detected.
    pub detection_delay: Vec<f64>,
    /// Directional isolation (-1 none).
    pub isolated: Vec<i64>,
    /// Table 4.4 isolation in the design's Leu reading (-1 none), scored on the chain's own full
    /// window in the run with c0 kept (no isolator's decision changes the loop before it).
    pub table_isolated: Vec<i64>,
    /// Table 4.4 isolation with the sign reading of Leu1 / Leu2 (same run and window).
    pub table_isolated_sign: Vec<i64>,
    /// Table 4.4 isolation with the normalised reading (same run and window).
    pub table_isolated_normalised: Vec<i64>,
    /// Alarm vector of the sign-reading decision (bits, [`RunOutcome::table_alm`]).
    pub table_alm_sign: Vec<i64>,
    /// Alarm vector of the normalised-reading decision (bits).
    pub table_alm_normalised: Vec<i64>,
    /// False alarms.
    pub false_alarms: Vec<u32>,
    /// Estimated fixed thrust of the isolated thruster (N).
    pub stall_estimate: Vec<f64>,
    /// Max distance before the onset (m).
    pub max_pos_before: Vec<f64>,
    /// With reconfiguration: max distance after the onset (m).
    pub max_pos_reconf: Vec<f64>,
    /// With reconfiguration: max |heading error| after the onset (rad).
    pub max_psi_reconf: Vec<f64>,
    /// Without reconfiguration (c0 kept): max distance after the onset (m).
    pub max_pos_noreconf: Vec<f64>,
    /// Without reconfiguration: max |heading error| after the onset (rad).
    pub max_psi_noreconf: Vec<f64>,
    /// False-alarm exposure (s): armed time before the onset, `t_fault - t_arm` (fault-free:
    /// `duration - t_arm`).
    pub monitored: Vec<f64>,
}

/// Result of [`run_campaign`](super::run_campaign): the table and the FDI design used.
#[derive(Debug, Clone)]
pub struct CampaignResult {
    /// One row per run.
    pub table: CampaignTable,
    /// Chain configuration (CUSUM design from the calibration runs).
    pub design: FdiChainConfig,
}
