"""Synthesise the Pass and Shoot play and plot every player's root path and the ball on the
court (matplotlib when installed; else the paths are printed).

    python3 examples/python/synthesize_play.py DB [OUTDIR]     (writes OUTDIR/root_paths.png)
"""
import pathlib
import sys

import numpy as np

import mogra

root = pathlib.Path(__file__).resolve().parents[2]
db = mogra.Database(sys.argv[1])
scene = db.synthesize(root / "examples" / "diagrams" / "pass_and_shoot.json", seed=1,
                      until_plausible=True, time_limit=10)
print(scene, "plausible" if scene.plausible else "not plausible within the time limit")
for player in scene.players:
    path = player["positions"][:, 0, [0, 2]]  # the root joint on the floor (x, z)
    travelled = np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
    print(f"  {player['id']:3} {' '.join(player['actions'])}: {travelled:.1f} m")

out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else None
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if out and plt:
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 5))
    for player in scene.players:
        path = player["positions"][:, 0]
        ax.plot(path[:, 0], path[:, 2], label=player["id"])
        ax.plot(path[0, 0], path[0, 2], "o", color=ax.lines[-1].get_color())
    ball = scene.ball["positions"]
    ax.plot(ball[:, 0], ball[:, 2], "k:", label="ball")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.legend()
    ax.set_title(scene.report["diagram"] if isinstance(scene.report.get("diagram"), str)
                 else "Pass and Shoot")
    fig.savefig(out / "root_paths.png", dpi=100)
    print("wrote", out / "root_paths.png")
