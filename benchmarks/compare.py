#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Summarise Google Benchmark JSON runs: medians over repetitions, noise, ratios to the scalar
build and to a baseline (regressions beyond the noise flagged), the llvmpipe peer beside the
frame workloads, and SVG plots. Pure Python (no numpy): runs wherever python3 does."""
import argparse, json, os, re, statistics, sys


# BM_ThreadScaling's counters (frame_bench.cpp).
SCALING_COUNTERS = ("speedup", "speedup_first_frame", "speedup_vs_faster_core", "two_core_efficiency",
                    "core_speed_ratio", "arithmetic_speedup", "streaming_speedup", "ns_per_triangle")


def load(paths):
    runs, context = {}, {}
    for p in paths:
        with open(p) as f:
            d = json.load(f)
        context = d.get("context", context)
        for b in d["benchmarks"]:
            if b.get("run_type") != "iteration":
                continue
            name = b["run_name"] if "run_name" in b else b["name"]
            name = re.sub(r"/repeats:\d+", "", name)
            # Thread runs by wall time (UseRealTime names end in /real_time): cpu_time is the
            # calling thread's alone.
            t = b["real_time"] if re.search(r"(/threads:\d+)?/real_time$|/threads:\d+$", name) else b["cpu_time"]
            r = runs.setdefault(name, {"times": [], "unit": b["time_unit"], "counters": {}})
            r["times"].append(t)
            for k in ("px_per_s", "pixels", "triangles") + SCALING_COUNTERS:
                if k in b:
                    r["counters"].setdefault(k, []).append(b[k])
    out = {}
    for name, r in runs.items():
        ts = sorted(r["times"])
        med = statistics.median(ts)
        q1, q3 = ts[len(ts) // 4], ts[(3 * len(ts)) // 4]
        out[name] = {"median": med, "unit": r["unit"], "noise": (q3 - q1) / med if med else 0,
                     "n": len(ts), "px_per_s": statistics.median(r["counters"]["px_per_s"]) if "px_per_s" in r["counters"] else None,
                     "pixels": r["counters"].get("pixels", [None])[0],
                     **{k: statistics.median(r["counters"][k]) if k in r["counters"] else None
                        for k in SCALING_COUNTERS}}
    return out, context


def parse_peer(path):
    names = {"quad 2 tris": "quad", "sphere 2k tris": "sphere2k", "sphere 20k tris": "sphere20k", "sphere 100k tris": "sphere100k"}
    shaders = {"gouraud(vertex-lit)": "gouraud", "phong 1 light": "phong1", "phong 1 light+shadow": "phong1shadow", "phong 4 lights": "phong4"}
    peer = {}
    for line in open(path):
        m = re.match(r"(\S+ \S+ tris)\s+(\S+(?: \S+)*?)\s+frags=\s*(\d+)\s+median\s+([\d.]+) ms", line)
        if m and m.group(1) in names and m.group(2) in shaders:
            peer[(names[m.group(1)], shaders[m.group(2)])] = (float(m.group(4)), int(m.group(3)))
    return peer


def svg_lines(title, series, xlabel, ylabel, path, logx=True):
    """series: {label: [(x, y), ...]} as a simple line chart."""
    import math
    w, h, l, b = 640, 360, 70, 50
    xs = [x for s in series.values() for x, _ in s]
    ys = [y for s in series.values() for _, y in s]
    if not xs:
        return
    fx = (lambda x: math.log10(x)) if logx else (lambda x: x)
    x0, x1, y1 = fx(min(xs)), fx(max(xs)), max(ys) * 1.05
    px = lambda x: l + (fx(x) - x0) / ((x1 - x0) or 1) * (w - l - 20)
    py = lambda y: h - b - y / (y1 or 1) * (h - b - 30)
    colours = ["#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2"]
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11">',
         f'<text x="{w/2}" y="16" text-anchor="middle" font-size="13">{title}</text>',
         f'<line x1="{l}" y1="{h-b}" x2="{w-20}" y2="{h-b}" stroke="black"/><line x1="{l}" y1="30" x2="{l}" y2="{h-b}" stroke="black"/>',
         f'<text x="{w/2}" y="{h-12}" text-anchor="middle">{xlabel}</text>',
         f'<text x="14" y="{h/2}" transform="rotate(-90 14 {h/2})" text-anchor="middle">{ylabel}</text>']
    for k in range(5):
        yv = y1 * k / 4
        o.append(f'<text x="{l-5}" y="{py(yv)+4}" text-anchor="end">{yv:.3g}</text>')
    for x in sorted(set(xs)):
        o.append(f'<text x="{px(x)}" y="{h-b+15}" text-anchor="middle">{x:g}</text>')
    for i, (label, pts) in enumerate(sorted(series.items())):
        c = colours[i % len(colours)]
        pts = sorted(pts)
        o.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (c, " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in pts)))
        o.append(f'<text x="{w-140}" y="{40+14*i}" fill="{c}">{label}</text>')
    o.append("</svg>")
    open(path, "w").write("\n".join(o))


def svg_bars(title, bars, ylabel, path, reference_line=None):
    """bars: [(label, value)]"""
    w, h, l, b = max(640, 28 * len(bars) + 100), 400, 70, 150
    vmax = max([v for _, v in bars] + [reference_line or 0]) * 1.1 or 1
    bw = (w - l - 20) / max(len(bars), 1)
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="10">',
         f'<text x="{w/2}" y="16" text-anchor="middle" font-size="13">{title}</text>',
         f'<line x1="{l}" y1="{h-b}" x2="{w-20}" y2="{h-b}" stroke="black"/>',
         f'<text x="14" y="{(h-b)/2}" transform="rotate(-90 14 {(h-b)/2})" text-anchor="middle">{ylabel}</text>']
    for k in range(5):
        yv = vmax * k / 4
        y = h - b - yv / vmax * (h - b - 30)
        o.append(f'<text x="{l-5}" y="{y+4}" text-anchor="end">{yv:.3g}</text>')
    for i, (label, v) in enumerate(bars):
        x = l + i * bw + 2
        bh = v / vmax * (h - b - 30)
        o.append(f'<rect x="{x:.1f}" y="{h-b-bh:.1f}" width="{bw-4:.1f}" height="{bh:.1f}" fill="#1f77b4"/>')
        o.append(f'<text x="{x+bw/2:.1f}" y="{h-b+8}" transform="rotate(60 {x+bw/2:.1f} {h-b+8})">{label}</text>')
    if reference_line:
        y = h - b - reference_line / vmax * (h - b - 30)
        o.append(f'<line x1="{l}" y1="{y:.1f}" x2="{w-20}" y2="{y:.1f}" stroke="#d62728" stroke-dasharray="4"/>')
    o.append("</svg>")
    open(path, "w").write("\n".join(o))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--baseline")
    ap.add_argument("--peer")
    ap.add_argument("--peer2", help="the peer's run on two threads (LP_NUM_THREADS=2)")
    ap.add_argument("--save")
    ap.add_argument("--out", default="out/bench")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cur, context = load(a.runs)
    base = json.load(open(a.baseline))["benchmarks"] if a.baseline and os.path.exists(a.baseline) else {}
    peer = parse_peer(a.peer) if a.peer else {}
    peer2 = parse_peer(a.peer2) if a.peer2 else {}
    lines, regressions = [], []
    lines.append(f"# slr benchmarks: {context.get('date', '')} on {context.get('host_name', '')}, "
                 f"{context.get('num_cpus', '?')} CPUs; medians of {max((r['n'] for r in cur.values()), default=0)} repetitions (cpu time; real time for thread runs)")
    lines.append("")
    lines.append("| benchmark | median | noise (IQR/median) | vs scalar | vs baseline |")
    lines.append("|---|---|---|---|---|")
    for name in sorted(cur):
        if name.startswith("BM_ThreadScaling/"):
            continue  # its iteration time is four frames and a pause: its counters are its result (below)
        r = cur[name]
        scalar_name = re.sub(r"/(avx512|avx2|sse4\.2|sse2)(/|$)", r"/scalar\2", name)
        vs_scalar = cur[scalar_name]["median"] / r["median"] if scalar_name != name and scalar_name in cur else None
        vs_base = ""
        if name in base:
            ratio = r["median"] / base[name]["median"]
            noise = max(2 * r["noise"], 2 * base[name].get("noise", 0), 0.03)
            flag = " **REGRESSION**" if ratio > 1 + noise else (" faster" if ratio < 1 - noise else "")
            vs_base = f"{ratio:.3f}x time{flag} (noise {noise:.1%})"
            if flag.startswith(" **"):
                regressions.append(f"{name}: {ratio:.3f}x the baseline's time (noise {noise:.1%})")
        lines.append(f"| {name} | {r['median']:.4g} {r['unit']} | {r['noise']:.1%} | "
                     f"{'%.1fx faster' % vs_scalar if vs_scalar else ''} | {vs_base} |")
    if peer:
        lines += ["", "## Whole frames beside the llvmpipe peer (one thread, same workloads, this run)", "",
                  "| workload | shader | slr best target (ms) | llvmpipe (ms) | slr / llvmpipe speed | pixels slr / peer |", "|---|---|---|---|---|---|"]
        for (wl, sh), (pms, pfr) in sorted(peer.items()):
            cands = [n for n in cur if n.startswith(f"BM_Frame/{wl}/{sh}/") and n.endswith("/rgba8") and "/scalar/" not in n]
            if not cands:
                continue
            best = min(cands, key=lambda n: cur[n]["median"])
            ms = cur[best]["median"] * {"ms": 1, "us": 1e-3, "ns": 1e-6}[cur[best]["unit"]]
            lines.append(f"| {wl} | {sh} | {ms:.3f} ({best.split('/')[3]}) | {pms:.3f} | {pms / ms:.2f}x | {cur[best]['pixels']:.0f} / {pfr} |")
    if peer2:
        lines += ["", "## Whole frames on two threads beside llvmpipe on two (LP_NUM_THREADS=2, real time, this run)", "",
                  "| workload | shader | slr two threads (ms) | llvmpipe two threads (ms) | slr / llvmpipe speed |", "|---|---|---|---|---|"]
        for (wl, sh), (pms, pfr) in sorted(peer2.items()):
            cands = [n for n in cur if re.match(rf"BM_Frame/{wl}/{sh}/[^/]+/rgba8/threads:2(/real_time)?$", n)]
            if not cands:
                continue
            r = cur[cands[0]]
            ms = r["median"] * {"ms": 1, "us": 1e-3, "ns": 1e-6}[r["unit"]]
            lines.append(f"| {wl} | {sh} | {ms:.3f} | {pms:.3f} | {pms / ms:.2f}x |")
    front = [(n, r) for n, r in sorted(cur.items()) if n.startswith("BM_FrontEnd/") and r.get("ns_per_triangle")]
    if front:
        lines += ["", "## The front end alone (vertex stage, set-up, binning)", "",
                  "| workload | ms | ns per triangle |", "|---|---|---|"]
        for n, r in front:
            lines.append(f"| {n.replace('BM_FrontEnd/', '')} | {r['median']:.3f} | {r['ns_per_triangle']:.1f} |")
    threads = [(n, cur[n]) for n in cur if re.search(r"/threads:2(/real_time)?$", n)]
    if threads:
        lines += ["", "## Two threads vs one (real time)", ""]
        for n, r in threads:
            one = cur.get(n.replace("/threads:2", "/threads:1"))
            if one:
                lines.append(f"- {n.split('/threads:')[0]}: {one['median'] / r['median']:.2f}x")
    scaling = [(n, r) for n, r in cur.items() if n.startswith("BM_ThreadScaling/") and r.get("speedup")]
    if scaling:
        lines += ["", "## Two threads vs one, alternated in one process (median of per-iteration ratios)", "",
                  "One thread: each renderer's second frame (after one of its own), on each of the first two CPUs, "
                  "pinned; speedup against their mean and against the faster; efficiency: the time both cores would "
                  "take at their one-thread speeds with nothing lost / the two threads' time. First frame: after the "
                  "other renderer's. The machine's own two-core speedups (pinned threads), in the same iterations.", "",
                  "| frame | speedup | vs faster core | efficiency | core speed ratio | first frame | machine: arithmetic | machine: streaming |",
                  "|---|---|---|---|---|---|---|---|"]
        fmt = lambda v: f"{v:.2f}x" if v else "-"
        for n, r in sorted(scaling):
            eff = r.get("two_core_efficiency")
            lines.append(f"| {n.replace('BM_ThreadScaling/', '').replace('/real_time', '')} | {fmt(r['speedup'])} | "
                         f"{fmt(r.get('speedup_vs_faster_core'))} | {f'{eff:.0%}' if eff else '-'} | "
                         f"{fmt(r.get('core_speed_ratio'))} | {fmt(r.get('speedup_first_frame'))} | "
                         f"{fmt(r.get('arithmetic_speedup'))} | {fmt(r.get('streaming_speedup'))} |")
    lines += ["", "## Regressions beyond the noise", ""] + ([f"- {x}" for x in regressions] or ["none"])
    # Plots.
    spans = {}
    for n, r in cur.items():
        m = re.match(r"BM_Span/(\w+)/([\w.]+)/(\d+)$", n)
        if m and r["px_per_s"]:
            spans.setdefault(m.group(1), {}).setdefault(m.group(2), []).append((int(m.group(3)), r["px_per_s"] / 1e9))
    figs = []
    for shader, series in spans.items():
        f = f"span_{shader}.svg"
        svg_lines(f"span kernel, {shader}: throughput against span length", series, "span length (pixels)", "Gpx/s", os.path.join(a.out, f))
        figs.append(f)
    frames = [(n.replace("BM_Frame/", ""), r["px_per_s"] / 1e6) for n, r in sorted(cur.items()) if n.startswith("BM_Frame/") and r["px_per_s"]]
    if frames:
        svg_bars("whole frames: covered pixels per second", frames, "Mpx/s", os.path.join(a.out, "frames.svg"))
        figs.append("frames.svg")
    hist = [(n.replace("BM_", ""), base[n]["median"] / cur[n]["median"]) for n in sorted(cur) if n in base]
    if hist:
        svg_bars("speed against the baseline (1 = unchanged; above = faster)", hist, "baseline time / this time", os.path.join(a.out, "baseline.svg"), reference_line=1.0)
        figs.append("baseline.svg")
    md = "\n".join(lines) + "\n"
    open(os.path.join(a.out, "summary.md"), "w").write(md)
    html = "<!DOCTYPE html><html><head><meta charset='utf-8'><title>slr benchmarks</title></head><body><pre>" + \
        md.replace("&", "&amp;").replace("<", "&lt;") + "</pre>" + "".join(f"<p><img src='{f}'></p>" for f in figs) + "</body></html>"
    open(os.path.join(a.out, "index.html"), "w").write(html)
    print(md)
    if a.save:
        json.dump({"context": context, "benchmarks": cur}, open(a.save, "w"), indent=1, sort_keys=True)
        print(f"saved baseline {a.save}")
    return 1 if regressions else 0


if __name__ == "__main__":
    sys.exit(main())
