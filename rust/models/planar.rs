//! The planar walkers' parameters: two identical legs of linked rigid
//! bodies (one segment, or thigh and shank joined by a knee with a
//! hyperextension stop), a hip point mass, round feet, an optional hip
//! spring and damper; the presets the Rust tests and benchmarks use (read
//! from the package's preset files, [`super::presets`]), and what a
//! heelstrike did.
//!
//! The walker itself is a description ([`described::planar`]) run by
//! [`DescribedWalker`], seen in Walker2D's coordinates by [`Walker2D`].
//! Coordinates are absolute angles from the slope normal (docs/conventions.md).
//!
//! [`described::planar`]: super::described::planar
//! [`DescribedWalker`]: super::described::DescribedWalker
//! [`Walker2D`]: super::walker2d::Walker2D

// `!(x > 0.0)` is meant: it rejects NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::error::{CoreError, non_negative, positive, slope as check_slope};
use crate::models::presets::{embedded, planar_from_toml};

/// One rigid segment of a leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub mass: f64,
    /// Radius of gyration about the centre of mass.
    pub gyration: f64,
    pub length: f64,
    /// Distance of the centre of mass from the proximal joint, along the segment.
    pub com: f64,
    /// Fore-aft offset of the centre of mass (along the forward normal).
    pub com_offset: f64,
}

impl Segment {
    fn validate(&self, name: &str) -> Result<(), CoreError> {
        non_negative(&format!("{name}.mass"), self.mass)?;
        non_negative(&format!("{name}.gyration"), self.gyration)?;
        positive(&format!("{name}.length"), self.length)?;
        crate::error::finite(&format!("{name}.com"), self.com)?;
        crate::error::finite(&format!("{name}.com_offset"), self.com_offset)?;
        Ok(())
    }
    fn inertia(&self) -> f64 {
        self.mass * self.gyration * self.gyration
    }
}

/// Parameters of a planar walker.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarParams {
    pub slope: f64,
    pub gravity: f64,
    pub hip_mass: f64,
    pub thigh: Segment,
    /// None: straight (one-segment) legs, `thigh` is the whole leg.
    pub shank: Option<Segment>,
    pub foot_radius: f64,
    pub foot_offset: f64,
    /// Relative angle shank - thigh at which the knee stop engages.
    pub knee_stop: f64,
    pub hip_stiffness: f64,
    pub hip_damping: f64,
    /// Hold both knees locked all step (kneed walkers only).
    pub lock_knees: bool,
    /// Heelstrike of a kneed walker: false holds both knees at their stops
    /// through the impact; true is the thesis's rule (its fig. 2.12): the
    /// new swing knee is free during the impact unless its stop has to push,
    /// so the new swing shank's angular momentum about the knee is
    /// conserved and the next step can start with that knee already
    /// flexing. The section state then carries the swing shank's rate.
    pub release_swing_knee: bool,
}

impl PlanarParams {
    /// Check the parameters (an error names the one at fault) and return
    /// the leg's shape: (the foot centre's distance down the last segment
    /// from its proximal joint, beta: the angle of the hip-to-foot-centre
    /// line from the thigh axis with the knee at its stop, the leg length).
    pub fn validate(&self) -> Result<(f64, f64, f64), CoreError> {
        check_slope(self.slope)?;
        positive("gravity", self.gravity)?;
        non_negative("hip_mass", self.hip_mass)?;
        non_negative("foot_radius", self.foot_radius)?;
        crate::error::finite("foot_offset", self.foot_offset)?;
        crate::error::finite("knee_stop", self.knee_stop)?;
        non_negative("hip_stiffness", self.hip_stiffness)?;
        non_negative("hip_damping", self.hip_damping)?;
        if self.knee_stop.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(CoreError::invalid(
                "knee_stop",
                format!("must lie in (-pi/2, pi/2), got {}", self.knee_stop),
            ));
        }
        let kneed = self.shank.is_some();
        self.thigh.validate(if kneed { "thigh" } else { "leg" })?;
        if let Some(s) = &self.shank {
            s.validate("shank")?;
        }
        let last = self.shank.unwrap_or(self.thigh);
        let lf = last.length - self.foot_radius;
        if lf < -1e-12 * last.length {
            return Err(CoreError::invalid(
                "foot_radius",
                format!(
                    "{} is longer than the {} ({}) that carries the foot",
                    self.foot_radius,
                    if kneed { "shank" } else { "leg" },
                    last.length
                ),
            ));
        }
        let (leg_d, leg_f) = if kneed {
            let (s0s, s0c) = self.knee_stop.sin_cos();
            (
                self.thigh.length + lf * s0c - self.foot_offset * s0s,
                lf * s0s + self.foot_offset * s0c,
            )
        } else {
            (lf, self.foot_offset)
        };
        if leg_d <= 0.0 {
            return Err(CoreError::invalid(
                "foot_offset",
                "the foot centre must lie below the hip along the leg (the hip would be below the ground)",
            ));
        }
        // the hip must stand above the ground when the leg is along the normal
        let hip_height = self.foot_radius + (leg_d * leg_d + leg_f * leg_f).sqrt();
        if !(hip_height > 0.0) {
            return Err(CoreError::invalid(
                "foot_offset",
                "puts the hip below the ground",
            ));
        }
        let total =
            self.hip_mass + 2.0 * (self.thigh.mass + self.shank.map(|s| s.mass).unwrap_or(0.0));
        if !(total > 0.0) {
            return Err(CoreError::invalid("mass", "the walker has no mass"));
        }
        // the swing leg must have inertia about the hip, the swing shank about the knee
        let swing_inertia = |s: &Segment, offset: f64| {
            s.inertia() + s.mass * ((offset + s.com).powi(2) + s.com_offset.powi(2))
        };
        if !(swing_inertia(&self.thigh, 0.0)
            + self
                .shank
                .map(|s| swing_inertia(&s, self.thigh.length))
                .unwrap_or(0.0)
            > 0.0)
        {
            return Err(CoreError::invalid(
                "inertia",
                "the swing leg has no inertia about the hip (not positive)",
            ));
        }
        if let Some(s) = &self.shank
            && !self.lock_knees
            && !(swing_inertia(s, 0.0) > 0.0)
        {
            return Err(CoreError::invalid(
                "shank",
                "the shank has no inertia about the knee (not positive)",
            ));
        }
        let leg_length = self.thigh.length + self.shank.map(|s| s.length).unwrap_or(0.0);
        Ok((lf, leg_f.atan2(leg_d), leg_length))
    }

    /// Goswami, Thuilot & Espiau's (1998) compass gait walker (SI units): legs
    /// of mass 5 with the centre of mass 0.5 from the hip and no inertia
    /// about it, hip mass 10, leg length 1, point feet, on slope `slope`
    /// (the preset file `compass_goswami.toml`).
    pub fn compass_goswami(slope: f64) -> Self {
        PlanarParams {
            slope,
            ..embedded("compass_goswami", planar_from_toml).params
        }
    }

    /// Garcia's physical kneed walker as `Walker2D.garcia_physical()` builds
    /// it (the "lowest-point" reading: bent knee stop, the foot centre offset
    /// forward; SI units, no hip mass): the preset file `garcia_physical.toml`.
    pub fn garcia_physical() -> Self {
        embedded("garcia_physical", planar_from_toml).params
    }

    /// McGeer's (1990) nominal kneed walker (l = g = 1), the preset file
    /// `mcgeer_kneed.toml`, with the foot-centre offset `foot_offset` (not
    /// printed in the paper; the Python preset documents the choice).
    pub fn mcgeer_kneed(foot_offset: f64) -> Self {
        PlanarParams {
            foot_offset,
            ..embedded("mcgeer_kneed", planar_from_toml).params
        }
    }
}

/// What a heelstrike did.
#[derive(Clone, Copy, Debug, Default)]
pub struct ImpactReport {
    /// Impulse on the new stance foot (along the slope, normal to it).
    pub impulse: [f64; 2],
    /// Impulsive torque at the old swing (new stance) knee holding it locked.
    pub stance_knee_impulse: f64,
    /// Impulsive torque at the old stance (new swing) knee holding it locked.
    pub swing_knee_impulse: f64,
    /// Normal velocity of the trailing foot's contact point just after (> 0: leaves).
    pub takeoff_speed: f64,
    pub kinetic_before: f64,
    pub kinetic_after: f64,
}
