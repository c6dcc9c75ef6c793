#!/usr/bin/env bash
# The installed sssval (ctest install_fast): `cmake --install BUILD --prefix TMP`, then from a
# directory outside the source tree: the installed binary lists its built-in scenes and
# evaluates a profile (its data found in TMP/share/sssval without SSSVAL_DATA_DIR), and the
# example plugin, compiled against TMP/include/sssval/plugin.h alone, loads into it and gives
# the built-in dipole's numbers.
set -euo pipefail
build=$1
cc=${2:-cc}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
cd "$prefix"
unset SSSVAL_DATA_DIR
fail() { echo "test_install: $*" >&2; exit 1; }

[ -x bin/sssval ] || fail "no bin/sssval"
[ -f include/sssval/plugin.h ] || fail "no include/sssval/plugin.h"
[ -f share/sssval/scenes/skin-sphere.json ] || fail "no share/sssval/scenes"
scenes=$(bin/sssval render --list-scenes)
grep -q '^skin-sphere' <<<"$scenes" || fail "render --list-scenes: $scenes"
out=$(bin/sssval profile --model dipole,cdipole --material skin1:R --r 0.1,1,3 \
    --plugin "$prefix/dipole.so" 2>&1 || true)
grep -q "no such file" <<<"$out" || fail "a missing plugin was not refused: $out"

"$cc" -O2 -fPIC -shared -I include share/sssval/examples/plugin/dipole_plugin.c \
    -o dipole.so -lm
rows=$(bin/sssval profile --model dipole,cdipole --material skin1:R --r 0.1,1,3 \
    --plugin ./dipole.so | grep -v '^#' | tail -n +2)
while IFS=, read -r r dipole cdipole rest; do
    [ "$dipole" = "$cdipole" ] || fail "r = $r: dipole $dipole, plugin $cdipole"
done <<<"$rows"
[ "$(wc -l <<<"$rows")" = 3 ] || fail "expected 3 rows: $rows"
# A scene by name, rendered by the installed binary from the installed data.
bin/sssval render skin-sphere --method diffusion --width 4 --height 4 --sample-spacing 2 \
    --irradiance-samples 2 --out render --quiet
[ -f render/render.exr ] || fail "no render/render.exr"
# ... and it is the prefix's data that it read: a broken installed scene file is reported.
echo '{' >share/sssval/scenes/skin-sphere.json
if err=$(bin/sssval render skin-sphere --out broken --quiet 2>&1); then
    fail "the installed binary did not read share/sssval: $err"
fi
grep -q "share/sssval/scenes/skin-sphere.json" <<<"$err" || fail "unexpected message: $err"
echo "1 passed, 0 failed"
