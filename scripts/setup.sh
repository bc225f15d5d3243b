#!/usr/bin/env bash
# Installs what a fresh machine lacks for the build: m4, which rug's bundled GMP/MPFR build
# needs (Debian's GMP is too old for rug's system-library mode). Idempotent and quiet.
set -euo pipefail
if ! command -v m4 >/dev/null 2>&1; then
    echo "setup: installing m4 (needed to build the bundled GMP/MPFR)" >&2
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq m4 >/dev/null
fi
command -v cargo >/dev/null 2>&1 || { echo "setup: cargo not found; install Rust stable" >&2; exit 1; }
