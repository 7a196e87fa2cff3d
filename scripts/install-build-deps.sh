#!/usr/bin/env bash
# Installs what building portable FMUs needs: cargo-zigbuild and zig (from
# PyPI, into .venv), so that `mrf-tools bundle` and `reproduce` link the FMUs
# for glibc 2.17 (they find .venv/bin/cargo-zigbuild by themselves). Without
# it they build for this machine's glibc and say so. Also fmpy, which the
# README's Python examples use (.venv/bin/python). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh
venv_with scripts/requirements-build.txt
venv_with scripts/requirements-examples.txt
