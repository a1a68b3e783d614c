#!/usr/bin/python3
"""Computes the ROS 2 type hash (RIHS01) of every message in ROS 2 interface packages.

    type_hash.py --header FILE PACKAGE_DIR...   C++ header: DDS type name -> "RIHS01_<64 hex>"
    type_hash.py --list PACKAGE_DIR...          one "pkg/msg/Name RIHS01_..." line per message

ROS 2 (Iron and later) puts "typehash=RIHS01_...;" into every endpoint's USER_DATA and warns about
endpoints without it. The hash is the ROS Interface Hashing Standard, version 1: SHA-256 over a JSON
rendering of the type's TypeDescription (type_description_interfaces): the type itself and, sorted by
name, every type it references directly or indirectly; per field its name and type (type id,
array capacity, string bound, nested type name). Default values are not hashed, neither are constants
nor comments. Debian's rosidl (Humble) has no generator for it, so it is rebuilt here from the same
rosidl_parser definitions that gen_idl.py reads.
Runs with Debian's python3 (python3-rosidl); exit 2 with the file named when a .msg does not parse.
"""
import argparse
import hashlib
import json
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from gen_idl import translate  # noqa: E402  (the one .msg -> rosidl_parser path)
from rosidl_parser import definition  # noqa: E402

# type_description_interfaces/msg/FieldType: the id of a value type; +48 fixed array, +96 bounded
# sequence, +144 unbounded sequence.
_BASIC_TYPE_IDS = {
    'int8': 2, 'uint8': 3, 'int16': 4, 'uint16': 5, 'int32': 6, 'uint32': 7, 'int64': 8, 'uint64': 9,
    'float': 10, 'double': 11, 'long double': 12, 'char': 13, 'wchar': 14, 'boolean': 15, 'octet': 16,
}
_NESTED_TYPE_ID = 1
_STRING_TYPE_IDS = [
    (definition.BoundedString, 21),  # before UnboundedString: checked in order
    (definition.BoundedWString, 22),
    (definition.UnboundedString, 17),
    (definition.UnboundedWString, 18),
]
_CONTAINER_OFFSETS = [
    (definition.Array, 48),
    (definition.BoundedSequence, 96),
    (definition.UnboundedSequence, 144),
]


def _value_type_id(value_type, where):
    if isinstance(value_type, definition.BasicType):
        if value_type.typename not in _BASIC_TYPE_IDS:
            raise SystemExit(f"type_hash.py: {where}: no RIHS01 field type for '{value_type.typename}'")
        return _BASIC_TYPE_IDS[value_type.typename]
    for cls, type_id in _STRING_TYPE_IDS:
        if isinstance(value_type, cls):
            return type_id
    if isinstance(value_type, (definition.NamespacedType, definition.NamedType)):
        return _NESTED_TYPE_ID
    raise SystemExit(f"type_hash.py: {where}: unknown field type {value_type!r}")


def field_type(member_type, where):
    """The FieldType of one member, keys in the order of the FieldType message."""
    value_type, offset, capacity = member_type, 0, 0
    if isinstance(member_type, definition.AbstractNestedType):
        value_type = member_type.value_type
        offset = next(o for cls, o in _CONTAINER_OFFSETS if isinstance(member_type, cls))
        if isinstance(member_type, definition.Array):
            capacity = member_type.size  # a bounded sequence's bound is not hashed (ROS 2 does the same)
    string_capacity = 0
    if isinstance(value_type, (definition.BoundedString, definition.BoundedWString)):
        string_capacity = value_type.maximum_size
    nested = ''
    if isinstance(value_type, definition.NamespacedType):
        nested = '/'.join(value_type.namespaced_name())
    elif isinstance(value_type, definition.NamedType):
        nested = value_type.name
    return {
        'type_id': _value_type_id(value_type, where) + offset,
        'capacity': capacity,
        'string_capacity': string_capacity,
        'nested_type_name': nested,
    }


def individual_description(message, where):
    """IndividualTypeDescription without default values (they are not part of the hash)."""
    structure = message.structure
    return {
        'type_name': '/'.join(structure.namespaced_type.namespaced_name()),
        'fields': [{'name': m.name, 'type': field_type(m.type, f'{where}: {m.name}')} for m in structure.members],
    }


def rihs01(type_name, individuals):
    """RIHS01 string of one type; 'individuals' maps every known 'pkg/msg/Name' to its description."""
    referenced, pending = set(), [type_name]
    while pending:
        for field in individuals[pending.pop()]['fields']:
            nested = field['type']['nested_type_name']
            if nested and nested not in referenced:
                if nested not in individuals:
                    raise SystemExit(f"type_hash.py: {type_name} uses {nested}, which no package given defines")
                referenced.add(nested)
                pending.append(nested)
    description = {
        'type_description': individuals[type_name],
        'referenced_type_descriptions': [individuals[name] for name in sorted(referenced)],
    }
    # Exactly ROS 2's rendering: one line, ", " and ": " separators, keys in message order, ASCII.
    text = json.dumps(description, ensure_ascii=True, allow_nan=False, indent=None, separators=(', ', ': '),
                      sort_keys=False)
    return 'RIHS01_' + hashlib.sha256(text.encode('utf-8')).hexdigest()


def type_hashes(package_dirs):
    """{'pkg/msg/Name': 'RIHS01_...'} for every msg/*.msg of the given package directories."""
    individuals = {}
    with tempfile.TemporaryDirectory() as tmp:
        for package_dir in package_dirs:
            package_dir = package_dir.resolve()  # rosidl_adapter wants absolute paths
            msgs = sorted((package_dir / 'msg').glob('*.msg'))
            if not msgs:
                raise SystemExit(f"type_hash.py: {package_dir}: no msg/*.msg")
            for msg in msgs:
                message = translate(package_dir, msg, tmp)[3]
                description = individual_description(message, msg)
                individuals[description['type_name']] = description
    return {name: rihs01(name, individuals) for name in sorted(individuals)}


def dds_type_name(type_name):
    """'pkg/msg/Name' -> 'pkg::msg::dds_::Name_', the name rmw_fastrtps and fastddsgen -typeros2 register."""
    package, kind, name = type_name.split('/')
    return f'{package}::{kind}::dds_::{name}_'


def header(hashes, packages):
    lines = [
        f"// Generated by idl/type_hash.py from {', '.join(p.name for p in packages)}. Do not edit.",
        '// ROS 2 type hashes (RIHS01) by DDS type name, for the "typehash=...;" USER_DATA of endpoints.',
        '#pragma once',
        '',
        'namespace wsr_idl {',
        '',
        'struct TypeHashEntry {',
        '  const char* dds_type_name;',
        '  const char* rihs01;',
        '};',
        '',
        'inline constexpr TypeHashEntry kTypeHashes[] = {',
    ]
    lines += [f'    {{"{dds_type_name(name)}", "{value}"}},' for name, value in hashes.items()]
    lines += ['};', '', '}  // namespace wsr_idl', '']
    return '\n'.join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    out = ap.add_mutually_exclusive_group(required=True)
    out.add_argument('--header', type=pathlib.Path)
    out.add_argument('--list', action='store_true')
    ap.add_argument('packages', nargs='+', type=pathlib.Path)
    args = ap.parse_args()
    try:
        hashes = type_hashes(args.packages)
    except SystemExit as e:
        if isinstance(e.code, str):
            print(e.code, file=sys.stderr)
            sys.exit(2)
        raise
    if args.list:
        for name, value in hashes.items():
            print(name, value)
        return
    args.header.parent.mkdir(parents=True, exist_ok=True)
    tmp_out = args.header.with_suffix('.tmp')
    tmp_out.write_text(header(hashes, args.packages))
    tmp_out.replace(args.header)  # atomic: a failed run leaves the previous output, never half a file


if __name__ == '__main__':
    main()
