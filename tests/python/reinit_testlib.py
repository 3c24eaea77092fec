"""What the Python tests of tests/python share: where the repository and the reinit binary are,
and a class-wide scratch directory with the binary found (a mixin for unittest.TestCase)."""

import json
import os
import shutil
import tempfile

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def find_binary():
    """$REINIT_BINARY, else a build of this checkout (build/release, build/plots), else None."""
    b = os.environ.get("REINIT_BINARY")
    if b:
        return b
    for cand in ("build/release/reinit", "build/plots/reinit"):
        p = os.path.join(SOURCE_DIR, cand)
        if os.path.exists(p):
            return p
    return None


class ScratchCase:
    """cls.binary (the reinit executable, or AssertionError naming REINIT_BINARY) and cls.tmp, a
    directory made for the class (prefix tmp_prefix) and removed after it unless
    REINIT_KEEP_TEST_OUTPUT is set. Name it before unittest.TestCase among the bases."""
    tmp = None
    tmp_prefix = "reinit_test_"

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.binary = find_binary()
        if not cls.binary or not os.path.exists(cls.binary):
            raise AssertionError("set REINIT_BINARY to the reinit executable (got %r)" % cls.binary)
        cls.tmp = tempfile.mkdtemp(prefix=cls.tmp_prefix)

    @classmethod
    def tearDownClass(cls):
        if cls.tmp and not os.environ.get("REINIT_KEEP_TEST_OUTPUT"):
            shutil.rmtree(cls.tmp, ignore_errors=True)
        super().tearDownClass()

    @classmethod
    def path(cls, name):
        return os.path.join(cls.tmp, name)

    @classmethod
    def write_json(cls, name, doc):
        """doc written as JSON to the file `name` in the class's directory; its path."""
        p = cls.path(name)
        with open(p, "w") as f:
            json.dump(doc, f)
        return p
