#!/usr/bin/env bash
# Headless screenshot of the rerun web viewer showing a dexgrasp recording (docs/viewer.png).
# Needs: the rerun CLI (pip install rerun-sdk==0.36.3), Debian's chromium, python3 with
# websocket-client. The viewer renders with SwiftShader (software WebGL), no GPU.
# Usage: experiments/screenshot.sh [path/to/dexgrasp] [out.png]
set -euo pipefail
B="${1:-target/release/dexgrasp}"
OUT="${2:-docs/viewer.png}"
T="$(mktemp -d)"
"$B" grasp --num 8 --seed 1 --out "$T/g.json" --rerun "$T/g.rrd"
rerun --serve-web --web-viewer-port 9090 "$T/g.rrd" > "$T/rerun.log" 2>&1 &
RP=$!
sleep 5
timeout 120 chromium --headless --no-sandbox --disable-background-networking --disable-component-update \
  --disable-sync --no-first-run --disable-quic --user-data-dir="$T/chr" --use-gl=angle --use-angle=swiftshader \
  --enable-unsafe-swiftshader --window-size=1400,900 --remote-debugging-port=9222 \
  "http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2Flocalhost%3A9876%2Fproxy" > "$T/chr.log" 2>&1 &
CP=$!
sleep 40   # the viewer is a large wasm bundle; software rendering is slow to start
python3 - "$OUT" <<'PY'
import base64, json, sys, urllib.request, websocket
tabs = json.load(urllib.request.urlopen("http://127.0.0.1:9222/json"))
page = [t for t in tabs if t.get("type") == "page"][0]
ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=30)
ws.send(json.dumps({"id": 1, "method": "Page.captureScreenshot", "params": {"format": "png"}}))
while True:
    r = json.loads(ws.recv())
    if r.get("id") == 1:
        break
open(sys.argv[1], "wb").write(base64.b64decode(r["result"]["data"]))
PY
kill "$CP" "$RP" 2>/dev/null || true
rm -rf "$T"
echo "wrote $OUT"
