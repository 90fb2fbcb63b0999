//! Fault isolation (thesis Sec 4.5.4, Table 4.4, Fig 4.5) and, beyond the thesis, directional
//! isolation of all six thrusters, including the two azimuths that Table 4.4 cannot separate.
//!
//! * Alarm vector `alm = [PSA1, PSA2, PSA3, Leu1, Leu2]`; fault i is isolated when `alm` equals
//!   column i of Table 4.4 ([`TableIsolator`]). The PSA rows are derived from the raw CUSUM alarms
//!   a_j on the parity residuals r_psa_j ([`psa_alarms`]): `PSA1 = a1 & !a2 & a3`,
//!   `PSA2 = a2 & !a1 & a3`, `PSA3 = a1 & a2 & a3`; applied to Table 4.3 this gives rows 1-3 of Table 4.4.
//! * Leu1 / Leu2 (undefined in the thesis, §8 #21) come from the upward / downward alarms of a
//!   two-sided CUSUM on the yaw component of the Luenberger residual `r_Lue,3`. No linear residual
//!   can give rows 4-5 (no row vector vanishes on f1, f4, f5 and f6: those columns of T_bar span
//!   R^3), so Leu1/Leu2 are sign tests. Two readings ([`LeuReading`]):
//!   - [`LeuReading::Sign`]: Leu1 = up, Leu2 = down, as printed. The signature of thruster i then
//!     depends on the sign of its fault f_i: with this layout Table 4.4 holds for f1, f2, f5, f6 < 0
//!     (loss of forward thrust) and f3, f4 > 0 (loss of a tunnel pushing to port); a fault of the
//!     other sign points at the pair partner.
//!   - [`LeuReading::Normalised`] (default): the table's Leu rows are read as the yaw direction of
//!     a fault of the table's *reference sign* (the sign above, derived in [`FdiChain::new`] from
//!     T_bar, M and Table 4.4, not hard-coded). A fault of the other sign reverses the pair's force
//!     residual too, so when the force CUSUM of the PSA group (r_psa_1 for {1,2} and {5,6}, r_psa_2
//!     for {3,4}) first alarmed in the direction opposite to the reference, Leu1 and Leu2 are
//!     exchanged. The signature of thruster i is then its Table 4.4 column for a fault of either
//!     sign and any operating point, as long as the fault keeps its sign over the window.
//! * Alarms are collected from the first parity alarm on, over `window` samples.
//! * The text's example "thruster 1 isolated when PSA1 = 1 and Leu1 = 1" matches column f2 of the
//!   table (§8 #22); the table is implemented as printed.
//! * [`DirectionalIsolator`]: for a single additive fault the parity residual is
//!   `r = T_bar[:, i] f_i / (s + a)`, i.e. it points along column i whatever the size and sign of the
//!   fault. The candidate whose (scaled) column is closest in angle to r is isolated; this separates
//!   thrusters 5 and 6 (different angles and lever arms: the ratios r2/r1 and r3/r2 differ) and is
//!   independent of the operating point.

use nalgebra::Vector3;

use super::config::{N_THR, TBar, Thrust};
use super::cusum::{Cusum, Direction};
use super::residual::{LuenbergerResidual, ParityResidual};
use crate::error::{MarineError, Result, check};

/// Table 4.3 of the thesis: which residual components (rows X, Y, N) a fault of thruster
/// f1..f6 moves (the zero pattern of `T_bar`, eq 4.6, for the supply layout of Table 4.1).
pub const TABLE_4_3: [[bool; N_THR]; 3] = [
    [true, true, false, false, true, true],
    [false, false, true, true, true, true],
    [true, true, true, true, true, true],
];

/// Table 4.4 of the thesis: rows PSA1, PSA2, PSA3, Leu1, Leu2; columns f1..f6.
pub const TABLE_4_4: [[bool; N_THR]; 5] = [
    [true, true, false, false, false, false],
    [false, false, true, true, false, false],
    [false, false, false, false, true, true],
    [false, true, true, false, false, false],
    [true, false, false, true, true, true],
];

/// PSA alarms of Table 4.4 from the raw parity-residual alarms `a = [a1, a2, a3]`:
/// `[a1 & !a2 & a3, a2 & !a1 & a3, a1 & a2 & a3]` (derived, not stated in the thesis).
pub fn psa_alarms(a: [bool; 3]) -> [bool; 3] {
    [a[0] && !a[1] && a[2], a[1] && !a[0] && a[2], a[0] && a[1] && a[2]]
}

/// Thruster group (bit mask over f1..f6) singled out by the PSA alarms: PSA1 -> {1,2},
/// PSA2 -> {3,4}, PSA3 -> {5,6}; no PSA alarm (or an inconsistent pattern) -> all six.
pub fn psa_group(psa: [bool; 3]) -> u8 {
    match psa {
        [true, false, false] => 0b00_0011,
        [false, true, false] => 0b00_1100,
        [false, false, true] => 0b11_0000,
        _ => 0b11_1111,
    }
}

/// Exact-match isolation against a signature table (Table 4.4 by default).
#[derive(Debug, Clone, PartialEq)]
pub struct TableIsolator {
    table: [[bool; N_THR]; 5],
}

impl Default for TableIsolator {
    fn default() -> Self {
        Self { table: TABLE_4_4 }
    }
}

impl TableIsolator {
    /// Isolator with a custom 5 x 6 signature table (rows = alarms, columns = faults).
    pub fn new(table: [[bool; N_THR]; 5]) -> Self {
        Self { table }
    }

    /// Bit mask of the faults whose column equals `alm` (bit i = fault i + 1).
    pub fn candidates(&self, alm: &[bool; 5]) -> u8 {
        let mut mask = 0u8;
        for j in 0..N_THR {
            if (0..5).all(|r| self.table[r][j] == alm[r]) {
                mask |= 1 << j;
            }
        }
        mask
    }

    /// Zero-based index of the unique fault whose column equals `alm`; `None` when no column or
    /// more than one column matches (f5/f6 with Table 4.4).
    pub fn isolate(&self, alm: &[bool; 5]) -> Option<usize> {
        let m = self.candidates(alm);
        m.is_power_of_two().then(|| m.trailing_zeros() as usize)
    }
}

/// Directional isolation on the parity residual vector (beyond the thesis; see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalIsolator {
    dirs: [Vector3<f64>; N_THR],
    scale: Vector3<f64>,
    max_sine: f64,
}

impl DirectionalIsolator {
    /// The yaw moment-to-force scale (m) when none is given (the binding's `None`).
    pub const YAW_SCALE_M: f64 = 10.0;
    /// The largest sine between a residual and a fault direction accepted as a match when none is
    /// given (the binding's `None`).
    pub const MAX_SINE: f64 = 0.25;

    /// Directions are the columns of `t_bar` with the yaw row divided by `yaw_scale_m` (m, so that
    /// forces and moments are compared on a common scale); a candidate is accepted when the sine of
    /// its angle to r is <= `max_sine` and every other candidate's sine is larger than `max_sine`.
    pub fn new(t_bar: &TBar, yaw_scale_m: f64, max_sine: f64) -> Result<Self> {
        check::positive("isolation.yaw_scale_m", yaw_scale_m)?;
        check::in_range("isolation.max_sine", max_sine, 0.0, 1.0)?;
        let scale = Vector3::new(1.0, 1.0, 1.0 / yaw_scale_m);
        let mut dirs = [Vector3::zeros(); N_THR];
        for (i, d) in dirs.iter_mut().enumerate() {
            let c = t_bar.column(i).component_mul(&scale);
            let n = c.norm();
            if n.is_nan() || n <= 0.0 {
                return Err(MarineError::config(format!("isolation.t_bar[:, {i}]"), "zero column", "a nonzero column"));
            }
            *d = c / n;
        }
        Ok(Self { dirs, scale, max_sine })
    }

    /// Sine of the angle between the scaled residual and each scaled column (1 when r = 0).
    pub fn sines(&self, r: &Vector3<f64>) -> [f64; N_THR] {
        let v = r.component_mul(&self.scale);
        let n = v.norm();
        let mut out = [1.0; N_THR];
        if n > 0.0 && n.is_finite() {
            for (o, d) in out.iter_mut().zip(&self.dirs) {
                let c = (d.dot(&v) / n).clamp(-1.0, 1.0);
                *o = (1.0 - c * c).max(0.0).sqrt();
            }
        }
        out
    }

    /// Zero-based fault index among the `candidates` bit mask, or `None` when ambiguous.
    pub fn isolate(&self, r: &Vector3<f64>, candidates: u8) -> Option<usize> {
        let s = self.sines(r);
        let mut best: Option<usize> = None;
        let mut n_ok = 0;
        for j in (0..N_THR).filter(|j| candidates & (1 << j) != 0) {
            if s[j] <= self.max_sine {
                n_ok += 1;
                if best.is_none_or(|b| s[j] < s[b]) {
                    best = Some(j);
                }
            }
        }
        if n_ok == 1 { best } else { None }
    }
}

/// How the Leu1 / Leu2 rows of Table 4.4 are read from the yaw Luenberger residual (module doc, §8 #21).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LeuReading {
    /// Leu1 = upward, Leu2 = downward CUSUM alarm on r_Lue,3 (as printed; depends on the fault's sign).
    Sign = 0,
    /// Up/down exchanged when the PSA group's force CUSUM first alarmed against the reference direction.
    #[default]
    Normalised = 1,
}

impl LeuReading {
    /// Parses `"sign"` or `"normalised"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "sign" => Ok(Self::Sign),
            "normalised" => Ok(Self::Normalised),
            other => Err(MarineError::config("fdi.leu_reading", other, "\"sign\" or \"normalised\"")),
        }
    }

    /// The name accepted by [`LeuReading::parse`].
    pub fn name(self) -> &'static str {
        match self {
            Self::Sign => "sign",
            Self::Normalised => "normalised",
        }
    }
}

/// Parameters of one CUSUM of the chain (eq 4.62): residual units for mu0, sigma, nu.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CusumParams {
    /// Fault-free mean.
    pub mu0: f64,
    /// Fault-free standard deviation (> 0).
    pub sigma: f64,
    /// Expected change of the mean (> 0).
    pub nu: f64,
    /// Threshold (> 0).
    pub h: f64,
}

/// Configuration of [`FdiChain`] (defaults: [`FdiChainConfig::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FdiChainConfig {
    /// Parity filter pole a (rad/s).
    pub a: f64,
    /// Luenberger poles lambda (rad/s).
    pub lambda: [f64; 3],
    /// Sample time (s).
    pub h: f64,
    /// Two-sided CUSUMs on r_psa_1..3 (N, N, N m).
    pub psa: [CusumParams; 3],
    /// Two-sided CUSUM on r_Lue,3 (rad/s): up = Leu1, down = Leu2.
    pub leu: CusumParams,
    /// Samples after the first alarm during which alarms are collected before isolating (>= 0).
    pub window: usize,
    /// Yaw scaling (m) of [`DirectionalIsolator`].
    pub yaw_scale_m: f64,
    /// Angle acceptance (sine) of [`DirectionalIsolator`].
    pub max_sine: f64,
    /// Reading of the Leu1 / Leu2 rows used for `alm` and `table_fault`.
    pub leu_reading: LeuReading,
}

impl CusumParams {
    /// A CUSUM that never alarms (mu0 = 0, sigma = nu = 1, h = 1e300): the chain of a calibration
    /// run, before the thresholds are designed.
    pub const SILENT: Self = Self { mu0: 0.0, sigma: 1.0, nu: 1.0, h: 1e300 };

    /// Checks the parameters as [`Cusum::new`] does (errors name `{name}.mu0`, `.sigma`, `.nu`, `.h`).
    pub fn validate(&self, name: &str) -> Result<()> {
        check::finite(&format!("{name}.mu0"), self.mu0)?;
        check::positive(&format!("{name}.sigma"), self.sigma)?;
        check::positive(&format!("{name}.nu"), self.nu)?;
        check::positive(&format!("{name}.h"), self.h)?;
        Ok(())
    }
}

impl Default for FdiChainConfig {
    /// The chain before its CUSUM design: parity pole 0.2 rad/s, Luenberger poles 0.2 rad/s,
    /// sample time 0.5 s, window 60 samples (the fault campaign's values), the directional
    /// isolator's [`DirectionalIsolator::YAW_SCALE_M`] and [`DirectionalIsolator::MAX_SINE`], the
    /// default [`LeuReading`], and [`CusumParams::SILENT`] CUSUMs.
    fn default() -> Self {
        Self {
            a: 0.2,
            lambda: [0.2; 3],
            h: 0.5,
            psa: [CusumParams::SILENT; 3],
            leu: CusumParams::SILENT,
            window: 60,
            yaw_scale_m: DirectionalIsolator::YAW_SCALE_M,
            max_sine: DirectionalIsolator::MAX_SINE,
            leu_reading: LeuReading::default(),
        }
    }
}

impl FdiChainConfig {
    /// Checks every field that does not depend on the model (errors name `design.<field>`, the
    /// value and what was expected): the checks [`FdiChain::new`] makes on them, and the window cap.
    pub fn validate(&self) -> Result<()> {
        check::positive("design.a", self.a)?;
        for (i, &l) in self.lambda.iter().enumerate() {
            check::positive(&format!("design.lambda[{i}]"), l)?;
        }
        check::positive("design.h", self.h)?;
        for (i, p) in self.psa.iter().enumerate() {
            p.validate(&format!("design.psa[{i}]"))?;
        }
        self.leu.validate("design.leu")?;
        crate::caps::at_most("design.window", self.window, crate::caps::MAX_STEPS as usize)?;
        check::positive("design.yaw_scale_m", self.yaw_scale_m)?;
        check::in_range("design.max_sine", self.max_sine, 0.0, 1.0)?;
        Ok(())
    }
}

/// Output of one [`FdiChain`] sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdiOutput {
    /// Parity residual r_psa (N, N, N m).
    pub r_psa: Vector3<f64>,
    /// Luenberger residual r_Lue (m/s, m/s, rad/s).
    pub r_lue: Vector3<f64>,
    /// Raw CUSUM alarms on r_psa_1..3 at this sample.
    pub raw: [bool; 3],
    /// Raw Leu1 (up), Leu2 (down) alarms at this sample.
    pub leu_raw: [bool; 2],
    /// CUSUM decision functions of this sample **before reset** `[g+, g-]` of r_psa_1..3 (an
    /// alarm sample shows the value that crossed the threshold).
    pub g_psa: [[f64; 2]; 3],
    /// `[g+, g-]` of r_Lue,3 before reset.
    pub g_leu: [f64; 2],
    /// Latched alarm vector [PSA1, PSA2, PSA3, Leu1, Leu2] (Table 4.4 order) since the first alarm,
    /// Leu rows in the configured [`LeuReading`] (normalised ones once decided).
    pub alm: [bool; 5],
    /// A fault has been detected (some alarm since the last reset).
    pub detected: bool,
    /// The isolation decision has been taken (window elapsed).
    pub decided: bool,
    /// Decision of the thesis' Table 4.4 logic in the configured reading (None: no unique column).
    pub table_fault: Option<usize>,
    /// Table 4.4 decision in each reading: `[Sign, Normalised]`.
    pub table_fault_by_reading: [Option<usize>; 2],
    /// Latched alarm vector in each reading `[Sign, Normalised]` (frozen at the decision).
    pub alm_by_reading: [[bool; 5]; 2],
    /// Decision of the directional isolator inside the PSA group (None: ambiguous / not yet).
    pub fault: Option<usize>,
}

/// Per-sample chain residuals -> CUSUM -> latched alarms -> isolation (Fig 4.4 without the
/// reconfiguration). Allocation-free `step`.
#[derive(Debug, Clone)]
pub struct FdiChain {
    parity: ParityResidual,
    luen: LuenbergerResidual,
    cusum_psa: [Cusum; 3],
    cusum_leu: Cusum,
    table: TableIsolator,
    directional: DirectionalIsolator,
    window: usize,
    reading: LeuReading,
    /// Reference direction (+1 / -1) of the force alarm of each PSA group for which the table's
    /// Leu rows hold (None: the table is not consistent within that pair for this T_bar).
    force_ref: [Option<f64>; 3],
    /// Parity row carrying each group's force ([`force_row`]).
    force_rows: [usize; 3],
    latched: [bool; 3],
    latched_leu: [bool; 2],
    /// Direction (+1 up, -1 down) of the first alarm of each parity CUSUM in the window.
    first_dir: [f64; 3],
    countdown: Option<usize>,
    decision: Option<Decision>,
}

#[derive(Debug, Clone, Copy)]
struct Decision {
    alms: [[bool; 5]; 2],
    table: [Option<usize>; 2],
    fault: Option<usize>,
}

/// Parity row that carries the force of group g (X for the mains and azimuths, Y for the tunnels):
/// the larger of |T_bar[0, i]|, |T_bar[1, i]| for the group's first thruster.
fn force_row(t_bar: &TBar, g: usize) -> usize {
    let i = super::config::PAIRS[g][0];
    usize::from(t_bar[(1, i)].abs() > t_bar[(0, i)].abs())
}

/// Reference force-alarm direction of each pair (module doc, [`LeuReading::Normalised`]): the
/// sign of f_i for which the yaw Luenberger response of thruster i (`yaw_gain[i]` per newton)
/// alarms on the Leu row that Table 4.4 prints for it, times the sign of the group's force row.
fn reference_directions(t_bar: &TBar, yaw_gain: &[f64; N_THR]) -> [Option<f64>; 3] {
    let mut out = [None; 3];
    for (g, o) in out.iter_mut().enumerate() {
        let j = force_row(t_bar, g);
        let dirs: Vec<f64> = super::config::PAIRS[g]
            .iter()
            .map(|&i| {
                let f_sign = if TABLE_4_4[3][i] == (yaw_gain[i] > 0.0) { 1.0 } else { -1.0 };
                f_sign * t_bar[(j, i)].signum()
            })
            .collect();
        if dirs[0] == dirs[1] && yaw_gain.iter().all(|y| *y != 0.0) {
            *o = Some(dirs[0]);
        }
    }
    out
}

impl FdiChain {
    /// Builds the chain for the model `M`, `D`, `T_bar` (see [`ParityResidual::new`]).
    #[allow(non_snake_case)]
    pub fn new(
        M: &nalgebra::Matrix3<f64>,
        D: &nalgebra::Matrix3<f64>,
        t_bar: &TBar,
        cfg: &FdiChainConfig,
    ) -> Result<Self> {
        let mk = |p: &CusumParams| Cusum::new(p.mu0, p.sigma, p.nu, p.h, Direction::Both);
        let luen = LuenbergerResidual::new(M, D, t_bar, &cfg.lambda, cfg.h)?;
        let gain = luen.steady_gain();
        let force_ref = reference_directions(t_bar, &std::array::from_fn(|i| gain[(2, i)]));
        if cfg.leu_reading == LeuReading::Normalised
            && let Some(g) = (0..3).find(|&g| force_ref[g].is_none())
        {
            return Err(MarineError::config(
                "fdi.leu_reading",
                "normalised",
                format!(
                    "a T_bar whose pair {:?} has one reference fault sign for Table 4.4's Leu rows (use \"sign\")",
                    super::config::PAIRS[g].map(|i| i + 1)
                ),
            ));
        }
        Ok(Self {
            parity: ParityResidual::new(M, D, t_bar, cfg.a, cfg.h)?,
            luen,
            cusum_psa: [mk(&cfg.psa[0])?, mk(&cfg.psa[1])?, mk(&cfg.psa[2])?],
            cusum_leu: mk(&cfg.leu)?,
            table: TableIsolator::default(),
            directional: DirectionalIsolator::new(t_bar, cfg.yaw_scale_m, cfg.max_sine)?,
            window: cfg.window,
            reading: cfg.leu_reading,
            force_ref,
            force_rows: std::array::from_fn(|g| force_row(t_bar, g)),
            latched: [false; 3],
            latched_leu: [false; 2],
            first_dir: [0.0; 3],
            countdown: None,
            decision: None,
        })
    }

    /// Alarm vectors `[Sign, Normalised]` of the latched alarms (module doc, [`LeuReading`]).
    fn alarm_vectors(&self) -> [[bool; 5]; 2] {
        let psa = psa_alarms(self.latched);
        let [up, down] = self.latched_leu;
        let sign = [psa[0], psa[1], psa[2], up, down];
        let group = match psa {
            [true, false, false] => Some(0),
            [false, true, false] => Some(1),
            [false, false, true] => Some(2),
            _ => None,
        };
        let swap = group.is_some_and(|g| {
            let observed = self.first_dir[self.force_rows[g]];
            self.force_ref[g].is_some_and(|r| observed != 0.0 && observed != r)
        });
        let norm = if swap { [psa[0], psa[1], psa[2], down, up] } else { sign };
        [sign, norm]
    }

    /// One sample: measured nu (m/s, m/s, rad/s) and the command u (N) held over the next interval.
    pub fn step(&mut self, nu_meas: &Vector3<f64>, u_cmd: &Thrust) -> Result<FdiOutput> {
        let r_psa = self.parity.step(nu_meas, u_cmd)?;
        let r_lue = self.luen.step(nu_meas, u_cmd)?;
        let mut raw = [false; 3];
        let mut g_psa = [[0.0; 2]; 3];
        let mut dir = [0.0; 3];
        for j in 0..3 {
            let c = self.cusum_psa[j].step(r_psa[j])?;
            raw[j] = c.alarm();
            g_psa[j] = [c.g_pos, c.g_neg];
            dir[j] = if c.alarm_up {
                1.0
            } else if c.alarm_down {
                -1.0
            } else {
                0.0
            };
        }
        let l = self.cusum_leu.step(r_lue[2])?;
        let leu_raw = [l.alarm_up, l.alarm_down];
        if self.decision.is_none() {
            if self.countdown.is_none() && raw.iter().any(|&a| a) {
                self.countdown = Some(self.window);
            }
            // alarms are collected over the window only (a Leu alarm before the first parity alarm
            // would otherwise stay latched from the arming on)
            if self.countdown.is_some() {
                for j in 0..3 {
                    self.latched[j] |= raw[j];
                    if self.first_dir[j] == 0.0 {
                        self.first_dir[j] = dir[j];
                    }
                }
                self.latched_leu[0] |= leu_raw[0];
                self.latched_leu[1] |= leu_raw[1];
            }
            if let Some(c) = self.countdown {
                if c == 0 {
                    let alms = self.alarm_vectors();
                    let table = [self.table.isolate(&alms[0]), self.table.isolate(&alms[1])];
                    let fault = self.directional.isolate(&r_psa, psa_group(psa_alarms(self.latched)));
                    self.decision = Some(Decision { alms, table, fault });
                } else {
                    self.countdown = Some(c - 1);
                }
            }
        }
        let (alms, table, fault) = match self.decision {
            Some(d) => (d.alms, d.table, d.fault),
            None => (self.alarm_vectors(), [None; 2], None),
        };
        Ok(FdiOutput {
            r_psa,
            r_lue,
            raw,
            leu_raw,
            g_psa,
            g_leu: [l.g_pos, l.g_neg],
            alm: alms[self.reading as usize],
            alm_by_reading: alms,
            detected: self.countdown.is_some(),
            decided: self.decision.is_some(),
            table_fault: table[self.reading as usize],
            table_fault_by_reading: table,
            fault,
        })
    }

    /// Current (post-reset) CUSUM decision functions: `[(g+, g-); 3]` of r_psa_1..3 and `(g+, g-)`
    /// of r_Lue,3 (Leu1 / Leu2), for plotting against the thresholds.
    pub fn cusum_states(&self) -> ([(f64, f64); 3], (f64, f64)) {
        ([self.cusum_psa[0].state(), self.cusum_psa[1].state(), self.cusum_psa[2].state()], self.cusum_leu.state())
    }

    /// Pole a (rad/s) of the parity filter; with sample time h the residual obeys
    /// `r_k = e^{-a h} r_{k-1} + ((1 - e^{-a h})/a) eps_k` ([`ParityResidual`]).
    pub fn parity_pole(&self) -> f64 {
        self.parity.pole()
    }

    /// Clears alarms, decision and CUSUM states (residual filters keep running).
    pub fn reset_decision(&mut self) {
        self.latched = [false; 3];
        self.latched_leu = [false; 2];
        self.first_dir = [0.0; 3];
        self.countdown = None;
        self.decision = None;
        for c in &mut self.cusum_psa {
            c.reset();
        }
        self.cusum_leu.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::config::supply_six_thrusters;

    #[test]
    fn psa_derivation_maps_table_4_3_onto_rows_1_3_of_table_4_4() {
        for j in 0..6 {
            let psa = psa_alarms([TABLE_4_3[0][j], TABLE_4_3[1][j], TABLE_4_3[2][j]]);
            for r in 0..3 {
                assert_eq!(psa[r], TABLE_4_4[r][j], "row {r} col {j}");
            }
        }
    }

    #[test]
    fn table_isolation_and_the_f5_f6_ambiguity() {
        let iso = TableIsolator::default();
        for j in 0..4 {
            let alm = [0, 1, 2, 3, 4].map(|r| TABLE_4_4[r][j]);
            assert_eq!(iso.isolate(&alm), Some(j));
        }
        let alm5 = [0, 1, 2, 3, 4].map(|r| TABLE_4_4[r][4]);
        assert_eq!(iso.isolate(&alm5), None);
        assert_eq!(iso.candidates(&alm5), 0b11_0000);
        // text example PSA1 & Leu1 is column f2 (§8 #22)
        assert_eq!(iso.isolate(&[true, false, false, true, false]), Some(1));
        assert_eq!(iso.isolate(&[false; 5]), None);
    }

    #[test]
    fn chain_isolates_an_aft_azimuth_loss_that_table_4_4_cannot() {
        let (ad, bd, mut chain) = plant_and_chain(LeuReading::Sign);
        let u = Thrust::from_column_slice(&[8e4, 8e4, 5e4, 5e4, 5e4, 5e4]);
        let mut nu = nalgebra::DVector::<f64>::zeros(3);
        let mut last = None;
        for k in 0..400 {
            let mut uf = u;
            if k >= 200 {
                uf[5] = 0.0; // loss of the aft azimuth
            }
            let out = chain.step(&Vector3::new(nu[0], nu[1], nu[2]), &u).unwrap();
            assert_eq!(out.detected, k > 200, "k {k}");
            last = Some(out);
            nu = &ad * &nu + &bd * nalgebra::DVector::from_column_slice(uf.as_slice());
        }
        let out = last.unwrap();
        assert!(out.decided);
        assert_eq!(out.alm, [false, false, true, false, true]); // column f5 = column f6 of Table 4.4
        assert_eq!(out.table_fault, None);
        assert_eq!(out.fault, Some(5));
    }

    /// The supply vessel's noise-free 3-DOF plant (M, D of eq 4.1) sampled exactly at h = 0.1 s by
    /// the Van Loan ZOH of `(A, M^-1 T_bar)` (the Python tests simulate with scipy's expm instead,
    /// independently of crate::math), and the FDI chain on it with the Leu reading `reading`.
    #[allow(non_snake_case)]
    fn plant_and_chain(reading: LeuReading) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>, FdiChain) {
        use nalgebra::{DMatrix, Matrix3};
        let M = Matrix3::new(6764400.0, 0.0, 0.0, 0.0, 11341200.0, -34015680.0, 0.0, -34015680.0, 4452378192.0);
        let D = Matrix3::new(77071.05, 0.0, 0.0, 0.0, 254678.9, -2034159.1, 0.0, -672584.9, 385007267.6);
        let cfg = supply_six_thrusters();
        let h = 0.1;
        let a = -M.try_inverse().unwrap() * D;
        let b = M.try_inverse().unwrap() * cfg.t_bar;
        let (ad, bd) = crate::math::zoh(
            &DMatrix::from_column_slice(3, 3, a.as_slice()),
            &DMatrix::from_column_slice(3, 6, b.as_slice()),
            h,
        )
        .unwrap();
        let p = CusumParams { mu0: 0.0, sigma: 1e3, nu: 5e3, h: 20.0 };
        let chain_cfg = FdiChainConfig {
            a: 0.5,
            lambda: [0.2; 3],
            h,
            psa: [p, p, CusumParams { sigma: 1e4, nu: 5e4, ..p }],
            leu: CusumParams { mu0: 0.0, sigma: 1e-6, nu: 5e-6, h: 20.0 },
            window: 30,
            yaw_scale_m: 10.0,
            max_sine: 0.25,
            leu_reading: reading,
        };
        (ad, bd, FdiChain::new(&M, &D, &cfg.t_bar, &chain_cfg).unwrap())
    }

    /// The plant and chain of [`plant_and_chain`]; fault `f` (N, constant) on thruster `i` from
    /// sample 200 under the commands `u`; returns the last output after 400 samples.
    fn run_fault(u: &Thrust, i: usize, f: f64, reading: LeuReading) -> FdiOutput {
        let (ad, bd, mut chain) = plant_and_chain(reading);
        let mut nu = nalgebra::DVector::<f64>::zeros(3);
        let mut out = None;
        for k in 0..400 {
            let mut uf = *u;
            if k >= 200 {
                uf[i] += f;
            }
            out = Some(chain.step(&Vector3::new(nu[0], nu[1], nu[2]), u).unwrap());
            nu = &ad * &nu + &bd * nalgebra::DVector::from_column_slice(uf.as_slice());
        }
        out.unwrap()
    }

    #[test]
    fn normalised_leu_reading_isolates_thrusters_1_to_4_for_either_fault_sign() {
        // tunnels pushing to starboard and to port; faults: loss (f = -u) and stuck at 160 % of the
        // command (f = +0.6 u); the sign reading points at the partner for one of the signs
        for tunnel in [5e4, -5e4] {
            let u = Thrust::from_column_slice(&[8e4, 8e4, tunnel, tunnel, 5e4, 5e4]);
            for i in 0..4 {
                for f in [-u[i], 0.6 * u[i]] {
                    let norm = run_fault(&u, i, f, LeuReading::Normalised);
                    let sign = run_fault(&u, i, f, LeuReading::Sign);
                    assert!(norm.decided && sign.decided);
                    assert_eq!(norm.table_fault, Some(i), "thruster {i}, f {f}, alm {:?}", norm.alm);
                    assert_eq!(norm.table_fault_by_reading, sign.table_fault_by_reading);
                    // sign reading: Table 4.4 holds for the reference signs f1, f2 < 0, f3, f4 > 0
                    let reference = if i < 2 { f < 0.0 } else { f > 0.0 };
                    assert_eq!(sign.table_fault, Some(if reference { i } else { i ^ 1 }), "thruster {i}, f {f}");
                }
            }
            // azimuths stay non-isolable by the table in both readings (identical columns f5 = f6)
            for i in [4, 5] {
                for f in [-u[i], 4e4] {
                    let out = run_fault(&u, i, f, LeuReading::Normalised);
                    assert_eq!(out.table_fault_by_reading, [None, None]);
                    assert_eq!(out.fault, Some(i));
                }
            }
        }
    }

    #[test]
    fn reference_directions_follow_from_the_layout_and_the_table() {
        // Luenberger yaw gains of the supply layout: 1 +, 2 -, 3 +, 4 -, 5 +, 6 + (per newton)
        let t = supply_six_thrusters().t_bar;
        let yaw = [1.0, -1.0, 1.0, -1.0, 1.0, 1.0];
        // mains: Table 4.4 gives f1 Leu2 (down), f2 Leu1 (up) -> reference f < 0, X row +1 -> -1;
        // tunnels: f3 Leu1, f4 Leu2 -> f > 0, Y row +1 -> +1; azimuths: Leu2 both -> f < 0 -> -1
        assert_eq!(reference_directions(&t, &yaw), [Some(-1.0), Some(1.0), Some(-1.0)]);
        // a layout in which both members of a pair turn the same way has no single reference sign
        assert_eq!(reference_directions(&t, &[1.0, 1.0, 1.0, -1.0, 1.0, 1.0])[0], None);
        assert_eq!(LeuReading::parse("sign").unwrap(), LeuReading::Sign);
        assert!(LeuReading::parse("up").unwrap_err().to_string().contains("fdi.leu_reading"));
    }

    #[test]
    fn directional_isolation_of_every_column_of_either_sign() {
        let t = supply_six_thrusters().t_bar;
        let iso = DirectionalIsolator::new(&t, 10.0, 0.25).unwrap();
        for j in 0..6 {
            for f in [-2e4, 7e3] {
                let r = t.column(j) * f;
                assert_eq!(iso.isolate(&r, 0b11_1111), Some(j));
                assert_eq!(iso.isolate(&r, 1 << (j ^ 1)), None, "partner must be rejected");
            }
        }
        assert_eq!(iso.isolate(&Vector3::zeros(), 0b11_1111), None);
    }

    #[test]
    fn the_default_config_is_valid_and_validate_names_each_bad_field() {
        let d = FdiChainConfig::default();
        d.validate().unwrap();
        // the directional isolator's own defaults, and CUSUMs that Cusum::new accepts
        assert_eq!((d.yaw_scale_m, d.max_sine), (DirectionalIsolator::YAW_SCALE_M, DirectionalIsolator::MAX_SINE));
        let p = CusumParams::SILENT;
        Cusum::new(p.mu0, p.sigma, p.nu, p.h, Direction::Both).unwrap();
        let bad = [
            (FdiChainConfig { a: 0.0, ..d.clone() }, "design.a"),
            (FdiChainConfig { lambda: [0.2, -0.1, 0.2], ..d.clone() }, "design.lambda[1]"),
            (FdiChainConfig { h: f64::NAN, ..d.clone() }, "design.h"),
            (FdiChainConfig { psa: [p, CusumParams { sigma: 0.0, ..p }, p], ..d.clone() }, "design.psa[1].sigma"),
            (FdiChainConfig { leu: CusumParams { mu0: f64::INFINITY, ..p }, ..d.clone() }, "design.leu.mu0"),
            (FdiChainConfig { max_sine: 1.5, ..d.clone() }, "design.max_sine"),
            (FdiChainConfig { yaw_scale_m: -1.0, ..d.clone() }, "design.yaw_scale_m"),
        ];
        for (c, field) in bad {
            let e = c.validate().unwrap_err().to_string();
            assert!(e.starts_with(&format!("{field}: expected")), "{e}");
        }
    }
}
