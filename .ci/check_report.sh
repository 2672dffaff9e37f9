#!/usr/bin/env bash
# Opens a report.html in headless Chromium (Debian's package, installed here if missing):
# the page must draw at least MIN_CHARTS charts (default 2) with no script or console
# error, reference nothing on the network, and render; the screenshot goes to SHOT.
# Usage: check_report.sh REPORT [MIN_CHARTS] [SHOT]
set -euo pipefail
report="$1"
min_charts="${2:-2}"
shot="${3:-target/ci-report.png}"
if ! command -v chromium > /dev/null; then
  sudo=""; [ "$(id -u)" = 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends chromium > /dev/null
fi
if grep -Eq '(src|href)="https?:' "$report"; then
  echo "check_report: $report references the network" >&2; exit 1
fi
profile=$(mktemp -d)
chrome=(chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
  --disable-background-networking --disable-component-update --disable-sync
  --user-data-dir="$profile" --virtual-time-budget=10000)
url="file://$(realpath "$report")"
body=$("${chrome[@]}" --dump-dom "$url" 2> /dev/null | grep -o '<body[^>]*>' || true)
echo "check_report: $body"
case "$body" in
  *'data-report-status="ok"'*) ;;
  *) echo "check_report: the page did not report ok (script errors or not drawn)" >&2; exit 1 ;;
esac
charts=$(echo "$body" | sed -n 's/.*data-charts="\([0-9]*\)".*/\1/p')
[ "${charts:-0}" -ge "$min_charts" ] || { echo "check_report: only ${charts:-0} charts drawn" >&2; exit 1; }
rm -f "$shot"
"${chrome[@]}" --window-size=1200,2400 --screenshot="$(realpath -m "$shot")" "$url" 2> /dev/null
[ -s "$shot" ] || { echo "check_report: no screenshot" >&2; exit 1; }
rm -rf "$profile"
echo "check_report: $charts charts, no script or console errors; screenshot $shot"
