#!/usr/bin/env bash
# Installs what building the FMUs for every platform needs, only what is missing:
#   - cargo-zigbuild and zig (from PyPI, into .venv), so that `mrf-tools bundle`
#     and `reproduce` link the Linux binaries for glibc 2.17 (they find
#     .venv/bin/cargo-zigbuild by themselves). Without it they build for this
#     machine's glibc and say so;
#   - with --cross (the tests pass it; the main command's `reproduce` builds
#     linux64 only and does not need them), from Debian's archive, for the
#     win64 and aarch64-linux binaries of
#     `mrf-tools bundle` (tools/src/platforms.rs): rustc-web, cargo-web and
#     rust-web-src (Debian's Rust with its standard library's source, which
#     cargo -Zbuild-std compiles for the other targets; rustup cannot fetch
#     them here) and gcc-mingw-w64-x86-64 (links the Windows DLLs). Without
#     them `bundle` builds linux64 only and says why.
#   - fmpy, which the README's Python examples use (.venv/bin/python).
# Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh
venv_with scripts/requirements-build.txt
venv_with scripts/requirements-examples.txt
[ "${1:-}" = "--cross" ] || exit 0
mapfile -t missing < <(missing_packages rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64)
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]} (cross-building the FMUs for win64 and aarch64-linux)"
    # Not fatal: without them the FMUs are still built, for linux64 only.
    ( apt_install --no-install-recommends "${missing[@]}" ) ||
        echo "note: could not install ${missing[*]}: mrf-tools bundle will build linux64 only" >&2
fi
