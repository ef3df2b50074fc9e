#!/usr/bin/env python3
"""Every analysis through the Python client generated from the committed spec.

    check_python_client.py CLIENT_DIR SPEC BASE_URL

CLIENT_DIR holds the package `openapi-python-client generate` wrote (its name: the folder's).
Each analysis is sent its spec example through the client's `sync_detailed`, and the answer must
parse into the typed model the spec names, leaving nothing in any model's
`additional_properties`, and serialise back (`to_dict`) to exactly the JSON the server sent.
Then one batch of every analysis, whose results must parse into each analysis's own result type.
"""

import importlib
import json
import pathlib
import sys


def leftovers(value, at="answer"):
    """Where a parsed model kept fields its schema does not name."""
    found = []
    extra = getattr(value, "additional_properties", None)
    if extra:
        found.append(f"{at}: {sorted(extra)}")
    if hasattr(value, "__attrs_attrs__"):
        for field in value.__attrs_attrs__:
            if field.name != "additional_properties":
                found += leftovers(getattr(value, field.name), f"{at}.{field.name}")
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            found += leftovers(item, f"{at}[{i}]")
    return found


def main(client_dir, spec_path, base_url):
    client_dir = pathlib.Path(client_dir).resolve()
    sys.path.insert(0, str(client_dir.parent))
    package = client_dir.name
    client_module = importlib.import_module(f"{package}.client")
    models = importlib.import_module(f"{package}.models")
    spec = json.loads(pathlib.Path(spec_path).read_text())
    schemas = spec["components"]["schemas"]
    client = client_module.Client(base_url=base_url, raise_on_unexpected_status=True, timeout=60)

    def component(ref):
        return ref["$ref"].rsplit("/", 1)[-1]

    failures = []
    batch_items = []
    analyses = [p[len("/v1/"):] for p, item in spec["paths"].items()
                if p.startswith("/v1/") and "post" in item and p != "/v1/batch"]
    for analysis in analyses:
        post = spec["paths"][f"/v1/{analysis}"]["post"]
        request_name = component(post["requestBody"]["content"]["application/json"]["schema"])
        answer_name = component(post["responses"]["200"]["content"]["application/json"]["schema"])
        example = schemas[request_name]["example"]
        batch_items.append({"analysis": analysis, "input": example})
        route = importlib.import_module(f"{package}.api.analyses.{analysis.replace('-', '_')}")
        body = getattr(models, request_name).from_dict(example)
        response = route.sync_detailed(client=client, body=body)
        parsed = response.parsed
        if response.status_code != 200 or not isinstance(parsed, getattr(models, answer_name)):
            failures.append(f"{analysis}: {response.status_code} {type(parsed).__name__} {response.content[:300]!r}")
            continue
        failures += [f"{analysis}: kept {where}" for where in leftovers(parsed)]
        if parsed.to_dict() != json.loads(response.content):
            failures.append(f"{analysis}: the typed answer does not serialise back to the served JSON")
        print(f"ok  {analysis}: {answer_name}")

    batch = importlib.import_module(f"{package}.api.analyses.batch")
    response = batch.sync_detailed(client=client, body=models.BatchRequest.from_dict({"items": batch_items}))
    parsed = response.parsed
    if response.status_code != 200 or not isinstance(parsed, models.BatchResponse):
        failures.append(f"batch: {response.status_code} {response.content[:300]!r}")
    else:
        for item, result in zip(batch_items, parsed.results):
            name = "".join(w.capitalize() for w in item["analysis"].split("-"))
            post = spec["paths"][f"/v1/{item['analysis']}"]["post"]
            answer = getattr(models, component(post["responses"]["200"]["content"]["application/json"]["schema"]))
            if type(result).__name__ != f"{name}Result" or not isinstance(result.body, answer):
                failures.append(f"batch {item['analysis']}: parsed as {type(result).__name__} with {type(result.body).__name__}")
        failures += [f"batch: kept {where}" for where in leftovers(parsed)]
        if parsed.to_dict() != json.loads(response.content):
            failures.append("batch: the typed answer does not serialise back to the served JSON")
        print(f"ok  batch of {len(batch_items)}: every result typed")

    for failure in failures:
        print("FAIL", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
