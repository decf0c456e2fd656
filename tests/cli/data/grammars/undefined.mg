start S
S -> a Missing
