"""Operators: thin Blender adapters over rovis_blender.logic. Nothing escapes execute()."""
import bpy
from bpy_extras.io_utils import ExportHelper

from . import logic, native


class ActiveObjectOperator:
    """What RoVis's operators on the active object share: undo, and a poll for an object."""

    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return context.active_object is not None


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


class ROVIS_OT_generate(ActiveObjectOperator, bpy.types.Operator):
    """Animate the active object saying the text: visemes, tongue, emotions and blinks as keys"""

    bl_idname = "rovis.generate"
    bl_label = "Generate"

    text: bpy.props.StringProperty(name="Text", default="", options={"SKIP_SAVE"},
                                   description="The text to say; empty takes the panel's")

    def execute(self, context):
        from .adapters import audio, generate

        settings = context.scene.rovis
        text = self.text or settings.spoken_text()
        try:
            timing, frame_start = audio.stored_timing(context.scene, text)
            result = generate.generate(
                context.active_object, text, rate=settings.rate, model=settings.model,
                emotion_intensity=settings.emotion_intensity, blinks=settings.blinks, seed=settings.seed,
                frame_start=frame_start, density=settings.density, timing=timing,
                preset=None if settings.preset == "AUTO" else settings.preset,
                on_missing="skip" if settings.skip_missing else "error",
                caption_mode="NONE" if settings.hide_text else settings.caption,
                caption_display=settings.caption_display)
        except (ValueError, RuntimeError) as error:  # InputError and MappingError are ValueErrors
            message = str(error)
            if settings.hide_text and not self.text and hasattr(error, "line"):
                # The message quotes the text; hidden, only the place may show.
                message = f"{error.line}:{error.column}: the hidden text cannot be read there"
            self.report({"ERROR"}, message)
            return {"CANCELLED"}
        for warning in result["diagnostics"]:
            self.report({"WARNING"}, warning)
        keys = [s for s in result["skipped"] if not s.startswith(("emotion.", "eyes.", "tongue", "brows.", "mouth."))]
        if keys:
            self.report({"WARNING"}, "skipped shape keys the rig lacks: " + ", ".join(keys))
        if result["overrides"]:
            self.report({"INFO"}, "your keys override RoVis's on: " + "; ".join(result["overrides"]))
        self.report({"INFO"}, f"RoVis: {result['keys']} keys on {result['curves']} shape keys of "
                              f"{', '.join(result['meshes'])}, frames {result['frame_start']}-{result['frame_end']:.0f}; "
                              f"preset {result['reason']}")
        return {"FINISHED"}


class ROVIS_OT_align(bpy.types.Operator):
    """Time the text to the Audio section's source: the words become timeline markers, and Generate follows them"""

    bl_idname = "rovis.align"
    bl_label = "Align"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        from .adapters import audio

        settings = context.scene.rovis
        try:
            result = audio.align(context.scene, settings.spoken_text())
        except (ValueError, RuntimeError) as error:  # the core's Error and DataError, bad settings
            message = str(error)
            if settings.hide_text and hasattr(error, "line"):
                message = f"{error.line}:{error.column}: the hidden text cannot be read there"
            self.report({"ERROR"}, message)
            return {"CANCELLED"}
        for warning in result["diagnostics"]:
            if settings.hide_text:  # the aligner names the words that fit worst; hidden, they may not show
                warning = warning.split("; the words that fit worst:")[0]
            self.report({"WARNING"}, warning)
        if result.get("low_confidence"):
            unsure = f"{len(result['low_confidence'])} words" if settings.hide_text else ", ".join(result["low_confidence"])
            self.report({"WARNING"}, "RoVis is unsure of: " + unsure)
        self.report({"INFO"}, f"RoVis: {result['words']} words timed, {result['markers']} markers from frame {result['frame_start']}")
        return {"FINISHED"}


class ROVIS_OT_preview(bpy.types.Operator):
    """Play the animation from its start, at full, half or quarter speed"""

    bl_idname = "rovis.preview"
    bl_label = "Preview"

    speed: bpy.props.FloatProperty(name="Speed", default=1.0, min=0.05, max=1.0)

    def execute(self, context):
        scene = context.scene
        screen = context.screen
        if screen is not None and screen.is_animation_playing:
            bpy.ops.screen.animation_cancel(restore_frame=False)
        # Slower playback by a longer frame: fps_base, put back when playback stops.
        scene["rovis_fps_base"] = scene.get("rovis_fps_base", scene.render.fps_base)
        scene.render.fps_base = scene["rovis_fps_base"] / self.speed
        scene.frame_set(scene.rovis.frame_start)
        if screen is not None:
            bpy.ops.screen.animation_play()
        return {"FINISHED"}


@bpy.app.handlers.persistent
def restore_speed(scene, *args):
    base = scene.get("rovis_fps_base")
    if base is not None:
        scene.render.fps_base = base
        del scene["rovis_fps_base"]


class ROVIS_OT_clear(ActiveObjectOperator, bpy.types.Operator):
    """Remove RoVis's animation from the active object; your own keys stay"""

    bl_idname = "rovis.clear"
    bl_label = "Clear"

    def execute(self, context):
        from .adapters import generate

        cleared = generate.clear(context.active_object)
        self.report({"INFO"}, f"RoVis: cleared {', '.join(cleared) or 'nothing'}")
        return {"FINISHED"}


class ROVIS_OT_mapping_fill(ActiveObjectOperator, bpy.types.Operator):
    """Copy the preset's mapping into this object's table, to edit it row by row"""

    bl_idname = "rovis.mapping_fill"
    bl_label = "Fill from Preset"

    def execute(self, context):
        from .adapters import generate

        preset = context.scene.rovis.preset
        try:
            count = generate.fill_mapping_table(context.active_object, None if preset == "AUTO" else preset)
        except (ValueError, RuntimeError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"RoVis: {count} mapping rows")
        return {"FINISHED"}


class ROVIS_OT_mapping_edit(ActiveObjectOperator, bpy.types.Operator):
    """Add a row to the mapping table, or remove the selected one"""

    bl_idname = "rovis.mapping_edit"
    bl_label = "Edit Mapping"

    action: bpy.props.EnumProperty(items=(("ADD", "Add", ""), ("REMOVE", "Remove", ""), ("CLEAR", "Clear", "")))

    def execute(self, context):
        obj = context.active_object
        if self.action == "ADD":
            obj.rovis_mapping.add()
            obj.rovis_mapping_index = len(obj.rovis_mapping) - 1
        elif self.action == "REMOVE" and 0 <= obj.rovis_mapping_index < len(obj.rovis_mapping):
            obj.rovis_mapping.remove(obj.rovis_mapping_index)
            obj.rovis_mapping_index = max(0, obj.rovis_mapping_index - 1)
        elif self.action == "CLEAR":
            obj.rovis_mapping.clear()
        return {"FINISHED"}


class ROVIS_OT_emotion_masks(ActiveObjectOperator, bpy.types.Operator):
    """Mask the rig's emotion keys so that they leave the lips to speech: grown from the vertex group rovis.upper_face"""

    bl_idname = "rovis.emotion_masks"
    bl_label = "Mask Emotions"

    def execute(self, context):
        from .adapters import generate, head

        obj = context.active_object
        preset = context.scene.rovis.preset
        try:
            keys = generate.emotion_keys(obj, None if preset == "AUTO" else preset)
            masked = head.set_emotion_masks(obj, keys=keys)
        except (ValueError, RuntimeError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"RoVis: masked {len(masked)} emotion keys")
        return {"FINISHED"}


class RoVisExport:
    """File ▸ Export of the active character (the head with its parts, or a rig) and its animation."""

    bl_options = {"REGISTER"}
    check_extension = True

    @classmethod
    def poll(cls, context):
        return context.active_object is not None

    def execute(self, context):
        from .adapters import export

        obj = context.active_object
        while obj.parent is not None and obj.parent.get("rovis_head"):  # a part of the head: the head
            obj = obj.parent
        try:
            summary = self.export(export, obj)
        except (ValueError, RuntimeError, OSError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"RoVis: wrote {summary['path']} ({summary['bytes'] / 1e6:.1f} MB, "
                              f"{summary['shape_keys']} shape keys) in {summary['seconds']:.1f} s")
        return {"FINISHED"}


class ROVIS_OT_export_gltf(RoVisExport, ExportHelper, bpy.types.Operator):
    """Export the character with its RoVis animation as glTF 2.0, emotion masks baked into the morph targets"""

    bl_idname = "rovis.export_gltf"
    bl_label = "RoVis glTF (.glb)"
    filename_ext = ".glb"
    filter_glob: bpy.props.StringProperty(default="*.glb;*.gltf", options={"HIDDEN"})
    morph_normals: bpy.props.BoolProperty(name="Morph normals", default=True,
                                          description="Normals for every target: better shading, a bigger file")

    def export(self, export, obj):
        return export.export_gltf(obj, self.filepath, morph_normals=self.morph_normals)


class ROVIS_OT_export_fbx(RoVisExport, ExportHelper, bpy.types.Operator):
    """Export the character with its RoVis animation as FBX (shape-key animation baked per frame, masks baked)"""

    bl_idname = "rovis.export_fbx"
    bl_label = "RoVis FBX (.fbx)"
    filename_ext = ".fbx"
    filter_glob: bpy.props.StringProperty(default="*.fbx", options={"HIDDEN"})

    def export(self, export, obj):
        return export.export_fbx(obj, self.filepath)


def draw_export_menu(self, context):
    self.layout.operator(ROVIS_OT_export_gltf.bl_idname)
    self.layout.operator(ROVIS_OT_export_fbx.bl_idname)


def circular_cache_path(obj):
    """Where an object's circular bake goes: beside the .blend (relative, so it travels with
    it), or in the temporary folder for an unsaved file."""
    name = bpy.path.clean_name(obj.name)
    if bpy.data.filepath:
        return f"//rovis_cache/{name}.pc2"
    import tempfile

    return f"{tempfile.gettempdir()}/rovis_cache/{name}.pc2"


class ROVIS_OT_bake_circular(ActiveObjectOperator, bpy.types.Operator):
    """Bake the shape-key animation with circular (volume-keeping) arcs into a point cache played by a Mesh Cache modifier"""

    bl_idname = "rovis.bake_circular"
    bl_label = "Bake Circular"

    def execute(self, context):
        from .adapters import circular

        obj = context.active_object
        try:
            summary = circular.bake_point_cache(obj, circular_cache_path(obj))
        except (ValueError, RuntimeError, OSError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"RoVis: {summary['frames']} frames of arcs in {summary['path']}")
        return {"FINISHED"}


def _update_interpolation(obj, context):
    from .adapters import circular

    if obj.rovis_interpolation == "LINEAR":
        circular.unbake(obj)
    elif obj.type == "MESH" and obj.data.shape_keys is not None:
        try:
            circular.bake_point_cache(obj, circular_cache_path(obj))
        except (ValueError, RuntimeError, OSError) as error:  # an update cannot report: Bake Circular does
            print(f"RoVis: circular bake of '{obj.name}' failed: {error}")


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
    "rovis_interpolation": bpy.props.EnumProperty(
        name="Interpolation", description="How shape keys blend: Blender's straight lines, or arcs (baked)",
        items=(("LINEAR", "Linear", "Blender's shape keys: straight lines between shapes"),
               ("CIRCULAR", "Circular", "Arcs that keep turning parts (a jaw) their size: baked to a point cache")),
        default="LINEAR", update=_update_interpolation),
    "rovis_cutaway": bpy.props.BoolProperty(
        name="Cut-away", description="Hide the left half: a mid-sagittal view of lips, teeth and tongue",
        default=False, update=_update_cutaway),
}

classes = (ROVIS_OT_describe_text, ROVIS_OT_add_head, ROVIS_OT_generate, ROVIS_OT_clear, ROVIS_OT_align, ROVIS_OT_preview,
           ROVIS_OT_mapping_fill, ROVIS_OT_mapping_edit, ROVIS_OT_emotion_masks, ROVIS_OT_export_gltf,
           ROVIS_OT_export_fbx, ROVIS_OT_bake_circular)
menus = ((bpy.types.VIEW3D_MT_mesh_add, draw_add_menu), (bpy.types.TOPBAR_MT_file_export, draw_export_menu))
