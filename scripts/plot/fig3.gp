# fig3.gp - compositing time against ranks, one line per blocks (= layers)
# per rank, the classic baseline in black, one panel per single-image
# strategy, the last panel the bytes sent with radix-k; the layout of the
# seed paper's Figure 3.  With early=1, early blending beside late: late
# solid, early dashed in the same colour, classic dotted.  Data from
# scripts/plot/bench-layered.awk (columns: ranks, classic, classic sd,
# late time and sd per block count, early time and sd per block count).
#
#   gnuplot -e "dir='OUT'; strategies='radixk bswap'; blocks='1 2 4'; cores=2; \
#              size='1920x1080'; maxranks=8; early=1" fig3.gp
if (!exists("early")) early = 0
nb = words(blocks)
set terminal pngcairo size 1500,950 font ",10"
set output dir.'/fig3.png'
set multiplot layout 2,3 title sprintf("%s compositing, %s, mean ± sd over frames; ranks > %d oversubscribed on %d cores", \
    (early ? "Layered late (solid) and early (dashed) blending, one layer per block, vs classic (dotted)" : "Layered (one layer per block) vs classic"), size, cores, cores)
set logscale x 2
set xrange [0.8:maxranks*1.25]
set xtics (1, 2, 4, 8, 16, 32)
set logscale y
set xlabel 'ranks'
set ylabel 'compositing time (ms)'
set key top left font ",8"
set grid ytics
do for [i = 1:words(strategies)] {
    s = word(strategies, i)
    f = dir.'/fig3_'.s.'.dat'
    set title s
    if (early) {
        plot for [k = 1:nb] f using 1:(column(2 + 2*k)):(column(3 + 2*k)) \
                 with yerrorlines lw 1.5 lc k title 'late: '.word(blocks, k), \
             for [k = 1:nb] f using 1:(column(2 + 2*nb + 2*k)):(column(3 + 2*nb + 2*k)) \
                 with yerrorlines lw 1.5 dt 2 lc k title 'early: '.word(blocks, k), \
             f using 1:2:3 with yerrorlines dt 3 lw 2 lc rgb 'black' title 'classic'
    } else {
        plot for [k = 1:nb] f using 1:(column(2 + 2*k)):(column(3 + 2*k)) \
                 with yerrorlines lw 1.5 title 'Layered: '.word(blocks, k), \
             f using 1:2:3 with yerrorlines dt 2 lw 2 lc rgb 'black' title 'classic'
    }
}
if (words(strategies) < 6) {
    f = dir.'/bytes_radixk.dat'
    set title 'radixk: bytes sent, summed over ranks'
    set ylabel 'MB per frame'
    unset logscale y
    set yrange [0:*]
    if (early) {
        plot for [k = 1:nb] f using 1:(column(2 + k)) with linespoints lw 1.5 lc k \
                 title 'late: '.word(blocks, k), \
             for [k = 1:nb] f using 1:(column(2 + nb + k)) with linespoints lw 1.5 dt 2 lc k \
                 title 'early: '.word(blocks, k), \
             f using 1:2 with linespoints dt 3 lw 2 lc rgb 'black' title 'classic'
    } else {
        plot for [k = 1:nb] f using 1:(column(2 + k)) with linespoints lw 1.5 \
                 title 'Layered: '.word(blocks, k), \
             f using 1:2 with linespoints dt 2 lw 2 lc rgb 'black' title 'classic'
    }
}
unset multiplot
