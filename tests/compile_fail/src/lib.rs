//! Compile-fail cases live in `ui/`; the runner is `tests/compile_fail.rs`.
