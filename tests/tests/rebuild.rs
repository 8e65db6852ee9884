//! Cargo rebuilds a crate when its description changes (the macro embeds the file with
//! `include_str!`, so rustc records it in the crate's dep-info).
//!
//! Two checks:
//! - `dep_info_lists_the_descriptions`: this crate's own dep-info names every description its
//!   models were derived from (cheap; what makes cargo rebuild).
//! - `editing_a_description_rebuilds_the_model`: a user crate that depends on ta40-model alone
//!   is written to a temporary directory, built and run; its URDF is edited; it is built and run
//!   again and prints the changed model. It uses a persistent target directory
//!   (`<target>/rebuild-fixture`), so only its first run compiles the dependencies.

use std::path::{Path, PathBuf};
use std::process::Command;
use ta40_tests::{for_each_model, Model};

fn collect<M: Model>(files: &mut Vec<PathBuf>) {
    files.push(M::SOURCE.file().canonicalize().unwrap());
}

/// `<target>` from `CARGO_TARGET_TMPDIR` (`<target>/tmp`).
fn target_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .unwrap()
        .to_owned()
}

#[test]
fn dep_info_lists_the_descriptions() {
    let mut files = Vec::new();
    for_each_model!(collect, &mut files);
    // The test binary lives in <target>/<profile>/deps; the library's dep-info files are there too.
    let deps = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .to_owned();
    let newest = std::fs::read_dir(&deps)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| {
            let n = e.file_name().into_string().unwrap_or_default();
            n.starts_with("ta40_tests-") && n.ends_with(".d")
        })
        .max_by_key(|e| e.metadata().and_then(|m| m.modified()).ok())
        .expect("the library's dep-info file");
    let text = std::fs::read_to_string(newest.path()).unwrap();
    // `target: dep dep …` on the first line; paths as rustc received them (not canonical).
    let listed: Vec<PathBuf> = text
        .lines()
        .next()
        .and_then(|l| l.split_once(": "))
        .map(|(_, deps)| deps.replace("\\ ", "\0"))
        .unwrap_or_default()
        .split_whitespace()
        .filter_map(|p| Path::new(&p.replace('\0', " ")).canonicalize().ok())
        .collect();
    for f in files {
        assert!(
            listed.contains(&f),
            "{} is not in {}",
            f.display(),
            newest.path().display()
        );
    }
}

const MAIN_RS: &str = r#"
use ta40_model::{FixedVector, Robot};

#[derive(ta40_model::Robot)]
#[robot(urdf = "arm.urdf", tip = "tool0")]
struct Arm;

fn main() {
    let t = Arm::fk(&<Arm as Robot>::Joints::zeros());
    println!("dof={} x={:.3}", Arm::DOF, t.translation.vector.x);
}
"#;

fn urdf(extra_joint: bool, tool_x: f64) -> String {
    let (j2, tool_parent) = if extra_joint {
        (
            r#"<link name="link_2"/>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>"#,
            "link_2",
        )
    } else {
        ("", "link_1")
    };
    format!(
        r#"<?xml version="1.0"?>
<robot name="rebuild_fixture">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  {j2}
  <joint name="tool_joint" type="fixed">
    <origin xyz="{tool_x} 0 0" rpy="0 0 0"/>
    <parent link="{tool_parent}"/>
    <child link="tool0"/>
  </joint>
</robot>
"#
    )
}

fn run(dir: &Path, target: &Path) -> String {
    let out = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--offline"])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        // No debug info: less work for the first run, which compiles the dependencies.
        .env("CARGO_PROFILE_DEV_DEBUG", "false")
        .env_remove("CARGO_MANIFEST_DIR")
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "fixture build failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap().trim().to_owned()
}

#[test]
fn editing_a_description_rebuilds_the_model() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rebuild-fixture-src");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let model = workspace.join("ta40-model");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"rebuild-fixture\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
             [dependencies]\nta40-model = {{ path = {:?} }}\n\n[workspace]\n",
            model.to_string_lossy()
        ),
    )
    .unwrap();
    // The workspace's lock file pins the same versions, so no resolution is needed.
    std::fs::copy(workspace.join("Cargo.lock"), dir.join("Cargo.lock")).unwrap();
    std::fs::write(dir.join("src/main.rs"), MAIN_RS).unwrap();
    std::fs::write(dir.join("arm.urdf"), urdf(false, 0.25)).unwrap();
    let target = target_dir().join("rebuild-fixture");

    assert_eq!(run(&dir, &target), "dof=1 x=0.250");
    // Only the description changes, not a line of Rust.
    std::fs::write(dir.join("arm.urdf"), urdf(true, 0.5)).unwrap();
    assert_eq!(run(&dir, &target), "dof=2 x=0.500");
    std::fs::write(dir.join("arm.urdf"), urdf(true, 0.125)).unwrap();
    assert_eq!(run(&dir, &target), "dof=2 x=0.125");
}
