"""A training set of every confirmed walk clip: global joint positions resampled to 30 fps and
zero-padded to the longest clip, with a mask, as one numpy array.

    python3 examples/python/training_set.py DB [OUTDIR]     (writes OUTDIR/walks.npz)
"""
import pathlib
import sys

import numpy as np

import mogra


def resample(positions, frame_time, fps=30.0):
    """Frames x joints x 3 at 1/frame_time Hz -> the same motion at `fps` (linear in time)."""
    t = np.arange(len(positions)) * frame_time
    t_new = np.arange(0.0, t[-1] + 1e-9, 1.0 / fps)
    flat = positions.reshape(len(positions), -1)
    return np.stack([np.interp(t_new, t, flat[:, k]) for k in range(flat.shape[1])],
                    axis=1).reshape(len(t_new), *positions.shape[1:]).astype(np.float32)


db = mogra.Database(sys.argv[1])
clips = db.clips(symbol="walk", status="confirmed")
walks = [resample(c.positions(), c.take().frame_time) for c in clips]

# Clips come from takes with different skeletons: keep the joint count most of them have.
joints = max({w.shape[1] for w in walks}, key=[w.shape[1] for w in walks].count)
walks = [w for w in walks if w.shape[1] == joints]
longest = max(len(w) for w in walks)
data = np.zeros((len(walks), longest, joints, 3), np.float32)
mask = np.zeros((len(walks), longest), bool)
for i, w in enumerate(walks):
    data[i, :len(w)] = w
    mask[i, :len(w)] = True

print(f"{len(clips)} confirmed walk clip(s); {len(walks)} with {joints} joints -> "
      f"array {data.shape} at 30 fps, {mask.sum()} real frames")
assert data.shape[0] > 0 and mask.any()
if len(sys.argv) > 2:
    out = pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(out / "walks.npz", positions=data, mask=mask)
