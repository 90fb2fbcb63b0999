//! Parameters of the multipurpose naval vessel (Blanke & Christensen 1993, data adapted by
//! T. Perez; MSS toolbox `navalvessel.m`), thesis §2.4 / eqs (3.44)-(3.49).
//!
//! Provenance: every default below is the number of the MSS file `CRAFT/SHIP/models/navalvessel.m`
//! (commit `736a3d12`), as evaluated in `python/marine/data/vessels/navalvessel_parameters.json`
//! and transcribed in the specification's `scenarios/naval_vessel_mss_data.toml`. The names are
//! the MSS names (`Yauv` = Y_{|u|v}, `Ybuu` = Y_{phi uu}; "b" stands for phi, "a" for |.|).
//! Python passes the JSON values by name at construction ([`NavalParams::set`]), so the bundled
//! data file is the single source; the embedded numbers let the Rust core run stand-alone and
//! a test checks that both agree.
//!
//! Hydrodynamic derivatives are dimensional (SI). Body frame: origin at the PMM reference point
//! (midships, waterline), x forward, y starboard, z down; the CG is at (`xG`, 0, `zG`).

use crate::error::{MarineError, Result, check};

macro_rules! naval_params {
    ($( $(#[$doc:meta])* $field:ident = $name:literal : $value:expr ),+ $(,)?) => {
        /// All scalar parameters of the naval-vessel model (MSS names in brackets), SI units.
        #[derive(Debug, Clone, PartialEq)]
        pub struct NavalParams {
            $( $(#[$doc])* pub $field: f64, )+
            /// Roll restoring moment model (`-rho g Vol GZ(phi)`).
            pub restoring: Restoring,
        }

        impl Default for NavalParams {
            /// The MSS `navalvessel.m` values (see the module documentation).
            fn default() -> Self {
                Self { $( $field: $value, )+ restoring: Restoring::Linear }
            }
        }

        impl NavalParams {
            /// Names accepted by [`NavalParams::set`] (MSS names, without the `h.`/`const.` prefix).
            pub const NAMES: &'static [&'static str] = &[$( $name ),+];

            /// Sets the parameter named `name`: an MSS name from [`NavalParams::NAMES`], optionally
            /// with the JSON prefix `h.` or `const.`; an unknown name or a non-finite value is a
            /// `Config` error.
            pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
                let key = name.strip_prefix("h.").or_else(|| name.strip_prefix("const.")).unwrap_or(name);
                check::finite(&format!("naval.{key}"), value)?;
                match key {
                    $( $name => { self.$field = value; Ok(()) } )+
                    _ => Err(MarineError::config(
                        "naval parameter name",
                        name,
                        "one of NavalParams::NAMES (MSS names such as Yauv, Kp, Nrdot)",
                    )),
                }
            }

            /// Value of the parameter named `name` (MSS name).
            pub fn get(&self, name: &str) -> Result<f64> {
                let key = name.strip_prefix("h.").or_else(|| name.strip_prefix("const.")).unwrap_or(name);
                match key {
                    $( $name => Ok(self.$field), )+
                    _ => Err(MarineError::config("naval parameter name", name, "one of NavalParams::NAMES")),
                }
            }

            /// All (name, value) pairs, in declaration order.
            pub fn pairs(&self) -> Vec<(&'static str, f64)> {
                vec![$( ($name, self.$field) ),+]
            }
        }
    };
}

naval_params! {
    /// Water density [const.rho_water], kg/m^3 (MSS uses 1014, not 1025).
    rho = "rho_water": 1014.0,
    /// Gravity [const.g], m/s^2.
    g = "g": 9.81,
    /// Mass [h.m] = disp * rho_water, kg.
    m = "m": 361998.0,
    /// Roll moment of inertia about the body x axis [h.Ixx], kg m^2.
    ixx = "Ixx": 2.3763e6,
    /// Yaw moment of inertia [h.Izz], kg m^2.
    izz = "Izz": 47.934e6,
    /// x of the CG in the body frame [h.xG], m.
    x_g = "xG": -3.38,
    /// z of the CG in the body frame [h.zG] (negative: above the waterline origin), m.
    z_g = "zG": -1.06,
    /// Volume displacement [h.disp], m^3.
    disp = "disp": 357.0,
    /// Transverse metacentric height GM_t [h.gm], m.
    gm = "gm": 1.1,
    /// Metacentric radius BM = KM - KB [h.bm], m (used only by the wall-sided GZ curve).
    bm = "bm": 2.9399999999999995,
    /// X_{udot} [h.Xudot], kg.
    x_udot = "Xudot": -17400.0,
    /// X_{u|u|} [h.Xuau], kg/m.
    x_uau = "Xuau": -1960.0,
    /// X_{vr} [h.Xvr] = 0.33 m, kg.
    x_vr = "Xvr": 119459.34000000001,
    /// Y_{vdot} [h.Yvdot], kg.
    y_vdot = "Yvdot": -393000.0,
    /// Y_{pdot} [h.Ypdot], kg m.
    y_pdot = "Ypdot": -296000.0,
    /// Y_{rdot} [h.Yrdot], kg m.
    y_rdot = "Yrdot": -1.4e6,
    /// Y_{|u|v} [h.Yauv], kg/m.
    y_auv = "Yauv": -11800.0,
    /// Y_{ur} [h.Yur], kg.
    y_ur = "Yur": 131000.0,
    /// Y_{v|v|} [h.Yvav], kg/m.
    y_vav = "Yvav": -3700.0,
    /// Y_{r|r|} [h.Yrar], kg m (0 in MSS; kept so every term of §2.4 has a coefficient).
    y_rar = "Yrar": 0.0,
    /// Y_{v|r|} [h.Yvar], kg.
    y_var = "Yvar": -794000.0,
    /// Y_{r|v|} [h.Yrav], kg.
    y_rav = "Yrav": -182000.0,
    /// Y_{phi|uv|} [h.Ybauv], kg/m.
    y_bauv = "Ybauv": 10800.0,
    /// Y_{phi|ur|} [h.Ybaur], kg.
    y_baur = "Ybaur": 251000.0,
    /// Y_{phi uu} [h.Ybuu], kg/m.
    y_buu = "Ybuu": -74.0,
    /// K_{vdot} [h.Kvdot], kg m.
    k_vdot = "Kvdot": 296000.0,
    /// K_{pdot} [h.Kpdot], kg m^2.
    k_pdot = "Kpdot": -774000.0,
    /// K_{rdot} [h.Krdot], kg m^2.
    k_rdot = "Krdot": 0.0,
    /// K_{|u|v} [h.Kauv], kg.
    k_auv = "Kauv": 9260.0,
    /// K_{ur} [h.Kur], kg m.
    k_ur = "Kur": -102000.0,
    /// K_{v|v|} [h.Kvav], kg.
    k_vav = "Kvav": 29300.0,
    /// K_{r|r|} [h.Krar], kg m^2 (0 in MSS).
    k_rar = "Krar": 0.0,
    /// K_{v|r|} [h.Kvar], kg m.
    k_var = "Kvar": 621000.0,
    /// K_{r|v|} [h.Krav], kg m.
    k_rav = "Krav": 142000.0,
    /// K_{phi|uv|} [h.Kbauv], kg.
    k_bauv = "Kbauv": -8400.0,
    /// K_{phi|ur|} [h.Kbaur], kg m.
    k_baur = "Kbaur": -196000.0,
    /// K_{phi uu} [h.Kbuu], kg.
    k_buu = "Kbuu": -1180.0,
    /// K_{|u|p} [h.Kaup], kg m.
    k_aup = "Kaup": -15500.0,
    /// K_{p|p|} [h.Kpap], kg m^2.
    k_pap = "Kpap": -416000.0,
    /// K_p [h.Kp], kg m^2/s.
    k_p = "Kp": -500000.0,
    /// K_{phi^3} [h.Kbbb] = -0.325 m g, N m.
    k_bbb = "Kbbb": -1154140.1235000002,
    /// N_{vdot} [h.Nvdot], kg m.
    n_vdot = "Nvdot": 538000.0,
    /// N_{pdot} [h.Npdot], kg m^2.
    n_pdot = "Npdot": 0.0,
    /// N_{rdot} [h.Nrdot], kg m^2.
    n_rdot = "Nrdot": -38.7e6,
    /// N_{|u|v} [h.Nauv], kg.
    n_auv = "Nauv": -92000.0,
    /// N_{|u|r} [h.Naur], kg m.
    n_aur = "Naur": -4.71e6,
    /// N_{v|v|} [h.Nvav], kg (0 in MSS).
    n_vav = "Nvav": 0.0,
    /// N_{r|r|} [h.Nrar], kg m^2.
    n_rar = "Nrar": -202.0e6,
    /// N_{v|r|} [h.Nvar], kg m (0 in MSS).
    n_var = "Nvar": 0.0,
    /// N_{r|v|} [h.Nrav], kg m.
    n_rav = "Nrav": -15.6e6,
    /// N_{phi|uv|} [h.Nbauv], kg. Multiplies `phi |u v|` as named and as in §2.4 (MSS codes
    /// `phi |u phi|`; see [`NavalParams::nbauv_mss_form`]).
    n_bauv = "Nbauv": -214000.0,
    /// N_{phi u|r|} [h.Nbuar], kg m.
    n_buar = "Nbuar": -4.98e6,
    /// N_{phi u|u|} [h.Nbuau], kg.
    n_buau = "Nbuau": -8000.0,
    /// N_p (§2.4 lists it; not in MSS, default 0), kg m^2/s.
    n_p = "Np": 0.0,
    /// N_{|p|p} (§2.4; not in MSS, default 0), kg m^2.
    n_pap = "Npap": 0.0,
    /// N_{|u|p} (§2.4; not in MSS, default 0), kg m.
    n_aup = "Naup": 0.0,
    /// 1.0 = evaluate the N_{phi|uv|} term as MSS codes it, `phi |u phi|`; 0.0 (default) = as
    /// named and printed in §2.4, `phi |u v|`.
    nbauv_mss_form = "Nbauv_mss_form": 0.0,
}

/// Roll restoring moment `K_rest = -rho g Vol GZ(phi)` (§2.4, eq 3.47).
#[derive(Debug, Clone, PartialEq)]
pub enum Restoring {
    /// `GZ = GM_t phi` (the linear form of §2.4 and of MSS).
    Linear,
    /// Wall-sided formula `GZ = sin(phi) (GM_t + BM tan^2(phi) / 2)`.
    WallSided,
    /// Tabulated righting arm: `phi_i` (rad, strictly increasing from 0) and `GZ_i` (m,
    /// `GZ_0 = 0`); linear interpolation, odd extension to negative angles, linear extrapolation
    /// with the last segment's slope.
    Table {
        /// Heel angles, rad, `phi[0] = 0`.
        phi: Vec<f64>,
        /// Righting arms, m, `gz[0] = 0`.
        gz: Vec<f64>,
    },
}

impl Restoring {
    /// The restoring model named `kind`: "linear" (None), "wall_sided" or "table" with the
    /// table's heel angles `gz_phi` (rad) and righting arms `gz` (m), both required then.
    pub fn parse(kind: Option<&str>, gz_phi: Option<Vec<f64>>, gz: Option<Vec<f64>>) -> Result<Self> {
        match kind.unwrap_or("linear") {
            "linear" => Ok(Self::Linear),
            "wall_sided" => Ok(Self::WallSided),
            "table" => match (gz_phi, gz) {
                (Some(phi), Some(gz)) => Ok(Self::Table { phi, gz }),
                _ => Err(MarineError::config("gz_phi, gz", "None", "both arrays when restoring = 'table'")),
            },
            other => Err(MarineError::config("restoring", other, "'linear', 'wall_sided' or 'table'")),
        }
    }

    /// Righting arm GZ(phi), m.
    #[inline]
    pub fn gz(&self, gm: f64, bm: f64, phi: f64) -> f64 {
        match self {
            Self::Linear => gm * phi,
            Self::WallSided => {
                let t = phi.tan();
                phi.sin() * (gm + 0.5 * bm * t * t)
            }
            Self::Table { phi: xs, gz } => {
                let a = phi.abs();
                let n = xs.len();
                let mut i = 1;
                while i < n - 1 && a > xs[i] {
                    i += 1;
                }
                let slope = (gz[i] - gz[i - 1]) / (xs[i] - xs[i - 1]);
                phi.signum() * (gz[i - 1] + slope * (a - xs[i - 1]))
            }
        }
    }

    /// [`Restoring::gz`] with `sin(phi)`, `cos(phi)` given (computed once per state derivative).
    #[inline]
    pub fn gz_sc(&self, gm: f64, bm: f64, phi: f64, sin_phi: f64, cos_phi: f64) -> f64 {
        match self {
            Self::WallSided => {
                let t = sin_phi / cos_phi;
                sin_phi * (gm + 0.5 * bm * t * t)
            }
            _ => self.gz(gm, bm, phi),
        }
    }

    /// dGZ/dphi, 1/rad (m per rad).
    #[inline]
    pub fn dgz(&self, gm: f64, bm: f64, phi: f64) -> f64 {
        match self {
            Self::Linear => gm,
            Self::WallSided => {
                let (s, c) = phi.sin_cos();
                let t = s / c;
                c * (gm + 0.5 * bm * t * t) + s * bm * t / (c * c)
            }
            Self::Table { phi: xs, gz } => {
                let a = phi.abs();
                let n = xs.len();
                let mut i = 1;
                while i < n - 1 && a > xs[i] {
                    i += 1;
                }
                (gz[i] - gz[i - 1]) / (xs[i] - xs[i - 1])
            }
        }
    }

    fn validate(&self) -> Result<()> {
        if let Self::Table { phi, gz } = self {
            check::len("restoring.gz", gz.len(), phi.len())?;
            if phi.len() < 2 {
                return Err(MarineError::config("restoring.phi", format!("length {}", phi.len()), "at least 2 points"));
            }
            check::increasing("restoring.phi", phi)?;
            check::all_finite("restoring.gz", gz)?;
            if phi[0] != 0.0 || gz[0] != 0.0 {
                return Err(MarineError::config(
                    "restoring.phi[0], gz[0]",
                    format!("({}, {})", phi[0], gz[0]),
                    "(0, 0): GZ(0) = 0 and the curve is extended as an odd function",
                ));
            }
        }
        Ok(())
    }
}

impl NavalParams {
    /// Checks the physical invariants: positive mass, inertias, volume, density, gravity;
    /// positive diagonal of the total inertia `M_RB - M_A`; all values finite.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in self.pairs() {
            check::finite(&format!("naval.{name}"), v)?;
        }
        check::positive("naval.rho_water", self.rho)?;
        check::positive("naval.g", self.g)?;
        check::positive("naval.m", self.m)?;
        check::positive("naval.Ixx", self.ixx)?;
        check::positive("naval.Izz", self.izz)?;
        check::positive("naval.disp", self.disp)?;
        check::non_negative("naval.bm", self.bm)?;
        check::positive("naval.m - Xudot", self.m - self.x_udot)?;
        check::positive("naval.m - Yvdot", self.m - self.y_vdot)?;
        check::positive("naval.Ixx - Kpdot", self.ixx - self.k_pdot)?;
        check::positive("naval.Izz - Nrdot", self.izz - self.n_rdot)?;
        if self.nbauv_mss_form != 0.0 && self.nbauv_mss_form != 1.0 {
            return Err(MarineError::config("naval.Nbauv_mss_form", self.nbauv_mss_form, "0 or 1"));
        }
        self.restoring.validate()
    }

    /// Linear roll restoring coefficient `rho g Vol GM_t`, N m/rad (eq 3.5).
    pub fn roll_stiffness(&self) -> f64 {
        self.rho * self.g * self.disp * self.gm
    }

    /// Uncoupled roll natural frequency `sqrt(rho g Vol GM_t / (Ixx - K_pdot))`, rad/s
    /// (§2.2; 1.113546 rad/s for the MSS data, the thesis' w_s of Table 3.2).
    pub fn roll_natural_frequency(&self) -> f64 {
        (self.roll_stiffness() / (self.ixx - self.k_pdot)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dgz_is_the_derivative_of_gz() {
        let table = Restoring::Table { phi: vec![0.0, 0.2, 0.5], gz: vec![0.0, 0.2, 0.4] };
        for r in [Restoring::Linear, Restoring::WallSided, table] {
            for phi in [-0.7, -0.3, 0.1, 0.35, 0.6] {
                let e = 1e-6;
                let num = (r.gz(1.1, 2.94, phi + e) - r.gz(1.1, 2.94, phi - e)) / (2.0 * e);
                assert!((r.dgz(1.1, 2.94, phi) - num).abs() < 1e-7, "{r:?} at {phi}");
            }
        }
    }

    #[test]
    fn set_get_and_unknown_names() {
        let mut p = NavalParams::default();
        p.set("h.Yauv", -1.0).unwrap();
        assert_eq!(p.get("Yauv").unwrap(), -1.0);
        assert!(p.set("Yfoo", 1.0).is_err());
        assert!(p.set("Kp", f64::NAN).is_err());
        assert_eq!(NavalParams::NAMES.len(), p.pairs().len());
        p.m = -1.0;
        assert!(p.validate().unwrap_err().to_string().contains("naval.m"));
    }

    #[test]
    fn bad_gz_table_is_rejected() {
        let p = NavalParams {
            restoring: Restoring::Table { phi: vec![0.0, 0.2, 0.1], gz: vec![0.0, 0.1, 0.2] },
            ..NavalParams::default()
        };
        assert!(p.validate().is_err());
        let p = NavalParams {
            restoring: Restoring::Table { phi: vec![0.1, 0.2], gz: vec![0.0, 0.1] },
            ..NavalParams::default()
        };
        assert!(p.validate().is_err());
    }
}
