"""Add-on preferences (Edit > Preferences > Add-ons > gesturegen)."""
import bpy


class GestureGenPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    default_model_path: bpy.props.StringProperty(
        name="Default model", subtype="FILE_PATH",
        description="Model used when the panel's Model field is empty (empty: the bundled demo model)")

    def draw(self, _context):
        self.layout.prop(self, "default_model_path")


def get(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon else None
