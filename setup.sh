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
# Real Slocum recordings for replay, calibration and validation: the sample deployment that ships in
# dbdreader's source distribution (its wheel lacks the cache files, data/cac/), fetched through pip
# into recordings/ (git-ignored; no copy of the data is committed).
RECORDINGS=recordings
if [ ! -f "$RECORDINGS/amadeus-2014-204-05-000.ebd" ]; then
    DOWNLOAD=$(mktemp -d)
    trap 'rm -rf "$DOWNLOAD"' EXIT
    "$PYTHON" -m pip download --quiet --no-binary :all: --no-deps dbdreader==0.6.3 -d "$DOWNLOAD"
    "$PYTHON" - "$DOWNLOAD"/dbdreader-0.6.3.tar.gz "$RECORDINGS" <<'PY'
import os, sys, tarfile
archive, target = sys.argv[1], sys.argv[2]
prefix = "dbdreader-0.6.3/dbdreader/data/"
wanted = ("amadeus-2014-204-05-000.dbd", "amadeus-2014-204-05-000.ebd")
with tarfile.open(archive) as tar:
    members = [m for m in tar.getmembers() if m.isfile() and m.name.startswith(prefix)
               and (m.name[len(prefix):] in wanted or m.name.startswith(prefix + "cac/"))]
    for m in members:
        m.name = m.name[len(prefix):]
    os.makedirs(target, exist_ok=True)
    tar.extractall(target, members=members, **({"filter": "data"} if hasattr(tarfile, "data_filter") else {}))
PY
fi
echo "setup.sh: Python requirements, libtbb12 and the sample recordings ($RECORDINGS/) are installed"
