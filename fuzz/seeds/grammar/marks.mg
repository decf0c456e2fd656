grammar marks
start S T
terminals a b run walk
S -> a S† | run† b | ε
T -> walk@defense T | walk
rule run†, walk@defense: dir(opponent), dist(opponent, > 50 cm and < 2 m), pos(start, p0)
rule a: synch(receiver, {release, catch}, 3 frames), line(passer, rim)
events a: release
relations b: a->b
