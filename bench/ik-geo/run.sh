#!/usr/bin/env bash
# Runs the ik-geo comparison. ik-geo depends on nlopt, whose build script compiles the C NLopt
# library with cmake; cmake is provisioned here into a local venv (not a dependency of the ta40
# workspace or its CI). NLopt 2.7.1 declares cmake_minimum_required(VERSION 3.2), which cmake 4
# refuses, hence cmake < 4.
#
#   bench/ik-geo/run.sh                # conversion tests, then the benchmark
#   bench/ik-geo/run.sh 'ik_geo_cmp/ur5'   # criterion filter
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -x .venv/bin/cmake ]; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet 'cmake<4'
fi
export PATH="$PWD/.venv/bin:$PATH"
export CARGO_INCREMENTAL=0
cmake --version | head -1
uptime
cargo test --release
cargo bench --bench ik_geo -- --warm-up-time 1 --measurement-time 2 "$@"
