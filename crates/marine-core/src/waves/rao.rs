//! First-order wave loads / wave-frequency motions from RAO tables and second-order drift
//! (thesis eq 2.16, corrected per spec §8 #1 and #2).
//!
//! Tables are given on a frequency grid `omega` (rad/s, strictly increasing) times a heading
//! grid `chi` (rad, strictly increasing in `[0, 2 pi)`) times `n_dof` outputs, flattened
//! row-major as `[i_omega][i_heading][i_dof]`. The heading of the table is the encounter angle
//! of Fig 2.8, `chi = beta - psi` (0 = following seas, pi = head seas), `beta` the propagation
//! direction of the component and `psi` the vessel heading.
//!
//! Interpolation: linear in frequency; linear in heading with wrap-around at 2 pi (the segment
//! from the last heading to the first + 2 pi). Two published conventions for the complex value
//! ([`RaoInterpolation`]): amplitudes linearly and phases linearly along the shortest arc (`ssa`
//! of the difference, so a phase jump across +-pi is not smeared through 0; the default, exact
//! for an amplitude and a phase linear in frequency), or the real and imaginary parts linearly
//! (exact for a complex RAO linear in frequency; no phase unwrapping needed; the amplitude dips
//! between nodes whose phases differ). Both return the node values exactly at the nodes.
//! Signed drift tables are real: both conventions interpolate the signed value linearly.
//! Frequencies outside the table are an error ([`Outside::Error`], default) or give zero
//! response ([`Outside::Zero`]).
//!
//! First order (eq 2.16, first term): `tau_j(t) = scale sum_k |F_j(w_k, chi_k)| A_k
//! cos(phi_k(t) + arg F_j(w_k, chi_k))`, with `phi_k(t) = w_k t - k_k (x cos b_k + y sin b_k) + eps_k`
//! the wave phase at the vessel reference point; for a vessel moving at constant velocity this
//! is `w_e,k t + const` with the encounter frequency of eq (2.19) (`/g`, not eq 2.16's `/(2g)`).
//! `scale = rho g` for tables normalised as in the thesis, 1 for dimensional tables or motion RAOs.
//!
//! Drift (§8 #2, documented choice): eq (2.16)'s second term `A_k^2 cos(w_e t + eps)` is not
//! used literally; the mean drift is `F_j = scale sum_k D_j(w_k, chi_k) A_k^2` with signed
//! drift coefficients `D` (the printed `|F2|` would lose the sign of the drift). Optionally
//! the slowly-varying drift by Newman's approximation `T_jk ~ sqrt(T_jj T_kk)` (same sign), which
//! gives the O(N) form `F(t) = scale (|sum_{D_k >= 0} c_k e^{i phi_k}|^2 - |sum_{D_k < 0} c_k e^{i phi_k}|^2)`,
//! `c_k = A_k sqrt(|D_k|)` (pairs of opposite sign are dropped); its time mean is the mean drift.

use std::f64::consts::TAU;

use super::synthesis::{REANCHOR_STEPS, WaveField};
use crate::error::{MarineError, Result, check};
use crate::math::ssa;

/// What to do with wave components outside the table's frequency range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Outside {
    /// Configuration error naming the frequency (default).
    #[default]
    Error,
    /// Zero response outside the table.
    Zero,
}

impl Outside {
    /// By name: "error" or "zero"; None is the default (error).
    pub fn parse(name: Option<&str>) -> Result<Self> {
        name.map_or(Ok(Self::default()), |n| {
            check::one_of("outside", n, &[("error", Self::Error), ("zero", Self::Zero)])
        })
    }
}

/// How the complex RAO value is interpolated between table nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RaoInterpolation {
    /// Amplitude linearly, phase linearly along the shortest arc (default).
    #[default]
    AmplitudePhase,
    /// Real and imaginary parts linearly.
    RealImaginary,
}

impl RaoInterpolation {
    /// Parse `"amplitude_phase"` / `"real_imaginary"` (error names `field`).
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "amplitude_phase" => Ok(Self::AmplitudePhase),
            "real_imaginary" => Ok(Self::RealImaginary),
            other => Err(MarineError::config(field, other, "'amplitude_phase' or 'real_imaginary'")),
        }
    }

    /// The name accepted by [`RaoInterpolation::parse`].
    pub fn name(self) -> &'static str {
        match self {
            Self::AmplitudePhase => "amplitude_phase",
            Self::RealImaginary => "real_imaginary",
        }
    }
}

/// An RAO (or drift-coefficient) table: amplitude and phase per frequency x heading x DOF.
#[derive(Debug, Clone, PartialEq)]
pub struct RaoTable {
    omega: Vec<f64>,
    heading: Vec<f64>,
    n_dof: usize,
    amp: Vec<f64>,
    phase: Vec<f64>,
    signed: bool,
    interpolation: RaoInterpolation,
    /// `amp cos(phase)`, `amp sin(phase)` (for [`RaoInterpolation::RealImaginary`]).
    re: Vec<f64>,
    im: Vec<f64>,
}

impl RaoTable {
    /// A complex RAO table: `amplitude >= 0`, `phase` rad, both of length
    /// `n_omega * n_heading * n_dof` (row-major `[omega][heading][dof]`).
    pub fn new(omega: &[f64], heading: &[f64], n_dof: usize, amplitude: &[f64], phase: &[f64]) -> Result<Self> {
        Self::build(omega, heading, n_dof, amplitude, Some(phase), false)
    }

    /// A real, signed drift-coefficient table (mean force per unit amplitude squared,
    /// normalised like the first-order table), same layout as [`RaoTable::new`].
    pub fn drift(omega: &[f64], heading: &[f64], n_dof: usize, coefficient: &[f64]) -> Result<Self> {
        Self::build(omega, heading, n_dof, coefficient, None, true)
    }

    fn build(
        omega: &[f64],
        heading: &[f64],
        n_dof: usize,
        amp: &[f64],
        phase: Option<&[f64]>,
        signed: bool,
    ) -> Result<Self> {
        if omega.is_empty() {
            return Err(MarineError::config("rao.omega", "length 0", "at least one frequency"));
        }
        if heading.is_empty() {
            return Err(MarineError::config("rao.heading", "length 0", "at least one heading"));
        }
        if n_dof == 0 {
            return Err(MarineError::config("rao.n_dof", 0, "at least one DOF"));
        }
        check::increasing("rao.omega", omega)?;
        for (i, &w) in omega.iter().enumerate() {
            check::positive(&format!("rao.omega[{i}]"), w)?;
        }
        check::increasing("rao.heading", heading)?;
        for (i, &h) in heading.iter().enumerate() {
            if !(0.0..TAU).contains(&h) {
                return Err(MarineError::config(format!("rao.heading[{i}]"), h, "a heading in [0, 2 pi) rad"));
            }
        }
        let n = omega.len() * heading.len() * n_dof;
        let shape = format!("({}, {}, {n_dof}) = {n} values", omega.len(), heading.len());
        if amp.len() != n {
            return Err(MarineError::config("rao.amplitude", format!("{} values", amp.len()), shape));
        }
        check::all_finite("rao.amplitude", amp)?;
        if !signed && let Some(i) = amp.iter().position(|&a| a < 0.0) {
            return Err(MarineError::config(format!("rao.amplitude[{i}]"), amp[i], "an amplitude >= 0"));
        }
        let phase = match phase {
            Some(p) => {
                if p.len() != n {
                    return Err(MarineError::config("rao.phase", format!("{} values", p.len()), shape));
                }
                check::all_finite("rao.phase", p)?;
                p.to_vec()
            }
            None => vec![0.0; n],
        };
        let re = amp.iter().zip(&phase).map(|(a, p)| a * p.cos()).collect();
        let im = amp.iter().zip(&phase).map(|(a, p)| a * p.sin()).collect();
        Ok(Self {
            omega: omega.to_vec(),
            heading: heading.to_vec(),
            n_dof,
            amp: amp.to_vec(),
            phase,
            signed,
            interpolation: RaoInterpolation::AmplitudePhase,
            re,
            im,
        })
    }

    /// The same table interpolated by `interpolation` (drift tables are real: unaffected).
    pub fn with_interpolation(mut self, interpolation: RaoInterpolation) -> Self {
        self.interpolation = interpolation;
        self
    }

    /// The interpolation convention of the table.
    pub fn interpolation(&self) -> RaoInterpolation {
        self.interpolation
    }

    /// Number of outputs per frequency/heading.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }

    #[inline]
    fn idx(&self, i: usize, j: usize, d: usize) -> usize {
        (i * self.heading.len() + j) * self.n_dof + d
    }

    /// Interpolated `(amplitude, phase)` per DOF at frequency `w` (rad/s) and heading `chi` (rad,
    /// any value: wrapped to `[0, 2 pi)`); `None` outside the frequency range.
    pub fn interpolate(&self, w: f64, chi: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let nw = self.omega.len();
        if !(w.is_finite() && chi.is_finite()) || w < self.omega[0] || w > self.omega[nw - 1] {
            return None;
        }
        // frequency bracket
        let (i0, i1, tw) = if nw == 1 {
            (0, 0, 0.0)
        } else {
            let i = self.omega.partition_point(|&x| x <= w).clamp(1, nw - 1) - 1;
            (i, i + 1, (w - self.omega[i]) / (self.omega[i + 1] - self.omega[i]))
        };
        // heading bracket with wrap-around
        let nh = self.heading.len();
        let h = chi.rem_euclid(TAU);
        let h = if h >= TAU { 0.0 } else { h };
        let (j0, j1, th) = if nh == 1 {
            (0, 0, 0.0)
        } else if h < self.heading[0] || h >= self.heading[nh - 1] {
            let span = self.heading[0] + TAU - self.heading[nh - 1];
            let d = (h - self.heading[nh - 1]).rem_euclid(TAU);
            (nh - 1, 0, d / span)
        } else {
            let j = self.heading.partition_point(|&x| x <= h) - 1;
            (j, j + 1, (h - self.heading[j]) / (self.heading[j + 1] - self.heading[j]))
        };
        let mut amp = Vec::with_capacity(self.n_dof);
        let mut ph = Vec::with_capacity(self.n_dof);
        // at a node (th = 0 and tw = 0 or 1) both conventions take the amplitude/phase branch below,
        // so they return identical values there
        let at_node = th == 0.0 && (tw == 0.0 || tw == 1.0);
        if self.interpolation == RaoInterpolation::RealImaginary && !self.signed && !at_node {
            for d in 0..self.n_dof {
                let lerp = |v: &[f64], i: usize| {
                    let a0 = v[self.idx(i, j0, d)];
                    a0 + th * (v[self.idx(i, j1, d)] - a0)
                };
                let (r0, r1) = (lerp(&self.re, i0), lerp(&self.re, i1));
                let (m0, m1) = (lerp(&self.im, i0), lerp(&self.im, i1));
                let (re, im) = (r0 + tw * (r1 - r0), m0 + tw * (m1 - m0));
                amp.push(re.hypot(im));
                ph.push(ssa(im.atan2(re)));
            }
            return Some((amp, ph));
        }
        for d in 0..self.n_dof {
            let lerp_a = |i: usize| {
                let a0 = self.amp[self.idx(i, j0, d)];
                a0 + th * (self.amp[self.idx(i, j1, d)] - a0)
            };
            let lerp_p = |i: usize| {
                let p0 = self.phase[self.idx(i, j0, d)];
                p0 + th * ssa(self.phase[self.idx(i, j1, d)] - p0)
            };
            let (a0, a1) = (lerp_a(i0), lerp_a(i1));
            let (p0, p1) = (lerp_p(i0), lerp_p(i1));
            amp.push(a0 + tw * (a1 - a0));
            ph.push(ssa(p0 + tw * ssa(p1 - p0)));
        }
        Some((amp, ph))
    }

    /// Per-component interpolated values for `field` at vessel heading `psi`.
    fn per_component(&self, field: &WaveField, psi: f64, outside: Outside) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = field.len();
        let mut amp = Vec::with_capacity(n * self.n_dof);
        let mut ph = Vec::with_capacity(n * self.n_dof);
        for k in 0..n {
            let w = field.omega()[k];
            match self.interpolate(w, field.direction()[k] - psi) {
                Some((a, p)) => {
                    amp.extend(a);
                    ph.extend(p);
                }
                None => match outside {
                    Outside::Zero => {
                        amp.extend(std::iter::repeat_n(0.0, self.n_dof));
                        ph.extend(std::iter::repeat_n(0.0, self.n_dof));
                    }
                    Outside::Error => {
                        return Err(MarineError::config(
                            format!("wave component omega[{k}]"),
                            w,
                            format!(
                                "a frequency inside the RAO table [{}, {}] rad/s (narrow the wave band or use outside = zero)",
                                self.omega[0],
                                self.omega[self.omega.len() - 1]
                            ),
                        ));
                    }
                },
            }
        }
        Ok((amp, ph))
    }
}

/// [`synthesis::check_track`](super::synthesis::check_track), then `psi` and `scale` finite.
fn check_track(start: (f64, f64), velocity: (f64, f64), t0: f64, dt: f64, psi: f64, scale: f64) -> Result<()> {
    super::synthesis::check_track(start, velocity, t0, dt)?;
    check::finite("psi", psi)?;
    check::finite("scale", scale)?;
    Ok(())
}

/// Phase at `t0` and phase rate of every component at a point moving with `velocity`.
fn phases(field: &WaveField, (x0, y0): (f64, f64), (vx, vy): (f64, f64), t0: f64) -> (Vec<f64>, Vec<f64>) {
    let mut p0 = Vec::with_capacity(field.len());
    let mut rate = Vec::with_capacity(field.len());
    for k in 0..field.len() {
        let (sb, cb) = field.direction()[k].sin_cos();
        let (w, kk) = (field.omega()[k], field.wave_number()[k]);
        p0.push(w * t0 - kk * (x0 * cb + y0 * sb) + field.phase()[k]);
        rate.push(w - kk * (vx * cb + vy * sb));
    }
    (p0, rate)
}

/// First-order wave loads or motions (eq 2.16 first term) at `n` samples `t0 + m dt` for a
/// vessel at heading `psi` (rad, frozen) whose reference point moves at constant `velocity`
/// (m/s, NED) from `start` (m). Row-major `(n, n_dof)`. Rotating phasors re-anchored every
/// [`REANCHOR_STEPS`] steps (`recurrence = false`: exact `sin_cos` each step).
pub fn first_order_series(
    rao: &RaoTable,
    field: &WaveField,
    psi: f64,
    scale: f64,
    start: (f64, f64),
    velocity: (f64, f64),
    t0: f64,
    dt: f64,
    n: usize,
    outside: Outside,
    recurrence: bool,
) -> Result<Vec<f64>> {
    phasor_series(rao, field, psi, scale, start, velocity, t0, dt, n, outside, recurrence, 0)
}

/// Wave-frequency velocities (`order = 1`) or accelerations (`order = 2`) from motion RAOs:
/// the time derivatives of [`first_order_series`] (`order = 0` gives the positions). Each
/// component `Re(c e^{j phi_k(t)})` is differentiated exactly, `d/dt -> j w_e,k` with the
/// encounter (phase-rate) frequency `w_e,k` of the moving point, so the velocity is
/// `Re(j w_e c e^{j phi})` and the acceleration `Re(-w_e^2 c e^{j phi})`. Exact `sin_cos` at
/// every sample (no recurrence). Row-major `(n, n_dof)`.
pub fn first_order_derivative_series(
    rao: &RaoTable,
    field: &WaveField,
    psi: f64,
    scale: f64,
    start: (f64, f64),
    velocity: (f64, f64),
    t0: f64,
    dt: f64,
    n: usize,
    outside: Outside,
    order: u32,
) -> Result<Vec<f64>> {
    if order > 2 {
        return Err(MarineError::config("order", order, "0 (position), 1 (velocity) or 2 (acceleration)"));
    }
    phasor_series(rao, field, psi, scale, start, velocity, t0, dt, n, outside, false, order)
}

/// The sum `Re(sum_k c_k (j w_e,k)^order e^{j phi_k(t)})` of [`first_order_series`] (`order = 0`)
/// and [`first_order_derivative_series`] (`order` 1 or 2, `recurrence = false`).
fn phasor_series(
    rao: &RaoTable,
    field: &WaveField,
    psi: f64,
    scale: f64,
    start: (f64, f64),
    velocity: (f64, f64),
    t0: f64,
    dt: f64,
    n: usize,
    outside: Outside,
    recurrence: bool,
    order: u32,
) -> Result<Vec<f64>> {
    check_track(start, velocity, t0, dt, psi, scale)?;
    let nd = rao.n_dof;
    let (amp, ph) = rao.per_component(field, psi, outside)?;
    let (p0, rate) = phases(field, start, velocity, t0);
    let nc = field.len();
    // complex coefficient c = scale |F| A e^{j arg F} (j w_e)^order; response = Re(c z), z = e^{j phi}
    let mut c_re = vec![0.0; nc * nd];
    let mut c_im = vec![0.0; nc * nd];
    for k in 0..nc {
        let a = scale * field.amplitude()[k];
        for d in 0..nd {
            let i = k * nd + d;
            let (s, c) = ph[i].sin_cos();
            let (re, im) = (a * amp[i] * c, a * amp[i] * s);
            // (m_re + j m_im) (re + j im) with m = (j w_e)^order
            (c_re[i], c_im[i]) = match order {
                0 => (re, im),
                1 => (0.0 * re - rate[k] * im, 0.0 * im + rate[k] * re),
                _ => {
                    let m_re = -rate[k] * rate[k];
                    (m_re * re - 0.0 * im, m_re * im + 0.0 * re)
                }
            };
        }
    }
    let rot: Vec<(f64, f64)> = if recurrence { rate.iter().map(|r| (r * dt).sin_cos()).collect() } else { Vec::new() };
    let mut zr = vec![0.0; nc];
    let mut zi = vec![0.0; nc];
    let mut out = crate::caps::zeros("n", crate::caps::elements("n", n, nd)?)?;
    let mut check = crate::parallel::InterruptCheck::per_work(nc * nd);
    for m in 0..n {
        check.tick("first-order wave load series")?;
        if !recurrence || m % REANCHOR_STEPS == 0 {
            let tm = m as f64 * dt;
            for k in 0..nc {
                let (s, c) = (p0[k] + rate[k] * tm).sin_cos();
                zr[k] = c;
                zi[k] = s;
            }
        } else {
            for k in 0..nc {
                let (s, c) = rot[k];
                let re = zr[k] * c - zi[k] * s;
                zi[k] = zr[k] * s + zi[k] * c;
                zr[k] = re;
            }
        }
        let row = &mut out[m * nd..(m + 1) * nd];
        for k in 0..nc {
            for d in 0..nd {
                row[d] += c_re[k * nd + d] * zr[k] - c_im[k * nd + d] * zi[k];
            }
        }
    }
    Ok(out)
}

/// Mean wave drift `F_j = scale sum_k D_j(w_k, chi_k) A_k^2` per DOF (§8 #2 choice).
pub fn mean_drift(table: &RaoTable, field: &WaveField, psi: f64, scale: f64, outside: Outside) -> Result<Vec<f64>> {
    check::finite("psi", psi)?;
    check::finite("scale", scale)?;
    let nd = table.n_dof;
    let (d, _) = table.per_component(field, psi, outside)?;
    let mut out = vec![0.0; nd];
    for k in 0..field.len() {
        let a2 = field.amplitude()[k] * field.amplitude()[k];
        for j in 0..nd {
            out[j] += scale * d[k * nd + j] * a2;
        }
    }
    Ok(out)
}

/// Slowly-varying drift by Newman's approximation (see the module docs), row-major `(n, n_dof)`.
pub fn slowly_varying_drift_series(
    table: &RaoTable,
    field: &WaveField,
    psi: f64,
    scale: f64,
    start: (f64, f64),
    velocity: (f64, f64),
    t0: f64,
    dt: f64,
    n: usize,
    outside: Outside,
) -> Result<Vec<f64>> {
    check_track(start, velocity, t0, dt, psi, scale)?;
    let nd = table.n_dof;
    let (d, _) = table.per_component(field, psi, outside)?;
    let (p0, rate) = phases(field, start, velocity, t0);
    let nc = field.len();
    let mut out = crate::caps::zeros("n", crate::caps::elements("n", n, nd)?)?;
    let mut acc = vec![[0.0_f64; 4]; nd]; // (re+, im+, re-, im-)
    let mut check = crate::parallel::InterruptCheck::per_work(nc * nd);
    for m in 0..n {
        check.tick("slowly-varying drift series")?;
        let tm = m as f64 * dt;
        acc.fill([0.0; 4]);
        for k in 0..nc {
            let (s, c) = (p0[k] + rate[k] * tm).sin_cos();
            for j in 0..nd {
                let dk = d[k * nd + j];
                let ck = field.amplitude()[k] * dk.abs().sqrt();
                let o = if dk >= 0.0 { 0 } else { 2 };
                acc[j][o] += ck * c;
                acc[j][o + 1] += ck * s;
            }
        }
        for j in 0..nd {
            let a = acc[j];
            out[m * nd + j] = scale * ((a[0] * a[0] + a[1] * a[1]) - (a[2] * a[2] + a[3] * a[3]));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn table() -> RaoTable {
        // 2 frequencies x 4 headings x 1 dof; amplitude = heading index + 1 + 10 i, phase 0.1 j
        let omega = [0.5, 1.5];
        let heading: Vec<f64> = [0.0_f64, 90.0, 180.0, 270.0].iter().map(|h| h.to_radians()).collect();
        let mut amp = vec![];
        let mut ph = vec![];
        for i in 0..2_u8 {
            for j in 0..4_u8 {
                amp.push(1.0 + f64::from(j) + 10.0 * f64::from(i));
                ph.push(if j == 3 { 3.0 } else { -3.0 + 0.1 * f64::from(j) });
            }
        }
        RaoTable::new(&omega, &heading, 1, &amp, &ph).unwrap()
    }

    #[test]
    fn wrap_around_and_shortest_arc() {
        let t = table();
        // 315 deg: halfway between 270 deg (amp 4) and 360 = 0 deg (amp 1) at w = 0.5
        let (a, p) = t.interpolate(0.5, 315f64.to_radians()).unwrap();
        assert!((a[0] - 2.5).abs() < 1e-12);
        // phases 3.0 and -3.0 are 2 pi - 6 = 0.283 apart across pi: midpoint pi (not 0)
        assert!((ssa(p[0] - PI)).abs() < 1e-12, "{}", p[0]);
        // -45 deg is the same heading
        let (a2, _) = t.interpolate(0.5, -45f64.to_radians()).unwrap();
        assert!((a2[0] - 2.5).abs() < 1e-12);
        // frequency midpoint at 45 deg: (1.5 + 11.5)/2
        let (a3, _) = t.interpolate(1.0, 45f64.to_radians()).unwrap();
        assert!((a3[0] - 6.5).abs() < 1e-12);
        assert!(t.interpolate(2.0, 0.0).is_none());
    }

    fn table_1d(omega: &[f64], amp: &[f64], ph: &[f64], mode: RaoInterpolation) -> RaoTable {
        RaoTable::new(omega, &[0.0], 1, amp, ph).unwrap().with_interpolation(mode)
    }

    #[test]
    fn both_interpolations_agree_at_the_nodes() {
        let t = table();
        let c = t.clone().with_interpolation(RaoInterpolation::RealImaginary);
        for &w in &[0.5, 1.5] {
            for h in [0.0_f64, 90.0, 180.0, 270.0] {
                let (a0, p0) = t.interpolate(w, h.to_radians()).unwrap();
                let (a1, p1) = c.interpolate(w, h.to_radians()).unwrap();
                assert_eq!((a0, p0), (a1, p1), "node w {w} heading {h}");
            }
        }
    }

    #[test]
    fn real_imaginary_is_exact_for_a_linear_complex_rao() {
        // H(w) = (0.3 + 1.1 w) + i (-2 + 1.7 w): nodes at 0.4, 1.0, 2.2 (phases cross +-pi/2 and 0)
        let h = |w: f64| (0.3 + 1.1 * w, -2.0 + 1.7 * w);
        let omega = [0.4, 1.0, 2.2];
        let amp: Vec<f64> = omega.iter().map(|&w| f64::hypot(h(w).0, h(w).1)).collect();
        let ph: Vec<f64> = omega.iter().map(|&w| h(w).1.atan2(h(w).0)).collect();
        let ri = table_1d(&omega, &amp, &ph, RaoInterpolation::RealImaginary);
        let ap = table_1d(&omega, &amp, &ph, RaoInterpolation::AmplitudePhase);
        let mut ap_err = 0.0_f64;
        for k in 0..=100 {
            let w = 0.4 + 1.8 * f64::from(k) / 100.0;
            let (re, im) = h(w);
            let (a, p) = ri.interpolate(w, 0.0).unwrap();
            assert!((a[0] - re.hypot(im)).abs() < 1e-14, "w {w}");
            assert!(ssa(p[0] - im.atan2(re)).abs() < 1e-13, "w {w}");
            let (a2, _) = ap.interpolate(w, 0.0).unwrap();
            ap_err = ap_err.max((a2[0] - re.hypot(im)).abs());
        }
        // amplitude/phase interpolation is not exact here (the amplitude is not linear in w)
        assert!(ap_err > 1e-3, "{ap_err}");
    }

    #[test]
    fn amplitude_phase_is_exact_for_linear_amplitude_and_phase() {
        // |H| = 0.5 + 2 w, arg H = 2.5 + 1.5 w (crosses +pi: stored wrapped)
        let omega = [0.2, 0.6, 1.4];
        let amp: Vec<f64> = omega.iter().map(|w| 0.5 + 2.0 * w).collect();
        let ph: Vec<f64> = omega.iter().map(|w| ssa(2.5 + 1.5 * w)).collect();
        let ap = table_1d(&omega, &amp, &ph, RaoInterpolation::AmplitudePhase);
        for k in 0..=60 {
            let w = 0.2 + 1.2 * f64::from(k) / 60.0;
            let (a, p) = ap.interpolate(w, 0.0).unwrap();
            assert!((a[0] - (0.5 + 2.0 * w)).abs() < 1e-14, "w {w}");
            assert!(ssa(p[0] - (2.5 + 1.5 * w)).abs() < 1e-14, "w {w}: {}", p[0]);
        }
    }

    #[test]
    fn real_imaginary_phase_wrapping() {
        // phases 3.0 and -3.0 straddle +-pi: the mean of e^{3i} and e^{-3i} is cos(3) < 0, phase pi
        let ri = table_1d(&[0.5, 1.5], &[1.0, 1.0], &[3.0, -3.0], RaoInterpolation::RealImaginary);
        let (a, p) = ri.interpolate(1.0, 0.0).unwrap();
        assert!((a[0] - 3f64.cos().abs()).abs() < 1e-15);
        assert!(ssa(p[0] - PI).abs() < 1e-15, "{}", p[0]);
        // heading wrap-around in re/im: 315 deg between 270 deg and 360 = 0 deg
        let t = table().with_interpolation(RaoInterpolation::RealImaginary);
        let (a, _) = t.interpolate(0.5, 315f64.to_radians()).unwrap();
        let (a2, _) = t.interpolate(0.5, -45f64.to_radians()).unwrap();
        assert_eq!(a, a2);
        // drift tables are real and signed: unaffected by the convention
        let d = RaoTable::drift(&[0.5, 1.5], &[0.0], 1, &[-1.0, 3.0]).unwrap();
        let dri = d.clone().with_interpolation(RaoInterpolation::RealImaginary);
        assert_eq!(d.interpolate(1.0, 0.0), dri.interpolate(1.0, 0.0));
        assert!(RaoInterpolation::parse("rao.interpolation", "cubic").is_err());
    }

    #[test]
    fn shapes_are_checked() {
        let e = RaoTable::new(&[0.5, 1.0], &[0.0], 2, &[1.0; 3], &[0.0; 4]).unwrap_err();
        assert!(e.to_string().starts_with("rao.amplitude"), "{e}");
        assert!(RaoTable::new(&[0.5, 1.0], &[0.0, 7.0], 1, &[1.0; 4], &[0.0; 4]).is_err());
        assert!(RaoTable::drift(&[0.5, 1.0], &[0.0], 1, &[-1.0, 2.0]).is_ok());
    }

    #[test]
    fn a_sample_count_beyond_the_array_cap_is_a_config_error_naming_n() {
        // 2^63 samples overflowed `n * n_dof` (a panic); 1e12 aborted on the allocation
        let f = WaveField::from_components(&[1.0], &[2.0], &[PI], &[0.3]).unwrap();
        let (t, z) = (table(), (0.0, 0.0));
        for n in [1_usize << 63, 1_000_000_000_000] {
            let e = first_order_series(&t, &f, 0.0, 1.0, z, z, 0.0, 0.1, n, Outside::Error, true).unwrap_err();
            assert!(e.to_string().starts_with("n: expected at most"), "{e}");
            let e = first_order_derivative_series(&t, &f, 0.0, 1.0, z, z, 0.0, 0.1, n, Outside::Error, 1).unwrap_err();
            assert!(e.to_string().starts_with("n: expected at most"), "{e}");
            let d = RaoTable::drift(&[0.5, 1.5], &[0.0], 1, &[-1.0, 3.0]).unwrap();
            let e = slowly_varying_drift_series(&d, &f, 0.0, 1.0, z, z, 0.0, 0.1, n, Outside::Error).unwrap_err();
            assert!(e.to_string().starts_with("n: expected at most"), "{e}");
        }
        assert_eq!(first_order_series(&t, &f, 0.0, 1.0, z, z, 0.0, 0.1, 3, Outside::Error, true).unwrap().len(), 3);
    }

    #[test]
    fn single_component_response_is_a_shifted_cosine() {
        let f = WaveField::from_components(&[1.0], &[2.0], &[PI], &[0.3]).unwrap();
        let t = table();
        let psi = 0.0; // chi = pi: amp 3 + 10*0.5 = 8, phase -2.8
        let y =
            first_order_series(&t, &f, psi, 1.0, (0.0, 0.0), (0.0, 0.0), 0.0, 0.1, 300, Outside::Error, true).unwrap();
        for (m, v) in y.iter().enumerate() {
            let tt = m as f64 * 0.1;
            let want = 2.0 * 8.0 * (tt + 0.3 - 2.8).cos();
            assert!((v - want).abs() < 1e-12, "{m}: {v} vs {want}");
        }
        let md =
            mean_drift(&RaoTable::drift(&[0.5, 1.5], &[0.0], 1, &[-1.0, 3.0]).unwrap(), &f, psi, 2.0, Outside::Error)
                .unwrap();
        assert!((md[0] - 2.0 * 1.0 * 4.0).abs() < 1e-12); // D(1.0) = 1
    }

    #[test]
    fn newman_equals_double_sum() {
        let f = WaveField::from_components(&[0.6, 0.8, 1.0], &[1.0, 0.5, 0.25], &[0.0; 3], &[0.1, 0.7, -2.0]).unwrap();
        let d = RaoTable::drift(&[0.5, 1.5], &[0.0], 1, &[1.0, 2.0]).unwrap();
        let y = slowly_varying_drift_series(&d, &f, 0.0, 1.0, (0.0, 0.0), (0.0, 0.0), 0.0, 0.5, 50, Outside::Error)
            .unwrap();
        let dk: Vec<f64> = f.omega().iter().map(|w| 1.0 + (w - 0.5)).collect();
        for (m, v) in y.iter().enumerate() {
            let t = m as f64 * 0.5;
            let mut s = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    let (ai, aj) = (f.amplitude()[i], f.amplitude()[j]);
                    s += ai
                        * aj
                        * (dk[i] * dk[j]).sqrt()
                        * ((f.omega()[i] - f.omega()[j]) * t + f.phase()[i] - f.phase()[j]).cos();
                }
            }
            assert!((v - s).abs() < 1e-12);
        }
    }
}
