# Figure 2 of the paper: walk to an object, carry it, put it down, walk on.
# As printed, B -> carry B has no terminating alternative, so B (and with it P) would derive no
# terminal string; the evidently intended "| ε" is added.
grammar carry
start S

S -> walk† W P W walk‡
W -> walk W | ε
P -> pickup B putdown | ε
B -> carry B | ε

rule walk†  : pos(start, p0)
rule walk‡  : pos(end, p1)
rule pickup : dir(object) and dist(object, 50 cm)
