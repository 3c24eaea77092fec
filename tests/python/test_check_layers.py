"""scripts/check_layers.py on small made-up trees: it passes a tree that keeps its table and
fails each kind of violation (an upward include, a sibling the table does not allow, a stray
file, a table row naming a folder above it, a library linking more or less than its row)."""

import contextlib
import io
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import check_layers  # noqa: E402

TABLE = """# Architecture
<!-- layers -->
| folder | holds | may use |
|---|---|---|
| `core/io` | files | — |
| `core/model` | numbers | `core/io` |
| `sweep/a` | one part | `core/model`, `core/io` |
| `sweep/b` | a sibling of a | `core/model`, `core/io` |
<!-- /layers -->
"""
CMAKE = """reinit_layer(lib_io core/io EXTERNAL json)
reinit_layer(lib_model core/model USES lib_io)
reinit_layer(lib_a sweep/a USES lib_model)
reinit_layer(lib_b sweep/b USES lib_model)
"""
FILES = {
    "core/io/json.h": "#pragma once\n",
    "core/model/params.h": '#pragma once\n#include "core/io/json.h"\n',
    "sweep/a/grid.h": '#pragma once\n#include "core/model/params.h"\n#include <vector>\n',
    "sweep/b/map.h": '#pragma once\n#include "core/io/json.h"\n',
}


class CheckLayers(unittest.TestCase):
    def make_tree(self, table=TABLE, cmake=CMAKE, files=None):
        root = tempfile.mkdtemp()
        self.addCleanup(lambda: __import__("shutil").rmtree(root))
        os.makedirs(os.path.join(root, "docs"))
        with open(os.path.join(root, "docs", "architecture.md"), "w") as f:
            f.write(table)
        with open(os.path.join(root, "CMakeLists.txt"), "w") as f:
            f.write(cmake)
        for path, text in (files if files is not None else FILES).items():
            os.makedirs(os.path.join(root, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(root, path), "w") as f:
                f.write(text)
        return root

    def run_check(self, root):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = check_layers.main(["--root", root])
        return rc, out.getvalue()

    def test_a_tree_that_keeps_its_table_passes(self):
        rc, out = self.run_check(self.make_tree())
        self.assertEqual(rc, 0, out)
        self.assertIn("0 violations", out)

    def test_an_upward_include_fails(self):
        files = dict(FILES)
        files["core/model/params.h"] += '#include "sweep/a/grid.h"\n'
        rc, out = self.run_check(self.make_tree(files=files))
        self.assertEqual(rc, 1)
        self.assertIn("core/model/params.h: includes sweep/a/grid.h (sweep/a), which core/model may not use", out)

    def test_a_sibling_not_in_the_row_fails(self):
        files = dict(FILES)
        files["sweep/b/map.h"] += '#include "sweep/a/grid.h"\n'
        rc, out = self.run_check(self.make_tree(files=files))
        self.assertEqual(rc, 1)
        self.assertIn("which sweep/b may not use", out)

    def test_a_file_outside_the_table_fails(self):
        files = dict(FILES)
        files["sweep/stray.cpp"] = "int x;\n"
        rc, out = self.run_check(self.make_tree(files=files))
        self.assertEqual(rc, 1)
        self.assertIn("sweep/stray.cpp: not in a folder of the layer table", out)

    def test_a_row_that_names_a_higher_folder_fails(self):
        table = TABLE.replace("| `core/model` | numbers | `core/io` |", "| `core/model` | numbers | `core/io`, `sweep/a` |")
        rc, out = self.run_check(self.make_tree(table=table))
        self.assertEqual(rc, 1)
        self.assertIn("table: core/model may use sweep/a, which is below it", out)

    def test_a_library_that_links_more_than_its_row_fails(self):
        cmake = CMAKE.replace("reinit_layer(lib_b sweep/b USES lib_model)", "reinit_layer(lib_b sweep/b USES lib_a)")
        rc, out = self.run_check(self.make_tree(cmake=cmake))
        self.assertEqual(rc, 1)
        self.assertIn("lib_b (sweep/b) links", out)
        self.assertIn("extra ['sweep/a']", out)

    def test_a_library_that_links_less_than_its_row_fails(self):
        cmake = CMAKE.replace("reinit_layer(lib_a sweep/a USES lib_model)", "reinit_layer(lib_a sweep/a USES lib_io)")
        rc, out = self.run_check(self.make_tree(cmake=cmake))
        self.assertEqual(rc, 1)
        self.assertIn("missing ['core/model']", out)

    def test_a_folder_without_its_library_fails(self):
        cmake = CMAKE.replace("reinit_layer(lib_b sweep/b USES lib_model)\n", "")
        rc, out = self.run_check(self.make_tree(cmake=cmake))
        self.assertEqual(rc, 1)
        self.assertIn("no reinit_layer(... sweep/b ...)", out)

    def test_the_repository_keeps_its_table(self):
        rc, out = self.run_check(os.path.join(HERE, "..", ".."))
        self.assertEqual(rc, 0, out)


if __name__ == "__main__":
    unittest.main()
