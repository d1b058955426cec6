"""The Audio section in Blender: Align times the text to a synthesized voice, a sound strip, a
file, labels or markers; the words become timeline markers, the user's markers and strips stay,
and Generate follows the sound. Errors are reported by the operator and change nothing."""
import importlib

import bpy
import pytest

TEXT = "Bună ziua, copii. Astăzi învățăm lupii."


@pytest.fixture
def core(addon):
    return importlib.import_module(addon.__name__ + ".native").require_core()


def sound_strips(scene):
    editor = scene.sequence_editor
    return [] if editor is None else list(editor.strips if hasattr(editor, "strips") else editor.sequences)


def fresh_scene(api):
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 24, 1.0
    scene.rovis.text = TEXT
    return scene, api.add_head(name="RoVis Head", level=0)


def test_a_synthesized_voice_goes_in_the_sequencer_and_its_words_on_the_timeline(api):
    scene, head = fresh_scene(api)
    user_marker = scene.timeline_markers.new("cue: door", frame=3)
    scene.rovis.frame_start = 10
    scene.rovis.audio_source = "VOICE"
    scene.rovis.voice, scene.rovis.voice_wpm = "ro+f2", 140
    assert bpy.ops.rovis.align() == {"FINISHED"}
    strip = next(s for s in sound_strips(scene) if s.name == "RoVis voice")
    assert strip.frame_start == 10
    words = [m for m in scene.timeline_markers if m != user_marker]
    assert [m.name for m in sorted(words, key=lambda m: m.frame)] == ["bună", "ziua", "copii", "astăzi", "învățăm", "lupii"]
    assert min(m.frame for m in words) == 10
    # Aligning again replaces RoVis's markers only.
    assert bpy.ops.rovis.align() == {"FINISHED"}
    assert len(scene.timeline_markers) == 7 and "cue: door" in [m.name for m in scene.timeline_markers]
    bpy.context.view_layer.objects.active = head
    assert bpy.ops.rovis.generate() == {"FINISHED"}
    curves = head.data.shape_keys.animation_data.action.fcurves if hasattr(head.data.shape_keys.animation_data.action, "fcurves") else None
    assert head.data.shape_keys.animation_data is not None and (curves is None or len(curves) > 0)


def test_a_recorded_strip_times_the_animation(api, core, tmp_path):
    scene, head = fresh_scene(api)
    # A female voice: the acoustic aligner's English model loses espeak-ng's male voices at times.
    samples, rate, truth = core.speak(TEXT, voice="ro+f2", words_per_minute=130)
    path = str(tmp_path / "actor.wav")
    core.write_wav(path, samples, rate)
    editor = scene.sequence_editor_create()
    strips = editor.strips if hasattr(editor, "strips") else editor.sequences
    strips.new_sound("actor", path, channel=2, frame_start=30)
    scene.rovis.audio_source, scene.rovis.audio_strip = "STRIP", "actor"
    assert bpy.ops.rovis.align() == {"FINISHED"}
    frames = {m.name: m.frame for m in scene.timeline_markers}
    for word in truth.words:  # the markers sit on the recording's words, from the strip's start
        # Within 2 frames: on synthesized speech the acoustic aligner places a few words 60 ms off.
        assert abs(frames[word["text"]] - (30 + word["start"] * 24)) <= 2.0, word
    summary = api.generate(head, TEXT, timing=api.scene_timing(scene, TEXT)[0], frame_start=30)
    assert summary["frame_end"] >= 30 + truth.words[-1]["end"] * 24 - 1


def test_labels_and_markers_time_the_words(api, tmp_path):
    scene, head = fresh_scene(api)
    (tmp_path / "clip.srt").write_text("1\n00:00:01,000 --> 00:00:02,000\nBună ziua, copii.\n\n"
                                       "2\n00:00:03,000 --> 00:00:04,500\nAstăzi învățăm lupii.\n", encoding="utf-8")
    scene.rovis.audio_source, scene.rovis.labels_file = "LABELS", str(tmp_path / "clip.srt")
    scene.rovis.frame_start = 1
    assert bpy.ops.rovis.align() == {"FINISHED"}
    assert {m.name: m.frame for m in scene.timeline_markers}["astăzi"] == 1 + 3 * 24
    # The animator's own markers, one per word, time the words.
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = 24
    for frame, word in ((5, "Bună"), (20, "ziua"), (50, "copii")):
        scene.timeline_markers.new(word, frame=frame)
    scene.rovis.audio_source, scene.rovis.frame_start = "MARKERS", 5
    assert bpy.ops.rovis.align() == {"FINISHED"}
    assert len(scene.timeline_markers) == 3, "markers are the input: none added"
    timing, frame = api.scene_timing(scene, "Bună ziua, copii.")
    assert frame == 5 and [round(w["start"] * 24) for w in timing.words] == [0, 15, 45]


def test_bad_sources_are_reported_and_change_nothing(api, tmp_path):
    scene, head = fresh_scene(api)
    user_marker = scene.timeline_markers.new("mine", frame=12)
    for source, setting, value, message in (("FILE", "audio_file", str(tmp_path / "missing.wav"), "cannot read the audio file"),
                                             ("STRIP", "audio_strip", "nothing", "no sound strip"),
                                             ("LABELS", "labels_file", str(tmp_path / "notes.doc"), "unknown label format")):
        scene.rovis.audio_source = source
        setattr(scene.rovis, setting, value)
        with pytest.raises(RuntimeError, match=message):  # the operator reports an error: background mode raises it
            bpy.ops.rovis.align()
        assert list(scene.timeline_markers) == [user_marker] and not sound_strips(scene)
        assert scene.rovis.timing_json == ""


def test_a_sound_file_joins_the_sequencer_linked_not_packed(api, core, tmp_path):
    scene, head = fresh_scene(api)
    samples, rate, truth = core.speak(TEXT, voice="ro+m1", words_per_minute=160)
    path = str(tmp_path / "take 3.wav")
    core.write_wav(path, samples, rate)
    scene.rovis.audio_source, scene.rovis.audio_file, scene.rovis.frame_start = "FILE", path, 5
    assert bpy.ops.rovis.align() == {"FINISHED"}
    strip = next(s for s in sound_strips(scene) if s.name == "RoVis voice")
    assert strip.frame_start == 5 and strip.sound.packed_file is None, "the actor's file stays linked"
    assert abs({m.name: m.frame for m in scene.timeline_markers}["astăzi"] - (5 + truth.words[3]["start"] * 24)) <= 1.0


def test_align_of_a_hidden_text_numbers_its_markers_and_reports_no_word(api, capfd):
    scene, head = fresh_scene(api)
    settings = scene.rovis
    settings.hide_text, settings.secret, settings.audio_source = True, "Mămăligă caldă, copii! 😀", "VOICE"
    capfd.readouterr()
    assert bpy.ops.rovis.align() == {"FINISHED"}
    assert sorted(m.name for m in scene.timeline_markers) == ["#1", "#2", "#3"]
    settings.audio_source = "LABELS"
    with pytest.raises(RuntimeError) as error:
        bpy.ops.rovis.align()  # no label file chosen
    out = capfd.readouterr()
    shown = (out.out + out.err + str(error.value) + settings.audio_markers).casefold()
    assert "words timed" in shown, "the reports were seen"
    assert not {"mămăligă", "caldă", "copii", "😀"} & set(shown.replace(",", " ").split()), shown
    settings.hide_text = False


def audio_state(scene):
    """What an Align writes into a scene: its markers, its sound strips and the stored timing."""
    settings = scene.rovis
    return {"markers": sorted((m.name, m.frame) for m in scene.timeline_markers),
            "strips": sorted(s.name for s in sound_strips(scene)),
            "timing": (settings.timing_json, settings.timing_text, settings.timing_frame, settings.audio_markers)}


def test_align_refuses_a_linked_scene_before_any_change(api, tmp_path):
    # A scene linked from a library file: Python may still write to it, but the markers, the
    # voice and the timing would be lost on saving, and Blender cannot override a scene.
    labels = tmp_path / "clip.srt"
    labels.write_text("1\n00:00:01,000 --> 00:00:02,000\nBună ziua, copii.\n\n"
                      "2\n00:00:03,000 --> 00:00:04,500\nAstăzi învățăm lupii.\n", encoding="utf-8")
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.name, scene.render.fps, scene.rovis.text = "Stage", 24, TEXT
    scene.rovis.audio_source, scene.rovis.labels_file = "LABELS", str(labels)
    scene.timeline_markers.new("cue: door", frame=3)
    library = str(tmp_path / "library.blend")
    bpy.ops.wm.save_as_mainfile(filepath=library)
    bpy.ops.wm.read_homefile(use_empty=True)
    head = api.add_head(name="RoVis Head", level=0)  # a local character, to animate in the linked scene
    with bpy.data.libraries.load(library, link=True) as (source, linked):
        linked.scenes = ["Stage"]
    stage = linked.scenes[0]
    assert stage.library is not None and stage.rovis.audio_source == "LABELS"
    before = audio_state(stage)
    with pytest.raises(ValueError, match=r"cannot align in scene 'Stage': it is linked from .*library\.blend"):
        api.align_audio(stage, TEXT)
    assert audio_state(stage) == before
    with bpy.context.temp_override(scene=stage, active_object=head, object=head):
        with pytest.raises(RuntimeError, match=r"linked from .*library\.blend"):  # reported by the operator
            bpy.ops.rovis.align()
        assert audio_state(stage) == before
        with pytest.raises(RuntimeError, match=r"cannot animate in scene 'Stage': it is linked"):
            bpy.ops.rovis.generate()  # Generate would align first, then key the frame range and the caption
    assert audio_state(stage) == before and head.data.shape_keys.animation_data is None
