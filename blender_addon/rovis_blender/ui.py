"""The RoVis tab in the 3D View's sidebar."""
import bpy

from .logic import head as head_logic


class VIEW3D_PT_rovis(bpy.types.Panel):
    bl_label = "RoVis"
    bl_idname = "VIEW3D_PT_rovis"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "RoVis"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.rovis
        obj = context.active_object

        box = layout.box()
        box.label(text="Text", icon="TEXT")
        box.prop(settings, "hide_text")
        if settings.hide_text:
            box.prop(settings, "secret", text="")
        else:
            box.prop(settings, "text", text="")
            box.prop(settings, "text_block")

        col = layout.column(align=True)
        col.label(text="Timing", icon="TIME")
        col.prop(settings, "rate")
        col.prop(settings, "frame_start")
        col.prop(context.scene.render, "fps")

        col = layout.column(align=True)
        col.label(text="Face", icon="USER")
        col.prop(settings, "emotion_intensity")
        row = col.row(align=True)
        row.prop(settings, "blinks")
        row.prop(settings, "seed")
        col.prop(settings, "model")
        col.prop(settings, "density")

        col = layout.column(align=True)
        col.label(text="Mapping", icon="SHAPEKEY_DATA")
        col.prop(settings, "preset", text="")
        col.prop(settings, "skip_missing")

        row = layout.row(align=True)
        row.scale_y = 1.4
        row.operator("rovis.generate", icon="PLAY_SOUND")
        row.operator("rovis.clear", icon="X")
        layout.operator("rovis.add_head", icon="MONKEY")
        row = layout.row(align=True)
        row.label(text="Preview")
        for speed, label in ((1.0, "1"), (0.5, "1/2"), (0.25, "1/4")):
            row.operator("rovis.preview", text=label).speed = speed

        if obj is not None and obj.get("rovis_head"):
            col = layout.column(align=True)
            col.label(text=head_logic.HEAD_NAME, icon="VIEWZOOM")
            col.prop(obj, "rovis_transparency", slider=True)
            col.prop(obj, "rovis_cutaway")

        row = layout.row()
        row.enabled = not settings.hide_text  # a hidden text never shows, captions included
        row.prop(settings, "caption")


classes = (VIEW3D_PT_rovis,)
