//! A structural model of an elastic arm for simulation: it deflects under gravity and the
//! payload, independently of any identified model (it knows masses and stiffnesses; the
//! generalized model of [`crate::workflow::generalized`] knows neither).
//!
//! For each joint i (frame i−1, origin `o_{i−1}`, axis `z_{i−1}`), on the nominal chain:
//!
//! * the moment about `o_{i−1}` of everything outboard: `M_i = Σ_{j≥i} m_j·g·(c_j − o_{i−1}) ×
//!   (−ẑ) + (p_tool − o_{i−1}) × F + T` (link masses `m_j` at their centres of mass `c_j`, the
//!   load's force `F` and moment `T` at the tool, [`crate::io::data::Load`]);
//! * **joint torsion**: revolute joint i turns by `δθ_i = (z_{i−1}·M_i)/k_i` (torsional
//!   stiffness `k_i`, N·m/rad; 0 = rigid);
//! * **link bending**: link i bends as a small rotation of the outboard chain about its root
//!   `o_{i−1}`, `δφ_i = b_i·(M_i − (z_{i−1}·M_i)·z_{i−1})` (bending compliance `b_i`, rad/(N·m));
//! * both are the rotation error of frame i−1 (`εp, εs, εr` of `E_{i−1}`, in frame i−1), added to
//!   the arm's geometric errors; the pose is `fk_with_errors` (exact transforms). The moments use
//!   the nominal geometry: the deflection changes them by O(deflection/length), µm here.
//!
//! [`ElasticArm::ta40`] states the TA-40 defaults (the URDF has no `<inertial>`; these are
//! assumptions, like the geometry): rated payload 40 kg; link masses 30, 25, 15, 15, 5, 4 kg
//! with centres of mass at the middle of each link's segment between consecutive DH frame
//! origins; joint stiffness 1.2·10⁶, 6·10⁵, 4·10⁵, 1.5·10⁵, 1.5·10⁵, 8·10⁴ N·m/rad; bending
//! compliance 1.5·10⁻⁷ (turret), 3·10⁻⁷ (upper arm), 3·10⁻⁷, 5·10⁻⁷ (forearm), 7·10⁻⁷, 7·10⁻⁷
//! rad/(N·m).
//! With the rated payload at full horizontal reach that is ≈ 4 mm at the tool
//! ([`ElasticArm::tool_deflection`]).

use crate::io::data::{Load, GRAVITY};
use crate::Error;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use ta40_model::{ErrorComponent, ErrorId, ErrorModel, FixedVector, JointKind};

/// One link's mass and centre of mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkMass {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link's DH frame (m).
    pub com: [f64; 3],
}

/// The structural model (see the module documentation). Vectors have one entry per joint /
/// link, base to tip (link j moves with joint j and carries DH frame j).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticArm {
    /// Link masses and centres of mass.
    pub links: Vec<LinkMass>,
    /// Torsional stiffness of each revolute joint (N·m/rad; 0 = rigid).
    pub joint_stiffness: Vec<f64>,
    /// Bending compliance of each link about its root, perpendicular to its joint's axis
    /// (rad/(N·m); 0 = rigid).
    pub bending_compliance: Vec<f64>,
    /// The rated payload (kg): what `--payload 100` (percent) means.
    pub rated_payload: f64,
}

/// The root of link j (frame j−1's origin) in DH frame j: `(−a, −d·sin α, −d·cos α)`.
fn root_in_frame<R: ErrorModel>(j: usize) -> Vector3<f64> {
    let row = &R::dh()[j - 1];
    let (s, c) = row.alpha.sin_cos();
    // A prismatic joint's d varies; its nominal d⁰ is taken.
    Vector3::new(-row.a, -row.d * s, -row.d * c)
}

impl ElasticArm {
    /// The TA-40 defaults (assumed, see the module documentation), centres of mass at the
    /// segments' middles of `R`'s DH table. Errors unless `R` has 6 joints.
    pub fn ta40<R: ErrorModel>() -> Result<Self, Error> {
        Self::with_values::<R>(
            &[30.0, 25.0, 15.0, 15.0, 5.0, 4.0],
            &[1.2e6, 6e5, 4e5, 1.5e5, 1.5e5, 8e4],
            &[1.5e-7, 3e-7, 3e-7, 5e-7, 7e-7, 7e-7],
            40.0,
        )
    }

    /// Masses, stiffnesses and compliances per link, centres of mass at the middle of each
    /// link's segment between frame origins.
    pub fn with_values<R: ErrorModel>(
        masses: &[f64],
        stiffness: &[f64],
        compliance: &[f64],
        rated_payload: f64,
    ) -> Result<Self, Error> {
        let n = R::DH_ROWS;
        if masses.len() != n || stiffness.len() != n || compliance.len() != n {
            return Err(Error::invalid(
                "elastic arm",
                format!(
                    "{} has {n} links; give {n} masses, stiffnesses and compliances",
                    R::NAME
                ),
            ));
        }
        let arm = ElasticArm {
            links: (1..=n)
                .map(|j| LinkMass {
                    mass: masses[j - 1],
                    com: (root_in_frame::<R>(j) / 2.0).into(),
                })
                .collect(),
            joint_stiffness: stiffness.to_vec(),
            bending_compliance: compliance.to_vec(),
            rated_payload,
        };
        arm.check::<R>()?;
        Ok(arm)
    }

    /// The defaults for `R`: [`Self::ta40`] for a 6-joint arm, else 10 kg per link, joints of
    /// 2·10⁵ N·m/rad, links of 5·10⁻⁷ rad/(N·m) and a 20 kg rated payload; the masses and
    /// centres of mass are the URDF's `<inertial>` ones when it has any
    /// ([`super::inertial::link_masses`]).
    pub fn default_for<R: ErrorModel>() -> Result<Self, Error> {
        let n = R::DH_ROWS;
        let mut arm = if n == 6 {
            Self::ta40::<R>()?
        } else {
            Self::with_values::<R>(&vec![10.0; n], &vec![2e5; n], &vec![5e-7; n], 20.0)?
        };
        if let Some(links) = super::inertial::link_masses::<R>()? {
            arm.links = links;
        }
        arm.check::<R>()?;
        Ok(arm)
    }

    /// Checks lengths and values (finite, ≥ 0) and that `R` has the base errors that joint 1's
    /// deflection needs.
    pub fn check<R: ErrorModel>(&self) -> Result<(), Error> {
        let n = R::DH_ROWS;
        if self.links.len() != n
            || self.joint_stiffness.len() != n
            || self.bending_compliance.len() != n
        {
            return Err(Error::invalid(
                "elastic arm",
                format!("needs {n} entries per list"),
            ));
        }
        let values = self
            .links
            .iter()
            .flat_map(|l| std::iter::once(l.mass).chain(l.com))
            .chain(self.joint_stiffness.iter().copied())
            .chain(self.bending_compliance.iter().copied())
            .chain([self.rated_payload]);
        for v in values {
            if !v.is_finite() {
                return Err(Error::invalid("elastic arm", format!("{v} is not finite")));
            }
        }
        let negative = self.links.iter().any(|l| l.mass < 0.0)
            || self.joint_stiffness.iter().any(|&k| k < 0.0)
            || self.bending_compliance.iter().any(|&b| b < 0.0)
            || self.rated_payload < 0.0;
        if negative {
            return Err(Error::invalid(
                "elastic arm",
                "masses, stiffnesses and compliances must be ≥ 0",
            ));
        }
        if !R::BASE_ERRORS {
            return Err(Error::invalid(
                "elastic arm",
                format!(
                    "{} is compiled relative to its base: joint 1's deflection has no error term",
                    R::NAME
                ),
            ));
        }
        Ok(())
    }

    /// The elastic part of the full error vector at `q` under `load` (see the module
    /// documentation).
    pub fn deflection<R: ErrorModel>(&self, q: &R::Joints, load: Option<&Load>) -> R::Errors {
        let n = R::DH_ROWS;
        let frames = R::frames(q);
        let frames = frames.as_ref();
        let tool = R::fk(q).translation.vector;
        let (force, moment) = load.map(Load::force_moment).unwrap_or_default();
        let coms: Vec<Vector3<f64>> = (1..=n)
            .map(|j| frames[j] * nalgebra::Point3::from(Vector3::from(self.links[j - 1].com)))
            .map(|p| p.coords)
            .collect();
        let down = Vector3::new(0.0, 0.0, -GRAVITY);
        let mut eps = R::Errors::zeros();
        for i in 1..=n {
            let f = &frames[i - 1];
            let o = f.translation.vector;
            let z = f.rotation * Vector3::z();
            let mut m = (tool - o).cross(&force) + moment;
            for j in i..=n {
                m += (coms[j - 1] - o).cross(&(down * self.links[j - 1].mass));
            }
            let along = z.dot(&m);
            let mut w = (m - z * along) * self.bending_compliance[i - 1];
            let k = self.joint_stiffness[i - 1];
            if R::dh()[i - 1].kind == JointKind::Revolute && k > 0.0 {
                w += z * (along / k);
            }
            let local = f.rotation.inverse() * w;
            for (c, v) in [
                (ErrorComponent::P, local.x),
                (ErrorComponent::S, local.y),
                (ErrorComponent::R, local.z),
            ] {
                if let Some(idx) = ErrorId::new((i - 1) as u16, c).index(R::BASE_ERRORS) {
                    eps.as_mut()[idx] += v;
                }
            }
        }
        eps
    }

    /// `‖p_tool(elastic) − p_tool(rigid)‖` at `q` under `load`, with no geometric errors (m).
    pub fn tool_deflection<R: ErrorModel>(&self, q: &R::Joints, load: Option<&Load>) -> f64 {
        let rigid = R::fk(q).translation.vector;
        let bent = R::fk_with_errors(q, &self.deflection::<R>(q, load))
            .translation
            .vector;
        (bent - rigid).norm()
    }
}
