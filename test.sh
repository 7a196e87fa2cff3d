#!/usr/bin/env bash
# Every test of the project: installs the test dependencies, checks the
# formatting and clippy's lints (warnings are errors), bundles the two FMUs,
# runs the Rust tests (unit, the fmi crate, the C API) and the Python tests
# (fmpy validate, fmpy co-simulation, scipy oracles).
# Each step's wall time goes to stderr as it ends ("test.sh: N s ..."), so a
# run shows where its time went.
set -euo pipefail
cd "$(dirname "$0")"

step() {
    local start=$SECONDS
    "$@"
    echo "test.sh: $((SECONDS - start)) s (at $SECONDS s) $*" >&2
}

step scripts/install-test-deps.sh
step cargo fmt --all -- --check
step cargo clippy -q --workspace --all-targets -- -D warnings
# The toolkit's crates and the checker document every public item, with no broken link.
RUSTDOCFLAGS="-D warnings" step cargo doc -q --no-deps -p fmu-ffi -p model-description -p fmu-export -p fmu-check -p cargo-fmu
# bundle finds cargo-zigbuild and zig in .venv/bin: the FMUs are built for glibc 2.17.
# Its default --platforms all also builds win64 and aarch64-linux (Debian's Rust,
# MinGW-w64, zig), which tests/tests/platforms.rs runs under wine and qemu-aarch64.
step cargo run -q -p mrf-tools -- bundle
step cargo run -q -p mrf-tools -- ssp
step cargo run -q -p mrf-tools -- ssp --fmu-dir target/fmu3
# FMUs broken on purpose, for the tests of `mrf-tools check`.
step cargo run -q -p mrf-tools -- bundle --out target/fmu-broken --out3 target/fmu-broken3 \
    --package broken-hidden-dependency --package broken-stale-initial-outputs \
    --package broken-wrong-derivative --package broken-refused-call --package broken-hidden-state-dependency
# The Reference FMUs' models on the toolkit, into target/fmu-examples/2.0 and 3.0.
step cargo run -q -p mrf-tools -- bundle --examples
step cargo test -q --workspace
# The last step: its closing line is pytest's summary.
.venv/bin/python -m pytest -q tests/python
