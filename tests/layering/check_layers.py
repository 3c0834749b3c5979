#!/usr/bin/env python3
"""Checks the layering of ARCHITECTURE.md against every #include.

Every module is one CMake target (conetrack_module(NAME ... DEPS ...
PRIVATE_DEPS ...) in src/NAME/CMakeLists.txt), but every target sees the
whole include/ tree, so a header of a module one does not depend on compiles
(and its inline code links). This script is what makes the declared layering
binding: it reads the dependencies from the CMake files, the one place that
states them, and fails when a file includes

  * "conetrack/M/..." of a module M that its target does not see,
  * a third-party header (<opencv2/...>, <H5Cpp.h>, <yaml-cpp/...>,
    <nlohmann/...>, ... see LIBRARY_INCLUDES) whose library its target does
    not see,
  * a private header of another module (src/M/x.h), or the header of a
    test-helper library (tests/testing/x.h beside x.cc) it does not link.

"Sees" follows CMake's usage requirements: a target sees itself, what it
links (PUBLIC and PRIVATE alike), and, through each of those, what they link
PUBLIC (or INTERFACE), transitively; a PRIVATE dependency is not passed on.
A public header (include/conetrack/M/*.h) is compiled by M's users, so it may
use only what M passes on: M, its DEPS and their public closure, not its
PRIVATE_DEPS.

Files are attributed to targets as follows: include/conetrack/M/** and
src/M/** belong to module M; a file listed in a target's sources (tools/,
tests/) to that target; any other header to every target one of whose
sources includes it, directly or through other headers.

The CMake files are read as text, not configured: the script runs without a
build directory (from ctest, by hand, or from a hook), and its own test feeds
it small fake trees. It understands the commands the project uses
(conetrack_module, conetrack_test, add_library, add_executable,
target_link_libraries, target_sources) with literal arguments; a variable or
generator expression where it needs a name is an error, not a guess.

Usage: check_layers.py [--root DIR] [--table] [--verbose]
Exit status: 0 no violation, 1 violations (listed), 2 the CMake files could
not be read.
"""

import argparse
import re
import sys
from pathlib import Path

# The link item that brings each third-party header family (angle-bracket
# includes only). Headers not listed here (the standard library, POSIX,
# nanoflann, ...) are not checked.
LIBRARY_INCLUDES = [
    (re.compile(r"opencv2/"), "conetrack_opencv"),
    (re.compile(r"H5[A-Za-z0-9_]*\.h$"), "conetrack_hdf5"),
    (re.compile(r"hdf5(_hl)?\.h$"), "conetrack_hdf5"),
    (re.compile(r"yaml-cpp/"), "yaml-cpp"),
    (re.compile(r"nlohmann/"), "nlohmann_json::nlohmann_json"),
    (re.compile(r"Eigen/"), "Eigen3::Eigen"),
    (re.compile(r"spdlog/"), "spdlog::spdlog"),
    (re.compile(r"fmt/"), "fmt::fmt"),
    (re.compile(r"boost/"), "Boost::headers"),
    (re.compile(r"omp\.h$"), "OpenMP::OpenMP_CXX"),
    (re.compile(r"CLI/"), "CLI11::CLI11"),
    (re.compile(r"gtest/"), "GTest::gtest"),
    (re.compile(r"gmock/"), "GTest::gmock"),
    (re.compile(r"benchmark/"), "benchmark::benchmark"),
]

# What the project's helper functions (cmake/ConetrackHelpers.cmake) link
# besides the arguments they are given.
CONETRACK_TEST_LINKS = ["conetrack_testing", "GTest::gtest", "GTest::gmock", "GTest::gtest_main"]

CXX_SUFFIXES = {".h", ".hh", ".hpp", ".cc", ".cpp", ".cxx"}
HEADER_SUFFIXES = {".h", ".hh", ".hpp"}
# Directories holding C++ files that belong to targets (relative to the root).
SOURCE_DIRS = ["include", "src", "tools", "tests"]
LINK_KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE"}

INCLUDE_RE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*([<"])([^>"\n]+)[>"]', re.M)
COMMAND_RE = re.compile(r"^[ \t]*([A-Za-z_][A-Za-z0-9_]*)[ \t]*\(", re.M)


class CMakeError(Exception):
    pass


class Target:
    def __init__(self, name, kind, where, module=None):
        self.name = name
        self.kind = kind  # "module", "library", "interface", "executable", "test"
        self.where = where  # "path:line" of the defining command
        self.module = module  # the module name for conetrack_module targets
        self.sources = []  # absolute Paths
        self.public = []  # link items, as written
        self.private = []
        self.interface = []

    @property
    def is_library(self):
        return self.kind in ("module", "library", "interface")

    def label(self):
        return f"module {self.module}" if self.module else f"target {self.name}"


# --- CMake reading -----------------------------------------------------------


def strip_cmake_comments(text):
    """Blanks # comments (not inside quotes), keeping line numbers."""
    out = []
    i, n = 0, len(text)
    in_quote = False
    while i < n:
        c = text[i]
        if in_quote:
            if c == "\\" and i + 1 < n:
                out.append(text[i : i + 2])
                i += 2
                continue
            if c == '"':
                in_quote = False
            out.append(c)
        elif c == '"':
            in_quote = True
            out.append(c)
        elif c == "#":
            m = re.match(r"#\[(=*)\[", text[i:])
            if m:  # bracket comment #[[ ... ]]
                end = text.find("]" + m.group(1) + "]", i)
                end = n if end < 0 else end + len(m.group(1)) + 2
            else:
                end = text.find("\n", i)
                end = n if end < 0 else end
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
            continue
        else:
            out.append(c)
        i += 1
    return "".join(out)


def cmake_commands(path):
    """Yields (command name lowercased, [args], line) for every command call."""
    text = strip_cmake_comments(path.read_text())
    for m in COMMAND_RE.finditer(text):
        start = m.end()
        depth, i, in_quote = 1, start, False
        while i < len(text) and depth:
            c = text[i]
            if in_quote:
                if c == "\\":
                    i += 1
                elif c == '"':
                    in_quote = False
            elif c == '"':
                in_quote = True
            elif c == "(":
                depth += 1
            elif c == ")":
                depth -= 1
            i += 1
        if depth:
            raise CMakeError(f"{path}:{text.count(chr(10), 0, m.start()) + 1}: unbalanced parentheses")
        body = text[start : i - 1]
        args = [a[1:-1] if a.startswith('"') else a for a in re.findall(r'"(?:\\.|[^"\\])*"|[^\s"]+', body)]
        yield m.group(1).lower(), args, text.count("\n", 0, m.start()) + 1


def split_keywords(args, keywords):
    """cmake_parse_arguments for multi-value keywords: {keyword: [values]}."""
    out = {k: [] for k in keywords}
    current = None
    for a in args:
        if a in keywords:
            current = a
        elif current is not None:
            out[current].append(a)
    return out


def literal(value, where, what):
    if "${" in value or "$<" in value:
        raise CMakeError(f"{where}: cannot read {what} '{value}': the layering check reads literal names only")
    return value


class Project:
    def __init__(self, root):
        self.root = root
        self.targets = {}  # name -> Target
        self.aliases = {}  # alias -> target name
        self.by_source = {}  # absolute Path -> [Target]
        self._read()

    def rel(self, path):
        try:
            return path.relative_to(self.root).as_posix()
        except ValueError:
            return str(path)

    def cmake_files(self):
        files = [self.root / "CMakeLists.txt"]
        for d in ("src", "tools", "tests"):
            if (self.root / d).is_dir():
                files += sorted(p for p in (self.root / d).rglob("CMakeLists.txt"))
        return [f for f in files if f.is_file()]

    def _add(self, target):
        if target.name in self.targets:
            raise CMakeError(f"{target.where}: target {target.name} defined twice")
        self.targets[target.name] = target

    def _sources(self, target, values, directory, where):
        for v in values:
            target.sources.append((directory / literal(v, where, "source")).resolve())

    def _read(self):
        links = []  # (target name, keyword, item, where), applied once all targets exist
        for cm in self.cmake_files():
            directory = cm.parent
            for cmd, args, line in cmake_commands(cm):
                where = f"{self.rel(cm)}:{line}"
                if cmd == "conetrack_module":
                    name = literal(args[0], where, "module name")
                    t = Target(f"conetrack_{name}", "module", where, module=name)
                    kw = split_keywords(args[1:], {"SOURCES", "DEPS", "PRIVATE_DEPS"})
                    self._sources(t, kw["SOURCES"], directory, where)
                    t.public = [literal(d, where, "dependency") for d in kw["DEPS"]]
                    t.private = [literal(d, where, "dependency") for d in kw["PRIVATE_DEPS"]]
                    self._add(t)
                    self.aliases[f"conetrack::{name}"] = t.name
                elif cmd == "conetrack_test":
                    name = literal(args[0], where, "test name")
                    t = Target(name, "test", where)
                    kw = split_keywords(args[1:], {"SOURCES", "DEPS", "LABELS", "TIMEOUT"})
                    self._sources(t, kw["SOURCES"], directory, where)
                    t.private = [literal(d, where, "dependency") for d in kw["DEPS"]] + CONETRACK_TEST_LINKS
                    self._add(t)
                elif cmd in ("add_library", "add_executable"):
                    if not args:
                        continue
                    name = literal(args[0], where, "target name")
                    rest = args[1:]
                    if "ALIAS" in rest:
                        self.aliases[name] = literal(rest[rest.index("ALIAS") + 1], where, "alias")
                        continue
                    if "IMPORTED" in rest:
                        continue
                    kind = "executable" if cmd == "add_executable" else "library"
                    if cmd == "add_library" and "INTERFACE" in rest:
                        kind = "interface"
                    t = Target(name, kind, where)
                    srcs = [a for a in rest if a not in ("STATIC", "SHARED", "MODULE", "OBJECT", "INTERFACE",
                                                          "EXCLUDE_FROM_ALL", "WIN32", "MACOSX_BUNDLE")]
                    self._sources(t, srcs, directory, where)
                    self._add(t)
                elif cmd == "target_link_libraries":
                    name = args[0]
                    keyword = "PUBLIC"  # the plain signature passes everything on
                    for a in args[1:]:
                        if a in LINK_KEYWORDS:
                            keyword = a
                        elif a in ("LINK_PUBLIC", "LINK_PRIVATE", "LINK_INTERFACE_LIBRARIES"):
                            keyword = {"LINK_PUBLIC": "PUBLIC", "LINK_PRIVATE": "PRIVATE"}.get(a, "INTERFACE")
                        else:
                            links.append((name, keyword, a, where))
                elif cmd == "target_sources":
                    name = args[0]
                    srcs = [a for a in args[1:] if a not in LINK_KEYWORDS]
                    links.append((name, "SOURCES", (srcs, directory), where))
        for name, keyword, item, where in links:
            target = self.targets.get(self.aliases.get(name, name))
            if target is None:
                continue  # a target of no interest here (e.g. imported)
            if keyword == "SOURCES":
                self._sources(target, item[0], item[1], where)
                continue
            if "${" in item or "$<" in item:
                if target.sources:  # a target with code: its dependencies must be readable
                    literal(item, where, "dependency")
                continue  # an external library's variables, of an interface wrapper
            {"PUBLIC": target.public, "PRIVATE": target.private, "INTERFACE": target.interface}[keyword].append(item)
        for t in self.targets.values():
            for s in t.sources:
                self.by_source.setdefault(s, []).append(t)
        self.modules = {t.module: t for t in self.targets.values() if t.module}

    def canonical(self, item):
        return self.aliases.get(item, item)

    def usage(self, item, _seen=None):
        """What linking `item` makes visible: item and its public closure."""
        seen = set() if _seen is None else _seen
        item = self.canonical(item)
        if item in seen:
            return seen
        seen.add(item)
        t = self.targets.get(item)
        if t:
            for d in t.public + t.interface:
                self.usage(d, seen)
        return seen

    def visible(self, target, public_only=False):
        """What `target`'s own files see (public_only: what its public headers may use)."""
        if public_only:
            return self.usage(target.name)
        seen = {target.name}
        for d in target.public + target.private:
            self.usage(d, seen)
        return seen

    def describe(self, names):
        mods = sorted(self.targets[n].module for n in names if n in self.targets and self.targets[n].module)
        others = sorted(n for n in names if not (n in self.targets and self.targets[n].module))
        parts = []
        parts.append("modules " + (", ".join(mods) if mods else "(none)"))
        if others:
            parts.append("libraries and targets " + ", ".join(others))
        return "; ".join(parts)


# --- Source scanning ---------------------------------------------------------


def strip_block_comments(text):
    return re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)


class Scanner:
    def __init__(self, project):
        self.p = project
        self.root = project.root
        self._includes = {}

    def includes(self, path):
        if path not in self._includes:
            text = strip_block_comments(path.read_text(errors="replace"))
            self._includes[path] = [
                (text.count("\n", 0, m.start()) + 1, m.group(1), m.group(2).strip()) for m in INCLUDE_RE.finditer(text)
            ]
        return self._includes[path]

    def resolve(self, path, name):
        """The project file a quoted include names, or None."""
        for base in (path.parent, self.root / "include", self.root / "tests"):
            c = (base / name).resolve()
            if c.is_file() and self.root in c.parents:
                return c
        return None

    def files(self):
        out = []
        for d in SOURCE_DIRS:
            base = self.root / d
            if base.is_dir():
                out += [p.resolve() for p in base.rglob("*") if p.is_file() and p.suffix in CXX_SUFFIXES]
        return sorted(set(out))

    def module_of(self, path):
        """('include'|'src', module name) for files under include/conetrack/M or src/M, else None."""
        rel = path.relative_to(self.root).parts
        if len(rel) >= 4 and rel[0] == "include" and rel[1] == "conetrack":
            return "include", rel[2]
        if len(rel) >= 3 and rel[0] == "src":
            return "src", rel[1]
        return None

    def owners(self):
        """{file: [(Target, public_only)]} for every file that belongs to a target."""
        owners = {}
        unowned_modules = []
        for f in self.files():
            mod = self.module_of(f)
            if mod is None:
                continue
            t = self.p.modules.get(mod[1])
            if t is None:
                unowned_modules.append((f, mod[1]))
                continue
            owners[f] = [(t, mod[0] == "include")]
        # Sources of the other targets, and the headers they reach.
        for t in self.p.targets.values():
            if t.module:
                continue
            stack = [s for s in t.sources if s.is_file()]
            seen = set()
            while stack:
                f = stack.pop()
                if f in seen:
                    continue
                seen.add(f)
                if self.module_of(f) is not None:
                    continue  # module files are checked as their module's
                owners.setdefault(f, [])
                if (t, False) not in owners[f]:
                    owners[f].append((t, False))
                for _, kind, name in self.includes(f):
                    if kind == '"':
                        r = self.resolve(f, name)
                        if r is not None:
                            stack.append(r)
        return owners, unowned_modules

    def header_owner(self, header):
        """The library target whose sources hold header's .cc (it provides the header), or None."""
        for suffix in (".cc", ".cpp", ".cxx"):
            for t in self.p.by_source.get(header.with_suffix(suffix), []):
                if t.is_library:
                    return t
        return None


def check(project):
    scanner = Scanner(project)
    owners, unowned_modules = scanner.owners()
    violations = []
    for f, mod in unowned_modules:
        violations.append(
            f"{project.rel(f)}:1: a file of module '{mod}', but no CMake file declares "
            f"conetrack_module({mod} ...)"
        )
    for f in sorted(owners):
        for line, kind, name in scanner.includes(f):
            for target, public_only in owners[f]:
                msg = check_include(project, scanner, f, target, public_only, kind, name)
                if msg:
                    violations.append(f"{project.rel(f)}:{line}: {msg}")
    return violations, owners


def check_include(project, scanner, f, target, public_only, kind, name):
    """A one-line reason when file f of target may not include `name`, else None."""
    needed, what = None, None
    open_, close = ("<", ">") if kind == "<" else ('"', '"')
    module_name = None
    if name.startswith("conetrack/"):  # "conetrack/M/..." or <conetrack/M/...>
        parts = name.split("/")
        module_name = parts[1] if len(parts) > 2 else ""
    elif kind == "<":
        for pattern, library in LIBRARY_INCLUDES:
            if pattern.search(name):
                needed, what = library, library
                break
    else:
        r = scanner.resolve(f, name)
        if r is None:
            return None
        mod = scanner.module_of(r)
        if mod and mod[0] == "src" and scanner.module_of(f) != mod:
            return f'#include "{name}": {project.rel(r)} is a private header of module {mod[1]}'
        if mod and mod[0] == "include":  # a public header by a relative path
            module_name = mod[1]
        else:
            owner = scanner.header_owner(r)
            if owner is None or mod is not None:
                return None
            needed, what = owner.name, f"target {owner.name} (it builds {project.rel(r.with_suffix('.cc'))})"
    if module_name is not None:
        t = project.modules.get(module_name)
        if t is None:
            return (f"#include {open_}{name}{close}: there is no module '{module_name}' "
                    f"(no conetrack_module({module_name} ...) in the CMake files)")
        needed, what = t.name, f"module {module_name}"
    if needed is None:
        return None
    visible = project.visible(target, public_only)
    if project.canonical(needed) in visible:
        return None
    who = target.label()
    scope = f"a public header of {who}, which may use only what {who} passes on (DEPS, not PRIVATE_DEPS)" if public_only else who
    return (
        f"#include {open_}{name}{close} uses {what}, which {scope} does not declare "
        f"(see {target.where}); {who} may use: {project.describe(visible)}"
    )


def print_table(project):
    """What each module may use (its own files; its public headers when less), and
    which of its direct dependencies none of its files includes."""
    scanner = Scanner(project)
    files = {}
    for f in scanner.files():
        mod = scanner.module_of(f)
        if mod:
            files.setdefault(mod[1], []).append(f)
    for name in sorted(project.modules):
        t = project.modules[name]
        everything = project.visible(t) - {t.name}
        public = project.visible(t, public_only=True) - {t.name}
        print(f"{name}: {project.describe(everything)}")
        if public != everything:
            print(f"    its public headers: {project.describe(public)}")
        used = set()
        for f in files.get(name, []):
            for _, kind, inc in scanner.includes(f):
                if kind == '"' and inc.startswith("conetrack/") and inc.count("/") >= 2:
                    m = project.modules.get(inc.split("/")[1])
                    if m:
                        used.add(m.name)
                elif kind == "<":
                    used.update(lib for pattern, lib in LIBRARY_INCLUDES if pattern.search(inc))
            if re.search(r"^[ \t]*#[ \t]*pragma[ \t]+omp\b", f.read_text(errors="replace"), re.M):
                used.add("OpenMP::OpenMP_CXX")
        known = {lib for _, lib in LIBRARY_INCLUDES}
        unused = [d for d in t.public + t.private
                  if project.canonical(d) not in used and (project.canonical(d) in project.targets or d in known)]
        if unused:
            print(f"    declared, but included by none of its files: {', '.join(unused)}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[2], help="the source tree")
    ap.add_argument("--table", action="store_true", help="print what each module may use, then check")
    ap.add_argument("--verbose", action="store_true", help="also list the C++ files that belong to no target")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    try:
        project = Project(root)
    except (CMakeError, OSError, IndexError) as e:
        print(f"check_layers: {e}", file=sys.stderr)
        return 2
    if not project.modules:
        print(f"check_layers: no conetrack_module(...) in the CMake files under {root}", file=sys.stderr)
        return 2
    if args.table:
        print_table(project)
    violations, owners = check(project)
    if args.verbose:
        scanner = Scanner(project)
        for f in scanner.files():
            if f not in owners:
                print(f"not checked (in no target): {project.rel(f)}")
    for v in violations:
        print(v)
    nfiles = len(owners)
    if violations:
        print(f"layering: {len(violations)} violation(s) in {nfiles} files checked "
              f"(ARCHITECTURE.md, 'Modules'; the dependencies are those of the CMake files)")
        return 1
    print(f"layering: {nfiles} files of {len(project.targets)} targets checked, no violation")
    return 0


if __name__ == "__main__":
    sys.exit(main())
