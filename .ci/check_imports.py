#!/usr/bin/env python3
"""No two Rust modules import each other in a circle, and no source file is longer than 700 lines
before its tests (but the few in LONG_FILES, which may only shrink).

The graph: one node per module file (`src/ui/state.rs` is `crate::ui::state`); an edge from a file
to every module it names in a `use` or a path (`crate::a::b`, `super::x`, `self::y`), resolved to
the longest module path that exists. A module and its own submodules count as one unit (a
`mod.rs` that re-exports its children, a child that uses its parent's types): the edges between
an ancestor and its descendant are left out. A strongly connected component of more than one file
is a circle: siblings or cousins that import each other. Also: no `Result<_, String>` in the Rust
sources (an error keeps its cause, as a typed error). Run from anywhere: `python3 .ci/check_imports.py` (exit 1 with the circles listed).
"""

import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
CRATES = {"crate": ROOT / "src", "crate_core": ROOT / "crates" / "core" / "src"}
MAX_LINES = 700
# Files allowed to be longer, each with the length it may not exceed: none now (issue #24 split
# the last four by concept). A file that must grow past MAX_LINES is split, not listed.
LONG_FILES: dict = {}


# `Result<T, String>` (and `Result<(), String>`): an error that is only a message.
STRING_ERROR = re.compile(r"Result<[^;{]*,\s*String>")


def modules(src: pathlib.Path) -> dict:
    """Module path (tuple) -> file, for one crate's src folder."""
    out = {}
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] in ("mod", "lib", "main"):
            parts = parts[:-1]
        if parts and parts[0] == "bin":
            continue
        out[tuple(parts)] = f
    return out


def code_before_tests(text: str) -> str:
    i = text.find("#[cfg(test)]")
    return text if i < 0 else text[:i]


PATH = re.compile(r"\b(crate|super|self)((?:::[A-Za-z_][A-Za-z0-9_]*)+)")
GROUP = re.compile(r"\b(crate|super|self)((?:::[A-Za-z_][A-Za-z0-9_]*)*)::\{([^;]*?)\}", re.S)


def edges(mods: dict, alias_core: bool) -> dict:
    graph = {m: set() for m in mods}
    for m, f in mods.items():
        text = code_before_tests(f.read_text())
        # Comments and doc comments name paths that are not imports.
        text = "\n".join(l.split("//")[0] for l in text.splitlines())
        # `self` is this module, `super` its parent (for `a/mod.rs` and `a.rs` alike).
        here = list(m)
        refs = []
        for g in GROUP.finditer(text):
            base = (g.group(1), [p for p in g.group(2).split("::") if p])
            for item in re.split(r",", g.group(3)):
                item = item.strip().split(" as ")[0].strip()
                if not item or item == "self":
                    refs.append(base)
                    continue
                refs.append((base[0], base[1] + [p for p in re.split(r"::", item.split("{")[0]) if p and p != "*"]))
        for p in PATH.finditer(text):
            refs.append((p.group(1), [x for x in p.group(2).split("::") if x]))
        for kind, parts in refs:
            if kind == "crate":
                if alias_core and parts[:1] == ["core"]:
                    continue  # the core crate, re-exported: another crate, no circle possible
                path = parts
            elif kind == "super":
                path = here[:-1] + parts
            else:
                path = here + parts
            # the longest prefix that is a module
            for n in range(len(path), 0, -1):
                t = tuple(path[:n])
                if t in mods:
                    if t != m and not (len(t) < len(m) and m[: len(t)] == t and kind != "crate"):
                        graph[m].add(t)
                    elif t != m and kind == "crate":
                        graph[m].add(t)
                    break
    return graph


def sccs(graph: dict) -> list:
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(comp)

    sys.setrecursionlimit(10000)
    for v in graph:
        if v not in index:
            visit(v)
    return out


def main() -> int:
    bad = 0
    for name, src in CRATES.items():
        mods = modules(src)
        graph = edges(mods, alias_core=(name == "crate"))
        # A parent module that declares its children is not an import of them: drop parent->child.
        for m in graph:
            graph[m] = {t for t in graph[m] if not (len(t) > len(m) and t[: len(m)] == m)}
        for comp in sccs(graph):
            bad += 1
            names = sorted("::".join(c) or "(root)" for c in comp)
            print(f"{src.relative_to(ROOT)}: import circle: {', '.join(names)}")
        for m, f in mods.items():
            n = len(code_before_tests(f.read_text()).splitlines())
            rel = str(f.relative_to(ROOT))
            cap = LONG_FILES.get(rel, MAX_LINES)
            if n > cap:
                print(f"{rel}: {n} lines before its tests (at most {cap})")
                bad += 1
            elif rel in LONG_FILES and n <= MAX_LINES:
                print(f"{rel}: {n} lines now: take it off LONG_FILES in .ci/check_imports.py")
                bad += 1
    # Errors keep their cause: a typed error (thiserror), never a bare message.
    for f in sorted(ROOT.glob("src/**/*.rs")) + sorted(ROOT.glob("crates/*/src/**/*.rs")) + sorted(
        ROOT.glob("python/src/**/*.rs")
    ):
        for k, line in enumerate(f.read_text().splitlines(), 1):
            if STRING_ERROR.search(line) and not line.lstrip().startswith("//"):
                print(f"{f.relative_to(ROOT)}:{k}: a Result with a String error; use a typed error")
                bad += 1
    if bad:
        print(f"{bad} problems", file=sys.stderr)
        return 1
    print(
        f"no import circles; every file within {MAX_LINES} lines before its tests"
        + (f" (but {len(LONG_FILES)} listed in LONG_FILES)" if LONG_FILES else "")
        + "; no Result with a String error"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
