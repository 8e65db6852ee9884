//! `ta40-calib new DIR --python --urdf FILE` (or `--dh FILE`): a Python package for the user's
//! own arm. Beside the description it writes:
//! - `pyproject.toml`: a maturin build, so `pip install DIR` compiles the extension module
//!   (the Rust toolchain is the only requirement);
//! - `Cargo.toml`: a standalone `cdylib` depending on `ta40-model` and `ta40-python` by path in
//!   the ta40 checkout, with the Rust scaffold's profile ([`super::new::SCAFFOLD_PROFILE`]:
//!   optimised registry crates, as the workspace builds them, so a build sharing its target
//!   folder reuses them);
//! - `src/lib.rs`: `#[derive(ta40_model::Robot)]` on the arm and `ta40_python::arm_module!`,
//!   the module whose `arm` object has the TA-40 module's API (`fk`, `error_jacobian`,
//!   `ik_all`, `simulate`, `calibrate`, …);
//! - `Cargo.lock` (the checkout's), `README.md` and `.gitignore`.

use super::new::{toml_str, SCAFFOLD_PROFILE};
use std::path::Path;

/// Python keywords and the names of modules a user commonly imports beside the arm's: the
/// extension module cannot be named so (an `import` of it would not parse or would shadow).
const NOT_A_MODULE_NAME: [&str; 40] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import",
    "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while",
    "with", "yield", "numpy", "ta40", "test", "match", "type",
];

/// The Python module (and Rust library) name of the package `package`: `-` as `_`; a keyword,
/// a Rust keyword or a clashing name gets the prefix `arm_`.
pub(crate) fn module_name(package: &str, rust_ok: impl Fn(&str) -> bool) -> String {
    let m = package.replace('-', "_");
    if NOT_A_MODULE_NAME.contains(&m.as_str()) || !rust_ok(&m) {
        format!("arm_{m}")
    } else {
        m
    }
}

/// The names `new --python` prints and writes into the files.
pub(crate) struct PythonScaffold<'a> {
    /// The robot's name (shown).
    pub robot: &'a str,
    /// The description's file name (shown).
    pub shown_file: &'a str,
    /// The package name (pip's).
    pub package: &'a str,
    /// The extension module's name (Python's `import`, Rust's library).
    pub module: &'a str,
    /// The Rust type of the arm.
    pub ty: &'a str,
    /// The `#[robot(…)]` arguments.
    pub attr: &'a str,
    /// The compiler's report on the description.
    pub report: &'a str,
}

impl PythonScaffold<'_> {
    /// `(relative path, text)` of every file but the description and `Cargo.lock`.
    pub(crate) fn files(&self, checkout: &Path) -> Vec<(&'static str, String)> {
        vec![
            ("pyproject.toml", self.pyproject()),
            ("Cargo.toml", self.cargo_toml(checkout)),
            ("src/lib.rs", self.lib_rs()),
            ("README.md", self.readme()),
            (".gitignore", "/target\n".to_string()),
        ]
    }

    fn pyproject(&self) -> String {
        format!(
            "# Scaffolded by `ta40-calib new --python` for the arm `{robot}` ({file}).\n\
             # `pip install .` builds the extension module with maturin (needs the Rust toolchain).\n\
             [build-system]\nrequires = [\"maturin>=1.9,<2\"]\nbuild-backend = \"maturin\"\n\n\
             [project]\nname = {pkg}\n\
             description = {desc}\n\
             requires-python = \">=3.9\"\ndependencies = [\"numpy>=1.21\"]\ndynamic = [\"version\"]\n\n\
             [tool.maturin]\nmodule-name = {module}\n",
            robot = self.robot,
            file = self.shown_file,
            pkg = toml_str(self.package),
            desc = toml_str(&format!(
                "Kinematic calibration of the arm {}, compiled from its description",
                self.robot
            )),
            module = toml_str(self.module),
        )
    }

    fn cargo_toml(&self, checkout: &Path) -> String {
        let path = |dir: &str| toml_str(&checkout.join(dir).to_string_lossy());
        format!(
            "# Scaffolded by `ta40-calib new --python` for the arm `{robot}` ({file}).\n\
             [package]\nname = {pkg}\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
             [lib]\nname = {module}\ncrate-type = [\"cdylib\"]\n\n\
             # The ta40 crates from the checkout at {co}.\n\
             [dependencies]\nta40-model = {{ path = {model} }}\n\
             # Without its default feature: the TA-40's own module is not built into this one.\n\
             ta40-python = {{ path = {python}, default-features = false }}\n\n\
             {profile}",
            robot = self.robot,
            file = self.shown_file,
            pkg = toml_str(self.package),
            module = toml_str(self.module),
            co = checkout.display(),
            model = path("ta40-model"),
            python = path("python"),
            profile = SCAFFOLD_PROFILE,
        )
    }

    fn lib_rs(&self) -> String {
        format!(
            "//! The Python module `{module}` of the arm `{robot}`, compiled from `{file}` at build\n\
             //! time (scaffolded by `ta40-calib new --python`; `pip install .` builds it).\n\n\
             /// The arm: forward kinematics, error model and identifiability proof generated from\n\
             /// the description (the path is relative to this crate's Cargo.toml).\n\
             #[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]\n\
             #[robot({attr})]\n\
             pub struct {ty};\n\n\
             // The extension module `{module}`: `{module}.arm` computes on `{ty}`.\n\
             ta40_python::arm_module!({module}, {ty});\n",
            module = self.module,
            robot = self.robot,
            file = self.shown_file,
            attr = self.attr,
            ty = self.ty,
        )
    }

    fn readme(&self) -> String {
        format!(
            "# {pkg}: the arm `{robot}` in Python\n\n\
             Scaffolded by `ta40-calib new --python` from `{file}`. The extension module is compiled\n\
             from that file at build time (edit it and reinstall to change the arm); building needs\n\
             the Rust toolchain, nothing else.\n\n\
             ```text\n{report}\n```\n\n\
             ## Install and use\n\n\
             ```sh\n\
             pip install .\n\
             python -c \"import numpy, {module}; print({module}.arm.fk(numpy.zeros({module}.arm.dof)))\"\n\
             ```\n\n\
             `{module}.arm` has the API of the ta40 package's `ta40.arm`: `fk(q)` (batched for an\n\
             `(N, dof)` array), `error_jacobian(q)`, `independent_count(kind)`, `ik_all(T)`,\n\
             `simulate(poses, seed, …)` and `calibrate(data, …)` (a measurement CSV path or\n\
             `(name, values)` columns); errors are `{module}.Ta40Error`.\n",
            pkg = self.package,
            robot = self.robot,
            file = self.shown_file,
            report = self.report,
            module = self.module,
        )
    }
}
