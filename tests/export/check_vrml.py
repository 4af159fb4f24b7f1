#!/usr/bin/env python3
"""A syntax check of VRML97 files as lbrm writes them (Debian has no VRML97 validator that runs
headless in every setup): tokenizes by the grammar of ISO/IEC 14772-1 clause 5 (strings with
escapes, comments, the punctuation `{ } [ ]`), then checks
  - the `#VRML V2.0 utf8` header line;
  - `{ }` and `[ ]` pair up, each closing the latest opening (naming the line of an unclosed one);
  - every node type is one of VRML97's and every field of the nodes used here is known to it;
  - every DEF name is unique and every ROUTE names DEF'd nodes, with eventOut/eventIn names the
    node types have (TimeSensor.fraction_changed, *Interpolator.set_fraction/value_changed,
    Transform.set_rotation/set_translation) and matching types (SFRotation, SFVec3f, SFFloat);
  - interpolators: key non-decreasing in [0, 1], keyValue count = key count (x4 numbers for
    OrientationInterpolator, x3 for PositionInterpolator);
  - --selftest: broken copies of a good file fail.
--tovrmlx3d PATH: reads each file with Castle Game Engine's VRML parser instead (tovrmlx3d, Debian
package view3dscene), which reports unknown fields, bad values and ROUTEs between unknown nodes or
events of different types as warnings on stderr: any output there fails; a broken copy of the
first file must make it warn.
Usage: check_vrml.py FILE.wrl...  |  check_vrml.py --selftest FILE.wrl
       check_vrml.py --tovrmlx3d PATH FILE.wrl...
"""
import os
import re
import subprocess
import sys
import tempfile

NODES = {
    # node: {field: kind}, kind: "node" (SFNode), "nodes" (MFNode), "num" (numbers), "bool", "str"
    "Transform": {"translation": "num", "rotation": "num", "scale": "num", "center": "num",
                  "scaleOrientation": "num", "children": "nodes", "bboxCenter": "num",
                  "bboxSize": "num"},
    "Group": {"children": "nodes"},
    "Shape": {"appearance": "node", "geometry": "node"},
    "Appearance": {"material": "node", "texture": "node", "textureTransform": "node"},
    "Material": {"diffuseColor": "num", "ambientIntensity": "num", "emissiveColor": "num",
                 "shininess": "num", "specularColor": "num", "transparency": "num"},
    "Box": {"size": "num"},
    "Cylinder": {"radius": "num", "height": "num", "bottom": "bool", "side": "bool", "top": "bool"},
    "Sphere": {"radius": "num"},
    "WorldInfo": {"title": "str", "info": "str"},
    "NavigationInfo": {"type": "str", "speed": "num", "headlight": "bool"},
    "Viewpoint": {"position": "num", "orientation": "num", "fieldOfView": "num", "jump": "bool",
                  "description": "str"},
    "TimeSensor": {"cycleInterval": "num", "loop": "bool", "enabled": "bool", "startTime": "num",
                   "stopTime": "num"},
    "OrientationInterpolator": {"key": "num", "keyValue": "num"},
    "PositionInterpolator": {"key": "num", "keyValue": "num"},
}
# eventOuts and eventIns with their types (clause 6 of the standard)
EVENT_OUT = {
    "TimeSensor": {"fraction_changed": "SFFloat", "isActive": "SFBool", "time": "SFTime"},
    "OrientationInterpolator": {"value_changed": "SFRotation"},
    "PositionInterpolator": {"value_changed": "SFVec3f"},
    "Transform": {"rotation_changed": "SFRotation", "translation_changed": "SFVec3f"},
}
EVENT_IN = {
    "OrientationInterpolator": {"set_fraction": "SFFloat"},
    "PositionInterpolator": {"set_fraction": "SFFloat"},
    "Transform": {"set_rotation": "SFRotation", "set_translation": "SFVec3f"},
}

TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|#[^\n]*|[{}\[\]]|[^\s,{}\[\]"#]+|\s+|,', re.S)


class VrmlError(Exception):
    pass


def tokens(text):
    out, line, at = [], 1, 0
    while at < len(text):
        m = TOKEN.match(text, at)
        if not m:
            raise VrmlError(f"line {line}: unexpected {text[at]!r} (an unclosed string?)")
        tok = m.group(0)
        if tok.startswith('"') and not (len(tok) >= 2 and tok.endswith('"')):
            raise VrmlError(f"line {line}: unclosed string")
        if not tok.isspace() and not tok.startswith("#") and tok != ",":
            out.append((tok, line))
        line += tok.count("\n")
        at = m.end()
    return out


def is_number(tok):
    try:
        float(tok)
        return True
    except ValueError:
        return False


class Parser:
    def __init__(self, toks):
        self.toks, self.i = toks, 0
        self.defs = {}  # name -> (type, line)
        self.routes = []
        self.nodes = []  # (type, fields)

    def peek(self):
        if self.i < len(self.toks):
            return self.toks[self.i]
        return (None, self.toks[-1][1] if self.toks else 0)

    def take(self, expected=None):
        tok, line = self.peek()
        if tok is None:
            raise VrmlError(f"line {line}: the file ends early (an unclosed {{ or [?)")
        if expected is not None and tok != expected:
            raise VrmlError(f"line {line}: expected `{expected}`, found `{tok}`")
        self.i += 1
        return tok, line

    def file(self):
        while self.peek()[0] is not None:
            if self.peek()[0] == "ROUTE":
                self.route()
            else:
                self.node()

    def route(self):
        _, line = self.take("ROUTE")
        src, _ = self.take()
        self.take("TO")
        dst, _ = self.take()
        self.routes.append((src, dst, line))

    def node(self):
        tok, line = self.take()
        name = None
        if tok == "DEF":
            name, _ = self.take()
            if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
                raise VrmlError(f"line {line}: `{name}` is not a DEF name")
            if name in self.defs:
                first = self.defs[name][1]
                raise VrmlError(f"line {line}: DEF {name} again (first at line {first})")
            tok, line = self.take()
        if tok not in NODES:
            raise VrmlError(f"line {line}: `{tok}` is not a node type checked here")
        if name:
            self.defs[name] = (tok, line)
        _, open_line = self.take("{")
        fields = {}
        while self.peek()[0] != "}":
            field, fline = self.take()
            if field is None:
                raise VrmlError(f"line {open_line}: `{tok} {{` is not closed")
            kind = NODES[tok].get(field)
            if kind is None:
                raise VrmlError(f"line {fline}: {tok} has no field `{field}`")
            fields[field] = self.value(kind, tok, field, fline)
        self.take("}")
        self.nodes.append((tok, fields, line, name))
        return tok

    def value(self, kind, node, field, line):
        if kind in ("node", "nodes"):
            if self.peek()[0] == "[":
                if kind == "node":
                    raise VrmlError(f"line {line}: {node}.{field} takes one node")
                _, open_line = self.take("[")
                while self.peek()[0] != "]":
                    if self.peek()[0] is None:
                        raise VrmlError(f"line {open_line}: `[` of {node}.{field} is not closed")
                    self.node()
                self.take("]")
            else:
                self.node()
            return None
        multi = self.peek()[0] == "["
        if multi:
            _, open_line = self.take("[")
        items = []
        while True:
            tok, tline = self.peek()
            if multi and tok == "]":
                self.take()
                break
            if tok is None:
                raise VrmlError(f"line {line}: the value of {node}.{field} is not closed")
            if kind == "num" and not is_number(tok):
                if not multi and items:
                    break
                raise VrmlError(f"line {tline}: `{tok}` in {node}.{field} is not a number")
            if kind == "bool" and tok not in ("TRUE", "FALSE"):
                raise VrmlError(f"line {tline}: {node}.{field} is TRUE or FALSE, not `{tok}`")
            if kind == "str" and not tok.startswith('"'):
                raise VrmlError(f"line {tline}: {node}.{field} takes strings, not `{tok}`")
            self.take()
            items.append(float(tok) if kind == "num" else tok)
            if not multi and kind != "num":
                break
        return items


def check(text):
    if not text.startswith("#VRML V2.0 utf8\n"):
        raise VrmlError("line 1: the header is not `#VRML V2.0 utf8`")
    p = Parser(tokens(text))
    p.file()
    for src, dst, line in p.routes:
        (s_node, _, s_event), (d_node, _, d_event) = src.partition("."), dst.partition(".")
        for n in (s_node, d_node):
            if n not in p.defs:
                raise VrmlError(f"line {line}: ROUTE names `{n}`, which no DEF made")
        s_type = EVENT_OUT.get(p.defs[s_node][0], {}).get(s_event)
        d_type = EVENT_IN.get(p.defs[d_node][0], {}).get(d_event)
        if s_type is None or d_type is None:
            raise VrmlError(f"line {line}: ROUTE {src} TO {dst}: no such eventOut or eventIn")
        if s_type != d_type:
            raise VrmlError(f"line {line}: ROUTE {src} ({s_type}) TO {dst} ({d_type})")
    interpolators = 0
    for node, fields, line, name in p.nodes:
        if node.endswith("Interpolator"):
            interpolators += 1
            key, value = fields.get("key", []), fields.get("keyValue", [])
            width = 4 if node == "OrientationInterpolator" else 3
            if len(value) != width * len(key):
                raise VrmlError(
                    f"line {line}: {name}: {len(key)} keys, {len(value)} numbers in keyValue")
            if any(b < a for a, b in zip(key, key[1:])) or (key and (key[0] < 0 or key[-1] > 1)):
                raise VrmlError(f"line {line}: {name}: key is not non-decreasing in [0, 1]")
        if node == "TimeSensor" and not fields.get("cycleInterval", [1])[0] > 0:
            raise VrmlError(f"line {line}: cycleInterval must be > 0")
    return len(p.defs), interpolators, len(p.routes)


def selftest(path):
    good = open(path, encoding="utf-8").read()
    check(good)
    broken = {
        "an unclosed brace": good.replace("children [", "children [ Transform {", 1),
        "a ROUTE to an unknown node":
            good + "ROUTE clock.fraction_changed TO nobody.set_fraction\n",
        "a ROUTE of the wrong type": good + "ROUTE clock.fraction_changed TO joint1.set_rotation\n",
        "an unknown field": good.replace("translation", "translaton", 1),
        "a DEF twice": good + "DEF joint1 Transform { }\n",
        "a missing header": good.replace("#VRML V2.0 utf8", "#VRML V1.0 ascii", 1),
        "a word for a number": good.replace("rotation 0 0 1", "rotation 0 zero 1", 1),
        "decreasing keys": re.sub(r"key \[0, ", "key [0.9, ", good, count=1),
        "a key value missing": re.sub(r"keyValue \[[^,\]]*, ", "keyValue [", good, count=1),
    }
    failures = 0
    for what, text in broken.items():
        if text == good:
            print(f"selftest: could not make {what} (the file lacks the pattern)")
            failures += 1
            continue
        try:
            check(text)
            print(f"selftest: {what} was not detected")
            failures += 1
        except VrmlError as e:
            print(f"selftest: {what}: {e}")
    return failures == 0


def castle_warnings(tovrmlx3d, path):
    proc = subprocess.run([tovrmlx3d, path], capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stderr.strip()


def castle(tovrmlx3d, paths):
    ok = True
    for path in paths:
        rc, warnings = castle_warnings(tovrmlx3d, path)
        print(f"{path}: tovrmlx3d exit {rc}" + (f"\n{warnings}" if warnings else ", no warnings"))
        ok = ok and rc == 0 and not warnings
    with tempfile.TemporaryDirectory(prefix="lbrm_vrml_") as tmp:
        broken = os.path.join(tmp, "broken.wrl")
        with open(broken, "w", encoding="utf-8") as f:
            f.write(open(paths[0], encoding="utf-8").read().replace("translation", "translaton", 1))
            f.write("ROUTE clock.fraction_changed TO nobody.set_fraction\n")
        rc, warnings = castle_warnings(tovrmlx3d, broken)
        if not warnings:
            print("selftest: tovrmlx3d did not warn about a broken copy")
            ok = False
    return ok


def main(argv):
    if len(argv) >= 3 and argv[0] == "--tovrmlx3d":
        return 0 if castle(argv[1], argv[2:]) else 1
    if len(argv) >= 2 and argv[0] == "--selftest":
        return 0 if selftest(argv[1]) else 1
    if not argv:
        print(__doc__)
        return 64
    ok = True
    for path in argv:
        try:
            defs, interpolators, routes = check(open(path, encoding="utf-8").read())
            print(f"{path}: ok, {defs} DEF nodes, {interpolators} interpolators, {routes} ROUTEs")
        except (VrmlError, OSError, UnicodeDecodeError) as e:
            print(f"{path}: {e}")
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
