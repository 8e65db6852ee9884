//! `ta40-calib new DIR --urdf FILE` (or `--dh FILE`): a ready calibration crate for the user's
//! own arm, in one command.
//!
//! Flow: the description is first checked with the model compiler's own library
//! ([`ta40_codegen::check`]: the same load, conversion and identifiability proof as the
//! derive), which prints the chain, the DH table and the identifiable counts — or the error the
//! build would stop with, and then nothing is written. Then `DIR` (new or empty) gets, all or
//! nothing ([`crate::io::atomic::StagingDir`]):
//! - `Cargo.toml`: a standalone package (its own `[workspace]`) depending on `ta40-model` and
//!   `ta40-calib` by path in the ta40 checkout (the one this binary was built from, or
//!   `--ta40 PATH`), with the checkout's profile settings;
//! - `Cargo.lock`: the checkout's, so the new crate builds with the versions ta40 is tested with
//!   (cargo prunes what it does not use);
//! - the description, copied under its own file name;
//! - `src/main.rs`: `#[derive(ta40_model::Robot)]` on the arm and `ta40_calib::cli::run::<Arm>()`;
//! - `README.md` with the next commands, and `.gitignore`.
//!
//! With `--python` the folder is a Python package instead (`cli::new_python`): a
//! `pyproject.toml` for maturin and a `cdylib` crate whose extension module derives the arm.

use super::new_python::PythonScaffold;
use super::CliError;
use crate::cli::console::say;
use clap::Args;
use std::path::{Path, PathBuf};
use ta40_codegen::attr::Source;

/// Arguments of `new`.
#[derive(Debug, Clone, Args)]
#[command(group(clap::ArgGroup::new("description").required(true).args(["urdf", "dh"])))]
pub struct NewArgs {
    /// Folder of the new crate (must be new or empty); its name is the package name
    pub dir: PathBuf,
    /// The arm's URDF (copied into the crate)
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// The arm's DH table in YAML (urdf/SCHEMA.md; copied into the crate)
    #[arg(long, value_name = "FILE", conflicts_with_all = ["base", "tip"])]
    pub dh: Option<PathBuf>,
    /// URDF base link (default: the tree's root)
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// URDF tip link (default: the unique leaf)
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Rust name of the arm's type (default: from the robot's name)
    #[arg(long, value_name = "IDENT")]
    pub name: Option<String>,
    /// The ta40 checkout to depend on (default: the one this binary was built from)
    #[arg(long, value_name = "PATH")]
    pub ta40: Option<PathBuf>,
    /// A Python package instead of a command-line crate: `pip install DIR` builds its
    /// extension module (numpy in and out; the API of the ta40 Python package)
    #[arg(long)]
    pub python: bool,
}

/// The checkout this binary was built from, if it is still there.
fn default_checkout() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()?
        .to_path_buf();
    is_checkout(&root).then_some(root)
}

fn is_checkout(root: &Path) -> bool {
    root.join("ta40-model/Cargo.toml").is_file() && root.join("ta40-calib/Cargo.toml").is_file()
}

/// A package name from the folder name: lower case, `[a-z0-9_-]`, starting with a letter.
fn package_name(dir: &Path) -> String {
    let raw = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut s: String = raw
        .chars()
        .map(|c| match c.to_ascii_lowercase() {
            c @ ('a'..='z' | '0'..='9' | '-' | '_') => c,
            _ => '-',
        })
        .collect();
    s = s.trim_matches('-').to_string();
    if !s.starts_with(|c: char| c.is_ascii_lowercase()) {
        s = format!("arm-{s}").trim_end_matches('-').to_string();
    }
    s
}

/// `CamelCase` of the robot's name, or `Arm` when that is not an identifier.
fn type_name(robot: &str) -> String {
    let camel: String = robot
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(|w| {
            let mut cs = w.chars();
            let first = cs.next().map(|c| c.to_ascii_uppercase());
            first.into_iter().chain(cs).collect::<String>()
        })
        .collect();
    if camel.starts_with(|c: char| c.is_ascii_alphabetic()) && syn_ident_ok(&camel) {
        camel
    } else {
        "Arm".to_string()
    }
}

/// Rust keywords (strict, reserved and edition-dependent) and the primitive types: none of them
/// can name the generated `pub struct` (a keyword does not parse, a primitive's name breaks the
/// generated code that uses it).
const NOT_A_TYPE_NAME: [&str; 70] = [
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "union", "bool",
    "char", "str", "u8", "u16", "u32", "u64", "u128", "usize", "i8", "i16", "i32", "i64", "i128",
    "isize", "f32", "f64",
];

/// ASCII identifier that can name the generated type (not `_`, a keyword or a primitive type).
fn syn_ident_ok(s: &str) -> bool {
    !s.is_empty()
        && s != "_"
        && s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !matches!(s, "Crate" | "Super")
        && !NOT_A_TYPE_NAME.contains(&s)
}

/// The files and folders the scaffold writes: a description of that name would be replaced.
const SCAFFOLD_NAMES: [&str; 7] = [
    "Cargo.toml",
    "pyproject.toml",
    "Cargo.lock",
    "README.md",
    ".gitignore",
    "src",
    "target",
];

/// TOML basic string.
pub(crate) fn toml_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Runs `new`.
pub fn new_crate(a: &NewArgs) -> Result<(), CliError> {
    let (desc, is_urdf) = match (&a.urdf, &a.dh) {
        (Some(u), None) => (u, true),
        (None, Some(d)) => (d, false),
        _ => {
            return Err(CliError::Usage(
                "give one of --urdf FILE or --dh FILE".into(),
            ))
        }
    };
    let file_name = desc
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| !n.is_empty())
        .ok_or_else(|| CliError::Usage(format!("{}: not a file name", desc.display())))?;
    if let Some(taken) = SCAFFOLD_NAMES
        .iter()
        .find(|n| n.eq_ignore_ascii_case(&file_name))
    {
        return Err(CliError::Usage(format!(
            "{}: the description cannot be named `{taken}` in the new crate, which has its own \
             {taken}; rename the file (e.g. arm.urdf or arm.yaml)",
            desc.display()
        )));
    }
    if let Some(n) = &a.name {
        if !syn_ident_ok(n) {
            return Err(CliError::Usage(format!(
                "--name {n:?}: expected a Rust type name such as `MyArm`"
            )));
        }
    }
    let checkout = match &a.ta40 {
        Some(p) if is_checkout(p) => p.canonicalize().unwrap_or_else(|_| p.clone()),
        Some(p) => {
            return Err(CliError::Usage(format!(
                "--ta40 {}: not a ta40 checkout (no ta40-model/ and ta40-calib/ in it)",
                p.display()
            )))
        }
        None => default_checkout().ok_or_else(|| {
            CliError::Usage(
                "the ta40 checkout this binary was built from is gone: pass --ta40 PATH (a clone of the ta40 repository)".into(),
            )
        })?,
    };
    if a.python && !checkout.join("python/Cargo.toml").is_file() {
        return Err(CliError::Usage(format!(
            "--python: the ta40 checkout {} has no python/ package (ta40-python) to depend on",
            checkout.display()
        )));
    }
    // The compiler's verdict, as the build will give it (paths as in the new crate).
    let source = if is_urdf {
        Source::Urdf {
            path: file_name.clone(),
            base: a.base.clone(),
            tip: a.tip.clone(),
        }
    } else {
        Source::Dh {
            path: file_name.clone(),
        }
    };
    let from_dir = match desc.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let report = ta40_codegen::check::check(&source, &from_dir, false)
        .map_err(|e| CliError::Input(format!("the description does not compile: {e}")))?;
    say!("{report}");

    let ty = a
        .name
        .clone()
        .unwrap_or_else(|| type_name(&report.model.name));
    // Names echoed into comments and text: control characters escaped (a newline would end a
    // TOML or Rust comment), long ones capped.
    let robot = ta40_codegen::error::show(&report.model.name);
    let shown_file = ta40_codegen::error::show(&file_name);
    let package = package_name(&a.dir);
    let staging = crate::io::atomic::StagingDir::new(&a.dir)?;
    let root = staging.path().to_path_buf();
    let write = |rel: &str, text: &str| -> Result<(), CliError> {
        let p = root.join(rel);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(|e| crate::Error::io(d, e))?;
        }
        std::fs::write(&p, text).map_err(|e| crate::Error::io(&p, e).into())
    };
    let text = std::fs::read(desc).map_err(|e| crate::Error::io(desc, e))?;
    std::fs::write(root.join(&file_name), text).map_err(|e| crate::Error::io(desc, e))?;
    if let Ok(lock) = std::fs::read(checkout.join("Cargo.lock")) {
        std::fs::write(root.join("Cargo.lock"), lock)
            .map_err(|e| crate::Error::io(&root.join("Cargo.lock"), e))?;
    }
    let attr = derive_attr(&source);
    let dof = report.model.dof();
    let report = report.to_string();
    if a.python {
        let module = super::new_python::module_name(&package, syn_ident_ok);
        let scaffold = PythonScaffold {
            robot: &robot,
            shown_file: &shown_file,
            package: &package,
            module: &module,
            ty: &ty,
            attr: &attr,
            report: &report,
        };
        for (rel, text) in scaffold.files(&checkout) {
            write(rel, &text)?;
        }
        let dir = staging.commit()?;
        say!(
            "created {} (Python package `{package}`, module `{module}`, type `{ty}`, depending on {})\nnext: pip install {} && python -c \"import {module}; print({module}.arm)\"",
            dir.display(),
            checkout.display(),
            dir.display()
        );
        return Ok(());
    }
    write(
        "Cargo.toml",
        &cargo_toml(&robot, &shown_file, &package, &checkout),
    )?;
    write("src/main.rs", &main_rs(&robot, &shown_file, &attr, &ty))?;
    write(".gitignore", "/target\n")?;
    write(
        "README.md",
        &readme(&package, &robot, &shown_file, &report, dof),
    )?;
    let dir = staging.commit()?;
    say!(
        "created {} (package `{package}`, type `{ty}`, depending on {})\nnext: cd {} && cargo run --release -- demo",
        dir.display(),
        checkout.display(),
        dir.display()
    );
    Ok(())
}

/// The end of every scaffold's Cargo.toml: standalone, optimised dependencies in dev builds.
/// The Rust and the Python scaffold share it: scaffolded crates sharing a target folder reuse
/// each other's compiled crates where their dependencies' features agree (cargo hashes a path
/// dependency outside the workspace by its absolute path, the same for every scaffold; the
/// bindings' pyo3 asks for more `syn` features, which rebuilds what depends on `syn`).
pub(crate) const SCAFFOLD_PROFILE: &str = "\
# Standalone: not a member of an enclosing workspace.
[workspace]

# As in the ta40 workspace: optimised dependencies and model compiler in dev builds.
[profile.dev.package.\"*\"]
opt-level = 2

[profile.dev.package.ta40-codegen]
opt-level = 2
";

/// The scaffold's Cargo.toml: path dependencies on the checkout, standalone, optimised deps.
fn cargo_toml(robot: &str, shown_file: &str, package: &str, checkout: &Path) -> String {
    let dep = |krate: &str| {
        format!(
            "{krate} = {{ path = {} }}",
            toml_str(&checkout.join(krate).to_string_lossy())
        )
    };
    format!(
            "# Scaffolded by `ta40-calib new` for the arm `{robot}` ({shown_file}).\n\
             [package]\nname = {pkg}\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
             # The ta40 crates from the checkout at {co}. Without a checkout, a git dependency on\n\
             # the ta40 repository works the same: ta40-model = {{ git = \"…\" }} (and ta40-calib).\n\
             [dependencies]\n{m}\n{c}\n\n\
             {SCAFFOLD_PROFILE}",
            pkg = toml_str(package),
            co = checkout.display(),
            m = dep("ta40-model"),
            c = dep("ta40-calib"),
    )
}

/// The `#[robot(…)]` arguments of the description.
fn derive_attr(source: &Source) -> String {
    match source {
        Source::Urdf { path, base, tip } => {
            let mut s = format!("urdf = {path:?}");
            if let Some(b) = base {
                s += &format!(", base = {b:?}");
            }
            if let Some(t) = tip {
                s += &format!(", tip = {t:?}");
            }
            s
        }
        Source::Dh { path } => format!("dh = {path:?}"),
    }
}

/// The scaffold's src/main.rs: the derive and this command line.
fn main_rs(robot: &str, shown_file: &str, attr: &str, ty: &str) -> String {
    format!(
            "//! Calibration tool for the arm `{robot}`, compiled from `{shown_file}` at build time\n\
             //! (scaffolded by `ta40-calib new`; `cargo run --release -- --help` lists the commands).\n\n\
             /// The arm: forward kinematics, error model and identifiability proof generated from\n\
             /// the description (the path is relative to this crate's Cargo.toml).\n\
             #[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]\n\
             #[robot({attr})]\n\
             pub struct {ty};\n\n\
             fn main() -> std::process::ExitCode {{\n    ta40_calib::cli::run::<{ty}>()\n}}\n",
    )
}

/// The scaffold's README: the compiler's report and the next commands.
fn readme(package: &str, robot: &str, shown_file: &str, report: &str, n: usize) -> String {
    format!(
            "# {package}: calibration of the arm `{robot}`\n\n\
             Scaffolded by `ta40-calib new` from `{shown_file}`. The model is compiled from that file\n\
             at build time (edit it and rebuild to change the arm).\n\n\
             ```text\n{report}\n```\n\n\
             ## Next commands\n\n\
             ```sh\n\
             cargo run --release -- demo                     # simulate, calibrate, validate a simulated arm\n\
             cargo run --release -- simulate --poses 200 --out m.csv\n\
             cargo run --release -- calibrate --data m.csv --out cal   # your measurements: q1…q{n},x,y,z[,qw,qx,qy,qz]\n\
             cargo run --release -- --help                   # every command\n\
             ```\n",
    )
}
