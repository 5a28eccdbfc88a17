# accuracy.gp - error against the single-rank ground truth versus
# compositing time: classic (ranks in centroid order), layered late and,
# when there are rows, early blending, float and ubyte colour; one point
# per (ranks, blocks per rank), radix-k.  `series` names the data files
# acc_<method>_<format>.dat that have rows (default the four of classic
# and late).
#
#   gnuplot -e "dir='OUT'; series='classic_float layered_float early_float'" accuracy.gp
if (!exists("series")) series = 'classic_float classic_ubyte layered_float layered_ubyte'
label(s) = (strstrt(s, 'layered') ? 'late' : strstrt(s, 'early') ? 'early' : 'classic') \
           .(strstrt(s, 'ubyte') ? ' ubyte' : ' float')
ptype(s) = (strstrt(s, 'classic') ? 7 : strstrt(s, 'layered') ? 9 : 13) - (strstrt(s, 'ubyte') ? 2 : 0)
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
    plot for [i = 1:words(series)] dir.'/acc_'.word(series, i).'.dat' using 1:e \
         with points pt ptype(word(series, i)) ps 1.3 title label(word(series, i))
}
unset multiplot
