//! The constants of the analytic IK of a 6R arm with a spherical wrist (Pieper's method): the
//! model compiler decides them from the DH table at compile time and emits them as a `const`;
//! the runtime solver (`ta40_model`'s generated `ik_all`) reads them, so they fold into the code.

use nalgebra::Isometry3;

/// Which of Pieper's cases the first two axes put the arm in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PieperCase {
    /// `a1 ≠ 0` and `sin α1 ≠ 0`: θ3 from a quartic.
    General,
    /// `a1 = 0`: θ3 from `‖p′‖²` (PUMA 560, Stanford-like shoulders).
    A1Zero,
    /// `sin α1 = 0`: θ3 from the height of the wrist centre.
    SinAlpha1Zero,
}

impl PieperCase {
    /// How θ3 is found, in words (the generated docs).
    pub const fn explanation(self) -> &'static str {
        match self {
            PieperCase::General => "a1 ≠ 0 and sin α1 ≠ 0: θ3 from Pieper's quartic in tan(θ3/2)",
            PieperCase::A1Zero => "a1 = 0: θ3 from the wrist centre's distance (a quadratic)",
            PieperCase::SinAlpha1Zero => {
                "sin α1 = 0: θ3 from the wrist centre's height (a quadratic)"
            }
        }
    }
}

/// A rigid transform as a row-major rotation and a translation (a `const`-friendly isometry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigid {
    /// Rotation, row-major.
    pub r: [[f64; 3]; 3],
    /// Translation.
    pub p: [f64; 3],
}

impl Rigid {
    /// The identity.
    pub const IDENTITY: Rigid = Rigid {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        p: [0.0; 3],
    };

    /// The same transform as an isometry's.
    pub fn from_isometry(t: &Isometry3<f64>) -> Rigid {
        let m = t.rotation.to_rotation_matrix();
        let m = m.matrix();
        Rigid {
            r: [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)])),
            p: [0, 1, 2].map(|i| t.translation.vector[i]),
        }
    }

    /// `self · o`.
    #[inline(always)]
    pub fn then(&self, o: &Rigid) -> Rigid {
        let mut r = [[0.0; 3]; 3];
        let mut p = self.p;
        for (i, row) in r.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = self.r[i][0] * o.r[0][j] + self.r[i][1] * o.r[1][j] + self.r[i][2] * o.r[2][j];
            }
            p[i] += self.r[i][0] * o.p[0] + self.r[i][1] * o.p[1] + self.r[i][2] * o.p[2];
        }
        Rigid { r, p }
    }
}

/// The constants of one arm's analytic IK (DH joints 1…6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PieperParams {
    /// Pieper's case of the first two axes.
    pub case: PieperCase,
    /// θ⁰_i: `q_i = θ_i − θ⁰_i`.
    pub theta0: [f64; 6],
    /// d_i (m).
    pub d: [f64; 6],
    /// a_i (m).
    pub a: [f64; 6],
    /// cos α_i, exact 0 and ±1 at multiples of 90°.
    pub ca: [f64; 6],
    /// sin α_i, exact 0 and ±1 at multiples of 90°.
    pub sa: [f64; 6],
    /// `cos α4 = cos α5 = 0`: the two wrist solutions differ by (π, −θ5, π).
    pub orthogonal_wrist: bool,
    /// `B⁻¹`.
    pub base_inv: Rigid,
    /// Whether B is the identity.
    pub base_identity: bool,
    /// `T_tool⁻¹`.
    pub tool_inv: Rigid,
    /// Whether T_tool is the identity.
    pub tool_identity: bool,
    /// The wrist centre in DH frame 6, `Rx(−α6)·(−a6, 0, −d6)`.
    pub wrist_in_6: [f64; 3],
    /// Largest accepted wrist-centre residual of an arm solution (m).
    pub tolerance: f64,
}
