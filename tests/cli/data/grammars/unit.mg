start S
S -> layup
rule layup: dist(rim, 2.5 s)
