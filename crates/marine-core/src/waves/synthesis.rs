//! Seeded sum-of-sinusoids wave synthesis (thesis eqs 2.3-2.5, 2.10-2.15).
//!
//! `zeta(x, y, t) = sum_i a_i cos(w_i t - k_i (x cos b_i + y sin b_i) + eps_i)`, `k_i = w_i^2/g`,
//! `a_i = sqrt(2 S(w_i) dw_i D_j)`, `eps_i ~ U[-pi, pi)` from `ChaCha8Rng(seed)` (stream 1; the
//! random frequencies of [`Discretisation::RandomInBand`] use stream 0). Slope (eq 2.5):
//! `d zeta/dx = sum a_i k_i cos b_i sin(phase_i)`, `d zeta/dy = sum a_i k_i sin b_i sin(phase_i)`.
//!
//! Frequency discretisation on `[omega_min, omega_max]` with `N` components:
//! * `Uniform`: `w_i = omega_min + i dw`, `dw = (omega_max - omega_min)/(N - 1)` (end points
//!   included), `dw_i = (w_{i+1} - w_{i-1})/2 = dw` (eq 2.12; the thesis' Sec 2.3.1 reference
//!   value 0.386675 for Hs 2.5, T1 8, N = 50 on [0.2, 2] uses this grid). The realisation
//!   repeats (up to one common phase rotation) after `2 pi/dw` (§8 #3).
//! * `RandomInBand` (default): `N` equal bands of width `d = (omega_max - omega_min)/N`, one
//!   frequency uniformly random inside each band, `a_i = sqrt(2 S(w_i) d)`; no repetition period.
//! * `EqualEnergy`: band edges chosen so that each band holds `1/N` of the in-band variance,
//!   `w_i` = band midpoint, `a_i = sqrt(2 int_band S)` (exact band energy).
//!
//! Directional spreading (short-crested sea): `D(theta) ~ cos^(2s)((theta - beta0)/2)` on
//! `n_directions` equally spaced directions centred on `beta0` over a full circle, weights
//! normalised to sum 1 on the discrete grid (so the variance is kept exactly).
//!
//! Time series at a fixed dt use rotating phasors: `z_i <- z_i r_i`, `r_i = exp(j w_e,i dt)`,
//! re-anchored with exact `sin_cos` of the phase every [`REANCHOR_STEPS`] steps, so the
//! difference to direct evaluation stays at the 1e-14 level (tested < 1e-12).

use std::f64::consts::{PI, TAU};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::quad;
use super::spectrum::Spectrum;
use crate::G;
use crate::error::{MarineError, Result, check};

/// Steps between exact re-anchoring of the rotating phasors.
pub const REANCHOR_STEPS: usize = 128;
const LANES: usize = 4;

/// Frequency discretisation of the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Discretisation {
    /// Uniform grid including both end points (eq 2.12).
    Uniform,
    /// One random frequency in each of `N` equal bands (default; no repetition).
    RandomInBand,
    /// Bands of equal energy, frequency at the band midpoint.
    EqualEnergy,
}

impl Discretisation {
    /// By name: "uniform", "random_in_band" or "equal_energy".
    pub fn parse(name: &str) -> Result<Self> {
        let choices =
            [("uniform", Self::Uniform), ("random_in_band", Self::RandomInBand), ("equal_energy", Self::EqualEnergy)];
        check::one_of("wave.discretisation", name, &choices)
    }
}

/// Directional spreading `cos^(2s)((theta - beta0)/2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spreading {
    /// Spreading exponent `s > 0`.
    pub s: f64,
    /// Number of discrete directions (1 = long-crested).
    pub n_directions: usize,
}

impl Spreading {
    /// The spreading of exponent `s` over `n_directions` (None: 1), or None for a long-crested
    /// sea (`s` None and one direction); `s` None with several directions is an error.
    pub fn optional(s: Option<f64>, n_directions: Option<usize>) -> Result<Option<Self>> {
        let n_directions = n_directions.unwrap_or(1);
        match s {
            Some(s) => Ok(Some(Self { s, n_directions })),
            None if n_directions == 1 => Ok(None),
            None => Err(MarineError::config("wave.spreading.s", "None", "a spreading exponent when n_directions > 1")),
        }
    }
}

/// Options of [`WaveField::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthesisOptions {
    /// Number of frequencies `N`.
    pub n_components: usize,
    /// Lower frequency bound, rad/s.
    pub omega_min: f64,
    /// Upper frequency bound, rad/s.
    pub omega_max: f64,
    /// Frequency discretisation.
    pub discretisation: Discretisation,
    /// Mean propagation direction `beta0` (towards), rad, NED.
    pub beta: f64,
    /// Directional spreading (None = long-crested).
    pub spreading: Option<Spreading>,
    /// Seed of every random draw.
    pub seed: u64,
}

impl Default for SynthesisOptions {
    /// 200 random-in-band components on [0.1, 3.0] rad/s, long-crested towards north, seed 0.
    fn default() -> Self {
        Self {
            n_components: 200,
            omega_min: 0.1,
            omega_max: 3.0,
            discretisation: Discretisation::RandomInBand,
            beta: 0.0,
            spreading: None,
            seed: 0,
        }
    }
}

/// Output of [`WaveField::time_series`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WaveSeries {
    /// Elevation zeta, m (positive up).
    pub elevation: Vec<f64>,
    /// Slope d zeta/dx (north), rad (empty unless requested).
    pub slope_x: Vec<f64>,
    /// Slope d zeta/dy (east), rad (empty unless requested).
    pub slope_y: Vec<f64>,
}

/// A realisation of a (long- or short-crested) irregular sea.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveField {
    omega: Vec<f64>,
    amplitude: Vec<f64>,
    k: Vec<f64>,
    beta: Vec<f64>,
    phase: Vec<f64>,
    repetition_period: Option<f64>,
}

fn unit(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

impl WaveField {
    /// Synthesises the components of `spec` (eqs 2.10-2.15) with the given options.
    pub fn new(spec: &Spectrum, o: &SynthesisOptions) -> Result<Self> {
        let n = o.n_components;
        if n == 0 || n > 1_000_000 {
            return Err(MarineError::config("wave.n_components", n, "an integer in 1..=1000000"));
        }
        check::positive("wave.omega_min", o.omega_min)?;
        check::positive("wave.omega_max", o.omega_max)?;
        if o.omega_max > crate::caps::MAX_WAVE_FREQUENCY {
            return Err(MarineError::config(
                "wave.omega_max",
                o.omega_max,
                format!("a frequency <= {} rad/s (caps::MAX_WAVE_FREQUENCY)", crate::caps::MAX_WAVE_FREQUENCY),
            ));
        }
        if o.omega_max <= o.omega_min {
            return Err(MarineError::config(
                "wave.omega_max",
                o.omega_max,
                format!("a frequency > omega_min = {}", o.omega_min),
            ));
        }
        check::finite("wave.direction", o.beta)?;
        let (lo, hi) = (o.omega_min, o.omega_max);
        // frequencies and band variances (S dw or exact band energy)
        let (w, var, rep): (Vec<f64>, Vec<f64>, Option<f64>) = match o.discretisation {
            Discretisation::Uniform => {
                if n < 2 {
                    return Err(MarineError::config("wave.n_components", n, "at least 2 for a uniform grid"));
                }
                let dw = (hi - lo) / (n - 1) as f64;
                let w: Vec<f64> = (0..n).map(|i| if i == n - 1 { hi } else { lo + i as f64 * dw }).collect();
                let var = w.iter().map(|&wi| spec.density(wi) * dw).collect();
                (w, var, Some(TAU / dw))
            }
            Discretisation::RandomInBand => {
                let d = (hi - lo) / n as f64;
                let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
                rng.set_stream(0);
                let w: Vec<f64> = (0..n).map(|i| lo + (i as f64 + unit(&mut rng)) * d).collect();
                let var = w.iter().map(|&wi| spec.density(wi) * d).collect();
                (w, var, None)
            }
            Discretisation::EqualEnergy => {
                let edges = equal_energy_edges(spec, lo, hi, n)?;
                let mut w = Vec::with_capacity(n);
                let mut var = Vec::with_capacity(n);
                for e in edges.windows(2) {
                    w.push(0.5 * (e[0] + e[1]));
                    var.push(spec.moment_band(0, e[0], e[1])?);
                }
                (w, var, None)
            }
        };
        // directions
        let (dirs, weights): (Vec<f64>, Vec<f64>) = match o.spreading {
            None => (vec![o.beta], vec![1.0]),
            Some(sp) => {
                check::positive("wave.spreading.s", sp.s)?;
                if sp.n_directions == 0 || sp.n_directions > 10_000 {
                    return Err(MarineError::config(
                        "wave.spreading.n_directions",
                        sp.n_directions,
                        "an integer in 1..=10000",
                    ));
                }
                if n.saturating_mul(sp.n_directions) > crate::caps::MAX_COMPONENTS {
                    return Err(MarineError::config(
                        "wave.n_components x n_directions",
                        format!("{n} x {}", sp.n_directions),
                        format!("at most {} components in all (caps::MAX_COMPONENTS)", crate::caps::MAX_COMPONENTS),
                    ));
                }
                if sp.n_directions == 1 {
                    (vec![o.beta], vec![1.0])
                } else {
                    let m = sp.n_directions;
                    let rel: Vec<f64> = (0..m).map(|j| -PI + (j as f64 + 0.5) * TAU / m as f64).collect();
                    let raw: Vec<f64> = rel.iter().map(|&r| (0.5 * r).cos().powf(2.0 * sp.s)).collect();
                    let sum: f64 = raw.iter().sum();
                    if !(sum > 0.0 && sum.is_finite()) {
                        return Err(MarineError::numerical(
                            "wave.spreading",
                            format!("weights sum to {sum} for s = {}", sp.s),
                        ));
                    }
                    (rel.iter().map(|r| o.beta + r).collect(), raw.iter().map(|r| r / sum).collect())
                }
            }
        };
        let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
        rng.set_stream(1);
        let total = w.len() * dirs.len();
        let mut f = Self {
            omega: Vec::with_capacity(total),
            amplitude: Vec::with_capacity(total),
            k: Vec::with_capacity(total),
            beta: Vec::with_capacity(total),
            phase: Vec::with_capacity(total),
            repetition_period: rep,
        };
        for (&wi, &vi) in w.iter().zip(&var) {
            for (&b, &dj) in dirs.iter().zip(&weights) {
                f.omega.push(wi);
                f.amplitude.push((2.0 * vi * dj).sqrt());
                f.k.push(wi * wi / G);
                f.beta.push(b);
                f.phase.push(-PI + TAU * unit(&mut rng));
            }
        }
        Ok(f)
    }

    /// A field from explicit components (frequencies rad/s > 0, amplitudes m >= 0, propagation
    /// directions rad, phases rad); no repetition period is assumed.
    pub fn from_components(omega: &[f64], amplitude: &[f64], beta: &[f64], phase: &[f64]) -> Result<Self> {
        let n = omega.len();
        check::len("amplitude", amplitude.len(), n)?;
        check::len("beta", beta.len(), n)?;
        check::len("phase", phase.len(), n)?;
        for (i, &w) in omega.iter().enumerate() {
            check::positive(&format!("omega[{i}]"), w)?;
            if !(w * w / G).is_finite() {
                return Err(MarineError::config(
                    format!("omega[{i}]"),
                    w,
                    "a frequency whose wave number omega^2/g is finite",
                ));
            }
        }
        for (i, &a) in amplitude.iter().enumerate() {
            check::non_negative(&format!("amplitude[{i}]"), a)?;
        }
        check::all_finite("beta", beta)?;
        check::all_finite("phase", phase)?;
        Ok(Self {
            omega: omega.to_vec(),
            amplitude: amplitude.to_vec(),
            k: omega.iter().map(|w| w * w / G).collect(),
            beta: beta.to_vec(),
            phase: phase.to_vec(),
            repetition_period: None,
        })
    }

    /// Component frequencies, rad/s.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }
    /// Component amplitudes `zeta_i`, m.
    pub fn amplitude(&self) -> &[f64] {
        &self.amplitude
    }
    /// Wave numbers `k_i = w_i^2/g`, rad/m.
    pub fn wave_number(&self) -> &[f64] {
        &self.k
    }
    /// Propagation directions, rad.
    pub fn direction(&self) -> &[f64] {
        &self.beta
    }
    /// Random phases `eps_i`, rad.
    pub fn phase(&self) -> &[f64] {
        &self.phase
    }
    /// Number of components.
    pub fn len(&self) -> usize {
        self.omega.len()
    }
    /// `true` if there are no components.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }
    /// Variance of the synthesised elevation `sum zeta_i^2/2` (eq 2.14), m^2.
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }
    /// Autocorrelation of this realisation's elevation at a fixed point,
    /// `R(lag) = sum_i zeta_i^2/2 cos(omega_i lag)`, m^2, at each lag (s): the ensemble
    /// autocorrelation over the random phases (and the time average of one record for distinct
    /// frequencies), the discrete counterpart of [`Spectrum::autocorrelation`] (eq 2.6);
    /// `R(0)` is [`Self::variance`]. A uniform grid repeats it after [`Self::repetition_period`].
    pub fn autocorrelation(&self, lag: &[f64]) -> Result<Vec<f64>> {
        let mut check = crate::parallel::InterruptCheck::per_work(self.len());
        lag.iter()
            .enumerate()
            .map(|(i, &l)| {
                check.tick("wave-field autocorrelation")?;
                check::finite(&format!("lag[{i}]"), l)?;
                Ok(self.omega.iter().zip(&self.amplitude).map(|(w, a)| 0.5 * a * a * (w * l).cos()).sum())
            })
            .collect()
    }
    /// Repetition period `2 pi/dw` of a uniform grid, s (None otherwise).
    pub fn repetition_period(&self) -> Option<f64> {
        self.repetition_period
    }
    /// Error if `duration` (s) exceeds the repetition period (the record would repeat itself).
    pub fn check_duration(&self, duration: f64) -> Result<()> {
        check::non_negative("run.duration", duration)?;
        match self.repetition_period {
            Some(t) if duration > t => Err(MarineError::config(
                "run.duration",
                duration,
                format!(
                    "a record no longer than the repetition period 2 pi/dw = {t:.6} s of the uniform grid (use more components or random_in_band)"
                ),
            )),
            _ => Ok(()),
        }
    }

    #[inline]
    fn phase_at(&self, i: usize, x: f64, y: f64, t: f64) -> f64 {
        let (sb, cb) = self.beta[i].sin_cos();
        self.omega[i] * t - self.k[i] * (x * cb + y * sb) + self.phase[i]
    }

    /// Elevation `zeta(x, y, t)` (eq 2.15), m; `x` north, `y` east (m), `t` (s).
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        (0..self.len()).map(|i| self.amplitude[i] * self.phase_at(i, x, y, t).cos()).sum()
    }

    /// Slope `(d zeta/dx, d zeta/dy)` at `(x, y, t)` (eq 2.5), rad.
    pub fn slope(&self, x: f64, y: f64, t: f64) -> (f64, f64) {
        let mut sx = 0.0;
        let mut sy = 0.0;
        for i in 0..self.len() {
            let s = self.amplitude[i] * self.k[i] * self.phase_at(i, x, y, t).sin();
            let (sb, cb) = self.beta[i].sin_cos();
            sx += s * cb;
            sy += s * sb;
        }
        (sx, sy)
    }

    /// Elevation and slopes at arbitrary points `(x_j, y_j, t_j)` (a fixed point, a track...).
    pub fn sample(&self, x: &[f64], y: &[f64], t: &[f64], with_slope: bool) -> Result<WaveSeries> {
        check::len("y", y.len(), x.len())?;
        check::len("t", t.len(), x.len())?;
        check::all_finite("x", x)?;
        check::all_finite("y", y)?;
        check::all_finite("t", t)?;
        let mut out = WaveSeries { elevation: Vec::with_capacity(x.len()), ..WaveSeries::default() };
        let mut check = crate::parallel::InterruptCheck::per_work(self.len());
        for j in 0..x.len() {
            check.tick("wave sample")?;
            out.elevation.push(self.elevation(x[j], y[j], t[j]));
            if with_slope {
                let (sx, sy) = self.slope(x[j], y[j], t[j]);
                out.slope_x.push(sx);
                out.slope_y.push(sy);
            }
        }
        Ok(out)
    }

    /// Time series at `n` samples `t_m = t0 + m dt` seen from a point moving at constant
    /// velocity, `x = x0 + vx (t - t0)`, `y = y0 + vy (t - t0)` (m, m/s, NED). Each component
    /// is then seen at its encounter frequency `w_i - k_i (vx cos b_i + vy sin b_i)` (eq 2.19).
    /// `recurrence = true` uses rotating phasors (fast), `false` exact `sin_cos` each sample.
    pub fn time_series(
        &self,
        start: (f64, f64),
        velocity: (f64, f64),
        t0: f64,
        dt: f64,
        n: usize,
        with_slope: bool,
        recurrence: bool,
    ) -> Result<WaveSeries> {
        check_track(start, velocity, t0, dt)?;
        crate::caps::elements("n", n, if with_slope { 3 } else { 1 })?;
        let p = Phasors::new(self, start, velocity, t0, dt);
        p.run(n, with_slope, recurrence)
    }
}

/// The checks of a moving sample point: `start` (m) and `velocity` (m/s) finite (errors name
/// `x0`, `y0`, `vx`, `vy`), `t0` finite, `dt > 0`.
pub(crate) fn check_track(start: (f64, f64), velocity: (f64, f64), t0: f64, dt: f64) -> Result<()> {
    check::finite("x0", start.0)?;
    check::finite("y0", start.1)?;
    check::finite("vx", velocity.0)?;
    check::finite("vy", velocity.1)?;
    check::finite("t0", t0)?;
    check::positive("dt", dt)?;
    Ok(())
}

/// One block of `LANES` components: coefficients and rotation (struct of small arrays, so the
/// per-step loop compiles to packed SIMD on any x86-64 / aarch64 baseline).
#[derive(Clone, Copy, Default)]
struct Block {
    cr: [f64; LANES],
    ci: [f64; LANES],
    a: [f64; LANES],
    ax: [f64; LANES],
    ay: [f64; LANES],
    phase0: [f64; LANES],
    rate: [f64; LANES],
}

/// Rotating-phasor generator state.
struct Phasors {
    dt: f64,
    blocks: Vec<Block>,
}

impl Phasors {
    fn new(f: &WaveField, (x0, y0): (f64, f64), (vx, vy): (f64, f64), t0: f64, dt: f64) -> Self {
        let nb = f.len().div_ceil(LANES);
        let mut blocks = vec![Block { cr: [1.0; LANES], ..Block::default() }; nb];
        for i in 0..f.len() {
            let (b, l) = (i / LANES, i % LANES);
            let bl = &mut blocks[b];
            let (sb, cb) = f.beta[i].sin_cos();
            bl.phase0[l] = f.phase_at(i, x0, y0, t0);
            bl.rate[l] = f.omega[i] - f.k[i] * (vx * cb + vy * sb);
            bl.a[l] = f.amplitude[i];
            bl.ax[l] = f.amplitude[i] * f.k[i] * cb;
            bl.ay[l] = f.amplitude[i] * f.k[i] * sb;
            let (s, c) = (bl.rate[l] * dt).sin_cos();
            bl.cr[l] = c;
            bl.ci[l] = s;
        }
        Self { dt, blocks }
    }

    fn run(&self, steps: usize, with_slope: bool, recurrence: bool) -> Result<WaveSeries> {
        let nb = self.blocks.len();
        let mut check = crate::parallel::InterruptCheck::per_work(nb * LANES);
        let mut z = vec![([0.0; LANES], [0.0; LANES]); nb];
        let mut out = WaveSeries { elevation: Vec::with_capacity(steps), ..WaveSeries::default() };
        if with_slope {
            out.slope_x.reserve(steps);
            out.slope_y.reserve(steps);
        }
        for m in 0..steps {
            check.tick("wave time series")?;
            let (e, sx, sy) = if !recurrence || m % REANCHOR_STEPS == 0 {
                let tm = m as f64 * self.dt;
                for (zb, bl) in z.iter_mut().zip(&self.blocks) {
                    for l in 0..LANES {
                        let (s, c) = (bl.phase0[l] + bl.rate[l] * tm).sin_cos();
                        zb.0[l] = c;
                        zb.1[l] = s;
                    }
                }
                step::<false, true>(&self.blocks, &mut z)
            } else if with_slope {
                step::<true, true>(&self.blocks, &mut z)
            } else {
                step::<true, false>(&self.blocks, &mut z)
            };
            out.elevation.push(e);
            if with_slope {
                out.slope_x.push(sx);
                out.slope_y.push(sy);
            }
        }
        Ok(out)
    }
}

/// Optionally rotates every phasor by its `r = cr + j ci` and returns the sums
/// `(sum a Re z, sum ax Im z, sum ay Im z)`, accumulated in LANES independent lanes.
#[inline]
fn step<const ROTATE: bool, const SLOPE: bool>(
    blocks: &[Block],
    z: &mut [([f64; LANES], [f64; LANES])],
) -> (f64, f64, f64) {
    let mut e = [0.0; LANES];
    let mut sx = [0.0; LANES];
    let mut sy = [0.0; LANES];
    for (bl, zb) in blocks.iter().zip(z.iter_mut()) {
        let (zr, zi) = zb;
        if ROTATE {
            let mut re = [0.0; LANES];
            let mut im = [0.0; LANES];
            for l in 0..LANES {
                re[l] = zr[l] * bl.cr[l] - zi[l] * bl.ci[l];
                im[l] = zr[l] * bl.ci[l] + zi[l] * bl.cr[l];
            }
            *zr = re;
            *zi = im;
        }
        for l in 0..LANES {
            e[l] += bl.a[l] * zr[l];
            if SLOPE {
                sx[l] += bl.ax[l] * zi[l];
                sy[l] += bl.ay[l] * zi[l];
            }
        }
    }
    ((e[0] + e[1]) + (e[2] + e[3]), (sx[0] + sx[1]) + (sx[2] + sx[3]), (sy[0] + sy[1]) + (sy[2] + sy[3]))
}

/// Band edges `omega_min = e_0 < ... < e_n = omega_max` with equal `int S` per band.
fn equal_energy_edges(spec: &Spectrum, lo: f64, hi: f64, n: usize) -> Result<Vec<f64>> {
    let m = (64 * n).clamp(256, 200_000);
    let grid: Vec<f64> = (0..=m).map(|i| lo + (hi - lo) * i as f64 / m as f64).collect();
    let mut cum = vec![0.0; m + 1];
    for i in 0..m {
        cum[i + 1] = cum[i]
            + quad::integrate(|w| spec.density(w), grid[i], grid[i + 1], 0.0, 1e-12).map_err(|e| {
                e.context(&format!("equal-energy band edges of the spectrum with Hs = {:e} m", spec.hs()))
            })?;
    }
    let total = cum[m];
    if total.is_nan() || total <= 0.0 {
        return Err(MarineError::numerical(
            "equal_energy",
            format!("no energy on [{lo}, {hi}] (in-band m0 = {total})"),
        ));
    }
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(lo);
    let mut j = 0;
    for b in 1..n {
        let target = total * b as f64 / n as f64;
        while cum[j + 1] < target {
            j += 1;
        }
        let frac = if cum[j + 1] > cum[j] { (target - cum[j]) / (cum[j + 1] - cum[j]) } else { 0.5 };
        let e = grid[j] + frac * (grid[j + 1] - grid[j]);
        let prev = *edges.last().expect("non-empty");
        edges.push(if e > prev { e } else { prev + f64::EPSILON * prev.max(1.0) });
    }
    edges.push(hi);
    Ok(edges)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreading_optional_needs_an_exponent_for_several_directions() {
        assert_eq!(Spreading::optional(None, None).unwrap(), None);
        assert_eq!(Spreading::optional(Some(2.0), Some(5)).unwrap(), Some(Spreading { s: 2.0, n_directions: 5 }));
        assert!(Spreading::optional(None, Some(3)).is_err());
    }

    fn opts(n: usize, d: Discretisation, seed: u64) -> SynthesisOptions {
        SynthesisOptions {
            n_components: n,
            omega_min: 0.2,
            omega_max: 2.0,
            discretisation: d,
            beta: 0.0,
            spreading: None,
            seed,
        }
    }

    #[test]
    fn field_autocorrelation_is_the_riemann_sum_of_the_spectrum_and_repeats_on_a_uniform_grid() {
        let s = Spectrum::mpm_t1(3.0, 9.0).unwrap();
        // components on omega_k = k dw: a_k^2/2 = S(omega_k) dw, a Riemann sum of eq (2.6)
        let dw = 0.002;
        let omega: Vec<f64> = (1..=2000).map(|k| f64::from(k) * dw).collect();
        let amp: Vec<f64> = omega.iter().map(|&w| (2.0 * s.density(w) * dw).sqrt()).collect();
        let zeros = vec![0.0; omega.len()];
        let f = WaveField::from_components(&omega, &amp, &zeros, &zeros).unwrap();
        let period = TAU / dw;
        let lags = [0.0, 3.0, 11.0, 40.0];
        let shifted: Vec<f64> = lags.iter().map(|l| l + period).collect();
        let r = f.autocorrelation(&lags).unwrap();
        let r_shift = f.autocorrelation(&shifted).unwrap();
        let m0 = s.moment(0).unwrap();
        assert!((r[0] - f.variance()).abs() < 1e-15 * m0);
        // exact repetition after 2 pi/dw (omega_k lag shifts by 2 pi k), to the rounding of cos at ~1e4 rad
        for (x, y) in r.iter().zip(&r_shift) {
            assert!((x - y).abs() < 1e-11 * m0, "{x} vs {y}");
        }
        // the continuous transform: the sum on [dw, 4 rad/s] misses the tail beyond W = 4 rad/s
        // (B/W^4 = 4.1e-4 of m0) and has the rule's error (~dw^2 l^2, smooth integrand)
        let rc = s.autocorrelation(&lags).unwrap();
        for (l, (x, y)) in lags.iter().zip(r.iter().zip(&rc)) {
            assert!((x - y).abs() < 1e-3 * m0, "lag {l}: field {x} vs spectrum {y}");
        }
        assert!(f.autocorrelation(&[f64::INFINITY]).unwrap_err().to_string().contains("lag[0]"));
    }

    #[test]
    fn uniform_reference_sum() {
        // spec §1.5: Hs 2.5, T1 8, 50 uniform comps on [0.2, 2]: sum zeta^2/2 = 0.386675, max 0.2604 m
        let s = Spectrum::mpm_t1(2.5, 8.0).unwrap();
        let f = WaveField::new(&s, &opts(50, Discretisation::Uniform, 1)).unwrap();
        assert!((f.variance() - 0.386675).abs() < 5e-7, "{}", f.variance());
        let amax = f.amplitude().iter().copied().fold(0.0, f64::max);
        assert!((amax - 0.2604).abs() < 5e-5);
        let rep = f.repetition_period().unwrap();
        assert!((rep - TAU / (1.8 / 49.0)).abs() < 1e-12);
        assert!(f.check_duration(rep * 1.01).is_err());
        assert!(f.check_duration(rep * 0.99).is_ok());
    }

    #[test]
    fn equal_energy_bands_hold_equal_variance() {
        let s = Spectrum::mpm_t1(2.5, 8.0).unwrap();
        let f = WaveField::new(&s, &opts(40, Discretisation::EqualEnergy, 3)).unwrap();
        let inband = s.moment_band(0, 0.2, 2.0).unwrap();
        assert!((f.variance() / inband - 1.0).abs() < 1e-9);
        let a0 = f.amplitude()[0];
        assert!(f.amplitude().iter().all(|a| (a / a0 - 1.0).abs() < 1e-3));
    }

    #[test]
    fn recurrence_matches_direct_and_seeds() {
        let s = Spectrum::jonswap(3.0, 9.0, 3.3, 0.07, 0.09, super::super::JonswapNormalisation::Dnv).unwrap();
        let mut o = opts(200, Discretisation::RandomInBand, 7);
        o.spreading = Some(Spreading { s: 4.0, n_directions: 5 });
        let f = WaveField::new(&s, &o).unwrap();
        let a = f.time_series((10.0, -5.0), (3.0, 1.0), 100.0, 0.1, 5000, true, true).unwrap();
        let b = f.time_series((10.0, -5.0), (3.0, 1.0), 100.0, 0.1, 5000, true, false).unwrap();
        for k in 0..a.elevation.len() {
            assert!((a.elevation[k] - b.elevation[k]).abs() < 1e-12);
            assert!((a.slope_x[k] - b.slope_x[k]).abs() < 1e-12);
        }
        // direct point evaluation on the moving track (phase rounding only)
        let t = 100.0 + 0.1 * 4321.0;
        let e = f.elevation(10.0 + 3.0 * 432.1, -5.0 + 432.1, t);
        assert!((e - a.elevation[4321]).abs() < 1e-9);
        let g = WaveField::new(&s, &o).unwrap();
        assert_eq!(f, g);
        o.seed = 8;
        assert_ne!(f.phase(), WaveField::new(&s, &o).unwrap().phase());
    }

    #[test]
    fn spreading_keeps_variance() {
        let s = Spectrum::mpm_t1(2.0, 7.0).unwrap();
        let mut o = opts(30, Discretisation::Uniform, 1);
        let long = WaveField::new(&s, &o).unwrap().variance();
        o.spreading = Some(Spreading { s: 2.0, n_directions: 9 });
        let short = WaveField::new(&s, &o).unwrap();
        assert_eq!(short.len(), 270);
        assert!((short.variance() / long - 1.0).abs() < 1e-13);
    }

    #[test]
    fn bad_options() {
        let s = Spectrum::mpm_t1(2.0, 7.0).unwrap();
        let mut o = opts(0, Discretisation::Uniform, 1);
        assert!(WaveField::new(&s, &o).is_err());
        o.n_components = 10;
        o.omega_max = 0.1;
        assert!(WaveField::new(&s, &o).unwrap_err().to_string().starts_with("wave.omega_max"));
        // the wave number w^2 / g of a component must stay finite: 1e300 rad/s is refused by name
        o.omega_max = 1e300;
        assert!(WaveField::new(&s, &o).unwrap_err().to_string().starts_with("wave.omega_max"));
        o.omega_max = crate::caps::MAX_WAVE_FREQUENCY;
        assert!(WaveField::new(&s, &o).is_ok());
    }
}
