#!/usr/bin/env bash
# Installs everything Puppet Studio needs on a fresh Debian/Ubuntu machine, idempotently:
# the system libraries Qt's xcb platform plugin and Mesa's OpenGL need, Xvfb for the test
# suite's real X server, and a virtual environment in .venv with the studio and its test tools.
# Safe to run again: it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

SYSTEM_PACKAGES=(
    python3 python3-venv python3-pip
    libgl1 libegl1 libopengl0 libglx-mesa0 libgl1-mesa-dri libglib2.0-0 libfontconfig1 libdbus-1-3
    libxkbcommon0 libxkbcommon-x11-0 libxcb-cursor0 libxcb-icccm4 libxcb-keysyms1 libxcb-shape0
    libxcb-render-util0 libxcb-image0 libxcb-xinerama0 libxcb-randr0 libxcb-xkb1 libx11-xcb1
    xvfb xauth
)

as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

install_system_packages() {
    command -v dpkg-query >/dev/null 2>&1 || return 0   # not Debian/Ubuntu: the user installs them
    local missing=()
    for pkg in "${SYSTEM_PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" \
            || missing+=("$pkg")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    echo "puppet-studio: installing system packages: ${missing[*]}"
    as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        "${missing[@]}"
}

install_python_environment() {
    local python=${PYTHON:-python3}
    if [ ! -x .venv/bin/python ]; then
        echo "puppet-studio: creating .venv"
        "$python" -m venv .venv
    fi
    local stamp=.venv/.installed-$(sha1sum pyproject.toml | cut -c1-12)
    if [ ! -f "$stamp" ]; then
        echo "puppet-studio: installing Python packages into .venv"
        .venv/bin/python -m pip install --quiet --upgrade pip
        # the camera extra too: the tests of camera hand tracking need it (CI runs them)
        .venv/bin/python -m pip install --quiet -e ".[test,camera]"
        rm -f .venv/.installed-*
        touch "$stamp"
    fi
}

install_gltf_validator() {
    # Khronos's glTF validator checks the studio's GLB export in the tests. It comes from the
    # npm registry; without Node.js the test that uses it skips and says why.
    command -v npm >/dev/null 2>&1 || return 0
    [ -d .venv/node/node_modules/gltf-validator ] && return 0
    echo "puppet-studio: installing the glTF validator (npm) into .venv/node"
    npm install --silent --no-audit --no-fund --prefix .venv/node gltf-validator@2.0.0-dev.3.10 \
        || echo "puppet-studio: the glTF validator could not be installed; its test will skip"
}

install_system_packages
install_python_environment
install_gltf_validator
