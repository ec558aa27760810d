#!/usr/bin/env python3
"""Measure (and enforce) the module structure of sable: which file imports which.

Usage:
    scripts/layers.py                      report
    scripts/layers.py --json               the numbers as JSON
    scripts/layers.py --check              exit 1 on any disallowed import, any file in no
                                           layer, or a cycle (strongly connected component)
                                           of more than --max-cycle files (default 5)
    scripts/layers.py --baseline FILE      exit 1 only if a ratchet number got worse than in FILE
                                           (disallowed imports that FILE does not list are
                                           printed, but the counts decide)
    scripts/layers.py --write-baseline FILE
    scripts/layers.py --edges              also list every file -> file edge
    scripts/layers.py --root DIR           the repository (default: the parent of scripts/)
    scripts/layers.py --layers FILE        the layer map (default: scripts/layers.txt)

Python 3 standard library only; reads the sources, builds nothing.

The graph
---------
Files: every .rs file under src/ and crates/*/src/. Their module paths come from walking the
`mod NAME;` declarations from each crate root (src/lib.rs, src/main.rs, src/bin/*.rs,
src/bin/*/main.rs; the same under crates/*/), honouring `#[path = "..."]`; a file that no
declaration reaches is reported as an orphan and given the path its location implies.

Before scanning, comments (`//`, nested `/* */`, doc comments) and the contents of string,
byte-string, raw-string (r"..", r#".."#) and char literals are blanked. Code inside items marked
`#[cfg(test)]` (the `mod tests { ... }` blocks, test-only `use`s, `#[cfg(test)] mod x;` files) is
kept out of the graph; the edges that only test code adds are counted separately.

An edge A -> B means that file A names something whose deepest *file* module is B:
  * `use` trees: `use crate::a::{b, c::{self, d as e}, f::*};`, multi-line, with `self`, `as`,
    globs, `pub use`, and paths starting with crate, $crate, self, super(::super...), a
    workspace crate name (`use sable::...` in the binary, `sable_core::...` anywhere), a child
    module, or a name imported by an earlier `use` (uniform paths);
  * paths in code: `crate::a::b::f(..)`, `super::x::Y`, `child::f()`, and paths through
    imported names (`use crate::io; ... io::thermo::f()` is an edge to src/io/thermo.rs, not
    to src/io/mod.rs). A `use` of a module counts only through the uses of the name it brings
    in (an edge to the module's own file only if the name is used as `m::item` with `item`
    defined there, or if the name is never used).
Resolution stops at the deepest module that exists (inline modules map to their file); items
re-exported with `pub use` are not followed (crate::Sim is src/lib.rs, not src/sim.rs). Whole
modules re-exported with `pub use` are: `pub use sable_core::{error, threads};` in src/lib.rs
and `pub use sable_analysis as analyze;` make `crate::error::Diag` an edge to
crates/sable-core/src/error.rs and `sable::analyze::main` one to crates/sable-analysis/src/lib.rs.
Such a `pub use`, which stands where a `mod x;` stood, is no edge itself, nor are `mod x;`
declarations. Self edges are dropped.

The layer map (scripts/layers.txt)
----------------------------------
See the head of that file for the format: one layer per line from bottom to top,
`name [-> allowed,allowed]: glob glob ...`. An edge is *disallowed* when the importing file's
layer may not import the imported file's layer; disallowed edges into a layer listed later are
*upward*, the others *sideways* (a side layer importing a lower layer it did not list).

Ratchet (--baseline / --write-baseline): the numbers under "ratchet" in the JSON file must not
grow: disallowed edges, upward edges, the largest cycle, files in cycles, unassigned files.
"""

import argparse
import bisect
import json
import os
import re
import sys
from collections import defaultdict

# ----------------------------------------------------------------------------------------------
# Lexing: blank comments and literals, keeping offsets and newlines.


RE_LEX = re.compile(r"""//|/\*|"|'""")
RE_RAW_PREFIX = re.compile(r"(?<![\w$])[bc]?r(#*)\Z")
RE_BLANK = re.compile(r"[^\n]")


def strip_code(text):
    """Return text with comments and the insides of string/char literals replaced by spaces
    (newlines kept), so that offsets and line numbers stay those of the source."""
    out = []
    n = len(text)
    i = 0  # text[:i] is done
    pos = 0  # where to look for the next comment or literal

    def blank(a, b):
        out.append(RE_BLANK.sub(" ", text[a:b]))

    while True:
        m = RE_LEX.search(text, pos)
        if not m:
            break
        t = m.group(0)
        a = m.start()
        if t == "//":
            j = text.find("\n", a)
            j = n if j < 0 else j
            out.append(text[i:a])
            blank(a, j)
            i = pos = j
        elif t == "/*":
            depth = 1
            j = a + 2
            while depth:
                k1 = text.find("/*", j)
                k2 = text.find("*/", j)
                if k2 < 0:
                    j = n
                    break
                if 0 <= k1 < k2:
                    depth += 1
                    j = k1 + 2
                else:
                    depth -= 1
                    j = k2 + 2
            out.append(text[i:a])
            blank(a, j)
            i = pos = j
        elif t == '"' and RE_RAW_PREFIX.search(text, max(0, a - 40), a):
            # a raw string r"..", r#".."#, br"..", cr".."
            hashes = len(RE_RAW_PREFIX.search(text, max(0, a - 40), a).group(1))
            end = text.find('"' + "#" * hashes, a + 1)
            end = n if end < 0 else end
            out.append(text[i : a + 1])
            blank(a + 1, end)
            i = end
            pos = end + 1 + hashes
        elif t == '"':
            j = a + 1
            while j < n:
                c = text[j]
                if c == "\\":
                    j += 2
                elif c == '"':
                    break
                else:
                    j += 1
            j = min(j, n)
            out.append(text[i : a + 1])
            blank(a + 1, j)
            i = pos = j  # the closing quote stays
            pos = j + 1
        elif t == "'":
            j = char_literal_end(text, a)
            if j:
                out.append(text[i : a + 1])
                blank(a + 1, j - 1)
                i = j - 1
                pos = j
            else:
                pos = a + 1  # a lifetime or a label
    out.append(text[i:])
    res = "".join(out)
    assert len(res) == len(text)
    return res


def char_literal_end(text, i):
    """text[i] == "'": the offset after the char literal starting there, or None for a
    lifetime or label ('a, 'static, 'outer:)."""
    n = len(text)
    if i + 1 >= n:
        return None
    if text[i + 1] == "\\":
        j = i + 2
        if j < n and text[j] == "u" and j + 1 < n and text[j + 1] == "{":
            k = text.find("}", j)
            j = k + 1 if k >= 0 else j + 1
        elif j < n and text[j] == "x":
            j += 3
        else:
            j += 1
        if j < n and text[j] == "'":
            return j + 1
        return None
    if i + 2 < n and text[i + 2] == "'" and text[i + 1] != "\n":
        return i + 3
    return None


def match_close(code, i, open_ch="{", close_ch="}"):
    """code[i] == open_ch: the offset just after its matching close (code already stripped)."""
    depth = 0
    n = len(code)
    j = i
    while j < n:
        ch = code[j]
        if ch == open_ch:
            depth += 1
        elif ch == close_ch:
            depth -= 1
            if depth == 0:
                return j + 1
        j += 1
    return n


def skip_ws(code, i):
    n = len(code)
    while i < n and code[i].isspace():
        i += 1
    return i


RE_CFG_TEST = re.compile(r"#\s*\[\s*cfg\s*\(\s*test\s*\)\s*\]")
RE_INNER_CFG_TEST = re.compile(r"#\s*!\s*\[\s*cfg\s*\(\s*test\s*\)\s*\]")


def test_regions(code):
    """The (start, end) offsets of the items marked #[cfg(test)]."""
    regions = []
    for m in RE_CFG_TEST.finditer(code):
        if regions and m.start() < regions[-1][1]:
            continue  # inside a region already found
        i = skip_ws(code, m.end())
        while code.startswith("#", i):  # further attributes
            k = code.find("[", i)
            i = skip_ws(code, match_close(code, k, "[", "]"))
        # the item runs to the first `;` or the end of the first `{...}` at bracket depth 0
        depth = 0
        j = i
        n = len(code)
        end = n
        while j < n:
            ch = code[j]
            if ch in "([":
                depth += 1
            elif ch in ")]":
                depth -= 1
            elif ch == ";" and depth == 0:
                end = j + 1
                break
            elif ch == "{" and depth == 0:
                end = match_close(code, j)
                break
            j += 1
        regions.append((m.start(), end))
    return regions


def in_regions(pos, regions):
    for a, b in regions:
        if a <= pos < b:
            return True
    return False


RE_INLINE_MOD = re.compile(r"mod(?<![\w$]mod)\s+(?:r#)?([A-Za-z_]\w*)\s*\{")
RE_MOD_DECL = re.compile(r"mod(?<![\w$]mod)\s+(?:r#)?([A-Za-z_]\w*)\s*;")
RE_PATH_ATTR = re.compile(r'#\s*\[\s*path\s*=\s*"([^"]*)"\s*\]')


def inline_mods(code):
    """[(start, end, name)] of inline `mod name { ... }` blocks."""
    res = []
    for m in RE_INLINE_MOD.finditer(code):
        res.append((m.start(), match_close(code, m.end() - 1), m.group(1)))
    return res


def nesting_at(pos, mods):
    """The names of the inline modules enclosing pos, outermost first."""
    return [name for a, b, name in mods if a <= pos < b]


# ----------------------------------------------------------------------------------------------
# Files, crates and the module tree.


class SourceFile:
    def __init__(self, root, rel):
        self.rel = rel
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            self.text = f.read()
        self.lines = self.text.count("\n") + (0 if self.text.endswith("\n") or not self.text else 1)
        self.code = strip_code(self.text)
        self.tests = test_regions(self.code)
        self.whole_file_test = bool(RE_INNER_CFG_TEST.search(self.code[:2000]))
        self.mods = inline_mods(self.code)
        self.crate = None  # crate id
        self.modpath = None  # tuple of names
        self.test_only = False
        self.orphan = False
        # code with test regions blanked, for the grep-level counts
        c = list(self.code)
        for a, b in self.tests:
            for k in range(a, b):
                if c[k] != "\n":
                    c[k] = " "
        self.main_code = "".join(c)


def read_package_name(cargo_toml):
    """The [lib] name, else the [package] name, of a Cargo.toml (dashes to underscores)."""
    if not os.path.exists(cargo_toml):
        return None
    section = None
    names = {}
    with open(cargo_toml, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if s.startswith("["):
                section = s.strip("[]").strip()
                continue
            m = re.match(r'name\s*=\s*"([^"]+)"', s)
            if m and section in ("package", "lib"):
                names[section] = m.group(1)
    name = names.get("lib") or names.get("package")
    return name.replace("-", "_") if name else None


class Crate:
    def __init__(self, cid, name, kind, root_file, is_lib):
        self.cid = cid  # unique id, e.g. "sable" or "bin:sable" or "bin:foo"
        self.name = name  # the name other crates use (libraries only)
        self.kind = kind
        self.root_file = root_file
        self.is_lib = is_lib


def discover(root):
    """All .rs files (by path relative to root) and the crates whose roots exist."""
    src_dirs = []
    if os.path.isdir(os.path.join(root, "src")):
        src_dirs.append(("", "src"))
    cdir = os.path.join(root, "crates")
    if os.path.isdir(cdir):
        for d in sorted(os.listdir(cdir)):
            if os.path.isdir(os.path.join(cdir, d, "src")):
                src_dirs.append((os.path.join("crates", d), os.path.join("crates", d, "src")))
    files = []
    crates = []
    for pkg_dir, sdir in src_dirs:
        for dp, dns, fns in os.walk(os.path.join(root, sdir)):
            dns.sort()
            for fn in sorted(fns):
                if fn.endswith(".rs"):
                    files.append(os.path.relpath(os.path.join(dp, fn), root).replace(os.sep, "/"))
        pkg = read_package_name(os.path.join(root, pkg_dir, "Cargo.toml")) or os.path.basename(
            pkg_dir or root
        )
        lib = f"{sdir}/lib.rs"
        if os.path.exists(os.path.join(root, lib)):
            crates.append(Crate(pkg, pkg, "lib", lib, True))
        main = f"{sdir}/main.rs"
        if os.path.exists(os.path.join(root, main)):
            crates.append(Crate(f"bin:{pkg}", None, "bin", main, False))
        bdir = os.path.join(root, sdir, "bin")
        if os.path.isdir(bdir):
            for e in sorted(os.listdir(bdir)):
                p = os.path.join(bdir, e)
                if e.endswith(".rs") and os.path.isfile(p):
                    crates.append(Crate(f"bin:{e[:-3]}", None, "bin", f"{sdir}/bin/{e}", False))
                elif os.path.isfile(os.path.join(p, "main.rs")):
                    crates.append(Crate(f"bin:{e}", None, "bin", f"{sdir}/bin/{e}/main.rs", False))
    return files, crates


def child_dir(rel):
    """The directory in which the `mod x;` declarations of file rel look for x.rs / x/mod.rs."""
    d, base = os.path.split(rel)
    if base in ("mod.rs", "lib.rs", "main.rs"):
        return d
    return os.path.join(d, base[:-3])  # src/a/b.rs -> src/a/b/ (and src/bin/x.rs -> src/bin/x/)


class Tree:
    """The module tree of all crates: (crate id, path tuple) -> file; inline modules too."""

    def __init__(self, root, files, crates):
        self.root = root
        self.files = {rel: SourceFile(root, rel) for rel in files}
        self.crates = {c.cid: c for c in crates}
        self.lib_names = {c.name: c.cid for c in crates if c.is_lib}
        self.modules = {}  # (cid, path) -> rel
        self.children = defaultdict(set)  # (cid, path) -> {child names}
        # module re-exports: (cid, path) -> the (cid, path) of the module a `pub use` names there
        self.reexports = {}
        self.notes = []
        for c in crates:
            self.walk(c.cid, (), c.root_file, False)
        for rel, f in self.files.items():
            if f.crate is None:
                f.orphan = True
                f.crate, f.modpath = self.guess(rel)
                self.notes.append(f"{rel}: not reached by any `mod` declaration (orphan)")
                self.register(f.crate, f.modpath, rel)
        for rel, f in self.files.items():
            if f.whole_file_test:
                f.test_only = True

    def guess(self, rel):
        parts = rel.split("/")
        k = parts.index("src")
        pkg_dir = "/".join(parts[:k])
        cid = None
        for c in self.crates.values():
            if c.is_lib and c.root_file == "/".join(parts[: k + 1]) + "/lib.rs":
                cid = c.cid
        cid = cid or (read_package_name(os.path.join(self.root, pkg_dir, "Cargo.toml")) or "?")
        p = parts[k + 1 :]
        p[-1] = p[-1][:-3]
        if p[-1] == "mod":
            p = p[:-1]
        return cid, tuple(p)

    def register(self, cid, path, rel):
        self.modules.setdefault((cid, path), rel)
        if path:
            self.children[(cid, path[:-1])].add(path[-1])

    def walk(self, cid, path, rel, test_only):
        f = self.files.get(rel)
        if f is None or f.crate is not None:
            return
        f.crate, f.modpath, f.test_only = cid, path, test_only
        self.register(cid, path, rel)
        for a, b, name in f.mods:
            inner = tuple(nesting_at(a, f.mods)) + (name,)
            self.register(cid, path + inner, rel)
        for m in RE_MOD_DECL.finditer(f.code):
            name = m.group(1)
            nest = tuple(nesting_at(m.start(), f.mods))
            t = test_only or in_regions(m.start(), f.tests)
            target = None
            # a #[path] attribute just before the declaration (read from the source text)
            before = f.text[max(0, m.start() - 300) : m.start()]
            pm = list(RE_PATH_ATTR.finditer(before))
            if pm:
                tail = before[pm[-1].end() :]
                if re.fullmatch(r"(\s*(#\s*\[[^\]]*\]\s*)*(pub(\s*\([^)]*\))?\s*)?)", tail):
                    target = os.path.normpath(os.path.join(os.path.dirname(rel), pm[-1].group(1)))
            if target is None:
                d = os.path.join(child_dir(rel), *nest)
                for cand in (os.path.join(d, name + ".rs"), os.path.join(d, name, "mod.rs")):
                    if cand.replace(os.sep, "/") in self.files:
                        target = cand
                        break
            if target is None:
                self.notes.append(f"{rel}: `mod {name};` has no file")
                continue
            self.walk(cid, path + nest + (name,), target.replace(os.sep, "/"), t)

    def canon(self, cid, path):
        """(cid, path) with its module prefix followed through module re-exports (`pub use
        sable_core::error;` in src/lib.rs makes (sable, error, Diag) (sable_core, error, Diag))."""
        path = tuple(path)
        for _hop in range(16):  # a re-export of a re-export..., and no endless loop
            for k in range(1, len(path) + 1):
                key = (cid, path[:k])
                if key in self.modules:
                    continue
                if key in self.reexports:
                    tcid, tpath = self.reexports[key]
                    cid, path = tcid, tuple(tpath) + path[k:]
                    break
                return cid, path
            else:
                return cid, path
        return cid, path

    def file_of(self, cid, path):
        """The file of the deepest existing module named by the absolute path (cid, path)."""
        cid, path = self.canon(cid, path)
        best = self.modules.get((cid, ()))
        for k in range(1, len(path) + 1):
            r = self.modules.get((cid, tuple(path[:k])))
            if r is None:
                break
            best = r
        return best

    def is_module(self, cid, path):
        return self.canon(cid, path) in self.modules


# ----------------------------------------------------------------------------------------------
# Use trees and paths.

RE_USE = re.compile(r"use(?<![\w$]use)\s")
RE_TOKEN = re.compile(r"\s*(::|[{},;*]|\$?(?:r#)?[A-Za-z_]\w*|.)", re.S)


def parse_use(code, i):
    """Parse the use tree that starts after `use ` at offset i. Returns (leaves, end) where each
    leaf is (segments, alias) with alias None for `x` (name = last segment), "*" for a glob and
    "_" for `as _`; `self` leaves are folded into their prefix with the prefix's last name."""
    toks = []
    n = len(code)
    j = i
    while j < n:
        m = RE_TOKEN.match(code, j)
        if not m:
            break
        t = m.group(1)
        j = m.end()
        if t == ";":
            break
        if t.strip() == "":
            continue
        toks.append(t)
    leaves = []
    pos = 0

    def tree(prefix):
        nonlocal pos
        segs = list(prefix)
        if pos < len(toks) and toks[pos] == "::":
            segs.append("::")  # a leading :: (an extern crate path)
            pos += 1
        while pos < len(toks):
            t = toks[pos]
            if t == "{":
                pos += 1
                while pos < len(toks) and toks[pos] != "}":
                    tree(segs)
                    if pos < len(toks) and toks[pos] == ",":
                        pos += 1
                pos += 1
                return
            if t == "*":
                pos += 1
                leaves.append((segs, "*"))
                return
            if re.match(r"\$?(?:r#)?[A-Za-z_]\w*$", t):
                pos += 1
                if not (t == "self" and segs):  # `a::{self}` names a itself
                    segs.append(t.replace("r#", ""))
                if pos < len(toks) and toks[pos] == "::":
                    pos += 1
                    continue
                alias = None
                if pos + 1 < len(toks) and toks[pos] == "as":
                    alias = toks[pos + 1]
                    pos += 2
                leaves.append((segs, alias))
                return
            # anything else ends this branch
            pos += 1
            return

    while pos < len(toks):
        before = pos
        tree([])
        if pos < len(toks) and toks[pos] == ",":
            pos += 1
        if pos == before:
            pos += 1
    return leaves, j


RE_PATH = re.compile(r"(::\s*)?(\$?[A-Za-z_]\w*(?:\s*::\s*(?:[A-Za-z_]\w*|<))+)")
RE_COLONS = re.compile(r"::")


def code_paths(code):
    """The paths `a::b::c` (and `::a::b`) in stripped code: (offset, match of RE_PATH). Found
    from each `::` back to the head of its path, which is faster than trying RE_PATH at every
    identifier."""
    last_end = -1
    for c in RE_COLONS.finditer(code):
        k = c.start()
        if k < last_end:
            continue  # inside the path just found
        j = k
        while j > 0 and code[j - 1] in " \t\n\r":
            j -= 1
        h = j
        while h > 0 and (code[h - 1].isalnum() or code[h - 1] == "_"):
            h -= 1
        if h > 0 and code[h - 1] == "$":
            h -= 1
        if h < j and code[h].isdigit():
            continue
        # what comes before the head
        b = h
        while b > 0 and code[b - 1] in " \t\n\r":
            b -= 1
        prev = code[b - 1] if b > 0 else ""
        if h == j:
            # no identifier before `::`: a leading `::` (extern path) unless after `>` (a
            # qualified path `<T as Trait>::f` or `Vec::<T>::new`) or another `:`
            if prev in (">", ":") or (prev and (prev.isalnum() or prev == "_")):
                continue
            m = RE_PATH.match(code, k)
        else:
            if prev in (".", "'") or code.startswith("::", b - 2) and b >= 2:
                continue
            m = RE_PATH.match(code, h)
        if m:
            last_end = m.end()
            yield m.start(), m


RE_PUB_BEFORE = re.compile(r"pub(\s*\([^)]*\))?\s*$")


def use_items(f):
    """The `use` items of file f: [(start, end, leaves, in test code, is `pub use`)]."""
    code = f.code
    uses = []
    for m in RE_USE.finditer(code):
        if uses and m.start() < uses[-1][1]:
            continue
        if m.start() > 0 and code[m.start() - 1] in "$:.":
            continue
        leaves, end = parse_use(code, m.end())
        is_pub = bool(RE_PUB_BEFORE.search(code[max(0, m.start() - 40) : m.start()]))
        uses.append((m.start(), end, leaves, in_regions(m.start(), f.tests), is_pub))
    return uses


class Resolver:
    def __init__(self, tree):
        self.tree = tree

    def start(self, f, seg0, modpath, aliases, globs):
        """Resolve the first segment of a path in file f (at module modpath). Returns
        (cid, path tuple, consumed) or None for a path outside the workspace."""
        tree = self.tree
        cid = f.crate
        if seg0 in ("crate", "$crate"):
            return cid, (), 1
        if seg0 == "self":
            return cid, modpath, 1
        if seg0 == "super":
            return cid, modpath, 0  # the caller walks the supers
        if seg0 in tree.children.get((cid, modpath), ()):
            return cid, modpath + (seg0,), 1
        if seg0 in aliases:
            acid, apath = aliases[seg0]
            return acid, apath, 1
        for gcid, gpath in globs:
            if seg0 in tree.children.get((gcid, gpath), ()):
                return gcid, gpath + (seg0,), 1
        if seg0 in tree.lib_names and tree.lib_names[seg0] != cid:
            return tree.lib_names[seg0], (), 1
        return None

    def absolute(self, f, segs, modpath, aliases, globs):
        """(cid, absolute path) of segs as written in f at module modpath, or None."""
        if not segs:
            return None
        if segs[0] == "::":
            if len(segs) > 1 and segs[1] in self.tree.lib_names:
                return self.tree.lib_names[segs[1]], tuple(segs[2:])
            return None
        s = self.start(f, segs[0], modpath, aliases, globs)
        if s is None:
            return None
        cid, path, k = s
        if segs[0] == "super":
            path = modpath
            while k < len(segs) and segs[k] == "super":
                path = path[:-1]
                k += 1
        return self.tree.canon(cid, tuple(path) + tuple(x for x in segs[k:] if x not in ("self",)))


def module_at(f, pos):
    return tuple(f.modpath) + tuple(nesting_at(pos, f.mods))


class Graph:
    def __init__(self, tree):
        self.tree = tree
        self.res = Resolver(tree)
        self.edges = defaultdict(set)  # non-test: rel -> {rel}
        self.test_edges = defaultdict(set)  # edges seen in test code
        self.refs = defaultdict(list)  # (a, b) -> [line] for non-test edges
        self.uses = {rel: use_items(f) for rel, f in tree.files.items()}
        self.find_reexports()
        for rel in sorted(tree.files):
            self.scan(tree.files[rel])

    def find_reexports(self):
        """Record every `pub use` (outside test code) that names a whole module, e.g.
        `pub use sable_core::{error, threads};`, `pub use sable_analysis as analyze;`: the name
        becomes a child module of the module holding the `use`, standing for the module it names
        (Tree.reexports). A few rounds, for re-exports of re-exports."""
        tree = self.tree
        for _round in range(4):
            added = False
            for rel in sorted(tree.files):
                f = tree.files[rel]
                if f.test_only:
                    continue
                for start, end, leaves, is_test, is_pub in self.uses[rel]:
                    if not is_pub or is_test:
                        continue
                    mp = module_at(f, start)
                    for segs, alias in leaves:
                        if alias in ("*", "_"):
                            continue
                        r = self.res.absolute(f, segs, mp, {}, [])
                        if r is None or not tree.is_module(*r):
                            continue
                        name = alias or (r[1][-1] if r[1] else segs[-1])
                        key = (f.crate, mp + (name,))
                        if key in tree.modules or tree.reexports.get(key) == r:
                            continue
                        tree.reexports[key] = r
                        tree.children[(f.crate, mp)].add(name)
                        added = True
            if not added:
                break

    def add(self, f, target, pos, is_test):
        if target is None or target == f.rel:
            return
        if is_test or f.test_only:
            self.test_edges[f.rel].add(target)
        else:
            self.edges[f.rel].add(target)
            self.refs[(f.rel, target)].append(f.code.count("\n", 0, pos) + 1)

    def scan(self, f):
        tree = self.tree
        code = f.code
        uses = [u[:4] for u in self.uses[f.rel]]  # (start, end, leaves, is_test)
        is_pub_use = {u[0]: u[4] for u in self.uses[f.rel]}
        # aliases: the names each `use` brings in, resolved to absolute paths; the uses of a
        # test region apply to test code only
        scopes = {False: ({}, []), True: ({}, [])}
        module_aliases = {}  # name -> (use pos, cid, path, in test code)
        pending = []
        for start, end, leaves, is_test in uses:
            for segs, alias in leaves:
                pending.append((start, segs, alias, is_test))
        for _round in range(3):
            left = []
            for start, segs, alias, is_test in pending:
                mp = module_at(f, start)
                scope_sets = [True] if is_test else [False, True]
                al, gl = scopes[is_test]
                r = self.res.absolute(f, segs, mp, al, gl)
                if r is None:
                    left.append((start, segs, alias, is_test))
                    continue
                cid, path = r
                name = alias if alias not in (None, "*") else (path[-1] if path else None)
                if alias == "*":
                    for s in scope_sets:
                        scopes[s][1].append((cid, path))
                    self.add(f, tree.file_of(cid, path), start, is_test)
                    continue
                if name and name != "_":
                    for s in scope_sets:
                        scopes[s][0][name] = (cid, path)
                if tree.is_module(cid, path) and is_pub_use[start] and not is_test:
                    pass  # a module re-export (find_reexports): like `mod x;`, not an edge
                elif tree.is_module(cid, path) and not is_pub_use[start] and name and name != "_":
                    module_aliases.setdefault(name, (start, cid, path, is_test))
                else:
                    self.add(f, tree.file_of(cid, path), start, is_test)
            if len(left) == len(pending):
                break
            pending = left
        # paths in code (outside the use items)
        used_module_alias = set()
        spans = sorted((a, b) for a, b, _, _ in uses)
        starts = [a for a, _ in spans]
        for pos, m in code_paths(code):
            k = bisect.bisect_right(starts, pos) - 1
            if k >= 0 and spans[k][0] <= pos < spans[k][1]:
                continue
            if m.group(1):  # ::extern_crate::...
                segs = ["::"] + [s.strip() for s in m.group(2).split("::")]
            else:
                segs = [s.strip() for s in m.group(2).split("::")]
            segs = [s for s in segs if s and s != "<"]
            is_test = in_regions(pos, f.tests)
            al, gl = scopes[is_test]
            r = self.res.absolute(f, segs, module_at(f, pos), al, gl)
            if r is None:
                continue
            if segs[0] in module_aliases and (is_test or not module_aliases[segs[0]][3]):
                used_module_alias.add(segs[0])
            self.add(f, tree.file_of(*r), pos, is_test)
        # a module imported by name but never used through that name: an edge all the same
        for name, (start, cid, path, t) in module_aliases.items():
            if name not in used_module_alias:
                self.add(f, tree.file_of(cid, path), start, t)


# ----------------------------------------------------------------------------------------------
# Strongly connected components (Tarjan, iterative).


def tarjan(nodes, edges):
    index = {}
    low = {}
    on_stack = set()
    stack = []
    sccs = []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(sorted(edges.get(root, ()))))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            pushed = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                    pushed = True
                    break
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
            if pushed:
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                sccs.append(sorted(comp))
    return sccs


# ----------------------------------------------------------------------------------------------
# Layers.


def glob_regex(pat):
    """A path glob: ** matches any number of directories (or none), * and ? stay within one."""
    out = ""
    i = 0
    while i < len(pat):
        if pat.startswith("**/", i):
            out += "(?:.*/)?"
            i += 3
        elif pat.startswith("**", i):
            out += ".*"
            i += 2
        elif pat[i] == "*":
            out += "[^/]*"
            i += 1
        elif pat[i] == "?":
            out += "[^/]"
            i += 1
        else:
            out += re.escape(pat[i])
            i += 1
    return re.compile(out + r"\Z")


class Layers:
    def __init__(self, path):
        self.path = path
        self.names = []
        self.allowed = {}  # name -> set of names it may import (itself included)
        self.globs = []  # (layer, pattern, regex, exact)
        self.errors = []
        cur = None
        with open(path, encoding="utf-8") as fh:
            for no, raw in enumerate(fh, 1):
                line = re.sub(r"(^|\s)#.*", "", raw.rstrip("\n"))
                if not line.strip():
                    continue
                if line[0].isspace():
                    if cur is None:
                        self.errors.append(f"{path}:{no}: a continuation line before any layer")
                        continue
                    self.add_globs(cur, line.split())
                    continue
                m = re.match(r"\s*([\w.-]+)\s*(?:->\s*([^:]*))?:(.*)$", line)
                if not m:
                    self.errors.append(f"{path}:{no}: expected `name [-> a,b]: globs`")
                    continue
                cur = m.group(1)
                if cur in self.allowed:
                    self.errors.append(f"{path}:{no}: layer {cur} defined twice")
                if m.group(2) is not None:
                    allowed = {x.strip() for x in m.group(2).replace(",", " ").split() if x.strip()}
                else:
                    allowed = set(self.names)
                allowed.add(cur)
                self.allowed[cur] = allowed
                self.names.append(cur)
                self.add_globs(cur, m.group(3).split())
        for name, al in self.allowed.items():
            for a in al:
                if a not in self.allowed:
                    self.errors.append(f"{path}: layer {name} may import unknown layer {a}")
        self.rank = {n: i for i, n in enumerate(self.names)}

    def add_globs(self, layer, pats):
        for p in pats:
            exact = not any(ch in p for ch in "*?[")
            self.globs.append((layer, p, glob_regex(p), exact))

    def layer_of(self, rel):
        """An exact path anywhere in the file wins; otherwise the first matching glob."""
        for layer, p, rx, exact in self.globs:
            if exact and p == rel:
                return layer
        for layer, p, rx, exact in self.globs:
            if not exact and rx.match(rel):
                return layer
        return None

    def unused_patterns(self, files):
        res = []
        for layer, p, rx, exact in self.globs:
            if not any(rx.match(f) for f in files):
                res.append(f"{layer}: {p}")
        return res


# ----------------------------------------------------------------------------------------------
# Grep-level counts.

RE_PUB_ITEM = re.compile(
    r"pub(?<![\w$]pub)(\s*\(\s*(crate|super|self|in\b[^)]*)\s*\))?\s+"
    r"(?:(?:default|const|async|unsafe|extern(?:\s*\"[^\"]*\")?)\s+)*"
    r"(fn|struct|enum|trait|type|const|static|mod|use|union|macro)\b"
)
RE_PUB_FIELD = re.compile(r"pub(?<![\w$]pub)(\s*\(\s*(crate|super|self|in\b[^)]*)\s*\))?\s+(?:r#)?[a-z_]\w*\s*:(?!:)")
RE_FN = re.compile(r"fn(?<![\w$]fn)\s+(?:r#)?([A-Za-z_]\w*)\s*")
RE_SIM_PARAM = re.compile(
    r"(?:^|,|\()\s*(?:mut\s+)?([A-Za-z_]\w*)\s*:\s*&\s*(?:'\w+\s+)?(mut\s+)?"
    r"(?:(?:crate|sable)::)?(?:sim::)?Sim\b(?!\s*<)"
)


def fn_params(code, m):
    """The parameter text of the fn whose name regex matched at m (generics skipped)."""
    i = m.end()
    n = len(code)
    if i < n and code[i] == "<":
        depth = 0
        while i < n:
            if code[i] == "<":
                depth += 1
            elif code[i] == ">" and code[i - 1] != "-":
                depth -= 1
                if depth == 0:
                    i += 1
                    break
            i += 1
        i = skip_ws(code, i)
    if i < n and code[i] == "(":
        return code[i + 1 : match_close(code, i, "(", ")") - 1]
    return None


def counts(tree):
    kinds = {}
    for enum, home in (("FixKind", "src/fix/"), ("ComputeKind", "src/compute/")):
        rx = re.compile(enum + r"(?<![\w$]" + enum + r")\s*::\s*[A-Z]\w*")
        hits = {}
        for rel, f in sorted(tree.files.items()):
            if f.test_only:
                continue
            k = len(rx.findall(f.main_code))
            if k:
                hits[rel] = k
        outside = {r: k for r, k in hits.items() if not r.startswith(home)}
        kinds[enum] = {"home": home, "files": hits, "outside": outside}

    pub = defaultdict(int)
    pub_fields = defaultdict(int)
    sim_fns = {"&Sim": 0, "&mut Sim": 0, "named_sim": 0, "files": defaultdict(int)}
    for rel, f in tree.files.items():
        if f.test_only:
            continue
        c = f.main_code
        for m in RE_PUB_ITEM.finditer(c):
            vis = "pub" if not m.group(1) else f"pub({m.group(2).split()[0]})"
            pub[vis] += 1
        for m in RE_PUB_FIELD.finditer(c):
            vis = "pub" if not m.group(1) else f"pub({m.group(2).split()[0]})"
            pub_fields[vis] += 1
        for m in RE_FN.finditer(c):
            params = fn_params(c, m)
            if params is None:
                continue
            found = list(RE_SIM_PARAM.finditer(params))
            if not found:
                continue
            if any(x.group(2) for x in found):
                sim_fns["&mut Sim"] += 1
            else:
                sim_fns["&Sim"] += 1
            if any(x.group(1) == "sim" for x in found):
                sim_fns["named_sim"] += 1
            sim_fns["files"][rel] += 1

    sim = None
    for rel in ("src/sim.rs",):
        f = tree.files.get(rel)
        if not f:
            continue
        m = re.search(r"pub(?<![\w$]pub)\s+struct\s+Sim\s*\{", f.code)
        if m:
            body = f.code[m.end() : match_close(f.code, m.end() - 1) - 1]
            fields = []
            depth = 0
            cur = ""
            for ch in body:
                if ch in "([{<":
                    depth += 1
                elif ch in ")]}>":
                    depth -= 1
                if ch == "," and depth == 0:
                    fields.append(cur)
                    cur = ""
                else:
                    cur += ch
            fields.append(cur)
            total = pubs = 0
            names = []
            for fl in fields:
                fl = re.sub(r"#\s*\[[^\]]*\]", "", fl).strip()
                mm = re.match(r"(pub(?:\s*\([^)]*\))?\s+)?(?:r#)?([a-z_]\w*)\s*:", fl)
                if not mm:
                    continue
                total += 1
                if mm.group(1) and mm.group(1).strip() == "pub":
                    pubs += 1
                    names.append(mm.group(2))
            sim = {"fields": total, "pub_fields": pubs, "pub_field_names": names}
    return kinds, dict(pub), dict(pub_fields), sim_fns, sim


# ----------------------------------------------------------------------------------------------
# Putting it together.


def analyse(root, layers_path, max_cycle):
    files, crates = discover(root)
    tree = Tree(root, files, crates)
    graph = Graph(tree)
    graph_files = sorted(r for r, f in tree.files.items() if not f.test_only)
    edges = {a: {b for b in bs if b in graph_files} for a, bs in graph.edges.items()}
    nedges = sum(len(v) for v in edges.values())
    test_only_edges = sorted(
        (a, b) for a, bs in graph.test_edges.items() for b in bs if b not in edges.get(a, ())
    )
    sccs = [c for c in tarjan(graph_files, edges) if len(c) > 1]
    sccs.sort(key=lambda c: (-len(c), c))

    layers = Layers(layers_path)
    layer_of = {r: layers.layer_of(r) for r in graph_files}
    unassigned = sorted(r for r, l in layer_of.items() if l is None)
    disallowed = defaultdict(list)  # (from, to) -> [(a, b)]
    upward = 0
    sideways = 0
    for a in sorted(edges):
        for b in sorted(edges[a]):
            la, lb = layer_of.get(a), layer_of.get(b)
            if la is None or lb is None or lb in layers.allowed[la]:
                continue
            disallowed[(la, lb)].append((a, b))
            if layers.rank[lb] > layers.rank[la]:
                upward += 1
            else:
                sideways += 1
    ndis = upward + sideways

    kinds, pub, pub_fields, sim_fns, sim = counts(tree)
    by_lines = sorted(tree.files.values(), key=lambda f: (-f.lines, f.rel))

    fan_in = defaultdict(int)
    for a, bs in edges.items():
        for b in bs:
            fan_in[b] += 1

    data = {
        "files": len(graph_files),
        "files_test_only": len(tree.files) - len(graph_files),
        "lines": sum(tree.files[r].lines for r in graph_files),
        "edges": nedges,
        "edges_test_only": len(test_only_edges),
        "sccs": [len(c) for c in sccs],
        "largest_scc": len(sccs[0]) if sccs else 1,
        "largest_scc_files": sccs[0] if sccs else [],
        "files_in_cycles": sum(len(c) for c in sccs),
        "disallowed_edges": ndis,
        "upward_edges": upward,
        "sideways_edges": sideways,
        "disallowed_by_layers": {f"{a} -> {b}": len(v) for (a, b), v in sorted(
            disallowed.items(), key=lambda kv: (layers.rank[kv[0][0]], layers.rank[kv[0][1]]))},
        "unassigned_files": unassigned,
        "layer_files": {n: sum(1 for l in layer_of.values() if l == n) for n in layers.names},
        "top_files_by_lines": [[f.rel, f.lines] for f in by_lines[:5]],
        "kind_files": {
            k: {
                "outside_" + v["home"].rstrip("/"): sorted(v["outside"]),
                "outside_count": len(v["outside"]),
                "all_count": len(v["files"]),
            }
            for k, v in kinds.items()
        },
        "pub_items": pub,
        "pub_fields": pub_fields,
        "fns_taking_sim": {"total": sim_fns["&Sim"] + sim_fns["&mut Sim"], "&Sim": sim_fns["&Sim"],
                           "&mut Sim": sim_fns["&mut Sim"], "param_named_sim": sim_fns["named_sim"]},
        "sim_struct": sim,
    }
    ctx = {
        "tree": tree, "graph": graph, "edges": edges, "sccs": sccs, "layers": layers,
        "layer_of": layer_of, "disallowed": disallowed, "kinds": kinds, "sim_fns": sim_fns,
        "test_only_edges": test_only_edges, "fan_in": fan_in, "by_lines": by_lines,
        "max_cycle": max_cycle,
    }
    return data, ctx


RATCHET = ["disallowed_edges", "upward_edges", "largest_scc", "files_in_cycles", "unassigned_files"]


def ratchet_numbers(data):
    return {k: (len(data[k]) if isinstance(data[k], list) else data[k]) for k in RATCHET}


def disallowed_list(ctx):
    """The disallowed edges as "layer -> layer: a -> b" strings."""
    return [f"{la} -> {lb}: {a} -> {b}" for (la, lb), pairs in sorted(ctx["disallowed"].items())
            for a, b in pairs]


def report(data, ctx, show_edges):
    tree, layers, layer_of = ctx["tree"], ctx["layers"], ctx["layer_of"]
    out = []
    p = out.append
    p(f"files: {data['files']} ({data['lines']} lines)"
      + (f", plus {data['files_test_only']} test-only" if data["files_test_only"] else ""))
    p(f"edges (file -> file, outside #[cfg(test)]): {data['edges']}; "
      f"edges only in test code: {data['edges_test_only']}")
    for n in tree.notes:
        p(f"  note: {n}")
    p("")
    sccs = ctx["sccs"]
    p(f"cycles (strongly connected components of more than one file): {len(sccs)}, "
      f"{data['files_in_cycles']} files in all")
    p("  sizes: " + (", ".join(str(len(c)) for c in sccs) or "none"))
    for k, c in enumerate(sccs):
        if k == 0:
            p(f"  largest ({len(c)} files):")
            for r in c:
                p(f"    {r}")
        elif k < 6:
            p(f"  {len(c)} files: " + " ".join(c))
    p("")
    p("largest files:")
    for r, n in data["top_files_by_lines"]:
        p(f"  {n:6d}  {r}")
    p("")
    p(f"layers ({os.path.relpath(layers.path, tree.root)}):")
    for n in layers.names:
        al = sorted(layers.allowed[n] - {n}, key=lambda x: layers.rank.get(x, 0))
        p(f"  {n:10s} {data['layer_files'][n]:3d} files; may import: {', '.join(al) or '-'}")
    for e in layers.errors:
        p(f"  error: {e}")
    for u in layers.unused_patterns(list(tree.files)):
        p(f"  pattern matching no file: {u}")
    if data["unassigned_files"]:
        p(f"  unassigned files ({len(data['unassigned_files'])}): " + " ".join(data["unassigned_files"]))
    else:
        p("  unassigned files: none")
    p("")
    p(f"disallowed imports (distinct file -> file edges): {data['disallowed_edges']} "
      f"(upward {data['upward_edges']}, sideways {data['sideways_edges']})")
    refs = ctx["graph"].refs
    for (la, lb), pairs in sorted(ctx["disallowed"].items(),
                                  key=lambda kv: (layers.rank[kv[0][0]], layers.rank[kv[0][1]])):
        kind = "upward" if layers.rank[lb] > layers.rank[la] else "sideways"
        p(f"  {la} -> {lb} ({kind}): {len(pairs)}")
        for a, b in pairs:
            lines = sorted(set(refs[(a, b)]))
            more = f" (+{len(lines) - 3})" if len(lines) > 3 else ""
            p(f"    {a} -> {b}   lines {','.join(map(str, lines[:3]))}{more}")
    p("")
    p("files touched to add a style (files naming a concrete variant, outside the style's home):")
    for k, v in ctx["kinds"].items():
        p(f"  {k}::<Variant>: {len(v['outside'])} files outside {v['home']} "
          f"({len(v['files'])} in all)")
        for r, n in sorted(v["outside"].items()):
            p(f"    {n:4d}  {r}")
    p("")
    pi, pf = data["pub_items"], data["pub_fields"]
    p("visibility (outside #[cfg(test)]): items " + ", ".join(f"{k} {v}" for k, v in sorted(pi.items()))
      + "; fields " + (", ".join(f"{k} {v}" for k, v in sorted(pf.items())) or "none"))
    s = data["fns_taking_sim"]
    p(f"fns taking a Sim parameter: {s['total']} (&mut Sim {s['&mut Sim']}, &Sim {s['&Sim']}; "
      f"named `sim`: {s['param_named_sim']}) in {len(ctx['sim_fns']['files'])} files")
    top = sorted(ctx["sim_fns"]["files"].items(), key=lambda kv: -kv[1])[:8]
    p("  most: " + ", ".join(f"{r} {n}" for r, n in top))
    if data["sim_struct"]:
        ss = data["sim_struct"]
        p(f"pub struct Sim (src/sim.rs): {ss['fields']} fields, {ss['pub_fields']} pub")
    p("")
    fan_in = ctx["fan_in"]
    p("most imported files (fan-in): " + ", ".join(
        f"{r} {n}" for r, n in sorted(fan_in.items(), key=lambda kv: (-kv[1], kv[0]))[:8]))
    fan_out = sorted(ctx["edges"].items(), key=lambda kv: (-len(kv[1]), kv[0]))[:8]
    p("most importing files (fan-out): " + ", ".join(f"{r} {len(b)}" for r, b in fan_out))
    if show_edges:
        p("")
        p("edges:")
        for a in sorted(ctx["edges"]):
            for b in sorted(ctx["edges"][a]):
                p(f"  {a} [{layer_of.get(a)}] -> {b} [{layer_of.get(b)}]")
        if ctx["test_only_edges"]:
            p("edges only in test code:")
            for a, b in ctx["test_only_edges"]:
                p(f"  {a} -> {b}")
    return "\n".join(out)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=os.path.dirname(here))
    ap.add_argument("--layers", default=None)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--max-cycle", type=int, default=5)
    ap.add_argument("--baseline", metavar="FILE")
    ap.add_argument("--write-baseline", metavar="FILE")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--edges", action="store_true")
    a = ap.parse_args()
    layers_path = a.layers or os.path.join(a.root, "scripts", "layers.txt")
    data, ctx = analyse(a.root, layers_path, a.max_cycle)

    if a.json:
        print(json.dumps(data, indent=2))
    else:
        print(report(data, ctx, a.edges))

    status = 0
    msgs = []
    if ctx["layers"].errors:
        msgs.append("the layer map has errors")
        status = 2
    if a.check:
        if data["disallowed_edges"]:
            msgs.append(f"check: {data['disallowed_edges']} disallowed imports")
            status = max(status, 1)
        if data["largest_scc"] > a.max_cycle:
            msgs.append(f"check: a cycle of {data['largest_scc']} files (more than --max-cycle {a.max_cycle})")
            status = max(status, 1)
        if data["unassigned_files"]:
            msgs.append(f"check: {len(data['unassigned_files'])} files in no layer")
            status = max(status, 1)
    if a.baseline:
        with open(a.baseline, encoding="utf-8") as f:
            rec = json.load(f)
        base = rec["ratchet"]
        now = ratchet_numbers(data)
        worse = [k for k in RATCHET if k in base and now[k] > base[k]]
        better = [k for k in RATCHET if k in base and now[k] < base[k]]
        for k in worse:
            msgs.append(f"baseline: {k} got worse: {base[k]} -> {now[k]}")
        for k in better:
            msgs.append(f"baseline: {k} improved: {base[k]} -> {now[k]} "
                        f"(record it: scripts/layers.py --write-baseline {a.baseline})")
        known = set(rec.get("info", {}).get("disallowed", []))
        if known:
            # not a failure by itself (the counts are the ratchet), but worth seeing
            for e in disallowed_list(ctx):
                if e not in known:
                    msgs.append(f"baseline: a disallowed import not in the baseline: {e}")
        if worse:
            status = max(status, 1)
        else:
            msgs.append("baseline: no ratchet number got worse")
    if a.write_baseline:
        rec = {
            "comment": "written by scripts/layers.py --write-baseline; --baseline fails if a "
                       "ratchet number grows",
            "ratchet": ratchet_numbers(data),
            "info": dict(
                {k: data[k] for k in ("files", "lines", "edges", "sccs", "largest_scc_files",
                                      "disallowed_by_layers", "top_files_by_lines")},
                disallowed=disallowed_list(ctx),
            ),
        }
        with open(a.write_baseline, "w", encoding="utf-8") as f:
            json.dump(rec, f, indent=2)
            f.write("\n")
        msgs.append(f"wrote {a.write_baseline}")
    for m in msgs:
        print(m, file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
