# The basketball grammar of Hyun, Lee & Lee, "Motion Grammars for Character Animation"
# (Eurographics 2016), Appendix: 19 nonterminals, 17 terminals. SA derives an attacker's action
# string, SD a defender's. Format: docs/grammar-format.md.
grammar basketball
start SA SD

terminals run walk idle screen pass hold catch feint pivot_left pivot_right fake_shot dribble
terminals layup shoot guard block push

# --- offence
SA       -> Moves Attacks | Attacks
Moves    -> Move | Move Moves
Move     -> run | walk | idle | screen
Attacks  -> Ball pass Moves Attacks | Ball Shoot | ε
Ball     -> Catch Pivot Dribble
Catch    -> hold | catch | Feint catch
Feint    -> feint Runs
Runs     -> ε | run Runs
Pivot    -> ε | PivotL Fake | PivotR Fake
PivotL   -> pivot_left | pivot_left PivotL
PivotR   -> pivot_right | pivot_right PivotR
Fake     -> ε | Fakes
Fakes    -> fake_shot | fake_shot Fakes
Dribble  -> ε | Dribbles Pivot
Dribbles -> dribble | dribble Dribbles
Shoot    -> layup | shoot

# --- defence. The † marks the occurrences of run and walk whose rules apply only in Defense.
SD       -> Defenses
Defenses -> Defense | Defense Defenses
Defense  -> run† | walk† | guard | block | push

# --- semantic rules (paper §3). Δt is the ball's flight time, computed by the scene.
rule pass        : dir(receiver), synch(receiver, catch, Δt)
rule layup       : dir(rim) and dist(rim, 2.5 m)
rule shoot       : dir(rim) and dist(rim, > 1.5 m)
rule feint       : dist(opponent, < 1 m)
rule fake_shot   : dist(opponent, < 1 m)
rule screen      : dir(receiver), synch(opponent, push, 0)
rule run†, walk† : dir(opponent), line(opponent, rim)
rule guard       : dist(opponent, > 50 cm and < 2 m)
rule block       : dir(opponent), line(opponent, rim), synch(opponent, {shoot, fake_shot}, 0)

# --- what the curated clips of a terminal must carry (checked by `mogra validate --db`)
events pass      : release
events shoot     : release
events layup     : release
events catch     : catch
relations pass   : pass->catch
relations screen : screen->push
