//! McGeer's three-dimensional straight-legged walker with disk feet (Garcia
//! thesis chapter 5): its parameters, the preset and their validation.
//!
//! Two identical rigid straight legs hang from a rigid hip axle; their hips
//! are `h` apart. A point mass sits at the hip centre. Each foot is a disk of
//! radius R in its leg's sagittal plane, centred on the leg axis. The stance
//! disk rolls on the slope without slipping (nonholonomic). Optional: a
//! torsional hip spring and damper between the legs' pitches, and a steering
//! damper on the heading.
//!
//! The walker runs from its description: [`walker3d`] writes it (the stance
//! leg the root on its rolling disk, the swing leg on the axle, heelstrike
//! swapping the legs and mirroring left-right), and [`DescribedWalker3D`]
//! runs it on the multibody core.
//!
//! Frames (ground): x downhill, y to the walker's left, z the slope normal.
//! The stance leg is the right leg; its orientation is
//! Rz(psi) Rx(phi) R(-y, theta_st): heading psi about z, bank phi about the
//! turned x, pitch theta about -y so that theta > 0 puts the foot ahead of the
//! hip (the planar convention). The swing leg shares heading and bank and
//! pitches on the axle: Rz(psi) Rx(phi) R(-y, theta_sw).
//!
//! Section state (8): (psi, phi, theta_st, theta_sw, psi', phi', theta_st',
//! theta_sw'). Internal state (10): the same, then the stance disk centre's
//! position (x, y) along the slope, integrated from its rolling velocity for
//! energies and drawing (the dynamics do not depend on it).
//!
//! A step ends at heelstrike. The heelstrike is a plastic, no-slip impact of
//! the swing disk: the old stance foot leaves and the legs swap. The new state
//! is then mirrored left-right, so that the stance leg is again the right
//! leg: psi, phi and their rates change sign. One step plus the mirror is the
//! stride map, and a symmetric gait is its fixed point.
//!
//! [`walker3d`]: crate::models::described3d::walker3d
//! [`DescribedWalker3D`]: crate::models::described3d::DescribedWalker3D

#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::description::{MAX_MASS, MAX_REACH};
use crate::error::{CoreError, finite, non_negative, positive, slope as check_slope};
use crate::models::presets::{embedded, walker3d_from_toml};
use crate::multibody::C3;

/// One leg: mass, length, centre of mass and inertia about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg3D {
    pub mass: f64,
    pub length: f64,
    /// Distance of the centre of mass down the leg from its hip end.
    pub com: f64,
    /// Offset of the centre of mass ahead of the leg axis.
    pub com_forward: f64,
    /// Offset of the centre of mass away from the walker's midline.
    pub com_outward: f64,
    /// Inertia about the centre of mass in the RIGHT leg's frame (x forward,
    /// y along the axle to the left, z up the leg). The left leg has its mirror
    /// image diag(1, -1, 1) I diag(1, -1, 1).
    pub inertia: [C3; 3],
}

/// Parameters of the 3-D walker.
#[derive(Clone, Debug, PartialEq)]
pub struct Walker3DParams {
    pub slope: f64,
    pub gravity: f64,
    pub leg: Leg3D,
    pub hip_mass: f64,
    pub hip_spacing: f64,
    pub foot_radius: f64,
    pub hip_stiffness: f64,
    pub hip_damping: f64,
    pub steering_damping: f64,
}

impl Walker3DParams {
    /// McGeer's 3-D walker as `Walker3D.mcgeer()` builds it: the thesis's
    /// fig. 5.10 leg (its inertia from the figure's d and alpha parameters),
    /// hip spacing 0.15, feet of radius 0.3, slope 0.032, nondimensional (leg
    /// length = g = 1): the preset file `mcgeer_3d.toml`. For Rust users,
    /// the benchmarks and the instruction-count example.
    pub fn mcgeer() -> Self {
        embedded("mcgeer_3d", walker3d_from_toml).params
    }
}

/// The gait of [`Walker3DParams::mcgeer`] (section state: heading, bank,
/// stance and swing pitch, their rates), `Walker3D.mcgeer()`'s reference
/// gait, from the preset file.
pub fn mcgeer_gait() -> [f64; 8] {
    let gait = embedded("mcgeer_3d", walker3d_from_toml).gait;
    gait.as_deref()
        .and_then(|g| <[f64; 8]>::try_from(g).ok())
        .unwrap_or_else(|| unreachable!("mcgeer_3d.toml holds an 8-entry gait guess"))
}

impl Walker3DParams {
    /// Check the parameters, naming the one at fault: the slope in
    /// (-pi/2, pi/2); gravity and the leg's length positive; masses, the foot
    /// radius, stiffness and dampings not negative (the hip spacing may be:
    /// the legs crossed, so that continuation can pass through the planar
    /// walker at 0); the leg's inertia finite, symmetric, with no negative
    /// moment; the foot shorter than the leg; some mass, and some inertia of
    /// the swing leg about the hip axle; the limits of a description
    /// ([`MAX_MASS`], lengths within [`MAX_REACH`] leg lengths, gravity at
    /// most 1e6), named by the parameter rather than by the description's
    /// field.
    pub fn validate(&self) -> Result<(), CoreError> {
        let p = self;
        check_slope(p.slope)?;
        positive("gravity", p.gravity)?;
        let leg = p.leg;
        non_negative("leg.mass", leg.mass)?;
        positive("leg.length", leg.length)?;
        finite("leg.com", leg.com)?;
        finite("leg.com_forward", leg.com_forward)?;
        finite("leg.com_outward", leg.com_outward)?;
        for (r, row) in leg.inertia.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                finite("leg.inertia", *v)?;
                if (v - leg.inertia[c][r]).abs() > 1e-12 * (1.0 + v.abs()) {
                    return Err(CoreError::invalid("leg.inertia", "must be symmetric"));
                }
            }
            if row[r] < 0.0 {
                return Err(CoreError::invalid(
                    "leg.inertia",
                    "moments of inertia must not be negative",
                ));
            }
        }
        non_negative("hip_mass", p.hip_mass)?;
        finite("hip_spacing", p.hip_spacing)?;
        non_negative("foot_radius", p.foot_radius)?;
        non_negative("hip_stiffness", p.hip_stiffness)?;
        non_negative("hip_damping", p.hip_damping)?;
        non_negative("steering_damping", p.steering_damping)?;
        if p.foot_radius >= leg.length {
            return Err(CoreError::invalid(
                "foot_radius",
                format!(
                    "{} must be shorter than the leg ({})",
                    p.foot_radius, leg.length
                ),
            ));
        }
        for (name, m) in [("leg.mass", leg.mass), ("hip_mass", p.hip_mass)] {
            if m > MAX_MASS {
                return Err(CoreError::invalid(
                    name,
                    format!("must be at most {MAX_MASS:e}, got {m}"),
                ));
            }
        }
        // the description's vectors: the legs' centres of mass (the stance
        // leg's from its disk centre), the hips along the axle
        let reach = leg.length - p.foot_radius;
        let far = MAX_REACH * leg.length;
        for (name, v) in [
            ("leg.com", leg.com),
            ("leg.com", reach - leg.com),
            ("leg.com_forward", leg.com_forward),
            ("leg.com_outward", leg.com_outward),
            ("hip_spacing", p.hip_spacing),
        ] {
            if v.abs() > far {
                return Err(CoreError::invalid(
                    name,
                    format!(
                        "must lie within {MAX_REACH:e} leg lengths ({}), got {}",
                        leg.length,
                        if name == "leg.com" { leg.com } else { v }
                    ),
                ));
            }
        }
        if p.gravity > 1e6 {
            return Err(CoreError::invalid(
                "gravity",
                format!("must be at most 1e6 (a million g), got {}", p.gravity),
            ));
        }
        if !(2.0 * leg.mass + p.hip_mass > 0.0) {
            return Err(CoreError::invalid("mass", "the walker has no mass"));
        }
        let swing_inertia =
            leg.inertia[1][1] + leg.mass * (leg.com.powi(2) + leg.com_forward.powi(2));
        if !(swing_inertia > 0.0) {
            return Err(CoreError::invalid(
                "leg",
                "the swing leg has no inertia about the hip axle (not positive)",
            ));
        }
        Ok(())
    }
}
