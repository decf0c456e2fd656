start S
S -> walk P
P -> pickup B putdown
B -> carry B
