#!/usr/bin/env bash
# The installed libraries, Python module and Debian package (ctest package_install, issue 25):
#  1. `cmake --install BUILD --prefix TMP`; examples/consumer/ built against TMP through
#     find_package(sssval CONFIG) and through pkg-config prints the better dipole's Rd(r),
#     which must equal the installed binary's `sssval profile --model bd` bit for bit, and the
#     installed Python module (TMP/lib/python3/dist-packages) gives the same numbers;
#  2. `pip install .` into a fresh virtual environment (Debian's python3 -m venv, no index, no
#     network) makes `import sssval` work there without PYTHONPATH;
#  3. `cpack -G DEB` builds sssval_VERSION_ARCH.deb: its control file depends on the shared
#     libraries the binary links, and its contents, unpacked with `dpkg-deb -x` (no root, no
#     chroot), run: `profile`, `render --list-scenes` from its own share/sssval, and its module.
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
python=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "test_package: $*" >&2; exit 1; }
unset SSSVAL_DATA_DIR PYTHONPATH
radii=0.1,1,3

# The installed binary's numbers: "r,value" lines.
expected() {
    "$1" profile --model bd --material skin1:R --r $radii | grep -v '^#' | tail -n +2 | cut -d, -f1,2
}
# Two "r,value" lists equal as doubles (not as text: the consumer prints %.17g).
same_numbers() {
    "$python" - "$1" "$2" <<'PY' || fail "$3: $1 differs from $2"
import sys
a = [[float(x) for x in l.split(",")] for l in sys.argv[1].split()]
b = [[float(x) for x in l.split(",")] for l in sys.argv[2].split()]
sys.exit(0 if a == b and len(a) == 3 else 1)
PY
}
module_numbers() {  # $1: the python to run, in a directory outside the source tree
    (cd "$work" && "$1" -c "
import numpy as np, sssval
r = np.array([0.1, 1.0, 3.0])
values, flags = sssval.profile('bd', r, material='skin1:R')
assert not flags.any()
print(' '.join('%r,%r' % (float(a), float(b)) for a, b in zip(r, values)))")
}

# 1. The prefix.
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in lib/libsssval_core.a lib/libsssval_diffusion.a lib/libsssval_mc.a \
         lib/cmake/sssval/sssvalConfig.cmake lib/pkgconfig/sssval.pc \
         include/sssval/diffusion/profile.h include/sssval/core/optical_params.h \
         include/sssval/mc/transport.h; do
    [ -f "$prefix/$f" ] || fail "not installed: $f"
done
want=$(expected "$prefix/bin/sssval")
cmake -S "$src/examples/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release >/dev/null || fail "examples/consumer does not configure"
cmake --build "$work/consumer" >/dev/null || fail "examples/consumer does not build"
same_numbers "$("$work/consumer/consumer")" "$want" "find_package consumer"
flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs sssval)
# shellcheck disable=SC2086
c++ -std=c++20 -O2 "$src/examples/consumer/main.cpp" $flags -o "$work/consumer_pc" \
    || fail "pkg-config flags do not build the consumer: $flags"
same_numbers "$("$work/consumer_pc")" "$want" "pkg-config consumer"
same_numbers "$(PYTHONPATH="$prefix/lib/python3/dist-packages" module_numbers "$python")" \
    "$want" "installed module"

# 2. pip into a virtual environment (NumPy from Debian's python3-numpy).
"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/pip" install --quiet --no-index --disable-pip-version-check \
    --config-settings build-dir="$build" "$src" >"$work/pip.log" 2>&1 \
    || { cat "$work/pip.log" >&2; fail "pip install failed"; }
same_numbers "$(module_numbers "$work/venv/bin/python")" "$want" "pip-installed module"

# 3. The Debian package.
(cd "$build" && cpack -G DEB -B "$work/deb" >"$work/cpack.log" 2>&1) \
    || { cat "$work/cpack.log" >&2; fail "cpack failed"; }
deb=$(ls "$work"/deb/sssval_*.deb) || fail "no .deb"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libembree3 libopenexr libcerf libpng16 python3-numpy; do
    grep -q "$lib" <<<"$depends" || fail "Depends has no $lib: $depends"
done
dpkg-deb -x "$deb" "$work/root"
for f in usr/bin/sssval usr/share/sssval/scenes/skin-sphere.json usr/include/sssval/plugin.h \
         usr/lib/cmake/sssval/sssvalConfig.cmake usr/lib/python3/dist-packages; do
    [ -e "$work/root/$f" ] || fail "the .deb has no $f"
done
"$work/root/usr/bin/sssval" render --list-scenes | grep -q '^skin-sphere' \
    || fail "the packaged binary lists no skin-sphere"
same_numbers "$(expected "$work/root/usr/bin/sssval")" "$want" "packaged binary"
same_numbers "$(PYTHONPATH="$work/root/usr/lib/python3/dist-packages" module_numbers "$python")" \
    "$want" "packaged module"
echo "1 passed, 0 failed"
