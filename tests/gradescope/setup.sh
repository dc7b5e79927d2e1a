#!/usr/bin/env bash
# Gradescope's setup.sh: runs once, as root, while Gradescope builds the autograder's image,
# with the autograder zip unpacked in /autograder/source (tools/make_gradescope_zip.py makes
# the zip: this repository's files, this script and run_autograder at its root).
#
# 1. Installs what .ci/debian-packages.txt lists, unless every package is there already.
# 2. Builds the project in /autograder/source/build (build/bin/grade, the framework, the
#    reference), as README.md's first command does; about a minute on 2 cores.
#
# The packages are Debian 12's. Gradescope's images are Ubuntu: there the versioned Boost
# names are mapped to Ubuntu's unversioned ones (Boost >= 1.81 is needed: Ubuntu 24.04's
# 1.83 suits, 22.04's 1.74 does not), and Catch2 must be version 2 (24.04's package is 3).
#
#   CAUSTIC_GRADESCOPE_ROOT      instead of /autograder (tests/gradescope/test_gradescope.py)
#   CAUSTIC_GRADESCOPE_PREBUILT  an existing build directory to use instead of building
set -euo pipefail
root="${CAUSTIC_GRADESCOPE_ROOT:-/autograder}"
cd "$root/source"

mapfile -t packages < <(grep -v '^#' .ci/debian-packages.txt | grep -v '^[[:space:]]*$')
missing=()
for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}\n' "$package" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$package")
done
if ((${#missing[@]} == 0)); then
    echo "setup.sh: every package of .ci/debian-packages.txt is installed; no apt-get"
else
    echo "setup.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update
    if ! apt-get install -y --no-install-recommends "${missing[@]}"; then
        mapfile -t ubuntu < <(printf '%s\n' "${missing[@]}" | sed -E 's/^libboost(-[a-z-]+)?1\.[0-9]+-dev$/libboost\1-dev/')
        echo "setup.sh: retrying with Ubuntu's names: ${ubuntu[*]}"
        apt-get install -y --no-install-recommends "${ubuntu[@]}"
    fi
fi

if [[ -n "${CAUSTIC_GRADESCOPE_PREBUILT:-}" ]]; then
    echo "setup.sh: using the build in $CAUSTIC_GRADESCOPE_PREBUILT"
    rm -rf build
    ln -s "$CAUSTIC_GRADESCOPE_PREBUILT" build
else
    cmake --preset default
    cmake --build --preset default
fi
test -x build/bin/grade || { echo "setup.sh: build/bin/grade was not built" >&2; exit 1; }
echo "setup.sh: ready ($(pwd)/build/bin/grade)"
