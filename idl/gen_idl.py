#!/usr/bin/python3
"""Builds one IDL file from ROS 2 interface packages (.msg files), with ROS 2's own tools.

    gen_idl.py --flavour fastdds|cyclone --out FILE PACKAGE_DIR...

Each PACKAGE_DIR holds msg/*.msg and is named after its package (idl/wsr_msgs, idl/ros2_std/std_msgs, ...).
Every .msg is translated by rosidl_adapter (ROS 2's own .msg -> IDL translation, so field types map
exactly as in a ROS 2 build) and checked by rosidl_parser; the annotations (comments, defaults) are
dropped, and the types are written in dependency order into one file, because fastddsgen and Cyclone's
idlc take one file here and neither needs rosidl's annotations.

Flavours differ only in names:
  fastdds  module pkg { module msg { struct X ... } }: fastddsgen -typeros2 registers "pkg::msg::dds_::X_".
  cyclone  module pkg { module msg { module dds_ { struct X_ ... } } }: Cyclone registers the type under
           its scoped name, so the names must be spelled as ROS 2's rmw layers register them.
Runs with Debian's python3 (python3-rosidl); exit 2 with the file named when a .msg does not parse.
"""
import argparse
import contextlib
import os
import pathlib
import re
import sys
import tempfile

try:
    from rosidl_adapter.msg import convert_msg_to_idl
    from rosidl_parser.definition import IdlLocator, Message
    from rosidl_parser.parser import parse_idl_file
except ImportError as e:  # pragma: no cover - an install problem, said plainly
    sys.exit(f"gen_idl.py: needs Debian's python3-rosidl ({e}); run tools/install-deps.sh")


def strip_annotations(text):
    """Removes every '@name' or '@name (...)' annotation; strings inside the parentheses may hold ')'."""
    out = []
    i = 0
    while i < len(text):
        c = text[i]
        if c == '"':  # a string outside annotations (none in rosidl output, but do not mangle one)
            j = text.index('"', i + 1)
            out.append(text[i:j + 1])
            i = j + 1
            continue
        if c != '@':
            out.append(c)
            i += 1
            continue
        m = re.compile(r'@[A-Za-z_][A-Za-z0-9_]*\s*').match(text, i)
        i = m.end()
        if i < len(text) and text[i] == '(':
            depth = 0
            while True:
                ch = text[i]
                if ch == '"':
                    i += 1
                    while text[i] != '"':
                        i += 2 if text[i] == '\\' else 1
                elif ch == '(':
                    depth += 1
                elif ch == ')':
                    depth -= 1
                    if depth == 0:
                        i += 1
                        break
                i += 1
    return ''.join(out)


@contextlib.contextmanager
def quiet_stdout():
    # At the descriptor: empy (rosidl's template engine) keeps its own proxy of sys.stdout.
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, 'w') as null:
        os.dup2(null.fileno(), 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def translate(package_dir, msg_path, tmp):
    """One .msg -> (type name 'pkg/Name', its dependencies, IDL body without includes, rosidl_parser Message)."""
    package = package_dir.name
    rel = msg_path.relative_to(package_dir)
    out_dir = pathlib.Path(tmp) / package / 'msg'
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        with quiet_stdout():  # it reports every file it reads and writes
            idl_path = convert_msg_to_idl(package_dir, package, rel, out_dir)
        # rosidl_parser accepts only what a ROS 2 build accepts: a check, and the definition it returns
        # names the type the file must define.
        parsed = parse_idl_file(IdlLocator(pathlib.Path(tmp), pathlib.Path(package) / 'msg' / idl_path.name))
    except Exception as e:  # rosidl raises plain exceptions with the offending line
        raise SystemExit(f"gen_idl.py: {msg_path}: {e}") from e
    messages = [el for el in parsed.content.elements if isinstance(el, Message)]
    if len(messages) != 1 or messages[0].structure.namespaced_type.name != msg_path.stem:
        raise SystemExit(f"gen_idl.py: {msg_path}: must define exactly the message {msg_path.stem}")
    text = idl_path.read_text()
    deps = re.findall(r'^#include "([A-Za-z0-9_]+)/msg/([A-Za-z0-9_]+)\.idl"', text, re.M)
    body = re.sub(r'^(//|#include).*\n', '', text, flags=re.M)
    body = strip_annotations(body)
    body = re.sub(r'\n\s*\n+', '\n', body)
    return f'{package}/{msg_path.stem}', [f'{p}/{n}' for p, n in deps], body, messages[0]


def cyclone_names(body):
    # module msg { ... struct X {  ->  module msg { module dds_ { ... struct X_ {; references pkg::msg::X
    # -> pkg::msg::dds_::X_. Constants modules (X_Constants) move into dds_ too, unrenamed.
    body = re.sub(r'\bstruct ([A-Za-z0-9_]+)', r'struct \1_', body)
    body = re.sub(r'\b([A-Za-z0-9_]+)::msg::([A-Za-z0-9_]+)', r'\1::msg::dds_::\2_', body)
    body = re.sub(r'module msg \{', 'module msg { module dds_ {', body)
    return re.sub(r'\};\s*\};\s*$', '}; }; };\n', body.rstrip() + '\n')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--flavour', choices=['fastdds', 'cyclone'], required=True)
    ap.add_argument('--out', required=True, type=pathlib.Path)
    ap.add_argument('packages', nargs='+', type=pathlib.Path)
    args = ap.parse_args()
    types = {}
    with tempfile.TemporaryDirectory() as tmp:
        for package_dir in args.packages:
            msgs = sorted((package_dir / 'msg').glob('*.msg'))
            if not msgs:
                raise SystemExit(f"gen_idl.py: {package_dir}: no msg/*.msg")
            for msg in msgs:
                name, deps, body, _ = translate(package_dir, msg, tmp)
                types[name] = (deps, body, msg)
    ordered, state = [], {}

    def visit(name, via):
        if state.get(name) == 'done':
            return
        if state.get(name) == 'active':
            raise SystemExit(f"gen_idl.py: {types[via][2]}: circular dependency through {name}")
        if name not in types:
            raise SystemExit(f"gen_idl.py: {types[via][2]}: uses {name}, which no package given defines")
        state[name] = 'active'
        for dep in types[name][0]:
            visit(dep, name)
        state[name] = 'done'
        ordered.append(name)

    for name in sorted(types):
        visit(name, name)
    parts = [f"// Generated by idl/gen_idl.py --flavour {args.flavour} from {', '.join(p.name for p in args.packages)}."
             " Do not edit.\n"]
    typedefs = set()  # rosidl declares array typedefs per file; once per module in one file
    for name in ordered:
        body = types[name][1]
        package = name.split('/')[0]
        for line in re.findall(r'^\s*typedef .*;\n', body, re.M):
            if (package, line.strip()) in typedefs:
                body = body.replace(line, '', 1)
            typedefs.add((package, line.strip()))
        parts.append(cyclone_names(body) if args.flavour == 'cyclone' else body)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp_out = args.out.with_suffix('.tmp')
    tmp_out.write_text(''.join(parts))
    tmp_out.replace(args.out)  # atomic: a failed run leaves the previous output, never half a file


if __name__ == '__main__':
    main()
