//! The naval vessel's reduced sway-roll-yaw model (`crate::naval::ReducedModel`, §2.4) as an
//! [`AffineSystem`], its analysis (Sec 3.2.4-3.2.6) and the thesis case study (Sec 3.2.8).

use nalgebra::{DMatrix, Matrix2, Matrix4, SMatrix, Vector2, Vector5};

use super::fin_rudder_case::{CaseRun, Law, Servo, StudyRow, Timeline, run_case, run_study};
use crate::error::{MarineError, Result, check};
use crate::naval::{FinLimits, FinMachinery, ReducedModel, RudderMachinery};
use crate::rolldamp::affine::{AffineSystem, Perturbed};
use crate::rolldamp::baseline::{FinPd, RudderPid};
use crate::rolldamp::disturbance::{Disturbance, WaveFilter, roll_spectral_rms, tune_filter_gains};
use crate::rolldamp::smc::{MimoSmc, SmcParams, roll_yaw_normal_form};
use crate::rolldamp::zero_dynamics::{
    DEFAULT_TOL, ZeroDynamicsFit, decoupling, decoupling_conditioning, fit_zero_dynamics,
    internal_coordinate_normalised, internal_coordinates, relative_degree,
};
use crate::seakeeping::{RaoMoment, zeta_from_speed};
use crate::waves::encounter::encounter_frequency;

impl AffineSystem<5, 2> for ReducedModel {
    #[inline]
    fn f(&self, x: &Vector5<f64>) -> Vector5<f64> {
        ReducedModel::f(self, x)
    }
    #[inline]
    fn g(&self, _x: &Vector5<f64>) -> SMatrix<f64, 5, 2> {
        ReducedModel::g(self)
    }
    #[inline]
    fn h(&self, x: &Vector5<f64>) -> Vector2<f64> {
        ReducedModel::h(self, x)
    }
}

/// Rudder machinery as a [`Servo`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RudderServo(pub RudderMachinery);

impl Servo for RudderServo {
    #[inline]
    fn step(&self, z: f64, cmd: f64, h: f64) -> f64 {
        self.0.step(z, cmd, h)
    }
    fn limits(&self) -> (f64, f64) {
        (self.0.max_angle, self.0.max_rate)
    }
}

/// Fin machinery at a fixed inflow speed as a [`Servo`] on the fin force `N_fins`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinServo {
    /// Machinery.
    pub machinery: FinMachinery,
    /// Inflow speed, m/s.
    pub speed: f64,
}

impl Servo for FinServo {
    #[inline]
    fn step(&self, z: f64, cmd: f64, h: f64) -> f64 {
        self.machinery.step(z, cmd, self.speed, h)
    }
    fn limits(&self) -> (f64, f64) {
        self.machinery.force_limits(self.speed)
    }
}

/// Thesis internal coordinate (eqs 3.71-3.73): `[alpha, beta, gamma = 1, 0, 0]` from the columns
/// of `g`: `alpha = (g1_2 g2_3 - g1_3 g2_2)/(g1_1 g2_2 - g1_2 g2_1)`,
/// `beta = (g1_3 g2_1 - g1_1 g2_3)/(g1_1 g2_2 - g1_2 g2_1)` (gj_i = entry i of column j).
pub fn thesis_eta_row(g: &SMatrix<f64, 5, 2>) -> Result<Vector5<f64>> {
    let (g11, g12, g13) = (g[(0, 0)], g[(1, 0)], g[(2, 0)]);
    let (g21, g22, g23) = (g[(0, 1)], g[(1, 1)], g[(2, 1)]);
    let den = g11 * g22 - g12 * g21;
    if den == 0.0 || !den.is_finite() {
        return Err(MarineError::numerical("rolldamp.thesis_eta_row", format!("g1_1 g2_2 - g1_2 g2_1 = {den}")));
    }
    Ok(Vector5::new((g12 * g23 - g13 * g22) / den, (g13 * g21 - g11 * g23) / den, 1.0, 0.0, 0.0))
}

/// Analysis of the vessel at a state (Sec 3.2.4-3.2.6).
#[derive(Debug, Clone, PartialEq)]
pub struct VesselAnalysis {
    /// Relative degree vector (eq 3.59).
    pub relative_degree: [usize; 2],
    /// Decoupling matrix A(x) (eq 3.60), row-major.
    pub decoupling: [[f64; 2]; 2],
    /// `det A(x)`.
    pub det: f64,
    /// Reciprocal condition number of A(x).
    pub rcond: f64,
    /// `a11 a22 - a12 a21` of eq 3.61 (geometry condition).
    pub geometry_det: f64,
    /// `cos(phi)` of eq 3.62.
    pub cos_phi: f64,
    /// Thesis internal coordinate `[alpha, beta, gamma, 0, 0]` (eqs 3.71-3.73).
    pub eta_row: [f64; 5],
    /// Generic internal coordinate from the null space of `g^T` (unit norm).
    pub eta_row_generic: [f64; 5],
    /// `max_j |L_gj eta|` (should vanish to rounding).
    pub lg_eta: f64,
    /// Zero-dynamics fit in the thesis coordinate.
    pub zero_dynamics: ZeroDynamicsFit,
}

/// Analyses `model` at `x0`: relative degree, A(x0), eqs 3.61-3.62, internal coordinate and the
/// zero dynamics on `|eta| <= eta_max` (thesis coordinate; `n` grid points).
pub fn analyse(model: &ReducedModel, x0: &Vector5<f64>, eta_max: f64, n: usize) -> Result<VesselAnalysis> {
    let r = relative_degree(model, x0, DEFAULT_TOL)?;
    let (a, _) = decoupling(model, x0, &r);
    let (det, rcond) = decoupling_conditioning(&a);
    let g = model.g();
    let geometry_det = g[(1, 0)] * g[(2, 1)] - g[(1, 1)] * g[(2, 0)];
    let w = thesis_eta_row(&g)?;
    let wn = internal_coordinate_normalised(&g, &[3, 4], 2)?;
    let wg = if r == [2, 2] { internal_coordinates(model, x0, &r)? } else { DMatrix::zeros(1, 5) };
    let lg = g.transpose() * w;
    let wd = DMatrix::from_row_slice(1, 5, w.as_slice());
    let zd = fit_zero_dynamics(model, &r, &wd, eta_max, n)?;
    debug_assert!((wn - w).abs().max() <= 1e-12 * w.abs().max());
    Ok(VesselAnalysis {
        relative_degree: r,
        decoupling: [[a[(0, 0)], a[(0, 1)]], [a[(1, 0)], a[(1, 1)]]],
        det,
        rcond,
        geometry_det,
        cos_phi: x0[3].cos(),
        eta_row: [w[0], w[1], w[2], w[3], w[4]],
        eta_row_generic: [wg[(0, 0)], wg[(0, 1)], wg[(0, 2)], wg[(0, 3)], wg[(0, 4)]],
        lg_eta: lg.abs().max(),
        zero_dynamics: zd,
    })
}

/// Disturbance model of the study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DisturbanceKind {
    /// Filtered white noise (thesis), gains tuned to the RAO roll (see [`crate::rolldamp::disturbance`]).
    Filter {
        /// Relative damping lambda of the wave-response filters.
        lambda: f64,
        /// Target open-loop yaw-rate RMS = `yaw_rate_ratio |sin(2 chi)|` x the RAO roll-rate RMS
        /// [ASSUMED: no yaw RAO in the thesis; the first-order yaw moment of a fore-aft
        /// symmetric slender hull vanishes in beam, head and following seas].
        yaw_rate_ratio: f64,
    },
    /// RAO roll moment (sum of sinusoids) in the fin channel.
    Rao {
        /// Number of components.
        n: usize,
        /// Lowest wave frequency, rad/s.
        w_min: f64,
        /// Highest wave frequency, rad/s.
        w_max: f64,
    },
}

impl DisturbanceKind {
    /// By name: "filter" (`lambda`, `yaw_rate_ratio`) or "rao" (`n` components on
    /// [`w_min`, `w_max`] rad/s).
    pub fn parse(name: &str, lambda: f64, yaw_rate_ratio: f64, n: usize, w_min: f64, w_max: f64) -> Result<Self> {
        let choices = [("filter", Self::Filter { lambda, yaw_rate_ratio }), ("rao", Self::Rao { n, w_min, w_max })];
        check::one_of("disturbance", name, &choices)
    }
}

/// Configuration of the fin/rudder study (defaults: [`StudyConfig::thesis`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StudyConfig {
    /// Cruise speed U, m/s (7).
    pub speed: f64,
    /// Sea states `(Hs m, T1 s)`.
    pub seas: Vec<(f64, f64)>,
    /// Encounter angles chi, rad.
    pub chis: Vec<f64>,
    /// Time line.
    pub timeline: Timeline,
    /// Rudder machinery.
    pub rudder: RudderMachinery,
    /// Fin limits (angle- or force-based, §8 #10).
    pub fin_limits: FinLimits,
    /// Fin servo lag, s.
    pub fin_time_constant: f64,
    /// Seakeeping-model roll frequency for the RAO target, rad/s (0.9572, §2.2).
    pub rao_w0: f64,
    /// Upper wave frequency of the RAO roll targets (spectral RMS of roll and roll rate), rad/s.
    pub roll_w_max: f64,
    /// Disturbance model.
    pub disturbance: DisturbanceKind,
    /// MIMO law parameters; `w_bound` is overwritten per case by `w_sigma_factor` x the
    /// disturbance standard deviation.
    pub smc: SmcParams,
    /// Bound factor on the disturbance std.
    pub w_sigma_factor: f64,
    /// Nominal-model error: drift scale `delta_f` and input-column scales `delta_g`.
    pub nominal_delta_f: f64,
    /// Input-column relative errors of the nominal model.
    pub nominal_delta_g: [f64; 2],
    /// PID baseline `(w_n rad/s, zeta, w_i 1/s)`.
    pub pid: (f64, f64, f64),
    /// Fin PD baseline `(k_phi rad/s^2/rad, k_p 1/s)`.
    pub fin_pd: (f64, f64),
}

impl StudyConfig {
    /// The thesis' set-up (Sec 3.2.8) with our choices for everything it does not give.
    pub fn thesis() -> Self {
        Self {
            speed: 7.0,
            seas: vec![(0.3, 6.0), (2.5, 7.5)],
            chis: vec![45f64.to_radians(), 90f64.to_radians(), 135f64.to_radians()],
            timeline: Timeline::thesis(10),
            rudder: RudderMachinery::default(),
            fin_limits: FinLimits::Angle { max_angle: 28.8f64.to_radians(), max_rate: 23f64.to_radians() },
            fin_time_constant: 0.1,
            rao_w0: 0.9571779259247462,
            roll_w_max: 5.0,
            disturbance: DisturbanceKind::Filter { lambda: 0.1, yaw_rate_ratio: 0.1 },
            smc: SmcParams {
                lambda: [0.8, 0.1],
                epsilon: [0.002, 0.01],
                eta: [0.01, 0.001],
                rho_f: 0.06,
                d_f: [0.0, 0.0],
                delta_g: 0.12,
                w_bound: [0.0, 0.0],
                bandwidth: [10.0, 0.0],
            },
            w_sigma_factor: 3.0,
            nominal_delta_f: 0.05,
            nominal_delta_g: [-0.1, 0.1],
            pid: (0.1, 0.9, 0.02),
            fin_pd: (0.0, 1.0),
        }
    }

    /// Validates the fields that the components do not validate themselves.
    pub fn validate(&self) -> Result<()> {
        check::positive("speed", self.speed)?;
        for (i, (hs, t1)) in self.seas.iter().enumerate() {
            check::positive(&format!("seas[{i}].hs"), *hs)?;
            check::positive(&format!("seas[{i}].t1"), *t1)?;
        }
        for (i, c) in self.chis.iter().enumerate() {
            check::in_range(&format!("chis[{i}]"), *c, 0.0, std::f64::consts::PI)?;
        }
        check::positive("rao_w0", self.rao_w0)?;
        check::positive("roll_w_max", self.roll_w_max)?;
        check::non_negative("w_sigma_factor", self.w_sigma_factor)?;
        check::in_range("nominal_delta_f", self.nominal_delta_f, -0.5, 0.5)?;
        check::in_range("nominal_delta_g[0]", self.nominal_delta_g[0], -0.5, 0.5)?;
        check::in_range("nominal_delta_g[1]", self.nominal_delta_g[1], -0.5, 0.5)?;
        if let DisturbanceKind::Filter { lambda, yaw_rate_ratio } = self.disturbance {
            check::positive("disturbance.lambda", lambda)?;
            check::non_negative("disturbance.yaw_rate_ratio", yaw_rate_ratio)?;
        }
        self.timeline.validate()?;
        self.smc.validate()
    }

    /// Cases in order (sea-state major, then angle): `(Hs, T1, chi)`.
    pub fn cases(&self) -> Vec<(f64, f64, f64)> {
        self.seas.iter().flat_map(|&(hs, t1)| self.chis.iter().map(move |&c| (hs, t1, c))).collect()
    }
}

/// Per-case disturbance set-up: RAO targets, filter gains / RAO parameters, std of `w_H`.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSetup {
    /// `(Hs, T1, chi)`.
    pub sea: (f64, f64, f64),
    /// RAO-model roll RMS target, rad.
    pub target_phi: f64,
    /// RAO-model roll-rate RMS, rad/s.
    pub target_p: f64,
    /// Filter centre frequency (encounter frequency of the spectral peak), rad/s.
    pub omega_e: f64,
    /// Filter gains `[K1, K2]`.
    pub gains: [f64; 2],
    /// Standard deviation of `w_H` `[rad, N]`.
    pub w_std: [f64; 2],
}

/// Vessel, servos, nominal model and per-case set-ups of a study.
#[derive(Debug, Clone)]
pub struct NavalStudy {
    /// Configuration.
    pub config: StudyConfig,
    /// Plant.
    pub plant: ReducedModel,
    /// Nominal model used by the controllers.
    pub nominal: Perturbed<ReducedModel>,
    /// Rudder servo.
    pub rudder: RudderServo,
    /// Fin servo.
    pub fins: FinServo,
    /// Cases.
    pub setups: Vec<CaseSetup>,
}

impl NavalStudy {
    /// Builds the study for the MSS naval vessel at `config.speed`.
    pub fn new(config: StudyConfig) -> Result<Self> {
        config.validate()?;
        let plant = ReducedModel::mss(config.speed)?;
        let nominal =
            Perturbed { inner: plant.clone(), delta_f: config.nominal_delta_f, delta_g: config.nominal_delta_g };
        let rudder = RudderServo(config.rudder);
        let fm = FinMachinery::new(config.fin_limits, config.fin_time_constant, *plant.fins(), plant.params().rho)?;
        let fins = FinServo { machinery: fm, speed: config.speed };
        let (a5, b5, _, _) = plant.linearise(&Vector5::zeros());
        let a4: Matrix4<f64> = a5.fixed_view::<4, 4>(0, 0).into_owned();
        let b4: SMatrix<f64, 4, 2> = b5.fixed_view::<4, 2>(0, 0).into_owned();
        let zeta = zeta_from_speed(config.speed)?;
        let mut setups = Vec::new();
        for (c, (hs, t1, chi)) in config.cases().into_iter().enumerate() {
            let (target_phi, target_p) =
                roll_spectral_rms(hs, t1, chi, config.speed, config.rao_w0, zeta, config.roll_w_max, 20001)?;
            let phi2 = target_phi * target_phi;
            if phi2.is_nan() || phi2 <= 0.0 {
                // the roll RAO vanishes at chi = 0 (and its square underflows next to it): no
                // roll disturbance to tune a filter to, nor a roll reduction to measure
                return Err(MarineError::config(
                    format!("chis[{}]", c % config.chis.len()),
                    chi,
                    format!(
                        "an encounter angle (rad) at which the sea excites roll (RMS roll target {target_phi:e} rad)"
                    ),
                ));
            }
            let wp = 4.848886 / t1;
            let omega_e = encounter_frequency(wp, config.speed, chi).abs();
            let (gains, w_std) = match config.disturbance {
                DisturbanceKind::Filter { lambda, yaw_rate_ratio } => {
                    let k = tune_filter_gains(
                        &a4,
                        &b4,
                        omega_e,
                        lambda,
                        target_phi,
                        yaw_rate_ratio * (2.0 * chi).sin().abs() * target_p,
                    )?;
                    let sd = |kk: f64| kk / (4.0 * lambda * omega_e).sqrt();
                    (k, [sd(k[0]), sd(k[1])])
                }
                DisturbanceKind::Rao { n, w_min, w_max } => {
                    let m = RaoMoment::new(
                        hs,
                        t1,
                        chi,
                        config.speed,
                        plant.params().roll_stiffness(),
                        w_min,
                        w_max,
                        n,
                        config.timeline.h,
                        0,
                    )?;
                    let l_fin = plant.t_cs()[(1, 1)];
                    ([0.0, 0.0], [0.0, m.std() / l_fin])
                }
            };
            setups.push(CaseSetup { sea: (hs, t1, chi), target_phi, target_p, omega_e, gains, w_std });
        }
        Ok(Self { config, plant, nominal, rudder, fins, setups })
    }

    /// Disturbance of case `c` with `seed`.
    pub fn disturbance(&self, c: usize, seed: u64) -> Result<Disturbance> {
        let s = self.setups.get(c).ok_or_else(|| MarineError::config("case", c, format!("< {}", self.setups.len())))?;
        let h = self.config.timeline.h;
        match self.config.disturbance {
            DisturbanceKind::Filter { lambda, .. } => {
                let f1 = WaveFilter::new(s.omega_e, lambda, s.gains[0], h)?;
                let f2 = WaveFilter::new(s.omega_e, lambda, s.gains[1], h)?;
                Ok(Disturbance::filtered([f1, f2], seed))
            }
            DisturbanceKind::Rao { n, w_min, w_max } => {
                let (hs, t1, chi) = s.sea;
                let m = RaoMoment::new(
                    hs,
                    t1,
                    chi,
                    self.config.speed,
                    self.plant.params().roll_stiffness(),
                    w_min,
                    w_max,
                    n,
                    h,
                    seed,
                )?;
                Ok(Disturbance::Rao { moment: m, l_fin: self.plant.t_cs()[(1, 1)] })
            }
        }
    }

    /// The three controllers of case `c`: `[mimo_smc, rudder_pid, fin_pd]`.
    pub fn laws(&self, c: usize) -> Result<Vec<Law<Perturbed<ReducedModel>>>> {
        let s = self.setups.get(c).ok_or_else(|| MarineError::config("case", c, format!("< {}", self.setups.len())))?;
        let mut prm = self.config.smc;
        prm.w_bound = [self.config.w_sigma_factor * s.w_std[0], self.config.w_sigma_factor * s.w_std[1]];
        let smc = MimoSmc::new(self.nominal.clone(), prm)?;
        let (_, g0) = roll_yaw_normal_form(&self.nominal, &Vector5::zeros());
        let (wn, z, wi) = self.config.pid;
        let pid = RudderPid::new(wn, z, wi, &g0, self.config.rudder.max_angle)?;
        let (kphi, kp) = self.config.fin_pd;
        let fpd = FinPd::new(kphi, kp, &g0)?;
        Ok(vec![Law::Mimo(smc), Law::RudderPid(pid), Law::FinPd(fpd)])
    }

    /// One recorded run of case `c`, controller `law` (0 = MIMO, 1 = PID, 2 = fin PD, 3 = open).
    pub fn run(&self, c: usize, law: usize, seed: u64) -> Result<CaseRun> {
        let laws = self.laws(c)?;
        let open = Law::Open;
        let l = if law == 3 { &open } else { laws.get(law).ok_or_else(|| MarineError::config("law", law, "0..=3"))? };
        let w = thesis_eta_row(&self.plant.g())?;
        run_case(&self.plant, l, &self.rudder, &self.fins, self.disturbance(c, seed)?, &self.config.timeline, Some(&w))
    }

    /// The whole study on `threads` threads: rows ordered by case, seed, controller.
    pub fn run_all(&self, seeds: &[u64], threads: usize) -> Result<Vec<StudyRow>> {
        let laws = (0..self.setups.len()).map(|c| self.laws(c)).collect::<Result<Vec<_>>>()?;
        run_study(
            &self.plant,
            &laws,
            &self.rudder,
            &self.fins,
            self.setups.len(),
            seeds,
            |c, sd| self.disturbance(c, sd),
            &self.config.timeline,
            threads,
        )
    }
}

/// 2x2 helper re-exported for the bindings: `G_hat(0)` of the nominal model.
pub fn nominal_g0(study: &NavalStudy) -> Matrix2<f64> {
    roll_yaw_normal_form(&study.nominal, &Vector5::zeros()).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rolldamp::lie::{DEFAULT_STEP, lie_g_lie_f_pow};
    use crate::rolldamp::zero_dynamics::{simulate_zero_output, state_on_zero_output, zero_dynamics_rhs};
    use nalgebra::DVector;

    fn model() -> ReducedModel {
        ReducedModel::mss(7.0).unwrap()
    }

    #[test]
    fn an_encounter_angle_without_roll_excitation_is_a_config_error_naming_it() {
        // the roll RAO is proportional to sin(chi): zero in following seas, and its square
        // underflows at chi = 1e-300; beside them the thesis angles build
        for (chi, bad) in [(0.0, true), (1e-300, true), (1e-6, false), (std::f64::consts::PI, false)] {
            let config = StudyConfig { chis: vec![std::f64::consts::FRAC_PI_4, chi], ..StudyConfig::thesis() };
            match NavalStudy::new(config) {
                Err(MarineError::Config { field, .. }) if bad => assert_eq!(field, "chis[1]"),
                Ok(study) if !bad => assert!(study.setups.iter().all(|s| s.target_phi > 0.0)),
                other => panic!("chi = {chi}: {:?}", other.err()),
            }
        }
    }

    #[test]
    fn relative_degree_is_2_2_at_rest_and_off_equilibrium() {
        let m = model();
        for x in [Vector5::zeros(), Vector5::new(0.3, 0.05, -0.02, 0.2, 0.1)] {
            assert_eq!(relative_degree(&m, &x, DEFAULT_TOL).unwrap(), [2, 2]);
        }
    }

    #[test]
    fn decoupling_matrix_matches_eq_3_60_and_is_nonsingular() {
        // eq 3.60: A = [g1_2, g2_2; g1_3 cos(phi), g2_3 cos(phi)] (entries of g = M^-1 T_cs)
        let m = model();
        let g = m.g();
        let x = Vector5::new(0.2, 0.01, 0.02, 0.3, 0.0);
        let (a, _) = decoupling(&m, &x, &[2, 2]);
        let c = 0.3f64.cos();
        let want = Matrix2::new(g[(1, 0)], g[(1, 1)], g[(2, 0)] * c, g[(2, 1)] * c);
        // r sin(phi) g_4j vanishes because row 4 of g is zero
        assert!((a - want).abs().max() <= 1e-9 * want.abs().max(), "{a} vs {want}");
        // eq 3.61 (geometry) and 3.62 (cos phi)
        let geo = g[(1, 0)] * g[(2, 1)] - g[(1, 1)] * g[(2, 0)];
        assert!(geo.abs() > 1e-3 * (g[(1, 0)] * g[(2, 1)]).abs().max((g[(1, 1)] * g[(2, 0)]).abs()));
        assert!((a.determinant() - geo * c).abs() <= 1e-9 * geo.abs());
    }

    #[test]
    fn internal_coordinate_is_annihilated_by_g_to_machine_precision() {
        let m = model();
        let g = m.g();
        let w = thesis_eta_row(&g).unwrap();
        for j in 0..2 {
            let lg = w.dot(&g.column(j));
            let scale = w.abs().dot(&g.column(j).abs());
            assert!(lg.abs() <= 4.0 * f64::EPSILON * scale, "L_g{j} eta = {lg} (scale {scale})");
        }
        // the general construction spans the same direction modulo span(d xi) = {e2, e3, e4, e5}
        let wg = internal_coordinates(&m, &Vector5::zeros(), &[2, 2]).unwrap();
        let ratio = wg[(0, 1)] - w[1] * wg[(0, 0)] / w[0];
        let lg: f64 = (0..5).map(|k| wg[(0, k)] * g[(k, 0)]).sum();
        assert!(lg.abs() < 1e-15 && wg[(0, 0)].abs() > 1e-3, "{wg} {ratio}");
        // the thesis normalisation equals the generic normalised solve
        let wn = internal_coordinate_normalised(&g, &[3, 4], 2).unwrap();
        assert!((wn - w).abs().max() <= 1e-14 * w.abs().max());
    }

    #[test]
    fn zero_dynamics_are_minimum_phase_of_the_thesis_form() {
        let a = analyse(&model(), &Vector5::zeros(), 2.0, 21).unwrap();
        let z = &a.zero_dynamics;
        assert!(z.a > 0.0 && z.b > 0.0 && z.minimum_phase, "{z:?}");
        assert!(z.residual_rms < 1e-10 * z.q_max, "fit residual {}", z.residual_rms);
    }

    #[test]
    fn zero_dynamics_match_the_full_model_held_on_zero_output() {
        // start on xi = 0 with eta0 = 1.5, simulate the full 5-state model under the zeroing
        // input, and compare eta(t) with an RK4 integration of the scalar q(0, eta).
        let m = model();
        let r = [2, 2];
        let w = thesis_eta_row(&m.g()).unwrap();
        let wd = DMatrix::from_row_slice(1, 5, w.as_slice());
        let x0 = state_on_zero_output(&m, &r, &wd, &DVector::from_element(1, 1.5), &Vector5::zeros()).unwrap();
        let (h, n) = (0.05, 400);
        let xs = simulate_zero_output(&m, &r, &x0, h, n, 1.0).unwrap();
        let q = |e: f64| zero_dynamics_rhs(&m, &r, &wd, e, &Vector5::zeros()).unwrap().0;
        let mut e = 1.5;
        for k in 0..n {
            if k % 40 == 0 {
                let eta = w.dot(&xs[k]);
                assert!((eta - e).abs() < 1e-9, "t = {}: full {eta} vs zero dynamics {e}", h * k as f64);
                assert!(xs[k][3].abs() < 1e-10 && xs[k][4].abs() < 1e-10, "y left 0: {:?}", xs[k]);
            }
            let k1 = q(e);
            let k2 = q(e + 0.5 * h * k1);
            let k3 = q(e + 0.5 * h * k2);
            let k4 = q(e + h * k3);
            e += h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4);
        }
        assert!(e < 1.5 * 0.5, "eta decays: {e}");
    }

    #[test]
    fn numerical_decoupling_row_equals_g_rows() {
        let m = model();
        let x = Vector5::new(-0.4, 0.02, 0.01, -0.1, 0.0);
        let row = lie_g_lie_f_pow(&m, 0, 1, &x, DEFAULT_STEP);
        let g = m.g();
        assert!(
            (row[0] - g[(1, 0)]).abs() <= 1e-12 * g[(1, 0)].abs()
                && (row[1] - g[(1, 1)]).abs() <= 1e-12 * g[(1, 1)].abs()
        );
    }

    #[test]
    fn table_3_1_interpolation() {
        assert!((zeta_from_speed(15.0 * 1852.0 / 3600.0).unwrap() - 0.122).abs() < 1e-12);
        assert!((zeta_from_speed(7.0).unwrap() - 0.12058).abs() < 1e-4);
    }
}
