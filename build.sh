#!/usr/bin/env bash
# Build the FMUs: build/Glider.fmu and build/BallastController.fmu, each with modelDescription.xml,
# binaries/linux64/<id>.so, binaries/win64/<id>.dll (cross-compiled with mingw-w64) and sources/
# (so fmpy can rebuild it elsewhere), documentation/index.html and model.png; the same two as FMI 3.0
# FMUs in build/fmi3/; then the SSP system of the two (systems/mission.ssp, and its FMI 3.0 twin
# systems/mission-fmi3.ssp) and the FMI cross-check tree build/cross-check/.
set -euo pipefail
cd "$(dirname "$0")"

PYTHON=${PYTHON:-python3}
CC=${CC:-cc}
WIN_CC=${WIN_CC:-x86_64-w64-mingw32-gcc}
MODEL=Glider
BUILD=build
STAGE=$BUILD/fmu
# The platforms an FMU is built for, binaries/<folder>:<toolchain of compile_binary>: build_fmu builds
# for $PLATFORMS. FMI 3.0 names the same two x86_64-linux and x86_64-windows.
FMI2_PLATFORMS="linux64:linux win64:windows"
FMI3_PLATFORMS="x86_64-linux:linux x86_64-windows:windows"

command -v "$PYTHON" >/dev/null || { echo "build.sh: $PYTHON not found (install Python 3)" >&2; exit 1; }
command -v "$CC" >/dev/null || { echo "build.sh: C compiler '$CC' not found (install gcc, or set CC)" >&2; exit 1; }
command -v "$WIN_CC" >/dev/null || {
    echo "build.sh: the Windows cross compiler '$WIN_CC' is missing: run ./setup.sh (it installs gcc-mingw-w64-x86-64)" >&2; exit 1; }
FMI_HEADERS=$("$PYTHON" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))' 2>/dev/null) || {
    echo "build.sh: fmpy is not installed for $PYTHON; run: $PYTHON -m pip install -r requirements.txt" >&2; exit 1; }
for header in fmi2Functions.h fmi3Functions.h; do
    [ -f "$FMI_HEADERS/$header" ] || { echo "build.sh: no $header in $FMI_HEADERS" >&2; exit 1; }
done

# One timestamp for all the build writes (generationDateAndTime, the zip entries): the last commit's,
# so that two builds of one commit are the same bytes.
SOURCE_DATE_EPOCH=${SOURCE_DATE_EPOCH:-$(git log -1 --format=%ct 2>/dev/null || date +%s)}
export SOURCE_DATE_EPOCH

WARNINGS=(-std=c99 -O3 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion)

# compile_binary TOOLCHAIN SOURCES_DIR OUTPUT: the FMU's shared library for one platform
compile_binary() {
    local toolchain=$1 sources=$2 output=$3
    case $toolchain in
    linux)
        # -Wl,--no-undefined: libm must be linked here, not borrowed from the host process.
        "$CC" "${WARNINGS[@]}" -fPIC -shared -fvisibility=hidden -I "$FMI_HEADERS" -I "$sources" \
            "$sources"/*.c -o "$output" -Wl,--no-undefined -lm ;;
    windows)
        # Only the fmi2* functions are exported (FMI2_Export is dllexport); libgcc is linked in, so the
        # DLL imports only KERNEL32 and msvcrt. mingw's type-generic isfinite() trips -Wfloat-conversion
        # in its own header, so that one warning is left to the Linux build of the same sources.
        "$WIN_CC" "${WARNINGS[@]}" -Wno-float-conversion -shared -I "$FMI_HEADERS" -I "$sources" \
            "$sources"/*.c -o "$output" -static-libgcc -s -Wl,--no-undefined -Wl,--no-insert-timestamp ;;
    *) echo "build.sh: unknown toolchain $toolchain" >&2; exit 1 ;;
    esac
}

library_suffix() { case $1 in linux) echo so ;; windows) echo dll ;; esac; }

# build_fmu NAME MODEL_DESCRIPTION STAGE PICTURE SOURCE...: compile for every platform, add what hosts
# show (tools/package_fmu.py: stamped modelDescription.xml, documentation/index.html with the
# documentation pages DOC_PAGES, model.png of PICTURE) and package $FMU_DIR/NAME.fmu. FMI_VERSION 3 makes
# the FMI 3.0 modelDescription.xml and sources/buildDescription.xml from the FMI 2.0 one.
build_fmu() {
    local name=$1 description=$2 stage=$3 picture=$4
    shift 4
    rm -rf "$stage"
    mkdir -p "$stage/sources"
    if [ "${FMI_VERSION:-2}" = 3 ]; then
        local files=() source
        for source in "$@"; do case $source in *.c) files+=("$(basename "$source")") ;; esac; done
        "$PYTHON" fmu_src/generate_fmi3.py "$description" "$stage/modelDescription.xml" \
            "$stage/sources/buildDescription.xml" "${files[@]}"
    else
        cp "$description" "$stage/modelDescription.xml"
    fi
    # The C variable table is generated from modelDescription.xml, never written by hand.
    "$PYTHON" fmu_src/generate_variables.py "$description" "$stage/sources/model_variables.h"
    cp "$@" "$stage/sources/"
    # The platforms' binaries compile side by side (one compiler each); any that fails fails the build.
    local platform folder toolchain jobs=()
    for platform in $PLATFORMS; do
        folder=${platform%%:*} toolchain=${platform##*:}
        mkdir -p "$stage/binaries/$folder"
        compile_binary "$toolchain" "$stage/sources" "$stage/binaries/$folder/$name.$(library_suffix "$toolchain")" &
        jobs+=($!)
    done
    local job failed=0
    for job in "${jobs[@]}"; do wait "$job" || failed=1; done
    [ "$failed" = 0 ] || { echo "build.sh: $name did not compile (above)" >&2; exit 1; }
    local pages=() page
    for page in "${DOC_PAGES[@]}"; do
        case $page in --*) pages+=("$page") ;; *) pages+=(--page "$page") ;; esac
    done
    "$PYTHON" tools/package_fmu.py "$stage" --picture "$picture" "${pages[@]}"
    mkdir -p "${FMU_DIR:-$BUILD}"
    zip_folder "$stage" "${FMU_DIR:-$BUILD}/$name.fmu"
    echo "built ${FMU_DIR:-$BUILD}/$name.fmu"
}

zip_folder() {
    "$PYTHON" - "$1" "$2" <<'PY'
import os, sys, time, zipfile
folder, target = sys.argv[1], sys.argv[2]
stamp = time.gmtime(max(int(os.environ["SOURCE_DATE_EPOCH"]), 315532800))[:6]  # zip dates start in 1980
with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as z:
    for path, _, files in sorted(os.walk(folder)):
        for name in sorted(files):
            entry = zipfile.ZipInfo(os.path.relpath(os.path.join(path, name), folder), stamp)
            entry.external_attr = 0o644 << 16
            with open(os.path.join(path, name), "rb") as f:
                z.writestr(entry, f.read(), zipfile.ZIP_DEFLATED)
PY
}

# Every FMU is a model (fmu_src/glider/, fmu_src/controller/: no FMI in them) behind one FMI layer
# (fmu_src/common/fmi2_layer.c or fmi3_layer.c) and the support both layers share.
COMMON=(fmu_src/common/fmu_support.c fmu_src/common/fmu_support.h fmu_src/common/fmu_states.c
        fmu_src/common/fmu_states.h fmu_src/common/fmu_model.h fmu_src/common/variable_table.h)

PLATFORMS=$FMI2_PLATFORMS
DOC_PAGES=(--intro docs/model.md docs/conformance.md docs/model-exchange.md)
build_fmu "$MODEL" modelDescription.xml "$STAGE" sawtooth fmu_src/glider/*.c fmu_src/glider/*.h \
    "${COMMON[@]}" fmu_src/common/fmi2_layer.c
DOC_PAGES=(docs/systems.md)
build_fmu BallastController fmu_src/controller/modelDescription.xml "$BUILD/controller_fmu" controller \
    fmu_src/controller/*.c "${COMMON[@]}" fmu_src/common/fmi2_layer.c

# The same models behind the FMI 3.0 layer: build/fmi3/Glider.fmu and build/fmi3/BallastController.fmu.
PLATFORMS=$FMI3_PLATFORMS FMI_VERSION=3 FMU_DIR=$BUILD/fmi3
DOC_PAGES=(--intro docs/model.md docs/fmi3.md docs/model-exchange.md)
build_fmu "$MODEL" modelDescription.xml "$BUILD/fmi3/fmu" sawtooth fmu_src/glider/*.c fmu_src/glider/*.h \
    "${COMMON[@]}" fmu_src/common/fmi3_layer.c
DOC_PAGES=(docs/systems.md docs/fmi3.md)
build_fmu BallastController fmu_src/controller/modelDescription.xml "$BUILD/fmi3/controller_fmu" controller \
    fmu_src/controller/*.c "${COMMON[@]}" fmu_src/common/fmi3_layer.c
unset FMI_VERSION FMU_DIR

# The mission as a system of the two FMUs (SSP 1.0): the structure is systems/SystemStructure.ssd, packed
# with the FMI 2.0 FMUs into systems/mission.ssp and with the FMI 3.0 ones into systems/mission-fmi3.ssp.
pack_system() {
    local stage=$1 fmus=$2 target=$3
    rm -rf "$stage"
    mkdir -p "$stage/resources"
    cp systems/SystemStructure.ssd "$stage/"
    cp "$fmus/$MODEL.fmu" "$fmus/BallastController.fmu" "$stage/resources/"
    zip_folder "$stage" "$target"
    echo "built $target"
}
pack_system "$BUILD/ssp" "$BUILD" systems/mission.ssp
pack_system "$BUILD/ssp3" "$BUILD/fmi3" systems/mission-fmi3.ssp

# The FMI cross-check tree of the glider: the FMU with its input, reference flight and options.
"$PYTHON" tools/cross_check.py --fmu "$BUILD/$MODEL.fmu" --out "$BUILD/cross-check" >/dev/null
echo "built $BUILD/cross-check"
