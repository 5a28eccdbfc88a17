# work.gp - compositing time against active fragments (zoom and transfer
# function varied) and against layers passed (the extra ones empty).
#
#   gnuplot -e "dir='OUT'; ranks=4" work.gp
set terminal pngcairo size 1300,520 font ",10"
set output dir.'/work.png'
set multiplot layout 1,2 title sprintf('Scaling with work (%d ranks, radix-k, float)', ranks)
set grid
set key top left
set title 'time against active fragments (all ranks)'
set xlabel 'active fragments (millions)'
set ylabel 'compositing time (ms)'
plot dir.'/work.dat' using 1:4:6 with yerrorbars pt 7 title 'layered', \
     dir.'/work.dat' using 1:3:5 with yerrorbars pt 6 title 'classic'
set title 'time against layers passed (beyond the tight count: empty)'
set xlabel 'layers passed per rank (largest)'
set yrange [0:*]
plot dir.'/empty.dat' using 1:2:3 with yerrorlines pt 7 title 'layered'
unset multiplot
