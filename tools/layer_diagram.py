#!/usr/bin/env python3
"""Prints the host's layer diagram (docs/architecture.md, "Layers") from the build's targets.

Usage: tools/layer_diagram.py BUILD_DIR

Runs `cmake --graphviz` on the configured build in BUILD_DIR, keeps the layer libraries
(ratslam_<folder> for each folder of host/ that cmake/ratslam_layers.cmake made a library of) and
the links between them, and prints them as a Mermaid graph: an arrow A --> B says that A links B,
so A may include B's headers (and, through B, those of the layers below B). Links that follow from
others are left out (transitive reduction), so the picture shows each layer's own place.
"""
import os
import re
import subprocess
import sys
import tempfile


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    build = sys.argv[1]
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    folders = sorted(d for d in os.listdir(os.path.join(source, "host"))
                     if os.path.isdir(os.path.join(source, "host", d)))
    with tempfile.TemporaryDirectory() as tmp:
        dot = os.path.join(tmp, "targets.dot")
        subprocess.run(["cmake", "--graphviz=" + dot, build], check=True,
                       stdout=subprocess.DEVNULL)
        text = open(dot).read()
    names = dict(re.findall(r'"(node\d+)" \[ label = "([^"]+)"', text))
    layers = {"ratslam_" + f: f for f in folders if "ratslam_" + f in names.values()}
    # The program (host/cli/) links the umbrella target ratslam_host, which links the top layers.
    layers["ratslam"] = "cli"
    umbrella = "ratslam_host"
    edges = [(names.get(a), names.get(b)) for a, b in re.findall(r'"(node\d+)" -> "(node\d+)"', text)]
    under_umbrella = {b for a, b in edges if a == umbrella}
    edges += [(a, c) for a, b in edges if b == umbrella for c in under_umbrella]
    links = {layer: set() for layer in layers.values()}
    for a, b in edges:
        if a in layers and b in layers:
            links[layers[a]].add(layers[b])

    def below(layer):
        seen, todo = set(), list(links[layer])
        while todo:
            x = todo.pop()
            if x not in seen:
                seen.add(x)
                todo.extend(links[x])
        return seen

    if any(layer in below(layer) for layer in links):
        sys.exit("the layer libraries link in a cycle")
    print("```mermaid")
    print("graph TD")
    for layer in sorted(links):
        implied = set().union(*(below(b) for b in links[layer])) if links[layer] else set()
        for b in sorted(links[layer] - implied):
            print(f"  {layer} --> {b}")
    print("```")


if __name__ == "__main__":
    main()
