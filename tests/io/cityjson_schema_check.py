#!/usr/bin/env python3
"""Validates CityJSON files (.city.json, or .city.jsonl line by line) against the CityJSON 2.0 schemas, offline: the
schemas reference each other by $id, so the validator gets a local store of them. Prints one line per file and exits
1 when any file has a schema error.
    usage: cityjson_schema_check.py SCHEMA_DIR FILE..."""
import json
import pathlib
import sys
import warnings

import jsonschema

warnings.simplefilter("ignore", DeprecationWarning)  # RefResolver: newer jsonschema prefers `referencing`


def validator(schemas, name):
    store = {}
    for p in pathlib.Path(schemas).glob("*.json"):
        s = json.loads(p.read_text())
        store[s.get("$id", p.name)] = s
        store[p.name] = s
    root = json.loads((pathlib.Path(schemas) / name).read_text())
    resolver = jsonschema.RefResolver(base_uri=root.get("$id", ""), referrer=root, store=store)
    return jsonschema.Draft7Validator(root, resolver=resolver)


def main():
    schemas, files = sys.argv[1], sys.argv[2:]
    whole, feature = validator(schemas, "cityjson.schema.json"), validator(schemas, "cityjsonfeature.schema.json")
    failed = False
    for f in files:
        lines = pathlib.Path(f).read_text().splitlines() if f.endswith(".jsonl") else [pathlib.Path(f).read_text()]
        errors = []
        for i, line in enumerate(lines):
            doc = json.loads(line)
            check = feature if doc.get("type") == "CityJSONFeature" else whole
            errors += [f"line {i + 1}: {e.message}" for e in check.iter_errors(doc)]
        print(f"{f}: {len(lines)} documents, {len(errors)} schema errors")
        for e in errors[:10]:
            print("  " + e)
        failed = failed or bool(errors)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
