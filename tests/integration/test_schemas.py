"""Every file format has a JSON Schema in assets_schema/: the schemas are valid, the examples
beside them validate, and what gesturegen itself writes validates."""
import json
import pathlib
import unittest

import jsonschema

import gesturegen
from gesturegen_testing import SOURCE_DIR, scratch, wobbling_dir_vecs

SCHEMA_DIR = SOURCE_DIR / "assets_schema"
BASE_URI = "https://gesturegen.example/schemas/"


def load_schemas():
    schemas = {}
    for path in sorted(SCHEMA_DIR.glob("*.schema.json")):
        schemas[path.name] = json.loads(path.read_text())
    return schemas


def validator_for(name, schemas):
    # Schemas refer to each other by file name relative to BASE_URI.
    store = {}
    for file_name, schema in schemas.items():
        store[BASE_URI + file_name] = schema
        if "$id" in schema:
            store[schema["$id"]] = schema
    schema = schemas[name]
    def offline(uri):  # every schema is local; never reach for the network
        raise AssertionError(f"{name} refers to {uri}, which is not a schema in assets_schema/")
    resolver = jsonschema.RefResolver(base_uri=schema.get("$id", BASE_URI + name), referrer=schema,
                                      store=store, handlers={"http": offline, "https": offline})
    return jsonschema.Draft202012Validator(schema, resolver=resolver)


class Schemas(unittest.TestCase):
    def setUp(self):
        self.schemas = load_schemas()

    def test_every_schema_is_a_valid_draft_2020_12_schema(self):
        self.assertIn("clip.schema.json", self.schemas)
        for name, schema in self.schemas.items():
            with self.subTest(name):
                jsonschema.Draft202012Validator.check_schema(schema)

    def test_examples_validate_against_their_schema(self):
        examples = sorted((SCHEMA_DIR / "examples").glob("*.json"))
        self.assertTrue(examples)
        for example in examples:
            kind = example.name.split(".")[-2]  # minimal.clip.json → clip
            with self.subTest(example.name):
                self.assertIn(f"{kind}.schema.json", self.schemas, "an example without a schema")
                validator_for(f"{kind}.schema.json", self.schemas).validate(json.loads(example.read_text()))

    def test_every_bundled_model_config_validates(self):
        configs = sorted((SOURCE_DIR / "assets" / "configs").glob("*.json"))
        self.assertGreaterEqual(len(configs), 7)  # the paper's six, the ablation, tiny, demo
        validator = validator_for("model_config.schema.json", self.schemas)
        for config in configs:
            with self.subTest(config.name):
                validator.validate(json.loads(config.read_text()))

    def test_the_minimal_clip_example_is_read_by_gesturegen(self):
        clip = gesturegen.read_clip(str(SCHEMA_DIR / "examples" / "minimal.clip.json"))
        self.assertEqual(clip["dir_vecs"].shape, (1, 9, 3))

    def test_written_clips_validate(self):
        path = scratch(self) / "w.clip.json"
        gesturegen.write_clip(str(path), wobbling_dir_vecs(12, seed=1), audio="a.wav",
                              transcript=[{"word": "so", "start": 0.0, "end": 0.2}],
                              provenance={"model": "m", "seed": 1, "memory_mode": "static"})
        validator_for("clip.schema.json", self.schemas).validate(json.loads(path.read_text()))

    def test_the_schema_rejects_what_the_reader_rejects(self):
        bad = {"format": "gesturegen-clip", "version": 1, "fps": 15, "skeleton": "ted10",
               "frame": "dataset", "dir_vecs": [[[0, 1, 0]] * 8]}
        with self.assertRaises(jsonschema.ValidationError):
            validator_for("clip.schema.json", self.schemas).validate(bad)

    def test_the_schemas_refuse_an_unknown_key_as_the_readers_do(self):
        """Our own formats refuse keys they do not know, in the reader and in the schema alike;
        a clip's provenance and the words of a transcript (which many tools write) stay open."""
        clip = json.loads((SCHEMA_DIR / "examples" / "minimal.clip.json").read_text())
        study = json.loads((SCHEMA_DIR / "examples" / "two_systems.study.json").read_text())
        bonemap = json.loads((SOURCE_DIR / "assets" / "rigs" / "default.bonemap.json").read_text())
        words = [{"word": "so", "start": 0.0, "end": 0.2, "source": "dictionary"}]
        accepted = {
            "clip.schema.json": [{**clip, "provenance": {"source": "ted-gesture", "vid": "v"}}],
            "study.schema.json": [study],
            "bonemap.schema.json": [bonemap],
            "transcript.schema.json": [words, [{**words[0], "score": 0.9}],
                                       {"language": "en", "words": [{**words[0], "alignedWord": "so"}]}],
        }
        refused = {
            "clip.schema.json": [{**clip, "fsp": 15}, {**clip, "audio": {"path": "a.wav", "offset": 0}}],
            "study.schema.json": [{**study, "resolutoin": [640, 480]},
                                  {**study, "conditions": [{**study["conditions"][0], "lable": "x"}] + study["conditions"][1:]}],
            "bonemap.schema.json": [{**bonemap, "contorls": {}}],
            "transcript.schema.json": [[{"word": "so", "strat": 0.0, "end": 0.2}]],
        }
        for name, documents in accepted.items():
            for document in documents:
                with self.subTest(name, accepted=document):
                    validator_for(name, self.schemas).validate(document)
        for name, documents in refused.items():
            for document in documents:
                with self.subTest(name, refused=document):
                    with self.assertRaises(jsonschema.ValidationError):
                        validator_for(name, self.schemas).validate(document)
        # The reader says the same of the misspelt clip, naming the file and the key.
        path = scratch(self) / "typo.clip.json"
        path.write_text(json.dumps({**clip, "fsp": 15}))
        with self.assertRaisesRegex(ValueError, r"typo\.clip\.json: fsp: is not a known setting"):
            gesturegen.read_clip(str(path))


if __name__ == "__main__":
    unittest.main()
