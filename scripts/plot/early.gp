# early.gp - early blending against late, the same frames: bytes sent,
# compositing time (mean and median over frames) and fragments at the last
# stage, each early / late, against blocks per rank; one line per
# (strategy, ranks), float, one layer per block.  The issue's targets are
# the grey lines (bytes 0.6, time 1 and 0.7).  Data files early_<si>_<ranks>.dat
# from bench-layered.awk (mode early_ratio).
#
#   gnuplot -e "dir='OUT'; strategies='radixk bswap tree'; ranks='2 4 8'; cores=2; size='1920x1080'" early.gp
set terminal pngcairo size 1500,500 font ",10"
set output dir.'/early.png'
set multiplot layout 1,3 title sprintf("Early / late blending, %s float, one layer per block (ranks > %d oversubscribed on %d cores)", size, cores, cores)
set logscale x 2
set xtics (1, 2, 4, 8, 16)
set xrange [0.8:20]
set xlabel 'blocks per rank'
set grid
set key bottom left font ",8"
ns = words(strategies)
nr = words(ranks)
f(s, r) = dir.'/early_'.s.'_'.r.'.dat'
set title 'bytes sent (sum over ranks)'
set ylabel 'early / late'
set yrange [0.4:1.4]
plot for [i = 1:ns] for [j = 1:nr] f(word(strategies, i), word(ranks, j)) using 1:2 \
         with linespoints lw 1.5 lc i dt j pt 6 + j title word(strategies, i).' P='.word(ranks, j), \
     0.6 with lines lw 1 lc rgb 'gray' notitle, 1 with lines lw 1 lc rgb 'black' notitle
set title 'compositing time (median over frames)'
set yrange [0:2.5]
plot for [i = 1:ns] for [j = 1:nr] f(word(strategies, i), word(ranks, j)) using 1:4 \
         with linespoints lw 1.5 lc i dt j pt 6 + j title word(strategies, i).' P='.word(ranks, j), \
     0.7 with lines lw 1 lc rgb 'gray' notitle, 1 with lines lw 1 lc rgb 'black' notitle
set title 'fragments at the last stage (sum over ranks)'
set yrange [0:1.1]
plot for [i = 1:ns] for [j = 1:nr] f(word(strategies, i), word(ranks, j)) using 1:5 \
         with linespoints lw 1.5 lc i dt j pt 6 + j title word(strategies, i).' P='.word(ranks, j), \
     1 with lines lw 1 lc rgb 'black' notitle
unset multiplot
