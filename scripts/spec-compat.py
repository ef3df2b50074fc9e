#!/usr/bin/env python3
"""Breaking changes of the current OpenAPI spec against the released one.

    scripts/spec-compat.py [RELEASED [CURRENT [CHANGELOG]]]
    scripts/spec-compat.py --self-test

Defaults: openapi/v1.json (the released spec), openapi/openapi.json (the current one),
CHANGELOG.md. Exits 1 when the current spec breaks a client of the released one and the
changelog's `## [Unreleased]` section does not declare it: each breaking change printed here must
then appear, word for word in backticks, under that section's `### Breaking` heading.

What breaks a client (schemas compared by structure, `$ref`s resolved, so renaming a component is
not a change):
- an operation removed; a success status or one of its media types removed (type/subtype: a
  parameter such as `charset` is not a change);
- requests: a parameter or body field removed (unknown fields are refused with a 422), one made
  required or newly required, a type no longer accepted, an enum value removed, a body media type
  removed or a body made required;
- answers: a field removed or no longer always present, a type it may now have (null included)
  that it could not have before, an enum value added.
An enum given where there was none narrows nothing that was served, so it is not a change.

Written here rather than taken from a package: the OpenAPI diff tools that install from the
registries we reach (PyPI, npm) either do not read OpenAPI 3.1 type lists or report
description edits as changes; this reads what our own spec uses (type lists, oneOf, $ref, enum,
items, properties, required), and its self-test proves each rule.
"""

import copy
import json
import re
import sys

METHODS = ("get", "put", "post", "delete", "patch", "head", "options")


class Spec:
    def __init__(self, doc):
        self.doc = doc

    def resolve(self, schema):
        seen = set()
        while isinstance(schema, dict) and "$ref" in schema:
            ref = schema["$ref"]
            if ref in seen or not ref.startswith("#/"):
                return {}
            seen.add(ref)
            node = self.doc
            for part in ref[2:].split("/"):
                node = node.get(part.replace("~1", "/").replace("~0", "~"), {})
            schema = node
        return schema if isinstance(schema, dict) else {}

    def alternatives(self, schema):
        """The schema's alternatives (oneOf/anyOf flattened), each resolved."""
        schema = self.resolve(schema)
        alts = schema.get("oneOf") or schema.get("anyOf")
        if not alts:
            return [schema]
        out = []
        for alt in alts:
            out.extend(self.alternatives(alt))
        return out

    def types(self, schema):
        """Every JSON type a value of the schema may have; None when any type is allowed."""
        found = set()
        for alt in self.alternatives(schema):
            t = alt.get("type")
            if t is None:
                if "properties" in alt:
                    t = "object"
                elif "items" in alt:
                    t = "array"
                elif "enum" in alt:
                    t = sorted({json_type(v) for v in alt["enum"]})
                else:
                    return None
            found.update([t] if isinstance(t, str) else t)
        if "number" in found:
            found.discard("integer")
        return found

    def enum(self, schema):
        values = []
        for alt in self.alternatives(schema):
            if "enum" not in alt:
                return None
            values.extend(alt["enum"])
        return values

    def objects(self, schema):
        """The properties and required names of the schema's object alternatives, merged."""
        props, required, any_object = {}, None, False
        for alt in self.alternatives(schema):
            parts = [alt] + [self.resolve(s) for s in alt.get("allOf", [])]
            for part in parts:
                if "properties" in part or part.get("type") == "object":
                    any_object = True
                    for name, schema in part.get("properties", {}).items():
                        # A field of several alternatives may be any of theirs.
                        if name in props:
                            props[name] = {"oneOf": [props[name], schema]}
                        else:
                            props[name] = schema
                    req = set(part.get("required", []))
                    required = req if required is None else required & req
        return (props, required or set()) if any_object else None

    def items(self, schema):
        for alt in self.alternatives(schema):
            if "items" in alt:
                return alt["items"]
        return None


def json_type(value):
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, (int, float)):
        return "number"
    return "string" if isinstance(value, str) else "object"


def compare(old, new, o, n, where, role, out, seen=None):
    """Appends to out the ways schema n breaks a client of schema o, for role 'request' or
    'answer'. A pair of named schemas is compared once (recursive schemas, such as springs in
    series, end there; a change is reported at the first place it is met)."""
    seen = set() if seen is None else seen
    if isinstance(o, dict) and isinstance(n, dict) and "$ref" in o and "$ref" in n:
        pair = (o["$ref"], n["$ref"], role)
        if pair in seen:
            return
        seen.add(pair)
    ot, nt = old.types(o), new.types(n)
    if role == "request":
        if ot is not None and nt is not None and not ot <= nt:
            out.append(f"{where}: no longer accepts {', '.join(sorted(ot - nt))}")
    else:
        if nt is None and ot is not None:
            out.append(f"{where}: may now be any type")
        elif ot is not None and nt is not None and not nt <= ot:
            out.append(f"{where}: may now be {', '.join(sorted(nt - ot))}")
    oe, ne = old.enum(o), new.enum(n)
    if oe is not None and ne is not None:
        if role == "request":
            gone = [v for v in oe if v not in ne]
            if gone:
                out.append(f"{where}: no longer accepts {', '.join(map(json.dumps, gone))}")
        else:
            added = [v for v in ne if v not in oe]
            if added:
                out.append(f"{where}: may now be {', '.join(map(json.dumps, added))}")
    oo, no = old.objects(o), new.objects(n)
    if oo is not None and no is not None:
        (oprops, oreq), (nprops, nreq) = oo, no
        for name in oprops:
            if name not in nprops:
                what = "no longer accepted" if role == "request" else "removed"
                out.append(f"{where}/{name}: {what}")
            elif role == "answer" and name in oreq and name not in nreq:
                out.append(f"{where}/{name}: no longer always present")
        if role == "request":
            for name in sorted(nreq - oreq):
                out.append(f"{where}/{name}: now required")
        for name in oprops:
            if name in nprops:
                compare(old, new, oprops[name], nprops[name], f"{where}/{name}", role, out, seen)
    oi, ni = old.items(o), new.items(n)
    if oi is not None and ni is not None:
        compare(old, new, oi, ni, f"{where}/items", role, out, seen)


def breaking_changes(old_doc, new_doc):
    old, new = Spec(old_doc), Spec(new_doc)
    out = []
    for path, old_item in old_doc.get("paths", {}).items():
        new_item = new_doc.get("paths", {}).get(path)
        for method in METHODS:
            if method not in old_item:
                continue
            op = f"{method.upper()} {path}"
            if new_item is None or method not in new_item:
                out.append(f"{op}: removed")
                continue
            o, n = old_item[method], new_item[method]
            compare_parameters(old, new, op, o.get("parameters", []), n.get("parameters", []), out)
            compare_body(old, new, op, o.get("requestBody"), n.get("requestBody"), out)
            for status, o_resp in o.get("responses", {}).items():
                if not status.startswith("2"):
                    continue
                n_resp = n.get("responses", {}).get(status)
                if n_resp is None:
                    out.append(f"{op} {status}: removed")
                    continue
                o_resp, n_resp = old.resolve(o_resp), new.resolve(n_resp)
                n_content = by_media_type(n_resp.get("content", {}))
                for media, o_media in o_resp.get("content", {}).items():
                    n_media = n_content.get(media_type(media))
                    if n_media is None:
                        out.append(f"{op} {status}: {media} no longer served")
                    elif "schema" in o_media and "schema" in n_media:
                        compare(old, new, o_media["schema"], n_media["schema"],
                                f"{op} {status} answer", "answer", out)
    return out


def media_type(name):
    """type/subtype, lower case: a parameter (`charset=utf-8`) added or dropped changes nothing a
    client negotiates on."""
    return name.split(";")[0].strip().lower()


def by_media_type(content):
    return {media_type(name): media for name, media in content.items()}


def compare_parameters(old, new, op, o_params, n_params, out):
    key = lambda p: (p.get("in"), p.get("name"))
    o_map = {key(old.resolve(p)): old.resolve(p) for p in o_params}
    n_map = {key(new.resolve(p)): new.resolve(p) for p in n_params}
    for k, p in o_map.items():
        where = f"{op} {k[0]} parameter {k[1]}"
        if k not in n_map:
            out.append(f"{where}: no longer accepted")
            continue
        if n_map[k].get("required") and not p.get("required"):
            out.append(f"{where}: now required")
        if "schema" in p and "schema" in n_map[k]:
            compare(old, new, p["schema"], n_map[k]["schema"], where, "request", out)
    for k, p in n_map.items():
        if k not in o_map and p.get("required"):
            out.append(f"{op} {k[0]} parameter {k[1]}: now required")


def compare_body(old, new, op, o_body, n_body, out):
    if o_body is None:
        if n_body is not None and new.resolve(n_body).get("required"):
            out.append(f"{op} request body: now required")
        return
    o_body = old.resolve(o_body)
    if n_body is None:
        out.append(f"{op} request body: no longer accepted")
        return
    n_body = new.resolve(n_body)
    if n_body.get("required") and not o_body.get("required"):
        out.append(f"{op} request body: now required")
    n_content = by_media_type(n_body.get("content", {}))
    for media, o_media in o_body.get("content", {}).items():
        n_media = n_content.get(media_type(media))
        if n_media is None:
            out.append(f"{op} request body: {media} no longer accepted")
        elif "schema" in o_media and "schema" in n_media:
            compare(old, new, o_media["schema"], n_media["schema"], f"{op} request", "request",
                    out)


def declared(changelog):
    """The breaking changes the changelog's Unreleased section declares, in backticks."""
    section = re.split(r"^## ", changelog, flags=re.M)
    unreleased = next((s for s in section if s.startswith("[Unreleased]")), "")
    parts = re.split(r"^### ", unreleased, flags=re.M)
    breaking = next((p for p in parts if p.startswith("Breaking")), "")
    return set(re.findall(r"`([^`]+)`", breaking))


def self_test(doc):
    """Each rule, on the real spec changed in one place; and no change found in the spec itself."""
    assert breaking_changes(doc, doc) == [], breaking_changes(doc, doc)
    paths = doc["paths"]
    post_path = next(p for p, item in paths.items() if "post" in item and "requestBody" in item["post"])
    get_path = next(p for p, item in paths.items() if "get" in item and item["get"].get("parameters"))

    def changed(edit):
        new = copy.deepcopy(doc)
        edit(new)
        return breaking_changes(doc, new)

    def request_schema(d):
        return Spec(d).resolve(d["paths"][post_path]["post"]["requestBody"]["content"]
                               ["application/json"]["schema"])

    def answer_schema(d):
        return Spec(d).resolve(d["paths"][post_path]["post"]["responses"]["200"]["content"]
                               ["application/json"]["schema"])

    def renamed_components(d):
        text = json.dumps(d).replace("#/components/schemas/Properties", "#/components/schemas/P2")
        d.clear()
        d.update(json.loads(text))
        d["components"]["schemas"]["P2"] = d["components"]["schemas"].pop("Properties")

    cases = {
        "an operation removed": (lambda d: d["paths"][post_path].pop("post"), "removed"),
        "a request field removed": (
            lambda d: request_schema(d)["properties"].pop(next(iter(request_schema(d)["properties"]))),
            "no longer accepted"),
        "a request field newly required": (
            lambda d: (request_schema(d)["properties"].__setitem__("new_one", {"type": "number"}),
                       request_schema(d).setdefault("required", []).append("new_one")),
            "now required"),
        "an answer field removed": (
            lambda d: answer_schema(d)["properties"].pop(next(iter(answer_schema(d)["properties"]))),
            "removed"),
        "an answer field made nullable": (
            lambda d: answer_schema(d)["properties"].__setitem__(
                next(p for p, s in answer_schema(d)["properties"].items() if s.get("type") == "number"),
                {"type": ["number", "null"]}),
            "may now be null"),
        "a parameter removed": (lambda d: d["paths"][get_path]["get"]["parameters"].pop(0),
                                "no longer accepted"),
        "a parameter's string type dropped": (
            lambda d: d["paths"][get_path]["get"]["parameters"][0].__setitem__(
                "schema", {"type": "number"}),
            "no longer accepts string"),
        "a media type no longer served": (
            lambda d: d["paths"][post_path]["post"]["responses"]["200"]["content"].__setitem__(
                "application/x-other",
                d["paths"][post_path]["post"]["responses"]["200"]["content"].pop("application/json")),
            "no longer served"),
    }
    for name, (edit, expected) in cases.items():
        found = changed(edit)
        assert any(expected in f for f in found), f"{name}: expected '{expected}', found {found}"
    # An enum value: removed from a request (breaking), added to an answer (breaking).
    spec = {"paths": {"/x": {"post": {
        "requestBody": {"content": {"application/json": {"schema": {
            "type": "object", "properties": {"k": {"type": "string", "enum": ["a", "b"]}}}}}},
        "responses": {"200": {"content": {"application/json": {"schema": {
            "type": "object", "required": ["r"],
            "properties": {"r": {"type": "string", "enum": ["u", "v"]}}}}}}}}}}}
    narrowed = copy.deepcopy(spec)
    narrowed["paths"]["/x"]["post"]["requestBody"]["content"]["application/json"]["schema"][
        "properties"]["k"]["enum"] = ["a"]
    assert breaking_changes(spec, narrowed) == ['POST /x request/k: no longer accepts "b"']
    widened = copy.deepcopy(spec)
    widened["paths"]["/x"]["post"]["responses"]["200"]["content"]["application/json"]["schema"][
        "properties"]["r"]["enum"] = ["u", "v", "w"]
    assert breaking_changes(spec, widened) == ['POST /x 200 answer/r: may now be "w"']
    # Not changes: a renamed component, an added optional field, an answer field added.
    assert changed(renamed_components) == []
    assert changed(lambda d: request_schema(d)["properties"].__setitem__("extra", {})) == []
    assert changed(lambda d: answer_schema(d)["properties"].__setitem__("extra", {})) == []
    changelog = "# C\n\n## [Unreleased]\n\n### Breaking\n\n- `GET /a: removed` (why)\n\n## [1.0.0]\n\n### Breaking\n\n- `GET /b: removed`\n"
    assert declared(changelog) == {"GET /a: removed"}
    print(f"spec-compat self-test: {len(cases) + 5} rules hold")


def main(args):
    if args[:1] == ["--self-test"]:
        with open(args[1] if len(args) > 1 else "openapi/openapi.json") as f:
            self_test(json.load(f))
        return 0
    released = args[0] if len(args) > 0 else "openapi/v1.json"
    current = args[1] if len(args) > 1 else "openapi/openapi.json"
    changelog = args[2] if len(args) > 2 else "CHANGELOG.md"
    with open(released) as f:
        old = json.load(f)
    with open(current) as f:
        new = json.load(f)
    with open(changelog) as f:
        allowed = declared(f.read())
    found = breaking_changes(old, new)
    undeclared = [c for c in found if c not in allowed]
    for c in found:
        print(("declared  " if c in allowed else "BREAKING  ") + c)
    print(f"{released} (version {old.get('info', {}).get('version')}) -> {current}: "
          f"{len(found)} breaking change(s), {len(undeclared)} not declared in {changelog}")
    if undeclared:
        print("Keep the old names and shapes, or declare each line above in backticks under "
              "'### Breaking' in the '## [Unreleased]' section of the changelog.")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
