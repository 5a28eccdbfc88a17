# scale.gp - doc/scale.md's plot from scale-sim.sh's CSV files; run in the
# output folder (scale-sim.sh does): gnuplot scripts/smpi/scale.gp.  Reads
# sim.csv and rounds.csv, and model.csv, which scripts/smpi/scale-model.py
# writes beside them.
set datafile separator ","
set terminal pngcairo size 1500,460 font ",10"
set output "scale.png"
set multiplot layout 1,3
set logscale x 2
set grid
set key top right font ",8"
set xlabel "ranks P"
strategies = "radixk bswap tree"
col(m, s) = sprintf("< awk -F, '$1==\"cluster\" && $4==\"%s\" && $5==\"%s\"' sim.csv", m, s)
ccol(m, s) = sprintf("< awk -F, '$1==\"cluster-comm\" && $4==\"%s\" && $5==\"%s\"' sim.csv", m, s)
mcol(m, s) = sprintf("< awk -F, '$1==\"%s\" && $2==\"%s\"' model.csv", m, s)
set title "time per frame: simulated (points), model (lines)"
set ylabel "ms (fastest frame)"
set logscale y 10
set xrange [8:131072]
plot for [i=1:3] col("classic", word(strategies, i)) using 2:18 with points pt 4 ps 1.5 lc i title "classic ".word(strategies, i), \
     for [i=1:3] col("layered", word(strategies, i)) using 2:18 with points pt 7 ps 1.5 lc i title "layered ".word(strategies, i), \
     for [i=1:3] col("early", word(strategies, i)) using 2:18 with points pt 9 ps 1.5 lc i title "early ".word(strategies, i), \
     for [i=1:3] ccol("layered", word(strategies, i)) using 2:17 with points pt 6 ps 1 lc i title (i == 1 ? "layered, network only" : ""), \
     for [i=1:3] mcol("classic", word(strategies, i)) using 3:4 with lines dt 2 lc i notitle, \
     for [i=1:3] mcol("layered", word(strategies, i)) using 3:4 with lines dt 1 lc i notitle, \
     for [i=1:3] mcol("early", word(strategies, i)) using 3:4 with lines dt 3 lc i notitle
set title "bytes sent by the busiest rank (ICET\\_BYTES\\_SENT)"
set ylabel "MB"
set xrange [8:512]
plot for [i=1:3] col("classic", word(strategies, i)) using 2:($26/1e6) with linespoints dt 2 pt 4 lc i title "classic ".word(strategies, i), \
     for [i=1:3] col("layered", word(strategies, i)) using 2:($26/1e6) with linespoints dt 1 pt 7 lc i title "layered ".word(strategies, i), \
     for [i=1:3] col("early", word(strategies, i)) using 2:($26/1e6) with linespoints dt 3 pt 9 lc i title "early ".word(strategies, i)
set title "radix-k: bytes per round, all ranks together"
set ylabel "MB"
set xlabel "round"
unset logscale x
set xrange [-0.5:*]
set xtics 1
rk(m, p) = sprintf("< awk -F, '$1==\"cluster\" && $3==\"%s\" && $4==\"radixk\" && $6>=0 && $2==%s' rounds.csv", m, p)
plist = system("awk -F, '$1==\"cluster\" {print $2}' rounds.csv | sort -n | uniq | tr '\\n' ' '")
plot for [i=1:words(plist)] rk("classic", word(plist, i)) using 6:($8/1e6) with linespoints dt 2 pt 4 lc i title "classic P=".word(plist, i), \
     for [i=1:words(plist)] rk("layered", word(plist, i)) using 6:($8/1e6) with linespoints dt 1 pt 7 lc i title "layered P=".word(plist, i), \
     for [i=1:words(plist)] rk("early", word(plist, i)) using 6:($8/1e6) with linespoints dt 3 pt 9 lc i title "early P=".word(plist, i)
unset multiplot
