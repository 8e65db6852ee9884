//! The IK families of a 6R arm (IK-Geo's classification by special axis pairs) and the constants
//! of the closed-form solver of the UR-type family. The model compiler classifies the DH table
//! at compile time (`ta40-codegen`'s `ik::classify`) and emits the family and, when the family
//! has a generated solver, its `const` parameters; the runtime solvers live in `ta40_model::ik`.

use crate::pieper::Rigid;

/// Which special axes a 6R arm has, in the order the classification tests them (the first that
/// holds names the family). Axes are numbered 1–6 (joint i turns about DH `z_{i−1}`); only
/// consecutive axes are compared (any other pair's relation changes with the joints between).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkFamily {
    /// Axes 4, 5, 6 meet in one point (Pieper; closed form, generated).
    SphericalWristEnd,
    /// Axes 1, 2, 3 meet in one point (closed form: Pieper on the chain read backwards; generated).
    SphericalWristStart,
    /// Axes 2, 3, 4 parallel and axes 5, 6 intersecting (UR3/5/10/16 type; closed form, generated).
    ThreeParallelUr,
    /// Three consecutive parallel axes in another arrangement (closed form not yet generated; the
    /// 1D search when axes 4, 5 or 2, 3 intersect, else the general-6R elimination when the
    /// parallel axes are 2–4 or 3–5 and no other pair is special; axes 1–3 or 4–6 parallel
    /// degenerate the elimination and stay numerical).
    ThreeParallel,
    /// Two consecutive parallel axes (IK-Geo: a 1D search; generated when axes 4, 5 or 2, 3
    /// intersect, else, as the only special pair, the general-6R elimination — on the chain
    /// read backwards for the pair 1, 2).
    TwoParallel,
    /// Two consecutive intersecting axes (IK-Geo: a 1D search; generated when the pair is 4, 5
    /// or 2, 3, else, as the only special pair, the general-6R elimination — on the chain read
    /// backwards for the pair 1, 2).
    TwoIntersecting,
    /// No special axes (IK-Geo would need a 2D search): generated as the complete algebraic
    /// solver, Raghavan–Roth elimination as Manocha & Canny (1994) compute it (a 24×24
    /// companion eigenproblem; up to 16 solutions; `ta40_model::ik::general6r`).
    General,
    /// Not a 6R arm (fewer or more joints, or a prismatic joint): no analytic family.
    NotSixR,
}

impl IkFamily {
    /// A short name (the generated docs and reports).
    pub const fn name(self) -> &'static str {
        match self {
            IkFamily::SphericalWristEnd => "spherical wrist at the end",
            IkFamily::SphericalWristStart => "spherical wrist at the start",
            IkFamily::ThreeParallelUr => "three parallel axes + two intersecting (UR type)",
            IkFamily::ThreeParallel => "three parallel axes",
            IkFamily::TwoParallel => "two parallel axes",
            IkFamily::TwoIntersecting => "two intersecting axes",
            IkFamily::General => "general 6R",
            IkFamily::NotSixR => "none (not a 6R arm)",
        }
    }

    /// Whether the family is solved in closed form (given a generated solver).
    pub const fn closed_form(self) -> bool {
        matches!(
            self,
            IkFamily::SphericalWristEnd
                | IkFamily::SphericalWristStart
                | IkFamily::ThreeParallelUr
                | IkFamily::ThreeParallel
        )
    }
}

/// The constants of the closed-form IK of a 6R arm whose axes 2, 3, 4 are parallel
/// (`sin α2 = sin α3 = 0`) and whose axes 5 and 6 meet (`a5 = 0`, `sin α5 ≠ 0`), as the compiler
/// decides them from the DH table (see `ta40_model`'s `three_parallel` solver for the method).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeParallelParams {
    /// θ⁰_i: `q_i = θ_i − θ⁰_i`.
    pub theta0: [f64; 6],
    /// d_i (m).
    pub d: [f64; 6],
    /// a_i (m); `a5 = 0`.
    pub a: [f64; 6],
    /// cos α_i, exact 0 and ±1 at multiples of 90°; `cos α2, cos α3 = ±1`.
    pub ca: [f64; 6],
    /// sin α_i, exact 0 and ±1 at multiples of 90°; `sin α2 = sin α3 = 0`.
    pub sa: [f64; 6],
    /// `cos β`, `sin β` with `β = α2 + α3 + α4` (frame 4 relative to frame 1 is `Rz(φ)·Rx(β)`).
    pub cb: f64,
    /// See [`Self::cb`].
    pub sb: f64,
    /// Height of the intersection of axes 5 and 6 along axis 2 in frame 1:
    /// `d2 + cα2·d3 + cα2·cα3·d4 + cos β·d5` (constant: joints 2–4 move in planes normal to it).
    pub h: f64,
    /// The intersection of axes 5 and 6 (origin of DH frame 5) in frame 6: `Rx(−α6)·(−a6, 0, −d6)`.
    pub wrist_in_6: [f64; 3],
    /// `B⁻¹`.
    pub base_inv: Rigid,
    /// Whether B is the identity.
    pub base_identity: bool,
    /// `T_tool⁻¹`.
    pub tool_inv: Rigid,
    /// Whether T_tool is the identity.
    pub tool_identity: bool,
    /// Largest accepted position residual of a solution (m; orientation: this over the arm's
    /// characteristic length, rad). Also the slack of the reach tests.
    pub tolerance: f64,
    /// The arm's characteristic length (m): the largest |a_i|, |d_i|.
    pub length: f64,
}

/// The constants of the 1D-search IK of a 6R arm whose axes 4 and 5 intersect (`a4 = 0`,
/// `sin α4 ≠ 0`) but whose wrist is not spherical (axis 6 misses the intersection: an offset
/// wrist, or any two-parallel / two-intersecting arm with that pair), as the compiler decides
/// them (see `ta40_model`'s `search1d` solver for the method: Elias & Wen's IK-Geo 1D search).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search1dParams {
    /// DH constants of joints 1–6, `B⁻¹`, `T_tool⁻¹`, Pieper's case of the position sub-problem
    /// of joints 1–3 (its `wrist_in_6` is unused) and the accepted position residual (m).
    pub arm: crate::pieper::PieperParams,
    /// The intersection of axes 4 and 5 (origin of DH frame 4) in DH frame 5:
    /// `Rx(−α5)·(−a5, 0, −d5)`.
    pub wrist_in_5: [f64; 3],
    /// Samples of θ6 over one turn for the sign changes of the residual.
    pub samples: usize,
}
