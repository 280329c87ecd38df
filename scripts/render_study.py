"""Headless user-study renderer (docs/user_study.md). Run inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python scripts/render_study.py -- \
        --study S.study.json --out DIR [--only-conditions]

(`gesturegen study render --study S --out DIR` runs exactly this.) Steps:
  1. `gesturegen study prepare`: DIR/study.json, DIR/key.json (pairs, left/right from the study
     seed — decided in C++, core/study/study_key.h, never here) and DIR/questionnaire/index.html.
  2. Per condition: `gesturegen retarget` puts the clip onto the character (our retargeting, not
     Blender constraints) → DIR/work/NAME.glb; Blender imports it at the study's frame rate, a
     fixed orthographic camera frames the upper body (study_camera.py), the speech is the sound
     strip, and Blender's FFmpeg output writes DIR/conditions/NAME.mp4 (H.264 + AAC) of the
     speech's length; with "stickman": true the clip's stick figure is composited into its
     top-left corner, frame by frame (study_overlay.py).
  3. Per pair: ffmpeg puts the key's left and right condition videos side by side (hstack),
     labelled "A" and "B", with the speech as the one audio track → DIR/pairs/pair_XX.mp4.
Every video is written to a temporary name and renamed when complete; a re-run skips videos that
ffprobe finds complete (H.264 video + AAC audio of the speech's length, the right size).
Progress goes to stdout, one line per video; `TIMING` lines give render seconds per video second.
The gesturegen CLI is found through $GESTUREGEN_CLI, else build/bin/gesturegen, else PATH.
"""
import argparse
import hashlib
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import wave

import bpy

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[1]
# Shared with the add-on (the speech as a sound strip), not copied.
sys.path.insert(0, str(SOURCE_DIR / "blender_addon" / "gesturegen_blender"))
sys.path.insert(0, str(SOURCE_DIR / "scripts"))
import compat  # noqa: E402
import speech_strip  # noqa: E402
import study_camera  # noqa: E402
import study_overlay  # noqa: E402

DURATION_TOLERANCE_S = 0.12  # AAC priming/padding plus rounding the speech to whole frames


def log(message):
    print(f"render_study: {message}", flush=True)


def gesturegen_cli():
    candidates = [os.environ.get("GESTUREGEN_CLI"), str(SOURCE_DIR / "build" / "bin" / "gesturegen"),
                  shutil.which("gesturegen")]
    for candidate in candidates:
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    raise RuntimeError("gesturegen CLI not found: set GESTUREGEN_CLI or build build/bin/gesturegen")


def run(command):
    result = subprocess.run([str(c) for c in command], capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, command))} failed ({result.returncode}):\n{result.stdout}{result.stderr}")
    return result.stdout


def staging_folder(preferred):
    """An empty folder for Blender's output movie. Blender reads every '#' in an output path as a
    digit of the frame number, so when `preferred` holds one, a temporary folder is used instead."""
    if "#" in str(preferred):
        return pathlib.Path(tempfile.mkdtemp(prefix="gesturegen-render-"))
    shutil.rmtree(preferred, ignore_errors=True)
    preferred.mkdir(parents=True)
    return preferred


def move_into_place(source, target):
    """Renames source over target; across file systems (a temporary staging folder), copies to a
    temporary name beside target first, so target still appears whole or not at all."""
    try:
        os.replace(source, target)
    except OSError:
        partial = target.with_name(target.name + ".partial")
        shutil.copyfile(source, partial)
        os.replace(partial, target)
        os.remove(source)


def write_json_atomically(path, document):
    temp = path.with_name(path.name + ".partial")
    temp.write_text(json.dumps(document, indent=2) + "\n")
    os.replace(temp, path)


def speech_seconds(path):
    try:
        with wave.open(str(path), "rb") as w:
            return w.getnframes() / float(w.getframerate())
    except (wave.Error, EOFError):
        out = run(["ffprobe", "-v", "error", "-show_entries", "format=duration", "-of", "csv=p=0", path])
        return float(out.strip())


def probe(path):
    """(width, height, video duration, audio duration, codecs) of a video, or None if unreadable."""
    result = subprocess.run(["ffprobe", "-v", "error", "-show_entries",
                             "stream=codec_type,codec_name,width,height,duration", "-of", "json", str(path)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        return None
    streams = json.loads(result.stdout).get("streams", [])
    video = [s for s in streams if s.get("codec_type") == "video"]
    audio = [s for s in streams if s.get("codec_type") == "audio"]
    if len(video) != 1 or len(audio) != 1:
        return None
    return {"width": video[0].get("width"), "height": video[0].get("height"),
            "video_s": float(video[0].get("duration", "nan")), "audio_s": float(audio[0].get("duration", "nan")),
            "codecs": (video[0].get("codec_name"), audio[0].get("codec_name"))}


def complete(path, width, height, seconds):
    if not path.exists():
        return False
    info = probe(path)
    return bool(info and info["codecs"] == ("h264", "aac") and info["width"] == width and info["height"] == height
                and abs(info["video_s"] - seconds) <= DURATION_TOLERANCE_S
                and abs(info["audio_s"] - seconds) <= DURATION_TOLERANCE_S)


# Bumped whenever the look of a condition video changes (camera, lighting, overlay), so a re-run
# renders videos of an older look again instead of skipping them.
RENDER_LOOK = 3


def file_sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def render_settings(study, condition, fps):
    """What a condition video depends on besides its size and length: a re-run skips a video only
    when these are unchanged (a changed clip, character, engine or overlay renders it again)."""
    bone_map = study.get("bonemap", "auto")
    return {"clip_sha256": file_sha256(condition["clip"]), "character_sha256": file_sha256(character_path(study)),
            "bonemap": file_sha256(bone_map) if bone_map.endswith(".json") else bone_map,
            "engine": study.get("engine", "BLENDER_WORKBENCH"), "stickman": bool(study.get("stickman")),
            "fps": fps, "look": RENDER_LOOK}


def settings_path(out_dir, name):
    return out_dir / "work" / f"{name}.settings.json"


def rendered_with(out_dir, name, settings):
    path = settings_path(out_dir, name)
    try:
        return json.loads(path.read_text()) == settings
    except (OSError, ValueError):
        return False


def character_path(study):
    if study.get("character", "default") == "default":
        return SOURCE_DIR / "assets" / "rigs" / "default.glb"
    return pathlib.Path(study["character"])


# ---------------------------------------------------------------------------------------------
# Blender scene for one condition


def empty_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def import_character(glb_path, animation_name):
    before = set(bpy.data.objects)
    # import_shading='SMOOTH': the default ('NORMALS') path breaks on Debian's numpy.
    compat.import_gltf(str(glb_path), import_shading="SMOOTH")
    objects = [o for o in bpy.data.objects if o not in before]
    armatures = [o for o in objects if o.type == "ARMATURE"]
    if not armatures:
        raise RuntimeError(f"{glb_path}: no armature")
    armature = armatures[0]
    action = bpy.data.actions.get(animation_name)
    if action is None:  # the importer may suffix names; the retargeted animation is the clip's
        matching = [a for a in bpy.data.actions if a.name.startswith(animation_name)]
        if not matching:
            raise RuntimeError(f"{glb_path}: animation '{animation_name}' not imported")
        action = matching[0]
    armature.animation_data_create()
    compat.assign_action(armature.animation_data, action)
    for track in list(armature.animation_data.nla_tracks):  # only the study's clip plays
        armature.animation_data.nla_tracks.remove(track)
    return armature, [o for o in objects if o.type == "MESH"]


def add_lighting(scene, engine):
    world = bpy.data.worlds.new("study world")
    world.color = (0.55, 0.57, 0.6)  # a neutral grey backdrop (Workbench renders it as the background)
    scene.world = world
    if engine == "BLENDER_WORKBENCH":
        shading = scene.display.shading
        shading.light = "STUDIO"
        shading.color_type = "MATERIAL"
        return
    sun_data = bpy.data.lights.new("study key light", "SUN")
    sun_data.energy = 3.0
    sun = bpy.data.objects.new("study key light", sun_data)
    sun.rotation_euler = (math.radians(60), 0.0, math.radians(-30))
    scene.collection.objects.link(sun)


def set_frame_rate(scene, fps):
    # Blender wants fps as an integer over a base: 15 → 15/1, 29.97 → 30000/1001 style.
    scene.render.fps = int(round(fps)) if abs(fps - round(fps)) < 1e-6 else int(round(fps * 1001 / 1000))
    scene.render.fps_base = 1.0 if abs(fps - round(fps)) < 1e-6 else 1.001


def retime_action(action, factor):
    """Moves every key of the action from frame f to f × factor (handles too)."""
    for curve in compat.action_fcurves(action):
        for point in curve.keyframe_points:
            point.co.x *= factor
            point.handle_left.x *= factor
            point.handle_right.x *= factor
        curve.update()


def configure_output(scene, study, fps, frames, movie_stem):
    scene.render.engine = compat.render_engine(study.get("engine", "BLENDER_WORKBENCH"))
    width, height = study["resolution"]
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    set_frame_rate(scene, fps)
    # Video frame k is scene frame k, time k / fps: the animation's key at k / fps and the
    # speech's sample at k / fps (the stick-figure overlay draws the clip at k / fps too).
    scene.frame_start, scene.frame_end = 0, frames - 1
    compat.set_video_output(scene.render.image_settings)
    scene.render.ffmpeg.format = "MPEG4"
    scene.render.ffmpeg.codec = "H264"
    # With the overlay, ffmpeg encodes the final video: Blender's is then lossless, so the
    # character goes through one lossy encoding either way.
    scene.render.ffmpeg.constant_rate_factor = "LOSSLESS" if study.get("stickman") else "HIGH"
    scene.render.ffmpeg.ffmpeg_preset = "GOOD"
    scene.render.ffmpeg.audio_codec = "AAC"
    scene.render.ffmpeg.audio_channels = "MONO"
    scene.render.ffmpeg.audio_mixrate = 48000
    scene.render.ffmpeg.audio_bitrate = 128
    scene.render.use_file_extension = True
    scene.render.filepath = str(movie_stem)


def write_bone_map(cli, rig, bone_map, path):
    """The bone map the retargeting uses for the rig ("auto": detected by name), for the camera."""
    run([cli, "rig", "inspect", rig, "--bonemap", bone_map, "--bonemap-out", path])
    return json.loads(pathlib.Path(path).read_text())


def build_scene(glb, animation, audio, fps, resolution, engine, bone_map):
    """The scene of one video: the retargeted character playing `animation` at `fps` from frame 0,
    the fixed upper-body camera, the lighting and the speech as a sound strip from frame 0."""
    scene = empty_scene()
    # The glTF importer keys at seconds × the scene's integer fps, from frame 0: set the video's
    # rate first, then correct for a fractional rate's base (29.97 = 30 / 1.001).
    set_frame_rate(scene, fps)
    armature, meshes = import_character(glb, animation)
    scene = bpy.context.scene
    if scene.render.fps_base != 1.0:
        retime_action(armature.animation_data.action, 1.0 / scene.render.fps_base)
    study_camera.add_upper_body_camera(scene, armature, meshes, bone_map, resolution[0] / resolution[1])
    add_lighting(scene, engine)
    speech_strip.place(scene, audio, start_frame=0, fps=fps)
    return scene


def render_condition(study, condition, out_dir, cli, seconds, fps):
    name = condition["name"]
    width, height = study["resolution"]
    target = out_dir / "conditions" / f"{name}.mp4"
    glb = out_dir / "work" / f"{name}.glb"
    glb.parent.mkdir(parents=True, exist_ok=True)
    bone_map_choice = study.get("bonemap", "auto")
    run([cli, "retarget", "--clip", condition["clip"], "--rig", character_path(study), "--out", glb,
         "--bonemap", bone_map_choice, "--fps", fps, "--name", name])
    bone_map = write_bone_map(cli, character_path(study), bone_map_choice, out_dir / "work" / "character.bonemap.json")
    frames = max(1, int(round(seconds * fps)))
    scene = build_scene(glb, name, study["audio"], fps, study["resolution"],
                        study.get("engine", "BLENDER_WORKBENCH"), bone_map)
    staging = staging_folder(out_dir / "work" / f"{name}.render")
    configure_output(scene, study, fps, frames, staging / "movie")
    started = time.time()
    bpy.ops.render.render(animation=True)
    movies = sorted(staging.glob("movie*.mp4"))
    if len(movies) != 1:
        raise RuntimeError(f"{name}: Blender wrote {[m.name for m in movies]} instead of one movie")
    movie = movies[0]
    overlay_started = time.time()
    if study.get("stickman"):
        box = study_overlay.overlay_box(width, height)
        sequence = study_overlay.draw_frames(run, cli, condition["clip"], staging / "stickman", box, fps, frames)
        movie = staging / "with_stickman.mp4"
        study_overlay.composite(run, movies[0], sequence, box, fps, movie)
    overlay_seconds = time.time() - overlay_started
    elapsed = time.time() - started
    if not complete(movie, width, height, seconds):
        raise RuntimeError(f"{name}: the rendered movie is incomplete: {probe(movie)}")
    target.parent.mkdir(parents=True, exist_ok=True)
    move_into_place(movie, target)
    shutil.rmtree(staging, ignore_errors=True)
    overlay = (f" with the stick-figure overlay ({overlay_seconds:.2f} s of it)"
               if study.get("stickman") else "")
    log(f"TIMING condition {name}: {elapsed:.2f} s for {seconds:.2f} s of video at {width}x{height}{overlay} "
        f"({elapsed / seconds:.2f} s per video second, {study.get('engine')})")


# ---------------------------------------------------------------------------------------------
# Pair videos


def label_filter(letter, height):
    font = pathlib.Path("/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
    if not font.exists():
        return "null"  # no font: the page shows A/B under the video anyway
    size = max(10, height // 10)
    return (f"drawtext=fontfile={font}:text={letter}:fontsize={size}:fontcolor=white:"
            f"box=1:boxcolor=black@0.5:boxborderw={max(2, size // 5)}:x=(w-text_w)/2:y={max(2, size // 3)}")


def render_pair(pair, study, out_dir, seconds):
    width, height = study["resolution"]
    target = out_dir / pair["video"]
    temp = target.with_name(target.stem + ".partial.mp4")
    left = out_dir / "conditions" / f"{pair['left']}.mp4"
    right = out_dir / "conditions" / f"{pair['right']}.mp4"
    graph = (f"[0:v]{label_filter('A', height)}[l];[1:v]{label_filter('B', height)}[r];"
             f"[l][r]hstack=inputs=2[v]")
    target.parent.mkdir(parents=True, exist_ok=True)
    run(["ffmpeg", "-v", "error", "-y", "-i", left, "-i", right, "-i", study["audio"],
         "-filter_complex", graph, "-map", "[v]", "-map", "2:a:0", "-c:v", "libx264", "-pix_fmt", "yuv420p",
         "-crf", "20", "-c:a", "aac", "-ac", "1", "-ar", "48000", "-t", f"{seconds:.4f}",
         "-movflags", "+faststart", temp])
    if not complete(temp, 2 * width, height, seconds):
        raise RuntimeError(f"{pair['id']}: the side-by-side video is incomplete: {probe(temp)}")
    os.replace(temp, target)


def main(argv):
    parser = argparse.ArgumentParser(prog="render_study.py")
    parser.add_argument("--study", required=True, help="study spec (.study.json)")
    parser.add_argument("--out", required=True, help="study folder")
    parser.add_argument("--only-conditions", action="store_true", help="render condition videos, no pairs")
    args = parser.parse_args(argv)
    out_dir = pathlib.Path(args.out).resolve()
    cli = gesturegen_cli()
    log(run([cli, "study", "prepare", "--study", args.study, "--out", out_dir]).strip())
    study = json.loads((out_dir / "study.json").read_text())
    key = json.loads((out_dir / "key.json").read_text())
    width, height = study["resolution"]
    seconds = speech_seconds(study["audio"])
    fps = study.get("fps")
    if fps is None:  # the clips' rate
        fps = json.loads(pathlib.Path(study["conditions"][0]["clip"]).read_text()).get("fps", 15)
    total = len(study["conditions"]) + (0 if args.only_conditions else len(key["pairs"]))
    done = 0
    rendered = set()  # conditions rendered in this run: their pair videos are made again
    for condition in study["conditions"]:
        done += 1
        target = out_dir / "conditions" / f"{condition['name']}.mp4"
        settings = render_settings(study, condition, fps)
        if complete(target, width, height, seconds) and rendered_with(out_dir, condition["name"], settings):
            log(f"[{done}/{total}] conditions/{target.name}: complete, skipped")
            continue
        log(f"[{done}/{total}] conditions/{target.name}: rendering {int(round(seconds * fps))} frames")
        settings_path(out_dir, condition["name"]).unlink(missing_ok=True)
        render_condition(study, condition, out_dir, cli, seconds, fps)
        write_json_atomically(settings_path(out_dir, condition["name"]), settings)
        rendered.add(condition["name"])
        log(f"[{done}/{total}] conditions/{target.name}: done")
    if args.only_conditions:
        return
    for pair in key["pairs"]:
        done += 1
        target = out_dir / pair["video"]
        if complete(target, 2 * width, height, seconds) and not {pair["left"], pair["right"]} & rendered:
            log(f"[{done}/{total}] {pair['video']}: complete, skipped")
            continue
        started = time.time()
        render_pair(pair, study, out_dir, seconds)
        log(f"[{done}/{total}] {pair['video']}: done ({time.time() - started:.1f} s)")
    log(f"study ready: {out_dir / 'questionnaire' / 'index.html'}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
