#!/usr/bin/env bash
# Install what the FMU, the harness and the tests need: the Python requirements, and
# Intel TBB's runtime (libtbb.so.12), which the Ecos engine (ecospy) loads.
set -euo pipefail
cd "$(dirname "$0")"

PYTHON=${PYTHON:-python3}
"$PYTHON" -m pip install --quiet -r requirements.txt

if ! ldconfig -p 2>/dev/null | grep -q 'libtbb\.so\.12'; then
    if command -v apt-get >/dev/null; then
        SUDO=""
        [ "$(id -u)" -eq 0 ] || SUDO="sudo"
        $SUDO apt-get update -qq
        $SUDO apt-get install -y -qq libtbb12 >/dev/null
    else
        echo "setup.sh: install Intel TBB's runtime (libtbb.so.12) by hand: the Ecos tests need it" >&2
        exit 1
    fi
fi
echo "setup.sh: Python requirements and libtbb12 are installed"
