//! Symbolic frames: the DH chain `B·A_1⋯A_n·T_tool` unrolled into `let` statements (each
//! `A_i` with its constant `K_i` when the row has one).

use super::symbolic::{lit, Emitter, Lin};
use crate::dh::{DhJoint, JointKind};
use nalgebra::Isometry3;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// A frame's world pose as symbolic values: rotation columns x, y, z and origin p.
#[derive(Debug, Clone)]
pub struct SymFrame {
    /// Rotation columns x, y, z.
    pub cols: [[Lin; 3]; 3],
    /// Origin.
    pub p: [Lin; 3],
}

pub use crate::literal::exact_cos_sin;

impl SymFrame {
    /// A constant frame.
    pub fn constant(t: &Isometry3<f64>) -> SymFrame {
        let m = t.rotation.to_rotation_matrix();
        let m = m.matrix();
        // Entries within 1e-15 of 0 or ±1 are rounding of an exact value (e.g. sin(π) = 1.2e-16
        // from rpy = 3.141592653589793): fold them so dead terms drop.
        let c = |v: f64| {
            Lin::constant(if v.abs() < 1e-15 {
                0.0
            } else if (v.abs() - 1.0).abs() < 1e-15 {
                v.signum()
            } else {
                v
            })
        };
        SymFrame {
            cols: [0, 1, 2].map(|j| [0, 1, 2].map(|i| c(m[(i, j)]))),
            p: [0, 1, 2].map(|i| c(t.translation.vector[i])),
        }
    }

    /// `self · Rz(θ)` given cos θ and sin θ.
    fn rot_z(&self, e: &mut Emitter, c: &Lin, s: &Lin) -> SymFrame {
        let [x, y, z] = &self.cols;
        let nx = [0, 1, 2].map(|i| e.bind(x[i].mul(c).add(&y[i].mul(s)), "r"));
        let ny = [0, 1, 2].map(|i| e.bind(y[i].mul(c).sub(&x[i].mul(s)), "r"));
        SymFrame {
            cols: [nx, ny, z.clone()],
            p: self.p.clone(),
        }
    }

    /// `self · Rx(α)` given exact cos α and sin α.
    fn rot_x(&self, e: &mut Emitter, c: f64, s: f64) -> SymFrame {
        let [x, y, z] = &self.cols;
        let ny = [0, 1, 2].map(|i| e.bind(y[i].scale(c).add(&z[i].scale(s)), "r"));
        let nz = [0, 1, 2].map(|i| e.bind(z[i].scale(c).sub(&y[i].scale(s)), "r"));
        SymFrame {
            cols: [x.clone(), ny, nz],
            p: self.p.clone(),
        }
    }

    /// `self · Trans(v)` for a body-frame offset `v` (components symbolic).
    fn translate(&self, e: &mut Emitter, v: &[Lin; 3]) -> SymFrame {
        let p = [0, 1, 2].map(|i| {
            let mut acc = self.p[i].clone();
            for (j, vj) in v.iter().enumerate() {
                acc = acc.add(&self.cols[j][i].mul(vj));
            }
            e.bind(acc, "p")
        });
        SymFrame {
            cols: self.cols.clone(),
            p,
        }
    }

    /// `self · A_i(q_i)` (Eq. 2.3.2), `q` naming the local that holds q_i; a row with a
    /// constant `K_i` ([`DhJoint::post`], a snapped nearly parallel pair) ends with `· K_i`.
    pub fn dh_step(&self, e: &mut Emitter, j: &DhJoint, q: &str, index: usize) -> SymFrame {
        let (c, s) = match j.kind {
            JointKind::Revolute => {
                let (sn, cn) = (format!("s{}", index + 1), format!("c{}", index + 1));
                let (si, ci, qi) = (ident(&sn), ident(&cn), ident(q));
                let arg = if j.theta == 0.0 {
                    quote!(#qi)
                } else {
                    let t = lit(j.theta);
                    quote!((#qi + #t))
                };
                if !e.batch_sincos {
                    e.push(quote!(let (#si, #ci) = ::ta40_model::__private::sin_cos(#arg);));
                }
                (Lin::var(&cn), Lin::var(&sn))
            }
            JointKind::Prismatic => {
                let (c, s) = exact_cos_sin(j.theta);
                (Lin::constant(c), Lin::constant(s))
            }
        };
        let f = self.rot_z(e, &c, &s);
        let d = match j.kind {
            JointKind::Revolute => Lin::constant(j.d),
            JointKind::Prismatic => Lin::var(q).add(&Lin::constant(j.d)),
        };
        let f = f.translate(e, &[Lin::constant(j.a), Lin::constant(0.0), d]);
        let (ca, sa) = exact_cos_sin(j.alpha);
        let f = f.rot_x(e, ca, sa);
        match &j.post {
            Some(k) => f.then_const(e, k),
            None => f,
        }
    }

    /// `self · T` for a constant transform.
    pub fn then_const(&self, e: &mut Emitter, t: &Isometry3<f64>) -> SymFrame {
        self.then(e, &SymFrame::constant(t))
    }

    /// `self · other`.
    pub fn then(&self, e: &mut Emitter, o: &SymFrame) -> SymFrame {
        let f = self.translate(e, &o.p);
        let cols = [0, 1, 2].map(|j| {
            [0, 1, 2].map(|i| {
                let mut acc = Lin::constant(0.0);
                for k in 0..3 {
                    acc = acc.add(&self.cols[k][i].mul(&o.cols[j][k]));
                }
                e.bind(acc, "r")
            })
        });
        SymFrame { cols, p: f.p }
    }

    /// `::ta40_model::__private::pose_from_columns(x, y, z, p)`.
    pub fn to_isometry(&self) -> TokenStream {
        let col = |c: &[Lin; 3]| {
            let v = c.iter().map(Lin::to_tokens);
            quote!([#(#v),*])
        };
        let [x, y, z] = &self.cols;
        let (x, y, z, p) = (col(x), col(y), col(z), col(&self.p));
        quote!(::ta40_model::__private::pose_from_columns(#x, #y, #z, #p))
    }

    /// `::ta40_model::nalgebra::Matrix4::new(…)`: the homogeneous transform `[R p; 0 1]`.
    pub fn to_homogeneous(&self) -> TokenStream {
        let [x, y, z] = &self.cols;
        let rows = (0..3).map(|i| {
            let (a, b, c, d) = (
                x[i].to_tokens(),
                y[i].to_tokens(),
                z[i].to_tokens(),
                self.p[i].to_tokens(),
            );
            quote!(#a, #b, #c, #d,)
        });
        quote!(::ta40_model::nalgebra::Matrix4::new(#(#rows)* 0.0f64, 0.0f64, 0.0f64, 1.0f64))
    }
}

/// An identifier at the call site.
pub fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// The whole chain: statements plus the symbolic world pose of every DH frame 0…n and the tool.
pub struct ChainCode {
    /// The statements computed along the way.
    pub emitter: Emitter,
    /// World frames 0…n (when asked for).
    pub frames: Vec<SymFrame>,
    /// The tool frame.
    pub tool: SymFrame,
}

/// Binds row r's value to `q{r+1}`: an independent row reads the next entry of `q` (the
/// independent joints), a coupled row is `m·q_leader + o` (`<mimic>`), after all reads. With
/// [`Emitter::batch_sincos`], then binds `s{r+1}`, `c{r+1}` of every revolute row with one
/// `sin_cos_array_fma` call (four angles per AVX2 register, within 1 ulp of `libm::sincos`).
///
/// The batched copy first reads `q` with scalar loads (`load_scalars`): the kernel's lanes are
/// then assembled in registers instead of by one 256-bit load that stalls when the caller has
/// just written an entry of `q`.
pub fn q_lets(e: &mut Emitter, model: &crate::dh::DhModel) {
    if e.batch_sincos {
        e.push(quote!(let q = &::ta40_model::__private::load_scalars(q);));
    }
    let mut next = 0usize;
    for (r, j) in model.joints.iter().enumerate() {
        if j.mimic.is_none() {
            let qi = ident(&format!("q{}", r + 1));
            e.push(quote!(let #qi: f64 = q[#next];));
            next += 1;
        }
    }
    for (r, j) in model.joints.iter().enumerate() {
        if let Some(m) = &j.mimic {
            let qi = ident(&format!("q{}", r + 1));
            let ql = ident(&format!("q{}", m.leader + 1));
            let (mul, off) = (lit(m.multiplier), lit(m.offset));
            e.push(quote!(let #qi: f64 = #mul * #ql + #off;));
        }
    }
    if e.batch_sincos {
        let (mut sines, mut cosines, mut args) = (Vec::new(), Vec::new(), Vec::new());
        for (r, j) in model.joints.iter().enumerate() {
            if j.kind == JointKind::Revolute {
                let qi = ident(&format!("q{}", r + 1));
                sines.push(ident(&format!("s{}", r + 1)));
                cosines.push(ident(&format!("c{}", r + 1)));
                args.push(if j.theta == 0.0 {
                    quote!(#qi)
                } else {
                    let t = lit(j.theta);
                    quote!(#qi + #t)
                });
            }
        }
        if !args.is_empty() {
            e.push(quote!(
                let ([#(#sines),*], [#(#cosines),*]) =
                    ::ta40_model::__private::sin_cos_array_fma([#(#args),*]);
            ));
        }
    }
}

/// Unrolls `B·A_1⋯A_n·T_tool`; joint values are read from `q` ([`q_lets`]); `batch_sincos`
/// as [`Emitter::batch_sincos`].
pub fn unroll(model: &crate::dh::DhModel, with_frames: bool, batch_sincos: bool) -> ChainCode {
    let mut e = Emitter::new("");
    e.batch_sincos = batch_sincos;
    q_lets(&mut e, model);
    let mut f = SymFrame::constant(&model.base);
    let mut frames = vec![f.clone()];
    for (i, j) in model.joints.iter().enumerate() {
        f = f.dh_step(&mut e, j, &format!("q{}", i + 1), i);
        if with_frames {
            frames.push(f.clone());
        }
    }
    let tool = f.then_const(&mut e, &model.tool);
    ChainCode {
        emitter: e,
        frames,
        tool,
    }
}
