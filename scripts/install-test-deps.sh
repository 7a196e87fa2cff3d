#!/usr/bin/env bash
# Installs what the tests need on a Debian machine with a Rust toolchain:
#   - libclang (the `fmi` crate used by the Rust integration tests runs bindgen),
#   - a Python virtual environment .venv with fmpy, pytest, numpy and scipy
#     from PyPI (tests/python/requirements.txt).
# Safe to run again: it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

as_root() {
    if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
        echo "error: need root (or sudo) to run: $*" >&2; exit 1; fi
}

apt_updated=no
apt_install() {
    if [ "$apt_updated" = no ]; then as_root apt-get update -qq; apt_updated=yes; fi
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
}

have_libclang() {
    [ -n "${LIBCLANG_PATH:-}" ] && return 0
    compgen -G "/usr/lib/llvm-*/lib/libclang*.so*" >/dev/null || compgen -G "/usr/lib/x86_64-linux-gnu/libclang*.so*" >/dev/null
}
if ! have_libclang; then
    echo "installing libclang-dev (for the fmi crate's bindgen)"
    apt_install libclang-dev
fi
missing=()
command -v valgrind >/dev/null || missing+=(valgrind)   # the memcheck test
command -v objdump >/dev/null || missing+=(binutils)    # the glibc-version test
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]}"
    apt_install "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
    if ! python3 -m venv .venv 2>/dev/null; then
        echo "installing python3-venv"
        apt_install python3-venv
        rm -rf .venv
        python3 -m venv .venv
    fi
fi

stamp=.venv/.requirements.sha256
want=$(sha256sum tests/python/requirements.txt | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "installing Python test packages into .venv"
    .venv/bin/python -m pip install -q --disable-pip-version-check -r tests/python/requirements.txt
    echo "$want" > "$stamp"
fi
