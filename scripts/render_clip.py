"""Renders one retargeted glTF clip with its speech to an H.264 + AAC video, headlessly:

    blender -b --factory-startup --python-exit-code 1 --python scripts/render_clip.py -- \
        --glb demo.glb --animation demo --audio demo.wav --out demo.mp4 [--resolution 640 480] \
        [--bonemap auto|PRESET|MAP.json]

The scene (camera on the upper body, lighting, output settings, the sound strip) is the user
study's (scripts/render_study.py), so a demo video looks like a study video."""
import argparse
import pathlib
import shutil
import sys
import time

import bpy

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import render_study  # noqa: E402


def main(argv):
    parser = argparse.ArgumentParser(prog="render_clip.py")
    parser.add_argument("--glb", required=True, help="retargeted character (gesturegen retarget)")
    parser.add_argument("--animation", required=True, help="the animation's name in the file")
    parser.add_argument("--audio", required=True, help="the speech (WAV)")
    parser.add_argument("--out", required=True, help="video to write (.mp4)")
    parser.add_argument("--fps", type=float, default=15.0)
    parser.add_argument("--resolution", type=int, nargs=2, default=[640, 480])
    parser.add_argument("--engine", default="BLENDER_WORKBENCH")
    parser.add_argument("--bonemap", default="auto", help="how the camera finds the character's joints")
    args = parser.parse_args(argv)

    settings = {"resolution": args.resolution, "engine": args.engine}
    seconds = render_study.speech_seconds(args.audio)
    frames = max(1, int(round(seconds * args.fps)))
    out = pathlib.Path(args.out).resolve()
    staging = render_study.staging_folder(out.parent / f".{out.stem}.render")
    bone_map = render_study.write_bone_map(render_study.gesturegen_cli(), args.glb, args.bonemap,
                                           staging / "character.bonemap.json")
    scene = render_study.build_scene(args.glb, args.animation, args.audio, args.fps, args.resolution,
                                     args.engine, bone_map)
    render_study.configure_output(scene, settings, args.fps, frames, staging / "movie")
    started = time.time()
    bpy.ops.render.render(animation=True)
    movies = sorted(staging.glob("movie*.mp4"))
    if len(movies) != 1:
        raise RuntimeError(f"Blender wrote {[m.name for m in movies]} instead of one movie")
    render_study.move_into_place(movies[0], out)  # the finished video appears whole, or not at all
    shutil.rmtree(staging, ignore_errors=True)
    render_study.log(f"{out}: {seconds:.2f} s of video in {time.time() - started:.1f} s")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
