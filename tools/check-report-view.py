#!/usr/bin/env python3
"""Check the interactive 3-D view of a report.html in headless chromium (WebGL on
SwiftShader), through the DevTools protocol over a pipe (no network, standard library
only).

    tools/check-report-view.py REPORT.html [--shots DIR] [--fps FRAMES] [--no-webgl]

What it checks (exit 1 when one fails, 2 for bad usage or no chromium):
- the view draws: its first frame within --timeout seconds, and the canvas shows pellets
  (pixels that are shades of the pellet kinds' colours, #1f77b4 for the first, over the
  background) on at least --min-pellet-share of its area;
- the clipping control changes the picture: the horizontal and the vertical cut each
  change at least 2 % of the canvas pixels, and show the cut faces filled (pixels of
  the kind colour itself, unlit, on at least 0.25 % of the canvas and three times as many as uncut);
- a click on a pellet shows its data (the info box names a pellet id) and marks that
  pellet, under the pointer, in magenta;
- the page logs no error or warning and throws no exception.
With --no-webgl chromium runs without WebGL: the page must say that the view is not
available, keep the static pictures, and log no error.
It prints the load time (navigation start to the first frame drawn), and with --fps the
frames per second of one turn of the bed drawn frame by frame, each with the CPU time
chromium's processes used for it (a figure that a busy machine does not inflate as it
does the wall time).
"""
import argparse
import json
import os
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

# VIEW_KIND_COLOURS of src/analysis/ReportView.cpp: the pellet colours by kind
KIND_COLOURS = [((c >> 16) & 255, (c >> 8) & 255, c & 255) for c in
                (0x1F77B4, 0xFF7F0E, 0x2CA02C, 0xD62728, 0x9467BD, 0x8C564B, 0xE377C2, 0x17BECF)]
KIND_COLOUR = KIND_COLOURS[0]
BACKGROUND = (0xF7, 0xF7, 0xF7)


def decode_png(data):
    """(width, height, rows of RGB tuples) of an 8-bit, non-interlaced RGB or RGBA PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError("unsupported PNG (depth %d, colour type %d)" % (depth, colour))
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def is_shade(p, c, tol=26):
    """p is c lit by some factor k (0.25 <= k <= 1.05), within tol per channel."""
    k = sum(a * b for a, b in zip(p, c)) / float(sum(b * b for b in c))
    return 0.25 <= k <= 1.05 and all(abs(a - k * b) <= tol for a, b in zip(p, c))


def exact(p, c, tol=4):
    return all(abs(a - b) <= tol for a, b in zip(p, c))


def tree_cpu(root):
    """CPU seconds (user + system) of the live processes under @root, @root included."""
    tick = os.sysconf("SC_CLK_TCK")
    stats = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                f = open("/proc/%s/stat" % d).read().rsplit(")", 1)[1].split()
                stats[int(d)] = (int(f[1]), (int(f[11]) + int(f[12])) / float(tick))
            except (OSError, IndexError, ValueError):
                pass
    total, todo = 0.0, [root]
    while todo:
        p = todo.pop()
        total += stats.get(p, (0, 0.0))[1]
        todo += [c for c, (ppid, _) in stats.items() if ppid == p]
    return total


class Browser:
    """Headless chromium driven through --remote-debugging-pipe (fd 3 in, fd 4 out)."""

    def __init__(self, webgl, size):
        exe = shutil.which("chromium") or shutil.which("chromium-browser")
        if not exe:
            print("check-report-view: chromium not found (Debian: apt-get install -y chromium)", file=sys.stderr)
            sys.exit(2)
        self.profile = tempfile.mkdtemp(prefix="vdbpack-view-")
        to_child_r, self.to_child = os.pipe()
        self.from_child, from_child_w = os.pipe()
        args = [exe, "--headless", "--no-sandbox", "--remote-debugging-pipe", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-quic", "--user-data-dir=" + self.profile, "--window-size=%d,%d" % size,
                "--hide-scrollbars"]
        args += (["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"] if webgl
                 else ["--disable-webgl", "--disable-3d-apis"])
        args.append("about:blank")

        def fds():
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)

        self.proc = subprocess.Popen(args, pass_fds=(3, 4), preexec_fn=fds, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        os.close(to_child_r)
        os.close(from_child_w)
        self.buf, self.next_id, self.events, self.session = b"", 0, [], None
        targets = self.call("Target.getTargets")["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self.session = self.call("Target.attachToTarget", targetId=page["targetId"], flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")

    def read_message(self, timeout):
        end = time.time() + timeout
        while b"\0" not in self.buf:
            if time.time() > end:
                raise TimeoutError("chromium did not answer")
            chunk = os.read(self.from_child, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, timeout=60, **params):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params}
        if self.session:
            msg["sessionId"] = self.session
        os.write(self.to_child, json.dumps(msg).encode() + b"\0")
        while True:
            m = self.read_message(timeout)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def evaluate(self, expression, await_promise=False, timeout=60):
        r = self.call("Runtime.evaluate", timeout=timeout, expression=expression, returnByValue=True,
                      awaitPromise=await_promise)
        if "exceptionDetails" in r:
            raise RuntimeError("page threw: %s" % r["exceptionDetails"].get("exception", {}).get("description", r))
        return r["result"].get("value")

    def wait_for(self, expression, timeout):
        end = time.time() + timeout
        while time.time() < end:
            v = self.evaluate(expression)
            if v:
                return v
            time.sleep(0.1)
        return None

    def screenshot(self, clip, path):
        data = self.call("Page.captureScreenshot", format="png", clip=dict(clip, scale=1))["data"]
        import base64
        png = base64.b64decode(data)
        if path:
            pathlib.Path(path).write_bytes(png)
        return decode_png(png)

    def problems(self):
        out = []
        for m in self.events:
            method, p = m.get("method"), m.get("params", {})
            if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "warning", "assert"):
                out.append("console.%s: %s" % (p["type"], " ".join(str(a.get("value", a.get("description"))) for a in p.get("args", []))))
            elif method == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("exception: %s" % d.get("exception", {}).get("description", d.get("text")))
            elif method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log error: %s" % p["entry"].get("text"))
        return out

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


def frame_after(b, frames, timeout=30):
    return b.wait_for("vdbpackView.frames > %d && vdbpackView.frames" % frames, timeout)


def counts(shot):
    """Shares of the picture that show a shade of a kind colour, and a kind colour itself."""
    w, h, rows = shot
    pellet = cap = 0
    for row in rows:
        for p in row:
            if max(p) - min(p) < 24:  # the background, the grey shell: no kind colour
                continue
            if any(is_shade(p, c) for c in KIND_COLOURS):
                pellet += 1
            if any(exact(p, c) for c in KIND_COLOURS):
                cap += 1
    return pellet / float(w * h), cap / float(w * h)


def changed(a, b):
    n = sum(1 for ra, rb in zip(a[2], b[2]) for pa, pb in zip(ra, rb) if max(abs(x - y) for x, y in zip(pa, pb)) > 24)
    return n / float(a[0] * a[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("report")
    ap.add_argument("--shots", help="folder for the screenshots (default: none kept)")
    ap.add_argument("--fps", type=int, default=0, help="frames of one turn to time (0: no timing)")
    ap.add_argument("--timeout", type=float, default=60, help="seconds to wait for the first frame")
    ap.add_argument("--min-pellet-share", type=float, default=0.05)
    ap.add_argument("--no-webgl", action="store_true", help="check the page without WebGL")
    a = ap.parse_args()
    report = pathlib.Path(a.report)
    if not report.is_file():
        print("check-report-view: %s: no such file" % report, file=sys.stderr)
        return 2
    shots = pathlib.Path(a.shots) if a.shots else None
    if shots:
        shots.mkdir(parents=True, exist_ok=True)
    failures = []
    b = Browser(webgl=not a.no_webgl, size=(1200, 900))
    try:
        cpu0 = tree_cpu(b.proc.pid)
        b.call("Page.navigate", url=report.resolve().as_uri())
        if not b.wait_for("document.readyState === 'complete' && 'ready'", a.timeout):
            raise RuntimeError("the page did not load within %g s" % a.timeout)
        if not b.evaluate("!!document.getElementById('bv-meta')"):
            raise RuntimeError("the report has no 3-D view: %s" % b.evaluate(
                "(document.evaluate(\"//h2[.='3-D view']/following-sibling::p[1]\", document, null, 9, null)"
                ".singleNodeValue || {textContent: 'no 3-D view section'}).textContent"))
        if a.no_webgl:
            state = b.wait_for("window.vdbpackView && (vdbpackView.error || vdbpackView.firstFrameMs) && "
                               "JSON.stringify([vdbpackView.error, vdbpackView.firstFrameMs, "
                               "getComputedStyle(document.getElementById('bv-message')).display, "
                               "document.getElementById('bv-message').textContent, "
                               "document.querySelectorAll('img.pic').length])", a.timeout)
            if not state:
                failures.append("the page neither drew the view nor said why not")
            else:
                error, first, display, text, pictures = json.loads(state)
                print("without WebGL: %s" % text)
                if first is not None or not error or display == "none" or "not available" not in text:
                    failures.append("without WebGL the page does not say that the view is not available")
                if pictures < 1:
                    failures.append("without WebGL the static pictures are missing")
        else:
            state = b.wait_for("window.vdbpackView && (vdbpackView.error || vdbpackView.firstFrameMs) && "
                               "JSON.stringify([vdbpackView.error, vdbpackView.firstFrameMs, vdbpackView.triangles, vdbpackView.stages])",
                               a.timeout)
            if not state:
                raise RuntimeError("the view drew no frame within %g s" % a.timeout)
            cpu_load = tree_cpu(b.proc.pid) - cpu0
            error, first, triangles, stages = json.loads(state)
            if error:
                raise RuntimeError("the view failed: %s" % error)
            print("load: first frame %.0f ms after the navigation started (%d triangles; ms: script %.0f, WebGL "
                  "checked %.0f, three.js unpacked %.0f and run %.0f, data unpacked %.0f, scene built %.0f)"
                  % (first, triangles, stages["script"], stages["webgl"], stages["unpacked"], stages["three"],
                     stages["data"], stages["built"]))
            print("load: chromium used %.1f s of CPU until then (load average %.1f)" % (cpu_load, os.getloadavg()[0]))
            rect = json.loads(b.evaluate(
                "(function(){var s=document.getElementById('bv-stage'); s.scrollIntoView();"
                "var r=s.getBoundingClientRect(); return JSON.stringify({x:r.left+window.scrollX+1,"
                "y:r.top+window.scrollY+1,width:r.width-2,height:r.height-2, vx:r.left, vy:r.top});})()"))
            clip = {k: rect[k] for k in ("x", "y", "width", "height")}
            frames = frame_after(b, 0)
            shot = lambda name: b.screenshot(clip, shots / name if shots else None)
            base = shot("view.png")
            pellet, cap0 = counts(base)
            print("uncut: %.1f %% of the canvas shows pellets (shades of the kind colours)" % (100 * pellet))
            if pellet < a.min_pellet_share:
                failures.append("the canvas shows pellets on %.1f %% of its area (at least %.1f %% expected)"
                                % (100 * pellet, 100 * a.min_pellet_share))
            for mode in ("horizontal", "vertical"):
                frames = b.evaluate("vdbpackView.frames")
                b.evaluate("(function(){var s=document.getElementById('bv-cut'); s.value='%s';"
                           "s.dispatchEvent(new Event('change'));})()" % mode)
                if not frame_after(b, frames):
                    failures.append("no frame drawn after the %s cut" % mode)
                    continue
                cut = shot("view-cut-%s.png" % mode)
                share, cap = counts(cut)
                diff = changed(base, cut)
                print("%s cut: %.1f %% of the pixels changed, cut faces (unlit kind colour) on %.2f %% "
                      "(uncut %.2f %%)" % (mode, 100 * diff, 100 * cap, 100 * cap0))
                if diff < 0.02:
                    failures.append("the %s cut changed only %.2f %% of the picture" % (mode, 100 * diff))
                if cap < 0.0025 or cap < 3 * cap0:
                    failures.append("the %s cut shows no filled cut faces" % mode)
            # A click on a pellet: the centre-most pixel of the first kind's colour.
            w, h, rows = cut
            spots = [(abs(x - w / 2) + abs(y - h / 2), x, y) for y in range(0, h, 3) for x in range(0, w, 3)
                     if is_shade(rows[y][x], KIND_COLOUR) and all(is_shade(rows[y + dy][x + dx], KIND_COLOUR)
                                                                  for dx in (-2, 2) for dy in (-2, 2)
                                                                  if 0 <= x + dx < w and 0 <= y + dy < h)]
            if not spots:
                failures.append("no pellet to click")
            else:
                _, x, y = min(spots)
                vx, vy = rect["vx"] + 1 + x, rect["vy"] + 1 + y
                for kind in ("mousePressed", "mouseReleased"):
                    b.call("Input.dispatchMouseEvent", type=kind, x=vx, y=vy, button="left", clickCount=1)
                text = b.wait_for("(function(){var i=document.getElementById('bv-info');"
                                  "return i.style.display==='block' && i.textContent;})()", 10)
                print("click at (%d, %d): %s" % (x, y, (text or "nothing")[:160]))
                if not text or not text.startswith("pellet"):
                    failures.append("a click on a pellet shows no pellet data")
                # the pellet under the pointer is the one marked (magenta)
                frame_after(b, b.evaluate("vdbpackView.frames") - 1)
                time.sleep(0.3)
                _, _, marked = shot("view-clicked.png")
                near = [marked[y + dy][x + dx] for dy in range(-2, 3) for dx in range(-2, 3)
                        if 0 <= y + dy < h and 0 <= x + dx < w]
                if not any(is_shade(p, (255, 0, 255), tol=40) for p in near):
                    failures.append("the clicked pellet is not the one marked under the pointer (%s)" % (near[12],))
            if a.fps:
                b.evaluate("(function(){var s=document.getElementById('bv-cut'); s.value='none';"
                           "s.dispatchEvent(new Event('change'));})()")
                cpu1 = tree_cpu(b.proc.pid)
                fps = b.evaluate("vdbpackView.benchmark(%d)" % a.fps, await_promise=True, timeout=600)
                cpu_frame = (tree_cpu(b.proc.pid) - cpu1) / a.fps
                print("turn: %.1f frames per second over %d frames; %.3f s of chromium's CPU per frame (load "
                      "average %.1f)" % (fps, a.fps, cpu_frame, os.getloadavg()[0]))
        failures += b.problems()
    except Exception as e:
        failures.append(str(e))
        failures += b.problems()
    finally:
        b.close()
    for f in failures:
        print("FAIL: %s" % f)
    print("view check: %s" % ("failed" if failures else "passed"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
