#!/usr/bin/env python3
"""Prints a node's port from a deployment file (config/deployment.yaml), standard library only.

Understands the two styles the shipped files use under `nodes:`: a flow mapping on the node's line
(`sound: {host: 127.0.0.1, port: 7101, ...}`) and a block mapping (`viewer:` then `port: 7108`).
"""
import re
import sys


def node_port(path, node):
    in_nodes = False
    in_node = False
    node_indent = None
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].rstrip()
            if not line.strip():
                continue
            indent = len(line) - len(line.lstrip())
            if indent == 0:
                in_nodes = line.startswith("nodes:")
                in_node = False
                continue
            if not in_nodes:
                continue
            m = re.match(r"^(\s+)([A-Za-z0-9_-]+):\s*(.*)$", line)
            if in_node and indent > node_indent:
                p = re.match(r"^\s+port:\s*(\d+)", line)
                if p:
                    return int(p.group(1))
                continue
            in_node = False
            if m and m.group(2) == node:
                node_indent = len(m.group(1))
                p = re.search(r"\bport:\s*(\d+)", m.group(3))
                if p:
                    return int(p.group(1))
                in_node = True
    raise SystemExit(f"{path}: node '{node}' has no port under nodes:")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit("usage: deployment_port.py DEPLOYMENT.yaml NODE")
    print(node_port(sys.argv[1], sys.argv[2]))
