#!/usr/bin/python3
"""The JSON Schemas agree with the field lists: for every settings struct a schema describes,
each field (from `ird defaults`) is a property of the same type and range, and the schema
has no property the list (or the reader's hand-read keys) does not know.

Usage: fields_match.py IRD_CLI SCHEMA_DIR
"""
import json
import os
import subprocess
import sys

cli, schema_dir = sys.argv[1], sys.argv[2]
lists = json.loads(subprocess.check_output([cli, "defaults"]))

# struct -> [(schema, JSON pointer of the object holding its fields, keys read by hand[,
# list fields the file may not give])]. ArmSpec/PlannerOptions (no arm schema for a whole
# world) have none.
TARGETS = {
    "ExperimentConfig": [("experiment", "", {"format", "training", "truth", "prior"})],
    "StudyConfig": [("study", "", {"format", "kind", "training", "truth", "prior", "models", "joint_normalisers",
                                   "slider", "environments", "features_per_environment", "factorial",
                                   "reference_domain"}, {"generator.count"})],
    "DesignerOptions": [("experiment", "/properties/designer", set()),
                        ("study", "/properties/boltzmann", set())],
    "TrainingSetOptions": [("study", "/properties/generator", set(), {"count"})],
    "SamplerOptions": [("experiment", "/properties/sampler", set()),
                       ("project", "/properties/inference/properties/sampler", set())],
    "RiskAverseOptions": [("experiment", "/properties/risk_averse", set()),
                          ("project", "/properties/inference/properties/risk_averse", set())],
    "GridSpec": [("environments", "/$defs/grid_domain", {"kind", "terrains"})],
    "ProjectSettings": [("project", "", {"format", "id", "title", "world"})],
    "PreviewSettings": [("project", "/properties/preview", set())],
    "InferenceSettings": [("project", "/properties/inference", set())],
    "StudySettings": [("project", "/properties/study", set())],
}
RANGE_KEYS = {"minimum": "minimum", "maximum": "maximum", "above": "exclusiveMinimum", "below": "exclusiveMaximum"}
TYPES = {"integer": "integer", "seed": "integer", "number": "number", "boolean": "boolean", "string": "string"}

failures = 0


def fail(msg):
    global failures
    failures += 1
    print("FAIL  " + msg)


def at(node, pointer):
    for part in [p for p in pointer.split("/") if p]:
        node = node[part]
    return node


for struct, targets in TARGETS.items():
    if struct not in lists:
        fail(f"{struct}: not in `ird defaults`")
        continue
    fields = lists[struct]["fields"]
    for target in targets:
        schema_name, pointer, by_hand = target[:3]
        omitted = target[3] if len(target) > 3 else set()
        where = f"{schema_name}.schema.json#{pointer} ({struct})"
        before = failures
        with open(os.path.join(schema_dir, schema_name + ".schema.json")) as f:
            obj = at(json.load(f), pointer)
        known = set()  # schema paths the list or the reader accounts for
        for field in fields:
            if field["name"] in omitted:
                continue
            parts = field["name"].split(".")
            node = obj
            for i, part in enumerate(parts):
                props = node.get("properties", {})
                if part not in props:
                    node = None
                    break
                known.add(".".join(parts[: i + 1]))
                node = props[part]
            if node is None:
                fail(f"{where}: no property {field['name']}")
                continue
            if field["type"] == "choice":
                if node.get("enum") != field["choices"]:
                    fail(f"{where}: {field['name']}: enum {node.get('enum')} != {field['choices']}")
                continue
            if node.get("type") != TYPES[field["type"]]:
                fail(f"{where}: {field['name']}: type {node.get('type')} != {TYPES[field['type']]}")
            want = {RANGE_KEYS[k]: field[k] for k in RANGE_KEYS if k in field}
            if field["type"] == "seed":
                want = {"minimum": 0}
            have = {k: node[k] for k in RANGE_KEYS.values() if k in node}
            if have != want:
                fail(f"{where}: {field['name']}: range {have} != the list's {want} ({field['expected']})")
        # Every property of the object (and of its sections) is known.
        def walk(node, prefix):
            for name, sub in node.get("properties", {}).items():
                path = prefix + name
                if prefix == "" and name in by_hand:
                    continue
                if path not in known:
                    fail(f"{where}: property {path} is not in {struct}'s field list")
                elif isinstance(sub, dict) and "properties" in sub:
                    walk(sub, path + ".")
        walk(obj, "")
        if failures == before:
            print(f"ok    {where}")
sys.exit(1 if failures else 0)
