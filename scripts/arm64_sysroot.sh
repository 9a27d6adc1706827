#!/usr/bin/env bash
# The arm64 sysroot of the aarch64 cross build (scripts/test_arm64.sh, scripts/run_arm64.sh):
# Debian 12's own arm64 packages (ROS, OpenCV, yaml-cpp, GoogleTest, Eigen and what they
# depend on) extracted into a folder by mmdebstrap --variant=extract: no package scripts run,
# nothing is installed on this machine. (Not through multiarch: arm64 OpenCV -dev packages
# beside the amd64 ones make apt remove the amd64 OpenCV, cv_bridge and image_proc.)
#   scripts/arm64_sysroot.sh        ends with <repo>/.build_arm64/sysroot -> the sysroot
# The sysroot is kept in a cache outside the clone, $EMBEDDED_STEREO_ARM64_CACHE (default
# /var/cache/embedded_stereo, or <repo>/.build_arm64/cache where that is not writable), in a
# folder named after the hash of PACKAGES and the fix-ups below: a clone reuses it, and a
# change of the list makes a new one (older ones are removed). About 2 minutes and 1.6 GB.
# The packages come from the mirrors of this machine's apt sources;
# EMBEDDED_STEREO_ARM64_MIRROR and EMBEDDED_STEREO_ARM64_SECURITY_MIRROR name others.
set -euo pipefail
export PATH=/usr/bin:/usr/sbin:/bin:/sbin:$PATH
export DEBIAN_FRONTEND=noninteractive

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$REPO/.build_arm64"
# The mirrors: this machine's own apt sources (the Debian archive and its security archive,
# the suites bookworm and bookworm-security), unless the environment names others.
apt_source() {  # apt_source SUITE: the first URI of the host's apt sources that serves SUITE
  /usr/bin/python3 - "$1" <<'PYTHON'
import glob
import sys

suite = sys.argv[1]
# deb822 files: stanzas of "Key: value" lines.
for path in sorted(glob.glob("/etc/apt/sources.list.d/*.sources")):
    for stanza in open(path, encoding="utf-8").read().split("\n\n"):
        fields = {}
        for line in stanza.splitlines():
            if ":" in line and not line.lstrip().startswith("#"):
                key, value = line.split(":", 1)
                fields[key.strip()] = value.split()
        if "deb" in fields.get("Types", []) and suite in fields.get("Suites", []) and fields.get("URIs"):
            print(fields["URIs"][0])
            sys.exit(0)
# One-line sources: deb [options] URI SUITE COMPONENTS...
for path in ["/etc/apt/sources.list"] + sorted(glob.glob("/etc/apt/sources.list.d/*.list")):
    try:
        lines = open(path, encoding="utf-8").read().splitlines()
    except OSError:
        continue
    for line in lines:
        words = line.split("#", 1)[0].split()
        if words[:1] == ["deb"]:
            words = [w for w in words[1:] if not w.startswith("[") and not w.endswith("]")]
            if len(words) >= 2 and words[1] == suite:
                print(words[0])
                sys.exit(0)
sys.exit(1)
PYTHON
}
MIRROR="${EMBEDDED_STEREO_ARM64_MIRROR:-$(apt_source bookworm || true)}"
SECURITY_MIRROR="${EMBEDDED_STEREO_ARM64_SECURITY_MIRROR:-$(apt_source bookworm-security || true)}"
if [[ -z "$MIRROR" || -z "$SECURITY_MIRROR" ]]; then
  echo "arm64_sysroot: no apt source of Debian 12 (bookworm, bookworm-security) in /etc/apt;" \
       "set EMBEDDED_STEREO_ARM64_MIRROR and EMBEDDED_STEREO_ARM64_SECURITY_MIRROR"
  exit 1
fi

# What the build needs from arm64 (apt adds their dependencies): the -dev packages of
# CMakeLists.txt's find_package()s, as scripts/install_deps.sh lists them for amd64, and the C
# library's (the C++ headers and libstdc++ come with the cross compiler).
PACKAGES=(
  libc6-dev libstdc++-12-dev
  catkin ros-message-generation ros-message-runtime
  libroscpp-dev libnodeletlib-dev pluginlib-dev librosbag-dev librostest-dev
  libstd-msgs-dev libsensor-msgs-dev libstereo-msgs-dev libgeometry-msgs-dev libstd-srvs-dev
  # the .msg files that this package's messages use (gencpp reads them)
  ros-std-msgs ros-sensor-msgs ros-stereo-msgs ros-geometry-msgs ros-std-srvs
  libimage-transport-dev libcv-bridge-dev libimage-geometry-dev libmessage-filters-dev
  libcamera-info-manager-dev libdynamic-reconfigure-config-init-mutex-dev libdiagnostic-updater-dev
  libtf2-ros-dev libtf2-sensor-msgs-dev libtf2-geometry-msgs-dev libtf2-eigen-dev
  libopencv-dev libeigen3-dev libyaml-cpp-dev libgtest-dev libbenchmark-dev
)
# Bump when the fix-ups below change: the hash names the sysroot.
FIXUPS_VERSION=2

mkdir -p "$OUT"
CACHE="${EMBEDDED_STEREO_ARM64_CACHE:-/var/cache/embedded_stereo}"
if ! mkdir -p "$CACHE" 2>/dev/null || [[ ! -w "$CACHE" ]]; then
  CACHE="$OUT/cache"
  mkdir -p "$CACHE"
fi
KEY="$(printf '%s\n' "${PACKAGES[@]}" "$MIRROR" "$SECURITY_MIRROR" "fixups $FIXUPS_VERSION" | sha256sum | cut -c1-16)"
SYSROOT="$CACHE/arm64-sysroot-$KEY"

link_sysroot() {
  ln -sfn "$SYSROOT" "$OUT/sysroot"
  echo "arm64_sysroot: $OUT/sysroot -> $SYSROOT"
}

# One maker at a time (two clones on one machine share the cache).
exec 9>"$CACHE/arm64-sysroot.lock"
flock 9
if [[ -f "$SYSROOT/.embedded_stereo_sysroot" ]]; then
  echo "arm64_sysroot: reusing $SYSROOT ($(cat "$SYSROOT/.embedded_stereo_sysroot"))"
  link_sysroot
  exit 0
fi

# The tools: mmdebstrap (and apt, here already).
if ! command -v mmdebstrap >/dev/null; then
  SUDO=()
  if [[ "$(id -u)" -ne 0 ]]; then SUDO=(sudo -E); fi
  "${SUDO[@]}" apt-get update -q
  "${SUDO[@]}" apt-get install -y -q --no-install-recommends mmdebstrap </dev/null
fi

started=$(date +%s)
echo "arm64_sysroot: making $SYSROOT (${#PACKAGES[@]} packages and their dependencies, from $MIRROR)"
rm -rf "$SYSROOT.partial"
include="$(IFS=,; echo "${PACKAGES[*]}")"
if ! mmdebstrap --variant=extract --architectures=arm64 --aptopt='APT::Install-Recommends "false"' \
      --include="$include" bookworm "$SYSROOT.partial" \
      "deb $MIRROR bookworm main" "deb $MIRROR bookworm-updates main" \
      "deb $SECURITY_MIRROR bookworm-security main" </dev/null > "$CACHE/arm64-sysroot.log" 2>&1; then
  tail -30 "$CACHE/arm64-sysroot.log"
  echo "arm64_sysroot: mmdebstrap failed (log $CACHE/arm64-sysroot.log)"
  rm -rf "$SYSROOT.partial"
  exit 1
fi

# Fix-ups for a sysroot that is not installed (no package scripts ran, it is not at /):
/usr/bin/python3 - "$SYSROOT.partial" "$SYSROOT" <<'PYTHON'
import glob
import os
import re
import sys

root, final = sys.argv[1], sys.argv[2]
# 1. Absolute links (usr/lib/aarch64-linux-gnu/libz.so -> /lib/...) point into this machine's
#    own folders: make them relative, inside the sysroot.
for folder, dirs, files in os.walk(root):
    for name in dirs + files:
        path = os.path.join(folder, name)
        if os.path.islink(path):
            target = os.readlink(path)
            if target.startswith("/"):
                os.unlink(path)
                os.symlink(os.path.relpath(root + target, folder), path)
# 2. BLAS and LAPACK are chosen by update-alternatives, which did not run: the links that it
#    makes (libblas.so.3 -> blas/libblas.so.3, ...), OpenBLAS first where it is there.
lib = os.path.join(root, "usr/lib/aarch64-linux-gnu")
for kind in ("blas", "lapack"):
    for provider in ("openblas-pthread", "openblas-openmp", "openblas-serial", "blis-pthread", "atlas", kind):
        found = sorted(glob.glob(os.path.join(lib, provider, f"lib{kind}.so*")))
        if found:
            for path in found:
                link = os.path.join(lib, os.path.basename(path))
                if not os.path.lexists(link):
                    os.symlink(os.path.relpath(path, lib), link)
            break
# 3. catkin's package configs name their library folder and some include folders as absolute
#    paths of the machine they are installed on; here those are the sysroot's. (The bare
#    /usr/include stays: the compiler has it already, from the sysroot.)
configs = glob.glob(os.path.join(root, "usr/lib/aarch64-linux-gnu/cmake/*/*.cmake")) + \
          glob.glob(os.path.join(root, "usr/share/*/cmake/*.cmake"))
for path in configs:
    if os.path.islink(path):
        continue
    with open(path, encoding="utf-8", errors="surrogateescape") as f:
        text = f.read()
    new = text.replace("foreach(path /usr/lib/aarch64-linux-gnu)",
                       f"foreach(path {final}/usr/lib/aarch64-linux-gnu)")
    new = re.sub(r'^(\s*(?:set\(|list\(APPEND )\w*(?:_include_dirs|_INCLUDE_DIRS) ".*)$',
                 lambda m: re.sub(r'(["; ])/usr/include/', r'\1' + final.replace('\\', r'\\') + '/usr/include/', m.group(1)),
                 new, flags=re.M)
    if new != text:
        with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(new)
PYTHON

packages=$(ls "$SYSROOT.partial/usr/share/doc" | wc -l)
echo "$packages packages, made $(date -u +%Y-%m-%dT%H:%MZ) in $(( $(date +%s) - started )) s" \
  > "$SYSROOT.partial/.embedded_stereo_sysroot"
mv "$SYSROOT.partial" "$SYSROOT"
# Older sysroots (another package list) go.
for old in "$CACHE"/arm64-sysroot-*; do
  if [[ -d "$old" && "$old" != "$SYSROOT" ]]; then rm -rf "$old"; fi
done
echo "arm64_sysroot: made $SYSROOT: $(cat "$SYSROOT/.embedded_stereo_sysroot"), $(du -sh "$SYSROOT" | cut -f1)"
link_sysroot
