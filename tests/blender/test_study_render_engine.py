"""One study condition video rendered in this Blender through scripts/render_study.py's own scene
(build_scene) and output settings (configure_output): the retargeted default character at the
study's 15 fps from frame 0, Workbench (the engine every tested Blender renders headless, without
a GPU), H.264 + AAC through FFmpeg. Checks the movie is complete (ffprobe: both streams, the
speech's length, the size) and that the imported animation really plays (the arm is posed
differently at two frames: with slotted Actions, 4.4+, an Action assigned without its slot plays
nothing). Run through tests/blender/blender_harness.py."""
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import wave

import bpy
import numpy as np

SOURCE = pathlib.Path(os.environ.get("GESTUREGEN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ["GESTUREGEN_CLI"]
sys.path.insert(0, str(SOURCE / "scripts"))
import render_study  # noqa: E402  (puts the add-on's folder on sys.path: compat, speech_strip)
import compat  # noqa: E402

FPS, SECONDS, SIZE = 15, 0.8, (160, 120)  # few frames: each takes seconds on a CPU
tmp = pathlib.Path(tempfile.mkdtemp(prefix="gesturegen-blender-study-engine-"))
clip = tmp / "talk.clip.json"
subprocess.run(["python3", str(SOURCE / "tests" / "tools" / "make_test_clip.py"), str(clip),
                "--frames", str(int(SECONDS * FPS) + 1)], check=True)
speech = tmp / "talk.wav"
with wave.open(str(speech), "wb") as out:
    out.setnchannels(1)
    out.setsampwidth(2)
    out.setframerate(16000)
    t = np.arange(int(SECONDS * 16000)) / 16000
    out.writeframes((0.2 * np.sin(2 * math.pi * 200 * t) * 32767).astype("<i2").tobytes())

rig = SOURCE / "assets" / "rigs" / "default.glb"
glb = tmp / "talk.glb"
subprocess.run([CLI, "retarget", "--clip", str(clip), "--rig", str(rig), "--out", str(glb), "--fps", str(FPS),
                "--name", "talk"], check=True)
bone_map = render_study.write_bone_map(CLI, str(rig), "auto", tmp / "bonemap.json")
scene = render_study.build_scene(glb, "talk", str(speech), FPS, SIZE, "BLENDER_WORKBENCH", bone_map)
frames = int(round(SECONDS * FPS))
render_study.configure_output(scene, {"resolution": list(SIZE), "engine": "BLENDER_WORKBENCH"}, FPS, frames,
                              tmp / "movie")
assert scene.render.engine == "BLENDER_WORKBENCH", scene.render.engine

armature = next(o for o in scene.objects if o.type == "ARMATURE")
elbow = render_study.study_camera.bone_name(bone_map["joints"]["l_elbow"])
positions = []
for frame in (0, frames - 1):
    scene.frame_set(frame)
    positions.append(np.array(armature.matrix_world @ armature.pose.bones[elbow].head))
moved = float(np.linalg.norm(positions[1] - positions[0]))
assert moved > 0.01, f"the left elbow did not move between frames 0 and {frames - 1}: the animation does not play"

began = time.perf_counter()
bpy.ops.render.render(animation=True)
seconds = time.perf_counter() - began
movies = sorted(tmp.glob("movie*.mp4"))
assert len(movies) == 1, movies
info = render_study.probe(movies[0])
assert render_study.complete(movies[0], SIZE[0], SIZE[1], SECONDS), info
print(f"TIMING study render in Blender {bpy.app.version_string} ({scene.render.engine}, {SIZE[0]}x{SIZE[1]}, "
      f"{frames} frames): {seconds:.2f} s; elbow moved {moved:.3f} m; {info}")
print("ok")
