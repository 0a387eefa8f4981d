"""Load a YAML problem strictly: every error names file, line, key path, expected and found.

YAML is composed into nodes first so that every key and value keeps its line; pydantic then
validates the plain data and its error locations are mapped back to those lines. Unknown keys get
a did-you-mean suggestion from the fields the schema allows at that place.
"""

from __future__ import annotations

import difflib
import re
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError


# Keys of schema 1 and their schema-2 names (one word per concept: ``random_seed`` is never the
# seed study, ``range`` is every range of a drift factor).
RENAMED_KEYS = {
    "drift_parameter": "parameter",
    "interval": "range",
    "seed": "random_seed",
    "de_seed": "de_random_seed",
    "collapse_seed": "collapse_random_seed",
    "seed_critical_values": "quoted_critical_values",
    "seed_source": "quoted_source",
    "omega_ref_rad_per_s": "reference_omega_rad_per_s",
    "min_decay_rate_1_per_s": "min_decay_rate_per_s",
}


class ProblemError(Exception):
    """A problem file that cannot be used; ``str(err)`` is the complete user-facing message."""


@dataclass(frozen=True)
class Located:
    """Plain data of a YAML document plus the line (1-based) of every key path."""

    data: Any
    lines: Mapping[tuple, int]
    source: str

    def line_of(self, path: tuple) -> int | None:
        """Line of the deepest prefix of ``path`` that exists in the document."""
        for k in range(len(path), -1, -1):
            if path[:k] in self.lines:
                return self.lines[path[:k]]
        return None

    @property
    def source_dir(self) -> Path:
        """The folder relative paths in the document are relative to."""
        return Path(self.source).parent

    def where(self, path: tuple) -> str:
        line = self.line_of(path)
        return f"{self.source}:{line}" if line else self.source


# Bounds that keep a hostile file from exhausting the machine before validation: a 10-line
# "billion laughs" alias bomb expands to billions of nodes, and a legal field can hold a huge list.
MAX_FILE_BYTES = 2_000_000
MAX_NODES = 200_000
MAX_ALIASES = 100
MAX_DEPTH = 40


class _Budget:
    def __init__(self, source: str) -> None:
        self.source, self.nodes, self.seen, self.aliases = source, 0, set(), 0

    def visit(self, node: yaml.Node, path: tuple) -> None:
        self.nodes += 1
        line = node.start_mark.line + 1
        if len(path) > MAX_DEPTH:
            raise ProblemError(f"{self.source}:{line}: {dotted(path[:3])}...: nested deeper than {MAX_DEPTH} levels; "
                               "a problem file is a few levels of sections")
        if self.nodes > MAX_NODES:
            raise ProblemError(f"{self.source}:{line}: more than {MAX_NODES} values after expanding aliases; "
                               "put large data in matrix or signal files")
        if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
            if id(node) in self.seen:
                self.aliases += 1
                if self.aliases > MAX_ALIASES:
                    raise ProblemError(f"{self.source}:{line}: more than {MAX_ALIASES} alias uses (*name); "
                                       "write the values out or use fewer aliases")
            self.seen.add(id(node))


def _construct(node: yaml.Node, path: tuple, lines: dict, source: str, scalars: yaml.SafeLoader,
               budget: _Budget | None = None) -> Any:
    """Plain data from a node tree, recording lines; duplicate keys are errors, not overwrites."""
    budget = budget or _Budget(source)
    budget.visit(node, path)
    lines.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        out: dict = {}
        for knode, vnode in node.value:
            key = scalars.construct_object(knode, deep=True)
            if not isinstance(key, (str, int, float, bool)) or key is None:
                raise ProblemError(f"{source}:{knode.start_mark.line + 1}: {dotted(path) or '<top>'}: "
                                   f"keys must be plain scalars, found {type(key).__name__}")
            if key in out:
                raise ProblemError(
                    f"{source}:{knode.start_mark.line + 1}: {dotted(path + (key,))}: duplicate key "
                    f"(first given on line {lines[path + (key,)]}); remove one of them"
                )
            lines[path + (key,)] = knode.start_mark.line + 1
            out[key] = _construct(vnode, path + (key,), lines, source, scalars, budget)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_construct(v, path + (i,), lines, source, scalars, budget) for i, v in enumerate(node.value)]
    if node.tag == "tag:yaml.org,2002:str" and node.style is None and _YAML12_FLOAT.match(node.value):
        return float(node.value)  # YAML 1.2 reads 1e-3 as a number; PyYAML (YAML 1.1) as a string
    try:
        return scalars.construct_object(node, deep=True)
    except ValueError as exc:  # e.g. a 5000-digit integer (Python's int conversion limit)
        raise ProblemError(f"{source}:{node.start_mark.line + 1}: {dotted(path) or '<top>'}: "
                           f"unreadable value ({str(exc).split(';')[0][:100]})") from None


_YAML12_FLOAT = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+$")


def load_located(path: Path | str) -> Located:
    """Read a YAML file into :class:`Located`; YAML syntax errors become :class:`ProblemError`."""
    path = Path(path)
    source = str(path)
    if not path.exists():
        raise ProblemError(f"{source}: file not found")
    if path.is_dir():
        raise ProblemError(f"{source}: is a directory, expected a YAML problem file")
    check_regular_file(path, MAX_FILE_BYTES, "a YAML problem file")
    text = path.read_text(encoding="utf-8", errors="replace")
    return parse_located(text, source)


def check_regular_file(path: Path, max_bytes: int, what: str) -> None:
    """Refuse FIFOs, devices and oversize files before reading (they hang or exhaust memory)."""
    import stat

    try:
        st = path.stat()
    except OSError as exc:
        raise ProblemError(f"{path}: cannot read ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ProblemError(f"{path}: not a regular file (a pipe, device or socket); expected {what}")
    if st.st_size > max_bytes:
        raise ProblemError(f"{path}: {st.st_size / 1e6:.1f} MB is larger than the {max_bytes / 1e6:.0f} MB "
                           f"allowed for {what}")


def parse_located(text: str, source: str) -> Located:
    if len(text) > MAX_FILE_BYTES:
        raise ProblemError(f"{source}: {len(text) / 1e6:.1f} MB of YAML is larger than the "
                           f"{MAX_FILE_BYTES / 1e6:.0f} MB allowed; put large data in matrix or signal files")
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except RecursionError:
        raise ProblemError(f"{source}: nested deeper than {MAX_DEPTH} levels; a problem file is a few levels "
                           "of sections") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ProblemError(f"{source}{line}: invalid YAML: {problem}") from None
    if node is None:
        raise ProblemError(f"{source}: empty file, expected a mapping with a 'model' section")
    lines: dict = {}
    try:
        # A SafeLoader needs a stream; it only converts scalar nodes here, never reads.
        data = _construct(node, (), lines, source, yaml.SafeLoader(""))
    except yaml.YAMLError as exc:
        raise ProblemError(f"{source}: invalid YAML value: {exc}") from None
    if not isinstance(data, dict):
        raise ProblemError(f"{source}:1: <top>: expected a mapping of sections, found {type(data).__name__}")
    return Located(data=data, lines=lines, source=source)


def dotted(path: tuple) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _data_path(data: Any, loc: tuple) -> tuple:
    """Pydantic locations include union tags and model names; keep only real keys/indices."""
    path: list = []
    cur = data
    for item in loc:
        if isinstance(cur, dict) and item in cur:
            path.append(item)
            cur = cur[item]
        elif isinstance(cur, list) and isinstance(item, int) and 0 <= item < len(cur):
            path.append(item)
            cur = cur[item]
    return tuple(path)


def _unwrap(tp: Any) -> list:
    """The BaseModel classes a type annotation can hold at its next mapping level."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for a in typing.get_args(tp) for m in _unwrap(a)]
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [tp]
    return []


def _element(tp: Any) -> list:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _element(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for a in typing.get_args(tp) for m in _element(a)]
    if origin in (list, tuple):
        return [m for a in typing.get_args(tp) if a is not Ellipsis for m in _unwrap(a)]
    if origin is dict:
        return [m for m in _unwrap(typing.get_args(tp)[1])]
    return []


def _pick(candidates: list, value: Any) -> list:
    """Among union members keep those whose literal tag fields match the data."""
    if not isinstance(value, dict) or len(candidates) <= 1:
        return candidates
    kept = []
    for cls in candidates:
        ok = True
        for name, field in cls.model_fields.items():
            ann = field.annotation
            if typing.get_origin(ann) is typing.Literal and name in value:
                ok = ok and value[name] in typing.get_args(ann)
        if ok:
            kept.append(cls)
    return kept or candidates


def allowed_keys(root: type[BaseModel], data: Any, path: tuple) -> list[str]:
    """Field names the schema allows in the mapping at ``path`` (for did-you-mean)."""
    classes: list = [root]
    cur = data
    for item in path:
        nxt: list = []
        if isinstance(item, int):
            continue
        for cls in _pick(classes, cur):
            field = cls.model_fields.get(item)
            if field is None:
                continue
            sub = cur.get(item) if isinstance(cur, dict) else None
            direct = _unwrap(field.annotation)
            nxt.extend(direct if isinstance(sub, dict) else _element(field.annotation) or direct)
        cur = cur.get(item) if isinstance(cur, dict) else None
        classes = nxt
        if not classes:
            return []
    # If the path ends on a list index the data is the element; pick by tag.
    names: list[str] = []
    for cls in _pick(classes, _at(data, path)):
        for name, field in cls.model_fields.items():
            names.append(field.alias or name)
    return sorted(set(names))


def _at(data: Any, path: tuple) -> Any:
    cur = data
    for p in path:
        cur = cur[p]
    return cur


def _found(value: Any) -> str:
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{text} ({type(value).__name__})"


_EXPECTED = {
    "float_parsing": "a number", "float_type": "a number", "int_parsing": "an integer",
    "int_type": "an integer", "int_from_float": "an integer", "string_type": "a string",
    "list_type": "a list", "tuple_type": "a list", "dict_type": "a mapping", "model_type": "a mapping",
    "model_attributes_type": "a mapping", "bool_type": "true or false", "bool_parsing": "true or false",
    "finite_number": "a finite number", "too_short": "more items", "too_long": "fewer items",
    "greater_than_equal": "a larger value", "less_than_equal": "a smaller value",
    "greater_than": "a larger value", "less_than": "a smaller value",
}


def _message(err: dict, located: Located, root: type[BaseModel]) -> str:
    loc = tuple(err["loc"])
    path = _data_path(located.data, loc)
    kind = err["type"]
    if kind == "missing" and loc:
        path = path + (loc[-1],)
    if kind == "strict_number":
        ctx = err["ctx"]
        path = path + (ctx["field"],)
        return f"{located.where(path)}: {dotted(path)}: {ctx['why']}"
    where = located.where(path)
    key = dotted(path) or "<top>"
    if kind == "extra_forbidden":
        parent = path[:-1]
        allowed = allowed_keys(root, located.data, parent)
        bad = str(path[-1])
        close = difflib.get_close_matches(bad, allowed, n=1, cutoff=0.6)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        if RENAMED_KEYS.get(bad) in allowed:
            hint = f"; renamed to '{RENAMED_KEYS[bad]}' in schema 2 (see the README's migration note)"
        listing = f" Allowed here: {', '.join(allowed)}." if allowed else ""
        return f"{where}: {key}: unknown key{hint}{listing}"
    if kind == "missing":
        return f"{where}: {key}: required key is missing"
    if kind == "union_tag_invalid":
        ctx = err.get("ctx", {})
        tags = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",") if t.strip()]
        found = ctx.get("tag")
        close = difflib.get_close_matches(str(found), tags, n=1, cutoff=0.5)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        return f"{where}: {key}.{ctx.get('discriminator', '').strip(chr(39))}: expected one of {', '.join(tags)}; found {found!r}{hint}"
    if kind == "union_tag_not_found":
        ctx = err.get("ctx", {})
        return f"{where}: {key}: required key {ctx.get('discriminator', '')} is missing"
    if kind == "literal_error":
        expected = err.get("ctx", {}).get("expected", "")
        return f"{where}: {key}: expected one of {expected}; found {_found(err.get('input'))}"
    msg = err["msg"]
    if kind in _EXPECTED:
        bound = err.get("ctx", {})
        extra = "".join(f" ({k.replace('_', ' ')} {v})" for k, v in bound.items() if k in ("ge", "le", "gt", "lt", "min_length", "max_length"))
        return f"{where}: {key}: expected {_EXPECTED[kind]}{extra}; found {_found(err.get('input'))}"
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    found = "" if "found" in msg else f"; found {_found(err.get('input'))}"
    return f"{where}: {key}: {msg[0].lower() + msg[1:]}{found}"


def validate_located(root: type[BaseModel], located: Located, max_errors: int = 8) -> BaseModel:
    """Validate ``located.data`` against ``root``; errors become one :class:`ProblemError`."""
    try:
        return root.model_validate(located.data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        lines = [_message(e, located, root) for e in errors]
        # Unions report the same mistake once per member: keep the first of each text.
        unique = list(dict.fromkeys(lines))
        more = len(unique) - max_errors
        text = "\n".join(unique[:max_errors])
        if more > 0:
            text += f"\n... and {more} more error(s)"
        raise ProblemError(text) from None
