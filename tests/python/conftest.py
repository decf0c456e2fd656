"""Fixtures of the Python module's tests: the `mogra` CLI beside the module, the shared corpus,
and the curated basketball library built once per session by scripts/build-library.sh (the
same database `make demo` synthesises from)."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _mogra_bin():
    if os.environ.get("MOGRA_BIN"):
        return pathlib.Path(os.environ["MOGRA_BIN"])
    return ROOT / "build" / "release" / "bin" / "mogra"


@pytest.fixture(scope="session")
def mogra_bin():
    path = _mogra_bin()
    if not path.exists():
        pytest.fail(f"no mogra binary at {path} (set MOGRA_BIN)")
    return path


@pytest.fixture(scope="session")
def samples():
    path = pathlib.Path(os.environ.get("MOGRA_SAMPLES", ROOT.parent / "shared" / "mocap"))
    if not (path / "cmu").is_dir():
        pytest.fail(f"no sample corpus at {path} (set MOGRA_SAMPLES)")
    return path


@pytest.fixture(scope="session")
def cli(mogra_bin):
    """cli(db, *args) -> stdout of `mogra --db DB ARGS`; cli.json(...) parses it."""

    class Cli:
        def __call__(self, db, *args, check=True):
            run = subprocess.run([str(mogra_bin), "--db", str(db), *map(str, args)],
                                 capture_output=True, text=True,
                                 env={**os.environ, "MOGRA_USER": "pytest"})
            if check and run.returncode != 0:
                raise AssertionError(f"mogra {' '.join(map(str, args))}: {run.stderr}{run.stdout}")
            return run

        def json(self, db, *args):
            return json.loads(self(db, *args).stdout)

    return Cli()


@pytest.fixture(scope="session")
def library(tmp_path_factory, mogra_bin, samples):
    """The curated basketball library: the whole corpus, its label track applied and confirmed
    (ctest's python_library_setup builds it once: MOGRA_TEST_LIBRARY). The tests do not edit
    its clips; synthesis may refresh its transition index, as `mogra synth` does."""
    if os.environ.get("MOGRA_TEST_LIBRARY"):
        return pathlib.Path(os.environ["MOGRA_TEST_LIBRARY"])
    db = tmp_path_factory.mktemp("library") / "basketball.mogra"
    run = subprocess.run([str(ROOT / "scripts" / "build-library.sh"), str(db)],
                         capture_output=True, text=True,
                         env={**os.environ, "MOGRA": str(mogra_bin), "MOGRA_SAMPLES": str(samples)})
    assert run.returncode == 0, run.stderr + run.stdout
    return db
