"""A YAML loader for files from anyone: SafeLoader (no Python objects) with bounds.

SafeLoader already refuses arbitrary tags, but it accepts duplicate keys (the
last one silently wins, so a second `joints:` drops the arm) and aliases that
expand a few lines into billions of values. This loader refuses duplicate
keys, bounds the nesting depth while composing (the composer recurses) and
bounds the size of the document as aliases expand it, before anything is built.
"""
from __future__ import annotations

import yaml
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

MAX_FILE_BYTES = 1_000_000       # a 64-joint description is a few tens of kB
MAX_DEPTH = 40                   # mappings and lists inside each other
MAX_VALUES = 200_000             # values of the document with every alias expanded
MAX_TEXT = 5_000_000             # characters of all scalars, aliases expanded


class YAMLLimitError(yaml.YAMLError):
    """A document beyond a bound or with a duplicate key; `problem` is the message."""

    def __init__(self, problem: str, mark=None):
        super().__init__(problem)
        self.problem, self.problem_mark = problem, mark


class BoundedSafeLoader(yaml.SafeLoader):
    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise YAMLLimitError(f"nested more than {MAX_DEPTH} levels deep",
                                     self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        if isinstance(node, MappingNode):
            seen: dict = {}
            for key_node, _ in node.value:
                if not isinstance(key_node, ScalarNode) or key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = (key_node.tag, key_node.value)
                if key in seen:
                    text = key_node.value if len(key_node.value) <= 40 else key_node.value[:40] + "…"
                    raise YAMLLimitError(f"duplicate key {text!r} (first on line {seen[key] + 1}); "
                                         "a key may appear once in a mapping",
                                         key_node.start_mark)
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)

    def get_single_data(self):
        node = self.get_single_node()
        if node is None:
            return None
        check_expansion(node)
        return self.construct_document(node)


def check_expansion(root) -> None:
    """Count values and characters as if every alias were copied out (linear: shared
    nodes are measured once and their totals reused)."""
    sizes: dict[int, tuple[int, int]] = {}
    stack = [(root, False)]
    on_stack: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        if key in sizes:
            continue
        if isinstance(node, ScalarNode):
            sizes[key] = (1, len(node.value))
            continue
        children = ([c for pair in node.value for c in pair] if isinstance(node, MappingNode)
                    else list(node.value) if isinstance(node, SequenceNode) else [])
        if not done:
            if key in on_stack:                    # a recursive alias: infinite
                raise YAMLLimitError("a recursive alias (a value that contains itself)",
                                     node.start_mark)
            on_stack.add(key)
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in sizes)
            continue
        on_stack.discard(key)
        count = 1 + sum(sizes[id(c)][0] for c in children)
        text = sum(sizes[id(c)][1] for c in children)
        if count > MAX_VALUES or text > MAX_TEXT:
            raise YAMLLimitError(f"the document expands to more than {MAX_VALUES} values or "
                                 f"{MAX_TEXT} characters (aliases copied out); a robot "
                                 "description is far smaller", node.start_mark)
        sizes[key] = (count, text)


def safe_load(text: str):
    loader = BoundedSafeLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()
