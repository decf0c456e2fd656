start S
S -> pass
rule pass: synch(receiver, catch)
