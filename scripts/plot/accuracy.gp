# accuracy.gp - error against the single-rank ground truth versus
# compositing time, classic (ranks in centroid order) and layered, float
# and ubyte colour; one point per (ranks, blocks per rank), radix-k.
#
#   gnuplot -e "dir='OUT'" accuracy.gp
set terminal pngcairo size 1300,520 font ",10"
set output dir.'/accuracy.png'
set multiplot layout 1,2 title 'Accuracy against time (radix-k; every point one ranks x blocks-per-rank configuration)'
set logscale xy
set format y '%.0e'
set xlabel 'compositing time (ms)'
set key right center font ",9"
set yrange [1e-9:3]
set grid
do for [e = 2:3] {
    set ylabel (e == 2 ? 'RMSE vs. ground truth' : 'largest error vs. ground truth')
    set title (e == 2 ? 'RMSE (RGBA, premultiplied)' : 'max |difference|')
    plot dir.'/acc_classic_float.dat' using 1:e with points pt 7 ps 1.2 title 'classic float', \
         dir.'/acc_classic_ubyte.dat' using 1:e with points pt 5 ps 1.2 title 'classic ubyte', \
         dir.'/acc_layered_float.dat' using 1:e with points pt 9 ps 1.4 title 'layered float', \
         dir.'/acc_layered_ubyte.dat' using 1:e with points pt 11 ps 1.4 title 'layered ubyte'
}
unset multiplot
