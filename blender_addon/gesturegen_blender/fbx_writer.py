"""FBX out through Blender's own FBX exporter, one set of settings for the add-on's "Export FBX"
(op_export_fbx.py) and `gesturegen export-fbx` (scripts/blender_export_fbx.py runs this file in
headless Blender). Pure bpy: it needs neither the add-on nor the gesturegen module.

What is written: the armature and the meshes it deforms, the armature's active action baked on
every frame of [frame_start, frame_end] (no key reduction, so each frame is the solved pose),
Blender's FBX axes (−Z forward, Y up), bones along +Y, no leaf bones. A control rig (Rigify) is
written with its deform bones only — what game engines and DCCs skin with; its controls'
animation arrives baked on them."""


def write_fbx(context, armature, meshes, path, frame_start, frame_end, deform_only=False):
    """Writes `path` (.fbx). Restores the selection, active object and frame range after.
    Raises RuntimeError when Blender's exporter fails."""
    import bpy

    scene = context.scene
    view_layer = context.view_layer
    previous = (list(context.selected_objects), view_layer.objects.active, scene.frame_start, scene.frame_end)
    for obj in view_layer.objects:
        obj.select_set(obj == armature or obj in meshes)
    view_layer.objects.active = armature
    scene.frame_start, scene.frame_end = int(frame_start), int(frame_end)
    try:
        result = bpy.ops.export_scene.fbx(
            filepath=str(path), use_selection=True, object_types={"ARMATURE", "MESH"},
            add_leaf_bones=False, primary_bone_axis="Y", secondary_bone_axis="X",
            axis_forward="-Z", axis_up="Y", use_armature_deform_only=deform_only,
            bake_anim=True, bake_anim_use_all_bones=True, bake_anim_use_nla_strips=False,
            bake_anim_use_all_actions=False, bake_anim_force_startend_keying=True,
            bake_anim_step=1.0, bake_anim_simplify_factor=0.0, path_mode="AUTO")
    finally:
        for obj in view_layer.objects:
            obj.select_set(obj in previous[0])
        view_layer.objects.active = previous[1]
        scene.frame_start, scene.frame_end = previous[2], previous[3]
    if "FINISHED" not in result:
        raise RuntimeError(f"Blender's FBX exporter failed on '{armature.name}'")
