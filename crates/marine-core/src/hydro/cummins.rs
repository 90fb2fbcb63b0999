//! 6-DOF vessel from a hydrodynamic database: Cummins' equation (Cummins 1962; Fossen 2021 ch. 5)
//!
//! `(M_RB + A(inf)) nu_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D_l nu_r + D_q |nu_r| nu_r + mu + C eta
//!  = tau_wave + tau_drift + tau`, with `mu = int_0^t k(t - s) nu_r(s) ds` realised by the fitted
//! state space of [`FluidMemory`], `nu_r = nu - [R^T v_c; 0]` (constant NED current `v_c`; its
//! body-frame rate is neglected), `D_q |nu_r| nu_r` meaning `sum_j D_q[i][j] |nu_r,j| nu_r,j`,
//! Coriolis of Fossen 2021 eq 3.63 from `M_RB` and the symmetric part of `A(inf)` (optional),
//! linear restoring `C eta` with `eta = [x, y, z, phi, theta, psi]` (zero-speed seakeeping), and
//! optionally the mean wind of [`CumminsWind`] on surge, sway, roll and yaw.
//! Kinematics: `eta_dot = J(eta) nu` with Euler angles (singular at theta = +-pi/2, an error), or
//! position + unit quaternion (`q_dot = T(q) w`, renormalised after each step).
//!
//! Wave loads ([`WaveLoads`]): first order at the mean position `(x0, y0)` and heading `psi0`,
//! `tau_wave(t) = Re sum_k a_k F(w_k, theta_k) e^{i (w_k t - k_k (x0 cos b_k + y0 sin b_k) + eps_k)}`
//! with `theta_k = (b_k + pi - psi0) mod 2 pi` the "from" heading relative to the bow of the
//! component travelling towards `b_k` (the [`WaveField`] convention); mean drift
//! `sum_k a_k^2 D(w_k, theta_k)`, or Newman's slowly-varying drift ([`WaveLoads::with_slow_drift`]). Integration: classical RK4 at fixed `h`, loads sampled at
//! `t`, `t + h/2`, `t + h` (rotating phasors re-anchored every 128 half steps).

use std::f64::consts::{PI, TAU};

use nalgebra::{Complex, Matrix6, Vector3, Vector4, Vector6};

use super::data::HydroData;
use super::memory::FluidMemory;
use crate::caps;
use crate::error::{MarineError, Result, check};
use crate::math::rzyx_tzyx;
use crate::quaternion::{euler2q, q2euler, rquat, tquat};
use crate::waves::{Outside, WaveField};
use crate::wind::WindModel;

/// Attitude representation of the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinematics {
    /// Euler angles (zyx), `eta_dot = J(eta) nu`.
    Euler,
    /// Unit quaternion, `q_dot = T(q) w`.
    Quaternion,
}

impl Kinematics {
    /// By name: "euler" (None) or "quaternion".
    pub fn parse(name: Option<&str>) -> Result<Self> {
        check::one_of(
            "kinematics",
            name.unwrap_or("euler"),
            &[("euler", Self::Euler), ("quaternion", Self::Quaternion)],
        )
    }
}

/// Mean wind on the 6-DOF vessel: the project's wind-load models ([`WindModel`], eqs 2.26-2.27)
/// from the relative wind of the body velocities `u`, `v` and the heading `psi`, giving
/// `[X, Y, K, N]` on surge, sway, roll and yaw (the same load as the 3-DOF vessels' wind).
#[derive(Debug, Clone, PartialEq)]
pub struct CumminsWind {
    /// Wind coefficients and areas.
    pub model: WindModel,
    /// Air density, kg/m^3.
    pub rho_a: f64,
    /// Wind speed, m/s.
    pub speed: f64,
    /// Direction the wind flows towards, NED, rad.
    pub direction: f64,
}

/// Options of [`CumminsVessel::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct CumminsOptions {
    /// Additional linear (viscous) damping, N s/m, ...
    pub d_lin: Matrix6<f64>,
    /// Quadratic damping coefficients `D_q[i][j]` of `|nu_j| nu_j`.
    pub d_quad: Matrix6<f64>,
    /// Attitude representation.
    pub kinematics: Kinematics,
    /// Include `C_RB(nu) nu + C_A(nu_r) nu_r`.
    pub coriolis: bool,
    /// Current velocity in NED (north, east, down), m/s.
    pub current: Vector3<f64>,
    /// Mean wind (none: no wind load).
    pub wind: Option<CumminsWind>,
    /// Additional linear restoring (a mooring, N/m, N m/rad), added to the hydrostatic `C`: the
    /// same `C eta` with NED `eta` (small angles).
    pub stiffness: Matrix6<f64>,
}

impl Default for CumminsOptions {
    fn default() -> Self {
        Self {
            d_lin: Matrix6::zeros(),
            d_quad: Matrix6::zeros(),
            kinematics: Kinematics::Euler,
            coriolis: true,
            current: Vector3::zeros(),
            wind: None,
            stiffness: Matrix6::zeros(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Block {
    n: usize,
    a: Vec<f64>, // row-major n x n
    b: Vec<f64>,
    c: Vec<f64>,
    input: usize,
    output: usize,
}

/// The 6-DOF Cummins vessel.
#[derive(Debug, Clone, PartialEq)]
pub struct CumminsVessel {
    m_rb: Matrix6<f64>,
    a_inf_sym: Matrix6<f64>,
    m_inv: Matrix6<f64>,
    c: Matrix6<f64>,
    opts: CumminsOptions,
    blocks: Vec<Block>,
    n_mem: usize,
    /// `d_quad`, `d_lin`, `current` not all zero (their terms are skipped when zero: the same
    /// result up to the sign of exact zeros).
    has_d_quad: bool,
    has_d_lin: bool,
    has_current: bool,
}

/// `C(M, nu) nu` of [`m2c`] without forming the matrix, in the order of nalgebra's
/// matrix-vector product of the 6x6 (column by column, the structural zeros adding exact zeros),
/// so bit-identical to `m2c(M, nu) * nu` (test `coriolis_product_is_bit_identical`).
#[allow(non_snake_case)]
fn m2c_times(M: &Matrix6<f64>, nu: &Vector6<f64>) -> Vector6<f64> {
    let nu1 = nu.fixed_rows::<3>(0);
    let nu2 = nu.fixed_rows::<3>(3);
    let a = M.fixed_view::<3, 3>(0, 0) * nu1 + M.fixed_view::<3, 3>(0, 3) * nu2;
    let b = M.fixed_view::<3, 3>(3, 0) * nu1 + M.fixed_view::<3, 3>(3, 3) * nu2;
    // -S(a) = [[0, a2, -a1], [-a2, 0, a0], [a1, -a0, 0]], the same for b
    let (x0, x1, x2, x3, x4, x5) = (nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]);
    Vector6::new(
        a[2] * x4 + -a[1] * x5,
        -a[2] * x3 + a[0] * x5,
        a[1] * x3 + -a[0] * x4,
        ((a[2] * x1 + -a[1] * x2) + b[2] * x4) + -b[1] * x5,
        ((-a[2] * x0 + a[0] * x2) + -b[2] * x3) + b[0] * x5,
        ((a[1] * x0 + -a[0] * x1) + b[1] * x3) + -b[0] * x4,
    )
}

/// Coriolis-centripetal matrix of a 6x6 inertia (Fossen 2021 eq 3.63); the right-hand side uses
/// its product [`m2c_times`].
#[cfg(test)]
#[allow(non_snake_case)]
fn m2c(M: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let nu1 = nu.fixed_rows::<3>(0);
    let nu2 = nu.fixed_rows::<3>(3);
    let a = M.fixed_view::<3, 3>(0, 0) * nu1 + M.fixed_view::<3, 3>(0, 3) * nu2;
    let b = M.fixed_view::<3, 3>(3, 0) * nu1 + M.fixed_view::<3, 3>(3, 3) * nu2;
    use crate::math::smtrx;
    let sa = smtrx(&a);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sa));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sa));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-smtrx(&b)));
    c
}

/// Time histories of [`CumminsVessel::simulate`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory6 {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// `[x, y, z, phi, theta, psi]` per sample.
    pub eta: Vec<Vector6<f64>>,
    /// `[u, v, w, p, q, r]` per sample.
    pub nu: Vec<Vector6<f64>>,
}

impl CumminsVessel {
    /// The vessel of `data` with the fitted `memory` and `opts`.
    pub fn new(data: &HydroData, memory: &FluidMemory, opts: &CumminsOptions) -> Result<Self> {
        check::all_finite("d_lin", opts.d_lin.as_slice())?;
        check::all_finite("d_quad", opts.d_quad.as_slice())?;
        check::all_finite("current", opts.current.as_slice())?;
        check::all_finite("stiffness", opts.stiffness.as_slice())?;
        if let Some(w) = &opts.wind {
            check::positive("wind.rho_a", w.rho_a)?;
            check::non_negative("wind.speed", w.speed)?;
            check::finite("wind.direction", w.direction)?;
        }
        for d in 0..6 {
            check::non_negative(&format!("stiffness[{d}][{d}]"), opts.stiffness[(d, d)])?;
            check::non_negative(&format!("d_lin[{d}][{d}]"), opts.d_lin[(d, d)])?;
            check::non_negative(&format!("d_quad[{d}][{d}]"), opts.d_quad[(d, d)])?;
        }
        let a_inf_sym = (data.added_mass_inf() + data.added_mass_inf().transpose()) * 0.5;
        let m = data.m_rb() + a_inf_sym;
        let m_inv = m
            .cholesky()
            .ok_or_else(|| MarineError::numerical("cummins.mass", "M_RB + A(inf) is not positive definite"))?
            .inverse();
        let mut blocks = Vec::new();
        for p in memory.pairs() {
            let n = p.order;
            let a: Vec<f64> = (0..n * n).map(|k| p.a[(k / n, k % n)]).collect();
            let mk = |input, output| Block {
                n,
                a: a.clone(),
                b: p.b.iter().copied().collect(),
                c: p.c.iter().copied().collect(),
                input,
                output,
            };
            blocks.push(mk(p.j, p.i));
            if p.i != p.j {
                blocks.push(mk(p.i, p.j));
            }
        }
        let n_mem = blocks.iter().map(|b| b.n).sum();
        Ok(Self {
            m_rb: *data.m_rb(),
            a_inf_sym,
            m_inv,
            c: data.hydrostatic() + opts.stiffness,
            opts: opts.clone(),
            blocks,
            n_mem,
            has_d_quad: opts.d_quad != Matrix6::zeros(),
            has_d_lin: opts.d_lin != Matrix6::zeros(),
            has_current: opts.current != Vector3::zeros(),
        })
    }

    /// The options the vessel was built with.
    pub fn options(&self) -> &CumminsOptions {
        &self.opts
    }

    /// Number of fluid-memory states.
    pub fn n_memory_states(&self) -> usize {
        self.n_mem
    }

    /// Length of the flat state vector: position 3, attitude 3 (Euler) or 4 (quaternion),
    /// velocity 6, memory.
    pub fn state_len(&self) -> usize {
        3 + self.att_len() + 6 + self.n_mem
    }

    fn att_len(&self) -> usize {
        match self.opts.kinematics {
            Kinematics::Euler => 3,
            Kinematics::Quaternion => 4,
        }
    }

    /// Flat initial state from `eta`, `nu` (memory at rest).
    pub fn initial_state(&self, eta: &Vector6<f64>, nu: &Vector6<f64>) -> Result<Vec<f64>> {
        check::all_finite("eta0", eta.as_slice())?;
        check::all_finite("nu0", nu.as_slice())?;
        let mut x = vec![0.0; self.state_len()];
        x[..3].copy_from_slice(&eta.as_slice()[..3]);
        match self.opts.kinematics {
            Kinematics::Euler => x[3..6].copy_from_slice(&eta.as_slice()[3..6]),
            Kinematics::Quaternion => x[3..7].copy_from_slice(euler2q(eta[3], eta[4], eta[5]).as_slice()),
        }
        let o = 3 + self.att_len();
        x[o..o + 6].copy_from_slice(nu.as_slice());
        Ok(x)
    }

    /// `(eta, nu)` of a flat state.
    pub fn unpack(&self, x: &[f64]) -> Result<(Vector6<f64>, Vector6<f64>)> {
        let (phi, theta, psi) = match self.opts.kinematics {
            Kinematics::Euler => (x[3], x[4], x[5]),
            Kinematics::Quaternion => q2euler(&Vector4::new(x[3], x[4], x[5], x[6]))?,
        };
        let o = 3 + self.att_len();
        Ok((Vector6::new(x[0], x[1], x[2], phi, theta, psi), Vector6::from_column_slice(&x[o..o + 6])))
    }

    /// State derivative at `x` under the load `tau` (wave + drift + external), body frame.
    pub fn rhs(&self, x: &[f64], tau: &Vector6<f64>, dx: &mut [f64]) -> Result<()> {
        let (r, t_att, angles) = match self.opts.kinematics {
            Kinematics::Euler => {
                let (phi, theta, psi) = (x[3], x[4], x[5]);
                let (r, t) = rzyx_tzyx(phi, theta, psi)?;
                (r, Err(t), (phi, theta, psi))
            }
            Kinematics::Quaternion => {
                let q = Vector4::new(x[3], x[4], x[5], x[6]);
                (rquat(&q), Ok(tquat(&q)), q2euler(&q)?)
            }
        };
        let o = 3 + self.att_len();
        let nu = Vector6::from_column_slice(&x[o..o + 6]);
        let nu_r = if self.has_current {
            let vc = r.transpose() * self.opts.current;
            nu - Vector6::new(vc[0], vc[1], vc[2], 0.0, 0.0, 0.0)
        } else {
            nu
        };
        // fluid memory
        let mut mu = Vector6::zeros();
        let mut off = o + 6;
        for b in &self.blocks {
            let xs = &x[off..off + b.n];
            let dxs = &mut dx[off..off + b.n];
            let u = nu_r[b.input];
            let mut y = 0.0;
            for ((((row, &bk), &ck), &xk), dk) in b.a.chunks_exact(b.n).zip(&b.b).zip(&b.c).zip(xs).zip(dxs.iter_mut())
            {
                let mut s = bk * u;
                for (a, xv) in row.iter().zip(xs) {
                    s += a * xv;
                }
                *dk = s;
                y += ck * xk;
            }
            mu[b.output] += y;
            off += b.n;
        }
        let eta_lin = Vector6::new(x[0], x[1], x[2], angles.0, angles.1, angles.2);
        let mut f = tau - self.c * eta_lin - mu;
        if self.has_d_lin {
            f -= self.opts.d_lin * nu_r;
        }
        if self.has_d_quad {
            f -= self.opts.d_quad * nu_r.map(|v| v.abs() * v);
        }
        if self.opts.coriolis {
            f -= m2c_times(&self.m_rb, &nu) + m2c_times(&self.a_inf_sym, &nu_r);
        }
        if let Some(w) = &self.opts.wind {
            let l = w.model.loads_on_ship(w.rho_a, nu[0], nu[1], angles.2, w.speed, w.direction)?;
            f[0] += l[0];
            f[1] += l[1];
            f[3] += l[2];
            f[5] += l[3];
        }
        let nu_dot = self.m_inv * f;
        let v = r * nu.fixed_rows::<3>(0);
        dx[..3].copy_from_slice(v.as_slice());
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        match t_att {
            Err(t) => dx[3..6].copy_from_slice((t * w).as_slice()),
            Ok(t) => dx[3..7].copy_from_slice((t * w).as_slice()),
        }
        dx[o..o + 6].copy_from_slice(nu_dot.as_slice());
        Ok(())
    }

    /// One RK4 step of `h` with loads at `t`, `t + h/2`, `t + h`; `work` holds 5 state-sized buffers.
    /// A state that stops being finite, at a stage or at the end, is a `Numerical` error naming
    /// the entry and the step (an explicit step too long for the hull's damping or stiffness),
    /// not the load model that first met it.
    pub fn step(&self, x: &mut [f64], h: f64, tau: [&Vector6<f64>; 3], work: &mut StepWork) -> Result<()> {
        let blown = |xs: &[f64], at: &str| {
            xs.iter().position(|v| !v.is_finite()).map(|i| {
                MarineError::numerical(
                    "cummins.step",
                    format!(
                        "state[{i}] = {} {at} (h = {h} s: an explicit step this long diverges when the \
                         damping or stiffness is large for the mass, or the loads are)",
                        xs[i]
                    ),
                )
            })
        };
        let n = x.len();
        let StepWork { k1, k2, k3, k4, tmp } = work;
        self.rhs(x, tau[0], k1)?;
        for i in 0..n {
            tmp[i] = x[i] + 0.5 * h * k1[i];
        }
        self.rhs(tmp, tau[1], k2).map_err(|e| blown(tmp, "at the second RK4 stage").unwrap_or(e))?;
        for i in 0..n {
            tmp[i] = x[i] + 0.5 * h * k2[i];
        }
        self.rhs(tmp, tau[1], k3).map_err(|e| blown(tmp, "at the third RK4 stage").unwrap_or(e))?;
        for i in 0..n {
            tmp[i] = x[i] + h * k3[i];
        }
        self.rhs(tmp, tau[2], k4).map_err(|e| blown(tmp, "at the fourth RK4 stage").unwrap_or(e))?;
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if self.opts.kinematics == Kinematics::Quaternion {
            let q = Vector4::new(x[3], x[4], x[5], x[6]);
            let qn = q / q.norm();
            x[3..7].copy_from_slice(qn.as_slice());
        }
        match blown(x, "after the step") {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Buffers of [`CumminsVessel::step`].
    pub fn work(&self) -> StepWork {
        let n = self.state_len();
        StepWork { k1: vec![0.0; n], k2: vec![0.0; n], k3: vec![0.0; n], k4: vec![0.0; n], tmp: vec![0.0; n] }
    }

    /// Simulates `n_steps` of `h` from `(eta0, nu0)` under `waves` (optional) plus the constant
    /// body load `tau`; records every `decimate`-th step (and the initial state).
    pub fn simulate(
        &self,
        eta0: &Vector6<f64>,
        nu0: &Vector6<f64>,
        waves: Option<&WaveLoads>,
        tau: &Vector6<f64>,
        h: f64,
        n_steps: usize,
        decimate: usize,
    ) -> Result<Trajectory6> {
        check::positive("h", h)?;
        check::all_finite("tau", tau.as_slice())?;
        caps::count("n_steps", n_steps, caps::MAX_STEPS as usize)?;
        caps::count("decimate", decimate, n_steps)?;
        let n_out = n_steps / decimate + 1;
        caps::at_most("samples x 12", n_out * 12, caps::MAX_ELEMENTS)?;
        let mut x = self.initial_state(eta0, nu0)?;
        let mut work = self.work();
        let mut out =
            Trajectory6 { t: Vec::with_capacity(n_out), eta: Vec::with_capacity(n_out), nu: Vec::with_capacity(n_out) };
        let (e, v) = self.unpack(&x)?;
        out.t.push(0.0);
        out.eta.push(e);
        out.nu.push(v);
        let mut phasors = waves.map(|w| w.phasors(0.5 * h));
        let base = waves.map_or(Vector6::zeros(), |w| if w.slow { Vector6::zeros() } else { w.drift }) + tau;
        let sample = |p: &mut Option<Phasors<'_>>| -> Vector6<f64> {
            match p {
                None => base,
                Some(ph) => base + ph.value(),
            }
        };
        let mut t0 = sample(&mut phasors);
        for s in 1..=n_steps {
            crate::parallel::check_interrupt_at(s as u64, "6-DOF simulation")?;
            if let Some(p) = phasors.as_mut() {
                p.advance();
            }
            let tm = sample(&mut phasors);
            if let Some(p) = phasors.as_mut() {
                p.advance();
            }
            let t1 = sample(&mut phasors);
            self.step(&mut x, h, [&t0, &tm, &t1], &mut work).map_err(|e| e.context(&format!("step {s}")))?;
            t0 = t1;
            if s % decimate == 0 {
                let (e, v) = self.unpack(&x)?;
                out.t.push(s as f64 * h);
                out.eta.push(e);
                out.nu.push(v);
            }
        }
        Ok(out)
    }
}

/// RK4 buffers.
#[derive(Debug, Clone, PartialEq)]
pub struct StepWork {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

/// First-order wave loads and mean drift of a wave field on a vessel (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct WaveLoads {
    omega: Vec<f64>,
    // G_k of the 6 DOFs per component (array of structures: the sum over k runs the 6 DOFs side
    // by side, each DOF still summed in the order of k)
    g_re: Vec<[f64; 6]>,
    g_im: Vec<[f64; 6]>,
    /// Mean drift force, body frame.
    pub drift: Vector6<f64>,
    // Newman: c_k = a_k sqrt(|D_k|) e^{i phase_k} per DOF, and whether D_k >= 0
    c_re: [Vec<f64>; 6],
    c_im: [Vec<f64>; 6],
    c_pos: [Vec<bool>; 6],
    slow: bool,
}

impl WaveLoads {
    /// Loads of `field` on a vessel at mean position `(x0, y0)` (NED, m) and heading `psi0` (rad).
    pub fn new(data: &HydroData, field: &WaveField, x0: f64, y0: f64, psi0: f64, outside: Outside) -> Result<Self> {
        Self::build(data, field, x0, y0, psi0, outside, |w, theta| Ok(data.excitation_at(w, theta)))
    }

    /// First-order wave-frequency **motions** of `field` in place of the loads (motion-RAO
    /// superposition): `x(t) = Re sum_k a_k X(w_k, theta_k) e^{i (w_k t + phase_k)}`, `X` solved
    /// from the data at each component frequency, `(-w^2 (M_RB + A(w)) + i w (B(w) + d_lin) +
    /// C + stiffness) X = F(w, theta)` (A, B, F linear in `w` and heading between the data's
    /// points, as for the loads); `first_order(t)` then gives `[x, y, z, phi, theta, psi]` per m
    /// of wave amplitude times the amplitudes. The drift (mean and Newman) stays a load.
    #[allow(clippy::too_many_arguments)]
    pub fn motions(
        data: &HydroData,
        field: &WaveField,
        x0: f64,
        y0: f64,
        psi0: f64,
        outside: Outside,
        d_lin: &Matrix6<f64>,
        stiffness: &Matrix6<f64>,
    ) -> Result<Self> {
        check::all_finite("d_lin", d_lin.as_slice())?;
        check::all_finite("stiffness", stiffness.as_slice())?;
        let c = data.hydrostatic() + stiffness;
        Self::build(data, field, x0, y0, psi0, outside, |w, theta| {
            let (Some((f, d)), Some((a, b))) = (data.excitation_at(w, theta), data.radiation_at(w)) else {
                return Ok(None);
            };
            let x = super::data::solve_rao(w, &(data.m_rb() + a), &(b + d_lin), &c, &f)?;
            Ok(Some((x, d)))
        })
    }

    #[allow(clippy::type_complexity)]
    fn build(
        data: &HydroData,
        field: &WaveField,
        x0: f64,
        y0: f64,
        psi0: f64,
        outside: Outside,
        transfer: impl Fn(f64, f64) -> Result<Option<(Vector6<Complex<f64>>, Vector6<f64>)>>,
    ) -> Result<Self> {
        check::finite("x0", x0)?;
        check::finite("y0", y0)?;
        check::finite("psi0", psi0)?;
        let n = field.len();
        caps::at_most("wave components", n, caps::MAX_COMPONENTS)?;
        let mut g_re: Vec<[f64; 6]> = Vec::with_capacity(n);
        let mut g_im: Vec<[f64; 6]> = Vec::with_capacity(n);
        let mut omega = Vec::with_capacity(n);
        let mut drift = Vector6::zeros();
        let (mut c_re, mut c_im, mut c_pos): ([Vec<f64>; 6], [Vec<f64>; 6], [Vec<bool>; 6]) = Default::default();
        for k in 0..n {
            let (w, a, b, eps, kk) = (
                field.omega()[k],
                field.amplitude()[k],
                field.direction()[k],
                field.phase()[k],
                field.wave_number()[k],
            );
            let theta = (b + PI - psi0).rem_euclid(TAU);
            let Some((f, d)) = transfer(w, theta)? else {
                match outside {
                    Outside::Zero => continue,
                    Outside::Error => {
                        return Err(MarineError::config(
                            format!("wave.omega[{k}]"),
                            w,
                            format!(
                                "a frequency inside the database [{}, {}] rad/s (or outside = zero)",
                                data.omega()[0],
                                data.omega()[data.omega().len() - 1]
                            ),
                        ));
                    }
                }
            };
            let phase = eps - kk * (x0 * b.cos() + y0 * b.sin());
            let ph = Complex::from_polar(a, phase);
            omega.push(w);
            let (mut gr, mut gi) = ([0.0; 6], [0.0; 6]);
            for d6 in 0..6 {
                let gk = f[d6] * ph;
                gr[d6] = gk.re;
                gi[d6] = gk.im;
            }
            g_re.push(gr);
            g_im.push(gi);
            drift += d * (a * a);
            let unit = Complex::from_polar(1.0, phase);
            for d6 in 0..6 {
                let c = unit * (a * d[d6].abs().sqrt());
                c_re[d6].push(c.re);
                c_im[d6].push(c.im);
                c_pos[d6].push(d[d6] >= 0.0);
            }
        }
        Ok(Self { omega, g_re, g_im, drift, c_re, c_im, c_pos, slow: false })
    }

    /// The same loads with Newman's slowly-varying drift in place of the constant mean drift
    /// (`slow = true`): `F_d(t) = |sum_{D_dk >= 0} c_dk e^{i w_k t}|^2 - |sum_{D_dk < 0} c_dk e^{i w_k t}|^2`,
    /// `c_dk = a_k sqrt(|D_d(w_k, theta_k)|) e^{i phase_k}` (the O(N) form of `T_jk = sqrt(T_jj T_kk)`
    /// of `marine_core::waves::rao`; pairs of opposite sign dropped); its time mean is the mean drift.
    pub fn with_slow_drift(mut self, slow: bool) -> Self {
        self.slow = slow;
        self
    }

    /// The same with the first-order part set to zero (the low-frequency model of motion-RAO
    /// superposition keeps the drift only).
    pub fn without_first_order(mut self) -> Self {
        self.g_re.iter_mut().chain(self.g_im.iter_mut()).for_each(|g| *g = [0.0; 6]);
        self
    }

    /// The same with the second-order part (mean and slowly-varying drift) set to zero.
    pub fn without_drift(mut self) -> Self {
        self.drift = Vector6::zeros();
        self.c_re.iter_mut().chain(self.c_im.iter_mut()).for_each(|c| c.iter_mut().for_each(|v| *v = 0.0));
        self
    }

    /// Whether the drift is Newman's slowly-varying drift.
    pub fn slow_drift(&self) -> bool {
        self.slow
    }

    /// Second-order load at time `t`: the slowly-varying drift (direct evaluation), or the mean drift.
    pub fn second_order(&self, t: f64) -> Vector6<f64> {
        if !self.slow {
            return self.drift;
        }
        let (zr, zi): (Vec<f64>, Vec<f64>) = self.omega.iter().map(|w| (w * t).sin_cos()).map(|(s, c)| (c, s)).unzip();
        self.newman(&zr, &zi)
    }

    fn newman(&self, zr: &[f64], zi: &[f64]) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for d in 0..6 {
            let mut acc = [0.0_f64; 4]; // (re+, im+, re-, im-)
            for k in 0..zr.len() {
                let (cr, ci) = (self.c_re[d][k], self.c_im[d][k]);
                let o = if self.c_pos[d][k] { 0 } else { 2 };
                acc[o] += cr * zr[k] - ci * zi[k];
                acc[o + 1] += cr * zi[k] + ci * zr[k];
            }
            out[d] = (acc[0] * acc[0] + acc[1] * acc[1]) - (acc[2] * acc[2] + acc[3] * acc[3]);
        }
        out
    }

    /// First-order load at time `t` (direct evaluation).
    pub fn first_order(&self, t: f64) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for (k, &w) in self.omega.iter().enumerate() {
            let (s, c) = (w * t).sin_cos();
            for d in 0..6 {
                out[d] += self.g_re[k][d] * c - self.g_im[k][d] * s;
            }
        }
        out
    }

    fn phasors(&self, dt: f64) -> Phasors<'_> {
        let n = self.omega.len();
        Phasors {
            loads: self,
            dt,
            steps: 0,
            zr: vec![1.0; n],
            zi: vec![0.0; n],
            rr: self.omega.iter().map(|w| (w * dt).cos()).collect(),
            ri: self.omega.iter().map(|w| (w * dt).sin()).collect(),
        }
    }
}

struct Phasors<'a> {
    loads: &'a WaveLoads,
    dt: f64,
    steps: usize,
    zr: Vec<f64>,
    zi: Vec<f64>,
    rr: Vec<f64>,
    ri: Vec<f64>,
}

impl Phasors<'_> {
    fn advance(&mut self) {
        self.steps += 1;
        if self.steps.is_multiple_of(crate::waves::synthesis::REANCHOR_STEPS) {
            let t = self.steps as f64 * self.dt;
            for (k, &w) in self.loads.omega.iter().enumerate() {
                let (s, c) = (w * t).sin_cos();
                self.zr[k] = c;
                self.zi[k] = s;
            }
        } else {
            for (((zr, zi), &rr), &ri) in self.zr.iter_mut().zip(self.zi.iter_mut()).zip(&self.rr).zip(&self.ri) {
                let (a, b) = (*zr, *zi);
                *zr = a * rr - b * ri;
                *zi = a * ri + b * rr;
            }
        }
    }

    fn value(&self) -> Vector6<f64> {
        let mut acc = [0.0_f64; 6];
        for (((gr, gi), &zr), &zi) in self.loads.g_re.iter().zip(&self.loads.g_im).zip(&self.zr).zip(&self.zi) {
            for d in 0..6 {
                acc[d] += gr[d] * zr - gi[d] * zi;
            }
        }
        let mut out = Vector6::from(acc);
        if self.loads.slow {
            out += self.loads.newman(&self.zr, &self.zi);
        }
        out
    }
}

/// Undamped natural frequency of DOF `d` by the fixed point `w = sqrt(C_dd / (M_RB,dd + A_dd(w)))`
/// on the database (at most 200 iterations; `None` without restoring or outside the grid).
pub fn natural_frequency(data: &HydroData, d: usize) -> Option<f64> {
    let c = data.hydrostatic()[(d, d)];
    if c <= 0.0 {
        return None;
    }
    let m = data.m_rb()[(d, d)];
    let mut w = (c / (m + data.added_mass_inf()[(d, d)])).sqrt();
    for _ in 0..200 {
        let (a, _) = data.radiation_at(w)?;
        let next = (c / (m + a[(d, d)])).sqrt();
        if (next - w).abs() < 1e-13 * w {
            return Some(next);
        }
        w = next;
    }
    Some(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::data::Tolerances;
    use crate::hydro::memory::tests::{grid, synthetic_input};
    use crate::hydro::memory::{FitOptions, FluidMemory};

    fn vessel(coupled: bool, kin: Kinematics, d_lin: &Matrix6<f64>) -> (HydroData, CumminsVessel) {
        let w = grid(0.02, 4.0, 399); // step 0.01 rad/s
        let data = HydroData::new(&synthetic_input(coupled, &w), &Tolerances::default()).unwrap();
        let fm = FluidMemory::fit(&data, &FitOptions { tol: 1e-4, ..FitOptions::default() }).unwrap();
        let v = CumminsVessel::new(
            &data,
            &fm,
            &CumminsOptions { d_lin: *d_lin, kinematics: kin, ..CumminsOptions::default() },
        )
        .unwrap();
        (data, v)
    }

    /// Viscous damping: surge/sway/yaw time constants ~ 15 s (no restoring there), a little in roll.
    fn viscous(data: &HydroData) -> Matrix6<f64> {
        let m = data.m_rb() + data.added_mass_inf();
        let mut d = Matrix6::zeros();
        for k in [0usize, 1, 5] {
            d[(k, k)] = m[(k, k)] / 15.0;
        }
        d[(3, 3)] = 0.03 * 2.0 * (data.hydrostatic()[(3, 3)] * m[(3, 3)]).sqrt();
        d
    }

    /// Complex amplitude of the steady response by least squares of `c0 + c1 t + a cos + b sin`
    /// (the trend takes the slow drift of the DOFs without restoring under the mean drift force).
    fn harmonic(t: &[f64], x: &[f64], w: f64) -> Complex<f64> {
        let mut ata = nalgebra::Matrix4::<f64>::zeros();
        let mut atb = Vector4::zeros();
        let t0 = t[0];
        for (&ti, &xi) in t.iter().zip(x) {
            let r = Vector4::new(1.0, ti - t0, (w * ti).cos(), (w * ti).sin());
            ata += r * r.transpose();
            atb += r * xi;
        }
        let s = ata.lu().solve(&atb).unwrap();
        // x = Re(X e^{iwt}) = Re X cos - Im X sin
        Complex::new(s[2], -s[3])
    }

    #[test]
    fn a_diverging_step_is_a_numerical_error_naming_the_step() {
        // surge damping with a time constant of 1e-3 s against a 0.05 s RK4 step (stable only for
        // h / T <= 2.79): the state blows up; the error says so, whichever stage meets it first
        let (data, _) = vessel(false, Kinematics::Euler, &Matrix6::zeros());
        let mut d = Matrix6::zeros();
        d[(0, 0)] = (data.m_rb() + data.added_mass_inf())[(0, 0)] / 1e-3;
        let (_, v) = vessel(false, Kinematics::Euler, &d);
        let nu0 = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let e = v.simulate(&Vector6::zeros(), &nu0, None, &Vector6::zeros(), 0.05, 2000, 1).unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.kind(), crate::error::ErrorKind::Numerical, "{msg}");
        assert!(msg.contains("cummins.step") && msg.contains("h = 0.05 s") && msg.contains("damping"), "{msg}");
        // the same hull at a step it can take runs to the end
        assert!(v.simulate(&Vector6::zeros(), &nu0, None, &Vector6::zeros(), 1e-4, 200, 1).is_ok());
    }

    #[test]
    fn newman_drift_of_one_component_is_its_mean_drift() {
        let (data, _) = vessel(false, Kinematics::Euler, &Matrix6::zeros());
        let s = crate::waves::Spectrum::jonswap(2.0, 8.0, 3.3, 0.07, 0.09, crate::waves::JonswapNormalisation::Dnv)
            .unwrap();
        let o = crate::waves::SynthesisOptions {
            n_components: 1,
            omega_min: 0.7,
            omega_max: 0.9,
            discretisation: crate::waves::Discretisation::RandomInBand,
            beta: 2.5,
            spreading: None,
            seed: 3,
        };
        let field = WaveField::new(&s, &o).unwrap();
        let loads = WaveLoads::new(&data, &field, 3.0, -2.0, 0.3, Outside::Error).unwrap().with_slow_drift(true);
        assert!(loads.drift.norm() > 0.0);
        for t in [0.0, 1.7, 55.0, 1e4] {
            let f = loads.second_order(t);
            assert!((f - loads.drift).norm() <= 1e-12 * loads.drift.norm(), "{t}: {f} vs {}", loads.drift);
        }
    }

    #[test]
    fn coriolis_product_is_bit_identical() {
        // m2c_times replaces m2c(M, nu) * nu in the right-hand side: the same floating-point
        // operations in the same order, checked exactly on random inertias and velocities
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut draw = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let scale = [1e6, 1e5, 1e9, 3.0][(draw().abs() * 3.99) as usize];
            let m = Matrix6::from_fn(|_, _| draw() * scale);
            let m = (m + m.transpose()) * 0.5;
            let nu = Vector6::from_fn(|_, _| draw() * 3.0);
            let want = m2c(&m, &nu) * nu;
            let got = m2c_times(&m, &nu);
            for d in 0..6 {
                assert_eq!(got[d].to_bits(), want[d].to_bits(), "dof {d}: {} vs {}", got[d], want[d]);
            }
        }
    }

    #[test]
    fn regular_wave_response_matches_the_frequency_domain_rao() {
        let (data0, _) = vessel(true, Kinematics::Euler, &Matrix6::zeros());
        let d_lin = viscous(&data0);
        let (data, v) = vessel(true, Kinematics::Euler, &d_lin);
        let w_heave = natural_frequency(&data, 2).unwrap();
        let w_roll = natural_frequency(&data, 3).unwrap();
        let om = data.omega();
        let nearest = |x: f64| (0..om.len()).min_by(|&a, &b| (om[a] - x).abs().total_cmp(&(om[b] - x).abs())).unwrap();
        let (ih, ir) = (nearest(w_heave), nearest(w_roll));
        assert!((om[ih] - w_heave).abs() < 0.006 && (om[ir] - w_roll).abs() < 0.006);
        let freqs = [nearest(0.3), ir, ih, nearest(0.9), nearest(1.3), nearest(2.0)];
        // 1 mm waves: the linear regime. Second-order yaw moments turn a vessel without yaw
        // restoring slowly, and the rotated sway then leaks into the NED surge (a relative
        // effect ~ amp^2: 2.4 % at 1 cm in surge at the roll resonance, 0.02 % at 1 mm).
        let amp = 0.001;
        for &ihd in &[1usize, 4] {
            // headings 30 and 120 deg (from, relative to the bow)
            let theta = data.heading()[ihd];
            for &iw in &freqs {
                let w = om[iw];
                let beta = theta - PI; // travelling towards, vessel heading 0
                let field = WaveField::from_components(&[w], &[amp], &[beta], &[0.0]).unwrap();
                let mut loads = WaveLoads::new(&data, &field, 0.0, 0.0, 0.0, Outside::Error).unwrap();
                // first order only: the mean drift would turn the vessel slowly (no yaw restoring)
                loads.drift = Vector6::zeros();
                let period = TAU / w;
                let h = period / 100.0;
                let n = (600.0 / h) as usize;
                let traj =
                    v.simulate(&Vector6::zeros(), &Vector6::zeros(), Some(&loads), &Vector6::zeros(), h, n, 1).unwrap();
                let rao = data.motion_rao(iw, ihd, &d_lin).unwrap();
                let start = traj.t.len() - (8.0 * period / h) as usize;
                let tt = &traj.t[start..];
                let scale_t = rao.fixed_rows::<3>(0).iter().map(|c| c.norm()).fold(0.0, f64::max);
                let scale_r = rao.fixed_rows::<3>(3).iter().map(|c| c.norm()).fold(0.0, f64::max);
                for d in 0..6 {
                    let x: Vec<f64> = traj.eta[start..].iter().map(|e| e[d]).collect();
                    let got = harmonic(tt, &x, w) / amp;
                    let want = rao[d];
                    // relative to the DOF's own amplitude, or to the largest of its kind when
                    // the DOF barely moves (a 1e-3 of the largest response)
                    let scale = want.norm().max(1e-3 * if d < 3 { scale_t } else { scale_r });
                    let e = (got - want).norm() / scale;
                    assert!(
                        e < 0.02,
                        "w {w:.3} heading {:.0} deg dof {d}: td {got:.5e} fd {want:.5e} rel {e:.4}",
                        theta.to_degrees()
                    );
                }
            }
        }
    }

    fn crossing_period(t: &[f64], x: &[f64]) -> f64 {
        let ups: Vec<f64> = (1..x.len())
            .filter(|&k| x[k - 1] < 0.0 && x[k] >= 0.0)
            .map(|k| t[k - 1] + (t[k] - t[k - 1]) * (-x[k - 1]) / (x[k] - x[k - 1]))
            .collect();
        (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
    }

    #[test]
    fn free_decay_periods_match_the_undamped_natural_periods() {
        for kin in [Kinematics::Euler, Kinematics::Quaternion] {
            let (data, v) = vessel(false, kin, &Matrix6::zeros());
            for (d, x0) in [(2usize, 0.1), (3, 0.02)] {
                let wn = natural_frequency(&data, d).unwrap();
                let mut eta0 = Vector6::zeros();
                eta0[d] = x0;
                let tn = TAU / wn;
                let h = tn / 200.0;
                let traj = v
                    .simulate(&eta0, &Vector6::zeros(), None, &Vector6::zeros(), h, (6.0 * tn / h) as usize, 1)
                    .unwrap();
                let x: Vec<f64> = traj.eta.iter().map(|e| e[d]).collect();
                let tp = crossing_period(&traj.t, &x);
                assert!((tp - tn).abs() < 0.01 * tn, "{kin:?} dof {d}: decay period {tp}, sqrt(C/(M+A)) period {tn}");
            }
        }
    }

    #[test]
    fn mean_drift_is_the_sum_of_a_squared_coefficients() {
        let (data, _) = vessel(false, Kinematics::Euler, &Matrix6::zeros());
        let theta = data.heading()[2];
        let w = [0.5, 0.8];
        let field = WaveField::from_components(&w, &[1.0, 2.0], &[theta - PI, theta - PI], &[0.0, 1.0]).unwrap();
        let loads = WaveLoads::new(&data, &field, 0.0, 0.0, 0.0, Outside::Error).unwrap();
        let d = |x: f64| data.excitation_at(x, theta).unwrap().1;
        let want = d(0.5) + d(0.8) * 4.0;
        assert!((loads.drift - want).norm() < 1e-9 * want.norm());
        let e = WaveLoads::new(
            &data,
            &WaveField::from_components(&[9.0], &[1.0], &[0.0], &[0.0]).unwrap(),
            0.0,
            0.0,
            0.0,
            Outside::Error,
        )
        .unwrap_err();
        assert!(e.to_string().contains("wave.omega[0]"));
    }
}
