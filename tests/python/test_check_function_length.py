"""scripts/check_function_length.py on small sources written here: it measures functions,
methods, constructors and lambdas, skips control blocks, comments and strings, and fails only
for the folders it is strict about."""

import contextlib
import io
import os
import sys
import tempfile
import unittest

SOURCE_DIR = os.environ.get("REINIT_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts"))

import check_function_length as cfl  # noqa: E402


def body(n):
    return "".join("  x += %d;\n" % i for i in range(n))


SOURCE = (
    "// a comment with a brace { and a call f() {\n"
    "namespace a {\n"
    "struct S {\n"
    "  S(int v) : v_(v), w_{v} {\n" + body(3) + "  }\n"
    "  int v_, w_;\n"
    "};\n"
    "int long_one(int x,\n"
    "             int y) {\n" + body(79) + "  return x;\n"
    "}\n"
    "void with_lambda() {\n"
    "  auto f = [&](int k) {\n" + body(2) + "  };\n"
    "  if (true) {\n" + body(2) + "  }\n"
    "  const char* s = \"not a function() {\";\n"
    "}\n"
    "}  // namespace a\n")


class FunctionLength(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="reinit_fl_")
        self.path = os.path.join(self.tmp, "x.cpp")
        with open(self.path, "w") as f:
            f.write(SOURCE)

    def test_lengths(self):
        found = {name: length for _, name, length in cfl.functions(self.path)}
        self.assertEqual(found["long_one"], 2 + 79 + 2)  # from the parameter list to the brace
        self.assertEqual(found["S"], 1 + 3 + 1)          # the constructor, past its initialisers
        self.assertEqual(found["lambda"], 1 + 2 + 1)
        self.assertEqual(found["with_lambda"], 1 + (1 + 2 + 1) + (1 + 2 + 1) + 1 + 1)
        self.assertNotIn("if", found)
        self.assertNotIn("f", found)  # the comment and the string hold no function
        self.assertEqual(len(found), 4)

    def run_main(self, argv):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            code = cfl.main(argv)
        return code, out.getvalue()

    def test_strict_and_report_only(self):
        code, out = self.run_main([self.tmp])
        self.assertEqual(code, 1)
        self.assertIn("long_one: 83 lines", out)
        code, out = self.run_main(["--report-only", self.tmp, "--", os.path.join(self.tmp, "none")])
        self.assertEqual(code, 0)
        self.assertIn("long_one: 83 lines (reported only)", out)
        code, out = self.run_main(["--max", "83", self.tmp])
        self.assertEqual((code, out), (0, ""))


if __name__ == "__main__":
    unittest.main()
