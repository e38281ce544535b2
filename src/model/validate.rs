//! The physical rules a blade must satisfy: [`Blade::validate`] lists every one it breaks,
//! each with the station and field, so that a blade file's reader can name the line.
//! [`Blade::warnings`] lists what is accepted but unusual (a tip-mass inertia that breaks the
//! triangle inequality of a rigid body, as BModes decks allow, keeps the mass matrix
//! positive definite).

use super::blade::*;

/// One broken rule: where, and what rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    /// Station index (0-based) when the rule concerns a station.
    pub station: Option<usize>,
    /// Field or item, e.g. `ei_flap`, `rotor.hub_radius`, `point_mass[0].s`.
    pub field: String,
    /// The rule broken, with the offending value.
    pub rule: String,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.station {
            Some(i) => write!(f, "station {} (index {i}), field `{}`: {}", i + 1, self.field, self.rule),
            None => write!(f, "field `{}`: {}", self.field, self.rule),
        }
    }
}

impl Blade {
    /// Checks every physical rule. Returns all violations found, empty when the blade is valid.
    pub fn validate(&self) -> Vec<Violation> {
        self.check().0
    }

    /// What is accepted but breaks a rule of rigid bodies: a reader reports these as warnings.
    pub fn warnings(&self) -> Vec<Violation> {
        self.check().1
    }

    /// (violations, warnings).
    fn check(&self) -> (Vec<Violation>, Vec<Violation>) {
        let mut v = Vec::new();
        let mut warn = Vec::new();
        let mut bad = |station: Option<usize>, field: &str, rule: String| v.push(Violation { station, field: field.to_string(), rule });
        let fin = |x: f64| x.is_finite();
        if self.stations.len() < 2 {
            bad(None, "station", format!("at least 2 stations are needed, found {}", self.stations.len()));
        }
        for (i, st) in self.stations.iter().enumerate() {
            let s = &st.section;
            let si = Some(i);
            for (k, c) in ["x", "y", "z"].iter().zip(st.point.iter()) {
                if !fin(*c) {
                    bad(si, k, format!("must be a finite number, got {c}"));
                }
            }
            let positive = [("mass", s.mass), ("ea", s.ea), ("ei_flap", s.ei_flap), ("ei_lag", s.ei_lag), ("gj", s.gj)];
            for (name, x) in positive {
                if !(fin(x) && x > 0.0) {
                    bad(si, name, format!("must be positive and finite, got {x}"));
                }
            }
            for (name, x) in [("m_xixi", s.m_xixi), ("m_etaeta", s.m_etaeta), ("tension_torsion", s.tension_torsion)] {
                if !(fin(x) && x >= 0.0) {
                    bad(si, name, format!("must be non-negative and finite, got {x}"));
                }
            }
            if fin(s.m_xixi) && fin(s.m_etaeta) && s.m_xixi + s.m_etaeta <= 0.0 {
                bad(si, "m_xixi + m_etaeta", "the polar mass moment m_xixi + m_etaeta must be positive (torsion needs inertia)".into());
            }
            if !fin(s.m_xieta) {
                bad(si, "m_xieta", format!("must be finite, got {}", s.m_xieta));
            } else if s.m_xieta * s.m_xieta > s.m_xixi * s.m_etaeta * (1.0 + 1e-9) {
                bad(
                    si,
                    "m_xieta",
                    format!(
                        "|m_xieta| = {} exceeds sqrt(m_xixi·m_etaeta) = {}: no real mass distribution has these moments",
                        s.m_xieta.abs(),
                        (s.m_xixi * s.m_etaeta).sqrt()
                    ),
                );
            }
            if !fin(s.ei_flap_lag) {
                bad(si, "ei_flap_lag", format!("must be finite, got {}", s.ei_flap_lag));
            } else if s.ei_flap_lag * s.ei_flap_lag >= s.ei_flap * s.ei_lag {
                bad(si, "ei_flap_lag", "the bending stiffness matrix must be positive definite: ei_flap_lag² < ei_flap·ei_lag".into());
            }
            if !fin(s.twist) || s.twist.abs() > std::f64::consts::PI {
                bad(si, "twist", format!("must be finite and within ±180°, got {}°", s.twist.to_degrees()));
            }
            for (name, o) in [("cg", s.cg), ("sc", s.sc), ("tc", s.tc)] {
                if !(fin(o[0]) && fin(o[1])) {
                    bad(si, name, format!("offsets must be finite, got {:?}", o));
                }
            }
            // Mass-centre offset consistent with the second moments (Cauchy–Schwarz):
            // (∫ρξ)² ≤ m ∫ρξ², likewise for η.
            if s.mass > 0.0 {
                let (mx, me) = (s.mass * s.cg[0], s.mass * s.cg[1]);
                if mx * mx > s.mass * s.m_xixi * (1.0 + 1e-9) {
                    bad(
                        si,
                        "cg",
                        format!(
                            "chordwise mass-centre offset {} m is larger than the radius of gyration sqrt(m_xixi/m) = {} m",
                            s.cg[0],
                            (s.m_xixi / s.mass).sqrt()
                        ),
                    );
                }
                if me * me > s.mass * s.m_etaeta * (1.0 + 1e-9) {
                    bad(
                        si,
                        "cg",
                        format!(
                            "flapwise mass-centre offset {} m is larger than the radius of gyration sqrt(m_etaeta/m) = {} m",
                            s.cg[1],
                            (s.m_etaeta / s.mass).sqrt()
                        ),
                    );
                }
            }
        }
        // Geometry: increasing arc length, no fold-back, offsets small against the length.
        let s = self.station_arc_lengths();
        let len = s.last().copied().unwrap_or(0.0);
        for i in 1..self.stations.len() {
            let d = s[i] - s[i - 1];
            if !(d > 1e-9 * len.max(1e-300)) || !d.is_finite() {
                bad(
                    Some(i),
                    "point",
                    format!("stations must be in increasing order along the axis: this point is {:.3e} m from the previous one", d),
                );
            }
            if i >= 2 {
                let t0 = self.stations[i - 1].point - self.stations[i - 2].point;
                let t1 = self.stations[i].point - self.stations[i - 1].point;
                if t0.norm() > 0.0 && t1.norm() > 0.0 && t0.dot(&t1) <= 0.0 {
                    bad(Some(i), "point", "the reference axis folds back on itself (kink of 90° or more)".into());
                }
            }
        }
        if len > 0.0 {
            for (i, st) in self.stations.iter().enumerate() {
                let sec = &st.section;
                for (name, o) in [("cg", sec.cg), ("sc", sec.sc), ("tc", sec.tc)] {
                    let r = o[0].hypot(o[1]);
                    if r > 0.2 * len {
                        bad(
                            Some(i),
                            name,
                            format!("offset {r} m is more than 20 % of the blade length {len} m: a beam model does not apply"),
                        );
                    }
                }
            }
        }
        let r = &self.rotor;
        if !(r.hub_radius.is_finite() && r.hub_radius >= 0.0) {
            bad(None, "rotor.hub_radius", format!("must be non-negative and finite, got {}", r.hub_radius));
        }
        if !(r.nominal_speed.is_finite() && r.nominal_speed >= 0.0) {
            bad(None, "rotor.nominal_speed", format!("must be non-negative and finite (rad/s), got {}", r.nominal_speed));
        }
        if !(r.precone.is_finite() && r.precone.abs() < std::f64::consts::FRAC_PI_4) {
            bad(None, "rotor.precone", format!("must be finite and within ±45°, got {}°", r.precone.to_degrees()));
        }
        if !(r.pitch.is_finite() && r.pitch.abs() <= std::f64::consts::FRAC_PI_2) {
            bad(None, "rotor.pitch", format!("must be finite and within ±90°, got {}°", r.pitch.to_degrees()));
        }
        if let RootCondition::Hinged { flap, lag } = self.root {
            for (name, h) in [("flap_hinge", flap), ("lag_hinge", lag)] {
                for (key, x, unit) in [("stiffness", h.stiffness, "N·m/rad"), ("damping", h.damping, "N·m·s/rad")] {
                    if !(x.is_finite() && x >= 0.0) {
                        bad(None, &format!("rotor.{name}.{key}"), format!("must be non-negative and finite ({unit}), got {x}"));
                    }
                }
            }
        }
        match &self.discretisation {
            Discretisation::Uniform(n) => {
                if *n == 0 || *n > MAX_ELEMENTS {
                    bad(None, "discretisation.elements", format!("must be between 1 and {MAX_ELEMENTS}, got {n}"));
                }
            }
            Discretisation::Boundaries(b) => {
                if b.len() < 2 || b.len() > MAX_ELEMENTS + 1 {
                    bad(None, "discretisation.boundaries", format!("needs between 2 and {} values, got {}", MAX_ELEMENTS + 1, b.len()));
                } else {
                    if (b[0] - 0.0).abs() > 1e-9 || (b[b.len() - 1] - 1.0).abs() > 1e-9 {
                        bad(
                            None,
                            "discretisation.boundaries",
                            format!("must start at 0 and end at 1 (fractions of the arc length), got {} … {}", b[0], b[b.len() - 1]),
                        );
                    }
                    if b.windows(2).any(|w| !(w[1] > w[0])) || b.iter().any(|x| !x.is_finite()) {
                        bad(None, "discretisation.boundaries", "must be finite and strictly increasing".into());
                    }
                }
            }
        }
        match self.damping {
            Damping::None => {}
            Damping::StiffnessProportional { beta } => {
                if !(beta.is_finite() && beta >= 0.0) {
                    bad(None, "damping.beta", format!("must be non-negative and finite (s), got {beta}"));
                }
            }
            Damping::Modal { ratio } => {
                if !(ratio.is_finite() && (0.0..1.0).contains(&ratio)) {
                    bad(None, "damping.ratio", format!("must be in [0, 1), got {ratio}"));
                }
            }
        }
        let c = self.chord_reference;
        if !c.iter().all(|x| x.is_finite()) || c.norm() == 0.0 {
            bad(None, "chord_reference", "must be a finite, non-zero vector".into());
        } else if self.stations.len() >= 2 {
            let t = self.stations[1].point - self.stations[0].point;
            if t.norm() > 0.0 && c.normalize().dot(&t.normalize()).abs() > 0.99 {
                bad(None, "chord_reference", "is (nearly) parallel to the root tangent: it cannot define the chord direction".into());
            }
        }
        let na = self.aero.stations.len();
        if na == 0 || na > MAX_AERO_STATIONS {
            bad(None, "aero.stations", format!("needs between 1 and {MAX_AERO_STATIONS} stations, got {na}"));
        }
        for (k, st) in self.aero.stations.iter().enumerate() {
            if !(st.s.is_finite() && st.s >= 0.0 && st.s <= len * (1.0 + 1e-12)) {
                bad(None, "aero.stations", format!("station {} at s = {} m is not on the blade (0 … {len} m)", k + 1, st.s));
            }
            if k > 0 && !(st.s > self.aero.stations[k - 1].s) {
                bad(
                    None,
                    "aero.stations",
                    format!("must be strictly increasing: station {} at {} m follows {} m", k + 1, st.s, self.aero.stations[k - 1].s),
                );
            }
            if !(st.offset[0].is_finite() && st.offset[1].is_finite()) || st.offset[0].hypot(st.offset[1]) > 0.2 * len {
                bad(
                    None,
                    "aero.offset",
                    format!("station {}: offset {:?} must be finite and within 20 % of the blade length", k + 1, st.offset),
                );
            }
        }
        for (k, pm) in self.point_masses.iter().enumerate() {
            let f = |name: &str| format!("point_mass[{k}].{name}");
            if !(pm.mass.is_finite() && pm.mass > 0.0) {
                bad(None, &f("mass"), format!("must be positive and finite, got {}", pm.mass));
            }
            if !(pm.s.is_finite() && pm.s >= 0.0 && pm.s <= len * (1.0 + 1e-12)) {
                bad(None, &f("s"), format!("must lie on the blade, 0 ≤ s ≤ {len} m, got {}", pm.s));
            }
            if !pm.offset.iter().all(|x| x.is_finite()) || pm.offset.norm() > 0.2 * len.max(0.0) {
                bad(None, &f("offset"), "must be finite and within 20 % of the blade length".into());
            }
            let i = pm.inertia;
            if !i.iter().all(|x| x.is_finite()) || (i - i.transpose()).norm() > 1e-12 * i.norm() {
                bad(None, &f("inertia"), "must be a finite symmetric tensor".into());
            } else {
                let e = nalgebra::SymmetricEigen::new(i).eigenvalues;
                let (a, b, cc) = (e[0], e[1], e[2]);
                let tol = 1e-12 * (a.abs() + b.abs() + cc.abs());
                if a < -tol || b < -tol || cc < -tol {
                    // a negative principal moment makes the mass matrix indefinite
                    bad(None, &f("inertia"), format!("principal moments must be non-negative, got {a}, {b}, {cc} kg·m²"));
                } else if a + b < cc - tol || b + cc < a - tol || a + cc < b - tol {
                    // no rigid body has these moments, but the mass matrix stays positive
                    // definite (its rotational block is the tensor itself): accepted, reported
                    warn.push(Violation {
                        station: None,
                        field: f("inertia"),
                        rule: format!("principal moments {a}, {b}, {cc} kg·m² break the triangle inequality of a rigid body (accepted: the mass matrix stays positive definite)"),
                    });
                }
            }
        }
        (v, warn)
    }
}
