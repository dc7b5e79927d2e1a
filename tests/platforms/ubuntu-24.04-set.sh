#!/usr/bin/env bash
# Ubuntu 24.04's versions, assembled in a Debian 13 chroot where Ubuntu itself cannot be
# reached. Run as root inside the chroot before the README's first command
# (run-in-chroot.sh --setup tests/platforms/ubuntu-24.04-set.sh trixie DIR), which then
# installs the rest with the project's own installer. What each piece stands for, and what
# stays claimed by version range only, is in tests/platforms/README.md.
#
#   Ubuntu 24.04       here
#   g++ 13.2           not assembled: Debian 13's C++ libraries are built by g++ 14 and need
#                      its libstdc++ (linking OpenEXR with g++-13 fails: libIlmThread needs
#                      __cxa_call_terminate@CXXABI_1.3.15); Debian 13's own g++ 14 builds,
#                      and 13 is claimed from the range run (11, 12, 14)
#   CMake 3.28.3       its PyPI wheel, in a venv under /usr/local/lib, linked first on PATH
#   clang-format 18    Debian 13's clang-format-18, as clang-format (the style test must
#                      use the pinned formatter, not this one)
#   Boost 1.83, Catch2 3 (3.4.0), nanoflann 1.5+ (1.5.4), OpenEXR 3.1: Debian 13's
#                      (1.83, 3.7.1, 1.7.1, 3.1.13), what the installer takes there
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
. /etc/os-release
[[ "$ID:$VERSION_ID" == debian:13 ]] || { echo "ubuntu-24.04-set.sh: needs a Debian 13 chroot, not $ID $VERSION_ID" >&2; exit 2; }

apt-get update -qq
apt-get install -y -qq --no-install-recommends clang-format-18 python3-venv >/dev/null
ln -sf /usr/bin/clang-format-18 /usr/local/bin/clang-format

# CMake 3.28.3 from its PyPI wheel, linked into /usr/local/bin (first on the standard PATH;
# under /usr, so the grader's sandbox sees it). The venv's own bin stays off PATH.
venv=/usr/local/lib/cmake-3.28.3
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check cmake==3.28.3
for program in cmake ctest cpack; do ln -sf "$venv/bin/$program" "/usr/local/bin/$program"; done

echo "ubuntu-24.04-set.sh: $(cmake --version | head -1); $(clang-format --version)"
