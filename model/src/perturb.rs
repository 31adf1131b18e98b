//! A perturbed copy of a [`Robot`]: the same geometry and joints, other mass
//! properties — the physical robot as it may really be, while the planner keeps
//! the nominal one.
//!
//! Per link (the torso and the six moving links of each leg): the mass times a
//! scale, the centre of mass moved by an offset in the link's own frame, and the
//! inertia tensor about the centre of mass times the mass scale (the same shape,
//! heavier) and times an inertia scale (the shape itself is uncertain: the URDF's
//! tensors are solid-box guesses). Geometry, joint axes, limits and the soles are
//! unchanged, so kinematics (and every prediction made from it) are the nominal
//! robot's.
//!
//! ```
//! use biped_model::Robot;
//! use biped_model::perturb::{LinkPerturbation, RobotPerturbation, perturbed};
//! let nominal = Robot::thesis();
//! let mut p = RobotPerturbation::default();
//! p.torso.mass_scale = 1.1;
//! let heavier = perturbed(&nominal, &p)?;
//! assert!((heavier.torso.mass - 1.1 * nominal.torso.mass).abs() < 1e-12);
//! // No change at all: an exact copy.
//! let same = perturbed(&nominal, &RobotPerturbation::default())?;
//! assert_eq!(same.torso, nominal.torso);
//! # Ok::<(), biped_model::ModelError>(())
//! ```

use crate::{LinkInertial, ModelError, Robot};
use nalgebra::Vector3;

/// How one link differs from the nominal one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkPerturbation {
    /// Mass over the nominal mass (the inertia tensor scales with it), > 0.
    pub mass_scale: f64,
    /// Centre-of-mass offset in the link frame, m.
    pub com_offset_m: Vector3<f64>,
    /// Further scale of the inertia tensor (the shape's error), > 0.
    pub inertia_scale: f64,
}

impl Default for LinkPerturbation {
    /// No change.
    fn default() -> Self {
        LinkPerturbation { mass_scale: 1.0, com_offset_m: Vector3::zeros(), inertia_scale: 1.0 }
    }
}

/// How the whole robot differs: the torso and each leg's six links (thesis
/// order: the link moved by hip roll, hip yaw, hip pitch, knee, ankle pitch,
/// ankle roll), left leg first.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotPerturbation {
    /// The torso (upper body).
    pub torso: LinkPerturbation,
    /// The leg links, `[left, right][joint index]`.
    pub legs: [[LinkPerturbation; 6]; 2],
}

fn apply(link: &mut LinkInertial, p: &LinkPerturbation) -> Result<(), ModelError> {
    let bad = |field: &str, value: f64| ModelError::InvalidValue {
        element: format!("perturbation of link `{}`", link.name),
        field: field.to_string(),
        value,
        expected: "a finite scale > 0",
    };
    if !(p.mass_scale.is_finite() && p.mass_scale > 0.0) {
        return Err(bad("mass_scale", p.mass_scale));
    }
    if !(p.inertia_scale.is_finite() && p.inertia_scale > 0.0) {
        return Err(bad("inertia_scale", p.inertia_scale));
    }
    if let Some(x) = p.com_offset_m.iter().find(|x| !x.is_finite()) {
        return Err(ModelError::InvalidValue {
            element: format!("perturbation of link `{}`", link.name),
            field: "com_offset_m".into(),
            value: *x,
            expected: "a finite offset (m)",
        });
    }
    link.mass *= p.mass_scale;
    link.com += p.com_offset_m;
    link.inertia *= p.mass_scale * p.inertia_scale;
    Ok(())
}

/// A copy of `robot` with the mass properties of `p`; `Err` for a scale that is
/// not finite and positive or an offset that is not finite (naming the link).
pub fn perturbed(robot: &Robot, p: &RobotPerturbation) -> Result<Robot, ModelError> {
    let mut out = robot.clone();
    apply(&mut out.torso, &p.torso)?;
    for (leg, lp) in out.legs_mut().iter_mut().zip(&p.legs) {
        for (link, q) in leg.links.iter_mut().zip(lp) {
            apply(link, q)?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LegJoints, Side};

    #[test]
    fn mass_com_and_inertia_change_as_asked_and_nothing_else() {
        let nominal = Robot::thesis();
        let mut p = RobotPerturbation::default();
        p.legs[1][3] =
            LinkPerturbation { mass_scale: 1.2, com_offset_m: Vector3::new(0.001, -0.002, 0.003), inertia_scale: 0.5 };
        let r = perturbed(&nominal, &p).unwrap();
        let (a, b) = (&nominal.leg(Side::Right).links[3], &r.leg(Side::Right).links[3]);
        assert!((b.mass - 1.2 * a.mass).abs() < 1e-15);
        assert!((b.com - a.com - Vector3::new(0.001, -0.002, 0.003)).norm() < 1e-15);
        assert!((b.inertia - a.inertia * 0.6).norm() < 1e-15);
        // Everything else as before: the other links, the geometry.
        assert_eq!(r.torso, nominal.torso);
        assert_eq!(r.leg(Side::Left).links, nominal.leg(Side::Left).links);
        assert_eq!(r.leg(Side::Right).links[2], nominal.leg(Side::Right).links[2]);
        assert_eq!(r.leg(Side::Right).joints, nominal.leg(Side::Right).joints);
        let q = LegJoints::new(0.1, 0.0, -0.3, 0.6, -0.3, -0.1);
        assert_eq!(r.leg(Side::Right).bbks_from_foot(&q), nominal.leg(Side::Right).bbks_from_foot(&q));
        // The whole-robot mass moved by exactly the link's change.
        assert!((r.total_mass() - nominal.total_mass() - 0.2 * a.mass).abs() < 1e-12);
    }

    #[test]
    fn bad_scales_name_the_link() {
        let mut p = RobotPerturbation::default();
        p.torso.mass_scale = 0.0;
        let e = perturbed(&Robot::thesis(), &p).unwrap_err().to_string();
        assert!(e.contains("torso") && e.contains("mass_scale"), "{e}");
        let mut p = RobotPerturbation::default();
        p.legs[0][0].com_offset_m.x = f64::NAN;
        assert!(perturbed(&Robot::thesis(), &p).unwrap_err().to_string().contains("com_offset_m"));
    }
}
