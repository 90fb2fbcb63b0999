//! Attainable thrust sets of the thrusters, as unions of convex pieces.
//!
//! A thruster's force in the body plane, `t = [t_x, t_y]` (N), lies in a set that is convex for a
//! tunnel or fixed propeller (a segment) and for an unrestricted azimuth (a disc), but not for an
//! azimuth with forbidden sectors or thrust-reduction (interaction) sectors. Such a set is split
//! exactly into convex *pieces* `{ t : |t| <= r, angle(t) in [a, b] }` with `b - a <= pi`; the
//! capability problem is then solved once per combination of pieces (exact, no relaxation).

use std::f64::consts::{PI, TAU};

use crate::actuator::ThrusterSpec;

/// A thruster as seen by the static capability analysis: the projection [`CapThruster::of`] of
/// the one thruster description, [`ThrusterSpec`] (the plant, the allocators and the FDI model
/// read the same description through their own projections).
#[derive(Debug, Clone, PartialEq)]
pub struct CapThruster {
    /// Name used in reports.
    pub(crate) name: String,
    /// Longitudinal position from the origin of the body frame, m (forward positive).
    pub(crate) x: f64,
    /// Transverse position, m (starboard positive).
    pub(crate) y: f64,
    /// Its attainable force set.
    pub(crate) set: ForceSet,
}

/// Attainable force set of one thruster.
#[derive(Debug, Clone, PartialEq)]
pub enum ForceSet {
    /// Azimuth thruster: force of magnitude up to `f_max` in any direction `alpha = atan2(t_y, t_x)`
    /// except the `forbidden` sectors `[start, end]` (rad, counter-clockwise from `start` to `end`
    /// in the `alpha` sense); inside the `reduced` sectors `(start, end, factor)` the maximum is
    /// `factor * f_max` (thruster-thruster or thruster-hull interaction losses).
    Azimuth {
        /// Maximum thrust, N.
        f_max: f64,
        /// Forbidden sectors `(start, end)`, rad.
        forbidden: Vec<(f64, f64)>,
        /// Reduced-thrust sectors `(start, end, factor)`, rad, rad, -.
        reduced: Vec<(f64, f64, f64)>,
    },
    /// Fixed-direction thruster (main propeller, tunnel): force `f (cos alpha, sin alpha)`,
    /// `f_min <= f <= f_max` (N; `f_min < 0` for reversible thrust).
    Fixed {
        /// Direction of positive thrust, rad.
        alpha: f64,
        /// Lower thrust limit, N.
        f_min: f64,
        /// Upper thrust limit, N.
        f_max: f64,
    },
}

/// A convex piece of an azimuth's attainable set: `|t| <= radius`, `angle(t) in [a, a + width]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Start angle, rad.
    pub a: f64,
    /// Angular width, rad, `0 < width <= 2 pi`; `2 pi` means the full disc.
    pub width: f64,
    /// Maximum thrust in this piece, N.
    pub radius: f64,
}

fn norm_angle(a: f64) -> f64 {
    a.rem_euclid(TAU)
}

fn in_sector(angle: f64, start: f64, end: f64) -> bool {
    // sector from start counter-clockwise to end
    let w = norm_angle(end - start);
    let d = norm_angle(angle - start);
    d <= w
}

impl CapThruster {
    /// The capability projection of a thruster description: an azimuth whose angle may move
    /// ([`ThrusterSpec::free_direction`]) has a disc of radius `f_max` (reverse thrust adds
    /// nothing to a disc), minus its `forbidden` sectors and minus the complement of
    /// `[alpha_min, alpha_max]` when the range is less than a full turn, with its `reduced`
    /// sectors; any other thruster (main propeller, tunnel, azimuth held at `alpha0`) has the
    /// segment `f (cos alpha0, sin alpha0)`, `f_min <= f <= f_max`. `spec` is taken as validated
    /// ([`ThrusterSpec::validate`]).
    pub fn of(spec: &ThrusterSpec) -> Self {
        let set = if spec.free_direction() {
            let mut forbidden = spec.forbidden.clone();
            if !spec.unlimited_rotation() {
                forbidden.push((spec.alpha_max, spec.alpha_min));
            }
            ForceSet::Azimuth { f_max: spec.f_max, forbidden, reduced: spec.reduced.clone() }
        } else {
            ForceSet::Fixed { alpha: spec.alpha0, f_min: spec.f_min, f_max: spec.f_max }
        };
        Self { name: spec.name.clone(), x: spec.l_x, y: spec.l_y, set }
    }

    /// Name used in reports.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Position `(x, y)` in the body frame, m.
    pub fn position(&self) -> (f64, f64) {
        (self.x, self.y)
    }

    /// The attainable force set.
    pub fn set(&self) -> &ForceSet {
        &self.set
    }

    /// Convex pieces of an azimuth's attainable set (empty for a fixed thruster).
    pub fn pieces(&self) -> Vec<Piece> {
        let ForceSet::Azimuth { f_max, forbidden, reduced } = &self.set else {
            return Vec::new();
        };
        if forbidden.is_empty() && reduced.is_empty() {
            return vec![Piece { a: 0.0, width: TAU, radius: *f_max }];
        }
        // break points: every sector edge; between consecutive break points the set is a disc
        // sector of one radius (or forbidden)
        let mut cuts: Vec<f64> = forbidden.iter().flat_map(|(s, e)| [norm_angle(*s), norm_angle(*e)]).collect();
        cuts.extend(reduced.iter().flat_map(|(s, e, _)| [norm_angle(*s), norm_angle(*e)]));
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let mut arcs: Vec<Piece> = Vec::new();
        for (i, &a) in cuts.iter().enumerate() {
            let b = if i + 1 < cuts.len() { cuts[i + 1] } else { cuts[0] + TAU };
            let width = b - a;
            if width <= 1e-12 {
                continue;
            }
            let mid = a + 0.5 * width;
            if forbidden.iter().any(|(s, e)| in_sector(mid, *s, *e)) {
                continue;
            }
            let factor = reduced.iter().filter(|(s, e, _)| in_sector(mid, *s, *e)).map(|r| r.2).fold(1.0, f64::min);
            let radius = f_max * factor;
            // merge with the previous arc when contiguous with the same radius
            if let Some(last) = arcs.last_mut()
                && (last.a + last.width - a).abs() < 1e-12
                && (last.radius - radius).abs() < 1e-12
            {
                last.width += width;
                continue;
            }
            arcs.push(Piece { a, width, radius });
        }
        // join the last and the first arc across 2 pi when contiguous
        if arcs.len() > 1 {
            let (first, last) = (arcs[0], arcs[arcs.len() - 1]);
            if ((last.a + last.width) - (first.a + TAU)).abs() < 1e-12 && (last.radius - first.radius).abs() < 1e-12 {
                arcs[0] = Piece { a: last.a, width: last.width + first.width, radius: first.radius };
                arcs.pop();
            }
        }
        // split arcs wider than pi into convex pieces
        let mut out = Vec::new();
        for arc in arcs {
            if arc.width >= TAU - 1e-12 {
                out.push(arc);
                continue;
            }
            let n = (arc.width / PI - 1e-12).ceil().max(1.0) as usize;
            let w = arc.width / n as f64;
            for k in 0..n {
                out.push(Piece { a: arc.a + w * k as f64, width: w, radius: arc.radius });
            }
        }
        out
    }

    /// Whether the thrust vector `(tx, ty)` is attainable (within `tol` N).
    pub fn attainable(&self, tx: f64, ty: f64, tol: f64) -> bool {
        match &self.set {
            ForceSet::Fixed { alpha, f_min, f_max } => {
                let (s, c) = alpha.sin_cos();
                let along = tx * c + ty * s;
                let across = -tx * s + ty * c;
                across.abs() <= tol && along >= f_min - tol && along <= f_max + tol
            }
            ForceSet::Azimuth { .. } => {
                let mag = tx.hypot(ty);
                if mag <= tol {
                    return true;
                }
                let ang = ty.atan2(tx);
                self.pieces().iter().any(|p| {
                    let inside = p.width >= TAU - 1e-12 || in_sector(ang, p.a, p.a + p.width) || {
                        // tolerance on the edges, measured as distance to the edge rays
                        let (s0, c0) = p.a.sin_cos();
                        let (s1, c1) = (p.a + p.width).sin_cos();
                        let near = |s: f64, c: f64| (-tx * s + ty * c).abs() <= tol && tx * c + ty * s >= 0.0;
                        near(s0, c0) || near(s1, c1)
                    };
                    inside && mag <= p.radius + tol
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn az_spec(forbidden: Vec<(f64, f64)>, reduced: Vec<(f64, f64, f64)>) -> ThrusterSpec {
        ThrusterSpec { forbidden, reduced, ..ThrusterSpec::azimuth("az", 0.0, 0.0, 0.0, 10.0, 0.0, 0.0) }
    }

    fn az(forbidden: Vec<(f64, f64)>, reduced: Vec<(f64, f64, f64)>) -> CapThruster {
        let s = az_spec(forbidden, reduced);
        s.validate("az").unwrap();
        CapThruster::of(&s)
    }

    #[test]
    fn free_azimuth_is_one_disc() {
        let p = az(vec![], vec![]).pieces();
        assert_eq!(p.len(), 1);
        assert!((p[0].width - TAU).abs() < 1e-12);
    }

    #[test]
    fn forbidden_sector_leaves_convex_pieces_covering_the_rest() {
        let t = az(vec![(-0.3, 0.3)], vec![]);
        let p = t.pieces();
        let total: f64 = p.iter().map(|q| q.width).sum();
        assert!((total - (TAU - 0.6)).abs() < 1e-12, "{p:?}");
        assert!(p.iter().all(|q| q.width <= PI + 1e-12));
        assert!(!t.attainable(5.0, 0.0, 1e-9));
        assert!(t.attainable(-5.0, 0.0, 1e-9));
        assert!(t.attainable(0.0, 9.9, 1e-9));
    }

    #[test]
    fn reduced_sector_lowers_the_radius_there_only() {
        let t = az(vec![], vec![(PI - 0.2, PI + 0.2, 0.5)]);
        assert!(t.attainable(-4.9, 0.0, 1e-9));
        assert!(!t.attainable(-5.1, 0.0, 1e-9));
        assert!(t.attainable(9.9, 0.0, 1e-9));
        let p = t.pieces();
        let total: f64 = p.iter().map(|q| q.width).sum();
        assert!((total - TAU).abs() < 1e-12);
    }

    #[test]
    fn invalid_sectors_name_the_field() {
        let e = az_spec(vec![(0.5, 0.5)], vec![]).validate("thrusters[0]").unwrap_err().to_string();
        assert!(e.starts_with("thrusters[0].forbidden[0]"), "{e}");
        let e = az_spec(vec![], vec![(0.0, 1.0, 1.5)]).validate("thrusters[0]").unwrap_err().to_string();
        assert!(e.starts_with("thrusters[0].reduced[0].factor"), "{e}");
        let tunnel = ThrusterSpec {
            forbidden: vec![(0.0, 1.0)],
            ..ThrusterSpec::fixed("t", crate::actuator::ThrusterKind::Tunnel, 0.0, 0.0, PI / 2.0, -1.0, 1.0, 0.0)
        };
        let e = tunnel.validate("thrusters[1]").unwrap_err().to_string();
        assert!(e.starts_with("thrusters[1].forbidden") && e.contains("fixed direction"), "{e}");
    }

    #[test]
    fn projection_of_a_limited_azimuth_forbids_the_rest_of_the_turn() {
        // an azimuth limited to [-90, +90] deg can push forward and sideways but not astern
        let s = ThrusterSpec { alpha_min: -PI / 2.0, alpha_max: PI / 2.0, ..az_spec(vec![], vec![]) };
        s.validate("az").unwrap();
        let t = CapThruster::of(&s);
        assert!(t.attainable(9.9, 0.0, 1e-9));
        assert!(t.attainable(0.0, -9.9, 1e-9));
        assert!(!t.attainable(-1.0, 0.0, 1e-9));
        let total: f64 = t.pieces().iter().map(|q| q.width).sum();
        assert!((total - PI).abs() < 1e-12, "{total}");
    }

    #[test]
    fn projection_of_a_fixed_thruster_is_its_reversible_segment() {
        let s = ThrusterSpec::fixed("t", crate::actuator::ThrusterKind::Tunnel, 3.0, 0.0, PI / 2.0, -2.0, 5.0, 1.0);
        let t = CapThruster::of(&s);
        assert_eq!(t.set(), &ForceSet::Fixed { alpha: PI / 2.0, f_min: -2.0, f_max: 5.0 });
        assert_eq!(t.position(), (3.0, 0.0));
        assert!(t.pieces().is_empty());
        assert!(t.attainable(0.0, -2.0, 1e-9) && t.attainable(0.0, 5.0, 1e-9));
        assert!(!t.attainable(0.0, 5.1, 1e-9) && !t.attainable(1.0, 0.0, 1e-9));
        // an azimuth held at its angle (zero range) projects to the same kind of segment
        let held = ThrusterSpec::fixed("h", crate::actuator::ThrusterKind::Azimuth, 0.0, 0.0, 0.3, -1.0, 4.0, 0.0);
        assert_eq!(CapThruster::of(&held).set(), &ForceSet::Fixed { alpha: 0.3, f_min: -1.0, f_max: 4.0 });
    }
}
