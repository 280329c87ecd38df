"""Screenshot of the add-on as an artist sees it, in a real Blender window (docs/blender_addon.md):
the default character added, its bones shown in front of the mesh, the Gesture sidebar tab open
at the sidebar's default width with inputs filled in. Run in Blender with a window, e.g. under
Xvfb (the bpy modules from PyPI have no window: their screen is 0 × 0 and screen.screenshot's
poll fails there):

    xvfb-run -s "-screen 0 1280x800x24" blender --factory-startup --enable-event-simulate \\
        --python scripts/screenshot_addon.py -- OUT.png

It installs dist/gesturegen_blender.zip (scripts/package_addon.sh) into a temporary user-scripts
folder as a user would. Blender 3.4 has no API to pick a sidebar tab, so the script clicks the
"Gesture" tab with a simulated mouse event (hence --enable-event-simulate)."""
import os
import pathlib
import sys
import tempfile

import bpy

SOURCE = pathlib.Path(__file__).resolve().parents[1]
OUT = pathlib.Path(sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else "addon_panel.png").resolve()
TAB_FROM_TOP = int(os.environ.get("GESTUREGEN_TAB_FROM_TOP", "0"))  # override the tab's offset (pixels)
# GESTUREGEN_SCREENSHOT_DICTIONARY=BVH: the scene's gesture dictionary holds two entries from that
# BVH and the New gesture fields are filled in, for docs/dictionary.md's picture of the panel.
DICTIONARY_BVH = os.environ.get("GESTUREGEN_SCREENSHOT_DICTIONARY", "")


def install():
    folder = tempfile.mkdtemp(prefix="gesturegen-screenshot-")
    os.environ["BLENDER_USER_SCRIPTS"] = folder
    zip_path = SOURCE / "dist" / "gesturegen_blender.zip"
    if hasattr(bpy.ops, "extensions") and "package_install_files" in dir(bpy.ops.extensions):
        bpy.ops.extensions.package_install_files(filepath=str(zip_path), repo="user_default", enable_on_install=True)
    else:
        bpy.ops.preferences.addon_install(filepath=str(zip_path))
        bpy.ops.preferences.addon_enable(module="gesturegen_blender")


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    return window, area, next(r for r in area.regions if r.type == "UI"), next(r for r in area.regions if r.type == "WINDOW")


def prepare():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    window, area, sidebar, main = view3d()
    window.event_simulate(type="ESC", value="PRESS")  # the splash screen
    window.event_simulate(type="ESC", value="RELEASE")
    with bpy.context.temp_override(window=window, area=area, region=main):
        bpy.ops.gesturegen.add_default_character()
        armature = bpy.context.view_layer.objects.active
        armature.show_in_front = True  # the bones drawn through the mesh: they lie inside it
    settings = bpy.context.scene.gesturegen
    settings.audio_path = "//speech/talk.wav"
    settings.transcript_path = "//speech/talk.TextGrid"
    if DICTIONARY_BVH:
        fill_dictionary(settings)
    area.spaces.active.show_region_ui = True
    area.spaces.active.shading.type = "SOLID"
    return window, area


def fill_dictionary(settings):
    from gesturegen_blender import dictionary_store, native

    gesturegen = native.module()
    dictionary = gesturegen.GestureDictionary()
    dictionary.add("goodbye", DICTIONARY_BVH, frames=(20, 100), stroke=45)
    dictionary.add("over there", DICTIONARY_BVH, hand="either")
    dictionary_store.from_dictionary(settings.dictionary, dictionary)
    settings.dictionary_index = 0
    settings.gesture_phrase = "enormous"
    settings.gesture_first, settings.gesture_last, settings.gesture_stroke = 1, 40, 22


def frame_character():
    window, area, _, main = view3d()
    with bpy.context.temp_override(window=window, area=area, region=main):
        bpy.ops.view3d.view_axis(type="FRONT")
        for obj in bpy.context.view_layer.objects:
            obj.select_set(True)
        bpy.ops.view3d.view_selected()
        for obj in bpy.context.view_layer.objects:
            obj.select_set(obj.type == "ARMATURE")


def move_to_tab():
    window, area, sidebar, _ = view3d()
    # The category tabs run down the sidebar's right edge: Item, Tool, View, then Gesture.
    position = (sidebar.x + sidebar.width - 10, sidebar.y + sidebar.height - (TAB_FROM_TOP or 168))
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=position[0], y=position[1])
    return window, position


def click(window, position):
    window.event_simulate(type="LEFTMOUSE", value="PRESS", x=position[0], y=position[1])
    window.event_simulate(type="LEFTMOUSE", value="RELEASE", x=position[0], y=position[1])


def shoot():
    window, *_ = view3d()
    with bpy.context.temp_override(window=window):
        bpy.ops.screen.screenshot(filepath=str(OUT))
    print(f"screenshot_addon: wrote {OUT} (Blender {bpy.app.version_string})")
    bpy.ops.wm.quit_blender()


STEPS = []


def step():
    """One step per timer tick, so Blender redraws and handles the simulated events in between."""
    STEPS.pop(0)()
    return 0.7 if STEPS else None


state = {}
STEPS.extend([install, prepare, frame_character, lambda: state.update(tab=move_to_tab()),
              lambda: click(*state["tab"]), lambda: None, shoot])
bpy.app.timers.register(step, first_interval=1.0)
