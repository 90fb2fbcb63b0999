//! One-sided wave-elevation spectra S(omega) [m^2 s] and their moments (thesis Sec 2.3.1).
//!
//! A [`Spectrum`] is built only through validating constructors (`Result`), so every value of
//! the type is a usable sea state. Frequencies are angular, rad/s; `S(omega) = 0` for
//! `omega <= 0`.
//!
//! * ITTC / Modified Pierson-Moskowitz, eq (2.7): `S = A w^-5 exp(-B w^-4)`, built from
//!   `T1` exactly as printed (`A = 172.75 Hs^2/T1^4`, `B = 691/T1^4`), or from `Tz`, `Tp`,
//!   `w0` with the exact conversions of the closed-form moments (always `A = B Hs^2/4`, so
//!   `m0 = Hs^2/16` exactly).
//! * Pierson-Moskowitz (1964), wind-speed form: `A = 8.1e-3 g^2`, `B = 0.74 (g/U19.5)^4`.
//! * JONSWAP (DNV-RP-C205 form): `S = alpha (5/16) Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4) gamma^r`,
//!   `r = exp(-(w - wp)^2 / (2 sigma^2 wp^2))`, `sigma = 0.07` (w <= wp) / `0.09`; `alpha`
//!   is 1, the DNV factor `1 - 0.287 ln gamma`, or the exact numerical factor giving `Hm0 = Hs`.
//! * Torsethaugen double-peaked: Torsethaugen & Haver (2004), "Simplified double peak spectral
//!   model for ocean waves" (ISOPE), as summarised in DNV-RP-C205 Sec 3.5.7 (see
//!   [`Spectrum::torsethaugen`] for the formulas).

use std::f64::consts::{PI, TAU};

use super::quad;
use crate::G;
use crate::error::{MarineError, Result, check};

/// Gamma(3/4).
const GAMMA_3_4: f64 = 1.2254167024651776451;
/// Gamma(1/4).
const GAMMA_1_4: f64 = 3.6256099082219083119;
/// Relative tolerance of the numerical moments (documented accuracy; see `quad`).
pub const MOMENT_REL_TOL: f64 = 1e-11;
/// Absolute accuracy of [`Spectrum::autocorrelation`] as a fraction of `m0`: half is the bound
/// on the dropped tail `int_W^inf S`, half the quadrature's.
pub const AUTOCORRELATION_TOL: f64 = 1e-7;
/// Most quadrature panels (half periods of `cos(omega lag)` up to the cut-off) of one lag of
/// [`Spectrum::autocorrelation`]: the cap on `|lag|` (about 2e5 pi / W s for the cut-off `W`).
pub const MAX_AUTOCORRELATION_PANELS: usize = 200_000;

/// Normalisation of the JONSWAP spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JonswapNormalisation {
    /// `alpha = 1`: the PM shape times the peak enhancement (Hm0 > Hs for gamma > 1).
    None,
    /// `alpha = 1 - 0.287 ln(gamma)` (DNV-RP-C205 eq 3.5.5); Hm0 within ~1 % of Hs for 1 <= gamma <= 7
    /// (default).
    #[default]
    Dnv,
    /// `alpha` computed by quadrature so that `4 sqrt(m0) = Hs` to the quadrature tolerance.
    Exact,
}

impl JonswapNormalisation {
    /// By name: "none", "dnv" or "exact"; None is the default (DNV).
    pub fn parse(name: Option<&str>) -> Result<Self> {
        let choices = [("none", Self::None), ("dnv", Self::Dnv), ("exact", Self::Exact)];
        name.map_or(Ok(Self::default()), |n| check::one_of("wave.normalisation", n, &choices))
    }
}

/// ITTC / MPM parameters `S = A w^-5 exp(-B w^-4)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mpm {
    hs: f64,
    b: f64,
}

/// JONSWAP parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jonswap {
    hs: f64,
    wp: f64,
    gamma: f64,
    sigma_a: f64,
    sigma_b: f64,
    alpha: f64,
    normalisation: JonswapNormalisation,
}

/// Which published parameterisation of the Torsethaugen double-peaked spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TorsethaugenModel {
    /// Torsethaugen & Haver (2004) simplified model as in DNV-RP-C205 Sec 3.5.7 (default):
    /// parts with `N = M = 4`, `G0 = 3.26`, `A_gamma = (1 + 1.1 ln(gamma)^1.19)/gamma`.
    #[default]
    Simplified2004,
    /// Torsethaugen (1996), SINTEF report STF22 A96204: parts with `N = 0.5 sqrt(Hs) + 3.2`,
    /// `M = 4` (the secondary wind sea of a swell-dominated sea `M = 4 (1 - 0.7 exp(-Hs/3))`),
    /// exact `G0(N, M)`, the fitted `A_gamma(N, M, gamma)`, `gamma` with the `1 + 3.5 exp(-Hs)`
    /// factor and the wind-sea peak period of a swell-dominated sea from its high-frequency tail.
    Full1996,
}

impl TorsethaugenModel {
    /// By name: "2004" (simplified, the default) or "1996" (full).
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "2004" => Ok(Self::Simplified2004),
            "1996" => Ok(Self::Full1996),
            other => Err(MarineError::config(
                "wave.torsethaugen_model",
                other,
                "'2004' (simplified, default) or '1996' (full)",
            )),
        }
    }
}

/// One component of the Torsethaugen spectrum: a generalised JONSWAP
/// `S = (Hs^2 Tp/16) G0 A_gamma fn^-N exp(-(N/M) fn^-M) gamma^r / (2 pi)`, `fn = w Tp/(2 pi)`,
/// `r = exp(-(fn - 1)^2/(2 sigma^2))`, `sigma = 0.07` (fn <= 1) / `0.09`. Its density peaks at
/// `fn = 1` (`w = 2 pi/Tp`) for any `N`, `M`, `gamma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsethaugenPart {
    /// Significant wave height of the component, m.
    pub hs: f64,
    /// Peak period of the component, s.
    pub tp: f64,
    /// Peak enhancement of the component, -.
    pub gamma: f64,
    /// High-frequency exponent `N`, -.
    pub n: f64,
    /// Spectral-width exponent `M`, -.
    pub m: f64,
    /// Shape normalisation `G0` (2004: 3.26 as published; 1996: exact `M (N/M)^((N-1)/M) / Gamma((N-1)/M)`).
    pub g0: f64,
    /// Peak-enhancement normalisation `A_gamma` actually applied, -.
    pub a_gamma: f64,
    model: TorsethaugenModel,
}

/// A validated wave spectrum (one-sided, elevation, rad/s).
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// ITTC / Modified Pierson-Moskowitz, eq (2.7).
    Mpm(Mpm),
    /// Pierson-Moskowitz, fully developed sea for wind speed `u19_5` (m/s) at 19.5 m.
    PiersonMoskowitz {
        /// MPM-form parameters implied by the wind speed.
        mpm: Mpm,
        /// Wind speed at 19.5 m, m/s.
        u19_5: f64,
    },
    /// JONSWAP (DNV-RP-C205).
    Jonswap(Jonswap),
    /// Torsethaugen double-peaked spectrum (2004 simplified or 1996 full model).
    Torsethaugen {
        /// Total significant wave height, m.
        hs: f64,
        /// Peak period of the total sea, s.
        tp: f64,
        /// Primary (index 0) and secondary (index 1) components.
        parts: [TorsethaugenPart; 2],
        /// `true` when wind sea dominates (`Tp <= Tpf = 6.6 Hs^(1/3)`).
        wind_dominated: bool,
        /// The parameterisation used.
        model: TorsethaugenModel,
    },
}

#[inline]
fn mpm_shape(a: f64, b: f64, w: f64) -> f64 {
    if w <= 0.0 || !w.is_finite() {
        return 0.0;
    }
    let w2 = w * w;
    let w4 = w2 * w2;
    let x = b / w4;
    if x > 700.0 {
        return 0.0;
    }
    a / (w4 * w) * (-x).exp()
}

impl Mpm {
    /// `A` of eq (2.7), m^2 s^-4.
    pub fn a(&self) -> f64 {
        0.25 * self.b * self.hs * self.hs
    }
    /// `B` of eq (2.7), s^-4.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Significant wave height, m.
    pub fn hs(&self) -> f64 {
        self.hs
    }
}

impl Jonswap {
    /// Significant wave height parameter, m.
    pub fn hs(&self) -> f64 {
        self.hs
    }
    /// Peak frequency, rad/s.
    pub fn wp(&self) -> f64 {
        self.wp
    }
    /// Peak enhancement factor, -.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Spectral width below / above the peak.
    pub fn sigma(&self) -> (f64, f64) {
        (self.sigma_a, self.sigma_b)
    }
    /// Normalisation factor `alpha` actually applied.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// Normalisation mode.
    pub fn normalisation(&self) -> JonswapNormalisation {
        self.normalisation
    }
    #[inline]
    fn shape(&self, w: f64) -> f64 {
        if w <= 0.0 || !w.is_finite() {
            return 0.0;
        }
        let wp4 = self.wp.powi(4);
        let base = mpm_shape(0.3125 * self.hs * self.hs * wp4, 1.25 * wp4, w);
        if base == 0.0 || self.gamma == 1.0 {
            return base;
        }
        let sigma = if w <= self.wp { self.sigma_a } else { self.sigma_b };
        let d = (w - self.wp) / (sigma * self.wp);
        base * self.gamma.powf((-0.5 * d * d).exp())
    }
}

/// `ln Gamma(x)` for `x > 0` (Lanczos approximation, g = 7, 9 coefficients; relative error
/// below 1e-14 on the arguments used here, tested against Gamma(1/4), Gamma(3/4), n!).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // reflection Gamma(x) Gamma(1 - x) = pi / sin(pi x)
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * TAU.ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Exact shape normalisation of a generalised JONSWAP part: `int_0^inf fn^-N exp(-(N/M) fn^-M) dfn
/// = Gamma((N-1)/M) (N/M)^(-(N-1)/M) / M`, so `G0 = M (N/M)^((N-1)/M) / Gamma((N-1)/M)` (N > 1, M > 0).
fn g0_exact(n: f64, m: f64) -> f64 {
    let b = (n - 1.0) / m;
    (m.ln() + b * (n / m).ln() - ln_gamma(b)).exp()
}

/// Fitted peak-enhancement normalisation of Torsethaugen (1996):
/// `A_gamma = (1 + f1 ln(gamma)^f2)/gamma`, `f1 = 4.1 (N - 2 M^0.28 + 5.3)^(0.96 - 1.45 M^0.1)`,
/// `f2 = (2.2 M^-3.3 + 0.57) N^(0.53 - 0.58 M^0.37) + 0.94 - 1.04 M^-1.9` (fitted for
/// 3 <= N <= 50, 2 <= M <= 9.5, 1 <= gamma <= 20; `A_gamma = 1` exactly for `gamma = 1`).
fn a_gamma_1996(n: f64, m: f64, gamma: f64) -> f64 {
    if gamma == 1.0 {
        return 1.0;
    }
    let f1 = 4.1 * (n - 2.0 * m.powf(0.28) + 5.3).powf(0.96 - 1.45 * m.powf(0.1));
    let f2 = (2.2 * m.powf(-3.3) + 0.57) * n.powf(0.53 - 0.58 * m.powf(0.37)) + 0.94 - 1.04 * m.powf(-1.9);
    (1.0 + f1 * gamma.ln().powf(f2)) / gamma
}

impl TorsethaugenPart {
    /// A 2004-form part (`N = M = 4`, `G0 = 3.26`, `A_gamma = (1 + 1.1 ln(gamma)^1.19)/gamma`).
    fn simplified(hs: f64, tp: f64, gamma: f64) -> Self {
        let a_gamma = (1.0 + 1.1 * gamma.ln().powf(1.19)) / gamma;
        Self { hs, tp, gamma, n: 4.0, m: 4.0, g0: 3.26, a_gamma, model: TorsethaugenModel::Simplified2004 }
    }

    /// A 1996-form part with exponents `n`, `m` (exact `G0`, fitted `A_gamma`).
    fn full(hs: f64, tp: f64, gamma: f64, n: f64, m: f64) -> Self {
        let (g0, a_gamma) = (g0_exact(n, m), a_gamma_1996(n, m, gamma));
        Self { hs, tp, gamma, n, m, g0, a_gamma, model: TorsethaugenModel::Full1996 }
    }

    /// Component density at `w` (rad/s), m^2 s: `S = E G0 A_gamma fn^-N exp(-(N/M) fn^-M) gamma^r / (2 pi)`,
    /// `E = Hs^2 Tp/16`, `fn = w Tp/(2 pi)` (see [`TorsethaugenPart`]; 2004 form: `N = M = 4`,
    /// `G0 = 3.26`, `A_gamma = (1 + 1.1 ln(gamma)^1.19)/gamma`). The 1996 form is evaluated in
    /// logarithms (large `N` would overflow `fn^-N`).
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 || !w.is_finite() || self.hs == 0.0 {
            return 0.0;
        }
        if self.model == TorsethaugenModel::Full1996 {
            let f = w * self.tp / TAU;
            let x = f.powf(-self.m);
            let sigma = if f <= 1.0 { 0.07 } else { 0.09 };
            let r = (-(f - 1.0) * (f - 1.0) / (2.0 * sigma * sigma)).exp();
            let e = self.hs * self.hs * self.tp / 16.0;
            let ln_s =
                (e * self.g0 * self.a_gamma / TAU).ln() - self.n * f.ln() - self.n / self.m * x + r * self.gamma.ln();
            return if ln_s < -745.0 { 0.0 } else { ln_s.exp() };
        }
        let f = w * self.tp / TAU;
        let f4 = f.powi(4);
        if 1.0 / f4 > 700.0 {
            return 0.0;
        }
        let sigma = if f <= 1.0 { 0.07 } else { 0.09 };
        let r = (-(f - 1.0) * (f - 1.0) / (2.0 * sigma * sigma)).exp();
        let e = self.hs * self.hs * self.tp / 16.0;
        e * 3.26 * self.a_gamma / f4 * (-1.0 / f4).exp() * self.gamma.powf(r) / TAU
    }
}

/// Wave periods accepted by the spectrum constructors, s: from basin ripples of model tests to
/// the longest swell with margin; outside, the peak frequency `2 pi / T` or its fourth power
/// leaves the range where the moments can be integrated (a `tp = 1e-300` put the spectral peak
/// at 6e300 rad/s).
pub const PERIOD_RANGE: (f64, f64) = (0.01, 1000.0);

fn period(field: &str, t: f64) -> Result<f64> {
    if t.is_finite() && (PERIOD_RANGE.0..=PERIOD_RANGE.1).contains(&t) {
        Ok(t)
    } else {
        Err(MarineError::config(field, t, format!("a wave period in [{}, {}] s", PERIOD_RANGE.0, PERIOD_RANGE.1)))
    }
}

/// `Hs` > 0 and `Tp` in the period range and below the upper limit `Tu = 25 s` of both
/// Torsethaugen models.
fn torsethaugen_inputs(hs: f64, tp: f64) -> Result<()> {
    check::positive("wave.hs", hs)?;
    period("wave.tp", tp)?;
    if tp >= 25.0 {
        return Err(MarineError::config(
            "wave.tp",
            tp,
            "a peak period < 25 s (upper limit Tu of the Torsethaugen model)",
        ));
    }
    Ok(())
}

impl Spectrum {
    /// JONSWAP peak enhancement `gamma` when none is given (DNV-RP-C205 / thesis, North Sea).
    pub const JONSWAP_GAMMA: f64 = 3.3;
    /// JONSWAP spectral width below the peak when none is given.
    pub const JONSWAP_SIGMA_A: f64 = 0.07;
    /// JONSWAP spectral width above the peak when none is given.
    pub const JONSWAP_SIGMA_B: f64 = 0.09;

    // ------------------------------------------------------------------ constructors

    /// ITTC / MPM from `Hs` (m) and the mean period `T1` (s), eq (2.7) exactly as printed:
    /// `A = 172.75 Hs^2/T1^4`, `B = 691/T1^4`. (Then `2 pi m0/m1 = 1.000061 T1`, `Tz = 0.92050 T1`,
    /// `Tp = 1.29582 T1`.)
    pub fn mpm_t1(hs: f64, t1: f64) -> Result<Self> {
        check::positive("wave.hs", hs)?;
        period("wave.t1", t1)?;
        Ok(Self::Mpm(Mpm { hs, b: 691.0 / t1.powi(4) }))
    }

    /// ITTC / MPM from `Hs` (m) and the zero-crossing period `Tz = 2 pi sqrt(m0/m2)` (s):
    /// `B = 16 pi^3 / Tz^4` (exact, from `m2 = A sqrt(pi B)/(4B)`).
    pub fn mpm_tz(hs: f64, tz: f64) -> Result<Self> {
        check::positive("wave.hs", hs)?;
        period("wave.tz", tz)?;
        Ok(Self::Mpm(Mpm { hs, b: 16.0 * PI.powi(3) / tz.powi(4) }))
    }

    /// ITTC / MPM from `Hs` (m) and the peak period `Tp` (s): `B = (5/4) (2 pi/Tp)^4`.
    pub fn mpm_tp(hs: f64, tp: f64) -> Result<Self> {
        check::positive("wave.hs", hs)?;
        period("wave.tp", tp)?;
        Self::mpm_w0(hs, TAU / tp).map_err(|_| MarineError::config("wave.tp", tp, "a finite number > 0"))
    }

    /// ITTC / MPM from `Hs` (m) and the modal frequency `w0` (rad/s) (Ch. 5, Table 5.2):
    /// `A = (5/16) Hs^2 w0^4`, `B = (5/4) w0^4`.
    pub fn mpm_w0(hs: f64, w0: f64) -> Result<Self> {
        check::positive("wave.hs", hs)?;
        check::in_range("wave.w0", w0, TAU / PERIOD_RANGE.1, TAU / PERIOD_RANGE.0)?;
        Ok(Self::Mpm(Mpm { hs, b: 1.25 * w0.powi(4) }))
    }

    /// ITTC / MPM from explicit `A` (m^2 s^-4) and `B` (s^-4) of eq (2.7).
    pub fn mpm_ab(a: f64, b: f64) -> Result<Self> {
        check::positive("wave.A", a)?;
        check::positive("wave.B", b)?;
        let hs = (4.0 * a / b).sqrt();
        if !hs.is_finite() {
            return Err(MarineError::config("A", a, "coefficients with a finite significant wave height"));
        }
        Ok(Self::Mpm(Mpm { hs, b }))
    }

    /// ITTC / MPM from `Hs` (m) and exactly one of the periods `t1`, `tz`, `tp` (s) or the peak
    /// frequency `w0` (rad/s): [`Self::mpm_t1`], [`Self::mpm_tz`], [`Self::mpm_tp`] or [`Self::mpm_w0`].
    pub fn mpm(hs: f64, t1: Option<f64>, tz: Option<f64>, tp: Option<f64>, w0: Option<f64>) -> Result<Self> {
        match (t1, tz, tp, w0) {
            (Some(t), None, None, None) => Self::mpm_t1(hs, t),
            (None, Some(t), None, None) => Self::mpm_tz(hs, t),
            (None, None, Some(t), None) => Self::mpm_tp(hs, t),
            (None, None, None, Some(w)) => Self::mpm_w0(hs, w),
            _ => Err(MarineError::config("wave", "several or no periods", "exactly one of t1, tz, tp, w0")),
        }
    }

    /// Pierson-Moskowitz (1964) fully developed sea for the wind speed `u19_5` (m/s) at 19.5 m
    /// above the sea: `A = 8.1e-3 g^2`, `B = 0.74 (g/U)^4`, hence `Hs = 4 sqrt(A/(4B)) = 0.2092 U^2/g`.
    pub fn pierson_moskowitz(u19_5: f64) -> Result<Self> {
        check::positive("wave.wind_speed", u19_5)?;
        let a = 8.1e-3 * G * G;
        let b = 0.74 * (G / u19_5).powi(4);
        let hs = (4.0 * a / b).sqrt();
        if !hs.is_finite() {
            return Err(MarineError::config("wind_speed", u19_5, "a wind speed with a finite significant wave height"));
        }
        Ok(Self::PiersonMoskowitz { mpm: Mpm { hs, b }, u19_5 })
    }

    /// JONSWAP from `Hs` (m), `Tp` (s), `gamma` in [1, 20], widths `sigma_a`, `sigma_b`
    /// (default 0.07 / 0.09) and a normalisation mode.
    pub fn jonswap(
        hs: f64,
        tp: f64,
        gamma: f64,
        sigma_a: f64,
        sigma_b: f64,
        normalisation: JonswapNormalisation,
    ) -> Result<Self> {
        check::positive("wave.hs", hs)?;
        period("wave.tp", tp)?;
        check::in_range("wave.gamma", gamma, 1.0, 20.0)?;
        check::in_range("wave.sigma_a", sigma_a, 1e-3, 1.0)?;
        check::in_range("wave.sigma_b", sigma_b, 1e-3, 1.0)?;
        let mut j = Jonswap { hs, wp: TAU / tp, gamma, sigma_a, sigma_b, alpha: 1.0, normalisation };
        j.alpha = match normalisation {
            JonswapNormalisation::None => 1.0,
            // positive for gamma < e^(1/0.287) = 32.6, guaranteed by the range check
            JonswapNormalisation::Dnv => 1.0 - 0.287 * gamma.ln(),
            JonswapNormalisation::Exact => {
                let raw = Self::Jonswap(j).moment(0)?;
                hs * hs / 16.0 / raw
            }
        };
        Ok(Self::Jonswap(j))
    }

    /// Torsethaugen double-peaked spectrum from `Hs` (m) and `Tp` (s), Torsethaugen & Haver (2004)
    /// simplified model (DNV-RP-C205 Sec 3.5.7).
    ///
    /// `Tpf = 6.6 Hs^(1/3)`. Wind dominated (`Tp <= Tpf`): `Tl = 2 sqrt(Hs)`,
    /// `eps_l = (Tpf - Tp)/(Tpf - Tl)`, `Rw = 0.3 exp(-(eps_l/0.5)^2) + 0.7`; primary
    /// `H1 = Rw Hs`, `Tp1 = Tp`, `gamma1 = 35 (2 pi H1/(g Tp^2))^(6/7)`; secondary
    /// `H2 = sqrt(1 - Rw^2) Hs`, `Tp2 = Tpf + 2 s`, `gamma2 = 1`.
    /// Swell dominated (`Tp > Tpf`): `eps_u = (Tp - Tpf)/(25 - Tpf)`,
    /// `Rs = 0.4 exp(-(eps_u/0.3)^2) + 0.6`; primary `H1 = Rs Hs`, `Tp1 = Tp`,
    /// `gamma1 = 35 (2 pi H1/(g Tpf^2))^(6/7) (1 + 6 eps_u)`; secondary `H2 = sqrt(1 - Rs^2) Hs`,
    /// `Tp2 = 6.6 H2^(1/3)`, `gamma2 = 1`. Each part: see [`TorsethaugenPart::density`].
    /// `gamma1` is limited below by 1 (a documented choice: the formula can give < 1 for steep
    /// young seas with tiny Hs). `Tp` must lie in `(0, 25)` s.
    pub fn torsethaugen(hs: f64, tp: f64) -> Result<Self> {
        torsethaugen_inputs(hs, tp)?;
        let tpf = 6.6 * hs.cbrt();
        let kg = |h: f64, t: f64| 35.0 * (TAU * h / (G * t * t)).powf(6.0 / 7.0);
        let (parts, wind) = if tp <= tpf {
            let tl = 2.0 * hs.sqrt();
            let eps_l = if tpf > tl { (tpf - tp) / (tpf - tl) } else { 0.0 };
            let rw = 0.3 * (-(eps_l / 0.5).powi(2)).exp() + 0.7;
            let h1 = rw * hs;
            let h2 = (1.0 - rw * rw).max(0.0).sqrt() * hs;
            (
                [
                    TorsethaugenPart::simplified(h1, tp, kg(h1, tp).max(1.0)),
                    TorsethaugenPart::simplified(h2, tpf + 2.0, 1.0),
                ],
                true,
            )
        } else {
            let eps_u = (tp - tpf) / (25.0 - tpf);
            let rs = 0.4 * (-(eps_u / 0.3).powi(2)).exp() + 0.6;
            let h1 = rs * hs;
            let h2 = (1.0 - rs * rs).max(0.0).sqrt() * hs;
            let g1 = (kg(h1, tpf) * (1.0 + 6.0 * eps_u)).max(1.0);
            ([TorsethaugenPart::simplified(h1, tp, g1), TorsethaugenPart::simplified(h2, 6.6 * h2.cbrt(), 1.0)], false)
        };
        if parts[1].hs > 0.0 && !(parts[1].tp.is_finite() && parts[1].tp > 0.0) {
            return Err(MarineError::numerical("torsethaugen", format!("secondary peak period {}", parts[1].tp)));
        }
        Ok(Self::Torsethaugen { hs, tp, parts, wind_dominated: wind, model: TorsethaugenModel::Simplified2004 })
    }

    /// Torsethaugen double-peaked spectrum in the chosen parameterisation
    /// ([`Spectrum::torsethaugen`] for 2004, [`Spectrum::torsethaugen_1996`] for 1996).
    pub fn torsethaugen_with(hs: f64, tp: f64, model: TorsethaugenModel) -> Result<Self> {
        match model {
            TorsethaugenModel::Simplified2004 => Self::torsethaugen(hs, tp),
            TorsethaugenModel::Full1996 => Self::torsethaugen_1996(hs, tp),
        }
    }

    /// Torsethaugen (1996) double-peaked spectrum from `Hs` (m) and `Tp` (s): the full model of
    /// K. Torsethaugen, "Model for a doubly peaked wave spectrum", SINTEF report STF22 A96204
    /// (1996), parameters fitted to Statfjord (northern North Sea) spectra, Hs 0.5-11 m,
    /// Tp 3.5-19 s. Constants (all from that report, as implemented by Norsk Hydro in MSS
    /// `torsetSpectrum.m` and in WAFO `torsethaugen.m`, which agree):
    /// `a_f = 6.6 s m^-1/3`, `a_e = 2 s m^-1/2`, `a_u = 25 s`, `a_10 = 0.7`, `a_1 = 0.5`,
    /// `a_20 = 0.6`, `a_2 = 0.3`, `a_3 = 6`, `k_g = 35`, `k_g0 = 3.5`, `k_g1 = 1 m`, `r = 0.857`,
    /// `k_0 = 0.5 m^-1/2`, `k_00 = 3.2`, `M_0 = 4`, `b_1 = 2 s`, `b_2 = 0.7`, `b_3 = 3 m`,
    /// `s_0 = 0.08 m^2 s`, `s_1 = 3 m`; `sigma = 0.07 / 0.09`.
    ///
    /// `Tf = a_f Hs^(1/3)`, `N = k_0 sqrt(Hs) + k_00`, `gamma_0(H, T) = k_g (1 + k_g0 exp(-Hs/k_g1))
    /// (2 pi H/(g T^2))^r`.
    /// Wind dominated (`Tp <= Tf`): `Tl = a_e sqrt(Hs)`, `eps_l = (Tf - Tp)/(Tf - Tl)` clamped to
    /// [0, 1], `Rw = (1 - a_10) exp(-(eps_l/a_1)^2) + a_10`; wind sea `H = Rw Hs`, `Tp`,
    /// `gamma = gamma_0(Rw Hs, Tp)`, `(N, M_0)`; swell `H = sqrt(1 - Rw^2) Hs`, `Tp = Tf + b_1`,
    /// `gamma = 1`, `(N, M_0)`.
    /// Swell dominated (`Tp > Tf`): `eps_u = (Tp - Tf)/(a_u - Tf)` clamped to [0, 1],
    /// `Rs = (1 - a_20) exp(-(eps_u/a_2)^2) + a_20`; swell `H = Rs Hs`, `Tp`,
    /// `gamma = gamma_0(Hs, Tf) (1 + a_3 eps_u)`, `(N, M_0)`; wind sea `H = sqrt(1 - Rs^2) Hs`,
    /// `M = M_0 (1 - b_2 exp(-Hs/b_3))`, `gamma = 1`, and its peak period from the
    /// high-frequency level `Tp = (G0 H^2/(16 s_0 (1 - exp(-Hs/s_1)) 0.4^N))^(1/(N-1))`.
    /// `G0` is the exact normalisation of the shape, `A_gamma` the report's fit
    /// (see [`TorsethaugenPart`]); `gamma` is limited below by 1 and `eps` clamped to [0, 1]
    /// (WAFO's convention outside the fitted range). Hm0 matches Hs within 2.3 % (the fitted
    /// `A_gamma`; tested over Hs 0.5-11 m, Tp 3.5-24 s). `Tp` must be < `a_u` = 25 s.
    pub fn torsethaugen_1996(hs: f64, tp: f64) -> Result<Self> {
        torsethaugen_inputs(hs, tp)?;
        let tf = 6.6 * hs.cbrt();
        let n = 0.5 * hs.sqrt() + 3.2;
        let gamma0 = |h: f64, t: f64| 35.0 * (1.0 + 3.5 * (-hs).exp()) * (TAU * h / (G * t * t)).powf(0.857);
        let (parts, wind) = if tp <= tf {
            let tl = 2.0 * hs.sqrt();
            let eps_l = if tf > tl { ((tf - tp) / (tf - tl)).clamp(0.0, 1.0) } else { 0.0 };
            let rw = 0.3 * (-(eps_l / 0.5).powi(2)).exp() + 0.7;
            let (hw, hsw) = (rw * hs, (1.0 - rw * rw).max(0.0).sqrt() * hs);
            (
                [
                    TorsethaugenPart::full(hw, tp, gamma0(hw, tp).max(1.0), n, 4.0),
                    TorsethaugenPart::full(hsw, tf + 2.0, 1.0, n, 4.0),
                ],
                true,
            )
        } else {
            let eps_u = ((tp - tf) / (25.0 - tf)).clamp(0.0, 1.0);
            let rs = 0.4 * (-(eps_u / 0.3).powi(2)).exp() + 0.6;
            let (hsw, hw) = (rs * hs, (1.0 - rs * rs).max(0.0).sqrt() * hs);
            let mw = 4.0 * (1.0 - 0.7 * (-hs / 3.0).exp());
            let g0w = g0_exact(n, mw);
            let s4 = 0.08 * (1.0 - (-hs / 3.0).exp());
            let tpw = (g0w * hw * hw / (16.0 * s4 * 0.4f64.powf(n))).powf(1.0 / (n - 1.0));
            (
                [
                    TorsethaugenPart::full(hsw, tp, (gamma0(hs, tf) * (1.0 + 6.0 * eps_u)).max(1.0), n, 4.0),
                    TorsethaugenPart::full(hw, tpw, 1.0, n, mw),
                ],
                false,
            )
        };
        for (i, p) in parts.iter().enumerate() {
            let ok = [p.tp, p.gamma, p.g0, p.a_gamma].iter().all(|x| x.is_finite() && *x > 0.0);
            if p.hs > 0.0 && !ok {
                return Err(MarineError::numerical(
                    "torsethaugen 1996",
                    format!(
                        "part {i} of Hs = {hs} m, Tp = {tp} s: Tp = {}, gamma = {}, G0 = {}, A_gamma = {}",
                        p.tp, p.gamma, p.g0, p.a_gamma
                    ),
                ));
            }
        }
        Ok(Self::Torsethaugen { hs, tp, parts, wind_dominated: wind, model: TorsethaugenModel::Full1996 })
    }

    // ------------------------------------------------------------------ evaluation

    /// Short name of the formula (`"mpm"`, `"pm"`, `"jonswap"`, `"torsethaugen"`).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Mpm(_) => "mpm",
            Self::PiersonMoskowitz { .. } => "pm",
            Self::Jonswap(_) => "jonswap",
            Self::Torsethaugen { .. } => "torsethaugen",
        }
    }

    /// The `(A, B)` of the MPM form (eq 2.7) for `mpm` and `pm`, `None` otherwise.
    pub fn mpm_coefficients(&self) -> Option<(f64, f64)> {
        match self {
            Self::Mpm(m) | Self::PiersonMoskowitz { mpm: m, .. } => Some((m.a(), m.b())),
            _ => None,
        }
    }

    /// `S(omega)`, m^2 s (0 for `omega <= 0` or non-finite `omega`).
    #[inline]
    pub fn density(&self, omega: f64) -> f64 {
        match self {
            Self::Mpm(m) | Self::PiersonMoskowitz { mpm: m, .. } => mpm_shape(m.a(), m.b, omega),
            Self::Jonswap(j) => j.alpha * j.shape(omega),
            Self::Torsethaugen { parts, .. } => parts[0].density(omega) + parts[1].density(omega),
        }
    }

    /// `S(omega_i)` for every entry, written into `out` (same length).
    pub fn density_into(&self, omega: &[f64], out: &mut [f64]) -> Result<()> {
        check::len("out", out.len(), omega.len())?;
        for (o, &w) in out.iter_mut().zip(omega) {
            *o = self.density(w);
        }
        Ok(())
    }

    /// `S(omega_i)` for every entry.
    pub fn densities(&self, omega: &[f64]) -> Vec<f64> {
        omega.iter().map(|&w| self.density(w)).collect()
    }

    /// Wave-slope spectrum `S_slope = (omega^4/g^2) S(omega)`, rad^2 s (eq 2.8, deep water).
    #[inline]
    pub fn slope_density(&self, omega: f64) -> f64 {
        let w2 = omega * omega;
        w2 * w2 / (G * G) * self.density(omega)
    }

    /// Characteristic (peak) frequencies used as quadrature breakpoints, rad/s.
    fn breakpoints(&self) -> Vec<f64> {
        match self {
            Self::Torsethaugen { parts, .. } => {
                let mut v: Vec<f64> = parts.iter().filter(|p| p.hs > 0.0).map(|p| TAU / p.tp).collect();
                v.sort_by(f64::total_cmp);
                v
            }
            _ => vec![self.peak_frequency()],
        }
    }

    // ------------------------------------------------------------------ moments

    /// Spectral moment `m_n = int_0^inf omega^n S(omega) d omega` for `n` in `0..=3`
    /// (`m_n` diverges for `n >= 4`: use [`Spectrum::moment_band`]).
    ///
    /// Closed form for `mpm`/`pm`: `m_n = (A/4) Gamma((4-n)/4) B^(-(4-n)/4)`; otherwise
    /// adaptive Gauss-Kronrod with relative tolerance [`MOMENT_REL_TOL`] (peak regions split
    /// at the spectral peaks, tail by `w = 1/t`).
    pub fn moment(&self, n: u32) -> Result<f64> {
        if n > 3 {
            return Err(MarineError::config(
                "n",
                n,
                "a moment order 0..=3 (m_n diverges for n >= 4; use moment_band with a cut-off)",
            ));
        }
        if let Some((a, b)) = self.mpm_coefficients() {
            let gamma = [1.0, GAMMA_3_4, PI.sqrt(), GAMMA_1_4][n as usize];
            let p = (4.0 - f64::from(n)) / 4.0;
            return Ok(0.25 * a * gamma * b.powf(-p));
        }
        let bp = self.breakpoints();
        let lo = bp[0] * 0.25;
        let hi = bp[bp.len() - 1] * 8.0;
        let f = |w: f64| w.powi(n as i32) * self.density(w);
        let mut edges = vec![0.0, lo];
        for &p in &bp {
            edges.extend([0.8 * p, p, 1.25 * p]);
        }
        edges.push(hi);
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let named = |e: MarineError| e.context(&format!("spectral moment m{n} (Hs = {:e} m)", self.hs()));
        let mut total = 0.0;
        for w in edges.windows(2) {
            total += quad::integrate(f, w[0], w[1], 0.0, MOMENT_REL_TOL * 0.1).map_err(named)?;
        }
        total += quad::integrate_to_inf(f, hi, 0.0, MOMENT_REL_TOL).map_err(named)?;
        Ok(total)
    }

    /// Band moment `int_lo^hi omega^n S(omega) d omega` (any `n`, finite `0 <= lo <= hi`),
    /// adaptive Gauss-Kronrod, relative tolerance [`MOMENT_REL_TOL`].
    pub fn moment_band(&self, n: i32, lo: f64, hi: f64) -> Result<f64> {
        check::non_negative("omega_lo", lo)?;
        check::non_negative("omega_hi", hi)?;
        if hi < lo {
            return Err(MarineError::config("omega_hi", hi, format!("a frequency >= omega_lo = {lo}")));
        }
        let f = |w: f64| if w > 0.0 { w.powi(n) * self.density(w) } else { 0.0 };
        let mut edges = vec![lo];
        for &p in &self.breakpoints() {
            for q in [0.25 * p, 0.8 * p, p, 1.25 * p, 8.0 * p] {
                if q > lo && q < hi {
                    edges.push(q);
                }
            }
        }
        edges.push(hi);
        edges.sort_by(f64::total_cmp);
        let mut total = 0.0;
        for w in edges.windows(2) {
            total += quad::integrate(f, w[0], w[1], 0.0, MOMENT_REL_TOL * 0.1).map_err(|e| {
                e.context(&format!("spectral band moment m{n} on [{lo}, {hi}] rad/s (Hs = {:e} m)", self.hs()))
            })?;
        }
        Ok(total)
    }

    /// Autocorrelation of the elevation `R(lag) = int_0^inf S(omega) cos(omega lag) d omega`, m^2,
    /// at each lag (s): eq (2.6), the Wiener-Khinchin pair of the one-sided spectrum, so
    /// `R(0) = m0`, `R(-lag) = R(lag)`, `|R| <= m0` and `R''(0) = -m2`.
    ///
    /// The integral is cut at a frequency `W = 8 omega_p 2^j` (`omega_p` the highest peak) whose
    /// dropped tail is at most half of [`AUTOCORRELATION_TOL`]` m0`: bounded by `int_W^inf S`, and
    /// for a lag by `2 S(W) / |lag|` as well (integration by parts; `S` decreases beyond 8 peak
    /// frequencies for every family here), so long lags need a lower cut-off. Up to it, Gauss-Kronrod
    /// panels no wider than half a period of `cos(omega lag)`, split at the peaks; the absolute
    /// error is at most [`AUTOCORRELATION_TOL`]` m0`. A lag needing more than
    /// [`MAX_AUTOCORRELATION_PANELS`] panels is a `Config` error naming it and the largest lag allowed.
    pub fn autocorrelation(&self, lag: &[f64]) -> Result<Vec<f64>> {
        let m0 = self.moment(0)?;
        let tol = AUTOCORRELATION_TOL * m0;
        let named = |e: MarineError| e.context(&format!("autocorrelation (Hs = {:e} m)", self.hs()));
        let bp = self.breakpoints();
        let mut edges = vec![0.0, 0.25 * bp[0]];
        for &p in &bp {
            edges.extend([0.8 * p, p, 1.25 * p]);
        }
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        // candidate cut-offs W_j = 8 omega_p 2^j with their tails, until the tail alone is small
        // enough (at most 64 doublings; every spectrum here decays as omega^-4 or faster)
        let mut cuts: Vec<(f64, f64)> = Vec::new();
        let mut w_cut = 8.0 * bp[bp.len() - 1];
        for _ in 0..64 {
            let tail = quad::integrate_to_inf(|w| self.density(w), w_cut, 0.0, 1e-6).map_err(named)?;
            cuts.push((w_cut, tail));
            if tail <= 0.5 * tol {
                break;
            }
            w_cut *= 2.0;
        }
        let &(w_max, tail_max) = cuts.last().expect("at least one cut-off");
        if tail_max > 0.5 * tol {
            return Err(MarineError::numerical(
                "autocorrelation",
                format!("spectral tail {tail_max:e} m^2 beyond {w_max:e} rad/s above the bound {:e} m^2", 0.5 * tol),
            ));
        }
        // the panel edges of every lag: the peaks' edges (all below 8 omega_p), then the cut-offs,
        // so a lag cut at cuts[j] integrates over bounds[..=n_edges + j]
        let n_edges = edges.len();
        let bounds: Vec<f64> = edges.into_iter().chain(cuts.iter().map(|c| c.0)).collect();
        let mut out = Vec::with_capacity(lag.len());
        for (i, &l) in lag.iter().enumerate() {
            // a lag is at least a few panels of a Gauss-Kronrod rule: a check per lag
            crate::parallel::check_interrupt("spectrum autocorrelation")?;
            check::finite(&format!("lag[{i}]"), l)?;
            let l = l.abs();
            // the lowest cut-off whose tail bound is met at this lag
            let j = cuts
                .iter()
                .position(|&(w, tail)| tail.min(2.0 * self.density(w) / l) <= 0.5 * tol)
                .unwrap_or(cuts.len() - 1);
            let w_l = cuts[j].0;
            let max_lag = MAX_AUTOCORRELATION_PANELS as f64 * PI / w_l;
            if l > max_lag {
                return Err(MarineError::config(
                    format!("lag[{i}]"),
                    l,
                    format!(
                        "|lag| <= {max_lag:.6e} s for this spectrum ({MAX_AUTOCORRELATION_PANELS} half periods up to the cut-off {w_l:.6e} rad/s)"
                    ),
                ));
            }
            let f = |w: f64| self.density(w) * (w * l).cos();
            let mut total = 0.0;
            for e in bounds[..=n_edges + j].windows(2) {
                let (a, b) = (e[0], e[1]);
                // panels of at most half a period of cos(omega lag); at least one
                let n = ((b - a) * l / PI).ceil().max(1.0) as usize;
                let h = (b - a) / n as f64;
                let abs_tol = 0.5 * tol * h / w_l;
                for k in 0..n {
                    let lo = a + k as f64 * h;
                    let hi = if k + 1 == n { b } else { lo + h };
                    total += quad::integrate(f, lo, hi, abs_tol, 0.0).map_err(named)?;
                }
            }
            out.push(total);
        }
        Ok(out)
    }

    /// Slope variance `int_0^omega_max S_slope d omega`, rad^2 (eq 2.8). The untruncated
    /// integral diverges logarithmically, so the cut-off `omega_max` (rad/s) is required.
    pub fn slope_variance(&self, omega_max: f64) -> Result<f64> {
        check::positive("omega_max", omega_max)?;
        Ok(self.moment_band(4, 0.0, omega_max)? / (G * G))
    }

    /// Significant wave height from the spectrum, `Hm0 = 4 sqrt(m0)`, m.
    pub fn hm0(&self) -> Result<f64> {
        Ok(4.0 * self.moment(0)?.sqrt())
    }

    /// Mean period `T1 = 2 pi m0/m1`, s.
    pub fn mean_period(&self) -> Result<f64> {
        Ok(TAU * self.moment(0)? / self.moment(1)?)
    }

    /// Zero-crossing period `Tz = 2 pi sqrt(m0/m2)`, s.
    pub fn zero_crossing_period(&self) -> Result<f64> {
        Ok(TAU * (self.moment(0)? / self.moment(2)?).sqrt())
    }

    /// Peak frequency, rad/s: `(4B/5)^(1/4)` for the MPM form, `2 pi/Tp` for JONSWAP, and the
    /// primary peak `2 pi/Tp` for Torsethaugen (the input Tp, which the model defines as the
    /// peak period of the total sea).
    pub fn peak_frequency(&self) -> f64 {
        match self {
            Self::Mpm(m) | Self::PiersonMoskowitz { mpm: m, .. } => (0.8 * m.b).powf(0.25),
            Self::Jonswap(j) => j.wp,
            Self::Torsethaugen { tp, .. } => TAU / tp,
        }
    }

    /// Peak period `Tp = 2 pi / omega_p`, s.
    pub fn peak_period(&self) -> f64 {
        TAU / self.peak_frequency()
    }

    /// Peak frequency of the slope spectrum (eq 2.8): `(4B)^(1/4)` for the MPM form; for other
    /// spectra found numerically (golden-section refinement of a 2000-point scan on
    /// [0.2 wp, 5 wp]), rad/s.
    pub fn slope_peak_frequency(&self) -> f64 {
        if let Some((_, b)) = self.mpm_coefficients() {
            return (4.0 * b).powf(0.25);
        }
        let wp = self.peak_frequency();
        let (lo, hi) = (0.2 * wp, 5.0 * wp);
        let n = 2000;
        let mut best = (lo, f64::NEG_INFINITY);
        for i in 0..=n {
            let w = lo + (hi - lo) * f64::from(i) / f64::from(n);
            let v = self.slope_density(w);
            if v > best.1 {
                best = (w, v);
            }
        }
        let h = (hi - lo) / f64::from(n);
        let (mut a, mut b) = (best.0 - h, best.0 + h);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let c = b - r * (b - a);
            let d = a + r * (b - a);
            if self.slope_density(c) > self.slope_density(d) {
                b = d;
            } else {
                a = c;
            }
        }
        0.5 * (a + b)
    }

    /// Significant wave height parameter of the constructor (m): the `Hs` given (for `pm`,
    /// the one implied by the wind speed).
    pub fn hs(&self) -> f64 {
        match self {
            Self::Mpm(m) | Self::PiersonMoskowitz { mpm: m, .. } => m.hs,
            Self::Jonswap(j) => j.hs,
            Self::Torsethaugen { hs, .. } => *hs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn autocorrelation_is_the_cosine_transform_of_eq_2_6() {
        // MPM closed forms: m0 = Hs^2/16, m2 = (A/4) Gamma(1/2) B^-1/2
        let s = Spectrum::mpm_t1(3.0, 9.0).unwrap();
        let (a, b) = s.mpm_coefficients().unwrap();
        let (m0, m2) = (9.0 / 16.0, 0.25 * a * PI.sqrt() / b.sqrt());
        let h = 0.02;
        let r = s.autocorrelation(&[0.0, h, -h, 7.0, -7.0, 300.0]).unwrap();
        // R(0) = m0 within the documented bound
        assert!((r[0] - m0).abs() <= AUTOCORRELATION_TOL * m0, "R(0) {} vs m0 {m0}", r[0]);
        // even in the lag, and |R| <= R(0)
        assert_eq!((r[1], r[3]), (r[2], r[4]));
        assert!(r.iter().all(|v| v.abs() <= r[0]), "{r:?}");
        // R''(0) = -m2: central difference; its truncation (the divergent m4 term, ~A h^4 ln(1/h))
        // and the quadrature bound 2e-7 m0 / h^2 are each below 1e-3 of m2 at h = 0.02 s
        let d2 = (r[1] - 2.0 * r[0] + r[2]) / (h * h);
        assert!((-d2 - m2).abs() < 2e-3 * m2, "R''(0) {d2} vs -m2 {}", -m2);
        // a 300 s lag is far beyond the correlation time of a 9 s sea: zero within the bound
        assert!(r[5].abs() < AUTOCORRELATION_TOL * m0, "R(300 s) {}", r[5]);
        // lags are checked: non-finite and beyond the panel cap are named errors
        let e = s.autocorrelation(&[0.0, f64::NAN]).unwrap_err().to_string();
        assert!(e.contains("lag[1]"), "{e}");
        let e = s.autocorrelation(&[1e9]).unwrap_err().to_string();
        assert!(e.contains("lag[0]") && e.contains("half periods"), "{e}");
    }

    #[test]
    fn every_family_decreases_beyond_eight_peak_frequencies() {
        // the premise of autocorrelation's tail bound 2 S(W) / lag for W >= 8 omega_p
        let specs = [
            Spectrum::mpm_tp(3.0, 6.0).unwrap(),
            Spectrum::pierson_moskowitz(25.0).unwrap(),
            Spectrum::jonswap(2.5, 8.0, 7.0, 0.07, 0.09, JonswapNormalisation::default()).unwrap(),
            Spectrum::torsethaugen(4.0, 5.0).unwrap(),
            Spectrum::torsethaugen(4.0, 16.0).unwrap(),
            Spectrum::torsethaugen_1996(6.0, 9.0).unwrap(),
        ];
        for s in &specs {
            let bp = s.breakpoints();
            let w0 = 8.0 * bp[bp.len() - 1];
            let mut prev = s.density(w0);
            for k in 1..=4000 {
                let w = w0 * 1.002_f64.powi(k);
                let v = s.density(w);
                assert!(v <= prev, "{} rises at {w} rad/s: {prev} -> {v}", s.kind());
                prev = v;
            }
        }
    }

    #[test]
    fn mpm_takes_exactly_one_period_and_a_finite_hs() {
        // the one-period forms are the named constructors
        assert_eq!(Spectrum::mpm(2.0, None, None, Some(9.0), None).unwrap(), Spectrum::mpm_tp(2.0, 9.0).unwrap());
        assert_eq!(Spectrum::mpm(2.0, Some(8.0), None, None, None).unwrap(), Spectrum::mpm_t1(2.0, 8.0).unwrap());
        assert!(Spectrum::mpm(2.0, Some(8.0), None, Some(9.0), None).is_err());
        assert!(Spectrum::mpm(2.0, None, None, None, None).is_err());
        // 4 A / B overflows: Hs = sqrt(inf) is refused, not returned
        let e = Spectrum::mpm_ab(1e308, 1e-308).unwrap_err().to_string();
        assert!(e.contains("finite significant wave height"), "{e}");
        assert!(Spectrum::pierson_moskowitz(1e160).is_err());
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn mpm_reference_table_fig2_6() {
        // spec §1.3 reference row (Hs 2.5, T1 8) computed independently
        let s = Spectrum::mpm_t1(2.5, 8.0).unwrap();
        let (a, b) = s.mpm_coefficients().unwrap();
        assert!(rel(a, 0.263596) < 2e-6, "{a}");
        assert!(rel(b, 0.168701) < 2e-6, "{b}");
        assert!(rel(s.moment(0).unwrap(), 2.5 * 2.5 / 16.0) < 1e-14);
        assert!(rel(s.peak_frequency(), 0.60611) < 1e-5);
        assert!(rel(s.density(s.peak_frequency()), 0.92323) < 1e-5);
        assert!(rel(s.slope_peak_frequency(), 0.90635) < 1e-5);
        assert!(rel(s.slope_density(s.slope_peak_frequency()), 2.3536e-3) < 1e-4);
        assert!(rel(s.zero_crossing_period().unwrap(), 7.3640) < 1e-4);
        assert!(rel(s.peak_period(), 10.3664) < 1e-5);
        assert!(rel(s.mean_period().unwrap(), 1.000061 * 8.0) < 1e-6);
    }

    #[test]
    fn closed_form_moments_agree_with_quadrature() {
        let s = Spectrum::mpm_t1(1.0, 7.5).unwrap();
        for n in 0..=3 {
            let closed = s.moment(n).unwrap();
            let num = s.moment_band(n as i32, 0.0, 1e3).unwrap()
                + quad::integrate_to_inf(|w| w.powi(n as i32) * s.density(w), 1e3, 0.0, 1e-12).unwrap();
            assert!(rel(num, closed) < 1e-9, "n={n}: {num} vs {closed}");
        }
        assert!(s.moment(4).is_err());
    }

    #[test]
    fn mpm_conversions_are_exact() {
        let base = Spectrum::mpm_t1(3.0, 9.0).unwrap();
        let tz = base.zero_crossing_period().unwrap();
        let tp = base.peak_period();
        let w0 = base.peak_frequency();
        for s in
            [Spectrum::mpm_tz(3.0, tz).unwrap(), Spectrum::mpm_tp(3.0, tp).unwrap(), Spectrum::mpm_w0(3.0, w0).unwrap()]
        {
            let (a, b) = s.mpm_coefficients().unwrap();
            let (a0, b0) = base.mpm_coefficients().unwrap();
            assert!(rel(a, a0) < 1e-13 && rel(b, b0) < 1e-13);
        }
        // eq (2.7): Tz = 2 pi / (691 pi)^(1/4) T1
        assert!(rel(tz, TAU / (691.0 * PI).powf(0.25) * 9.0) < 1e-13);
    }

    #[test]
    fn slope_variance_truncated() {
        let s = Spectrum::mpm_t1(2.5, 8.0).unwrap();
        for (wmax, v) in [(2.0, 2.729e-3), (3.0, 3.834e-3), (5.0, 5.232e-3)] {
            assert!(rel(s.slope_variance(wmax).unwrap(), v) < 5e-4);
        }
        assert!(s.slope_variance(f64::INFINITY).is_err());
    }

    #[test]
    fn pm_wind_form_hs() {
        let u = 15.0;
        let s = Spectrum::pierson_moskowitz(u).unwrap();
        // Hs = 4 sqrt(8.1e-3 / (4 * 0.74)) U^2/g
        let hs = 4.0 * (8.1e-3_f64 / 2.96).sqrt() * u * u / G;
        assert!(rel(s.hm0().unwrap(), hs) < 1e-13);
    }

    #[test]
    fn jonswap_normalisations() {
        for gamma in [1.0, 2.0, 3.3, 5.0, 7.0] {
            let d = Spectrum::jonswap(3.0, 10.0, gamma, 0.07, 0.09, JonswapNormalisation::Dnv).unwrap();
            assert!(rel(d.hm0().unwrap(), 3.0) < 0.01, "gamma {gamma}: {}", d.hm0().unwrap());
            let e = Spectrum::jonswap(3.0, 10.0, gamma, 0.07, 0.09, JonswapNormalisation::Exact).unwrap();
            assert!(rel(e.hm0().unwrap(), 3.0) < 1e-9);
        }
        // gamma = 1, no normalisation: PM shape with wp, m0 = Hs^2/16 exactly
        let p = Spectrum::jonswap(2.0, 8.0, 1.0, 0.07, 0.09, JonswapNormalisation::None).unwrap();
        assert!(rel(p.moment(0).unwrap(), 0.25) < 1e-10);
        assert!(Spectrum::jonswap(2.0, 8.0, 0.5, 0.07, 0.09, JonswapNormalisation::Dnv).is_err());
    }

    #[test]
    fn torsethaugen_energy_split() {
        // both regimes: Hm0 close to Hs (A_gamma is an approximate normalisation)
        for (hs, tp) in [(4.0, 8.0), (4.0, 14.0), (2.0, 5.0)] {
            let s = Spectrum::torsethaugen(hs, tp).unwrap();
            assert!(rel(s.hm0().unwrap(), hs) < 0.03, "{hs} {tp}: {}", s.hm0().unwrap());
            if let Spectrum::Torsethaugen { parts, .. } = &s {
                assert!(rel(parts[0].hs.hypot(parts[1].hs), hs) < 1e-12);
            }
        }
        assert!(Spectrum::torsethaugen(4.0, 30.0).is_err());
    }

    #[test]
    fn ln_gamma_matches_known_values() {
        assert!(rel(ln_gamma(0.75).exp(), GAMMA_3_4) < 1e-14);
        assert!(rel(ln_gamma(0.25).exp(), GAMMA_1_4) < 1e-14);
        assert!(rel(ln_gamma(0.5).exp(), PI.sqrt()) < 1e-14);
        assert!(rel(ln_gamma(5.0).exp(), 24.0) < 1e-14);
        assert!(rel(ln_gamma(11.0).exp(), 3_628_800.0) < 1e-13);
        // the 2004 G0 = 3.26 is the exact value for N = M = 4 rounded: 4 / Gamma(3/4)
        assert!((g0_exact(4.0, 4.0) - 4.0 / GAMMA_3_4).abs() < 1e-13);
        assert!((g0_exact(4.0, 4.0) - 3.26).abs() < 5e-3);
    }

    fn t96(hs: f64, tp: f64) -> (Spectrum, [TorsethaugenPart; 2], bool) {
        let s = Spectrum::torsethaugen_1996(hs, tp).unwrap();
        let Spectrum::Torsethaugen { parts, wind_dominated, model, .. } = &s else { unreachable!() };
        assert_eq!(*model, TorsethaugenModel::Full1996);
        let (p, w) = (*parts, *wind_dominated);
        (s, p, w)
    }

    #[test]
    fn torsethaugen_1996_unit_gamma_part_has_exact_m0() {
        // G0 normalises the generalised JONSWAP shape exactly: m0 = H^2/16 for gamma = 1, any N, M
        for (n, m) in [(3.5, 4.0), (4.2, 4.0), (5.0, 1.7), (8.0, 3.0)] {
            let part = TorsethaugenPart::full(2.0, 9.0, 1.0, n, m);
            let zero = TorsethaugenPart::full(0.0, 5.0, 1.0, n, m);
            let s = Spectrum::Torsethaugen {
                hs: 2.0,
                tp: 9.0,
                parts: [part, zero],
                wind_dominated: true,
                model: TorsethaugenModel::Full1996,
            };
            assert!(rel(s.moment(0).unwrap(), 0.25) < 1e-9, "N {n} M {m}: {}", s.moment(0).unwrap());
        }
    }

    #[test]
    fn torsethaugen_1996_m0_is_hs2_over_16_within_the_fit() {
        // Hs^2 = H1^2 + H2^2 exactly; the fitted A_gamma leaves |m0/(Hs^2/16) - 1| <= 4.6e-2
        // (Hs 0.5 m, Tp 5 s; Hm0 within 2.3 %) over Hs 0.5-11 m and Tp 3.5-24 s (scipy quad, 1e-10)
        let mut worst = 0.0_f64;
        for hs in [0.5, 1.0, 2.0, 4.0, 7.0, 11.0] {
            for tp in [3.5, 5.0, 7.0, 9.0, 11.0, 13.0, 16.0, 19.0, 24.0] {
                let (s, parts, _) = t96(hs, tp);
                assert!(rel(parts[0].hs.hypot(parts[1].hs), hs) < 1e-12);
                let m0 = s.moment(0).unwrap();
                worst = worst.max(rel(m0, hs * hs / 16.0));
            }
        }
        assert!(worst < 5e-2, "worst relative m0 error {worst}");
        assert!(worst > 1e-2, "the fitted A_gamma is approximate: {worst}");
    }

    fn argmax(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
        let (mut a, mut b) = (lo, hi);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let c = b - r * (b - a);
            let d = a + r * (b - a);
            if f(c) > f(d) { b = d } else { a = c }
        }
        0.5 * (a + b)
    }

    #[test]
    fn torsethaugen_1996_part_peaks_and_regimes() {
        // wind dominated (Tp < Tf = 6.6 Hs^(1/3) = 10.48 s for Hs = 4): the primary part is the wind
        // sea at Tp, the swell part peaks at Tf + 2 s; swell dominated: the wind sea is shorter
        for (hs, tp, wind) in [(4.0, 7.0, true), (4.0, 15.0, false), (1.0, 4.0, true), (7.0, 18.0, false)] {
            let (_, parts, w) = t96(hs, tp);
            assert_eq!(w, wind);
            let tf = 6.6 * f64::cbrt(hs);
            assert_eq!(parts[0].tp, tp);
            if wind {
                assert!(rel(parts[1].tp, tf + 2.0) < 1e-15 && parts[1].tp > tp);
            } else {
                assert!(parts[1].tp < tp);
            }
            for p in parts {
                // d/dfn [fn^-N exp(-(N/M) fn^-M)] = 0 at fn = 1 and gamma^r is stationary there
                let wp = TAU / p.tp;
                let got = argmax(|w| p.density(w), 0.5 * wp, 2.0 * wp);
                assert!(rel(got, wp) < 1e-6, "{hs} {tp}: {got} vs {wp}");
            }
        }
    }

    #[test]
    fn torsethaugen_limits_and_continuity() {
        let hs = 3.0_f64;
        let tf = 6.6 * hs.cbrt();
        for model in [TorsethaugenModel::Simplified2004, TorsethaugenModel::Full1996] {
            // at Tp = Tf all energy is in one peak (eps = 0, R = 1)
            let s = Spectrum::torsethaugen_with(hs, tf, model).unwrap();
            let Spectrum::Torsethaugen { parts, .. } = &s else { unreachable!() };
            assert_eq!(parts[1].hs, 0.0);
            assert!(rel(parts[0].hs, hs) < 1e-15);
            // continuity of S(omega) across the regime boundary
            let lo = Spectrum::torsethaugen_with(hs, tf * (1.0 - 1e-9), model).unwrap();
            let hi = Spectrum::torsethaugen_with(hs, tf * (1.0 + 1e-9), model).unwrap();
            // (dS/dTp ~ N f^-M S/Tp is bounded by a few times the peak density over Tp)
            let peak = lo.density(TAU / tf);
            for i in 1..200 {
                let w = 0.02 * f64::from(i);
                let (a, b) = (lo.density(w), hi.density(w));
                assert!((a - b).abs() <= 1e-7 * peak, "{model:?} w {w}: {a} vs {b}");
            }
        }
        // far limits of the energy split (1996): eps_l = 1 at Tp = Tl, eps_u -> 1 at Tp -> 25 s
        let tl = 2.0 * hs.sqrt();
        let (_, p, _) = t96(hs, tl);
        assert!(rel(p[0].hs, hs * (0.7 + 0.3 * (-4.0f64).exp())) < 1e-13);
        let (_, p, _) = t96(hs, 25.0 - 1e-12);
        assert!(rel(p[0].hs, hs * (0.6 + 0.4 * (-1.0f64 / 0.09).exp())) < 1e-9);
    }

    #[test]
    fn torsethaugen_1996_bad_input() {
        for (hs, tp, field) in [
            (0.0, 8.0, "wave.hs"),
            (-1.0, 8.0, "wave.hs"),
            (f64::NAN, 8.0, "wave.hs"),
            (2.0, 0.0, "wave.tp"),
            (2.0, 25.0, "wave.tp"),
            (2.0, f64::INFINITY, "wave.tp"),
        ] {
            let e = Spectrum::torsethaugen_1996(hs, tp).unwrap_err();
            assert_eq!(e.kind(), crate::error::ErrorKind::Config, "{e}");
            assert!(e.to_string().starts_with(field), "{e}");
        }
    }

    #[test]
    fn invalid_inputs_name_the_field() {
        let e = Spectrum::mpm_t1(-1.0, 8.0).unwrap_err();
        assert!(e.to_string().starts_with("wave.hs"), "{e}");
        let e = Spectrum::mpm_t1(1.0, 0.0).unwrap_err();
        assert!(e.to_string().starts_with("wave.t1"), "{e}");
        assert!(Spectrum::mpm_tp(1.0, f64::NAN).is_err());
        let s = Spectrum::mpm_t1(1.0, 8.0).unwrap();
        assert_eq!(s.density(0.0), 0.0);
        assert_eq!(s.density(1e-30), 0.0);
        assert_eq!(s.density(f64::NAN), 0.0);
    }
}
