"""Operators: thin Blender adapters over rovis_blender.logic. Nothing escapes execute()."""
import bpy

from . import logic, native


class ROVIS_OT_describe_text(bpy.types.Operator):
    """Check a Romanian text with the RoVis core and report what it finds"""

    bl_idname = "rovis.describe_text"
    bl_label = "RoVis: Describe Text"
    bl_options = {"REGISTER"}

    text: bpy.props.StringProperty(name="Text", default="Bună ziua!")

    def execute(self, context):
        try:
            summary = logic.describe_text(native.require_core(), self.text)
        except (ValueError, RuntimeError) as error:  # rovis.InputError is a ValueError
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, logic.format_summary(summary).splitlines()[0])
        return {"FINISHED"}


classes = (ROVIS_OT_describe_text,)
