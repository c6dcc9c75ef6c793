#!/usr/bin/env bash
# report.html of compare, validate-render and validate-external (issue 25 part 2):
#   test_html_reports.sh BUILD            (ctest html_reports_fast) each page is well-formed,
#       every in-page link and every image resolves, the images are embedded PNGs, nothing
#       refers to the network (scripts/check_html_report.py), and the checker rejects a page
#       with a tag left open, a dangling link and a missing image;
#   test_html_reports.sh BUILD browser    (ctest html_reports_browser, label browser) each page
#       opened in Debian's headless Chromium: its script ran without a console error, every
#       image decoded, every table became sortable, and a screenshot is not blank. Exit 77
#       (skipped) without chromium.
set -euo pipefail
sssval=$(cd "$1" && pwd)/sssval
src=$(cd "$(dirname "$0")/.." && pwd)
mode=${2:-static}
python=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "test_html_reports: $*" >&2; exit 1; }
if [ "$mode" = browser ] && ! command -v chromium >/dev/null; then
    echo "chromium is not installed: skipped (sudo apt-get install -y chromium)"
    exit 77
fi
cd "$work"
tiny=(--width 12 --height 12 --quiet)
"$sssval" compare --material skin1:R --photons 20000 --no-cache --quiet --out cmp >/dev/null
"$sssval" validate-render skin-sphere --models bd "${tiny[@]}" --spp 4 --cache-dir cache \
    --out vr >/dev/null 2>vr.log
"$sssval" render skin-sphere --method mc "${tiny[@]}" --spp 8 --seed 2 --out a >/dev/null
"$sssval" render skin-sphere --method mc "${tiny[@]}" --spp 8 --seed 3 --out b >/dev/null
"$sssval" validate-external skin-sphere --render a/render.exr b/render.exr --spp 16 \
    --cache-dir cache --out ve >/dev/null 2>ve.log || [ $? = 1 ] \
    || fail "validate-external: $(cat ve.log)"  # agree (0) or not (1), it writes its report
# Pages and the images each must hold: compare's two plots per medium, validate-render's one
# strip per model, validate-external's strip.
pages=("cmp/report.html 2" "vr/report.html 1" "ve/report.html 1")

if [ "$mode" != browser ]; then
    for page in "${pages[@]}"; do
        read -r file images <<<"$page"
        [ -f "$file" ] || fail "no $file"
        "$python" "$src/scripts/check_html_report.py" "$file" "$images" || fail "$file"
    done
    # The checker can fail: a tag left open, a link to no id, an image that is not there.
    sed 's|</table>||' cmp/report.html >broken1.html
    sed 's|href="#|href="#no-such-|' cmp/report.html >broken2.html
    sed 's|src="data:image/png;base64,[^"]*"|src="missing.png"|' cmp/report.html >broken3.html
    for b in broken1 broken2 broken3; do
        if "$python" "$src/scripts/check_html_report.py" "$b.html" >/dev/null; then
            fail "the checker accepted $b.html"
        fi
    done
    echo "1 passed, 0 failed"
    exit 0
fi

chrome=(chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
        --disable-background-networking --disable-component-update --disable-sync
        --user-data-dir="$work/profile" --enable-logging=stderr --v=0)
for page in "${pages[@]}"; do
    read -r file images <<<"$page"
    url="file://$work/$file"
    dom=$("${chrome[@]}" --virtual-time-budget=5000 --dump-dom "$url" 2>"$work/console.log")
    if grep -E 'CONSOLE|Uncaught' "$work/console.log" | grep -q -i -E 'error|uncaught'; then
        fail "$file: console errors: $(grep -i -E 'CONSOLE|Uncaught' "$work/console.log")"
    fi
    body=$(grep -o '<body[^>]*>' <<<"$dom" | head -1)
    grep -q 'data-script="ran"' <<<"$body" || fail "$file: the page's script did not run: $body"
    grep -q "data-images=\"$images\"" <<<"$body" || fail "$file: expected $images images: $body"
    grep -q "data-images-decoded=\"$images\"" <<<"$body" \
        || fail "$file: not every image decoded: $body"
    tables=$(grep -o '<table' <<<"$dom" | wc -l)
    sortable=$(grep -o '<table data-sortable="ready"' <<<"$dom" | wc -l)
    [ "$tables" -gt 0 ] && [ "$tables" = "$sortable" ] \
        || fail "$file: $sortable of $tables tables sortable"
    "${chrome[@]}" --window-size=1280,1600 --screenshot="$work/shot.png" "$url" 2>/dev/null
    # Not blank: a rendered page has text and pictures, so many pixels are far from the
    # background and many distinct colours occur (a blank or failed page has one or two).
    "$python" - "$work/shot.png" "$file" <<'PY' || fail "$file: the screenshot looks blank"
import sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])[..., :3]
ink = float((np.abs(img - img[0, -1]).sum(axis=2) > 0.3).mean())
colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
print(f"{sys.argv[2]}: {ink:.1%} of the pixels inked, {colours} colours")
sys.exit(0 if ink > 0.02 and colours > 50 else 1)
PY
done
echo "1 passed, 0 failed"
