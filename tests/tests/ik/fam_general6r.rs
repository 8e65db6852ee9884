//! The general-6R elimination (`ik::general6r`) on the special families that have no dedicated
//! solver (synthetic arms tests/ik_fam_*.dh.yaml, checked against the DH-YAML oracle).

use super::general::{run, Figures};
use super::*;
use ta40_model::ik::general6r::General6r;
use ta40_model::ik::IkFamily;
use ta40_tests::oracle::{yaml::YamlDh, Oracle};

fn oracle(file: &str) -> Oracle {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(file);
    Oracle::Yaml(Box::new(YamlDh::from_file(&path).expect("reads")))
}

fn both<R: Robot<Joints = [f64; 6]> + ta40_model::ik::AnalyticIk>(file: &str, count: usize) -> (Figures, Figures) {
    println!("{}: {:?}, analytic {}", R::NAME, R::IK_FAMILY, R::HAS_ANALYTIC_IK);
    let o = oracle(file);
    let g = General6r::new::<R>().expect("6R");
    let f = run::<R>("(elimination, forward)", &o, count, 71, |x| g.solve(x, None));
    let g = General6r::reversed::<R>().expect("6R");
    let r = run::<R>("(elimination, reversed)", &o, count, 71, |x| g.solve(x, None));
    (f, r)
}

#[test]
#[ignore = "exploration: FAM_COUNT configurations per arm and direction"]
fn fam_explore() {
    let n: usize = std::env::var("FAM_COUNT").ok().and_then(|v| v.parse().ok()).unwrap_or(200);
    let _ = both::<FamPar12>("ik_fam_par12.dh.yaml", n);
    let _ = both::<FamPar34>("ik_fam_par34.dh.yaml", n);
    let _ = both::<FamMeet56>("ik_fam_meet56.dh.yaml", n);
    let _ = both::<FamMeet12>("ik_fam_meet12.dh.yaml", n);
    let _ = both::<FamPar123>("ik_fam_par123.dh.yaml", n);
    let _ = both::<FamPar234>("ik_fam_par234.dh.yaml", n);
    let _ = both::<FamPar23>("ik_fam_par23.dh.yaml", n);
    let _ = both::<FamPar45>("ik_fam_par45.dh.yaml", n);
    let _ = both::<FamMeet34>("ik_fam_meet34.dh.yaml", n);
    let _ = both::<FamPar345>("ik_fam_par345.dh.yaml", n);
    let _ = IkFamily::General;
}
