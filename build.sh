#!/usr/bin/env bash
# Build the glider FMU: build/Glider.fmu with modelDescription.xml,
# binaries/linux64/Glider.so and sources/ (so fmpy can rebuild it elsewhere).
set -euo pipefail
cd "$(dirname "$0")"

PYTHON=${PYTHON:-python3}
CC=${CC:-cc}
MODEL=Glider
BUILD=build
STAGE=$BUILD/fmu

command -v "$PYTHON" >/dev/null || { echo "build.sh: $PYTHON not found (install Python 3)" >&2; exit 1; }
command -v "$CC" >/dev/null || { echo "build.sh: C compiler '$CC' not found (install gcc, or set CC)" >&2; exit 1; }
FMI_HEADERS=$("$PYTHON" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))' 2>/dev/null) || {
    echo "build.sh: fmpy is not installed for $PYTHON; run: $PYTHON -m pip install -r requirements.txt" >&2; exit 1; }
[ -f "$FMI_HEADERS/fmi2Functions.h" ] || { echo "build.sh: no fmi2Functions.h in $FMI_HEADERS" >&2; exit 1; }

rm -rf "$STAGE"
mkdir -p "$STAGE/binaries/linux64" "$STAGE/sources"
cp modelDescription.xml "$STAGE/"
# The C variable table is generated from modelDescription.xml, never written by hand.
"$PYTHON" fmu_src/generate_variables.py modelDescription.xml "$STAGE/sources/model_variables.h"
cp fmu_src/*.c fmu_src/*.h "$STAGE/sources/"

# -Wl,--no-undefined: libm must be linked here, not borrowed from the host process.
"$CC" -std=c99 -O2 -fPIC -shared -fvisibility=hidden \
    -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion \
    -I "$FMI_HEADERS" -I "$STAGE/sources" \
    "$STAGE"/sources/*.c -o "$STAGE/binaries/linux64/$MODEL.so" -Wl,--no-undefined -lm

"$PYTHON" - "$STAGE" "$BUILD/$MODEL.fmu" <<'PY'
import os, sys, zipfile
stage, target = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as z:
    for folder, _, files in sorted(os.walk(stage)):
        for name in sorted(files):
            path = os.path.join(folder, name)
            z.write(path, os.path.relpath(path, stage))
PY
echo "built $BUILD/$MODEL.fmu"
