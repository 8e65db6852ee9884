//! Numeric literals of the emitted code, shared by the FK/error-model emitters ([`crate::expand`])
//! and the IK emitters ([`crate::ik`]).

/// An `f64` literal that round-trips exactly.
pub fn lit(v: f64) -> proc_macro2::Literal {
    proc_macro2::Literal::f64_suffixed(v)
}

/// Cosine and sine with exact 0/±1 at multiples of 90°, so dead terms fold away.
pub fn exact_cos_sin(angle: f64) -> (f64, f64) {
    let snap = |v: f64| {
        if v.abs() < 1e-15 {
            0.0
        } else if (v - 1.0).abs() < 1e-15 {
            1.0
        } else if (v + 1.0).abs() < 1e-15 {
            -1.0
        } else {
            v
        }
    };
    (snap(angle.cos()), snap(angle.sin()))
}
