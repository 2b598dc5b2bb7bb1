#!/usr/bin/env bash
# Set up a Debian 12 (FreeCAD 0.20.2) or Debian 13 (FreeCAD 1.0) machine for SubdivWorkbench: system
# packages, openmesh, the FreeCAD Mod link. Idempotent and quick when everything is there already.
# Run as root (or with sudo available). `make test-freecad1` runs it inside a Debian 13 chroot.
#   bash scripts/setup.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON=/usr/bin/python3      # FreeCAD's interpreter; the python3 on PATH may be another one
PACKAGES=(freecad-python3 python3-numpy python3-scipy python3-pytest python3-hypothesis
          python3-matplotlib python3-numba python3-pip python3-dev cmake g++ make xvfb xauth
          xdotool       # X-server mouse events: tests/gui/cage_edit_gui_script.py
          libosd-dev)   # OpenSubdiv: benchmarks/bench_opensubdiv.py, tests/core/osd_reference

say() { echo "setup: $*"; }

SUDO=""
if [ "$(id -u)" != 0 ]; then
    if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; fi
fi

# 1. Debian packages (skipped when all are installed)
missing=()
for p in "${PACKAGES[@]}"; do
    status="$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
    [ "$status" = "install ok installed" ] || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
    say "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update
    $SUDO apt-get install -y "${missing[@]}"
else
    say "Debian packages present"
fi

# 2. openmesh (PyPI has no wheel for Python 3.11 or 3.13: pip builds it, cmake + g++, 2-5 minutes)
if "$PYTHON" -c "import openmesh" >/dev/null 2>&1; then
    say "openmesh present"
else
    say "building openmesh with pip (takes a few minutes)"
    if [ "$(id -u)" = 0 ]; then
        "$PYTHON" -m pip install --break-system-packages openmesh
    else
        "$PYTHON" -m pip install --user --break-system-packages openmesh
    fi
    "$PYTHON" -c "import openmesh"
fi

# 3. FreeCAD finds the workbench through a link in the user's Mod folder
HOME_DIR="${HOME:-$(getent passwd "$(id -u)" | cut -d: -f6)}"
MOD="$HOME_DIR/.local/share/FreeCAD/Mod"
LINK="$MOD/SubdivWorkbench"
mkdir -p "$MOD"
if [ -L "$LINK" ]; then
    if [ "$(readlink "$LINK")" != "$ROOT" ]; then
        say "replacing stale link $LINK -> $(readlink "$LINK")"
        ln -sfn "$ROOT" "$LINK"
    fi
elif [ -e "$LINK" ]; then
    say "WARNING: $LINK exists and is not a link; left alone (FreeCAD loads that copy)"
else
    ln -s "$ROOT" "$LINK"
fi
say "FreeCAD Mod link $LINK -> $(readlink "$LINK" 2>/dev/null || echo '?')"
