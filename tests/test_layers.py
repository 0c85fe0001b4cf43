"""The package's import graph: no cycle, and no import from a lower layer to a higher one.

Every import of every module of ``pcgau/`` is read with ``ast`` (imports inside functions too),
so an upward import added "lazily" to dodge a cycle is caught as well. The layers, lowest first:

0. core: the defaults, the parameters, the registry (the mechanism only), errors, progress;
1. geometry: meshes, the Laplacian, geodesics, sampling, shapes, correspondences; synthetic shapes;
2. evaluation: the paper's metrics (functions of embeddings and maps, used as criteria by
   ``pcgau_auto`` and ZoomOut's ``auto`` too), the shape metrics' entries, the tables' arithmetic;
3. bases: PC-GAU, LB, the variants;
4. matching: point-wise and functional maps, descriptors, the methods;
5. outputs: artifacts on disk, plots, the figures' entries;
6. front ends: the pipeline, the command line, pyFM interop, the workflow's plan.

``python tests/test_layers.py`` prints the graph, layer by layer.
"""

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "pcgau"
LAYERS = [
    ("core", ["pcgau", "pcgau.errors", "pcgau.progress", "pcgau.defaults", "pcgau.params", "pcgau.registry"]),
    ("geometry", ["pcgau.geometry", "pcgau.synthetic"]),
    ("evaluation", ["pcgau.evaluation"]),
    ("bases", ["pcgau.bases"]),
    ("matching", ["pcgau.matching"]),
    ("outputs", ["pcgau.io", "pcgau.plots", "pcgau.figures"]),
    ("front ends", ["pcgau.pipeline", "pcgau.cli", "pcgau.cliparser", "pcgau.interop", "pcgau.workflow"]),
]


def modules():
    """``{module name: path}`` of every module of the package (a package by its ``__init__``)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def imports(name, path, known):
    """The package's modules that ``name`` imports (a ``from pkg import submodule`` counts as the
    submodule)."""
    tree = ast.parse(path.read_text())
    pkg = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = pkg
            for _ in range(max(node.level - 1, 0)):
                base = base.rsplit(".", 1)[0]
            target = (f"{base}.{node.module}" if node.module else base) if node.level else node.module
            subs = [f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in known]
            out.update(subs or [target])
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {m for m in out if m in known and m != name}


def graph():
    mods = modules()
    return {name: imports(name, path, mods) for name, path in mods.items()}


def layer(name):
    """The index of the layer of module ``name`` (the longest prefix wins)."""
    best = None
    for i, (_, prefixes) in enumerate(LAYERS):
        for p in prefixes:
            if (name == p or name.startswith(p + ".")) and (best is None or len(p) > best[1]):
                best = (i, len(p))
    assert best is not None, f"{name} is in no layer: add it to LAYERS"
    return best[0]


def cycles(G):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in G[v]:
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
                out.append(sorted(comp))

    for v in G:
        if v not in index:
            visit(v)
    return out


def test_the_import_graph_has_no_cycle():
    assert cycles(graph()) == []


def test_no_module_imports_a_higher_layer():
    G = graph()
    upward = [
        f"{a} ({LAYERS[layer(a)][0]}) -> {b} ({LAYERS[layer(b)][0]})" for a in G for b in G[a] if layer(b) > layer(a)
    ]
    assert upward == []


def test_the_registry_imports_only_the_core():
    """The registry is the mechanism: the entries import it, it loads them by name."""
    assert {layer(m) for m in graph()["pcgau.registry"]} <= {0}


def test_the_checks_see_a_cycle_and_an_upward_import():
    """The checks themselves: a made-up graph with a cycle and an upward arrow."""
    G = {"pcgau.registry": {"pcgau.bases.pcgau"}, "pcgau.bases.pcgau": {"pcgau.registry"}}
    assert cycles(G) == [["pcgau.bases.pcgau", "pcgau.registry"]]
    assert layer("pcgau.bases.pcgau") > layer("pcgau.registry")
    assert layer("pcgau.workflow.plan") == len(LAYERS) - 1


if __name__ == "__main__":
    G = graph()
    for i, (title, _) in enumerate(LAYERS):
        print(f"{i} {title}")
        for name in sorted(m for m in G if layer(m) == i):
            down = sorted(G[name])
            print(f"    {name}" + (f" -> {', '.join(d.removeprefix('pcgau.') for d in down)}" if down else ""))
    print(f"cycles: {cycles(G) or 'none'}")
