#!/usr/bin/env bash
# Installs what the tests need on a Debian machine with a Rust toolchain:
#   - libclang-dev (the `fmi` crate used by the Rust integration tests runs
#     bindgen, which needs libclang and clang's builtin headers),
#   - valgrind (the memcheck test) and binutils (objdump, the glibc-version test),
#   - a Python virtual environment .venv with the build tools of
#     scripts/requirements-build.txt and fmpy, pytest, numpy, scipy and
#     libcosimpy from PyPI (tests/python/requirements.txt).
# Safe to run again: it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

# Exactly the library bindgen loads and clang's headers (find-libclang.sh says
# why a looser pattern is wrong); libclang-dev pulls libclang1 and
# libclang-common-N-dev.
if ! scripts/find-libclang.sh >/dev/null 2>&1; then
    echo "installing libclang-dev (the fmi crate's bindgen needs libclang and clang's headers)"
    apt_install libclang-dev
    if ! scripts/find-libclang.sh >/dev/null; then
        echo "error: libclang-dev is installed but bindgen's libclang or headers are still missing (see above)" >&2
        exit 1
    fi
fi
missing=()
command -v valgrind >/dev/null || missing+=(valgrind)   # the memcheck test
command -v objdump >/dev/null || missing+=(binutils)    # the glibc-version test
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]}"
    apt_install "${missing[@]}"
fi

venv_with scripts/requirements-build.txt
venv_with scripts/requirements-examples.txt
venv_with tests/python/requirements.txt
