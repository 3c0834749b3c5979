#!/usr/bin/env python3
"""Tests of check_layers.py on small fake source trees.

Each test writes a tree (CMake files and a few one-line C++ files) into a
temporary directory and runs the checker on it as ctest does, as a separate
process, so that its exit status and its output are what is tested. The
trees are made here rather than committed so that no fake C++ file sits in
the repository where the build, clang-format or a duplicate finder would
take it for a project source.

The base tree is correct: modules alpha <- beta <- gamma (gamma uses alpha
through beta, and nlohmann_json privately), a tool linking gamma, a test of
beta with a helper library. Each test breaks one thing.
"""

import subprocess
import sys
import tempfile
import textwrap
import unittest
from pathlib import Path

CHECKER = Path(__file__).resolve().parent / "check_layers.py"

BASE = {
    "CMakeLists.txt": """
        add_library(conetrack_opencv INTERFACE)
        target_link_libraries(conetrack_opencv INTERFACE ${OpenCV_LIBS})  # variables of an external library
        add_library(conetrack_hdf5 INTERFACE)
        add_subdirectory(src)
    """,
    "src/CMakeLists.txt": "add_subdirectory(alpha)\nadd_subdirectory(beta)\nadd_subdirectory(gamma)\n",
    "src/alpha/CMakeLists.txt": """
        # conetrack_module(alpha DEPS conetrack::gamma) in a comment is not read
        conetrack_module(alpha
          SOURCES a.cc
          DEPS Eigen3::Eigen)
    """,
    "include/conetrack/alpha/a.h": "#pragma once\n#include <Eigen/Core>\n",
    "src/alpha/a.cc": '#include "conetrack/alpha/a.h"\n#include "internal.h"\n',
    "src/alpha/internal.h": "#pragma once\n",
    "src/beta/CMakeLists.txt": "conetrack_module(beta SOURCES b.cc DEPS conetrack::alpha)\n",
    "include/conetrack/beta/b.h": '#pragma once\n#include "conetrack/alpha/a.h"\n',
    "src/beta/b.cc": '#include "conetrack/beta/b.h"\n',
    "src/gamma/CMakeLists.txt": """
        conetrack_module(gamma SOURCES g.cc DEPS conetrack::beta
          PRIVATE_DEPS nlohmann_json::nlohmann_json)
    """,
    "include/conetrack/gamma/g.h": '#pragma once\n#include "conetrack/beta/b.h"\n',
    # alpha through beta (transitive), its own private library.
    "src/gamma/g.cc": (
        '#include "conetrack/gamma/g.h"\n#include "conetrack/alpha/a.h"\n'
        "#include <nlohmann/json.hpp>\n#include <vector>\n"
        '// #include "conetrack/nosuch/commented_out.h"\n'
        '/* #include <opencv2/core.hpp>\n   #include "conetrack/tools_only.h" */\n'
    ),
    "tools/CMakeLists.txt": """
        add_executable(conetrack main.cc)
        target_link_libraries(conetrack PRIVATE conetrack::gamma)
    """,
    "tools/main.cc": '#include "command.h"\n#include "conetrack/alpha/a.h"\n',
    "tools/command.h": '#pragma once\n#include "conetrack/gamma/g.h"\n',
    "tests/CMakeLists.txt": "add_subdirectory(testing)\nadd_subdirectory(beta)\n",
    "tests/testing/CMakeLists.txt": """
        add_library(conetrack_testing STATIC testing.cc)
        target_link_libraries(conetrack_testing PUBLIC conetrack::alpha)
        add_library(conetrack_scene_testing STATIC scene.cc)
        target_link_libraries(conetrack_scene_testing PUBLIC conetrack_testing conetrack::beta)
    """,
    "tests/testing/testing.h": "#pragma once\n",
    "tests/testing/testing.cc": '#include "testing/testing.h"\n',
    "tests/testing/scene.h": '#pragma once\n#include "conetrack/beta/b.h"\n',
    "tests/testing/scene.cc": '#include "testing/scene.h"\n',
    "tests/beta/CMakeLists.txt": """
        conetrack_test(beta_test SOURCES b_test.cc DEPS conetrack::beta conetrack_scene_testing LABELS quick)
        conetrack_test(alpha_test SOURCES a_test.cc DEPS conetrack::alpha)
    """,
    "tests/beta/b_test.cc": (
        '#include "conetrack/beta/b.h"\n#include <gtest/gtest.h>\n'
        '#include "testing/scene.h"\n#include "fixtures.h"\n'
    ),
    "tests/beta/fixtures.h": '#pragma once\n#include "conetrack/alpha/a.h"\n',
    "tests/beta/a_test.cc": '#include "conetrack/alpha/a.h"\n#include "testing/testing.h"\n',
}


class CheckLayersTest(unittest.TestCase):
    def run_checker(self, changes=None, removed=()):
        files = dict(BASE)
        files.update(changes or {})
        for r in removed:
            del files[r]
        with tempfile.TemporaryDirectory() as d:
            root = Path(d)
            for name, text in files.items():
                p = root / name
                p.parent.mkdir(parents=True, exist_ok=True)
                p.write_text(textwrap.dedent(text).lstrip("\n"))
            r = subprocess.run([sys.executable, str(CHECKER), "--root", str(root)],
                               capture_output=True, text=True)
        return r.returncode, r.stdout + r.stderr

    def assert_violation(self, changes, *expected, count=1, removed=()):
        rc, out = self.run_checker(changes, removed)
        self.assertEqual(rc, 1, out)
        for e in expected:
            self.assertIn(e, out)
        self.assertIn(f"layering: {count} violation(s)", out)
        return out

    def test_correct_tree_passes(self):
        rc, out = self.run_checker()
        self.assertEqual(rc, 0, out)
        self.assertIn("no violation", out)
        # Every C++ file of the tree was attributed to a target and checked.
        self.assertIn(f"layering: {sum(Path(n).suffix in ('.h', '.cc') for n in BASE)} files", out)

    def test_undeclared_module_names_file_line_module_and_allowed_set(self):
        out = self.assert_violation(
            {"src/alpha/a.cc": '#include "conetrack/alpha/a.h"\n\n#include "conetrack/beta/b.h"\n'})
        self.assertIn(
            'src/alpha/a.cc:3: #include "conetrack/beta/b.h" uses module beta, which module alpha '
            "does not declare (see src/alpha/CMakeLists.txt:2); module alpha may use: modules alpha; "
            "libraries and targets Eigen3::Eigen\n", out)

    def test_undeclared_module_by_angle_brackets_or_relative_path(self):
        out = self.assert_violation(
            {"src/alpha/a.cc": '#include <conetrack/beta/b.h>\n#include "../../include/conetrack/gamma/g.h"\n'},
            count=2)
        self.assertIn("src/alpha/a.cc:1: #include <conetrack/beta/b.h> uses module beta, which module alpha", out)
        self.assertIn('src/alpha/a.cc:2: #include "../../include/conetrack/gamma/g.h" uses module gamma', out)

    def test_undeclared_module_in_a_public_header(self):
        self.assert_violation({"include/conetrack/beta/b.h": '#include "conetrack/gamma/g.h"\n'},
                              'include/conetrack/beta/b.h:1: #include "conetrack/gamma/g.h" uses module gamma')

    def test_private_dependency_stays_out_of_public_headers(self):
        self.assert_violation(
            {"include/conetrack/gamma/g.h": "#include <nlohmann/json.hpp>\n"},
            "include/conetrack/gamma/g.h:1: #include <nlohmann/json.hpp> uses nlohmann_json::nlohmann_json, "
            "which a public header of module gamma, which may use only what module gamma passes on "
            "(DEPS, not PRIVATE_DEPS) does not declare")

    def test_private_dependency_is_not_passed_on(self):
        self.assert_violation(
            {"src/CMakeLists.txt": BASE["src/CMakeLists.txt"] + "add_subdirectory(delta)\n",
             "src/delta/CMakeLists.txt": "conetrack_module(delta SOURCES d.cc DEPS conetrack::gamma)\n",
             "src/delta/d.cc": '#include "conetrack/alpha/a.h"\n#include <nlohmann/json.hpp>\n'},
            "src/delta/d.cc:2: #include <nlohmann/json.hpp> uses nlohmann_json::nlohmann_json, "
            "which module delta does not declare")

    def test_third_party_headers_need_their_library(self):
        changes = {"src/beta/b.cc": "#include <opencv2/core.hpp>\n#include <H5Cpp.h>\n"
                                    "#include <yaml-cpp/yaml.h>\n#include <nlohmann/json.hpp>\n"}
        out = self.assert_violation(changes, count=4)
        self.assertIn("src/beta/b.cc:1: #include <opencv2/core.hpp> uses conetrack_opencv", out)
        self.assertIn("src/beta/b.cc:2: #include <H5Cpp.h> uses conetrack_hdf5", out)
        self.assertIn("src/beta/b.cc:3: #include <yaml-cpp/yaml.h> uses yaml-cpp", out)
        self.assertIn("src/beta/b.cc:4: #include <nlohmann/json.hpp> uses nlohmann_json::nlohmann_json", out)
        # Declared (opencv and hdf5 through an extra target_link_libraries), they pass.
        changes["src/beta/CMakeLists.txt"] = (
            "conetrack_module(beta SOURCES b.cc DEPS conetrack::alpha conetrack_opencv yaml-cpp\n"
            "  PRIVATE_DEPS nlohmann_json::nlohmann_json)\n"
            "target_link_libraries(conetrack_beta PRIVATE conetrack_hdf5)\n")
        rc, out = self.run_checker(changes)
        self.assertEqual(rc, 0, out)

    def test_unknown_module(self):
        self.assert_violation({"src/beta/b.cc": '#include "conetrack/reinit/pso.h"\n'},
                              "src/beta/b.cc:1: #include \"conetrack/reinit/pso.h\": there is no module 'reinit'")

    def test_files_of_a_module_without_cmake(self):
        self.assert_violation({"src/zeta/z.cc": "int z;\n"},
                              "src/zeta/z.cc:1: a file of module 'zeta', but no CMake file declares")

    def test_private_header_of_another_module(self):
        self.assert_violation({"src/beta/b.cc": '#include "../alpha/internal.h"\n'},
                              "src/beta/b.cc:1: #include \"../alpha/internal.h\": src/alpha/internal.h "
                              "is a private header of module alpha")

    def test_tool_uses_only_what_the_executable_links(self):
        self.assert_violation(
            {"tools/CMakeLists.txt": "add_executable(conetrack main.cc)\n"
                                     "target_link_libraries(conetrack PRIVATE conetrack::alpha)\n"},
            'tools/command.h:2: #include "conetrack/gamma/g.h" uses module gamma, which target conetrack '
            "does not declare (see tools/CMakeLists.txt:1)")

    def test_test_uses_only_its_deps(self):
        self.assert_violation(
            {"tests/beta/a_test.cc": '#include "conetrack/beta/b.h"\n'},
            'tests/beta/a_test.cc:1: #include "conetrack/beta/b.h" uses module beta, which target alpha_test '
            "does not declare (see tests/beta/CMakeLists.txt:2)")

    def test_test_helper_header_needs_its_library(self):
        self.assert_violation(
            {"tests/beta/a_test.cc": '#include "testing/scene.h"\n'},
            'tests/beta/a_test.cc:1: #include "testing/scene.h" uses target conetrack_scene_testing '
            "(it builds tests/testing/scene.cc), which target alpha_test does not declare",
            count=2)  # and scene.h's own include of beta, compiled in alpha_test

    def test_unreadable_dependency_list_is_an_error(self):
        rc, out = self.run_checker(
            {"src/beta/CMakeLists.txt": "conetrack_module(beta SOURCES b.cc DEPS ${BETA_DEPS})\n"})
        self.assertEqual(rc, 2, out)
        self.assertIn("src/beta/CMakeLists.txt:1: cannot read dependency '${BETA_DEPS}'", out)


if __name__ == "__main__":
    unittest.main(verbosity=2)
