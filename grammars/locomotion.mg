# Locomotion: the labels `mogra segment` proposes (annotate/rules.h: idle, walk, walk-back,
# walk-left, walk-right, run, dash) and the two a person adds by hand on such takes (turn on the
# spot, jump or hop). A take is any sequence of moves: the captures of the sample corpus (Bandai
# Namco dataset 1, CMU subject 131) are single-style takes that start, stop, turn and change gait
# freely, so the grammar checks the vocabulary (a typo or a basketball label is a violation) and
# names the gait families, not an order. Used by `make annotate` on the demo database.
# Format: docs/grammar-format.md.
grammar locomotion
start Take

terminals idle walk walk-back walk-left walk-right run dash turn jump

Take -> Move | Move Take
Move -> idle | turn | jump | Walk | Run
# A walk, by the travel direction relative to the body's facing.
Walk -> walk | walk-back | walk-left | walk-right
# Gaits with a flight phase; a dash is a run above annotate's dash_speed (2.4 m/s).
Run  -> run | dash
