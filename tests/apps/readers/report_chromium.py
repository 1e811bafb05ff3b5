"""`tridem report` opened in headless Chromium: the page is self-contained (no reference outside
it), every figure renders as an SVG of real size, no markup reads as text (an escaped <br>, a
`code` span left in backticks, an entity escaped twice), and the browser logs no console message;
the screenshot (OUT_DIR/report.png) is kept for a person to look at.

    /usr/bin/python3 report_chromium.py TRIDEM STUDY_FOLDER OUT_DIR
Exit 77 (ctest: skipped) when chromium is missing.
"""
import os
import re
import shutil
import subprocess
import sys

chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if chromium is None:
    print("skipped: chromium not found (Debian package chromium; scripts/install-deps.sh)")
    sys.exit(77)

tridem, study, out = sys.argv[1:4]
report = os.path.abspath(os.path.join(out, "report.html"))
screenshot = os.path.join(out, "report.png")
for stale in (report, screenshot):
    if os.path.exists(stale):
        os.remove(stale)
failures = []

made = subprocess.run([tridem, "report", study, "-o", report], capture_output=True, text=True, timeout=300)
if made.returncode != 0:
    sys.exit(f"tridem report exited with {made.returncode}: {made.stderr}")
page = open(report, encoding="utf-8").read()

# Self-contained: nothing is fetched (the favicon is a data: URL).
for ref in re.findall(r'(?:src|href)="([^"#][^"]*)"', page):
    if not ref.startswith("data:"):
        failures.append(f"the page refers to {ref}")
figures = int(re.search(r"<p>(\d+) figures\.</p>", page).group(1))
if figures < 3:  # the study's p/s figure, and each case's frames figure at least
    failures.append(f"{figures} figures drawn, expected at least 3")
for section in ("Tables", "Statements", "Figures", "Configs", "Versions"):
    if f"<h2>{section}</h2>" not in page:
        failures.append(f"no {section} section")
# Markup escaped into the page shows as text ("&lt;br&gt;" reads "<br>" in the browser).
escaped = re.findall(r"&lt;/?[A-Za-z][^&\n]{0,40}&gt;", page)
if escaped:
    failures.append(f"{len(escaped)} escaped tags in the page, e.g. {escaped[:3]}")
if "<tr id=\"S1\"" not in page:
    failures.append("no statement S1 in the page")

base = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
        "--virtual-time-budget=10000"]


def console_messages(stderr):
    return [line for line in stderr.splitlines() if ":CONSOLE" in line]


# Every inline <svg> of a figure laid out with a real size, read from the rendered DOM (a page
# beside the report loads it in a frame and writes what it finds into its own DOM).
probe = os.path.join(out, "report-probe.html")
with open(probe, "w", encoding="utf-8") as f:
    f.write(f"""<!DOCTYPE html><html><body><iframe id="r" src="{os.path.basename(report)}" width="1300" height="2000"></iframe>
<script>
window.addEventListener("load", () => {{
  const doc = document.getElementById("r").contentDocument;
  const svgs = [...doc.querySelectorAll("figure svg")];
  const drawn = svgs.filter(s => {{ const b = s.getBoundingClientRect(); return b.width > 100 && b.height > 100; }});
  // The page's text as the reader gets it: markup in it (a tag, a backtick, an entity) was
  // escaped into the page instead of rendered.
  const text = doc.body.textContent;
  const marks = (text.match(/<\/?[A-Za-z][^>]{{0,40}}>|`|&(lt|gt|amp|quot);/g) || []);
  const p = document.createElement("pre");
  p.id = "probe";
  p.textContent = `svgs=${{svgs.length}} drawn=${{drawn.length}} marks=${{marks.length}} ${{JSON.stringify(marks.slice(0, 3))}}`;
  document.body.appendChild(p);
}});
</script></body></html>""")
dom = subprocess.run(base + ["--allow-file-access-from-files", "--dump-dom", "file://" + os.path.abspath(probe)],
                     capture_output=True, text=True, timeout=120)
found = re.search(r'<pre id="probe">svgs=(\d+) drawn=(\d+) marks=(\d+) (.*)</pre>', dom.stdout)
if found is None:
    failures.append("the probe page found no figures (Chromium did not load the report)")
else:
    svgs, drawn, marks = int(found.group(1)), int(found.group(2)), int(found.group(3))
    if svgs != figures or drawn != figures:
        failures.append(f"{svgs} figure SVGs in the DOM, {drawn} laid out at > 100 px, expected {figures}")
    if marks:
        failures.append(f"{marks} pieces of markup read as text in the rendered page, e.g. {found.group(4)}")
failures += [f"console (probe): {m}" for m in console_messages(dom.stderr)]

shot = subprocess.run(base + ["--hide-scrollbars", "--window-size=1300,12000", f"--screenshot={screenshot}",
                              "file://" + report], capture_output=True, text=True, timeout=120)
failures += [f"console: {m}" for m in console_messages(shot.stderr)]
if not os.path.exists(screenshot):
    failures.append("no screenshot")
else:
    try:
        from PIL import Image
    except ImportError:
        Image = None
    if Image is not None:
        image = Image.open(screenshot).convert("RGB")
        small = image.resize((130, 400))
        pixels = list(small.getdata())
        inked = sum(1 for p in pixels if min(p) < 200) / len(pixels)
        colours = len(set((r // 32, g // 32, b // 32) for r, g, b in pixels))
        print(f"screenshot {image.size[0]} x {image.size[1]}: {100 * inked:.1f} % inked, {colours} colour bins")
        if image.size != (1300, 12000) or inked < 0.01 or colours < 8:
            failures.append("the screenshot looks blank")

print(f"{report}: {len(page)} bytes, {figures} figures; screenshot {screenshot}")
if failures:
    sys.exit("\n".join(failures))
