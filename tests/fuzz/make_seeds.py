"""Writes the fuzz targets' seed corpora, tests/fuzz/seeds/TARGET/*, from the project's own
examples (assets_schema/examples, assets/configs, the bundled bone map and demo model's header)
and from files gesturegen's own writers produce, kept small (a fuzzer mutates best from small
valid inputs). Never from the third-party samples in ../shared.

    /usr/bin/python3 tests/fuzz/make_seeds.py [--cli build/bin/gesturegen]

The CLI (any build, with or without libtorch) writes the BVH and study-key seeds; everything else
is written here byte by byte. Re-running replaces the folders with the same files, but for the
Ogg seed (sox gives each Ogg stream a random serial number)."""
import argparse
import base64
import json
import math
import pathlib
import shutil
import struct
import subprocess
import tempfile
import wave

SOURCE = pathlib.Path(__file__).resolve().parents[2]
SEEDS = SOURCE / "tests" / "fuzz" / "seeds"
EXAMPLES = SOURCE / "assets_schema" / "examples"

# ted10 mean pose directions (DESIGN §4), normalised: a valid frame for clips.
MEAN_DIR_VEC = [(0.0154009, -0.9690125, -0.0884354), (-0.0022264, -0.8655276, 0.4342174),
                (-0.0035145, -0.8755367, -0.4121039), (-0.9236511, 0.3061306, -0.0012415),
                (-0.5155854, 0.8129665, 0.0871897), (0.2348464, 0.1846561, 0.8091402),
                (0.9271948, 0.2960011, -0.013189), (0.5233978, 0.8092403, 0.0725451),
                (-0.2037076, 0.1924306, 0.8196916)]


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [round(c / n, 4) for c in v]


def put(target, name, data):
    folder = SEEDS / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode("utf-8"))


def clip_document(frames=3, **extra):
    poses = []
    for f in range(frames):
        poses.append([unit((x + 0.05 * math.sin(f + j), y, z)) for j, (x, y, z) in enumerate(MEAN_DIR_VEC)])
    return {"format": "gesturegen-clip", "version": 1, "fps": 15, "skeleton": "ted10", "frame": "dataset",
            "dir_vecs": poses, **extra}


# ---------------------------------------------------------------------------------------------
# Audio: 16-bit PCM as write_wav writes it, other PCM widths, channels and rates, and the cut-short
# header of the regression test.

def pcm_wav(samples, rate=16000, channels=1, width=2, declared=None):
    frames = bytearray()
    for s in samples:
        for c in range(channels):
            value = s if c == 0 else -s
            if width == 1:
                frames += struct.pack("<B", int(128 + 127 * value))
            elif width == 2:
                frames += struct.pack("<h", int(32767 * value))
            elif width == 3:
                frames += struct.pack("<i", int(8388607 * value))[:3]
            else:
                frames += struct.pack("<i", int(2147483647 * value))
    data_bytes = len(frames) if declared is None else declared
    fmt = struct.pack("<HHIIHH", 1, channels, rate, rate * channels * width, channels * width, 8 * width)
    riff = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"data" + struct.pack("<I", data_bytes) + frames
    return b"RIFF" + struct.pack("<I", min(0xFFFFFFFF, len(riff) - len(frames) + data_bytes)) + riff


def float_wav(samples, rate=8000):
    frames = b"".join(struct.pack("<f", s) for s in samples)
    fmt = struct.pack("<HHIIHH", 3, 1, rate, rate * 4, 4, 32)
    body = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"data" + struct.pack("<I", len(frames)) + frames
    return b"RIFF" + struct.pack("<I", len(body)) + body


def audio_seeds():
    tone = [0.5 * math.sin(2 * math.pi * 440 * i / 16000) for i in range(160)]
    put("wav", "mono_16k_int16.wav", pcm_wav(tone))
    put("wav", "stereo_8k_uint8.wav", pcm_wav(tone[:80], rate=8000, channels=2, width=1))
    put("wav", "mono_44k_int24.wav", pcm_wav(tone[:100], rate=44100, width=3))
    put("wav", "quad_22k_int32.wav", pcm_wav(tone[:40], rate=22050, channels=4, width=4))
    put("wav", "mono_8k_float.wav", float_wav(tone[:80]))
    put("wav", "cut_short_header.wav", pcm_wav(tone[:32], declared=0xFFFFFFF0))
    with tempfile.TemporaryDirectory() as tmp:
        source = pathlib.Path(tmp) / "tone.wav"
        source.write_bytes(pcm_wav(tone))
        for extension in ("flac", "ogg"):
            out = pathlib.Path(tmp) / f"tone.{extension}"
            if shutil.which("sox") and subprocess.run(["sox", str(source), str(out)], capture_output=True).returncode == 0:
                put("wav", f"mono_16k.{extension}", out.read_bytes())


# ---------------------------------------------------------------------------------------------
# Transcripts: JSON (both forms), TextGrids (Praat's long and short text forms, UTF-8 and UTF-16),
# plain text.

WORDS = [("so", 0.0, 0.3), ("", 0.3, 0.45), ("when", 0.45, 0.8), ("caf\u00e9", 0.8, 1.2)]


def textgrid_long(words):
    lines = ['File type = "ooTextFile"', 'Object class = "TextGrid"', "", "xmin = 0", f"xmax = {words[-1][2]}",
             "tiers? <exists>", "size = 2", "item []:"]
    lines += ["    item [1]:", '        class = "IntervalTier"', '        name = "words"', "        xmin = 0",
              f"        xmax = {words[-1][2]}", f"        intervals: size = {len(words)}"]
    for i, (w, a, b) in enumerate(words, 1):
        lines += [f"        intervals [{i}]:", f"            xmin = {a}", f"            xmax = {b}",
                  f'            text = "{w}"']
    lines += ["    item [2]:", '        class = "TextTier"', '        name = "events"', "        xmin = 0",
              f"        xmax = {words[-1][2]}", "        points: size = 1", "        points [1]:",
              "            number = 0.5", '            mark = "a ""quoted"" mark"']
    return "\n".join(lines) + "\n"


def textgrid_short(words):
    lines = ['File type = "ooTextFile"', 'Object class = "TextGrid"', "", "0", str(words[-1][2]), "<exists>", "1",
             '"IntervalTier"', '"phones"', "0", str(words[-1][2]), str(len(words))]
    for w, a, b in words:
        lines += [str(a), str(b), f'"{w}"']
    return "\n".join(lines) + "\n"


def transcript_seeds():
    array = [{"word": w, "start": a, "end": b} for w, a, b in WORDS]
    for target in ("transcript_json", "transcript_file"):
        put(target, "words.transcript.json", (EXAMPLES / "words.transcript.json").read_bytes())
        put(target, "array.json", json.dumps(array))
        put(target, "object.json", json.dumps({"language": "en", "words": array}))
    for target in ("textgrid", "transcript_file"):
        put(target, "long.TextGrid", textgrid_long(WORDS))
        put(target, "short.TextGrid", textgrid_short(WORDS))
    put("transcript_file", "long_utf16le.TextGrid", b"\xff\xfe" + textgrid_long(WORDS).encode("utf-16-le"))
    put("transcript_file", "short_utf16be.TextGrid", b"\xfe\xff" + textgrid_short(WORDS).encode("utf-16-be"))
    sentence = (SOURCE / "assets" / "demo" / "sentence.txt").read_text()
    put("transcript_file", "sentence.txt", sentence)
    put("transcript_file", "sentence_bom.txt", b"\xef\xbb\xbf" + sentence.encode())
    put("transcript_file", "sentence_utf16le_nobom.txt", sentence.encode("utf-16-le"))
    put("transcript_file", "punctuation.txt", "Well -- it's \u201cfine\u201d, isn't it? Yes!\n")


# ---------------------------------------------------------------------------------------------
# Clips, bone maps, model configs.

def gesture_dictionary_seeds():
    put("gesture_dictionary", "pointing.dict.json", (EXAMPLES / "pointing.dict.json").read_bytes())
    entry = {"phrase": "Over, there!", "dir_vecs": clip_document(4)["dir_vecs"], "stroke": 2, "hand": "either",
             "strength": 0.5, "offset": -3, "enabled": False, "threshold": 0.8,
             "source": {"file": "take.bvh", "kind": "bvh", "frames": [10, 18], "stroke": 14, "fps": 30}}
    put("gesture_dictionary", "full.dict.json", json.dumps({
        "format": "gesturegen-gesture-dictionary", "version": 1,
        "entries": [entry, {"phrase": "big", "dir_vecs": clip_document(3)["dir_vecs"], "stroke": 0}]}))


def json_seeds():
    gesture_dictionary_seeds()
    put("clip", "minimal.clip.json", (EXAMPLES / "minimal.clip.json").read_bytes())
    put("clip", "full.clip.json", json.dumps(clip_document(
        4, frame="gltf", audio={"path": "speech.wav", "offset_s": 0.5},
        transcript=[{"word": w, "start": a, "end": b} for w, a, b in WORDS if w],
        provenance={"model": "demo", "seed": 1, "memory": "dynamic"})))
    put("bone_map", "default.bonemap.json", (SOURCE / "assets" / "rigs" / "default.bonemap.json").read_bytes())
    put("bone_map", "mixamo.bonemap.json", json.dumps({"format": "gesturegen-bonemap", "version": 1, "joints": {
        "spine": "mixamorig:Spine2", "neck": "mixamorig:Neck", "nose": None, "head": "mixamorig:Head",
        "l_shoulder": "mixamorig:LeftArm", "l_elbow": "mixamorig:LeftForeArm", "l_wrist": "mixamorig:LeftHand",
        "r_shoulder": "mixamorig:RightArm", "r_elbow": "mixamorig:RightForeArm", "r_wrist": "#12"}}))
    for config in sorted((SOURCE / "assets" / "configs").glob("*.json")):
        put("model_config", config.name, config.read_bytes())


# ---------------------------------------------------------------------------------------------
# Checkpoints: the bundled demo model's own metadata over small tensors, and a plain file of
# every dtype.

def safetensors(tensors, metadata):
    header, blobs, offset = {}, [], 0
    for name, (dtype, shape, data) in tensors.items():
        header[name] = {"dtype": dtype, "shape": shape, "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    if metadata is not None:
        header["__metadata__"] = metadata
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-(len(text) + 8) % 8)
    return struct.pack("<Q", len(text)) + text + b"".join(blobs)


def checkpoint_seeds():
    demo = (SOURCE / "assets" / "models" / "demo.safetensors").read_bytes()
    (length,) = struct.unpack("<Q", demo[:8])
    metadata = json.loads(demo[8:8 + length])["__metadata__"]
    small = {"generator.decoder.weight": ("F32", [2, 3], struct.pack("<6f", *range(6))),
             "dictionary.ages": ("I64", [2], struct.pack("<2q", 0, 3))}
    put("checkpoint", "demo_metadata.safetensors", safetensors(small, metadata))
    dtypes = {"f64": ("F64", [1], struct.pack("<d", 1.5)), "f16": ("F16", [2], b"\x00\x3c\x00\xc0"),
              "i32": ("I32", [1, 1], struct.pack("<i", -7)), "u8": ("U8", [3], b"\x01\x02\x03"),
              "i8": ("I8", [1], b"\xff"), "bool": ("BOOL", [2], b"\x01\x00"), "empty": ("F32", [0, 4], b"")}
    put("checkpoint", "every_dtype.safetensors", safetensors(dtypes, {"format": "other"}))
    put("checkpoint", "no_metadata.safetensors", safetensors({"x": ("F32", [1], struct.pack("<f", 2.0))}, None))


# ---------------------------------------------------------------------------------------------
# Motion capture: BVH as our exporter writes it, and a Z-up file with an End Site and a
# six-channel root, as mocap tools write them.

def bvh_seeds(cli, tmp):
    clip = tmp / "seed.clip.json"
    clip.write_text(json.dumps(clip_document(3)))
    out = tmp / "seed.bvh"
    subprocess.run([cli, "export-bvh", "--clip", clip, "--out", out], check=True, capture_output=True)
    put("bvh", "exported.bvh", out.read_bytes())
    # (name, parent, offset, channels): Z up, centimetres, CRLF line ends, a joint glued to its brace.
    joints = [("Hips", -1, (0, 0, 90), 6), ("Spine", 0, (0, 0, 20), 3), ("Neck", 1, (0, 0, 30), 3),
              ("Head", 2, (0, 0, 10), 3), ("LeftArm", 1, (15, 0, 25), 3), ("LeftForeArm", 4, (28, 0, 0), 1),
              ("LeftHand", 5, (25, 0, 0), 3), ("RightArm", 1, (-15, 0, 25), 3), ("RightForeArm", 7, (-28, 0, 0), 1),
              ("RightHand", 8, (-25, 0, 0), 3)]
    names = {6: "Xposition Yposition Zposition Zrotation Xrotation Yrotation", 3: "Zrotation Xrotation Yrotation",
             1: "Zrotation"}
    lines = ["HIERARCHY"]

    def write(j, depth):
        name, _, offset, channels = joints[j]
        pad = "\t" * depth
        lines.append(f"{pad}{'ROOT' if depth == 0 else 'JOINT'} {name}" + ("{" if name == "Neck" else ""))
        if name != "Neck":
            lines.append(pad + "{")
        lines.append(f"{pad}\tOFFSET {offset[0]} {offset[1]} {offset[2]}")
        lines.append(f"{pad}\tCHANNELS {channels} {names[channels]}")
        children = [c for c, joint in enumerate(joints) if joint[1] == j]
        for c in children:
            write(c, depth + 1)
        if not children:
            lines.extend([f"{pad}\tEnd Site", pad + "\t{", f"{pad}\t\tOFFSET 0 0 {5 + j}", pad + "\t}"])
        lines.append(pad + "}")

    write(0, 0)
    width = sum(j[3] for j in joints)
    frames = [" ".join(["0", "0", "90"] + ["0"] * (width - 3)),
              " ".join(["+1", "-0.5", "90.5", "1e1"] + [str(5 * (k % 3)) for k in range(width - 4)])]
    lines += ["MOTION", "Frames: 2", "Frame Time: 0.0333333"] + frames + [""]
    put("bvh", "zup_end_site.bvh", "\r\n".join(lines))


# ---------------------------------------------------------------------------------------------
# glTF rigs: a small skinned ted10-like skeleton as .gltf (data: URI) and .glb (BIN chunk).

def gltf_rig():
    names = ["root", "spine", "neck", "head", "shoulder.L", "upper_arm.L", "forearm.L", "hand.L",
             "shoulder.R", "upper_arm.R", "forearm.R", "hand.R"]
    parents = [-1, 0, 1, 2, 1, 4, 5, 6, 1, 8, 9, 10]
    offsets = [(0, 1, 0), (0, 0.2, 0), (0, 0.3, 0), (0, 0.15, 0), (0.05, 0.25, 0), (0.15, 0, 0), (0.3, 0, 0),
               (0.25, 0, 0), (-0.05, 0.25, 0), (-0.15, 0, 0), (-0.3, 0, 0), (-0.25, 0, 0)]
    nodes = []
    for i, name in enumerate(names):
        node = {"name": name, "translation": list(offsets[i])}
        children = [c for c, p in enumerate(parents) if p == i]
        if children:
            node["children"] = children
        nodes.append(node)
    nodes[6]["rotation"] = [0, 0, 0.0998, 0.995]
    nodes[10]["scale"] = [1, 1, 1]
    nodes.append({"name": "armature", "children": [0], "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})
    world, matrices = [], b""
    for i in range(len(names)):
        p = parents[i]
        w = tuple(a + b for a, b in zip(world[p], offsets[i])) if p >= 0 else offsets[i]
        world.append(w)
        matrices += struct.pack("<16f", 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -w[0], -w[1], -w[2], 1)
    document = {"asset": {"version": "2.0", "generator": "gesturegen make_seeds.py"}, "scene": 0,
                "scenes": [{"nodes": [len(names)]}], "nodes": nodes,
                "skins": [{"joints": list(range(len(names))), "inverseBindMatrices": 0, "skeleton": 0}],
                "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(names), "type": "MAT4"}],
                "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(matrices)}],
                "buffers": [{"byteLength": len(matrices)}]}
    return document, matrices


def gltf_seeds():
    document, binary = gltf_rig()
    embedded = json.loads(json.dumps(document))
    embedded["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
    put("gltf", "rig.gltf", json.dumps(embedded))
    text = json.dumps(document, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    put("gltf", "rig.glb", b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks)


# ---------------------------------------------------------------------------------------------
# Studies: the schema example, the key `gesturegen study prepare` writes for it, and answer files
# as the questionnaire exports them for the key the answers target uses.

def study_seeds(cli, tmp):
    put("study_spec", "two_systems.study.json", (EXAMPLES / "two_systems.study.json").read_bytes())
    names = ["proposed", "trimodal", "seq2seq"]
    for name in names:
        (tmp / f"{name}.clip.json").write_text(json.dumps(clip_document(2)))
    (tmp / "speech.wav").write_bytes(pcm_wav([0.0] * 160))
    spec = {"format": "gesturegen-study", "version": 1, "audio": "speech.wav",
            "conditions": [{"name": n, "clip": f"{n}.clip.json", "e_div": 10.0 + i} for i, n in enumerate(names)],
            "seed": 7, "stickman": True, "bonemap": "mixamo", "character": "default"}
    (tmp / "three.study.json").write_text(json.dumps(spec))
    put("study_spec", "three.study.json", json.dumps(spec))
    subprocess.run([cli, "study", "prepare", "--study", tmp / "three.study.json", "--out", tmp / "study"],
                   check=True, capture_output=True)
    key = json.loads((tmp / "study" / "key.json").read_text())
    put("study_spec", "three.key.json", json.dumps(key))
    choices = ["A", "B", "same", None]
    answers = [{"pair": pair["id"], "diversity": "AB"[i % 2], "human_likeness": choices[i % 4],
                "smoothness": choices[(i + 1) % 4]} for i, pair in enumerate(key["pairs"])]
    put("study_answers", "rater1.json", json.dumps({"format": "gesturegen-study-answers", "version": 1,
                                                     "rater": "r1", "answers": answers}))
    put("study_answers", "diversity_only.json", json.dumps({"format": "gesturegen-study-answers", "version": 1,
                                                            "answers": [{"pair": key["pairs"][0]["id"],
                                                                         "diversity": "B"}]}))


# ---------------------------------------------------------------------------------------------
# Text for the MiniLM tokenizer: the demo sentence, the transcripts' words, and the scripts and
# marks its normalisation treats specially (accents, CJK, combining marks, controls, emoji).

def wordpiece_seeds():
    put("wordpiece", "sentence.txt", (SOURCE / "assets" / "demo" / "sentence.txt").read_text())
    put("wordpiece", "words.txt", " ".join(w for w, _, _ in WORDS if w))
    put("wordpiece", "unicode.txt", "Caf\u00e9 na\u0308ive \u65e5\u672c\u8a9e \u3042\u30ac \u200bzero\ufeff "
                                    "\U0001F600 \u00c5ngstr\u00f6m [MASK] [CLS]x don't -- \u201cquoted\u201d")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", default=str(SOURCE / "build" / "bin" / "gesturegen"))
    args = parser.parse_args()
    shutil.rmtree(SEEDS, ignore_errors=True)
    audio_seeds()
    transcript_seeds()
    json_seeds()
    checkpoint_seeds()
    gltf_seeds()
    wordpiece_seeds()
    with tempfile.TemporaryDirectory() as tmp:
        bvh_seeds(args.cli, pathlib.Path(tmp))
        study_seeds(args.cli, pathlib.Path(tmp))
    for folder in sorted(SEEDS.iterdir()):
        files = list(folder.iterdir())
        print(f"{folder.name}: {len(files)} seeds, {sum(f.stat().st_size for f in files)} bytes")


if __name__ == "__main__":
    main()
