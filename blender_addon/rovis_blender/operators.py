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


class ROVIS_OT_add_head(bpy.types.Operator):
    """Add the bundled RoVis head: face, teeth, tongue and eyes with RoVis's shape keys"""

    bl_idname = "rovis.add_head"
    bl_label = "RoVis Head"
    bl_options = {"REGISTER", "UNDO"}

    name: bpy.props.StringProperty(name="Name", default=logic.head.HEAD_NAME)
    level: bpy.props.IntProperty(name="Detail", description="0 coarse, 1 default, 2 fine", default=1, min=0, max=2)

    def execute(self, context):
        from .adapters import head

        try:
            obj = head.add_head(name=self.name, level=self.level, collection=context.collection)
        except (ValueError, RuntimeError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        obj.location = context.scene.cursor.location
        for selected in context.selected_objects:
            selected.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        return {"FINISHED"}


class ROVIS_OT_generate(bpy.types.Operator):
    """Animate the active object saying the text: visemes, tongue, emotions and blinks as keys"""

    bl_idname = "rovis.generate"
    bl_label = "Generate"
    bl_options = {"REGISTER", "UNDO"}

    text: bpy.props.StringProperty(name="Text", default="Bună ziua!")
    rate: bpy.props.FloatProperty(name="Speech rate", default=1.0, min=0.1, max=4.0)
    density: bpy.props.EnumProperty(name="Keys", items=(
        ("bezier", "Sparse Bezier", "A few editable keys per sound"),
        ("frames", "Every frame", "A key on every frame")), default="bezier")
    skip_missing: bpy.props.BoolProperty(name="Skip missing keys", default=False,
                                         description="Warn about shape keys the rig lacks instead of stopping")

    @classmethod
    def poll(cls, context):
        return context.active_object is not None

    def execute(self, context):
        from .adapters import generate

        try:
            result = generate.generate(context.active_object, self.text, rate=self.rate, density=self.density,
                                       on_missing="skip" if self.skip_missing else "error")
        except (ValueError, RuntimeError) as error:  # InputError and MappingError are ValueErrors
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        for warning in result["diagnostics"]:
            self.report({"WARNING"}, warning)
        if result["skipped"]:
            self.report({"WARNING"}, "skipped shape keys the rig lacks: " + ", ".join(result["skipped"]))
        self.report({"INFO"}, f"RoVis: {result['keys']} keys on {result['curves']} shape keys, "
                              f"frames {result['frame_start']}-{result['frame_end']:.0f}")
        return {"FINISHED"}


class ROVIS_OT_clear(bpy.types.Operator):
    """Remove RoVis's animation from the active object; your own keys stay"""

    bl_idname = "rovis.clear"
    bl_label = "Clear"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return context.active_object is not None

    def execute(self, context):
        from .adapters import generate

        generate.clear(context.active_object)
        return {"FINISHED"}


def draw_add_menu(self, context):
    self.layout.operator(ROVIS_OT_add_head.bl_idname, icon="MONKEY")


def _update_transparency(obj, context):
    from .adapters import head

    if obj.get("rovis_head"):
        head.set_transparency(obj, obj.rovis_transparency)


def _update_cutaway(obj, context):
    from .adapters import head

    if obj.get("rovis_head"):
        head.set_cutaway(obj, obj.rovis_cutaway)


# Per-object view settings of the bundled head; they keep with the .blend and undo.
properties = {
    "rovis_transparency": bpy.props.FloatProperty(
        name="Transparency", description="See-through skin, teeth and cavity, to watch the tongue",
        default=0.0, min=0.0, max=1.0, subtype="FACTOR", update=_update_transparency),
    "rovis_cutaway": bpy.props.BoolProperty(
        name="Cut-away", description="Hide the left half: a mid-sagittal view of lips, teeth and tongue",
        default=False, update=_update_cutaway),
}

classes = (ROVIS_OT_describe_text, ROVIS_OT_add_head, ROVIS_OT_generate, ROVIS_OT_clear)
menus = ((bpy.types.VIEW3D_MT_mesh_add, draw_add_menu),)
