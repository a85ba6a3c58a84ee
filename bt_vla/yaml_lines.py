"""``yaml.safe_load`` that remembers line numbers, so refusals can say ``file:line: message``.

Mappings come back as ``LineDict`` (with ``.line`` and ``.key_lines``) and sequences as ``LineList``
(with ``.line`` and ``.item_lines``). Only the safe constructors are used.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import yaml


class LineDict(dict):
    line: int = 0
    source: str = ""
    key_lines: dict[Any, int]

    def line_of(self, key: Any) -> int:
        return self.key_lines.get(key, self.line)


class LineList(list):
    line: int = 0
    source: str = ""
    item_lines: list[int]

    def line_of(self, index: int) -> int:
        return self.item_lines[index] if 0 <= index < len(self.item_lines) else self.line


# libyaml's parser when PyYAML has it (it does in the wheels): far faster, and it refuses pathological
# nesting itself; the pure-Python one is the fallback
_BaseLoader: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _LineLoader(_BaseLoader):  # type: ignore[misc, valid-type]
    pass


def _construct_mapping(loader: _LineLoader, node: yaml.MappingNode) -> LineDict:
    loader.flatten_mapping(node)
    result = LineDict()
    result.line = node.start_mark.line + 1
    result.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in result:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_lines[key] = key_node.start_mark.line + 1
    return result


def _construct_sequence(loader: _LineLoader, node: yaml.SequenceNode) -> LineList:
    result = LineList(loader.construct_object(child, deep=True) for child in node.value)
    result.line = node.start_mark.line + 1
    result.item_lines = [child.start_mark.line + 1 for child in node.value]
    return result


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


MAX_FILE_BYTES = 16 * 1024 * 1024  # larger input files are refused before they are read
MAX_NODES = 1_000_000  # a document that expands (through anchors and aliases) beyond this is refused


def read_text(path: Path) -> str:
    """A UTF-8 text file of bounded size; anything else is ``ValueError('file: why')``."""
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ValueError(f"{path}: {size:,} bytes; input files may be at most {MAX_FILE_BYTES:,}")
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start}: {exc.reason})") from exc
    except OSError as exc:
        raise ValueError(f"{path}: cannot read: {exc.strerror or exc}") from exc


def parse_yaml(text: str, source: str, loader: type | None = None) -> Any:
    """Safe YAML with bounded work: the composed document is measured as it would expand (aliases
    counted every time they are used) and refused past ``MAX_NODES``, before anything is built; deep
    nesting is refused too. Errors are ``ValueError('source:line: ...')``."""
    parser = (loader or _BaseLoader)(text)
    try:
        node = parser.get_single_node()
        if node is None:
            return None
        size = _expanded_size(node, {})
        if size > MAX_NODES:
            raise ValueError(
                f"{source}: the document expands to over {MAX_NODES:,} values through anchors and aliases; refused"
            )
        return parser.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else 0
        raise ValueError(f"{source}:{line}: invalid YAML: {exc.problem or exc}") from exc
    except yaml.YAMLError as exc:
        raise ValueError(f"{source}: invalid YAML: {exc}") from exc
    except RecursionError as exc:
        raise ValueError(f"{source}: nested too deeply to read") from exc
    finally:
        parser.dispose()


def _expanded_size(node: yaml.Node, memo: dict[int, int]) -> int:
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # a node that refers to itself (a recursive alias) counts once
    if isinstance(node, yaml.SequenceNode):
        total = 1 + sum(_expanded_size(child, memo) for child in node.value)
    elif isinstance(node, yaml.MappingNode):
        total = 1 + sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    else:
        total = 1
    memo[key] = total
    return total


def load_yaml_with_lines(path: Path) -> Any:
    """Parse one YAML file; a syntax error becomes ``ValueError('file:line: ...')``."""
    data = parse_yaml(read_text(path), str(path), _LineLoader)
    _stamp(data, str(path))
    return data


_FALLBACK: contextvars.ContextVar[str] = contextvars.ContextVar("yaml_source", default="<rules>")


@contextlib.contextmanager
def reading(source: str) -> Iterator[None]:
    """While validating data read from ``source``, a value without a line of its own (a scalar, or
    ``null`` where a mapping belongs) is reported against ``source``."""
    token = _FALLBACK.set(source)
    try:
        yield
    finally:
        _FALLBACK.reset(token)


def where(node: Any, key: Any = None) -> str:
    """``file:line`` of a mapping key or sequence item (or of the node itself)."""
    if isinstance(node, LineDict):
        return f"{node.source}:{node.line_of(key) if key is not None else node.line}"
    if isinstance(node, LineList):
        return f"{node.source}:{node.line_of(key) if isinstance(key, int) else node.line}"
    return _FALLBACK.get()


def _stamp(node: Any, source: str) -> None:
    if isinstance(node, LineDict):
        node.source = source
        for value in node.values():
            _stamp(value, source)
    elif isinstance(node, LineList):
        node.source = source
        for value in node:
            _stamp(value, source)
