//! 1-DOF roll seakeeping model of Sec 3.1.2 (eqs 3.1-3.19): linear and nonlinear roll
//! equations, hull-data approximations (eqs 3.8-3.10), speed-dependent damping (Table 3.1),
//! roll RAO per unit wave slope (eq 3.16), roll spectrum (eq 3.1) and roll time series
//! (eq 3.19) with an encounter phase integrated online for a time-varying heading and speed.
//!
//! Conventions: encounter angle `chi` as Fig 2.8 (0 = following, pi/2 = beam, pi = head seas),
//! forward speed `U` (m/s), wave frequency `omega` (rad/s), encounter frequency
//! `w_e = omega - omega^2 U cos(chi) / g` (eq 2.19, the `/g` form, §8 #1). Wave components are
//! given in the **wave-frequency** domain (frequencies, elevation amplitudes, phases) and mapped
//! pairwise to `w_e`; a negative `w_e` (following-sea components overtaken by the ship) is kept
//! with its sign, so `cos(w_e t + arg R(w_e) + eps)` is the physical response
//! (`R(-w) = conj R(w)`). Roll `phi` in rad, positive starboard down.

use nalgebra::{Complex, Vector2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Uniform};

use crate::G;
use crate::error::{MarineError, Result, check};
use crate::integrate::rk4_step;
use crate::waves::Spectrum;

/// Ship speeds of Table 3.1 (kn).
pub const TABLE_3_1_SPEED_KN: [f64; 6] = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0];
/// Non-dimensional roll damping of Table 3.1 at [`TABLE_3_1_SPEED_KN`].
pub const TABLE_3_1_ZETA: [f64; 6] = [0.106, 0.112, 0.117, 0.122, 0.127, 0.132];
/// One knot in m/s.
pub const KNOT: f64 = 1852.0 / 3600.0;

/// Roll damping ratio at forward speed `u` (m/s) by linear interpolation in Table 3.1.
///
/// Speeds outside the table (0-25 kn) are a [`MarineError::Config`] (no extrapolation).
pub fn zeta_from_speed(u: f64) -> Result<f64> {
    let kn = u / KNOT;
    let last = TABLE_3_1_SPEED_KN[5];
    if !(kn.is_finite() && (0.0..=last + 1e-9).contains(&kn)) {
        return Err(MarineError::config(
            "roll.speed",
            u,
            format!("a speed in [0, {} m/s] (Table 3.1: 0-25 kn)", last * KNOT),
        ));
    }
    let kn = kn.min(last);
    let i = ((kn / 5.0).floor() as usize).min(4);
    let t = (kn - TABLE_3_1_SPEED_KN[i]) / 5.0;
    Ok(TABLE_3_1_ZETA[i] + t * (TABLE_3_1_ZETA[i + 1] - TABLE_3_1_ZETA[i]))
}

/// Encounter frequency (eq 2.19), re-exported from [`crate::waves`].
pub use crate::waves::encounter::{encounter_frequency, encounter_jacobian};

/// Hull data of Sec 3.1.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollHull {
    /// Transverse metacentric height `GM_t` (m).
    pub gm_t: f64,
    /// Beam overall `B_OA` (m).
    pub boa: f64,
    /// Displaced volume `Vol` (m^3).
    pub volume: f64,
    /// Water density `rho` (kg/m^3).
    pub rho: f64,
}

/// Coefficients of the linear roll equation (3.6) `a phi_ddot + b phi_dot + c phi = f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRoll {
    /// Inertia incl. added inertia `a = I + I_add` (kg m^2).
    pub a: f64,
    /// Linear damping `b` (N m s/rad).
    pub b: f64,
    /// Restoring `c = rho g Vol GM_t` (N m/rad).
    pub c: f64,
}

impl LinearRoll {
    /// From hull data (eqs 3.8-3.10): `I = rho Vol (0.35 B_OA)^2`, `I_add = 0.3 I`,
    /// `a = I + I_add`, `c = rho g Vol GM_t`, `b = 2 zeta sqrt(c a)`.
    pub fn from_hull(hull: &RollHull, zeta: f64) -> Result<Self> {
        check::positive("roll.gm_t", hull.gm_t)?;
        check::positive("roll.boa", hull.boa)?;
        check::positive("roll.volume", hull.volume)?;
        check::positive("roll.rho", hull.rho)?;
        check::in_range("roll.zeta", zeta, 0.0, 1.0)?;
        let k_roll = 0.35 * hull.boa;
        let i = hull.rho * hull.volume * k_roll * k_roll;
        let a = 1.3 * i;
        let c = hull.rho * G * hull.volume * hull.gm_t;
        Ok(Self { a, b: 2.0 * zeta * (c * a).sqrt(), c })
    }

    /// From `(a, b, c)` directly (`a`, `c` > 0, `b` >= 0).
    pub fn new(a: f64, b: f64, c: f64) -> Result<Self> {
        Ok(Self {
            a: check::positive("roll.a", a)?,
            b: check::non_negative("roll.b", b)?,
            c: check::positive("roll.c", c)?,
        })
    }

    /// Natural frequency `w0 = sqrt(c/a)` (rad/s), eq (3.8).
    pub fn w0(&self) -> f64 {
        (self.c / self.a).sqrt()
    }

    /// Damping ratio `zeta = b / (2 sqrt(c a))`, eq (3.8).
    pub fn zeta(&self) -> f64 {
        self.b / (2.0 * (self.c * self.a).sqrt())
    }

    /// Static gain `K = 1/c` (rad/(N m)), eq (3.8).
    pub fn gain(&self) -> f64 {
        1.0 / self.c
    }
}

/// Nonlinear roll equation (3.2)-(3.4):
/// `a phi_ddot + b phi_dot + K_p|p| phi_dot |phi_dot| + c phi + K_phi3 phi^3 = f(t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollModel {
    /// Linear part.
    pub linear: LinearRoll,
    /// Quadratic damping `K_p|p|` (N m s^2/rad^2, >= 0).
    pub k_p_abs: f64,
    /// Cubic restoring `K_phi3` (N m/rad^3).
    pub k_phi3: f64,
}

impl RollModel {
    /// Model with the extra nonlinear terms (both zero: the linear model of eq 3.6).
    pub fn new(linear: LinearRoll, k_p_abs: f64, k_phi3: f64) -> Result<Self> {
        check::non_negative("roll.k_p_abs", k_p_abs)?;
        check::finite("roll.k_phi3", k_phi3)?;
        Ok(Self { linear, k_p_abs, k_phi3 })
    }

    /// State derivative `[phi_dot, p_dot]` for state `x = [phi, p]` and moment `f` (N m).
    #[inline]
    pub fn rhs(&self, x: &Vector2<f64>, f: f64) -> Vector2<f64> {
        let (phi, p) = (x[0], x[1]);
        let l = &self.linear;
        let p_dot = (f - l.b * p - self.k_p_abs * p * p.abs() - l.c * phi - self.k_phi3 * phi * phi * phi) / l.a;
        Vector2::new(p, p_dot)
    }
}

/// Roll RAO per unit wave slope of eq (3.16):
/// `R(omega, chi, U) = sin(chi) w0^2 / (w0^2 - w_e^2 + j 2 zeta w0 w_e)`, `w_e` signed.
#[inline]
pub fn roll_rao(omega: f64, chi: f64, u: f64, w0: f64, zeta: f64) -> Complex<f64> {
    let we = encounter_frequency(omega, u, chi);
    rao_at_encounter(we, chi, w0, zeta)
}

#[inline]
fn rao_at_encounter(we: f64, chi: f64, w0: f64, zeta: f64) -> Complex<f64> {
    let num = chi.sin() * w0 * w0;
    let den = Complex::new(w0 * w0 - we * we, 2.0 * zeta * w0 * we);
    if den.re.is_finite() && den.im.is_finite() {
        return Complex::new(num, 0.0) / den;
    }
    // |we| so large that we^2 overflows (a wave frequency ~1e154 rad/s or more): the same
    // quotient with numerator and denominator divided by we^2, which tends to 0 as it should
    let r = w0 / we;
    Complex::new(num / we / we, 0.0) / Complex::new(r * r - 1.0, 2.0 * zeta * r)
}

/// Roll spectrum of eq (3.1) on the wave-frequency grid `omega` for elevation spectrum
/// `s_elev` (m^2 s/rad): returns `(w_e, s_phi_wave, s_phi_enc)` with
/// `s_phi_wave = |R|^2 S_slope(omega)`, `S_slope = omega^4/g^2 S(omega)` (eq 2.8, §8 #4),
/// the density per unit wave frequency (rad^2 s/rad; its integral over `omega` is the roll
/// variance), and `s_phi_enc = s_phi_wave / |d w_e / d omega|` the density per unit encounter
/// frequency (infinite where `d w_e/d omega = 0`, i.e. at `omega = g / (2 U cos chi)`).
pub fn roll_spectrum(
    omega: &[f64],
    s_elev: &[f64],
    chi: f64,
    u: f64,
    w0: f64,
    zeta: f64,
) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    check_rao_args(chi, u, w0, zeta)?;
    check::len("roll_spectrum.s_elev", s_elev.len(), omega.len())?;
    check::all_finite("roll_spectrum.omega", omega)?;
    check::all_finite("roll_spectrum.s_elev", s_elev)?;
    let mut we = Vec::with_capacity(omega.len());
    let mut sw = Vec::with_capacity(omega.len());
    let mut se = Vec::with_capacity(omega.len());
    for (&w, &s) in omega.iter().zip(s_elev) {
        let r = roll_rao(w, chi, u, w0, zeta);
        let s_slope = w.powi(4) / (G * G) * s;
        let val = r.norm_sqr() * s_slope;
        let jac = encounter_jacobian(w, u, chi).abs();
        we.push(encounter_frequency(w, u, chi));
        sw.push(val);
        se.push(if jac > 0.0 { val / jac } else { f64::INFINITY });
    }
    Ok((we, sw, se))
}

fn check_rao_args(chi: f64, u: f64, w0: f64, zeta: f64) -> Result<()> {
    check::finite("roll.chi", chi)?;
    check::non_negative("roll.speed", u)?;
    check::positive("roll.w0", w0)?;
    check::in_range("roll.zeta", zeta, 0.0, 1.0)?;
    Ok(())
}

/// Wave-induced roll by superposition, eq (3.19), with the encounter phase integrated online.
///
/// Components `i` (wave frequency `omega_i`, elevation amplitude `zeta_i`, phase `eps_i`)
/// give slope amplitudes `alpha_i = k_i zeta_i`, `k_i = omega_i^2 / g` (deep water), and
/// `phi(t) = sum_i |R_i| alpha_i cos(theta_i(t) + arg R_i + eps_i)` with the encounter phase
/// `theta_i(t) = int_0^t w_e,i(chi(s), U(s)) ds`. For constant `chi`, `U`,
/// `theta_i = w_e,i t` and this is eq (3.19) with `zeta_i = sqrt(2 S(omega_i) d omega_i)`.
/// The phase integral uses the trapezoidal rule over each [`advance`](Self::advance) step
/// (exact for piecewise-linear `chi`, `U` in `w_e`, i.e. exact when they are constant).
#[derive(Debug, Clone, PartialEq)]
pub struct RollWaveResponse {
    omega: Vec<f64>,
    alpha: Vec<f64>,
    eps: Vec<f64>,
    theta: Vec<f64>,
    w0: f64,
    zeta: f64,
    chi: f64,
    u: f64,
    t: f64,
    /// `|R_i| alpha_i exp(j (arg R_i + eps_i))` for `cache = (chi, U)`.
    k: Vec<Complex<f64>>,
    cache: Option<(f64, f64)>,
    /// Phasors `exp(j theta_i)`, rotated by `rot_i = exp(j d theta_i)` while `(h, chi, U)` stay
    /// constant and re-synchronised from `theta_i` every [`RESYNC`] steps.
    z: Vec<Complex<f64>>,
    rot: Vec<Complex<f64>>,
    rot_key: Option<(f64, f64)>,
    since_sync: u32,
}

/// Steps between re-synchronisations of the phasors from the phases (bounds rounding drift).
const RESYNC: u32 = 64;

impl RollWaveResponse {
    /// Response at `t = 0` to the given components (equal lengths, `omega > 0`,
    /// amplitudes >= 0), with roll parameters `w0` (rad/s), `zeta`, initial `chi` (rad) and
    /// `u` (m/s).
    pub fn new(omega: &[f64], amp: &[f64], eps: &[f64], w0: f64, zeta: f64, chi: f64, u: f64) -> Result<Self> {
        check_rao_args(chi, u, w0, zeta)?;
        check::len("roll.amplitudes", amp.len(), omega.len())?;
        check::len("roll.phases", eps.len(), omega.len())?;
        check::all_finite("roll.phases", eps)?;
        for (i, (&w, &a)) in omega.iter().zip(amp).enumerate() {
            check::positive(&format!("roll.omega[{i}]"), w)?;
            check::non_negative(&format!("roll.amplitudes[{i}]"), a)?;
        }
        let alpha = omega.iter().zip(amp).map(|(w, a)| w * w / G * a).collect();
        Ok(Self {
            omega: omega.to_vec(),
            alpha,
            eps: eps.to_vec(),
            theta: vec![0.0; omega.len()],
            w0,
            zeta,
            chi,
            u,
            t: 0.0,
            k: vec![Complex::new(0.0, 0.0); omega.len()],
            cache: None,
            z: vec![Complex::new(1.0, 0.0); omega.len()],
            rot: vec![Complex::new(1.0, 0.0); omega.len()],
            rot_key: None,
            since_sync: 0,
        })
    }

    /// Recomputes the RAO of every component if `chi` or `U` changed since the last call.
    fn refresh_rao(&mut self) {
        if self.cache == Some((self.chi, self.u)) {
            return;
        }
        let c = self.u * self.chi.cos() / G;
        for i in 0..self.omega.len() {
            let w = self.omega[i];
            let r = rao_at_encounter(w - w * w * c, self.chi, self.w0, self.zeta);
            self.k[i] = Complex::from_polar(r.norm() * self.alpha[i], r.arg() + self.eps[i]);
        }
        self.cache = Some((self.chi, self.u));
    }

    /// Time since the start (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Advances by `h` (s, > 0) to the new encounter angle `chi` and speed `u`:
    /// `theta_i += h (w_e,i(old) + w_e,i(new)) / 2`.
    pub fn advance(&mut self, h: f64, chi: f64, u: f64) -> Result<()> {
        check::positive("roll.h", h)?;
        check::finite("roll.chi", chi)?;
        check::non_negative("roll.speed", u)?;
        use std::f64::consts::TAU;
        // trapezoid: h (w_e(old) + w_e(new)) / 2 = h (w - w^2 (c_old + c_new) / 2)
        let c_mid = 0.5 * (self.u * self.chi.cos() + u * chi.cos()) / G;
        if self.rot_key != Some((h, c_mid)) {
            for (r, &w) in self.rot.iter_mut().zip(&self.omega) {
                *r = Complex::from_polar(1.0, h * (w - w * w * c_mid));
            }
            self.rot_key = Some((h, c_mid));
        }
        for (th, &w) in self.theta.iter_mut().zip(&self.omega) {
            let x = *th + h * (w - w * w * c_mid);
            // kept in [0, 2 pi): bounded rounding error over long records
            *th = if (0.0..TAU).contains(&x) { x } else { x.rem_euclid(TAU) };
        }
        self.since_sync += 1;
        if self.since_sync >= RESYNC {
            for (z, &th) in self.z.iter_mut().zip(&self.theta) {
                *z = Complex::from_polar(1.0, th);
            }
            self.since_sync = 0;
        } else {
            for (z, r) in self.z.iter_mut().zip(&self.rot) {
                *z *= r;
            }
        }
        self.chi = chi;
        self.u = u;
        self.t += h;
        Ok(())
    }

    /// Roll angle now (rad), RAO superposition (eq 3.19). The RAO is recomputed only when
    /// `chi` or `U` changed since the previous call.
    pub fn roll(&mut self) -> f64 {
        self.refresh_rao();
        // Re(K_i exp(j theta_i)) = |R_i| alpha_i cos(theta_i + arg R_i + eps_i)
        self.k.iter().zip(&self.z).map(|(k, z)| k.re * z.re - k.im * z.im).sum()
    }

    /// Effective wave slope acting on the hull `sin(chi) sum_i alpha_i cos(theta_i + w_e,i dt +
    /// eps_i)` at `dt` (s) after now, with the current `chi`, `U` (the Froude-Krylov moment of
    /// eq 3.14 is `f = c` times this).
    pub fn slope(&self, dt: f64) -> f64 {
        let c = self.u * self.chi.cos() / G;
        let mut s = 0.0;
        for i in 0..self.omega.len() {
            let w = self.omega[i];
            s += self.alpha[i] * (self.theta[i] + (w - w * w * c) * dt + self.eps[i]).cos();
        }
        self.chi.sin() * s
    }

    /// Roll time series at `t_k = k h`, `k = 0..n` (`n + 1` samples) for per-sample `chi[k]`,
    /// `u[k]` (length `n + 1`), by RAO superposition; consumes the response's clock.
    pub fn time_series(&mut self, h: f64, chi: &[f64], u: &[f64]) -> Result<Vec<f64>> {
        check::len("roll.speed", u.len(), chi.len())?;
        let mut out = Vec::with_capacity(chi.len());
        let mut check = crate::parallel::InterruptCheck::per_work(self.omega.len());
        for k in 0..chi.len() {
            check.tick("roll time series")?;
            if k > 0 {
                self.advance(h, chi[k], u[k])?;
            } else {
                self.chi = check::finite("roll.chi", chi[0])?;
                self.u = check::non_negative("roll.speed", u[0])?;
            }
            out.push(self.roll());
        }
        Ok(out)
    }
}

/// Integrates the roll ODE (3.2)/(3.6) forced by `f = c * slope(t)` (eq 3.14 with the
/// exponential dropped) with RK4, step `h`, from `x0 = [phi0, p0]`, for per-sample `chi[k]`,
/// `u[k]` (`n + 1` samples; the forcing within a step uses the heading/speed at its start).
/// Returns `n + 1` rows `[phi, p]`, row-major.
pub fn simulate_roll_ode(
    model: &RollModel,
    waves: &mut RollWaveResponse,
    x0: [f64; 2],
    h: f64,
    chi: &[f64],
    u: &[f64],
) -> Result<Vec<f64>> {
    check::positive("roll.h", h)?;
    check::len("roll.speed", u.len(), chi.len())?;
    check::all_finite("roll.x0", &x0)?;
    if chi.is_empty() {
        return Err(MarineError::config("roll.chi", "length 0", "at least one sample"));
    }
    waves.chi = check::finite("roll.chi", chi[0])?;
    waves.u = check::non_negative("roll.speed", u[0])?;
    let c = model.linear.c;
    let mut x = Vector2::new(x0[0], x0[1]);
    let mut out = Vec::with_capacity(2 * chi.len());
    out.extend_from_slice(x.as_slice());
    // four slope evaluations of every wave component per step
    let mut check = crate::parallel::InterruptCheck::per_work(4 * waves.omega.len());
    for k in 1..chi.len() {
        check.tick("roll ODE")?;
        let w: &RollWaveResponse = waves;
        let mut f = |t: f64, s: &Vector2<f64>| model.rhs(s, c * w.slope(t));
        x = rk4_step(&mut f, 0.0, &x, h);
        if !(x[0].is_finite() && x[1].is_finite()) {
            return Err(MarineError::numerical("roll.ode", format!("state not finite at step {k} (h = {h})")));
        }
        // the step used the start-of-step heading; now move the waves to the new one
        let (chi0, u0) = (waves.chi, waves.u);
        waves.advance(h, chi0, u0)?;
        waves.chi = chi[k];
        waves.u = check::non_negative("roll.speed", u[k])?;
        out.extend_from_slice(x.as_slice());
    }
    Ok(out)
}

/// Froude-Krylov roll moment of eqs (3.12)-(3.16) as a sum of sinusoids on the MPM spectrum:
/// `K_wave(t) = c sin(chi) sum_i sqrt(2 S_slope(w_i) dw) cos(w_e,i t + eps_i)` (`c = rho g Vol
/// GM_t`, so that the 1-DOF roll model driven by it has exactly the RAO of eq 3.16), `w_e,i` of
/// eq 2.19 at the constant encounter angle `chi`, advanced by exact phasor rotation.
///
/// Stored as a structure of arrays (`re`, `im` of the phasors, `cos`, `sin` of the rotations) so
/// the rotation of all components vectorises; the sum is accumulated in component order.
#[derive(Debug, Clone)]
pub struct RaoMoment {
    amp: Vec<f64>,
    rot_re: Vec<f64>,
    rot_im: Vec<f64>,
    re: Vec<f64>,
    im: Vec<f64>,
}

impl RaoMoment {
    /// `n` components on a uniform grid of `[w_min, w_max]` wave frequencies, random phases from
    /// `seed`, moment scale `c sin(chi)` (N m per rad of slope), step `h` (s).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        hs: f64,
        t1: f64,
        chi: f64,
        speed: f64,
        c: f64,
        w_min: f64,
        w_max: f64,
        n: usize,
        h: f64,
        seed: u64,
    ) -> Result<Self> {
        check::positive("hs", hs)?;
        check::positive("t1", t1)?;
        check::positive("w_min", w_min)?;
        check::positive("h", h)?;
        check::finite("c", c)?;
        check::finite("chi", chi)?;
        check::non_negative("speed", speed)?;
        crate::caps::count("n", n, crate::caps::MAX_COMPONENTS)?;
        if w_max.partial_cmp(&w_min) != Some(std::cmp::Ordering::Greater) || n < 2 {
            return Err(MarineError::config("w_max", w_max, format!("> w_min = {w_min} with n >= 2 components")));
        }
        let spectrum = Spectrum::mpm_t1(hs, t1)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(7);
        let uni = Uniform::new(0.0, std::f64::consts::TAU)
            .map_err(|e| MarineError::numerical("seakeeping.rao_moment", e.to_string()))?;
        let dw = (w_max - w_min) / (n - 1) as f64;
        let mut out = Self {
            amp: Vec::with_capacity(n),
            rot_re: Vec::with_capacity(n),
            rot_im: Vec::with_capacity(n),
            re: Vec::with_capacity(n),
            im: Vec::with_capacity(n),
        };
        for i in 0..n {
            let w = w_min + dw * i as f64;
            let ss = spectrum.slope_density(w);
            out.amp.push(c * chi.sin() * (2.0 * ss * dw).sqrt());
            let we = encounter_frequency(w, speed, chi);
            let (s, co) = (we * h).sin_cos();
            out.rot_re.push(co);
            out.rot_im.push(s);
            let (s, co) = uni.sample(&mut rng).sin_cos();
            out.re.push(co);
            out.im.push(s);
        }
        Ok(out)
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.amp.len()
    }

    /// Whether there are no components (never true for a constructed moment).
    pub fn is_empty(&self) -> bool {
        self.amp.is_empty()
    }

    /// Standard deviation of the moment, `sqrt(sum amp_i^2 / 2)` (N m).
    pub fn std(&self) -> f64 {
        (self.amp.iter().map(|a| a * a).sum::<f64>() / 2.0).sqrt()
    }

    /// Current moment (N m), then advances one step.
    ///
    /// The sum runs in [`LANES`] interleaved partial sums (component `i` into lane `i % LANES`,
    /// lanes added in order at the end): a fixed order, so results are reproducible, and
    /// independent additions, so the loop vectorises.
    pub fn next_value(&mut self) -> f64 {
        let n = self.amp.len();
        let full = n - n % LANES;
        let mut acc = [0.0; LANES];
        let (re_h, re_t) = self.re.split_at_mut(full);
        let (im_h, im_t) = self.im.split_at_mut(full);
        let chunks = re_h
            .chunks_exact_mut(LANES)
            .zip(im_h.chunks_exact_mut(LANES))
            .zip(self.rot_re[..full].chunks_exact(LANES))
            .zip(self.rot_im[..full].chunks_exact(LANES))
            .zip(self.amp[..full].chunks_exact(LANES));
        for ((((re, im), cr), ci), amp) in chunks {
            // fixed-length views: no bounds checks, so the lanes vectorise
            let (re, im): (&mut [f64; LANES], &mut [f64; LANES]) =
                (re.try_into().unwrap_or_else(|_| unreachable!()), im.try_into().unwrap_or_else(|_| unreachable!()));
            let (cr, ci, amp): (&[f64; LANES], &[f64; LANES], &[f64; LANES]) = (
                cr.try_into().unwrap_or_else(|_| unreachable!()),
                ci.try_into().unwrap_or_else(|_| unreachable!()),
                amp.try_into().unwrap_or_else(|_| unreachable!()),
            );
            for l in 0..LANES {
                let (a, b) = (re[l], im[l]);
                acc[l] += amp[l] * a;
                re[l] = a * cr[l] - b * ci[l];
                im[l] = a * ci[l] + b * cr[l];
            }
        }
        for (j, (a, b)) in re_t.iter_mut().zip(im_t.iter_mut()).enumerate() {
            let i = full + j;
            let (x, y) = (*a, *b);
            acc[i % LANES] += self.amp[i] * x;
            *a = x * self.rot_re[i] - y * self.rot_im[i];
            *b = x * self.rot_im[i] + y * self.rot_re[i];
        }
        acc.iter().sum()
    }
}

/// Partial sums of [`RaoMoment::next_value`].
pub const LANES: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roll_rao_tends_to_zero_at_overflowing_frequencies() {
        // |RAO| <= |sin chi| w0^2 / |w0^2 - we^2| for large we: ~ 1e-300 and below, never NaN
        for w in [1e160, -1e300, 1e300, f64::MAX] {
            let r = roll_rao(w, 1.0, 1.0, 1.0, 1.0);
            assert!(r.re.is_finite() && r.im.is_finite() && r.norm() < 1e-300, "omega = {w:e}: {r}");
        }
        // ordinary frequencies keep the direct quotient
        let r = roll_rao(0.8, 1.0, 5.0, 0.6, 0.1);
        let we = encounter_frequency(0.8, 5.0, 1.0);
        let direct =
            Complex::new(1f64.sin() * 0.6 * 0.6, 0.0) / Complex::new(0.6 * 0.6 - we * we, 2.0 * 0.1 * 0.6 * we);
        assert_eq!(r, direct);
    }
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn hull_data_of_the_spec() {
        // §2.2: rho 1025, GMt 1.1, BOA 8.6, Vol 357 -> a = 4.3099e6, c = 3.9487e6, w0 0.95718
        let hull = RollHull { gm_t: 1.1, boa: 8.6, volume: 357.0, rho: 1025.0 };
        let l = LinearRoll::from_hull(&hull, 0.122).unwrap();
        assert_relative_eq!(l.a, 4.3099e6, max_relative = 1e-4);
        assert_relative_eq!(l.c, 3.9487e6, max_relative = 1e-4);
        assert_relative_eq!(l.b, 1.0066e6, max_relative = 1e-4);
        assert_relative_eq!(l.w0(), (G * 1.1 / (1.3 * (0.35_f64 * 8.6).powi(2))).sqrt(), epsilon = 1e-12);
        assert_relative_eq!(l.w0(), 0.95718, max_relative = 1e-5);
        assert_relative_eq!(l.zeta(), 0.122, epsilon = 1e-14);
    }

    #[test]
    fn table_3_1_interpolation() {
        for (kn, z) in TABLE_3_1_SPEED_KN.iter().zip(TABLE_3_1_ZETA) {
            assert_relative_eq!(zeta_from_speed(kn * KNOT).unwrap(), z, epsilon = 1e-12);
        }
        assert_relative_eq!(zeta_from_speed(12.5 * KNOT).unwrap(), 0.1195, epsilon = 1e-12);
        assert!(zeta_from_speed(26.0 * KNOT).is_err());
        assert!(zeta_from_speed(-1.0).is_err());
    }

    #[test]
    fn resonance_and_negative_encounter() {
        let (w0, z) = (1.1135, 0.122);
        // zero speed, beam: |R(w0)| = 1/(2 zeta)
        assert_relative_eq!(roll_rao(w0, PI / 2.0, 0.0, w0, z).norm(), 1.0 / (2.0 * z), epsilon = 1e-12);
        // negative w_e gives the conjugate of the positive one
        let r = rao_at_encounter(-0.7, 0.8, w0, z);
        let s = rao_at_encounter(0.7, 0.8, w0, z);
        assert_relative_eq!(r.re, s.re, epsilon = 1e-15);
        assert_relative_eq!(r.im, -s.im, epsilon = 1e-15);
    }

    #[test]
    fn constant_heading_phase_is_we_t() {
        let mut r = RollWaveResponse::new(&[0.5, 1.0], &[1.0, 0.5], &[0.1, 0.2], 1.0, 0.1, 2.0, 7.0).unwrap();
        for _ in 0..1000 {
            r.advance(0.01, 2.0, 7.0).unwrap();
        }
        let t = r.time();
        let expect = (encounter_frequency(1.0, 7.0, 2.0) * t).rem_euclid(std::f64::consts::TAU);
        assert_relative_eq!(r.theta[1], expect, epsilon = 1e-10);
    }

    #[test]
    fn phasor_roll_matches_direct_sum() {
        let omega = [0.4, 0.7, 1.1, 1.6];
        let amp = [0.3, 0.5, 0.2, 0.1];
        let eps = [0.1, 2.0, 4.0, 5.5];
        let (w0, z, u) = (0.957, 0.122, 7.7);
        let mut r = RollWaveResponse::new(&omega, &amp, &eps, w0, z, 2.2, u).unwrap();
        let (h, n) = (0.05, 1000);
        for k in 1..=n {
            // constant heading for the first half (phasor rotation), turning afterwards
            let chi = if k <= n / 2 { 2.2 } else { 2.2 + 0.001 * f64::from(k - n / 2) };
            r.advance(h, chi, u).unwrap();
            let direct: f64 = (0..4)
                .map(|i| {
                    let rao = roll_rao(omega[i], chi, u, w0, z);
                    rao.norm() * omega[i] * omega[i] / G * amp[i] * (r.theta[i] + rao.arg() + eps[i]).cos()
                })
                .sum();
            assert_relative_eq!(r.roll(), direct, epsilon = 1e-12);
        }
    }

    #[test]
    fn rao_moment_phasors_equal_direct_cosines_and_amplitudes_match_the_spectrum() {
        let (hs, t1, chi, u, h) = (2.5, 7.5, 1.2, 7.0, 0.05);
        let mut m = RaoMoment::new(hs, t1, chi, u, 2.0, 0.2, 3.0, 200, h, 3).unwrap();
        let spectrum = Spectrum::mpm_t1(hs, t1).unwrap();
        let eps: Vec<f64> = m.im.iter().zip(&m.re).map(|(s, c)| s.atan2(*c)).collect();
        let k_end = 20_000u32;
        let mut last = 0.0;
        for _ in 0..=k_end {
            last = m.next_value();
        }
        let t = h * f64::from(k_end);
        let dw = 2.8 / 199.0;
        let mut direct = 0.0;
        let mut var = 0.0;
        for i in 0..200 {
            let w = 0.2 + dw * i as f64;
            let ss = spectrum.slope_density(w);
            let a = 2.0 * chi.sin() * (2.0 * ss * dw).sqrt();
            assert!((a - m.amp[i]).abs() < 1e-15);
            direct += a * (encounter_frequency(w, u, chi) * t + eps[i]).cos();
            var += a * a / 2.0;
        }
        assert!((last - direct).abs() < 1e-9 * var.sqrt(), "{last} vs {direct}");
        // sum of amp^2/2 = (2 sin chi)^2 int S_slope dw on the grid (eq 2.13-2.14)
        let n = 100_000u32;
        let dq = 2.8 / f64::from(n);
        let integral: f64 = (0..n)
            .map(|k| {
                let w = 0.2 + dq * (f64::from(k) + 0.5);
                spectrum.slope_density(w) * dq
            })
            .sum::<f64>()
            * (2.0 * chi.sin()).powi(2);
        assert!((var / integral - 1.0).abs() < 0.01, "{var} vs {integral}");
    }
}
