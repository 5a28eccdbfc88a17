#!/usr/bin/env python3
"""scale-model.py OUTDIR - the tables and the cost model of doc/scale.md
from scripts/scale-sim.sh's CSV files in OUTDIR (sim.csv, rounds.csv,
runs.csv, calib.csv).  Writes OUTDIR/tables.md (every table, markdown) and
OUTDIR/model.csv (the model's time per frame from 16 to 65,536 ranks, for
the plot), and prints the tables.

The model, per compositing mode, over the three single-image strategies:

    T(P) = T_net(P) + T_comp(P)
    T_net(P)  = a_n + o (P - 1) + c_n R(P)   fitted (least squares) to the
                network-only runs (label cluster-comm: computation not
                simulated, so only the modelled network's time is left;
                deterministic)
    T_comp(P) = a_c + g B(P)                 fitted to what the full runs
                add over their network time, coefficients kept >= 0

  B(P)  bytes the busiest rank sends in a frame (ICET_BYTES_SENT, MB): the
        network time of its rounds, and the merge work on what arrives;
  R(P)  rounds: radix-k ceil(log_8 P) (k = 8, ICET_MAGIC_K), binary swap
        and tree log2 P;
  o     per rank: the display rank takes the P - 1 pieces one after the
        other (radix-k, binary swap; tree has no collect: 0) (and the per-round traffic crosses more switches as P grows);
        the network-only runs' time grows with P although B falls, so the
        bytes term of the network part is this one (a bytes term fitted
        with a negative coefficient);
  a_c   what does not shrink with P: the encoding of the rank's valid
        viewport (its blocks' bounding rectangle, about the volume's whole
        footprint whatever P, since its blocks are scattered).

Projection beyond the simulated P: B(P) extrapolated per mode and strategy
by a power law fitted to the simulated points (log B = log A + e log P),
R(P) as above.  Full-run times are each configuration's fastest timed
frame (the least disturbed replay of the computation on a shared machine).
"""
import csv
import math
import os
import sys

MAGIC_K = 8
O_PIECE_MS = 0.002
PROJECT = [16, 64, 256, 1024, 4096, 16384, 65536]


def read(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def rounds(strategy, p):
    if p <= 1:
        return 0
    if strategy == "radixk":
        r, g = 0, 1
        while g < p:
            g *= MAGIC_K
            r += 1
        return r
    return math.ceil(math.log2(p))


def pieces(strategy, p):
    """Pieces the display rank collects one by one: P - 1 after radix-k and
    binary swap; none after tree, whose root already holds the image."""
    return 0.0 if strategy == "tree" else p - 1.0


def lstsq(rows, ys):
    """Least squares by the normal equations (few unknowns)."""
    n = len(rows[0])
    ata = [[sum(r[i] * r[j] for r in rows) for j in range(n)] for i in range(n)]
    aty = [sum(r[i] * y for r, y in zip(rows, ys)) for i in range(n)]
    # Gaussian elimination with partial pivoting.
    m = [ata[i] + [aty[i]] for i in range(n)]
    for c in range(n):
        piv = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[piv] = m[piv], m[c]
        if abs(m[c][c]) < 1e-300:
            return None
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [m[i][n] / m[i][i] for i in range(n)]


def fmt(x, d=1):
    return f"{x:.{d}f}"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "build/scale"
    allsim = read(os.path.join(out, "sim.csv"))
    sim = [r for r in allsim if r["label"] == "cluster"]
    comm = {(r["ranks"], r["mode"], r["strategy"]): r for r in allsim if r["label"] == "cluster-comm"}
    rnd = [r for r in read(os.path.join(out, "rounds.csv")) if r["label"] == "cluster"]
    runs = read(os.path.join(out, "runs.csv"))
    # The modes simulated, in this order (early: layered with exit depths).
    modes = [m for m in ("classic", "layered", "early") if any(r["mode"] == m for r in sim)]
    cal = read(os.path.join(out, "calib.csv"))
    md = []

    def table(head, rows):
        md.append("| " + " | ".join(head) + " |")
        md.append("|" + "---|" * len(head))
        for r in rows:
            md.append("| " + " | ".join(str(x) for x in r) + " |")
        md.append("")

    def fastest(r):
        return float(r["time_min_ms"])

    def median(r):
        # Two frames: the median is their mean.
        if int(r["frames"]) == 2:
            return 0.5 * (float(r["time_min_ms"]) + float(r["time_max_ms"]))
        return float(r["time_ms"])

    # ---- simulated table ------------------------------------------------
    if sim:
        r0 = sim[0]
        md.append(f"#### Simulated: {r0['width']}x{r0['height']} RGBA float, volume "
                  f"{r0['volume']}^3, {r0['blocks_per_rank']} blocks a rank, cluster.xml (8 ranks a node)")
        md.append("")
        rows = []
        for r in sorted(sim, key=lambda r: (int(r["ranks"]), r["mode"], r["strategy"])):
            rows.append([r["ranks"], r["grid"], r["mode"], r["strategy"],
                         fmt(median(r), 2), fmt(fastest(r), 2),
                         fmt(float(r["compress_ms"]), 2), fmt(float(r["interlace_ms"]), 2),
                         fmt(float(r["blend_ms"]), 2), fmt(float(r["collect_ms"]), 2),
                         fmt(float(r["bytes_sent_sum"]) / 1e6, 1),
                         fmt(float(r["bytes_sent_max_rank"]) / 1e6, 2),
                         f"{int(r['fragments']) / 1e6:.2f}",
                         f"{float(r.get('last_stage_fragments') or 0) / 1e6:.2f}",
                         r["active_px_max_rank"],
                         r["viewport_px_max_rank"], r["layers_max"],
                         "ok" if r["failed"] == "0" and r["icet_errors"] == "0" else "FAIL"])
        table(["P", "grid", "mode", "strategy", "time ms (median)", "fastest ms", "compress",
               "interlace", "blend+merge", "collect", "MB sent (all ranks)",
               "MB sent (busiest)", "fragments (M)", "last stage (M)", "active px (largest rank)",
               "viewport px (largest)", "layers", "check"], rows)

    # ---- runs -----------------------------------------------------------
    if runs:
        md.append("#### What each run cost (`/usr/bin/time -v`; PSS sampled every 2 s)")
        md.append("")
        table(["run", "P", "status", "wall s", "user s", "sys s", "max RSS MB", "peak PSS MB"],
              [[r["label"], r["ranks"], r["status"], r["wall_s"], r["user_s"], r["sys_s"],
                r["max_rss_mb"], r["peak_pss_mb"]] for r in runs])

    # ---- per round ------------------------------------------------------
    if rnd:
        md.append("#### Radix-k per round (last timed frame): bytes summed over ranks / busiest rank, MB")
        md.append("")
        ps = sorted({int(r["ranks"]) for r in rnd})
        rows = []
        for p in ps:
            for mode in modes:
                rr = [r for r in rnd if int(r["ranks"]) == p and r["mode"] == mode
                      and r["strategy"] == "radixk"]
                cells = []
                for r in sorted(rr, key=lambda r: (int(r["round"]) < 0, int(r["round"]), r["tag"])):
                    cells.append(f"{r['tag']}: {float(r['bytes_sum']) / 1e6:.1f} / "
                                 f"{float(r['bytes_max_rank']) / 1e6:.2f} ({r['messages']} msgs)")
                rows.append([p, mode, "; ".join(cells)])
        table(["P", "mode", "tag: all / busiest (messages)"], rows)

    # ---- calibration ----------------------------------------------------
    if cal:
        md.append("#### Calibration: one node, smpirun (one-node.xml) against mpiexec on this machine")
        md.append("")
        rows = []
        keys = sorted({(int(r["ranks"]), r["mode"], r["strategy"]) for r in cal})
        for p, mode, s in keys:
            sm = [r for r in cal if r["label"] == "smpi-one-node" and int(r["ranks"]) == p
                  and r["mode"] == mode and r["strategy"] == s]
            mp = [r for r in cal if r["label"] == "mpiexec" and int(r["ranks"]) == p
                  and r["mode"] == mode and r["strategy"] == s]
            if not sm or not mp:
                continue
            a, b = sm[-1], mp[-1]
            rows.append([p, mode, s, fmt(median(a), 2), fmt(median(b), 2),
                         fmt(median(a) / median(b), 2), fmt(fastest(a), 2), fmt(fastest(b), 2),
                         fmt(fastest(a) / fastest(b), 2),
                         fmt(float(a["bytes_sent_sum"]) / 1e6, 1),
                         fmt(float(b["bytes_sent_sum"]) / 1e6, 1)])
        table(["P", "mode", "strategy", "smpirun ms (median)", "mpiexec ms (median)",
               "sim / real", "smpirun fastest", "mpiexec fastest", "sim / real (fastest)",
               "MB sent sim", "MB sent real"], rows)

    # ---- the network's share ---------------------------------------------
    if sim and comm:
        md.append("#### The network's share: the same frames with computation not simulated "
                  "(smpi/simulate-computation:no), against the full simulation (fastest frame)")
        md.append("")
        rows = []
        for r in sorted(sim, key=lambda r: (int(r["ranks"]), r["mode"], r["strategy"])):
            c = comm.get((r["ranks"], r["mode"], r["strategy"]))
            if not c:
                continue
            rows.append([r["ranks"], r["mode"], r["strategy"], fmt(float(c["time_ms"]), 3),
                         fmt(fastest(r), 2), f"{100 * float(c['time_ms']) / fastest(r):.0f}%"])
        table(["P", "mode", "strategy", "network only ms", "full ms", "network share"], rows)
        md.append("Network-only time fitted per mode on the busiest rank's bytes instead, "
                  "T = a + b B(P) + c R(P): b comes out negative (the time grows while B falls), "
                  "so the model below uses P - 1 instead:")
        md.append("")
        prow = []
        for mode in modes:
            pts = [c for k, c in comm.items() if k[1] == mode]
            if len(pts) < 3:
                continue
            X = [[1.0, float(c["bytes_sent_max_rank"]) / 1e6, rounds(c["strategy"], int(c["ranks"]))]
                 for c in pts]
            Y = [float(c["time_ms"]) for c in pts]
            cf = lstsq(X, Y)
            if cf is None:
                continue
            err = [abs(cf[0] + cf[1] * x[1] + cf[2] * x[2] - y) / y for x, y in zip(X, Y) if y > 0]
            prow.append([mode, fmt(cf[0], 3), fmt(cf[1], 4), fmt(cf[2], 4),
                         f"{1.0 / cf[1]:.1f}" if cf[1] > 0 else "-",
                         f"{100 * math.sqrt(sum(e * e for e in err) / len(err)):.0f}%", len(pts)])
        table(["mode", "a ms", "b ms/MB", "c ms/round", "effective GB/s (1/b)",
               "rms relative error", "points"], prow)

    # ---- model ----------------------------------------------------------
    # Network part fitted on the network-only runs; computation part on
    # what the full runs add, with non-negative coefficients.
    model_rows = []
    if sim and comm:
        md.append("#### Cost model: T(P) = T_net(P) + T_comp(P), T_net = a + o (P-1) + c R(P), "
                  "T_comp = a_c + g B(P)")
        md.append("")
        fit_rows, proj_rows, par_rows = [], [], []
        for mode in modes:
            cp = [c for k, c in comm.items() if k[1] == mode]
            fp = [r for r in sim if r["mode"] == mode
                  and (r["ranks"], r["mode"], r["strategy"]) in comm]
            if len(cp) < 3 or len(fp) < 2:
                continue
            X = [[1.0, pieces(c["strategy"], int(c["ranks"])), rounds(c["strategy"], int(c["ranks"]))]
                 for c in cp]
            net = lstsq(X, [float(c["time_ms"]) for c in cp])
            if net is None:
                continue
            an, bn, cn = net

            def t_net(bmb, s, p):
                return an + bn * pieces(s, p) + cn * rounds(s, p)
            # Computation: what the full run adds over its own network time,
            # a_c + g * B (ms, MB), least squares clipped at zero.
            Xc = [[1.0, float(r["bytes_sent_max_rank"]) / 1e6] for r in fp]
            Yc = [fastest(r) - float(comm[(r["ranks"], r["mode"], r["strategy"])]["time_ms"])
                  for r in fp]
            comp = lstsq(Xc, Yc) or [0.0, 0.0]
            if comp[1] < 0:
                comp = [sum(Yc) / len(Yc), 0.0]
            if comp[0] < 0:
                g = sum(x[1] * y for x, y in zip(Xc, Yc)) / sum(x[1] * x[1] for x in Xc)
                comp = [0.0, max(g, 0.0)]
            ac, gc = comp
            res = []
            for r in fp:
                p, st = int(r["ranks"]), r["strategy"]
                bmb = float(r["bytes_sent_max_rank"]) / 1e6
                t = t_net(bmb, st, p) + ac + gc * bmb
                res.append((t - fastest(r)) / fastest(r))
                fit_rows.append([mode, st, p, fmt(float(comm[(r["ranks"], mode, st)]["time_ms"]), 2),
                                 fmt(t_net(bmb, st, p), 2), fmt(fastest(r), 2), fmt(median(r), 2),
                                 fmt(t, 2), f"{100 * (t - fastest(r)) / fastest(r):+.0f}%"])
            rms = math.sqrt(sum(e * e for e in res) / len(res))
            par_rows.append([mode, fmt(an, 2), fmt(bn * 1e3, 1), fmt(cn, 2), fmt(ac, 1), fmt(gc, 2),
                             f"{100 * rms:.0f}%"])
            for st in ("radixk", "bswap", "tree"):
                sp = sorted([r for r in fp if r["strategy"] == st], key=lambda r: int(r["ranks"]))
                if len(sp) < 2:
                    continue
                lx = [math.log(int(r["ranks"])) for r in sp]
                ly = [math.log(float(r["bytes_sent_max_rank"]) / 1e6) for r in sp]
                pw = lstsq([[1.0, x] for x in lx], ly)
                row = [mode, st, f"{pw[1]:+.2f}"]
                for p in PROJECT:
                    bp = math.exp(pw[0] + pw[1] * math.log(p))
                    tn = t_net(bp, st, p)
                    t = tn + ac + gc * bp
                    model_rows.append([mode, st, p, t, bp])
                    if p >= 1024:
                        row.append(f"{t:.0f} (net {tn:.1f}; {bp:.2f} MB)")
                proj_rows.append(row)
        table(["mode", "net a ms", "net o us/rank", "net c ms/round", "comp a ms", "comp g ms/MB",
               "rms error vs fastest frame"], par_rows)
        md.append("Fit against the simulated points:")
        md.append("")
        table(["mode", "strategy", "P", "network-only ms", "T_net model", "full ms (fastest)",
               "full ms (median)", "model ms", "error vs fastest"], fit_rows)
        md.append("Projection: ms per frame (network part; the busiest rank's MB from the power law "
                  "B = A P^e fitted to the simulated points):")
        md.append("")
        table(["mode", "strategy", "e"] + [f"P={p}" for p in PROJECT if p >= 1024], proj_rows)
    with open(os.path.join(out, "model.csv"), "w") as f:
        for m, s, p, t, bp in model_rows:
            f.write(f"{m},{s},{p},{t:.4f},{bp:.4f}\n")
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
