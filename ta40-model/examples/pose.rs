//! Prints the TA-40's DH table and its tool pose at a few configurations.
//!
//! `cargo run -p ta40-model --example pose [q1 … q6 in degrees]`

use ta40_model::{Robot, Ta40};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| {
            a.parse::<f64>()
                .map_err(|e| format!("`{a}` is not a number: {e}"))
        })
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| {
            eprintln!("error: {e}");
            std::process::exit(2)
        });
    if !args.is_empty() && args.len() != Ta40::DOF {
        eprintln!(
            "error: expected {} joint values in degrees, got {}",
            Ta40::DOF,
            args.len()
        );
        std::process::exit(2);
    }
    println!(
        "{} — {} joints (assumed nominal geometry)",
        Ta40::NAME,
        Ta40::DOF
    );
    println!(
        "{:<14} {:>5} {:>10} {:>8} {:>8} {:>9}",
        "joint", "type", "θ⁰ deg", "d m", "a m", "α deg"
    );
    for (j, r) in Ta40::JOINTS.iter().zip(Ta40::DH.iter()) {
        println!(
            "{:<14} {:>5} {:>10.3} {:>8.4} {:>8.4} {:>9.3}",
            j.name,
            format!("{:?}", j.kind).chars().next().unwrap_or('?'),
            r.theta.to_degrees(),
            r.d,
            r.a,
            r.alpha.to_degrees()
        );
    }
    let configs: Vec<[f64; 6]> = if args.is_empty() {
        vec![[0.0; 6], [30.0, 45.0, -30.0, 60.0, 45.0, 90.0]]
    } else {
        vec![[args[0], args[1], args[2], args[3], args[4], args[5]]]
    };
    for qd in configs {
        let q = qd.map(f64::to_radians);
        let t = <Ta40 as Robot>::fk(&q);
        let (r, p, y) = t.rotation.euler_angles();
        println!(
            "q = {qd:?} deg\n  position [m] = ({:.6}, {:.6}, {:.6})\n  rpy [deg]    = ({:.4}, {:.4}, {:.4})",
            t.translation.x,
            t.translation.y,
            t.translation.z,
            r.to_degrees(),
            p.to_degrees(),
            y.to_degrees()
        );
    }
}
