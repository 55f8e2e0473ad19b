#!/usr/bin/env bash
# Build interThermocapillaryFoam (foam-cases/solvers/interThermocapillaryFoam: interFoam + the
# energy equation + the Marangoni force, spec §4.7 Eqs. 80-83) against Debian's OpenFOAM v1912
# libraries (idempotent; called by scripts/setup.sh).
#
# Debian's openfoam ships binaries and libraries but no headers and no wmake, so this script:
#   1. adds a deb-src entry for the suites of /etc/apt/sources.list.d/debian.sources when none
#      exists (/etc/apt/sources.list.d/pddo-deb-src.sources), and fetches the source package of
#      the installed version (`apt-get source --download-only openfoam=VERSION`, checked against
#      `dpkg -s openfoam`) into the cache folder;
#   2. unpacks only what the build reads (wmake, etc, bin, src and the VoF solver headers);
#   3. builds the wmake tools (lemon, wmkdepend: C and C++, build-essential) and the lnInclude
#      folders (wmakeLnInclude) of the libraries the solver includes;
#   4. compiles the solver with wmake as an unprivileged user (OpenFOAM does not compile as root;
#      the user `foambuild` is created when the script runs as root) against /usr/lib/lib*.so,
#      with Debian's build settings (linux64Gcc, double precision, 32-bit labels);
#   5. installs the binary as /usr/local/bin/interThermocapillaryFoam when run as root (and
#      always keeps it at CACHE/bin/interThermocapillaryFoam).
# Everything is cached in CACHE (default .openfoam-src/ of the repository, git-ignored,
# override with PDDO_OPENFOAM_CACHE): a second call only recompiles what changed (seconds).
# Prints the elapsed time of each stage and the path of the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO="$PWD"
SOLVER=interThermocapillaryFoam
SOLVER_SRC="$REPO/foam-cases/solvers/$SOLVER"
CACHE="${PDDO_OPENFOAM_CACHE:-$REPO/.openfoam-src}"
BUILD_USER="${PDDO_OPENFOAM_BUILD_USER:-foambuild}"
JOBS="${PDDO_OPENFOAM_JOBS:-2}"
START=$SECONDS
stage() { echo "build_openfoam_solver: [$((SECONDS - START)) s] $*"; }

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# --- the unprivileged build user ------------------------------------------------------------
# It owns the cache; when a parent folder of the repository is closed to other users the cache
# moves to /var/cache/pddo-openfoam (unless PDDO_OPENFOAM_CACHE names one).
mkdir -p "$CACHE"
RUN=()
if [ "$(id -u)" -eq 0 ]; then
    if ! id "$BUILD_USER" >/dev/null 2>&1; then
        stage "creating the build user $BUILD_USER"
        useradd --system --no-create-home --shell /usr/sbin/nologin "$BUILD_USER"
    fi
    RUN=(runuser -u "$BUILD_USER" --)
    chown -R "$BUILD_USER" "$CACHE"
    if ! "${RUN[@]}" test -w "$CACHE"; then
        if [ -n "${PDDO_OPENFOAM_CACHE:-}" ]; then
            echo "build_openfoam_solver: the build user $BUILD_USER cannot write $CACHE (PDDO_OPENFOAM_CACHE)" >&2
            exit 1
        fi
        CACHE=/var/cache/pddo-openfoam
        stage "$BUILD_USER cannot reach the repository's folder: cache in $CACHE"
        mkdir -p "$CACHE"
        chown -R "$BUILD_USER" "$CACHE"
    fi
fi

VERSION="$(dpkg-query -W -f '${Version}' openfoam 2>/dev/null || true)"
if [ -z "$VERSION" ]; then
    echo "build_openfoam_solver: Debian's openfoam is not installed (scripts/setup.sh installs it)" >&2
    exit 1
fi
SOURCE_VERSION="$(dpkg-query -W -f '${source:Version}' openfoam)"   # 1912.200626-1 (no +b1)
UPSTREAM="${SOURCE_VERSION%-*}"                                       # 1912.200626
TREE="$CACHE/openfoam-OpenFOAM-v$UPSTREAM"

# --- 1. the source package of the installed version -------------------------------------------
TARBALL="$CACHE/openfoam_$UPSTREAM.orig.tar.bz2"
if [ ! -s "$TARBALL" ]; then
    need=()
    for pkg in build-essential dpkg-dev; do
        dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
    done
    if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
        stage "adding a deb-src entry (/etc/apt/sources.list.d/pddo-deb-src.sources)"
        # the same URIs, suites, components and keys as the deb entries, with Types: deb-src
        sed -n '/^Types:/,/^$/p' /etc/apt/sources.list.d/debian.sources \
            | sed 's/^Types:.*/Types: deb-src/' \
            | as_root tee /etc/apt/sources.list.d/pddo-deb-src.sources >/dev/null
    fi
    stage "apt-get update"
    as_root apt-get update -qq
    if [ ${#need[@]} -gt 0 ]; then
        stage "installing ${need[*]} (apt)"
        DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "${need[@]}" >/dev/null
    fi
    stage "apt-get source --download-only openfoam=$SOURCE_VERSION"
    (cd "$CACHE" && apt-get source --download-only -qq "openfoam=$SOURCE_VERSION" 2>&1 | grep -v '^W: Download is performed unsandboxed' || true)
    [ -s "$TARBALL" ] || { echo "build_openfoam_solver: apt-get source did not fetch $TARBALL" >&2; exit 1; }
fi
for tool in cc c++ make; do
    command -v "$tool" >/dev/null || { echo "build_openfoam_solver: $tool missing (apt-get install build-essential)" >&2; exit 1; }
done

# --- 2. the parts of the tree the build reads -------------------------------------------------
TOP="openfoam-OpenFOAM-v$UPSTREAM"
if [ ! -f "$TREE/.pddo-unpacked" ]; then
    stage "unpacking wmake, etc, bin, src and the VoF headers of $TARBALL"
    rm -rf "$TREE"
    nice tar -xjf "$TARBALL" -C "$CACHE" "$TOP/wmake" "$TOP/etc" "$TOP/bin" "$TOP/src" "$TOP/META-INFO" \
        "$TOP/applications/solvers/multiphase/VoF"
    touch "$TREE/.pddo-unpacked"
fi
[ "$(id -u)" -eq 0 ] && chown -R "$BUILD_USER" "$CACHE"

# Debian's build settings (debian/rules of the source package): linux64Gcc, DP, Int32.
ENV=(env -i PATH="$TREE/wmake:/usr/bin:/bin" HOME="$CACHE" LANG=C
    WM_PROJECT=OpenFOAM WM_PROJECT_DIR="$TREE" WM_DIR="$TREE/wmake" WM_ARCH=linux64
    WM_COMPILER=Gcc WM_COMPILER_TYPE=system WM_COMPILER_LIB_ARCH=64 WM_COMPILE_OPTION=Opt
    WM_PRECISION_OPTION=DP WM_LABEL_SIZE=32 WM_LABEL_OPTION=Int32 WM_OPTIONS=linux64Gcc
    WM_OSTYPE=POSIX WM_MPLIB=SYSTEMOPENMPI WM_NCOMPPROCS="$JOBS" WM_QUIET=1
    FOAM_SRC="$TREE/src" FOAM_SOLVERS="$TREE/applications/solvers" FOAM_LIBBIN=/usr/lib
    FOAM_USER_APPBIN="$CACHE/bin" PDDO_FOAM_CACHE="$CACHE")

# --- 3. wmake tools and lnInclude folders -----------------------------------------------------
if [ ! -x "$TREE/platforms/tools/linux64Gcc/wmkdepend" ]; then
    stage "building the wmake tools (lemon, wmkdepend)"
    "${RUN[@]}" "${ENV[@]}" nice make -s -C "$TREE/wmake/src" >/dev/null
fi
LNINCLUDE=(OpenFOAM OSspecific/POSIX finiteVolume meshTools sampling
    transportModels/incompressible transportModels/interfaceProperties
    transportModels/twoPhaseMixture transportModels/immiscibleIncompressibleTwoPhaseMixture
    TurbulenceModels/turbulenceModels TurbulenceModels/incompressible)
for lib in "${LNINCLUDE[@]}"; do
    if [ ! -d "$TREE/src/$lib/lnInclude" ]; then
        stage "wmakeLnInclude src/$lib"
        "${RUN[@]}" "${ENV[@]}" "$TREE/wmake/wmakeLnInclude" -s "$TREE/src/$lib" >/dev/null
    fi
done

# --- 4. the solver ----------------------------------------------------------------------------
# A copy of the sources the build user owns (wmake writes Make/linux64Gcc next to Make/files);
# cp -p keeps the times, so wmake recompiles only what changed.
WORK="$CACHE/build/$SOLVER"
mkdir -p "$WORK"
(cd "$WORK" && find . -type f ! -path './Make/linux64Gcc/*' -print) | while read -r f; do
    [ -e "$SOLVER_SRC/$f" ] || rm -f "$WORK/$f"
done
(cd "$SOLVER_SRC" && find . -type f -print) | while read -r f; do
    mkdir -p "$WORK/$(dirname "$f")"
    cmp -s "$SOLVER_SRC/$f" "$WORK/$f" || cp -p "$SOLVER_SRC/$f" "$WORK/$f"
done
[ "$(id -u)" -eq 0 ] && chown -R "$BUILD_USER" "$CACHE"
stage "wmake $SOLVER (-j$JOBS)"
if ! "${RUN[@]}" "${ENV[@]}" nice "$TREE/wmake/wmake" -j"$JOBS" -s "$WORK" > "$CACHE/build/wmake.log" 2>&1; then
    tail -40 "$CACHE/build/wmake.log" >&2
    echo "build_openfoam_solver: wmake failed, see $CACHE/build/wmake.log" >&2
    exit 1
fi
BINARY="$CACHE/bin/$SOLVER"
[ -x "$BINARY" ] || { echo "build_openfoam_solver: $BINARY was not written (see $CACHE/build/wmake.log)" >&2; exit 1; }

# --- 5. install ---------------------------------------------------------------------------------
if [ "$(id -u)" -eq 0 ]; then
    cmp -s "$BINARY" "/usr/local/bin/$SOLVER" || install -m 755 "$BINARY" "/usr/local/bin/$SOLVER"
    BINARY="/usr/local/bin/$SOLVER"
fi
stage "done: $BINARY"
