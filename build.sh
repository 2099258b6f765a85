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

# build_fmu NAME MODEL_DESCRIPTION STAGE SOURCE...: compile and package build/NAME.fmu
build_fmu() {
    local name=$1 description=$2 stage=$3
    shift 3
    rm -rf "$stage"
    mkdir -p "$stage/binaries/linux64" "$stage/sources"
    cp "$description" "$stage/modelDescription.xml"
    # The glider's documentation/index.html (FMI 2.0, section 2.1) is kept beside its sources.
    if [ "$name" = "$MODEL" ]; then cp -r fmu_src/documentation "$stage/documentation"; fi
    # The C variable table is generated from modelDescription.xml, never written by hand.
    "$PYTHON" fmu_src/generate_variables.py "$description" "$stage/sources/model_variables.h"
    cp "$@" "$stage/sources/"
    # -Wl,--no-undefined: libm must be linked here, not borrowed from the host process.
    "$CC" -std=c99 -O3 -fPIC -shared -fvisibility=hidden \
        -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion \
        -I "$FMI_HEADERS" -I "$stage/sources" \
        "$stage"/sources/*.c -o "$stage/binaries/linux64/$name.so" -Wl,--no-undefined -lm
    zip_folder "$stage" "$BUILD/$name.fmu"
    echo "built $BUILD/$name.fmu"
}

zip_folder() {
    "$PYTHON" - "$1" "$2" <<'PY'
import os, sys, zipfile
folder, target = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as z:
    for path, _, files in sorted(os.walk(folder)):
        for name in sorted(files):
            z.write(os.path.join(path, name), os.path.relpath(os.path.join(path, name), folder))
PY
}

build_fmu "$MODEL" modelDescription.xml "$STAGE" fmu_src/*.c fmu_src/*.h
build_fmu BallastController controller_src/modelDescription.xml "$BUILD/controller_fmu" \
    controller_src/*.c fmu_src/fmi2_support.c fmu_src/fmi2_support.h fmu_src/variable_table.h

# The mission as a system of the two FMUs (SSP 1.0): the structure is systems/SystemStructure.ssd.
rm -rf "$BUILD/ssp"
mkdir -p "$BUILD/ssp/resources"
cp systems/SystemStructure.ssd "$BUILD/ssp/"
cp "$BUILD/$MODEL.fmu" "$BUILD/BallastController.fmu" "$BUILD/ssp/resources/"
zip_folder "$BUILD/ssp" systems/mission.ssp
echo "built systems/mission.ssp"
