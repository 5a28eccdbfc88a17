# bench-layered.awk - turns layered_timing CSV files into gnuplot data and
# markdown tables (scripts/bench-layered.sh calls it).
#
#   awk -v mode=MODE [-v si=radixk] [-v method=..] [-v format=..] [-v ranks=R]
#       [-v blocks=B] -f bench-layered.awk FILE.csv [ROUNDS.csv]
#
# Modes: blocks, strategies, ranklist (lists found in the file); fig3,
# bytes (gnuplot rows per rank count, one column pair per blocks-per-rank
# count, late then early); acc (one series of the accuracy scatter);
# early_ratio (early / late per blocks-per-rank count, one strategy and
# rank count); work, empty (gnuplot rows); md_fig3, md_ref, md_phases,
# md_acc, md_work, md_empty, md_early_fig3, md_early_bytes, md_early_acc,
# md_early_bound (markdown); md_early_rounds reads a -rounds file
# (layered_timing's per-tag CSV) given after the sweep CSV.
# Method "layered" is late blending, "early" early blending.
# Rows with IceT errors are kept but flagged in the markdown tables.
BEGIN { FS = "," }
NR == 1 || $1 == "ranks" {
    delete col
    for (i = 1; i <= NF; i++) col[$i] = i
    rounds_file = ("tag" in col)
    next
}
function v(name) { return (name in col) ? $(col[name]) : "" }
# A row of a rounds file: kept apart from the sweep's rows.
rounds_file {
    rk = v("single_image") SUBSEP v("ranks") SUBSEP v("blocks_per_rank") SUBSEP v("method") \
         SUBSEP v("format") SUBSEP v("tag")
    if (!(rk in RB)) { nrr++; rrow[nrr] = rk }
    RB[rk] = v("bytes_sum"); RF[rk] = v("fragments"); RM_[rk] = v("messages")
    next
}
function add_set(arr, n, x,    i) {
    for (i = 1; i <= n; i++) if (arr[i] == x) return n
    arr[n + 1] = x
    return n + 1
}
function sort_num(arr, n,    i, j, t) {
    for (i = 2; i <= n; i++) {
        t = arr[i]
        for (j = i - 1; j >= 1 && arr[j] + 0 > t + 0; j--) arr[j + 1] = arr[j]
        arr[j + 1] = t
    }
}
function pm(m, s) { return sprintf("%.1f ± %.1f", m, s) }
function ratio(a, b) { return (a == "" || b == "" || b + 0 == 0) ? "NaN" : (a + 0) / (b + 0) }
function fmt2(x) { return x == "NaN" ? "-" : sprintf("%.2f", x) }
function fmt3(x) { return x == "NaN" ? "-" : sprintf("%.3f", x) }
function ranks_label(r) { return r (r > v_cores ? "*" : "") }
{
    v_cores = v("cores")
    r = v("ranks"); b = v("blocks_per_rank"); s = v("single_image")
    m = v("method"); f = v("format"); L = v("layers")
    nr = add_set(R, nr, r)
    nb = add_set(B, nb, b)
    ns = add_set(S, ns, s)
    key = s SUBSEP r SUBSEP b SUBSEP m SUBSEP f SUBSEP L SUBSEP v("zoom") SUBSEP v("band")
    seen[key] = 1
    T[key] = v("total_ms"); SD[key] = v("sd_ms"); MB[key] = v("bytes_sum") / 1e6
    MED[key] = v("median_ms"); MIN[key] = v("min_ms"); LF[key] = v("last_frags"); FS_[key] = v("frags_sent")
    XE[key] = v("exact_max_err"); BR[key] = v("bound_ratio"); OB[key] = v("over_bound")
    MBX[key] = v("bytes_max") / 1e6
    PH[key] = sprintf("%.1f | %.1f | %.1f | %.1f | %.1f", v("compress_ms"),
                      v("interlace_ms"), v("merge_ms"), v("blend_ms"), v("collect_ms"))
    RM[key] = v("rmse"); MX[key] = v("max_err"); ER[key] = v("icet_errors")
    LP[key] = v("layers_passed"); FR[key] = v("fragments"); CV[key] = v("covered_pixels")
    RT[key] = v("ratio_classic"); CP[key] = v("compress_ms")
    if (v("icet_errors") > 0) errors++
    rows[++nrows] = key
    zb[nrows] = v("zoom") SUBSEP v("band")
}
# Classic time of (si, ranks): the mean over the block counts (one image a
# rank whatever the blocks, so the runs differ only by noise and order).
function classic(s, r, f, what,    i, k, n, sum, parts) {
    n = 0; sum = 0
    for (i = 1; i <= nrows; i++) {
        split(rows[i], parts, SUBSEP)
        if (parts[1] == s && parts[2] == r && parts[4] == "classic" && parts[5] == f) {
            k = rows[i]; n++
            sum += (what == "sd" ? SD[k] : what == "mb" ? MB[k] : T[k])
        }
    }
    return n ? sum / n : "NaN"
}
# The classic row measured beside layered row k (layers field L).
function classic_row(k, L,    c) {
    c = k; sub(SUBSEP "layered" SUBSEP, SUBSEP "classic" SUBSEP, c)
    sub(SUBSEP L SUBSEP, SUBSEP "-" SUBSEP, c)
    return c
}
function find(s, r, b, m, f, L,    i, parts) {
    for (i = 1; i <= nrows; i++) {
        split(rows[i], parts, SUBSEP)
        if (parts[1] == s && parts[2] == r && parts[3] == b && parts[4] == m \
            && parts[5] == f && (L == "" || parts[6] == L)) return rows[i]
    }
    return ""
}
END {
    sort_num(R, nr); sort_num(B, nb)
    if (mode == "ranklist") { for (j = 1; j <= nr; j++) printf "%s%s", R[j], (j < nr ? " " : "\n") }
    if (mode == "blocks") { for (j = 1; j <= nb; j++) printf "%s%s", B[j], (j < nb ? " " : "\n") }
    if (mode == "strategies") { for (j = 1; j <= ns; j++) printf "%s%s", S[j], (j < ns ? " " : "\n") }
    if (mode == "fig3" || mode == "bytes") {
        printf "# ranks classic"
        for (j = 1; j <= nb; j++) printf " late_%s", B[j]
        for (j = 1; j <= nb; j++) printf " early_%s", B[j]
        printf "\n"
        for (i = 1; i <= nr; i++) {
            if (mode == "fig3") printf "%s %s %s", R[i], classic(si, R[i], "float", "t"), classic(si, R[i], "float", "sd")
            else printf "%s %s", R[i], classic(si, R[i], "float", "mb")
            for (mm = 1; mm <= 2; mm++) for (j = 1; j <= nb; j++) {
                k = find(si, R[i], B[j], (mm == 1 ? "layered" : "early"), "float", "blocks")
                if (mode == "fig3") printf " %s %s", (k == "" ? "NaN" : T[k]), (k == "" ? "NaN" : SD[k])
                else printf " %s", (k == "" ? "NaN" : MB[k])
            }
            printf "\n"
        }
    }
    if (mode == "acc") {
        print "# total_ms rmse max_err ranks blocks"
        for (i = 1; i <= nrows; i++) {
            split(rows[i], p, SUBSEP)
            if (p[1] == si && p[4] == method && p[5] == format)
                print T[rows[i]], RM[rows[i]], MX[rows[i]], p[2], p[3]
        }
    }
    if (mode == "work") {
        print "# fragments_M covered_M classic_ms layered_ms classic_sd layered_sd"
        for (i = 1; i <= nrows; i++) {
            split(rows[i], p, SUBSEP)
            if (p[4] != "layered") continue
            c = classic_row(rows[i], p[6])
            print FR[rows[i]] / 1e6, CV[rows[i]] / 1e6, T[c], T[rows[i]], SD[c], SD[rows[i]]
        }
    }
    if (mode == "empty") {
        print "# layers_passed total_ms sd_ms MB_sum"
        for (i = 1; i <= nrows; i++) {
            split(rows[i], p, SUBSEP)
            if (p[4] == "layered") print LP[rows[i]], T[rows[i]], SD[rows[i]], MB[rows[i]]
        }
    }
    if (mode == "md_fig3") {
        printf "| strategy | ranks | classic |"
        for (j = 1; j <= nb; j++) printf " %s |", B[j]
        printf "\n|---|---|---|"
        for (j = 1; j <= nb; j++) printf "---|"
        printf "\n"
        for (q = 1; q <= ns; q++) for (i = 1; i <= nr; i++) {
            printf "| %s | %s | %s |", S[q], ranks_label(R[i]),
                   pm(classic(S[q], R[i], "float", "t"), classic(S[q], R[i], "float", "sd"))
            for (j = 1; j <= nb; j++) {
                k = find(S[q], R[i], B[j], "layered", "float", "blocks")
                printf " %s |", (k == "" ? "-" : pm(T[k], SD[k]) (ER[k] > 0 ? " (err)" : ""))
            }
            printf "\n"
        }
    }
    if (mode == "md_ref") {
        print "| strategy | ranks | 1 layer / classic | 8 layers / 2 layers (time) | 8 layers / 2 layers (bytes) | 8 layers (ms) |"
        print "|---|---|---|---|---|---|"
        for (q = 1; q <= ns; q++) for (i = 1; i <= nr; i++) {
            k1 = find(S[q], R[i], 1, "layered", "float", "blocks")
            k2 = find(S[q], R[i], 2, "layered", "float", "blocks")
            k8 = find(S[q], R[i], 8, "layered", "float", "blocks")
            c = classic(S[q], R[i], "float", "t")
            printf "| %s | %s | %s | %s | %s | %s |\n", S[q], ranks_label(R[i]),
                (k1 == "" || c == "NaN" ? "-" : sprintf("%.2f", T[k1] / c)),
                (k2 == "" || k8 == "" ? "-" : sprintf("%.2f", T[k8] / T[k2])),
                (k2 == "" || k8 == "" || MB[k2] == 0 ? "-" : sprintf("%.2f", MB[k8] / MB[k2])),
                (k8 == "" ? "-" : pm(T[k8], SD[k8]))
        }
    }
    if (mode == "md_phases") {
        print "| ranks | blocks | method | total | compress | interlace | merge | blend | collect | MB sent (sum) |"
        print "|---|---|---|---|---|---|---|---|---|---|"
        for (i = 1; i <= nr; i++) for (j = 1; j <= nb; j++) {
            k = find(si, R[i], B[j], "layered", "float", "blocks")
            if (j == 1) {
                c = find(si, R[i], B[j], "classic", "float", "")
                if (c != "") printf "| %s | %s | classic | %s | %s | %.1f |\n", ranks_label(R[i]), B[j], pm(T[c], SD[c]), PH[c], MB[c]
            }
            if (k != "") printf "| %s | %s | layered | %s | %s | %.1f |\n", ranks_label(R[i]), B[j], pm(T[k], SD[k]), PH[k], MB[k]
        }
    }
    if (mode == "md_acc") {
        print "| ranks | blocks | classic float | classic ubyte | layered float | layered ubyte |"
        print "|---|---|---|---|---|---|"
        for (i = 1; i <= nr; i++) for (j = 1; j <= nb; j++) {
            printf "| %s | %s |", ranks_label(R[i]), B[j]
            for (mm = 1; mm <= 2; mm++) for (ff = 1; ff <= 2; ff++) {
                k = find(si, R[i], B[j], (mm == 1 ? "classic" : "layered"), (ff == 1 ? "float" : "ubyte"), "")
                if (k == "") printf " - |"
                else printf " %.1f ms, %.2g / %.2g |", T[k], RM[k], MX[k]
            }
            printf "\n"
        }
    }
    if (mode == "early_ratio") {
        print "# blocks bytes_early/late time_mean_early/late time_median_early/late last_frags_early/late frags_sent_early/late"
        for (j = 1; j <= nb; j++) {
            kl = find(si, ranks, B[j], "layered", "float", "blocks")
            ke = find(si, ranks, B[j], "early", "float", "blocks")
            if (kl == "" || ke == "") continue
            printf "%s %s %s %s %s %s\n", B[j], ratio(MB[ke], MB[kl]), ratio(T[ke], T[kl]),
                   ratio(MED[ke], MED[kl]), ratio(LF[ke], LF[kl]), ratio(FS_[ke], FS_[kl])
        }
    }
    if (mode == "md_early_fig3") {
        print "| strategy | ranks | blocks | classic | late | early | early / late (mean) | early / late (median) | early / late (min) |"
        print "|---|---|---|---|---|---|---|---|---|"
        for (q = 1; q <= ns; q++) for (i = 1; i <= nr; i++) for (j = 1; j <= nb; j++) {
            kl = find(S[q], R[i], B[j], "layered", "float", "blocks")
            ke = find(S[q], R[i], B[j], "early", "float", "blocks")
            kc = find(S[q], R[i], B[j], "classic", "float", "")
            if (kl == "" && ke == "") continue
            printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", S[q], ranks_label(R[i]), B[j],
                (kc == "" ? "-" : pm(T[kc], SD[kc])),
                (kl == "" ? "-" : pm(T[kl], SD[kl]) (ER[kl] > 0 ? " (err)" : "")),
                (ke == "" ? "-" : pm(T[ke], SD[ke]) (ER[ke] > 0 ? " (err)" : "")),
                fmt2(ratio(T[ke], T[kl])), fmt2(ratio(MED[ke], MED[kl])), fmt2(ratio(MIN[ke], MIN[kl]))
        }
    }
    if (mode == "md_early_bytes") {
        print "| strategy | ranks | blocks | late MB | early MB | early / late | late + 4 B a fragment sent (MB) | early / that | fragments sent, late → early | last stage, late → early | last stage early / late |"
        print "|---|---|---|---|---|---|---|---|---|---|---|"
        for (q = 1; q <= ns; q++) for (i = 1; i <= nr; i++) for (j = 1; j <= nb; j++) {
            kl = find(S[q], R[i], B[j], "layered", "float", "blocks")
            ke = find(S[q], R[i], B[j], "early", "float", "blocks")
            if (kl == "" || ke == "") continue
            cap = MB[kl] + 4 * FS_[kl] / 1e6
            printf "| %s | %s | %s | %.2f | %.2f | %s | %.2f | %s | %d → %d | %d → %d | %s |\n", S[q],
                ranks_label(R[i]), B[j], MB[kl], MB[ke], fmt2(ratio(MB[ke], MB[kl])), cap,
                fmt3(ratio(MB[ke], cap)), FS_[kl], FS_[ke], LF[kl], LF[ke], fmt2(ratio(LF[ke], LF[kl]))
        }
    }
    if (mode == "md_early_acc") {
        print "| ranks | blocks | classic float | late float | early float | classic ubyte | late ubyte | early ubyte |"
        print "|---|---|---|---|---|---|---|---|"
        for (i = 1; i <= nr; i++) for (j = 1; j <= nb; j++) {
            printf "| %s | %s |", ranks_label(R[i]), B[j]
            for (ff = 1; ff <= 2; ff++) for (mm = 1; mm <= 3; mm++) {
                k = find(si, R[i], B[j], (mm == 1 ? "classic" : mm == 2 ? "layered" : "early"), (ff == 1 ? "float" : "ubyte"), "")
                if (k == "") printf " - |"
                else printf " %.1f ms, %.2g / %.2g |", T[k], RM[k], MX[k]
            }
            printf "\n"
        }
    }
    if (mode == "md_early_bound") {
        print "| strategy | format | method | rows | largest error / bound | pixels over the bound | largest error vs. exact | largest error vs. ground truth |"
        print "|---|---|---|---|---|---|---|---|"
        for (q = 1; q <= ns; q++) for (ff = 1; ff <= 2; ff++) for (mm = 1; mm <= 2; mm++) {
            f = (ff == 1 ? "float" : "ubyte"); m = (mm == 1 ? "layered" : "early")
            n = 0; br = 0; ob = 0; xe = 0; mx = 0
            for (i = 1; i <= nrows; i++) {
                split(rows[i], p, SUBSEP)
                if (p[1] != S[q] || p[4] != m || p[5] != f || BR[rows[i]] == "" || BR[rows[i]] == "nan") continue
                n++
                if (BR[rows[i]] + 0 > br) br = BR[rows[i]] + 0
                ob += OB[rows[i]]
                if (XE[rows[i]] + 0 > xe) xe = XE[rows[i]] + 0
                if (MX[rows[i]] + 0 > mx) mx = MX[rows[i]] + 0
            }
            if (n > 0) printf "| %s | %s | %s | %d | %.3g | %d | %.3g | %.3g |\n", S[q], f, (m == "layered" ? "late" : m), n, br, ob, xe, mx
        }
    }
    if (mode == "md_early_rounds") {
        print "| strategy | ranks | blocks | messages (tag) | late MB | early MB | early / late | fragments late | fragments early | early / late |"
        print "|---|---|---|---|---|---|---|---|---|---|"
        for (q = 1; q <= ns; q++) {
            if (si != "" && S[q] != si) continue
            for (i = 1; i <= nr; i++) for (j = 1; j <= nb; j++) {
                if (blocks != "" && B[j] != blocks) continue
                for (t = 1; t <= nrr; t++) {
                    split(rrow[t], p, SUBSEP)
                    if (p[1] != S[q] || p[2] != R[i] || p[3] != B[j] || p[4] != "layered" || p[5] != "float") continue
                    if (p[6] == "collective" || RB[rrow[t]] < 64) continue
                    ke = S[q] SUBSEP R[i] SUBSEP B[j] SUBSEP "early" SUBSEP "float" SUBSEP p[6]
                    printf "| %s | %s | %s | %s | %.2f | %s | %s | %d | %s | %s |\n", S[q], ranks_label(R[i]), B[j], p[6],
                        RB[rrow[t]] / 1e6, ((ke in RB) ? sprintf("%.2f", RB[ke] / 1e6) : "-"),
                        ((ke in RB) ? fmt2(ratio(RB[ke], RB[rrow[t]])) : "-"), RF[rrow[t]],
                        ((ke in RB) ? RF[ke] : "-"), ((ke in RB) && RF[rrow[t]] > 0 ? fmt2(ratio(RF[ke], RF[rrow[t]])) : "-")
                }
            }
        }
    }
    if (mode == "md_work") {
        print "| zoom | band | covered pixels | fragments | classic (ms) | layered (ms) | layered / classic | compress classic / layered (ms) | layered µs per 1000 fragments |"
        print "|---|---|---|---|---|---|---|---|---|"
        for (i = 1; i <= nrows; i++) {
            split(rows[i], p, SUBSEP)
            if (p[4] != "layered") continue
            c = classic_row(rows[i], p[6])
            printf "| %s | %s | %d | %d | %s | %s | %.2f | %.1f / %.1f | %.1f |\n", p[7], p[8], CV[rows[i]], FR[rows[i]],
                pm(T[c], SD[c]), pm(T[rows[i]], SD[rows[i]]), RT[rows[i]], CP[c], CP[rows[i]],
                (FR[rows[i]] > 0 ? 1e6 * T[rows[i]] / FR[rows[i]] : 0)
        }
    }
    if (mode == "md_empty") {
        print "| layers passed | of which empty | time (ms) | / tight | compress | interlace | merge | blend | collect | MB sent (sum) |"
        print "|---|---|---|---|---|---|---|---|---|---|"
        tight = ""
        for (i = 1; i <= nrows; i++) { split(rows[i], p, SUBSEP); if (p[6] == "tight") tight = rows[i] }
        for (i = 1; i <= nrows; i++) {
            split(rows[i], p, SUBSEP)
            if (p[4] != "layered") continue
            printf "| %s | %s | %s | %s | %s | %.1f |\n", LP[rows[i]], (p[6] == "tight" ? "0" : p[6]),
                pm(T[rows[i]], SD[rows[i]]), (tight == "" ? "-" : sprintf("%.2f", T[rows[i]] / T[tight])),
                PH[rows[i]], MB[rows[i]]
        }
    }
}
