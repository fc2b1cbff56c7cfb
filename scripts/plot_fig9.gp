# gnuplot -e "csv='fig9.csv'; out='docs/images/fig9_cost_bias.png'" scripts/plot_fig9.gp
# The Fig. 9 analogue from examples/grip_cost_bias --csv: the true rating over the action from a
# pose of 38 degrees, the rating minus the movement cost, and the learned Q^ both ways.
set terminal pngcairo size 800,560 font ",11"
set output out
set datafile separator ","
set key below
set xlabel "action: move on the circle (degrees)"
set ylabel "rating / value (0..10)"
set xrange [0:359]
set grid
set title "From a pose of 38 deg: ideal grips at actions 52 and 232 deg"
plot csv using 1:2 with lines lw 2 title "true rating", \
     csv using 1:3 with lines lw 2 dt 2 title "rating - cost (m = 0.5)", \
     csv using 1:4 with lines lw 2 title "Q^, cost in returns (paper)", \
     csv using 1:5 with lines lw 2 title "Q^, decoupled cost"
