"""mogra from Python: the database, the grammar and synthesis, as numpy arrays.

A thin binding over mogra's C++ library (the one the `mogra` CLI calls); see docs/python.md.

    import mogra
    db = mogra.Database("motion.mogra")
    walks = [clip.positions() for clip in db.clips(symbol="walk", status="confirmed")]
"""
import os
import sys

from ._mogra import (  # noqa: F401  (the public API)
    AlreadyExistsError,
    Clip,
    ConflictError,
    CorruptError,
    Database,
    DatabaseError,
    Error,
    Grammar,
    InternalError,
    InvalidInputError,
    IoError,
    NotFoundError,
    Scene,
    Skeleton,
    Suggestion,
    Take,
    UnsupportedError,
    Validation,
    init,
)

__all__ = [
    "AlreadyExistsError", "Clip", "ConflictError", "CorruptError", "Database", "DatabaseError",
    "Error", "Grammar", "InternalError", "InvalidInputError", "IoError", "NotFoundError", "Scene",
    "Skeleton", "Suggestion", "Take", "UnsupportedError", "Validation", "init",
]

_import_files = Database.import_files


def _tqdm_progress():
    """A progress callback drawing a tqdm bar (bytes), or None without tqdm or a terminal."""
    if not sys.stderr.isatty():
        return None, None
    try:
        from tqdm import tqdm
    except ImportError:
        return None, None
    bar = tqdm(total=0, unit="B", unit_scale=True, desc="import")

    def progress(state):
        bar.total = state["bytes_total"]
        bar.n = state["bytes_done"]
        bar.set_postfix_str(f"{state['files_done']}/{state['files_total']} files")
        bar.refresh()

    return progress, bar


def import_files(self, inputs, *, session=None, performer=None, scale=None, jobs=0,
                 lenient=False, all_or_nothing=False, progress="auto"):
    """Imports BVH files and folders (searched for *.bvh), as `mogra import`.

    inputs: a path or a list of paths (str or os.PathLike).
    progress: a callable taking a dict (files_done, files_total, bytes_done, bytes_total);
        "auto" (default) draws a tqdm bar when tqdm is installed and stderr is a terminal;
        None for no progress.
    Returns the report: counts and one entry per file (outcome imported / unchanged / failed /
    skipped, its takes, the error). Per-file failures are in the report, not raised. The GIL is
    released while the import runs; Ctrl-C stops it at the next batch, keeping what committed.
    """
    if isinstance(inputs, (str, os.PathLike)):
        inputs = [inputs]
    inputs = [os.fspath(p) for p in inputs]
    bar = None
    if isinstance(progress, str) and progress == "auto":
        progress, bar = _tqdm_progress()
    try:
        return _import_files(self, inputs, session=session, performer=performer, scale=scale,
                             jobs=jobs, lenient=lenient, all_or_nothing=all_or_nothing,
                             progress=progress)
    finally:
        if bar is not None:
            bar.close()


import_files.__wrapped__ = _import_files
Database.import_files = import_files
