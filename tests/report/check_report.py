#!/usr/bin/python3
"""Check a levitator HTML report in headless Chromium (DevTools protocol).

usage: check_report.py HTML [--shots DIR] [--name NAME] [--expect FILE.json] [--time-only]

Loads file://HTML and checks: one table row per case (all on the first page
when there are at most 100), the count tiles match the summaries (read from
the report's folder: sweep.json and cases/*/summary.json, or --expect: a JSON
object {"cases": N, "pass": .., "fail": .., "error": .., "missing": ..}), a
click on a column header reorders the rows, the verdict filter hides the
passing cases, the text filter matches, a row click loads the case detail
(from its detail.js), no request leaves the report's folder, no console error
or exception.  Saves DIR/NAME-overview.png and DIR/NAME-detail.png.  Prints
"PASS: what" / "FAIL: what" lines and "report: opened in N ms"; exits 1 if any
check failed.  If Chromium cannot start: prints "report: skipped: REASON" and
exits 0.  --time-only: only load the page and print the time.
"""
import base64
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

try:
    import websocket  # Debian python3-websocket
except ImportError:
    websocket = None

FAILS = []


def check(name, ok, detail=""):
    print(("PASS: " if ok else "FAIL: ") + name)
    if not ok:
        FAILS.append(name)
        if detail:
            print("    " + str(detail)[:800])
    return ok


def skip(reason):
    print("report: skipped: " + reason)
    sys.exit(0)


class Chrome:
    def __init__(self, width=1400, height=1000):
        exe = os.environ.get("CHROMIUM") or next(
            (shutil.which(c) for c in ("chromium", "chromium-browser", "google-chrome") if shutil.which(c)), None)
        if not exe:
            skip("no chromium on PATH (Debian package chromium)")
        if websocket is None:
            skip("no python websocket module (Debian package python3-websocket)")
        self.profile = tempfile.mkdtemp(prefix="levrep-chromium-")
        args = [exe, "--headless=new", "--remote-debugging-port=0", "--user-data-dir=" + self.profile,
                "--no-first-run", "--no-default-browser-check", "--disable-gpu", "--disable-extensions",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-default-apps", "--mute-audio", "--hide-scrollbars",
                "--window-size=%d,%d" % (width, height), "about:blank"]
        if os.geteuid() == 0:
            args.insert(1, "--no-sandbox")
        self.log = open(os.path.join(self.profile, "stderr.log"), "w+")
        try:
            self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=self.log)
        except OSError as e:
            self.log.close()
            shutil.rmtree(self.profile, ignore_errors=True)
            skip("cannot run %s: %s" % (exe, e))
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        t0 = time.time()
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if self.proc.poll() is not None or time.time() - t0 > 30:
                self.log.seek(0)
                err = self.log.read().strip().splitlines()[-1:] or ["no message"]
                self.close()
                skip("chromium did not start: " + err[0][:300])
            time.sleep(0.05)
        time.sleep(0.05)
        self.port = int(open(port_file).read().split()[0])
        targets = json.load(urllib.request.urlopen("http://127.0.0.1:%d/json/list" % self.port, timeout=10))
        page = next(t for t in targets if t.get("type") == "page")
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=30)
        self.next_id = 0
        self.events = []

    def send(self, method, **params):
        self.next_id += 1
        mid = self.next_id
        self.ws.send(json.dumps({"id": mid, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == mid:
                if "error" in msg:
                    raise RuntimeError("%s: %s" % (method, msg["error"]))
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def pump(self, seconds):
        """Collect events for a while."""
        end = time.time() + seconds
        self.ws.settimeout(0.05)
        while time.time() < end:
            try:
                msg = json.loads(self.ws.recv())
                if "method" in msg:
                    self.events.append(msg)
            except websocket.WebSocketTimeoutException:
                pass
        self.ws.settimeout(30)

    def js(self, expr):
        r = self.send("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError("JS: %s: %s" % (expr[:80], r["exceptionDetails"].get("text")))
        return r["result"].get("value")

    def wait(self, expr, timeout=10):
        end = time.time() + timeout
        while time.time() < end:
            try:
                if self.js(expr):
                    return True
            except RuntimeError:   # the old document's context, gone while navigating
                pass
            self.pump(0.05)
        return False

    def click(self, selector):
        rect = self.js("(function(){var e=document.querySelector(%s); if(!e) return null; e.scrollIntoView({block:'center'});"
                       "var r=e.getBoundingClientRect(); return [r.left+r.width/2, r.top+r.height/2];})()"
                       % json.dumps(selector))
        if not rect:
            raise RuntimeError("no element " + selector)
        x, y = rect
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            self.send("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)

    def screenshot(self, path):
        data = self.send("Page.captureScreenshot", format="png")["data"]
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self):
        try:
            if getattr(self, "proc", None) and self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(5)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
        finally:
            shutil.rmtree(self.profile, ignore_errors=True)


def expected_counts(folder):
    n = {"cases": 0, "pass": 0, "fail": 0, "error": 0, "missing": 0}
    try:
        declared = json.load(open(os.path.join(folder, "sweep.json"))).get("cases") or 0
    except (OSError, ValueError):
        declared = 0
    ks = set(range(declared))
    for d in glob.glob(os.path.join(folder, "cases", "*")):
        if os.path.basename(d).isdigit():
            ks.add(int(os.path.basename(d)))
    for k in ks:
        n["cases"] += 1
        try:
            s = json.load(open(os.path.join(folder, "cases", str(k), "summary.json")))
            n[s.get("verdict", "error")] += 1
        except (OSError, ValueError):
            n["missing"] += 1
    return n


def rows(c):
    return c.js("Array.prototype.map.call(document.querySelectorAll('#case-table tbody tr[data-case]'),"
                "function(r){return [Number(r.dataset.case), r.className];})")


def main():
    args = sys.argv[1:]
    if not args or args[0].startswith("-"):
        sys.exit(__doc__)
    html = os.path.realpath(args[0])
    opt = lambda k, d=None: args[args.index(k) + 1] if k in args else d
    shots, name = opt("--shots"), opt("--name", "report")
    folder = os.path.dirname(html)
    want = json.load(open(opt("--expect"))) if opt("--expect") else expected_counts(folder)

    raw = open(html, encoding="utf-8").read()
    if "--time-only" not in args:
        ns = raw[raw.find("<noscript>"):raw.find("</noscript>")]
        check("the page without JS: a plain table of every case", ns.count("<tr><td>") == want["cases"],
              "%d rows, want %d" % (ns.count("<tr><td>"), want["cases"]))
        check("no network reference in the page", not any(s in raw for s in ("http://", "https://", "//cdn", "@import")),
              [s for s in ("http://", "https://", "//cdn", "@import") if s in raw])

    c = Chrome()
    try:
        c.send("Page.enable")
        c.send("Runtime.enable")
        c.send("Network.enable")
        c.send("Log.enable")
        c.send("Emulation.setDeviceMetricsOverride", width=1400, height=1000, deviceScaleFactor=1, mobile=False)
        t0 = time.time()
        c.send("Page.navigate", url="file://" + html)
        ready = c.wait("document.documentElement.getAttribute('data-ready') === '1'", 60)
        wall_ms = (time.time() - t0) * 1000
        if not check("the page's script ran to the end", ready):
            c.pump(0.5)
            return report_console(c, folder)
        ready_ms = c.js("window.levReportReadyMs")
        print("report: opened in %.0f ms (script ready at %.0f ms after navigation start; %.0f ms wall)"
              % (ready_ms, ready_ms, wall_ms))
        marks = c.js("performance.getEntriesByType('mark').filter(function(m){return m.name.indexOf('levrep-')===0;})"
                     ".map(function(m){return m.name.slice(7)+' '+Math.round(m.startTime);}).join(', ')")
        print("report: marks (ms since navigation): " + (marks or "none"))
        if "--time-only" in args:
            return 0
        n = want["cases"]
        got = rows(c)
        check("one row per case on the first page", len(got) == min(n, 100), "%d rows, want %d" % (len(got), min(n, 100)))
        tiles = c.js("({cases: +document.getElementById('count-all').textContent,"
                     " pass: +document.getElementById('count-pass').textContent,"
                     " fail: +document.getElementById('count-fail').textContent,"
                     " error: +document.getElementById('count-error').textContent,"
                     " missing: document.getElementById('count-missing') ? +document.getElementById('count-missing').textContent : 0})")
        check("the counts match the summaries", all(tiles[k] == want[k] for k in ("cases", "pass", "fail", "error", "missing")),
              "page %s, summaries %s" % (tiles, want))
        ranks = {"v-fail": 0, "v-error": 1, "v-missing": 2, "v-pass": 3}
        order = [ranks[r[1]] for r in got]
        check("failed first by default", order == sorted(order), order[:20])
        if shots:
            c.screenshot(os.path.join(shots, name + "-overview.png"))

        c.click("th[data-col=case]")
        c.pump(0.1)
        by_case = [r[0] for r in rows(c)]
        check("a click on the case header sorts by case", by_case == sorted(by_case) and by_case != [r[0] for r in got],
              by_case[:20])
        c.click("th[data-col=case]")
        c.pump(0.1)
        down = [r[0] for r in rows(c)]
        check("a second click reverses the order", down == sorted(down, reverse=True), down[:20])
        col = c.js("(function(){var t=[].slice.call(document.querySelectorAll('#case-table th'));"
                   "var i=t.findIndex(function(h){return h.textContent.indexOf('y max')===0;}); return i;})()")
        if col is not None and col >= 0:
            c.click("#case-table th:nth-child(%d)" % (col + 1))
            c.pump(0.1)
            vals = c.js("[].map.call(document.querySelectorAll('#case-table tbody tr[data-case] td:nth-child(%d)'),"
                        "function(td){return td.textContent;})" % (col + 1))
            nums = [float(v) for v in vals if v != ""]
            check("a click on y max sorts the rows by y max", nums == sorted(nums) and len(nums) > 0, nums[:12])

        c.js("(function(){var s=document.getElementById('f-verdict'); s.value='notpass';"
             "s.dispatchEvent(new Event('change'));})()")
        c.pump(0.1)
        got = rows(c)
        check("the verdict filter hides the passing cases",
              len(got) == min(100, n - want["pass"]) and not any(r[1] == "v-pass" for r in got),
              "%d rows, %d passing" % (len(got), sum(r[1] == "v-pass" for r in got)))
        c.js("(function(){var s=document.getElementById('f-verdict'); s.value='fail';"
             "s.dispatchEvent(new Event('change'));})()")
        c.pump(0.1)
        got = rows(c)
        check("the verdict filter 'failed' shows the failed cases only",
              len(got) == min(100, want["fail"]) and all(r[1] == "v-fail" for r in got), "%d rows" % len(got))
        c.js("(function(){var s=document.getElementById('f-verdict'); s.value='all';"
             "s.dispatchEvent(new Event('change'));})()")
        # a word of the first error message: the rows shown are the cases whose text has it
        probe = c.js("(function(){var D=JSON.parse(document.getElementById('levrep-data').textContent);"
                     "var e=D.cases.filter(function(c){return c.v===2&&c.e;}); if(!e.length) return null;"
                     # a word of the message's own text, not of a path in it (a scratch folder's
                     # random name would also be in the scene path of other cases)
                     "var words=e[0].e.split(/\\s+/).filter(function(t){return t.indexOf('/')<0;}).join(' ');"
                     "var w=words.split(/[^A-Za-z]+/).filter(function(x){return x.length>=5;})[0]||e[0].e;"
                     # the page searches the message, the failed expectations and the scene path
                     "var has=function(c){return ((c.e||'')+' '+(c.sc||'')+' '+(c.f||[]).map(function(f){return f[0];}).join(' ')).toLowerCase().indexOf(w.toLowerCase())>=0;};"
                     "return [w, D.cases.filter(has).length];})()")
        if probe:
            c.click("#f-text")
            c.send("Input.insertText", text=probe[0])
            # the filter may wait for the typing to pause: poll until it has applied
            c.wait("document.querySelectorAll('#case-table tbody tr[data-case]').length === %d"
                   % min(100, probe[1]), 10)
            got = rows(c)
            check("the text filter matches the error messages ('%s')" % probe[0], len(got) == min(100, probe[1]) and
                  any(r[1] == "v-error" for r in got), "%d rows, want %d" % (len(got), probe[1]))
        c.js("(function(){var s=document.getElementById('f-text'); s.value='';"
             "s.dispatchEvent(new Event('input'));})()")
        c.wait("document.querySelectorAll('#case-table tbody tr[data-case]').length === Math.min(100,"
               " JSON.parse(document.getElementById('levrep-data').textContent).cases.length)", 10)

        # the detail of the first failed case that has a run.csv, else of the first failed case
        target = c.js("(function(){var D=JSON.parse(document.getElementById('levrep-data').textContent);"
                      "var f=D.cases.filter(function(c){return c.v===1;});"
                      "var w=f.filter(function(c){return c.o&&c.o.csv;}); var all=D.cases.filter(function(c){return c.v<3;});"
                      "var a=all.filter(function(c){return c.o&&c.o.csv;}); var c=(w[0]||a[0]||f[0]||all[0]); return c?[c.k, !!(c.o&&c.o.csv), !!(c.o&&c.o.events), !!c.d]:null;})()")
        if check("a case to open", target is not None):
            k, has_csv, has_events, has_dir = target
            c.click("th[data-col=case]")   # ascending: case k on the first page if k < 100
            c.pump(0.1)
            c.click('#case-table tr[data-case="%d"] td:nth-child(1)' % k)
            ok = c.wait("!!document.querySelector('#detail .sheet .chart svg path.line')", 10)
            check("a row click opens the case detail with its traces", ok and
                  c.js("document.querySelector('#detail h2').textContent.indexOf('case %d') === 0" % k))
            if has_csv:
                check("the detail traces come from run.csv", c.js("document.querySelector('#detail').textContent.indexOf('from run.csv') >= 0"))
            if has_events:
                check("the detail lists the events", c.js("document.querySelectorAll('#detail table.mini').length >= 2 &&"
                                                         " document.querySelector('#detail').textContent.indexOf('Events') >= 0"))
            if has_dir:
                loaded = [e["params"]["request"]["url"] for e in c.events if e["method"] == "Network.requestWillBeSent"]
                check("the detail came from the case's detail.js", any(u.endswith("/cases/%d/detail.js" % k) for u in loaded),
                      loaded[-5:])
            if shots:
                c.pump(0.3)
                c.screenshot(os.path.join(shots, name + "-detail.png"))
                c.js("(function(){var s=document.querySelector('#detail .sheet'); s.scrollTop=s.scrollHeight;})()")
                c.pump(0.5)
                c.screenshot(os.path.join(shots, name + "-detail-end.png"))
            c.send("Input.dispatchKeyEvent", type="keyDown", key="Escape", code="Escape", windowsVirtualKeyCode=27)
            c.send("Input.dispatchKeyEvent", type="keyUp", key="Escape", code="Escape", windowsVirtualKeyCode=27)
            c.pump(0.1)
            check("Escape closes the detail", c.js("document.getElementById('detail').hidden"))
        # a click on a plotted point opens a case
        pt = c.js("(function(){var f=document.querySelector('#plots figure[data-hit] svg path.dots'); if(!f) return null;"
                  "var m=/M([0-9.]+) ([0-9.]+)h0/.exec(f.getAttribute('d')); var s=f.ownerSVGElement, r=s.getBoundingClientRect(),"
                  " vb=s.viewBox.baseVal; s.scrollIntoView({block:'center'}); r=s.getBoundingClientRect();"
                  "return [r.left+Number(m[1])*r.width/vb.width, r.top+Number(m[2])*r.height/vb.height];})()")
        if pt:
            for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
                c.send("Input.dispatchMouseEvent", type=kind, x=pt[0], y=pt[1], button="left", clickCount=1)
            check("a click on a plotted point opens its case", c.wait("!document.getElementById('detail').hidden &&"
                  " !!document.querySelector('#detail h2')", 10))
            c.js("document.querySelector('#detail .close') && document.querySelector('#detail .close').click()")
        # a link to a case: FILE#case-K opens it
        if target is not None:
            c.send("Page.navigate", url="about:blank")
            c.wait("location.href === 'about:blank'", 10)
            c.send("Page.navigate", url="file://" + html + "#case-%d" % target[0])
            check("FILE#case-K opens case K", c.wait("document.documentElement.getAttribute('data-ready') === '1' &&"
                  " !!document.querySelector('#detail h2') && document.querySelector('#detail h2').textContent.indexOf('case %d') === 0"
                  % target[0], 20), c.js("location.href + ' | ' + (document.querySelector('#detail h2') || {}).textContent"))
        c.pump(0.3)
        rc = report_console(c, folder)
        # without JS: the plain table of every case
        c.send("Emulation.setScriptExecutionDisabled", value=True)
        c.send("Page.navigate", url="file://" + html)
        c.wait("document.readyState === 'complete'", 20)
        plain = c.js("document.querySelectorAll('table.plain tbody tr').length")
        check("without JS: the plain table shows every case", plain == want["cases"], "%s rows" % plain)
        if shots:
            c.screenshot(os.path.join(shots, name + "-noscript.png"))
        return 1 if FAILS else rc
    finally:
        c.close()


def report_console(c, folder):
    base = "file://" + folder.rstrip("/") + "/"
    urls = [e["params"]["request"]["url"] for e in c.events if e["method"] == "Network.requestWillBeSent"]
    outside = [u for u in urls if not u.startswith(base) and not u.startswith("data:")]
    check("no request leaves the report's folder (%d requests)" % len(urls), not outside, outside[:5])
    errs = []
    for e in c.events:
        m, p = e["method"], e["params"]
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            errs.append("console.%s: %s" % (p["type"], " ".join(str(a.get("value", a.get("description"))) for a in p.get("args", []))))
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            errs.append("exception: %s %s" % (d.get("text"), d.get("exception", {}).get("description", "")))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            errs.append("log: %s %s" % (p["entry"].get("text"), p["entry"].get("url", "")))
    check("no console error", not errs, errs[:5])
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
