# bench-layered.awk - turns layered_timing CSV files into gnuplot data and
# markdown tables (scripts/bench-layered.sh calls it).
#
#   awk -v mode=MODE [-v si=radixk] [-v method=..] [-v format=..] -f bench-layered.awk FILE.csv
#
# Modes: blocks, strategies (lists found in the file); fig3, bytes (gnuplot
# rows per rank count, one column pair per blocks-per-rank count); acc
# (one series of the accuracy scatter); work, empty (gnuplot rows);
# md_fig3, md_ref, md_phases, md_acc, md_work, md_empty (markdown).
# Rows with IceT errors are kept but flagged in the markdown tables.
BEGIN { FS = "," }
NR == 1 || $1 == "ranks" {
    for (i = 1; i <= NF; i++) col[$i] = i
    next
}
function v(name) { return $(col[name]) }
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
    if (mode == "blocks") { for (j = 1; j <= nb; j++) printf "%s%s", B[j], (j < nb ? " " : "\n") }
    if (mode == "strategies") { for (j = 1; j <= ns; j++) printf "%s%s", S[j], (j < ns ? " " : "\n") }
    if (mode == "fig3" || mode == "bytes") {
        printf "# ranks classic"
        for (j = 1; j <= nb; j++) printf " blocks_%s", B[j]
        printf "\n"
        for (i = 1; i <= nr; i++) {
            if (mode == "fig3") printf "%s %s %s", R[i], classic(si, R[i], "float", "t"), classic(si, R[i], "float", "sd")
            else printf "%s %s", R[i], classic(si, R[i], "float", "mb")
            for (j = 1; j <= nb; j++) {
                k = find(si, R[i], B[j], "layered", "float", "blocks")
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
