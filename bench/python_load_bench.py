"""Python: every clip of one symbol into numpy, from the database (mogra) and from the BVH text.

    PYTHONPATH=build/release/python python3 bench/python_load_bench.py DB [--symbol S]
        [--repeat N] [--json FILE]

mogra: `db.clips(symbol=S)`, then each clip's `channels()` (and, timed apart, `positions()`).
BVH text: for each clip, read its take's source BVH file and parse the MOTION section with
numpy's own text parser (np.fromstring), then slice the clip's frames. That is the least any
Python BVH loader does: fairmotion's `bvh.load` (not in Debian, so not measured here) parses
the same text and also builds a rotation matrix per joint and frame. The figure is the best of
--repeat runs, files warm in the page cache for both. Each run is a new process (--cold), so that
mogra's per-thread cache of decoded chunks (db/take_store.h) starts empty, as it does for a
script that loads a training set once; the loads repeated in one process, with that cache warm,
are printed beside them.
"""
import argparse
import subprocess
import json
import os
import sys
import time

import numpy as np

import mogra


def load_bvh_channels(path):
    """Frames x channels of a BVH file's MOTION section (numpy's text parser)."""
    with open(path, "rb") as f:
        text = f.read()
    motion = text.index(b"MOTION")
    frame_time_at = text.index(b"Frame Time:", motion)
    data_at = text.index(b"\n", frame_time_at) + 1
    first_line_end = text.index(b"\n", data_at)
    channels = len(text[data_at:first_line_end].split())
    values = np.fromstring(text[data_at:].decode(), dtype=np.float32, sep=" ")
    return values.reshape(-1, channels)


def best(fn, repeat):
    """Best wall time and best CPU time (process_time) of `repeat` runs, and the last output.
    Both sides are single-threaded, so on an idle machine the two agree; on a loaded one the
    CPU time is the figure that does not measure the scheduler."""
    times, cpu_times = [], []
    for _ in range(repeat):
        start, cpu_start = time.perf_counter(), time.process_time()
        out = fn()
        times.append(time.perf_counter() - start)
        cpu_times.append(time.process_time() - cpu_start)
    return min(times), min(cpu_times), out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db")
    parser.add_argument("--symbol", default="walk")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", help="also write the figures to this file")
    parser.add_argument("--cold", choices=["channels", "positions", "text"],
                        help=argparse.SUPPRESS)  # one load in this process, for the parent
    args = parser.parse_args()
    db = mogra.Database(args.db)
    clips = db.clips(symbol=args.symbol)
    if not clips:
        print(f"python_load_bench: no clip of '{args.symbol}' in {args.db}", file=sys.stderr)
        return 2
    takes = {t.id: t for t in db.takes()}
    sources = {c.id: takes[c.take_id].source_path for c in clips}
    missing = [p for p in set(sources.values()) if not os.path.exists(p)]
    if missing:
        print(f"python_load_bench: source files moved: {missing[:3]}", file=sys.stderr)
        return 2

    if args.cold:
        fn = {"channels": lambda: [c.channels() for c in db.clips(symbol=args.symbol)],
              "positions": lambda: [c.positions() for c in db.clips(symbol=args.symbol)],
              "text": lambda: [load_bvh_channels(sources[c.id])[c.first:c.end] for c in clips]}
        wall, cpu, _ = best(fn[args.cold], 1)
        print(json.dumps({"wall": wall, "cpu": cpu}))
        return 0

    def cold(what):
        """Best wall and CPU time of --repeat new processes that each load once."""
        runs = [json.loads(subprocess.run(
            [sys.executable, __file__, args.db, "--symbol", args.symbol, "--cold", what],
            check=True, capture_output=True, text=True).stdout) for _ in range(args.repeat)]
        return min(r["wall"] for r in runs), min(r["cpu"] for r in runs)

    def with_mogra():
        return [c.channels() for c in db.clips(symbol=args.symbol)]

    def positions_with_mogra():
        return [c.positions() for c in db.clips(symbol=args.symbol)]

    def from_text():
        return [load_bvh_channels(sources[c.id])[c.first:c.end] for c in clips]

    t_mogra, cpu_mogra = cold("channels")
    t_positions, cpu_positions = cold("positions")
    t_text, cpu_text = cold("text")
    warm_mogra, _, ours = best(with_mogra, args.repeat)
    warm_positions, _, _ = best(positions_with_mogra, args.repeat)
    _, _, theirs = best(from_text, 1)
    frames = sum(len(a) for a in ours)
    # Both must be the same frames: the database keeps the file's values (positions in metres).
    same_shape = all(a.shape == b.shape for a, b in zip(ours, theirs))
    figures = {
        "symbol": args.symbol, "clips": len(clips), "frames": frames,
        "mogra_channels_s": t_mogra, "mogra_positions_s": t_positions, "bvh_text_s": t_text,
        "speedup": t_text / t_mogra, "mogra_channels_cpu_s": cpu_mogra,
        "mogra_positions_cpu_s": cpu_positions, "bvh_text_cpu_s": cpu_text,
        "cpu_speedup": cpu_text / cpu_mogra, "warm_mogra_channels_s": warm_mogra,
        "warm_mogra_positions_s": warm_positions, "same_shapes": same_shape,
        "load": os.getloadavg(),
    }
    print(f"{len(clips)} '{args.symbol}' clip(s), {frames} frames; best of {args.repeat} new "
          f"processes, "
          f"load {os.getloadavg()[0]:.2f}")
    print("                          wall       CPU")
    print(f"  mogra channels()      {t_mogra * 1e3:7.2f} ms {cpu_mogra * 1e3:7.2f} ms")
    print(f"  mogra positions()     {t_positions * 1e3:7.2f} ms {cpu_positions * 1e3:7.2f} ms"
          "  (forward kinematics included)")
    print(f"  BVH text with numpy   {t_text * 1e3:7.2f} ms {cpu_text * 1e3:7.2f} ms")
    print(f"  ratio to channels()   {t_text / t_mogra:7.1f}x   {cpu_text / cpu_mogra:7.1f}x"
          f"  (shapes {'agree' if same_shape else 'DIFFER'})")
    print(f"  again in one process: channels() {warm_mogra * 1e3:.2f} ms, positions() "
          f"{warm_positions * 1e3:.2f} ms (decoded chunks cached)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
    return 0 if same_shape else 1


if __name__ == "__main__":
    sys.exit(main())
