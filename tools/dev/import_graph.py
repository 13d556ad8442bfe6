#!/usr/bin/env python3
"""The import graph of a Python package and its circles.

    python3 tools/dev/import_graph.py [PACKAGE_DIR]     (default: tools/sphfraclib)

prints each circle (a set of modules that import each other round, directly or through
others: a strongly connected component of the graph with more than one module) and their
count; exit code 1 if there is one.  Every import counts, also one inside a function (it is a
circle all the same, only a later one); the package's own __init__ counts as a module.  Used by
tests/python/test_api.py (test_no_import_circles).
"""

import ast
import os
import sys


def _imports(path, module):
    """The modules (dotted names) that the file at path, module `module`, imports anywhere in it."""
    parts = module.split(".")
    is_pkg = path.endswith("__init__.py")
    top = parts[0]
    out = set()
    with open(path) as fh:
        tree = ast.parse(fh.read())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = parts if is_pkg else parts[:-1]
            base = base[:len(base) - (node.level - 1)]
            target = ".".join(base + ([node.module] if node.module else []))
            out.add(target)
            out.update(target + "." + a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == top:
            out.add(node.module)
            out.update(node.module + "." + a.name for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.split(".")[0] == top)
    return out


def module_graph(pkg_dir):
    """{module: set of the package's modules it imports} of the package in pkg_dir."""
    root = os.path.dirname(os.path.abspath(pkg_dir))
    modules = {}
    for d, _, files in os.walk(pkg_dir):
        for f in files:
            if f.endswith(".py"):
                path = os.path.join(d, f)
                name = os.path.relpath(path, root)[:-3].replace(os.sep, ".")
                modules[name[:-len(".__init__")] if name.endswith(".__init__") else name] = path
    graph = {}
    for name, path in modules.items():
        deps = set()
        for t in _imports(path, name):
            while t and t not in modules:        # 'from pkg import name' of a function: the module
                t = t.rpartition(".")[0]
            if t and t != name:
                deps.add(t)
        graph[name] = deps
    return graph


def circles(graph):
    """The circles of graph: its strongly connected components of two or more modules, each a
    sorted list, sorted (Tarjan's algorithm, iterative)."""
    index, low, on_stack, stack, out = {}, {}, set(), [], []
    counter = [0]
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, it = work[-1]
            for m in it:
                if m not in index:
                    index[m] = low[m] = counter[0]
                    counter[0] += 1
                    stack.append(m)
                    on_stack.add(m)
                    work.append((m, iter(sorted(graph.get(m, ())))))
                    break
                if m in on_stack:
                    low[node] = min(low[node], index[m])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    comp = []
                    while True:
                        m = stack.pop()
                        on_stack.discard(m)
                        comp.append(m)
                        if m == node:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return sorted(out)


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    pkg = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(here), "sphfraclib")
    found = circles(module_graph(pkg))
    for c in found:
        print("circle: " + " <-> ".join(c))
    print("%d import circle(s) in %s" % (len(found), pkg))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
