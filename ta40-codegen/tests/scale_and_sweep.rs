//! Nearly parallel / anti-parallel consecutive axes from exactly parallel
//! to 1e-3 rad (tilted in and out of the plane of the two axes), nearly intersecting skew axes,
//! arms scaled by 3e5 and 1e-9 or placed 1e6 m away, and chains with more joints than the fixed
//! 30 configurations could prove.

mod common;
use common::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// A 4R arm whose axes 2 and 3 are related by `rpy3` (axis 3's joint origin), 0.4 m apart along
/// x_2: `rpy3 = (0, β, 0)` tilts axis 3 in the plane of the two axes, `(β, 0, 0)` out of it.
fn arm(rpy3: [f64; 3], xyz3: [f64; 3]) -> String {
    let j = |name: &str, parent: &str, child: &str, xyz: [f64; 3], rpy: [f64; 3]| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
    <origin xyz="{:?} {:?} {:?}" rpy="{:?} {:?} {:?}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
"#,
            xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
        )
    };
    format!(
        r#"<robot name="sweep"><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="tool"/>
{}{}{}{}<joint name="t" type="fixed"><parent link="l4"/><child link="tool"/><origin xyz="0.05 0.02 0.15"/></joint></robot>"#,
        j("j1", "base", "l1", [0.0, 0.0, 0.3], [0.0; 3]),
        j("j2", "l1", "l2", [0.1, 0.0, 0.2], [FRAC_PI_2, 0.0, 0.0]),
        j("j3", "l2", "l3", xyz3, rpy3),
        j("j4", "l3", "l4", [0.3, 0.05, 0.1], [0.0, 1.1, 0.3]),
    )
}

/// Compiles; the model (DH table with the rows' `K_i`) equals the independent URDF chain to
/// 1e-10 m / rad, and both counts equal the independent rank.
fn exact_and_counted(what: &str, text: &str) {
    let (l, v) = compile(what, text, None, None).unwrap_or_else(|e| panic!("{what}: {e}"));
    let oracle = Oracle::new(text, "base", "tool");
    let m = &l.model;
    assert!(
        m.joints.iter().all(|j| j.d.abs() < 1e4 && j.a.abs() < 1e4),
        "{what}: {:?}",
        m.joints
    );
    let exact = max_diff(m, |q| oracle.fk(q), |q| m.fk(q));
    assert!(
        exact.0 <= 1e-10 && exact.1 <= 1e-10,
        "{what}: model off by {exact:?}, snapped {:?}",
        l.snapped
    );
    let zero = vec![0.0; 6 * (m.dof() + 1)];
    assert_eq!(v.pose.count(), 22, "{what}");
    assert_eq!(v.pose.count(), fd_rank(m, &zero, 6), "{what}: pose");
    assert_eq!(v.position.count(), fd_rank(m, &zero, 3), "{what}: position");
}

#[test]
fn near_parallel_sweep_compiles_exactly_with_the_independent_counts() {
    let mut betas = vec![0.0];
    betas.extend((3..=14).rev().map(|k| 10f64.powi(-k)));
    betas.push(3e-8);
    let mut snapped_some = false;
    for &b in &betas {
        let tilts: [(&str, [f64; 3]); 7] = [
            ("parallel, in-plane", [0.0, b, 0.0]),
            ("parallel, in-plane, other side", [0.0, -b, 0.0]),
            ("parallel, out of plane", [b, 0.0, 0.0]),
            ("parallel, mixed", [0.6 * b, 0.8 * b, 0.0]),
            ("anti-parallel, in-plane", [0.0, PI - b, 0.0]),
            ("anti-parallel, out of plane", [PI - b, 0.0, 0.0]),
            ("anti-parallel, mixed", [PI, 0.6 * b, 0.8 * b]),
        ];
        for (name, rpy) in tilts {
            let what = format!("{name}, β = {b:e}");
            let text = arm(rpy, [0.4, 0.0, 0.05]);
            exact_and_counted(&what, &text);
            let l = load_urdf(&what, &text, None, None).unwrap();
            snapped_some |= !l.snapped.is_empty();
            // Far common normals are snapped, near ones are not: exactly parallel never is (rpy
            // π is not: sin(π) = 1.2e-16 in f64), and a 1e-3 tilt keeps its exact table.
            if (b == 0.0 && name.starts_with("parallel")) || b >= 1e-3 {
                assert!(l.snapped.is_empty(), "{what}: {:?}", l.snapped);
            }
        }
    }
    assert!(snapped_some);
}

#[test]
fn nearly_intersecting_skew_axes_compile_exactly() {
    // Axes 2 and 3 perpendicular to within 4e-6 rad, missing each other by 1e-8 … 1e-7 m.
    for gap in [1e-8, 3e-8, 1e-7, 1e-9, 1e-12] {
        for tilt in [0.0, 4e-6, -4e-6] {
            let text = arm([FRAC_PI_2 + tilt, 0.0, 0.0], [0.0, gap, 0.3]);
            let what = format!("gap {gap:e}, tilt {tilt:e}");
            exact_and_counted(&what, &text);
            let l = load_urdf(&what, &text, None, None).unwrap();
            assert!(l.snapped.is_empty(), "{what}");
        }
    }
}

fn ta40_text() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/ta40.urdf")).unwrap()
}

/// Every `xyz="a b c"` of the file multiplied by `k`.
fn scaled(text: &str, k: f64) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("xyz=\"") {
        let (head, tail) = rest.split_at(i + 5);
        out += head;
        let end = tail.find('"').unwrap();
        let vals: Vec<String> = tail[..end]
            .split_whitespace()
            .map(|v| format!("{:?}", v.parse::<f64>().unwrap() * k))
            .collect();
        // `<axis xyz>` is a direction: leave it.
        if head.ends_with("<axis xyz=\"") {
            out += &tail[..end];
        } else {
            out += &vals.join(" ");
        }
        rest = &tail[end..];
    }
    out + rest
}

#[test]
fn scaled_ta40_gives_the_same_table_scaled_and_the_same_counts() {
    let text = ta40_text();
    let (l1, v1) = compile("ta40.urdf", &text, None, Some("tool0")).unwrap();
    assert_eq!((v1.pose.count(), v1.position.count()), (30, 25));
    for k in [3e5, 1e-9, 1e3, 1e-3] {
        let t = scaled(&text, k);
        let (l, v) =
            compile("scaled", &t, None, Some("tool0")).unwrap_or_else(|e| panic!("×{k}: {e}"));
        assert_eq!((v.pose.count(), v.position.count()), (30, 25), "×{k}");
        assert_eq!(v.pose.kept, v1.pose.kept, "×{k}");
        assert_eq!(v.position.kept, v1.position.kept, "×{k}");
        assert!(l.snapped.is_empty(), "×{k}");
        for (a, b) in l.model.joints.iter().zip(&l1.model.joints) {
            assert!((a.d - k * b.d).abs() <= 1e-12 * k && (a.a - k * b.a).abs() <= 1e-12 * k);
            assert!((a.alpha - b.alpha).abs() < 1e-12 && (a.theta - b.theta).abs() < 1e-12);
        }
        let oracle = Oracle::new(&t, "base_link", "tool0");
        let m = &l.model;
        let d = max_diff(m, |q| oracle.fk(q), |q| m.fk(q));
        assert!(d.0 <= 1e-12 * k && d.1 <= 1e-12, "×{k}: {d:?}");
    }
}

#[test]
fn an_arm_placed_1e6_m_away_is_not_nearly_parallel() {
    let text = ta40_text();
    let i = text.find("<origin xyz=\"").unwrap() + 13;
    let far = format!("{}1000000.0 -1000000.0 {}", &text[..i], &text[i..]);
    // The first origin of the file gets two more coordinates prepended: rebuild it cleanly.
    let end = far[i..].find('"').unwrap() + i;
    let vals: Vec<&str> = far[i..end].split_whitespace().collect();
    let fixed = format!(
        "{}{} {} {}{}",
        &far[..i],
        vals[0],
        vals[1],
        vals[4],
        &far[end..]
    );
    let (l, v) = compile("far.urdf", &fixed, None, Some("tool0")).unwrap();
    assert_eq!((v.pose.count(), v.position.count()), (30, 25));
    assert!(l.snapped.is_empty());
}

/// A chain of `n` revolute joints, axes alternating between z and y, with offsets.
fn long_chain(n: usize) -> String {
    let mut s = String::from(r#"<robot name="long"><link name="l0"/>"#);
    for i in 1..=n {
        let rpy = if i % 2 == 0 {
            "1.5707963267948966 0 0"
        } else {
            "0 0 0.3"
        };
        s += &format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="continuous"><parent link="l{}"/><child link="l{i}"/><origin xyz="0.1 0.02 0.05" rpy="{rpy}"/><axis xyz="0 0 1"/></joint>"#,
            i - 1
        );
    }
    s += &format!(
        r#"<link name="tool"/><joint name="t" type="fixed"><parent link="l{n}"/><child link="tool"/><origin xyz="0.1 0.03 0.02"/></joint></robot>"#
    );
    s
}

#[test]
fn chains_with_22_and_more_joints_are_proven() {
    for n in [22, 24] {
        let text = long_chain(n);
        let (l, v) = compile("long.urdf", &text, None, None).unwrap_or_else(|e| panic!("{n}: {e}"));
        assert_eq!(v.pose.count(), 4 * n + 6);
        let zero = vec![0.0; 6 * (n + 1)];
        assert_eq!(v.position.count(), fd_rank(&l.model, &zero, 3), "{n}");
    }
}
