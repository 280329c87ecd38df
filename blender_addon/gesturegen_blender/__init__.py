"""gesturegen for Blender: co-speech gestures on any humanoid armature.

The sidebar panel "Gesture" (3D view, N panel) and the operators under `bpy.ops.gesturegen.` wrap
the compiled `gesturegen` module, which the add-on imports from its own folder (the packaged zip
carries gesturegen*.so) or from PYTHONPATH. See docs/blender_addon.md.
"""

bl_info = {
    "name": "gesturegen",
    "author": "gesturegen authors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Sidebar > Gesture",
    "description": "Generate co-speech gestures from speech and text and key them on an armature",
    "category": "Animation",
}

if "bpy" in locals():  # Blender's "Reload Scripts" re-imports the package
    import importlib

    for _name in ("native", "compat", "assets", "bone_tails", "rig_description", "control_rig", "fbx_writer", "gesture_export",
                  "action_writer", "speech_strip",
                  "stored_clip", "dictionary_store", "properties", "preferences", "op_generate", "op_default_character",
                  "op_export_gltf", "op_export_fbx", "op_dictionary", "panel"):
        if _name in locals():
            importlib.reload(locals()[_name])

import bpy  # noqa: E402

from . import (  # noqa: E402
    dictionary_store,
    op_default_character,
    op_dictionary,
    op_export_fbx,
    op_export_gltf,
    op_generate,
    panel,
    preferences,
    properties,
)

_CLASSES = (
    preferences.GestureGenPreferences,
    dictionary_store.GestureGenDictionaryEntry,  # before the settings that hold a list of them
    properties.GestureGenSceneSettings,
    op_generate.GESTUREGEN_OT_generate,
    op_default_character.GESTUREGEN_OT_add_default_character,
    op_export_gltf.GESTUREGEN_OT_export_gltf,
    op_export_fbx.GESTUREGEN_OT_export_fbx,
    op_dictionary.GESTUREGEN_OT_dictionary_add_gesture,
    op_dictionary.GESTUREGEN_OT_dictionary_remove_gesture,
    op_dictionary.GESTUREGEN_OT_dictionary_preview,
    op_dictionary.GESTUREGEN_OT_dictionary_save,
    op_dictionary.GESTUREGEN_OT_dictionary_load,
    panel.GESTUREGEN_PT_gesture,
    panel.GESTUREGEN_UL_dictionary,
    panel.GESTUREGEN_PT_dictionary,
)


def register():
    for cls in _CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.gesturegen = bpy.props.PointerProperty(type=properties.GestureGenSceneSettings)


def unregister():
    del bpy.types.Scene.gesturegen
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)
