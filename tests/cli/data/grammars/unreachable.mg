start S
S -> a
T -> b
