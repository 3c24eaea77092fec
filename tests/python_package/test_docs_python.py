"""docs/python.md cannot rot: every ```python block in it runs, in order, in one namespace, from
a scratch directory that holds the repository's configs/ (as a user's checkout does)."""

import contextlib
import io
import os
import re
import tempfile
import unittest

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DOC = os.path.join(SOURCE_DIR, "docs", "python.md")


def python_blocks(text):
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


class DocsPython(unittest.TestCase):
    def test_every_block_runs(self):
        with open(DOC) as f:
            blocks = python_blocks(f.read())
        self.assertGreaterEqual(len(blocks), 10)
        cwd = os.getcwd()
        with tempfile.TemporaryDirectory(prefix="reinit-docs-") as tmp:
            os.symlink(os.path.join(SOURCE_DIR, "configs"), os.path.join(tmp, "configs"))
            os.chdir(tmp)
            try:
                ns = {"__name__": "__docs__"}
                for i, code in enumerate(blocks):
                    out = io.StringIO()
                    try:
                        with contextlib.redirect_stdout(out):
                            exec(compile(code, f"docs/python.md block {i + 1}", "exec"), ns)
                    except Exception as e:  # name the block that broke
                        raise AssertionError(f"docs/python.md block {i + 1} failed: {e!r}\n{code}") from e
                for png in ("critical.png", "heatmap.png", "km.png"):
                    self.assertGreater(os.path.getsize(png), 1000, png)
            finally:
                os.chdir(cwd)


if __name__ == "__main__":
    unittest.main()
