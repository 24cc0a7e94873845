"""Markdown tables, numbers, SVG plots and atomic writes for the generated docs
(docs/validation.md, docs/calibration.md)."""
import html
import math
import os
import statistics
import subprocess

from .paths import REPO

PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def write_atomic(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def git_commit():
    def git(*a):
        return subprocess.run(["git", "-C", str(REPO), *a], capture_output=True, text=True, check=True).stdout
    try:
        dirty = git("status", "--porcelain", "--untracked-files=no").strip()
        return git("rev-parse", "--short", "HEAD").strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}f}"


def pm(mean, sd, digits=3):
    return fmt(mean, digits) + ("" if sd is None else f" ± {sd:.{digits}f}")


def pct(ours, ref):
    return None if ours is None else 100 * (ours - ref) / ref


def fpct(p):
    return "–" if p is None else f"{p:+.1f} %"


def yn(b):
    return "–" if b is None else ("yes" if b else "no")


def table(headers, rows):
    return (["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
            + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows] + [""])


def mean_sd(values):
    values = [v for v in values if v is not None]
    if not values:
        return None, None
    return statistics.fmean(values), statistics.stdev(values) if len(values) > 1 else None


def nice_ticks(lo, hi, n=6):
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw - 1e-12)
    first = math.ceil(lo / step - 1e-9)
    return [round(k * step, 10) for k in range(first, math.floor(hi / step + 1e-9) + 1)]


def svg_plot(title, xlabel, ylabel, series, xlim, ylim, legend_top=True):
    """A line/point plot. Each series: label, x, y, and optionally colour, dash, band
    (lo, hi lists), err (list), marker (bool), labels (text per point). The legend is in
    the top or bottom right corner."""
    W, H, L, R, T, B = 640, 360, 62, 16, 34, 46
    (x0, x1), (y0, y1) = xlim, ylim
    sx = lambda x: L + (x - x0) / (x1 - x0) * (W - L - R)
    sy = lambda y: H - B - (y - y0) / (y1 - y0) * (H - T - B)
    pts = lambda xs, ys: " ".join(f"{sx(a):.1f},{sy(b):.1f}" for a, b in zip(xs, ys))
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {H}" width="{W}" height="{H}" '
         'font-family="Helvetica, Arial, sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<clipPath id="area"><rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}"/></clipPath>',
         f'<text x="{W / 2}" y="21" text-anchor="middle" font-size="15" font-weight="bold">{html.escape(title)}</text>']
    for t in nice_ticks(x0, x1):
        o.append(f'<line x1="{sx(t):.1f}" x2="{sx(t):.1f}" y1="{T}" y2="{H - B}" stroke="#e4e4e4"/>'
                 f'<text x="{sx(t):.1f}" y="{H - B + 16}" text-anchor="middle">{t:g}</text>')
    for t in nice_ticks(y0, y1):
        o.append(f'<line x1="{L}" x2="{W - R}" y1="{sy(t):.1f}" y2="{sy(t):.1f}" stroke="#e4e4e4"/>'
                 f'<text x="{L - 6}" y="{sy(t) + 4:.1f}" text-anchor="end">{t:g}</text>')
    o.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="#333"/>')
    o.append(f'<text x="{(L + W - R) / 2}" y="{H - 8}" text-anchor="middle">{html.escape(xlabel)}</text>')
    o.append(f'<text transform="translate(16 {(T + H - B) / 2}) rotate(-90)" text-anchor="middle">'
             f'{html.escape(ylabel)}</text>')
    o.append('<g clip-path="url(#area)">')
    for i, s in enumerate(series):
        c = s.setdefault("colour", PALETTE[i % len(PALETTE)])
        dash = ' stroke-dasharray="6 4"' if s.get("dash") else ""
        if s.get("band"):
            lo, hi = s["band"]
            o.append(f'<polygon points="{pts(s["x"], hi)} {pts(s["x"][::-1], lo[::-1])}" '
                     f'fill="{c}" fill-opacity="0.18" stroke="none"/>')
        o.append(f'<polyline points="{pts(s["x"], s["y"])}" fill="none" stroke="{c}" stroke-width="2"{dash}/>')
        for j, (a, b) in enumerate(zip(s["x"], s["y"])):
            if s.get("err") and s["err"][j]:
                e = s["err"][j]
                o.append(f'<line x1="{sx(a):.1f}" x2="{sx(a):.1f}" y1="{sy(b - e):.1f}" '
                         f'y2="{sy(b + e):.1f}" stroke="{c}" stroke-width="1.5"/>')
            if s.get("marker"):
                o.append(f'<circle cx="{sx(a):.1f}" cy="{sy(b):.1f}" r="3.5" fill="{c}"/>')
            if s.get("labels"):
                o.append(f'<text x="{sx(a) + 6:.1f}" y="{sy(b) - 6:.1f}" font-size="11" '
                         f'fill="{c}">{html.escape(s["labels"][j])}</text>')
    o.append("</g>")
    named = [s for s in series if s.get("label")]
    width = 46 + 7 * max((len(s["label"]) for s in named), default=0)
    lx, ly = W - R - width - 8, T + 8 if legend_top else H - B - 16 - 18 * len(named)
    o.append(f'<rect x="{lx}" y="{ly}" width="{width}" height="{18 * len(named) + 8}" '
             'fill="white" fill-opacity="0.9" stroke="#999"/>')
    for k, s in enumerate(named):
        y = ly + 16 + 18 * k
        dash = ' stroke-dasharray="6 4"' if s.get("dash") else ""
        o.append(f'<line x1="{lx + 8}" x2="{lx + 30}" y1="{y - 4}" y2="{y - 4}" stroke="{s["colour"]}" '
                 f'stroke-width="2"{dash}/><text x="{lx + 36}" y="{y}">{html.escape(s["label"])}</text>')
    return "\n".join(o) + "\n</svg>\n"
